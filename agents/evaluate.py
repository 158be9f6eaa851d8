"""Train, evaluate and score an agent: ``python -m agents.evaluate AGENT [options]``.

With no options the harness runs its embedded default, a few minutes on a laptop CPU that
goes through the whole path (train, evaluate, write, plot)::

    python -m agents.evaluate dynsyn
    # = --env musclebench/MyoLegsWalk-v0 --steps 2000 --seeds 2 --n-envs 4
    #   --eval-every 1000 --eval-episodes 2 --out results

Outputs in ``--out``: ``results/<agent>__<Env>.yaml`` (a leaderboard entry, see
``musclebench.leaderboard``), ``curves/<agent>__<Env>.csv``, ``figures/<Env>.png`` (every agent
in the folder, mean ± SD across seeds), ``runs/<agent>/<Env>/seed_<k>/`` (checkpoint, curve
so far, TensorBoard logs) and, with ``--video``, ``videos/``. Exit status: 0 on success,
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

DEFAULTS = {
    "env": ["musclebench/MyoLegsWalk-v0"],
    "steps": 2000,
    "seeds": 2,
    "n_envs": 4,
    "eval_every": 1000,
    "eval_episodes": 2,
    "out": "results",
}


def _seed_list(text: str) -> list[int]:
    try:
        seeds = [int(part) for part in text.split(",") if part.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"--seed-list must be integers separated by commas, got {text!r}") from None
    if not seeds:
        raise argparse.ArgumentTypeError("--seed-list is empty")
    return seeds


def _override(text: str) -> tuple[str, object]:
    key, sep, value = text.partition("=")
    if not sep or not key:
        raise argparse.ArgumentTypeError(f"--set expects KEY=VALUE, got {text!r}")
    return key.strip(), yaml.safe_load(value)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m agents.evaluate", description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="Defaults (the embedded smoke run): " + ", ".join(f"{k}={v}" for k, v in DEFAULTS.items()))
    parser.add_argument("agent", help="sac, dynsyn, sar (any name in agents.registry.AGENTS)")
    parser.add_argument("--env", action="append", default=None, metavar="ID",
                        help="environment id, repeatable (default: %(default)s -> MyoLegsWalk)")
    parser.add_argument("--steps", type=int, default=DEFAULTS["steps"],
                        help="training budget per seed in env steps (summed over parallel envs)")
    seeds = parser.add_mutually_exclusive_group()
    seeds.add_argument("--seeds", type=int, default=None, metavar="K", help="seeds 0..K-1")
    seeds.add_argument("--seed-list", type=_seed_list, default=None, metavar="0,1,2", help="explicit seeds")
    parser.add_argument("--eval-every", type=int, default=DEFAULTS["eval_every"], metavar="M")
    parser.add_argument("--eval-episodes", type=int, default=DEFAULTS["eval_episodes"], metavar="E")
    parser.add_argument("--n-envs", type=int, default=DEFAULTS["n_envs"],
                        help="parallel training envs (0: the agent's config value)")
    parser.add_argument("--set", type=_override, action="append", default=[], metavar="KEY=VALUE",
                        help="agent config override (value parsed as YAML), repeatable")
    parser.add_argument("--out", type=Path, default=Path(DEFAULTS["out"]))
    parser.add_argument("--backend", choices=("local", "ray"), default="local")
    parser.add_argument("--address", default=None, help="Ray cluster address (default: start a local instance)")
    parser.add_argument("--resume", action="store_true", help="continue the run in --out from its checkpoints")
    parser.add_argument("--video", action="store_true", help="write a video of the final policy")
    parser.add_argument("--notes", default=None, help="free text stored in the result entry")
    parser.add_argument("--no-progress", action="store_true", help="no progress bars")
    return parser


def main(argv: Sequence[str] | None = None, *, source=None) -> int:
    """The command line; ``source`` replaces ``agents.registry`` (tests)."""
    args = build_parser().parse_args(argv)
    from agents.harness import HarnessError, RunSpec, run

    seeds = args.seed_list or list(range(args.seeds if args.seeds is not None else DEFAULTS["seeds"]))
    spec = RunSpec(
        agent=args.agent,
        env_ids=tuple(args.env or DEFAULTS["env"]),
        steps=args.steps,
        seeds=tuple(seeds),
        eval_every=args.eval_every,
        eval_episodes=args.eval_episodes,
        out=args.out,
        n_envs=args.n_envs or None,
        config_overrides=dict(args.set),
        backend=args.backend,
        address=args.address,
        resume=args.resume,
        video=args.video,
        progress_bar=not args.no_progress,
        notes=args.notes,
    )
    try:
        report = run(spec, source)
    except HarnessError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"\ninterrupted: every finished evaluation is checkpointed in {args.out}/runs; "
              "rerun the same command with --resume to continue", file=sys.stderr)
        return 130
    for env_id, entry in report.entries.items():
        print(f"{spec.agent} on {env_id}: final return {entry['mean']:.2f} ± {entry['std']:.2f} "
              f"over seeds {entry['seeds']} after {entry['steps']} steps; "
              f"{entry['steps_per_second']:.0f} steps/s per seed, {entry['wall_seconds']:.0f} s in seeds")
    for path in report.result_paths:
        print(f"wrote {path}")
    for path in report.videos:
        print(f"wrote {path}")
    print(f"harness wall time {report.wall_seconds:.1f} s")
    if report.failures:
        print(f"{len(report.failures)} seed(s) failed ("
              + ", ".join(f"seed {f.seed} on {f.env_id}" for f in report.failures) + "); the others are kept: rerun with --resume "
              "to retry the failed ones", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
