"""Bring one finished reference result into the repository: the command to run when a run ends.

    python -m harness.reference.publish OUT AGENT ENV_ID [--root REPO] [--no-rollouts]

OUT is the harness ``--out`` folder of the run (``python -m harness.reference.set --out OUT``).
In this order, each step checked before the next, and every step safe to repeat (a second call
after a failure halfway, or after success, finishes the work and changes nothing twice):

1. reads and validates ``OUT/results/<agent>__<Env>.yaml`` and its curve
   ``OUT/curves/<agent>__<Env>.csv``; refuses an entry whose seed 0 continued from a checkpoint
   before the points its re-run check compares (``protocol.resumed_at``): no re-run would match
   them (``--allow-resumed`` publishes it all the same);
2. refuses when the repository already keeps a *different* file under either name in
   ``docs/results/reference/`` (a kept result is replaced by hand, never silently), or when the
   env's board holds a different entry with the same identity;
3. submits the entry to ``leaderboards/<Env>.yaml`` (``musclebench.leaderboard.submit``; skipped
   when the board already holds this very entry);
4. copies the result and the curve byte for byte into ``docs/results/reference/results/`` and
   ``docs/results/reference/curves/``;
5. renders ``docs/leaderboards.md`` and its figures (``musclebench.leaderboard.render``);
6. writes ``docs/results/tables.md``, ``tables.json`` and ``docs/figures/results/<Env>.png`` (with
   ``<Env>_task_metrics.png``) anew from every kept result (``harness.reference.report``), and copies the tables' choice section
   ("Which agent, for which task") into ``docs/results.md`` between its markers
   ``<!-- choice:begin -->`` and ``<!-- choice:end -->`` (a page without them is left alone);
7. records the best seed's final policy into ``docs/figures/results/`` through
   ``harness.reference.best_seed``;
8. writes what that policy's return is made of, term by term, into
   ``docs/results/reference/reward_breakdown/`` through ``harness.reference.breakdown``, and
   the tables of step 6 again with it.
   Steps 7 and 8 play the final checkpoint (policy only: no replay buffer, so they fit beside a
   training run) and are skipped with ``--no-rollouts``;
9. with ``--drop-replay``, once everything before has succeeded: deletes the replay buffers of
   every seed's checkpoints (``AgentSource.drop_replay``: the policy stays and still plays, the
   seeds can no longer be trained further). A reference run keeps about 7 GB of replay per
   Legs-Walk seed at 3e6 steps; the set's 39 seeds would hold several times the disk of the
   machine it runs on, so the set drops them as each entry is published (docs/results.md).

What stays with a person is printed at the end: the re-run check of seed 0
(``python -m harness.reference.rerun``, which needs a worktree at the entry's commit and runs minutes to
a quarter of an hour), the env's paragraph in ``docs/results.md`` (every number quoted from
``tables.json``), and the ``git add`` of the new files. Exit status 0 on success, 2 for a request
that cannot be carried out (nothing after the failing step is done), 1 when the video or the
breakdown failed.
"""
from __future__ import annotations

import argparse
import contextlib
import os
import shutil
import sys
from pathlib import Path

from harness.reference import best_seed as record_best_seed  # the one reader of a finished result
from harness.reference import breakdown as reward_breakdown
from harness.reference import report as results_report
from harness.reference.carry import CARRIED, SEEDS_DIR
from harness.reference.checkout import ROOT
from harness.reference.rerun import resume_problem  # what the re-run check compares
from harness.sources import RegistrySource
from harness.spec import CHECKPOINT_DIR, Layout, first_line
from musclebench import leaderboard, registry
from musclebench.fileio import write_text_atomic

KEPT = Path("docs/results/reference")  # the kept result files, relative to the repository root


