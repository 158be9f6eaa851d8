"""Carry the finished seeds of an unfinished reference run to another machine, through the repository.

    python -m harness.reference.carry save OUT [--to DIR]        # before a session ends
    python -m harness.reference.carry restore DIR/COMMIT --out NEW_OUT   # on the next machine

A seed of the reference set at the paper's budget takes about an hour on two cores and an (env,
agent) three of them; a session that ends takes its machine's files with it, and the next one
may start on a fresh machine with nothing but the repository. Each finished seed is one run of
one commit that nobody needs to train again: ``save`` writes what the entry needs of it into the
repository, ``restore`` lays it out in a new out folder, and ``harness.reference.set --resume``
(from a worktree at the same commit) counts it as finished and trains only the seeds still to do.

What travels per finished seed of a run whose entry is not yet written (under
``DIR/<commit12>/seeds/<agent>/<Env>/seed_<n>/``): its ``progress.json`` byte for byte (the
curve, task metrics, wall time, hardware and the code it ran: the entry's per-seed record), and
its final checkpoint's policy (``AgentSource.export_policy``: 0.98 MB for a Legs-Walk seed,
played by the best-seed video and the reward breakdown; neither critics, optimizers nor the
replay buffer, so the seed cannot be trained further). Beside them the run's ``run.json`` (the
settings ``--resume`` compares) and the set's ``reference_set.json`` (its commit). Seeds of
another commit than the set's, or of uncommitted code, are refused; a seed already carried is
left as it is when its record is the same and refused when it differs. ``restore`` never
overwrites a run: a seed the out folder already holds must be the same record.

Exit status 0, or 2 with one line naming the problem. docs/harness.md, "A set that moves
between machines".
"""
from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

from harness.reference.checkout import ROOT, RequestError
from harness.reference.runs import REFERENCE_SET, STATE_FILE, finished_seeds, last_step, run_paths, status
from harness.spec import CHECKPOINT_DIR, PROGRESS_FILE, RUN_FILE

CARRIED = Path("docs/results/carried")  # relative to the repository root
SEEDS_DIR = "seeds"  # not "runs": the repository ignores every folder of that name


def _read_json(path: Path, what: str) -> dict:
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise RequestError(f"{path} is missing: {what}") from None
    except (OSError, ValueError) as exc:
        raise RequestError(f"{path} does not read as JSON ({exc}): {what}") from None
    if not isinstance(data, dict):
        raise RequestError(f"{path} is not a JSON object: {what}")
    return data


def _copy_same_or_absent(source: Path, target: Path) -> bool:
    """Copy ``source`` to ``target`` unless it is there with the same bytes; True when copied.
    A different file there is refused: a carried record is replaced by hand, never silently."""
    data = source.read_bytes()
    if target.exists():
        if target.read_bytes() != data:
            raise RequestError(f"{target} already holds a different file than {source}; compare the two, and delete "
                               "the one that is wrong")
        return False
    target.parent.mkdir(parents=True, exist_ok=True)
    partial = target.with_name(f".{target.name}.partial")
    partial.write_bytes(data)
    partial.replace(target)
    return True


def _set_commit(folder: Path) -> str:
    commit = _read_json(folder / STATE_FILE, "not the out folder of a reference set (harness.reference.set)").get("commit")
    if not isinstance(commit, str) or len(commit) != 40:
        raise RequestError(f"{folder / STATE_FILE} names no commit")
    return commit


def _code_problem(record: dict, commit: str) -> str | None:
    code = record.get("code")
    if not isinstance(code, dict):
        return "records no code (a seed of a harness before progress.json kept it)"
    if code.get("git_commit") != commit:
        return f"was trained by commit {code.get('git_commit')}, not the set's {commit}"
    if code.get("git_dirty"):
        return "was trained by uncommitted code"
    return None


