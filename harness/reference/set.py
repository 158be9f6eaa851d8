"""Run, or resume, the reference results through ``python -m agents.evaluate``.

The set at the paper's budgets (Figure 6: four agents at 3e6 steps; seeds 0, 1, 2; the paper's
configuration, Tables A.3/A.4: ``--n-envs 0`` = the config's 80 envs; the walks from their
default stride start)::

    env                   agents                     steps per seed  evaluation
    Legs-Walk             sac, dynsyn, sar, deprl    3e6             every 1e5 steps, 5 episodes
    MyoLegs-Walk          sac, dynsyn, sar, deprl    3e6             every 1e5 steps, 5 episodes
    Arm-Locate            sac, dynsyn, sar, deprl    3e6             every 1e5 steps, 10 episodes
    MyoHand-Reorient100   deprl                      1e6             every 5e4 steps, 10 episodes

The first set (MyoHand-Reorient100 and MyoLegs-Walk at 1e6 with sac, dynsyn and sar, Legs-Walk
at 3e6 with sac and dynsyn; the walks from the standing start of the earlier revision) is kept
in ``docs/results/reference`` and ``docs/results/standing_start``; its MyoHand-Reorient100
entries stand beside the new deprl one.

One ``agents.evaluate`` process per (env, agent), one after another, in that order, all in
one out folder. A finished (env, agent) result is skipped; an unfinished one continues from
its seeds' checkpoints (``agents.evaluate --resume``). The code is this file's repository at
its HEAD commit: the script refuses uncommitted changes to the code, records the commit in
``OUT/reference_set.json`` and refuses to resume under another one, and checks that every
result entry names it. Run it from a ``git worktree`` of main at a fixed commit, in the
background at the lowest priority (docs/harness.md, "The reference set")::

    nice -n 19 python benchmarks/reference_set.py --out ../reference-out            # start
    nice -n 19 python benchmarks/reference_set.py --out ../reference-out --resume   # continue
    python benchmarks/reference_set.py --out ../reference-out --resume --dry-run    # show what is left
    nice -n 19 python benchmarks/reference_set.py --out ../reference-out --resume \
        --only MyoLegsWalk/sar --train-again MyoLegsWalk/sar/0     # seed 0 again, from step 0

Exit status: 0 when every selected result is written; 1 when a run failed (the others went on;
rerun with ``--resume``); 2 for a request that cannot start; 130 when interrupted (Ctrl-C, or
``kill -INT``/``kill`` of this script's process id, also when it runs in the background; the
running seed keeps every finished evaluation) or when a run was killed by a signal.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import os
import shlex
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Sequence
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path[:1]:
    sys.path.insert(0, str(ROOT))  # this tree's code, never another checkout's editable install

SEEDS = (0, 1, 2)
STATE_FILE = "reference_set.json"
CODE_PATHS = ("musclebench", "synergy", "agents", "harness", "assets", "pyproject.toml", "setup.py")


@dataclasses.dataclass(frozen=True)
class Run:
    env: str
    agent: str
    steps: int
    eval_every: int
    eval_episodes: int

    @property
    def name(self) -> str:
        return f"{self.env.split('/')[-1].removesuffix('-v0')}/{self.agent}"

    @property
    def notes(self) -> str:
        text = "reference set at the paper's budgets: paper configuration, Tables A.3/A.4"
        if self.agent == "dynsyn":
            text += ("; the weight bound opens at weight_start = 1e6 steps, so up to 1e6 steps DynSyn acts "
                     "through its group actions only")
        if self.agent == "sar":
            text += "; play phase = half of the budget (Table A.3's split), protocol.play_steps"
        return text


def _runs(env: str, agents: Sequence[str], steps: int, eval_every: int, eval_episodes: int) -> list[Run]:
    return [Run(env, agent, steps, eval_every, eval_episodes) for agent in agents]


FOUR_AGENTS = ("sac", "dynsyn", "sar", "deprl")

REFERENCE_SET: tuple[Run, ...] = (
    *_runs("musclebench/LegsWalk-v0", FOUR_AGENTS, 3_000_000, 100_000, 5),
    *_runs("musclebench/MyoLegsWalk-v0", FOUR_AGENTS, 3_000_000, 100_000, 5),
    *_runs("musclebench/ArmLocate-v0", FOUR_AGENTS, 3_000_000, 100_000, 10),
    *_runs("musclebench/MyoHandReorient100-v0", ("deprl",), 1_000_000, 50_000, 10),
)


class RequestError(Exception):
    """The set cannot start as asked (the message names the fix)."""


# ------------------------------------------------------------------------------- git state


def git(root: Path, *args: str) -> str:
    return subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True, check=True,
                          timeout=60).stdout.strip()


def source_commit(root: Path = ROOT, *, allow_dirty: bool = False) -> str:
    """HEAD of ``root``; refuses uncommitted changes to the code unless ``allow_dirty``."""
    try:
        commit = git(root, "rev-parse", "HEAD")
        dirty = git(root, "status", "--porcelain", "--", *CODE_PATHS)
    except (OSError, subprocess.SubprocessError) as exc:
        raise RequestError(f"{root} is not a git checkout ({exc}); run the set from a git worktree of main") from None
    if dirty and not allow_dirty:
        first = dirty.splitlines()[0]
        raise RequestError(f"{root} has uncommitted changes to the code ({first} ...); run the set from a clean "
                           "worktree at a fixed commit (git worktree add --detach DIR COMMIT), or pass --allow-dirty")
    return commit


def imported_roots(root: Path, python: str) -> dict[str, str]:
    """Where a child process started like the runs imports the project's packages and its shipped data from."""
    code = ("import json, agents, harness, musclebench, synergy; from musclebench.assets.resolve import shipped_data_dir; "
            "roots = {m.__name__: m.__file__ for m in (agents, harness, musclebench, synergy)}; "
            "roots['shipped data'] = str(shipped_data_dir()); print(json.dumps(roots))")
    out = subprocess.run([python, "-c", code], cwd=root, env=child_env(root), capture_output=True, text=True,
                         timeout=300)
    if out.returncode != 0:
        raise RequestError(f"{python} cannot import the project's packages in {root}: "
                           f"{out.stderr.strip().splitlines()[-1] if out.stderr.strip() else out.returncode}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def child_env(root: Path) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(root), *filter(None, [env.get("PYTHONPATH")])])
    return env


# ---------------------------------------------------------------------------- the runs


def select(only: Sequence[str]) -> list[Run]:
    """The runs named by ``--only ENV/AGENT`` (ENV as in the registry name, ``*`` for any)."""
    if not only:
        return list(REFERENCE_SET)
    chosen = []
    for pattern in only:
        env, sep, agent = pattern.partition("/")
        if not sep:
            raise RequestError(f"--only expects ENV/AGENT (e.g. MyoHandReorient100/sac or MyoLegsWalk/*), got {pattern!r}")
        matched = [r for r in REFERENCE_SET if env in ("*", r.name.split("/")[0]) and agent in ("*", r.agent)]
        if not matched:
            raise RequestError(f"--only {pattern!r} matches no run of the set; runs: "
                               + ", ".join(r.name for r in REFERENCE_SET))
        chosen += [r for r in matched if r not in chosen]
    return [r for r in REFERENCE_SET if r in chosen]


def command(run: Run, out: Path, python: str, *, resume: bool) -> list[str]:
    argv = [python, "-m", "agents.evaluate", run.agent, "--env", run.env, "--steps", str(run.steps),
            "--seed-list", ",".join(map(str, SEEDS)), "--eval-every", str(run.eval_every),
            "--eval-episodes", str(run.eval_episodes), "--n-envs", "0", "--out", str(out),
            "--no-progress", "--notes", run.notes]
    return argv + (["--resume"] if resume else [])


def _paths(out: Path, run: Run) -> tuple[Path, Path]:
    name = run.name.split("/")[0]
    return out / "results" / f"{run.agent}__{name}.yaml", out / "runs" / run.agent / name


def status(out: Path, run: Run) -> str:
    """``done`` (the result entry of this run is written), ``started`` or ``new``."""
    result, run_dir = _paths(out, run)
    if result.is_file():
        from musclebench.leaderboard import load_yaml

        entry = load_yaml(result)
        if entry.get("steps") == run.steps and entry.get("seeds") == list(SEEDS):
            return "done"
    return "started" if run_dir.exists() else "new"


def _record(out: Path, run: Run, seed: int) -> dict | None:
    """A seed's ``progress.json``, or None when it has none that reads."""
    _, run_dir = _paths(out, run)
    try:
        record = json.loads((run_dir / f"seed_{seed}" / "progress.json").read_text())
    except (OSError, ValueError):
        return None
    return record if isinstance(record, dict) and isinstance(record.get("curve"), list) else None


def seed_progress(out: Path, run: Run) -> list[str]:
    """One line per seed: the step and return of its last evaluation (``progress.json``)."""
    lines = []
    for seed in SEEDS:
        record = _record(out, run, seed)
        if record is None:
            lines.append(f"seed {seed}: not started")
            continue
        curve = record["curve"]
        if not curve:
            lines.append(f"seed {seed}: no evaluation yet")
            continue
        last = curve[-1]
        score = sum(last["returns"]) / len(last["returns"])
        lines.append(f"seed {seed}: step {last['step']:,} of {run.steps:,} ({100 * last['step'] / run.steps:.0f} %), "
                     f"return {score:.2f}")
    return lines


def _totals(out: Path, run: Run) -> tuple[int, float, int]:
    """(steps evaluated over the seeds, their ``wall_seconds``, their ``trained_steps``)."""
    done, seconds, trained = 0, 0.0, 0
    for seed in SEEDS:
        record = _record(out, run, seed)
        try:
            step = int(record["curve"][-1]["step"]) if record and record["curve"] else 0
            if record:
                seconds, trained = seconds + float(record["wall_seconds"]), trained + int(record["trained_steps"])
        except (ValueError, KeyError, TypeError):
            step = 0
        done += min(step, run.steps)
    return done, seconds, trained


def hours_left(out: Path, run: Run, since: tuple[float, int] | None = None) -> tuple[float, str] | None:
    """(wall hours the run still needs, the pace it assumes); None before a seed has trained.

    ``since``: (``time.monotonic()``, steps done) when this process began to watch the run; once
    the run has advanced since, the pace is this session's (steps per wall second as watched).
    Otherwise the seeds' recorded pace (their ``wall_seconds`` per trained step, setup and
    evaluations included), which a session run beside other work makes slower than the next.
    """
    done, seconds, trained = _totals(out, run)
    left = len(SEEDS) * run.steps - done
    if since is not None and done > since[1]:
        elapsed = time.monotonic() - since[0]
        return left * elapsed / (done - since[1]) / 3600, "at this session's pace"
    if trained <= 0:
        return None
    return left * seconds / trained / 3600, "at the recorded pace"


def progress_line(out: Path, run: Run, since: tuple[float, int] | None = None) -> str:
    """The seeds' progress and, once a seed has trained, the hours left (:func:`hours_left`)."""
    line = "; ".join(seed_progress(out, run))
    left = hours_left(out, run, since)
    return line if left is None else f"{line}; about {left[0]:.1f} h left {left[1]}"


def parse_train_again(values: Sequence[str]) -> list[tuple[Run, int]]:
    """``ENV/AGENT/SEED`` -> (run of the set, seed)."""
    chosen = []
    for value in values:
        env_agent, sep, seed = value.rpartition("/")
        if not sep or not seed.isdigit() or int(seed) not in SEEDS:
            raise RequestError(f"--train-again expects ENV/AGENT/SEED with a seed of {list(SEEDS)} "
                               f"(e.g. MyoLegsWalk/sar/0), got {value!r}")
        runs = [r for r in REFERENCE_SET if r.name == env_agent]
        if not runs:
            raise RequestError(f"--train-again {value!r} names no run of the set; runs: "
                               + ", ".join(r.name for r in REFERENCE_SET))
        if (runs[0], int(seed)) not in chosen:  # named twice: set aside once
            chosen.append((runs[0], int(seed)))
    return chosen


def set_aside(out: Path, run: Run, seed: int, stamp: str) -> list[Path]:
    """Move one seed's folder, and the run's result and curve (they contain that seed), out of the
    set into ``OUT/set-aside/<stamp>/``, so that ``--resume`` trains the seed again from step 0
    and keeps the other seeds. Nothing is deleted. Refuses while a process holds the seed's lock
    (a run in progress) and when the seed has no folder. Returns the new paths."""
    from musclebench import fileio

    from harness.spec import LOCK_FILE, Layout

    result, run_dir = _paths(out, run)
    seed_dir = run_dir / f"seed_{seed}"
    if not seed_dir.is_dir():
        raise RequestError(f"--train-again {run.name}/{seed}: {seed_dir} does not exist; nothing to train again")
    for folder in (run_dir, seed_dir):  # agents.evaluate holds both while it runs
        try:
            with fileio.exclusive_lock(folder / LOCK_FILE, blocking=False):
                pass
        except fileio.LockBusy as busy:
            raise RequestError(f"--train-again {run.name}/{seed}: {busy}; stop that run first") from None
    curve = Layout(out).curve_csv(run.agent, run.env)
    target = out / "set-aside" / stamp
    moves = [(path, target / name) for path, name in (
        (seed_dir, f"{run.agent}__{run.name.split('/')[0]}__seed_{seed}"), (result, result.name),
        (curve, curve.name)) if path.exists()]
    for _, destination in moves:  # all checked before the first move: nothing half done
        if destination.exists():
            raise RequestError(f"{destination} exists already; set the seed aside again in a second")
    target.mkdir(parents=True, exist_ok=True)
    for path, destination in moves:
        path.rename(destination)
    return [destination for _, destination in moves]


def _signal_name(signum: int) -> str:
    try:
        return signal.Signals(signum).name
    except ValueError:
        return "unknown"


def _interrupt(signum: int, frame: object) -> None:
    raise KeyboardInterrupt(_signal_name(signum))


def run_child(argv: Sequence[str], cwd: Path, env: dict[str, str]) -> int:
    """Run one ``agents.evaluate`` process to its end; its exit status (negative: killed by that signal).

    A stop of this script reaches the run, however the script was started. Started in the
    background (``nohup ... &``) a process inherits SIGINT *ignored*, and so would its child: the
    documented ``kill -INT`` would do nothing. So SIGINT and SIGTERM get handlers here before the
    child starts (an exec resets handled signals to their default, so the child's Python turns
    SIGINT into KeyboardInterrupt again), and either signal is passed to the child as SIGINT: the
    harness's own interruption, which keeps every finished evaluation (exit 130).
    """
    previous = {sig: signal.signal(sig, _interrupt) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        child = subprocess.Popen(list(argv), cwd=cwd, env=env)
        try:
            return child.wait()
        except KeyboardInterrupt:
            child.send_signal(signal.SIGINT)
            while True:
                try:
                    code = child.wait()
                    break
                except KeyboardInterrupt:  # a second stop while the run winds down: let it finish
                    continue
            return 130 if code in (130, -signal.SIGINT) else code
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def _log(message: str) -> None:
    print(f"[{time.strftime('%Y-%m-%d %H:%M:%S')}] {message}", flush=True)


def _watch(out: Path, run: Run, stop: threading.Event, every_s: float) -> None:
    last, since = None, (time.monotonic(), _totals(out, run)[0])
    while not stop.wait(every_s):
        lines = seed_progress(out, run)
        if lines != last:
            _log(f"{run.name}: {progress_line(out, run, since)}")
            last = lines


def check_state(out: Path, commit: str, resume: bool) -> None:
    """The out folder belongs to this commit: written at the first start, compared on resume."""
    path = out / STATE_FILE
    if path.is_file():
        recorded = json.loads(path.read_text()).get("commit")
        if not resume:
            raise RequestError(f"{out} already holds a reference set (commit {recorded}); pass --resume to continue "
                               "it, or choose another --out")
        if recorded != commit:
            raise RequestError(f"{out} was started at commit {recorded}, this tree is at {commit}: resume it from "
                               f"the worktree at {recorded[:12]} (git worktree add --detach DIR {recorded[:12]}), "
                               "or choose another --out")
    elif (out / "runs").exists() and not resume:
        raise RequestError(f"{out} already holds runs; pass --resume to continue them, or choose another --out")


def write_state(out: Path, commit: str) -> None:
    out.mkdir(parents=True, exist_ok=True)
    path = out / STATE_FILE
    if not path.is_file():
        state = {"commit": commit, "seeds": list(SEEDS),
                 "runs": [dataclasses.asdict(r) for r in REFERENCE_SET],
                 "started": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
        path.write_text(json.dumps(state, indent=1) + "\n")


def check_entry(out: Path, run: Run, commit: str) -> None:
    from musclebench.leaderboard import load_yaml

    result, _ = _paths(out, run)
    entry = load_yaml(result)
    if entry.get("git_commit") != commit or entry.get("git_dirty"):
        raise RuntimeError(f"{result} records commit {entry.get('git_commit')} (dirty: {entry.get('git_dirty')}), "
                           f"not this tree's {commit}: the run imported another checkout's code")


# ------------------------------------------------------------------------------------ CLI


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python benchmarks/reference_set.py", description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, required=True,
                        help="out folder of every run (results/, curves/, figures/, runs/ as agents.evaluate writes)")
    parser.add_argument("--resume", action="store_true",
                        help="continue the set in --out: finished results are skipped, started runs resumed")
    parser.add_argument("--only", action="append", default=[], metavar="ENV/AGENT",
                        help="only these runs (repeatable; registry names, * for any: MyoLegsWalk/*, */sar)")
    parser.add_argument("--dry-run", action="store_true", help="print each run's state and command; run nothing")
    parser.add_argument("--python", default=sys.executable, help="interpreter of the runs (default: this one)")
    parser.add_argument("--progress-every", type=float, default=300.0, metavar="S",
                        help="seconds between progress lines of the running seeds (default %(default)s)")
    parser.add_argument("--train-again", action="append", default=[], metavar="ENV/AGENT/SEED",
                        help="with --resume: set that seed's folder and the run's result aside (OUT/set-aside/, "
                             "nothing deleted) and train the seed again from step 0, e.g. after a resume before "
                             "its first checked point (repeatable)")
    parser.add_argument("--allow-dirty", action="store_true",
                        help="run with uncommitted code changes (the entries then say git_dirty: true)")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    out = args.out.resolve()
    try:
        runs = select(args.only)
        again = parse_train_again(args.train_again)
        if again and not args.resume:
            raise RequestError("--train-again continues a set: pass --resume too")
        if again and args.dry_run:
            raise RequestError("--train-again moves folders; it does not go with --dry-run")
        outside = sorted({r.name for r, _ in again if r not in runs})
        if outside:
            raise RequestError(f"--train-again names {', '.join(outside)}, which --only leaves out")
        commit = source_commit(ROOT, allow_dirty=args.allow_dirty or args.dry_run)
        if not args.dry_run:
            check_state(out, commit, args.resume)
        stamp = time.strftime("%Y%m%dT%H%M%S")
        for run, seed in again:
            for path in set_aside(out, run, seed, stamp):
                _log(f"{run.name} seed {seed}: set aside to {path}")
    except RequestError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    states = {run: status(out, run) for run in runs}
    _log(f"reference set at commit {commit[:12]} in {ROOT}, out {out}: "
         + ", ".join(f"{r.name} {states[r]}" for r in runs))
    if args.dry_run:
        for run in runs:
            detail = f" ({progress_line(out, run)})" if states[run] == "started" else ""
            print(f"# {run.name}: {states[run]}{detail}")
            if states[run] != "done":
                argv_run = command(run, out, args.python, resume=args.resume and states[run] == "started")
                print(f"cd {shlex.quote(str(ROOT))} && PYTHONPATH={shlex.quote(str(ROOT))} " + shlex.join(argv_run))
        return 0
    try:
        roots = imported_roots(ROOT, args.python)
    except RequestError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    foreign = {name: path for name, path in roots.items() if not Path(path).resolve().is_relative_to(ROOT)}
    if foreign:
        print(f"error: the runs would import {foreign} from outside {ROOT}; install nothing over it or "
              "run from the worktree", file=sys.stderr)
        return 2
    write_state(out, commit)
    failed = []
    for index, run in enumerate(runs, 1):
        if states[run] == "done":
            _log(f"[{index}/{len(runs)}] {run.name}: done, skipped")
            continue
        argv_run = command(run, out, args.python, resume=states[run] == "started")
        _log(f"[{index}/{len(runs)}] {run.name}: {'resuming' if states[run] == 'started' else 'starting'}: "
             + shlex.join(argv_run[1:]))
        stop = threading.Event()
        watcher = threading.Thread(target=_watch, args=(out, run, stop, args.progress_every), daemon=True)
        watcher.start()
        started = time.perf_counter()
        try:
            code = run_child(argv_run, ROOT, child_env(ROOT))
        finally:
            stop.set()
        if code == 130 or code < 0:
            how = "interrupted" if code == 130 else f"its run was killed by signal {-code} ({_signal_name(-code)})"
            _log(f"{how}: every finished evaluation is checkpointed; continue with --resume")
            return 130
        hours = (time.perf_counter() - started) / 3600
        if code == 0:
            try:
                check_entry(out, run, commit)
            except RuntimeError as exc:
                print(f"error: {exc}", file=sys.stderr)
                return 2
            _log(f"[{index}/{len(runs)}] {run.name}: finished in {hours:.2f} h this session; "
                 + "; ".join(seed_progress(out, run)))
        elif code == 2:
            print(f"error: {run.name} could not start (exit 2, message above); fix it, then rerun with --resume",
                  file=sys.stderr)
            return 2
        else:
            _log(f"[{index}/{len(runs)}] {run.name}: a seed failed (exit {code}); the next run starts, "
                 "rerun with --resume for this one")
            failed.append(run.name)
    if failed:
        print(f"{len(failed)} run(s) failed: {', '.join(failed)}; rerun with --resume", file=sys.stderr)
        return 1
    _log("every selected run of the reference set is written")
    return 0


if __name__ == "__main__":
    sys.exit(main())