def shown(path: Path) -> str:
    """A path as the printed commands use it: relative to the current folder where it lies below."""
    try:
        return str(Path(path).resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


class PublishError(Exception):
    """A request that cannot be carried out; the message is one line."""


def read_result(out: Path, agent: str, env: str) -> tuple[str, Path, Path, dict]:
    """(canonical env id, result file, curve file, validated entry) of a finished run in OUT."""
    try:
        env_id, result, entry = record_best_seed.finished_result(out, agent, env)
    except record_best_seed.ResultError as exc:
        raise PublishError(str(exc)) from None
    curve = Layout(out).curve_csv(agent, env_id)
    if not curve.is_file():
        raise PublishError(f"no curve {curve} beside the result: {out} is incomplete")
    if entry.get("agent") != agent or registry.get(entry["env"]).id != env_id:
        raise PublishError(f"{result} holds {entry.get('agent')} on {entry.get('env')}, not {agent} on {env_id}")
    return env_id, result, curve, entry


def check_kept(sources: list[Path], targets: list[Path]) -> list[tuple[Path, Path]]:
    """The (source, target) copies still to make; refuses a target that differs from its source."""
    todo = []
    for source, target in zip(sources, targets):
        if target.is_file():
            if target.read_bytes() != source.read_bytes():
                raise PublishError(f"{target} already holds a different result; move it away by hand "
                                   f"if {source} is to replace it")
        else:
            todo.append((source, target))
    return todo


def board_state(entry: dict, env_id: str, boards: Path) -> bool:
    """True when the env's board already holds this very entry; refuses one of the same identity
    that differs (another run under the same agent, config, budget, seeds and commit)."""
    path = leaderboard.board_path(env_id, boards)
    if not path.is_file():
        return False
    try:
        board = leaderboard.load_yaml(path)
    except leaderboard.ValidationError as exc:
        raise PublishError(first_line(exc, type(exc).__name__)) from None
    mine = leaderboard.entry_identity(entry)
    for index, other in enumerate((board or {}).get("entries") or [], 1):
        if leaderboard.entry_identity(other) == mine:
            if dict(other, env=env_id) == dict(entry, env=env_id):
                return True
            raise PublishError(f"{path} entry {index} has this entry's identity but other scores; "
                               f"settle it by hand before publishing")
    return False


CHOICE_BEGIN, CHOICE_END = "<!-- choice:begin -->", "<!-- choice:end -->"
CHOICE_HEADING = "## Which agent, for which task"


def choice_section(tables_md: str) -> str:
    """The body of the report's choice section (the page gives it its own heading), without the
    envs' sections that follow it."""
    start = tables_md.find(CHOICE_HEADING)
    if start < 0:
        return ""
    start += len(CHOICE_HEADING)
    end = tables_md.find("\n## ", start)
    return tables_md[start:end if end >= 0 else len(tables_md)].strip()


def write_choice(page: Path, tables_md: str) -> bool:
    """Replace the block between the page's choice markers with the tables' choice section; False
    (nothing written) when the page has no such block."""
    if not page.is_file():
        return False
    text = page.read_text()
    begin, end = text.find(CHOICE_BEGIN), text.find(CHOICE_END)
    if begin < 0 or end < begin:
        return False
    block = f"{CHOICE_BEGIN}\n{choice_section(tables_md)}\n{CHOICE_END}"
    new = text[:begin] + block + text[end + len(CHOICE_END):]
    if new != text:
        write_text_atomic(page, new)
    return True


def write_tables(root: Path) -> None:
    """docs/results/tables.md, tables.json and the figures anew from every kept result, and the
    choice section of docs/results.md."""
    with contextlib.chdir(root):  # tables.json names its sources relative to the repository
        status = results_report.main([str(KEPT), "--markdown", "docs/results/tables.md",
                                      "--figures", "docs/figures/results", "--set-plan"])
    if status != 0:
        raise PublishError(f"harness.reference.report failed (exit {status}) on {root / KEPT}")
    page = root / "docs" / "results.md"
    if write_choice(page, (root / "docs" / "results" / "tables.md").read_text()):
        print(f"choice: {page}'s table of which agent for which task written anew")


def drop_replays(out: Path, agent: str, env_id: str, seeds: list[int], source=None) -> int:
    """Step 9: the replay buffers of the entry's seeds' checkpoints deleted; the bytes freed."""
    source = source if source is not None else RegistrySource()
    freed = 0
    for seed in seeds:
        checkpoint = Layout(out).seed_dir(agent, env_id, seed) / CHECKPOINT_DIR
        if checkpoint.is_dir():
            freed += source.drop_replay(agent, checkpoint)
    print(f"replay buffers dropped for seeds {', '.join(map(str, seeds))}: {freed / 2**30:.2f} GiB freed")
    return freed


def publish(out: Path, agent: str, env: str, root: Path, rollouts: bool = True, allow_resumed: bool = False,
            drop_replay: bool = False) -> int:
    env_id, result, curve, entry = read_result(out, agent, env)
    if not allow_resumed and (problem := resume_problem(entry)) is not None:
        raise PublishError(f"{problem}; or pass --allow-resumed to publish it as it is")
    kept = root / KEPT
    boards, docs = root / "leaderboards", root / "docs"
    copies = check_kept([result, curve], [kept / "results" / result.name, kept / "curves" / curve.name])
    if board_state(entry, env_id, boards):
        print(f"board: {leaderboard.board_path(env_id, boards)} already holds this entry")
    else:
        try:
            board = leaderboard.submit(result, boards)
        except leaderboard.ValidationError as exc:
            raise PublishError(first_line(exc, type(exc).__name__)) from None
        print(f"board: submitted to {board}")
    for source, target in copies:
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(source, target)
        print(f"kept: {target}")
    try:
        print(f"rendered {leaderboard.render(boards, docs)}")
    except leaderboard.ValidationError as exc:
        raise PublishError(str(exc).splitlines()[0]) from None
    write_tables(root)
    if rollouts:
        status = record_best_seed.main([str(out), agent, env_id, "--to", str(docs / "figures" / "results")])
        if status != 0:
            print(f"error: the video of {agent} on {env_id} was not recorded (exit {status}); "
                  f"everything else is published", file=sys.stderr)
            return 1
        status = reward_breakdown.main([str(out), agent, env_id, "--to", str(kept / "reward_breakdown")])
        if status != 0:
            print(f"error: the reward breakdown of {agent} on {env_id} failed (exit {status}); "
                  f"everything else is published", file=sys.stderr)
            return 1
        write_tables(root)  # again, with the new breakdown's table
    if drop_replay:
        try:
            drop_replays(out, agent, env_id, [int(seed) for seed in entry["seeds"]])
        except Exception as exc:  # noqa: BLE001 - a checkpoint that does not verify: named, nothing else lost
            print(f"error: the replay buffers were not dropped: {type(exc).__name__}: {exc}; everything else is "
                  "published", file=sys.stderr)
            return 1
    commit = str(entry["git_commit"])
    name = result.stem
    print("left to do by hand:")
    print(f"  the re-run check, from a clean worktree at {commit[:12]} (git worktree add --detach WT {commit[:12]}):")
    print(f"    python -m harness.reference.rerun {shown(kept / 'results' / result.name)} --code WT "
          f"--report {shown(kept / 'rerun' / (name + '.md'))}")
    print(f"  the {registry.get(env_id).paper_name} paragraph of docs/results.md, quoting docs/results/tables.json")
    carried = sorted((root / CARRIED).glob(f"*/{SEEDS_DIR}/{agent}/{result.stem.split('__', 1)[1]}"))
    if carried:  # the seeds carried from another machine are in the entry now
        print(f"  git rm -r {' '.join(shown(path) for path in carried)}")
    added = [kept / "results" / result.name, kept / "curves" / curve.name, docs / "figures",
             boards, docs / "leaderboards.md", docs / "results"]
    print(f"  git add {' '.join(shown(path) for path in added)}")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m harness.reference.publish", description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path, help="the harness --out folder of the run")
    parser.add_argument("agent", help="registry name of the agent (sac, dynsyn, sar, deprl)")
    parser.add_argument("env", help="env id, e.g. musclebench/MyoLegsWalk-v0")
    parser.add_argument("--root", type=Path, default=ROOT, help="the repository to publish into (default: this one)")
    parser.add_argument("--no-rollouts", "--no-video", dest="no_rollouts", action="store_true",
                        help="skip the best seed's video and reward breakdown (both need OUT's checkpoints)")
    parser.add_argument("--allow-resumed", action="store_true",
                        help="publish also an entry whose seed 0 resumed before its first re-run-checked point")
    parser.add_argument("--drop-replay", action="store_true",
                        help="last: delete the seeds' replay buffers (the policies stay; the seeds cannot be "
                             "trained further)")
    args = parser.parse_args(argv)
    try:
        return publish(args.out, args.agent, args.env, args.root, rollouts=not args.no_rollouts,
                       allow_resumed=args.allow_resumed, drop_replay=args.drop_replay)
    except PublishError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")  # offscreen rendering for the video, before mujoco loads
    sys.exit(main())
