"""The reference set's runs, and the state of its out folder.

The table of runs (:data:`REFERENCE_SET`, the paper's budgets; ``harness.reference.set`` drives
them, its docstring draws the table), the ``agents.evaluate`` command of each, and what an out
folder says of them: a run's state (new, started, done), its seeds' progress and the hours left,
a seed set aside to be trained again, the commit the folder was started at, and the commit each
finished entry records.
"""
from __future__ import annotations

import dataclasses
import json
import time
from collections.abc import Sequence
from pathlib import Path

from harness.reference.checkout import RequestError

SEEDS = (0, 1, 2)
STATE_FILE = "reference_set.json"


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


def run_paths(out: Path, run: Run) -> tuple[Path, Path]:
    """(the run's result entry, its folder of seeds) under the set's out folder."""
    name = run.name.split("/")[0]
    return out / "results" / f"{run.agent}__{name}.yaml", out / "runs" / run.agent / name


def status(out: Path, run: Run) -> str:
    """``done`` (the result entry of this run is written), ``started`` or ``new``."""
    result, run_dir = run_paths(out, run)
    if result.is_file():
        from musclebench.leaderboard import load_yaml

        entry = load_yaml(result)
        if entry.get("steps") == run.steps and entry.get("seeds") == list(SEEDS):
            return "done"
    return "started" if run_dir.exists() else "new"


def seed_record(out: Path, run: Run, seed: int) -> dict | None:
    """A seed's ``progress.json``, or None when it has none that reads."""
    _, run_dir = run_paths(out, run)
    try:
        record = json.loads((run_dir / f"seed_{seed}" / "progress.json").read_text())
    except (OSError, ValueError):
        return None
    return record if isinstance(record, dict) and isinstance(record.get("curve"), list) else None


def last_step(record: dict | None) -> int:
    """The step of a seed's last evaluation; 0 without one, or for a record that does not read."""
    try:
        return int(record["curve"][-1]["step"]) if record and record["curve"] else 0
    except (ValueError, KeyError, TypeError, IndexError):
        return 0


def finished_seeds(out: Path, run: Run) -> list[int]:
    """The seeds whose last evaluation is at the run's budget."""
    return [seed for seed in SEEDS if last_step(seed_record(out, run, seed)) >= run.steps]


def seed_progress(out: Path, run: Run) -> list[str]:
    """One line per seed: the step and return of its last evaluation (``progress.json``)."""
    lines = []
    for seed in SEEDS:
        record = seed_record(out, run, seed)
        if record is None:
            lines.append(f"seed {seed}: not started")
            continue
        curve = record["curve"]
        if not curve:
            lines.append(f"seed {seed}: no evaluation yet")
            continue
        try:
            last = curve[-1]
            step, score = int(last["step"]), sum(map(float, last["returns"])) / len(last["returns"])
        except (ValueError, KeyError, TypeError, ZeroDivisionError):
            lines.append(f"seed {seed}: its progress.json does not read as a curve")
            continue
        lines.append(f"seed {seed}: step {step:,} of {run.steps:,} ({100 * step / run.steps:.0f} %), "
                     f"return {score:.2f}")
    return lines


def totals(out: Path, run: Run) -> tuple[int, float, int]:
    """(steps evaluated over the seeds, their ``wall_seconds``, their ``trained_steps``)."""
    done, seconds, trained = 0, 0.0, 0
    for seed in SEEDS:
        record = seed_record(out, run, seed)
        step = last_step(record)
        try:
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
    done, seconds, trained = totals(out, run)
    left = len(SEEDS) * run.steps - done
    if since is not None and done > since[1]:
        elapsed = time.monotonic() - since[0]
        return left * elapsed / (done - since[1]) / 3600, "at this session's pace"
    if trained <= 0:
        return None
    return left * seconds / trained / 3600, "at the recorded pace"


def selection_line(out: Path, runs: Sequence[Run]) -> str:
    """How far the selected runs are: their finished seeds, and the wall hours the rest needs at
    the out folder's recorded pace (every seed record of the set in ``out``: wall seconds per
    trained step, setup and evaluations included). Envs and agents differ in cost, so this is
    the folder's average, not a per-run forecast (:func:`hours_left` gives that once a run has a pace)."""
    finished = sum(len(finished_seeds(out, run)) for run in runs)
    left = sum(len(SEEDS) * run.steps - totals(out, run)[0] for run in runs)
    recorded = [totals(out, run) for run in REFERENCE_SET]
    seconds, trained = sum(r[1] for r in recorded), sum(r[2] for r in recorded)
    line = f"the selection: {finished} of {len(SEEDS) * len(runs)} seeds finished, {left:,} steps to go"
    if trained <= 0 or left <= 0:
        return line
    return (f"{line}, about {left * seconds / trained / 3600:.1f} h at the folder's recorded pace "
            f"({1e5 * seconds / trained:.0f} s per 1e5 steps)")


REPLAY_MARGIN = 1.05  # the terminal observations, the two kept checkpoints' unshared chunks


def replay_bytes(run: Run) -> int:
    """What one seed's final checkpoint holds at the run's budget: the compact replay buffer
    stores per step the observation and the action (float32) and a few flags (measured: 6.7 GiB
    for a Legs-Walk seed at 3e6 steps, where this gives 6.6 before the margin)."""
    from musclebench import registry

    entry = registry.get(run.env)
    return int(run.steps * (4 * (int(entry.observation_size) + int(entry.n_muscles)) + 16) * REPLAY_MARGIN)


def _held_bytes(folder: Path) -> int:
    """The bytes of the files under ``folder``, each inode once (checkpoints share chunks by hardlinks)."""
    seen, total = set(), 0
    for path in folder.rglob("*") if folder.is_dir() else ():
        try:
            stat = path.stat(follow_symlinks=False)
        except OSError:
            continue
        if path.is_file() and not path.is_symlink() and (stat.st_dev, stat.st_ino) not in seen:
            seen.add((stat.st_dev, stat.st_ino))
            total += stat.st_size
    return total


def disk_needed(out: Path, run: Run) -> int:
    """The bytes the run's unfinished seeds will still write into their checkpoints."""
    _, run_dir = run_paths(out, run)
    needed = 0
    for seed in set(SEEDS) - set(finished_seeds(out, run)):
        needed += max(0, replay_bytes(run) - _held_bytes(run_dir / f"seed_{seed}" / "checkpoint"))
    return needed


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

    result, run_dir = run_paths(out, run)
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

    result, _ = run_paths(out, run)
    entry = load_yaml(result)
    if entry.get("git_commit") != commit or entry.get("git_dirty"):
        raise RuntimeError(f"{result} records commit {entry.get('git_commit')} (dirty: {entry.get('git_dirty')}), "
                           f"not this tree's {commit}: the run imported another checkout's code")

