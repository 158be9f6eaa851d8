"""Train, evaluate and score an agent: ``python -m agents.evaluate AGENT [options]``.

With no options the harness runs its embedded default, a few minutes on a laptop CPU that
goes through the whole path (train, evaluate, write, plot)::

    python -m agents.evaluate dynsyn
    # = --env musclebench/MyoLegsWalk-v0 --steps 2000 --seeds 2 --n-envs 4
    #   --eval-every 1000 --eval-episodes 2 --out musclebench-runs

The default is a smoke run: 2000 training steps per seed, where the paper trains 3e6 (the
summary and the figure's title say so). Outputs in ``--out``, all listed by the summary:
``<out>/results/<agent>__<Env>.yaml`` (a leaderboard entry, see ``musclebench.leaderboard``),
``curves/<agent>__<Env>.csv``, ``figures/<Env>.png`` (every agent in the folder, mean ± SD
across seeds), ``runs/<agent>/<Env>/seed_<k>/`` (checkpoint, curve so far, TensorBoard logs)
and, with ``--video``, ``videos/``. Exit status: 0 on success,
2 for a request that cannot run (nothing written), 1 when a seed failed, 130 when interrupted.
"""
from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from pathlib import Path

# Offscreen rendering for --video on a headless Linux machine; must precede importing mujoco.
if sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
    os.environ.setdefault("MUJOCO_GL", "egl")

import yaml  # noqa: E402

from harness.sources import AgentSource  # noqa: E402
from harness.spec import DEFAULTS, first_line  # noqa: E402


VIDEO_STEPS = 500
"""Longest episode the --video recording renders."""

# Failures a retry cannot fix: the request, the configuration or the installation is wrong.
PERMANENT_ERRORS = frozenset({
    "KeyError", "ValueError", "TypeError", "FileNotFoundError", "ImportError", "ModuleNotFoundError",
    "AssetNotFoundError", "AssetChecksumError", "UnknownAssetError", "UnknownEnvironmentError",
    "HarnessError", "ValidationError",
})


def _seed_list(text: str) -> list[int]:
    try:
        seeds = [int(part) for part in text.split(",") if part.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"--seed-list must be integers separated by commas, got {text!r}") from None
    if not seeds:
        raise argparse.ArgumentTypeError("--seed-list is empty")
    return seeds


def _key_value(flag: str):
    def parse(text: str) -> tuple[str, object]:
        key, sep, value = text.partition("=")
        if not sep or not key.strip():
            raise argparse.ArgumentTypeError(f"{flag} expects KEY=VALUE, got {text!r}")
        try:
            return key.strip(), yaml.safe_load(value)
        except yaml.YAMLError as exc:
            problem = first_line(exc, type(exc).__name__)
            raise argparse.ArgumentTypeError(f"{flag} {key.strip()}: the value {value!r} is not YAML ({problem})") from None
    return parse


_override = _key_value("--set")
_env_option = _key_value("--env-set")


def _check_env_options(env_ids: Sequence[str], options: dict) -> str | None:
    """The error of an --env-set option an env does not take (or a value it refuses), else None.

    Each env is built once with the options: the constructor checks names and values, so a seed
    cannot fail on them after the run has started."""
    if not options:
        return None
    import gymnasium

    import musclebench  # noqa: F401  (registers the ids)

    for env_id in env_ids:
        try:
            gymnasium.make(env_id, **options).close()
        except (TypeError, ValueError, KeyError) as exc:
            return f"--env-set on {env_id}: {first_line(exc, type(exc).__name__)}"
    return None


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m agents.evaluate", description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="Defaults (the embedded smoke run): " + ", ".join(f"{k}={v}" for k, v in DEFAULTS.items()))
    parser.add_argument("agent", help="sac, dynsyn, sar or deprl (any name in agents.registry.AGENTS)")
    parser.add_argument("--env", action="append", default=None, metavar="ID",
                        help=f"environment id, repeatable (default: {DEFAULTS['env'][0]})")
    parser.add_argument("--steps", type=int, default=DEFAULTS["steps"],
                        help="training budget per seed in env steps, summed over parallel envs (default "
                             "%(default)s: a smoke run; the paper trains 3e6, FullBody 5e7, Ostrich 5e6)")
    seeds = parser.add_mutually_exclusive_group()
    seeds.add_argument("--seeds", type=int, default=None, metavar="K", help=f"seeds 0..K-1 (default {DEFAULTS['seeds']})")
    seeds.add_argument("--seed-list", type=_seed_list, default=None, metavar="0,1,2", help="explicit seeds")
    parser.add_argument("--eval-every", type=int, default=DEFAULTS["eval_every"], metavar="M",
                        help="training steps between evaluations of the deterministic policy (default %(default)s)")
    parser.add_argument("--eval-episodes", type=int, default=DEFAULTS["eval_episodes"], metavar="E",
                        help="episodes per evaluation, on the fixed seeds 10000.. (default %(default)s)")
    parser.add_argument("--n-envs", type=int, default=DEFAULTS["n_envs"],
                        help="parallel training envs (default %(default)s; 0: the agent's config value, 80 as the paper)")
    parser.add_argument("--env-set", type=_env_option, action="append", default=[], metavar="KEY=VALUE",
                        help="env constructor option for training and evaluation (value parsed as YAML; "
                             "e.g. start=stand), repeatable; recorded in the entry's env_config")
    parser.add_argument("--set", type=_override, action="append", default=[], metavar="KEY=VALUE",
                        help="agent config override (value parsed as YAML), repeatable")
    parser.add_argument("--out", type=Path, default=Path(DEFAULTS["out"]),
                        help="output folder: results/, curves/, figures/, runs/ (and videos/) inside it "
                             "(default %(default)s)")
    parser.add_argument("--backend", choices=("local", "ray"), default="local",
                        help="local: the seeds one after another in this process (default); ray: one Ray task per seed")
    parser.add_argument("--address", default=None, help="Ray cluster address (default: start a local instance)")
    parser.add_argument("--resume", action="store_true", help="continue the run in --out from its checkpoints")
    parser.add_argument("--video", action="store_true",
                        help="write a video of the first seed's final policy (one episode of up to "
                             f"{VIDEO_STEPS} steps, rendered offscreen; progress shown)")
    parser.add_argument("--notes", default=None, help="free text stored in the result entry")
    parser.add_argument("--no-progress", action="store_true", help="no progress bars")
    return parser


