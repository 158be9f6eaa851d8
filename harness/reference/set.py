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
its seeds' checkpoints (``agents.evaluate --resume``). The code is the checkout that holds this
``harness`` package, at its HEAD commit (``harness.reference.checkout``): the command refuses
uncommitted changes to the code, records the commit in ``OUT/reference_set.json`` and refuses to
resume under another one, and checks that every result entry names it. Run it from the root of
a ``git worktree`` of main at a fixed commit (the current folder comes first on ``sys.path``, so
the worktree's code runs), in the background at the lowest priority (docs/harness.md, "The
reference set")::

    nice -n 19 python -m harness.reference.set --out ../reference-out            # start
    nice -n 19 python -m harness.reference.set --out ../reference-out --resume   # continue
    python -m harness.reference.set --out ../reference-out --resume --dry-run    # show what is left
    nice -n 19 python -m harness.reference.set --out ../reference-out --resume \
        --only MyoLegsWalk/sar --train-again MyoLegsWalk/sar/0     # seed 0 again, from step 0

Before each run starts, the disk of the out folder must hold what its unfinished seeds' replay
buffers will still take (``runs.disk_needed``: about 6.7 GiB a Legs-Walk seed at 3e6 steps);
otherwise the set stops with exit status 2 and names the fix: publish the finished entries with
``python -m harness.reference.publish ... --drop-replay``, which keeps their policies.

Exit status: 0 when every selected result is written; 1 when a run failed (the others went on;
rerun with ``--resume``); 2 for a request that cannot start; 130 when interrupted (Ctrl-C, or
``kill -INT``/``kill`` of this command's process id, also when it runs in the background; the
running seed keeps every finished evaluation) or when a run was killed by a signal.
"""
from __future__ import annotations

import argparse
import shlex
import shutil
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Sequence
from pathlib import Path

from harness.reference.checkout import ROOT, RequestError, child_env, imported_roots, source_commit
from harness.reference.runs import (
    Run,
    check_entry,
    check_state,
    command,
    disk_needed,
    parse_train_again,
    progress_line,
    seed_progress,
    select,
    selection_line,
    set_aside,
    status,
    totals,
    write_state,
)


def _signal_name(signum: int) -> str:
    try:
        return signal.Signals(signum).name
    except ValueError:
        return "unknown"


def _interrupt(signum: int, frame: object) -> None:
    raise KeyboardInterrupt(_signal_name(signum))


def run_child(argv: Sequence[str], cwd: Path, env: dict[str, str]) -> int:
    """Run one ``agents.evaluate`` process to its end; its exit status (negative: killed by that signal).

    A stop of the set reaches the run, however the set was started. Started in the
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
    last, since = None, (time.monotonic(), totals(out, run)[0])
    while not stop.wait(every_s):
        lines = seed_progress(out, run)
        if lines != last:
            _log(f"{run.name}: {progress_line(out, run, since)}")
            last = lines


# ------------------------------------------------------------------------------------ CLI


def free_bytes(out: Path) -> int:
    return shutil.disk_usage(out).free


def disk_problem(out: Path, run: Run) -> str | None:
    """Why ``run`` cannot start for lack of disk (its seeds' replay buffers would fill it), or None."""
    needed, free = disk_needed(out, run), free_bytes(out)
    if needed <= free:
        return None
    return (f"{run.name} would write about {needed / 2**30:.1f} GiB of replay buffers into {out}, which has "
            f"{free / 2**30:.1f} GiB free; publish the finished entries with python -m harness.reference.publish "
            "... --drop-replay (their policies stay), or free the space, then rerun with --resume; nothing of this "
            "run was started")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m harness.reference.set", description=__doc__.split("\n\n")[0],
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
    _log(selection_line(out, runs))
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
        if (problem := disk_problem(out, run)) is not None:
            print(f"error: {problem}", file=sys.stderr)
            return 2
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
