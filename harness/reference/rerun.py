"""Re-run seed 0 of a result entry to its first evaluation points and compare the scores.

    python -m harness.reference.rerun RESULT_YAML --code WORKTREE [--points 2] [--keep DIR] [--report FILE]
                                      [--later-commit]

The re-run check of a reference result: the same commit, config, seed and kind of machine give
the same curve (docs/harness.md, "Determinism"). The entry names its commit (``git_commit``);
WORKTREE must be a clean checkout at exactly that commit (``git worktree add --detach DIR
COMMIT``), and the run imports its code from there, as ``python -m harness.reference.set`` runs it.

The re-run is the entry's own run for seed 0: ``python -m agents.evaluate`` with the entry's
budget (``--steps``), evaluation protocol and ``n_envs``, and ``--set`` pinning to the entry's
values the budget keys of the agent's config (those its ``budget_overrides`` sets:
``total_timesteps``, SAR's ``play_timesteps``) and every key the entry's run had changed from the
default; the re-run's ``agent_config_hash`` must equal the entry's. It is stopped once its
``progress.json`` holds the entry's ``--points``-th evaluation point (step 0, the untrained policy,
counts as one): the points before are final when written, so a check of SAR's first points costs
those steps, not its whole play phase. Each point's score of seed 0 (the mean of its episodes'
returns, ``harness.protocol.point_score``) must equal the entry's exactly (the YAML keeps every
float's repr). Prints a table; exit status 0 when every point matches, 1 when one differs, 2 for
a request that cannot run. ``--report`` also writes the comparison as Markdown
(docs/results/reference/rerun/ for the reference set), with the command and the machine.

The CPU model is part of "the same kind of machine": the same fp32 run gives other last bits
on another one from step 0 on (docs/decisions.md, "A seed is trained by one code in one mode"),
so an entry whose seed 0 trained on another CPU model than this machine's is refused before
anything runs (exit status 2); ``--other-cpu`` runs it anyway, and its report says that
identical points are not to be expected.

``--later-commit`` asks another question: does a *later* commit still give the entry's scores?
WORKTREE may then be a clean checkout at any commit that descends from the entry's; the re-run
runs that code and compares the same points. The reference set uses it when its runs continue at a
later commit than an entry already on a board: identical points say that the later code trains
that agent on that env as the entry's did, so the entries of one board compare like with like.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from harness.reference.checkout import child_env, git  # the reference set's git call and child environment
from harness.protocol import point_score
from harness.spec import PROGRESS_FILE, Layout
from musclebench.leaderboard import ValidationError, load_yaml, validate_entry


class RequestError(Exception):
    pass


def load_entry(path: Path) -> dict:
    try:
        entry = load_yaml(path)
    except ValidationError as exc:
        raise RequestError(str(exc)) from None
    problems = validate_entry(entry, path=str(path))
    if problems:
        raise RequestError(str(problems[0]))
    if entry.get("schema_version", 1) < 2:
        raise RequestError(f"{path}: a schema-1 entry has no per-seed scores to compare")
    if 0 not in entry["seeds"]:
        raise RequestError(f"{path}: seed 0 is not among the entry's seeds {entry['seeds']}")
    return entry


def cpu_problem(entry: dict, here: str | None = None) -> str | None:
    """Why a re-run on this machine (CPU model ``here``, default this one's) cannot reproduce the
    entry's seed 0 bit for bit, in one line, or None."""
    from harness.machine import cpu_model

    here = cpu_model() if here is None else here
    hardware = entry.get("hardware") if isinstance(entry.get("hardware"), dict) else {}
    theirs = [str(cpu) for cpu in (hardware.get("cpus") or [hardware.get("cpu")]) if cpu]
    if theirs == [here] or not theirs:  # an entry that names no CPU cannot be checked
        return None
    return (f"the entry's seeds trained on {' and '.join(theirs)}, this machine is {here}: another CPU model gives "
            "other last bits from step 0 on, so its points cannot be compared exactly (docs/decisions.md, \"A seed is "
            "trained by one code in one mode\"); re-run it on that CPU model, or pass --other-cpu to run it here anyway")


def check_code(code: Path, commit: str, later: bool = False) -> str:
    """WORKTREE's HEAD commit: the entry's, or with ``later`` one that descends from it."""
    try:
        head = git(code, "rev-parse", "HEAD")
        dirty = git(code, "status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.SubprocessError) as exc:
        raise RequestError(f"--code {code} is not a git checkout ({exc})") from None
    if later and head != commit:
        try:
            git(code, "merge-base", "--is-ancestor", commit, head)
        except (OSError, subprocess.SubprocessError):
            raise RequestError(f"--code {code} is at {head[:12]}, which does not descend from the entry's commit "
                               f"{commit[:12]}") from None
    elif head != commit:
        raise RequestError(f"--code {code} is at {head[:12]}, the entry was run at {commit[:12]}: "
                           f"git worktree add --detach DIR {commit[:12]}, then --code DIR "
                           "(or --later-commit to ask whether that later code reproduces the entry)")
    if dirty:
        raise RequestError(f"--code {code} has uncommitted changes ({dirty.splitlines()[0]} ...)")
    return head


def pinned_config(entry: dict, code: Path) -> dict[str, object]:
    """The ``--set`` overrides that rebuild the entry's config with WORKTREE's code: the budget
    keys (those the agent's budget rule sets) and every key whose value differs from the
    config's default for the env, each at the entry's value."""
    # the harness's budget rule and the config loader, where that commit keeps them (harness/
    # and agents.registry since the re-cut into four floors, agents/harness/ and agents/config.py before)
    program = ("import json, sys\n"
               "name, env, steps = sys.argv[1], sys.argv[2], int(sys.argv[3])\n"
               "try:\n"
               "    from harness.sources import RegistrySource\n"
               "    from agents.registry import load_config\n"
               "    keys, default = RegistrySource().budget_overrides(name, env, steps, {}), "
               "load_config(name, env).as_dict()\n"
               "except ImportError:\n"
               "    from agents.harness.protocol import budget_overrides\n"
               "    from agents.config import load_config\n"
               "    keys, default = budget_overrides(name, env, steps, {}), dict(load_config(name, env))\n"
               "print(json.dumps({'keys': sorted(keys), 'default': default}, default=str))")
    out = subprocess.run([sys.executable, "-c", program, entry["agent"], entry["env"], str(entry["steps"])],
                         cwd=code, env=child_env(code), capture_output=True, text=True, timeout=600)
    if out.returncode != 0:
        raise RequestError(f"cannot read the config of {entry['agent']} in {code}: "
                           f"{(out.stderr.strip().splitlines() or ['exit ' + str(out.returncode)])[-1]}")
    answer = json.loads(out.stdout.strip().splitlines()[-1])
    config = entry["agent_config"]
    missing = [k for k in answer["keys"] if k not in config]
    if missing:
        raise RequestError(f"the entry's agent_config lacks the budget keys {missing}")
    pinned = {k: config[k] for k in answer["keys"]}
    pinned.update({k: v for k, v in config.items() if k not in pinned and answer["default"].get(k) != v})
    return pinned


def last_compared_step(entry: dict, points: int) -> int:
    """The step of the entry's ``points``-th evaluation point: where the re-run stops."""
    curve = entry["curve"]
    if not 1 <= points <= len(curve):
        raise RequestError(f"--points must be 1..{len(curve)} (the entry's evaluation points), got {points}")
    return int(curve[points - 1]["step"])


def resume_problem(entry: dict, points: int = 2) -> str | None:
    """Why no re-run of seed 0 can match the entry's first ``points`` points, or None.

    A seed that continued from a checkpoint at step r (``protocol.resumed_at``) without its
    episodes in progress (``protocol.resumed_exactly`` false or absent: a checkpoint of format 3
    or older) has the uninterrupted run's curve up to r only (docs/harness.md, "Determinism"):
    such a resume before the last compared step makes the check fail whatever the code does. A
    resume that continued the episodes is the uninterrupted run and is no problem. An entry
    written before resumes were recorded says nothing, and the check then runs.
    """
    protocol = entry.get("protocol") or {}
    resumed = protocol.get("resumed_at")
    if not resumed:
        return None
    index = entry["seeds"].index(0)
    steps = resumed[index]
    exactly = (protocol.get("resumed_exactly") or [[]] * len(resumed))[index]
    if not isinstance(exactly, list) or len(exactly) != len(steps):
        exactly = [False] * len(steps)
    last = last_compared_step(entry, points)
    early = [s for s, exact in zip(steps, exactly, strict=True) if s < last and exact is not True]
    if not early:
        return None
    return (f"seed 0 of {entry['agent']} on {entry['env']} continued from a checkpoint at step {early[0]:,}, before "
            f"step {last:,}, the last point a re-run check compares: its points after {early[0]:,} are not an "
            "uninterrupted run's, and no re-run reproduces them; train seed 0 again without a stop "
            f"(python -m harness.reference.set --resume --train-again {Layout.env_name(entry['env'])}/{entry['agent']}/0)")


def rerun_command(entry: dict, points: int, out: Path, pinned: dict[str, object]) -> tuple[list[str], list[int]]:
    """The entry's run of seed 0 (its budget, protocol and config) and the steps compared."""
    last = last_compared_step(entry, points)
    steps = [int(p["step"]) for p in entry["curve"] if int(p["step"]) <= last]
    protocol = entry["protocol"]
    argv = [sys.executable, "-m", "agents.evaluate", entry["agent"], "--env", entry["env"],
            "--steps", str(int(entry["steps"])), "--seed-list", "0",
            "--eval-every", str(protocol["eval_every"]), "--eval-episodes", str(protocol["eval_episodes"]),
            "--n-envs", str(protocol["n_envs"]), "--out", str(out), "--no-progress"]
    for key, value in pinned.items():
        argv += ["--set", f"{key}={json.dumps(value)}"]  # JSON is YAML: the harness reads it back exactly
    return argv, steps


def partial_record(out: Path, last_step: int) -> dict | None:
    """Seed 0's curve so far in the re-run's out folder, as an entry's seed-0 column (``seeds``,
    ``curve`` with ``per_seed``, ``agent_config_hash``, ``hardware``, and ``git_commit`` where
    the harness that ran it keeps its code in ``progress.json``), once it reaches
    ``last_step``; None before (or while ``progress.json`` is being replaced)."""
    for path in sorted(out.glob(f"runs/*/*/seed_0/{PROGRESS_FILE}")):
        try:
            progress = json.loads(path.read_text())
            curve = [{"step": int(p["step"]), "per_seed": [point_score(p)]} for p in progress["curve"]]
        except (OSError, ValueError, KeyError, TypeError):
            return None
        if curve and curve[-1]["step"] >= last_step:
            code = progress.get("code") if isinstance(progress.get("code"), dict) else {}
            return {"seeds": [0], "curve": curve, "agent_config_hash": progress.get("agent_config_hash"),
                    "git_commit": code.get("git_commit"),  # None from a harness older than the code record
                    "hardware": progress.get("hardware"), "date": _dt.datetime.now(_dt.timezone.utc).date().isoformat()}
    return None


def _stop(process: subprocess.Popen, grace: float = 120.0) -> None:
    """End the re-run and its sampler workers (its own process group): SIGTERM, then SIGKILL."""
    if process.poll() is not None:
        return
    for sig, wait in ((signal.SIGTERM, grace), (signal.SIGKILL, 30.0)):
        try:
            os.killpg(process.pid, sig)
        except ProcessLookupError:
            return
        try:
            process.wait(timeout=wait)
            return
        except subprocess.TimeoutExpired:
            continue


def run_until(command: list[str], code: Path, out: Path, last_step: int, poll: float = 10.0) -> tuple[dict, bool]:
    """Run the re-run until seed 0 has been evaluated at ``last_step``: (its seed-0 record, whether
    it was stopped there). A run whose budget ends there finishes on its own: its result entry
    is the record (with its ``git_commit``)."""
    process = subprocess.Popen(command, cwd=code, env=child_env(code), start_new_session=True)
    try:
        while process.poll() is None:
            record = partial_record(out, last_step)
            if record is not None:
                _stop(process)
                return record, True
            time.sleep(poll)
    except BaseException:
        _stop(process, grace=10.0)
        raise
    if process.returncode != 0:
        raise RequestError(f"the re-run failed (exit {process.returncode}): {' '.join(command)}")
    results = sorted(Path(out, "results").glob("*__*.yaml"))
    if not results:
        raise RequestError(f"the re-run ended without a result entry in {out / 'results'}: {' '.join(command)}")
    return load_yaml(results[0]), False


def compare(original: dict, rerun: dict, steps: list[int]) -> list[tuple[int, float, float | None]]:
    """(step, the entry's seed-0 score, the re-run's) for each compared point."""
    column = original["seeds"].index(0)
    theirs = {int(p["step"]): p["per_seed"][column] for p in original["curve"]}
    ours = {int(p["step"]): p["per_seed"][rerun["seeds"].index(0)] for p in rerun["curve"]}
    return [(step, theirs[step], ours.get(step)) for step in steps]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m harness.reference.rerun", description=__doc__.splitlines()[0])
    parser.add_argument("result", type=Path, help="a result entry (OUT/results/<agent>__<Env>.yaml)")
    parser.add_argument("--code", type=Path, required=True, help="a clean checkout at the entry's git_commit")
    parser.add_argument("--points", type=int, default=2,
                        help="evaluation points to compare, the step-0 point included (default 2)")
    parser.add_argument("--keep", type=Path, help="out folder of the re-run (default: a temporary one, deleted); it "
                                                  "holds the stopped run, which agents.evaluate --resume continues")
    parser.add_argument("--report", type=Path, help="also write the comparison to this Markdown file")
    parser.add_argument("--later-commit", action="store_true",
                        help="--code may be at a commit descending from the entry's: does that code reproduce it?")
    parser.add_argument("--other-cpu", action="store_true",
                        help="re-run an entry of another CPU model here anyway (its points will differ)")
    args = parser.parse_args(argv)
    try:
        entry = load_entry(args.result)
        if (problem := resume_problem(entry, args.points)) is not None:
            raise RequestError(problem)
        other_cpu = cpu_problem(entry)
        if other_cpu is not None and not args.other_cpu:
            raise RequestError(other_cpu)
        code_commit = check_code(args.code.resolve(), entry["git_commit"], args.later_commit)
        pinned = pinned_config(entry, args.code.resolve())
        with tempfile.TemporaryDirectory(prefix="check-rerun-") as scratch:
            out = args.keep or Path(scratch)
            command, steps = rerun_command(entry, args.points, out, pinned)
            print(f"re-running seed 0 of {entry['agent']} on {entry['env']} at {code_commit[:12]} toward its budget of "
                  f"{int(entry['steps']):,} steps, stopped once evaluated at step {steps[-1]:,} (pinned: {pinned})",
                  flush=True)
            rerun, stopped = run_until(command, args.code.resolve(), out, steps[-1])
    except RequestError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    recorded = rerun.get("git_commit")  # a stopped re-run's from progress.json, where its code kept it
    if (recorded is not None or not stopped) and recorded != code_commit:
        print(f"error: the re-run is of commit {rerun.get('git_commit')}, not {code_commit}", file=sys.stderr)
        return 2
    if rerun.get("agent_config_hash") != entry["agent_config_hash"]:
        print(f"error: the re-run's config is {rerun.get('agent_config_hash')}, not the entry's "
              f"{entry['agent_config_hash']}", file=sys.stderr)
        return 2
    rows = compare(entry, rerun, steps)
    print(f"{'step':>10} {'entry, seed 0':>22} {'re-run, seed 0':>22}  same")
    for step, theirs, ours in rows:
        print(f"{step:>10,} {theirs:>22.10f} {('missing' if ours is None else f'{ours:.10f}'):>22}  "
              f"{'yes' if ours == theirs else 'NO'}")
    same = all(ours == theirs for _, theirs, ours in rows)
    verdict = "every compared point is identical" if same else "the re-run differs from the entry"
    if other_cpu is not None:
        verdict += " (re-run on another CPU model than the entry's, where identical points are not to be expected)"
    print(verdict)
    if args.report is not None:
        write_report(args.report, args.result, entry, rerun, rows, verdict, later=args.later_commit, commit=code_commit)
        print(f"wrote {args.report}")
    return 0 if same else 1


def write_report(path: Path, result: Path, entry: dict, rerun: dict, rows, verdict: str, later: bool = False,
                 commit: str = "") -> None:
    from musclebench.fileio import write_text_atomic

    cpu = (rerun.get("hardware") or {}).get("cpu", "unknown CPU")
    code = str(rerun.get("git_commit") or commit)[:12]
    if later:
        title = f"# Re-run of seed 0 at a later commit: {entry['agent']} on {entry['env']}"
        invocation = (f"`python -m harness.reference.rerun {result.name} --later-commit --code <worktree at {code}>` "
                      f"(the entry ran at {entry['git_commit'][:12]}) ")
    else:
        title = f"# Re-run of seed 0: {entry['agent']} on {entry['env']}"
        invocation = f"`python -m harness.reference.rerun {result.name} --code <worktree at {code}>` "
    lines = [title, "",
             invocation +
             f"re-ran seed 0 toward the entry's budget of {int(entry['steps']):,} steps and stopped it once evaluated "
             f"at step {rows[-1][0]:,}, on {cpu} ({rerun.get('date', 'date unknown')}; the entry ran on "
             f"{(entry.get('hardware') or {}).get('cpu', 'unknown CPU')}, {entry.get('date', 'date unknown')}).", "",
             "| step | entry, seed 0 | re-run, seed 0 | same |", "|---|---|---|---|"]
    lines += [f"| {step:,} | {theirs!r} | {'missing' if ours is None else repr(ours)} | {'yes' if ours == theirs else 'no'} |"
              for step, theirs, ours in rows]
    lines += ["", f"{verdict}.", ""]
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(path, "\n".join(lines))


if __name__ == "__main__":
    sys.exit(main())