def retry_can_help(error: str) -> bool:
    """Whether rerunning a failed seed may succeed: not for a wrong request, config or installation."""
    return error.split(":", 1)[0].strip() not in PERMANENT_ERRORS


class _VideoProgress(AgentSource):
    """An agent source whose loaded agents advance a progress bar at every ``predict``."""

    def __init__(self, source: AgentSource, bar):
        self._source, self._bar = source, bar

    def names(self):
        return self._source.names()

    def make(self, *args, **kwargs):
        return self._source.make(*args, **kwargs)

    def load(self, name, directory):
        return _TickingAgent(self._source.load(name, directory), self._bar)

    def load_policy(self, name, directory):
        return _TickingAgent(self._source.load_policy(name, directory), self._bar)


class _TickingAgent:
    """What the video plays: the agent's ``predict``, one bar step each, and its ``close``."""

    def __init__(self, agent, bar):
        self._agent, self._bar = agent, bar

    def predict(self, *args, **kwargs):
        self._bar.update(1)
        return self._agent.predict(*args, **kwargs)

    def close(self):
        self._agent.close()


def _record_videos(spec, env_ids, source, progress: bool) -> list[Path]:
    import dataclasses

    from tqdm.auto import tqdm

    from harness.runner import record_video

    videos = []
    for env_id in env_ids:
        print(f"recording the video of {spec.agent} on {env_id}: one episode of up to {VIDEO_STEPS} steps, "
              "rendered offscreen", file=sys.stderr)
        with tqdm(total=VIDEO_STEPS, desc="video", unit="step", disable=not progress, file=sys.stderr) as bar:
            path = record_video(dataclasses.replace(spec, env_ids=(env_id,)), env_id,
                                _VideoProgress(source, bar), max_steps=VIDEO_STEPS)
        if path is not None:
            videos.append(path)
    return videos


def submit_hint(steps: int) -> str:
    """What the run summary says of a result entry: how to put it on a board. The shipped boards
    take no entry under MIN_BOARD_STEPS steps per seed (a smoke run); a folder of one's own does."""
    from musclebench.leaderboard import MIN_BOARD_STEPS

    if steps < MIN_BOARD_STEPS:
        return (f"result entry ({steps:,} steps per seed: the shipped boards take {MIN_BOARD_STEPS:,} or more; "
                "a boards folder of your own takes it: python -m musclebench.leaderboard --boards DIR submit FILE)")
    return "result entry (a leaderboard entry: python -m musclebench.leaderboard submit FILE)"


def _written_files(spec, report, videos: list[Path]) -> list[tuple[Path, str]]:
    """(path, what it is) of every file this invocation wrote or updated, in the out folder."""
    from harness.spec import Layout

    layout = Layout(spec.out)
    files = []
    for env_id, entry in report.entries.items():
        files += [
            (layout.result(spec.agent, env_id), submit_hint(int(entry["steps"]))),
            (layout.curve_csv(spec.agent, env_id), "learning curve: step, mean, SD and each seed"),
            (layout.figure(env_id), "figure: every agent of this folder on the task, mean ± SD over seeds"),
        ]
    files += [(path, "video of the final policy") for path in videos]
    for env_id in dict.fromkeys(spec.env_ids):
        files.append((layout.run_dir(spec.agent, env_id), "per-seed checkpoints, curves so far, TensorBoard logs"))
    return files


