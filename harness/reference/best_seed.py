"""A video of the best seed's final policy of a finished harness result.

    MUJOCO_GL=egl python -m harness.reference.best_seed OUT AGENT ENV_ID [--to DIR]

Reads ``OUT/results/<agent>__<Env>.yaml`` (written by ``python -m agents.evaluate``, e.g. through
``python -m harness.reference.set``), picks the seed with the highest final return, and records one
deterministic episode of that seed's final checkpoint on the result's first evaluation seed,
with the harness's own recorder (``harness.runner.record_video``: MP4 with an FFmpeg or PyAV
plugin, GIF otherwise). The file goes to ``OUT/videos/`` and, with ``--to``, is copied into DIR
(docs/figures/results for the reference set, docs/results.md). It prints the seed, its final
return and the file.
"""
from __future__ import annotations

import argparse
import os
import shutil
import sys
from pathlib import Path

from harness.spec import first_line


def best_seed(entry: dict) -> tuple[int, float]:
    """(seed, final return) of the seed with the highest final return; the first such on ties."""
    pairs = list(zip(entry["seeds"], entry["final_returns"]))
    seed, value = max(pairs, key=lambda pair: pair[1])
    return int(seed), float(value)


class ResultError(Exception):
    """A finished result that cannot be read; the message is one line."""


def finished_result(out: Path, agent: str, env: str) -> tuple[str, Path, dict]:
    """(canonical env id, result file, validated entry) of a finished harness run in ``out``."""
    from harness.spec import Layout
    from musclebench import registry
    from musclebench.leaderboard import ValidationError, load_yaml, validate_entry

    try:
        env_id = registry.get(env).id
    except (KeyError, ValueError) as exc:
        raise ResultError(str(exc).strip("'\"")) from None
    result = Layout(out).result(agent, env_id)
    if not result.is_file():
        raise ResultError(f"no result {result}: the run has not finished (or OUT is not its --out folder)")
    try:
        entry = load_yaml(result)
        problems = validate_entry(entry)
    except ValidationError as exc:
        raise ResultError(first_line(exc, type(exc).__name__)) from None
    if problems:
        raise ResultError(f"{result}: {problems[0]}")
    return env_id, result, entry


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m harness.reference.best_seed", description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path, help="the harness --out folder of the result")
    parser.add_argument("agent", help="registry name of the agent (sac, dynsyn, sar, deprl)")
    parser.add_argument("env", help="env id, e.g. musclebench/MyoHandReorient100-v0")
    parser.add_argument("--to", type=Path, help="also copy the video into this folder")
    args = parser.parse_args(argv)
    from harness.runner import record_video
    from harness.sources import RegistrySource
    from harness.spec import RunSpec

    try:
        env_id, result, entry = finished_result(args.out, args.agent, args.env)
    except ResultError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    seed, final = best_seed(entry)
    protocol = entry["protocol"]
    spec = RunSpec(agent=args.agent, env_ids=(env_id,), steps=int(entry["steps"]), seeds=(seed,),
                   eval_every=int(protocol["eval_every"]), eval_episodes=int(protocol["eval_episodes"]), out=args.out)
    print(f"{args.agent} on {env_id}: best seed {seed} (final return {final:.2f}); recording one episode")
    video = record_video(spec, env_id, RegistrySource())
    if video is None:
        return 1
    if args.to is not None:
        args.to.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(video, args.to / video.name)
        video = args.to / video.name
    print(f"wrote {video}")
    return 0


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")  # offscreen rendering on a headless machine, before mujoco loads
    sys.exit(main())