def save(out: Path, to: Path, source=None) -> list[Path]:
    """Carry every finished seed of an unfinished run of ``out`` into ``to/<commit12>``; the seed
    folders written (those already carried, unchanged, are not)."""
    if source is None:
        from harness.sources import RegistrySource

        source = RegistrySource()
    commit = _set_commit(out)
    dest = to / commit[:12]
    written: list[Path] = []
    for run in REFERENCE_SET:
        if status(out, run) == "done":
            continue  # its entry is written: harness.reference.publish brings it in
        _, run_dir = run_paths(out, run)
        seeds = finished_seeds(out, run)
        if not seeds:
            continue
        carried_run = dest / SEEDS_DIR / run.agent / run_dir.name
        for seed in seeds:
            seed_dir, target = run_dir / f"seed_{seed}", carried_run / f"seed_{seed}"
            record = _read_json(seed_dir / PROGRESS_FILE, "a seed's record")
            if (problem := _code_problem(record, commit)) is not None:
                raise RequestError(f"seed {seed} of {run.name} in {seed_dir} {problem}: it cannot be carried as a "
                                   "seed of this set")
            if (target / PROGRESS_FILE).exists():
                _copy_same_or_absent(seed_dir / PROGRESS_FILE, target / PROGRESS_FILE)  # same, or refused
                continue
            partial = target.with_name(f".{target.name}.partial")
            shutil.rmtree(partial, ignore_errors=True)  # what an interrupted save left
            try:
                source.export_policy(run.agent, seed_dir / CHECKPOINT_DIR, partial / CHECKPOINT_DIR)
            except Exception as exc:  # noqa: BLE001 - a damaged checkpoint: named, nothing carried
                shutil.rmtree(partial, ignore_errors=True)
                raise RequestError(f"seed {seed} of {run.name}: its policy could not be exported from "
                                   f"{seed_dir / CHECKPOINT_DIR}: {type(exc).__name__}: {exc}") from None
            shutil.copyfile(seed_dir / PROGRESS_FILE, partial / PROGRESS_FILE)
            partial.replace(target)
            written.append(target)
            print(f"carried: {run.name} seed {seed} (step {record['curve'][-1]['step']}) -> {target}")
        _copy_same_or_absent(run_dir / RUN_FILE, carried_run / RUN_FILE)
    if written or (dest / SEEDS_DIR).is_dir():
        _copy_same_or_absent(out / STATE_FILE, dest / STATE_FILE)
    if not written:
        print(f"nothing new to carry from {out}: no finished seed of an unfinished run that is not carried already")
    return written


def restore(carried: Path, out: Path) -> list[Path]:
    """Lay the seeds carried in ``carried`` (one ``<commit12>`` folder) out in ``out``; the seed
    folders written. ``out`` is new, or a reference set's out folder of the same commit."""
    commit = _set_commit(carried)
    if (out / STATE_FILE).exists() and _set_commit(out) != commit:
        raise RequestError(f"{out} holds a reference set of commit {_set_commit(out)[:12]}, the carried seeds are "
                           f"of {commit[:12]}: restore them into a new --out")
    runs = {(run.agent, run_paths(out, run)[1].name): run for run in REFERENCE_SET}
    written: list[Path] = []
    plan: list[tuple[Path, Path]] = []
    for run_folder in sorted((carried / SEEDS_DIR).glob("*/*")):
        run = runs.get((run_folder.parent.name, run_folder.name))
        if run is None:
            raise RequestError(f"{run_folder} is not a run of the reference set (harness.reference.runs.REFERENCE_SET)")
        _, run_dir = run_paths(out, run)
        for seed_folder in sorted(run_folder.glob("seed_*")):
            record = _read_json(seed_folder / PROGRESS_FILE, "a carried seed's record")
            if (problem := _code_problem(record, commit)) is not None:
                raise RequestError(f"{seed_folder} {problem}")
            if last_step(record) < run.steps:
                raise RequestError(f"{seed_folder} ends at step {last_step(record)}, before the run's budget "
                                   f"{run.steps}: only finished seeds are carried")
            if not (seed_folder / CHECKPOINT_DIR).is_dir():
                raise RequestError(f"{seed_folder} holds no {CHECKPOINT_DIR}/ (its policy)")
            target = run_dir / seed_folder.name
            if (target / PROGRESS_FILE).exists():
                _copy_same_or_absent(seed_folder / PROGRESS_FILE, target / PROGRESS_FILE)  # same, or refused
                continue
            if target.exists() and any(target.iterdir()):
                raise RequestError(f"{target} holds a seed without its {PROGRESS_FILE}; delete it to restore the "
                                   "carried one")
            plan.append((seed_folder, target))
        if (run_folder / RUN_FILE).is_file():
            _copy_same_or_absent(run_folder / RUN_FILE, run_dir / RUN_FILE)
    for seed_folder, target in plan:
        partial = target.with_name(f".{target.name}.partial")
        shutil.rmtree(partial, ignore_errors=True)
        shutil.copytree(seed_folder, partial)
        if target.exists():
            target.rmdir()  # empty: checked above
        partial.replace(target)
        written.append(target)
        print(f"restored: {target}")
    if not (out / STATE_FILE).exists():
        _copy_same_or_absent(carried / STATE_FILE, out / STATE_FILE)
    print(f"next, from a worktree at {commit[:12]} (git worktree add --detach WT {commit[:12]}): "
          f"python -m harness.reference.set --out {out} --resume")
    return written


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m harness.reference.carry", description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest="command", required=True)
    saving = commands.add_parser("save", help="carry the finished seeds of OUT's unfinished runs into the repository")
    saving.add_argument("out", type=Path, help="the reference set's --out folder")
    saving.add_argument("--to", type=Path, default=ROOT / CARRIED, help=f"where (default: {CARRIED} of this checkout)")
    restoring = commands.add_parser("restore", help="lay carried seeds out in an out folder")
    restoring.add_argument("carried", type=Path, help=f"one commit's folder, {CARRIED}/<commit12>")
    restoring.add_argument("--out", type=Path, required=True, help="the out folder the set resumes")
    args = parser.parse_args(argv)
    try:
        if args.command == "save":
            save(args.out, args.to)
        else:
            restore(args.carried, args.out)
    except RequestError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