def main(argv: Sequence[str] | None = None, *, source=None) -> int:
    """The command line; ``source`` replaces the reference agents (:class:`harness.sources.RegistrySource`)."""
    args = build_parser().parse_args(argv)
    from harness.results import run_kind
    from harness.runner import run
    from harness.sources import RegistrySource
    from harness.spec import HarnessError, RunSpec

    seeds = args.seed_list or list(range(args.seeds if args.seeds is not None else DEFAULTS["seeds"]))
    env_ids = tuple(args.env or DEFAULTS["env"])
    overrides = dict(args.set)
    source = source or RegistrySource()  # the one place the reference agents are chosen
    env_options = dict(args.env_set)
    problem = _check_env_options(env_ids, env_options)  # the --set values: in run(), with the other checks
    if problem:
        print(f"error: {problem} (nothing was run or written)", file=sys.stderr)
        return 2
    spec = RunSpec(
        agent=args.agent,
        env_ids=env_ids,
        steps=args.steps,
        seeds=tuple(seeds),
        eval_every=args.eval_every,
        eval_episodes=args.eval_episodes,
        out=args.out,
        n_envs=args.n_envs or None,
        config_overrides=overrides,
        env_options=env_options,
        backend=args.backend,
        address=args.address,
        resume=args.resume,
        progress_bar=not args.no_progress,
        notes=args.notes,
    )
    try:
        report = run(spec, source)
        videos = _record_videos(spec, list(report.entries), source, not args.no_progress) if args.video else []
    except HarnessError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"\ninterrupted: every finished evaluation is checkpointed in {args.out}/runs; "
              "rerun the same command with --resume to continue", file=sys.stderr)
        return 130
    for env_id, entry in report.entries.items():
        print(f"{spec.agent} on {env_id}: final return {entry['mean']:.2f} ± {entry['std']:.2f} (SD over seeds) "
              f"over seeds {entry['seeds']} after {entry['steps']} steps; "
              f"{entry['steps_per_second']:.0f} steps/s per seed, {entry['wall_seconds']:.0f} s in seeds")
        budget = report.resolved[env_id].paper_budget
        kind = run_kind(int(entry["steps"]), budget)
        if kind:
            paper = f" of the paper's {budget:,}" if budget else ""
            print(f"  this is a {kind}: {int(entry['steps']):,}{paper} training steps per seed, so the return says "
                  "little about the agent")
            if budget:
                print(paper_protocol_hint(spec.agent, env_id, budget, float(entry["steps_per_second"]), int(entry["steps"])))
    files = _written_files(spec, report, videos)
    if files:
        print(f"files written in {spec.out}/ (--out):")
        width = max(len(str(path.relative_to(spec.out))) for path, _ in files)
        for path, what in files:
            shown = str(path.relative_to(spec.out)) + ("/" if path.is_dir() else "")
            print(f"  {shown:<{width + 1}}  {what}")
    print(f"harness wall time {report.wall_seconds:.1f} s")
    if report.failures:
        described = ", ".join(f"seed {f.seed} on {f.env_id}" for f in report.failures)
        retryable = [f for f in report.failures if retry_can_help(f.error)]
        if retryable:
            hint = "the others are kept: rerun with --resume to retry the failed ones"
        else:
            hint = ("the others are kept; a retry would fail the same way: fix the cause in the error above; "
                    "if the fix is in the code, the env or a file, rerun with --resume; if it changes the "
                    "command's settings (--set, --env-set, --steps, ...), --resume refuses them: choose another --out")
        print(f"{len(report.failures)} seed(s) failed ({described}); {hint}", file=sys.stderr)
        return 1
    return 0


PACE_MIN_STEPS = 20_000
"""Steps a run needs before its pace says anything about a long one (start-up and evaluations dominate below)."""


def paper_protocol_hint(agent: str, env_id: str, budget: int, steps_per_second: float, steps: int | None = None) -> str:
    """The command of the paper's protocol for this (agent, env), with the time it would take at this run's pace.

    The protocol is the reference set's (docs/harness.md): the config's envs (80, Table A.3),
    30 evaluation points, 5 episodes each, 3 seeds. Only ``--steps`` changed would keep the smoke
    run's 4 envs and its evaluation every 1,000 steps.
    """
    every = max(budget // 30, 1)
    command = (f"python -m agents.evaluate {agent} --env {env_id} --steps {budget} --n-envs 0 "
               f"--eval-every {every} --eval-episodes 5 --seeds 3")
    pace = ("; a run this short times mostly its start-up, so see docs/figures/training/bench_training.md "
            "for measured paper-config rates")
    if steps_per_second > 0 and (steps is None or steps >= PACE_MIN_STEPS):
        hours = budget / steps_per_second / 3600
        pace = (f"; at this run's {steps_per_second:.0f} steps/s that is about {hours:.1f} h per seed "
                "(the config's 80 envs run faster than a smoke run's 4)")
    return f"  the paper's protocol (--n-envs 0: the config's 80 envs): {command}{pace}"


if __name__ == "__main__":
    sys.exit(main())
