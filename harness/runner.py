"""Run a :class:`RunSpec`: check the request, run every (env, seed) on a backend, write results.

Backends differ only in where :func:`harness.protocol.run_seed` runs: ``local`` runs
the seeds one after another in this process; ``ray`` submits one task per (env, seed) to a
local Ray instance (``ray.init(num_cpus=2, include_dashboard=False)``) or to the cluster at
``address``. Tasks return their records to this process, which alone writes the result
entries, CSVs and figures, so the out folder looks the same for both. A failed seed is
reported with its env and seed; the other seeds still finish and are kept for ``--resume``.
"""
from __future__ import annotations

import contextlib
import dataclasses
import json
import os
import sys
import time
import traceback
from pathlib import Path
from typing import Any

from musclebench import registry

from harness.machine import resume_refusal
from harness.protocol import _jsonable, check_finite, folder_lock, run_seed, write_json_atomic
from harness.sources import AgentSource
from harness.spec import (CHECKPOINT_DIR, PROGRESS_FILE, RUN_FILE, HarnessError, Layout, ResolvedConfig, RunSpec,
                          first_line, saved_seed_field)


@dataclasses.dataclass
class SeedFailure:
    env_id: str
    seed: int
    error: str
    details: str = ""

    def __str__(self) -> str:
        return f"seed {self.seed} on {self.env_id} failed: {self.error}"


@dataclasses.dataclass
class RunReport:
    entries: dict[str, dict[str, Any]]  # env id -> result entry
    failures: list[SeedFailure]
    result_paths: list[Path]
    wall_seconds: float
    resolved: dict[str, ResolvedConfig]  # env id -> what the source made of the overrides

    @property
    def ok(self) -> bool:
        return not self.failures


# ------------------------------------------------------------------------------- checking


def prepare(spec: RunSpec, source: AgentSource) -> tuple[RunSpec, dict[str, ResolvedConfig]]:
    """Check the request before anything is written; returns the spec with canonical env ids
    and, per env, what the source makes of its overrides (:func:`resolve_config`).

    Raises:
        HarnessError: unknown agent or env, a ``--set`` key or value the agent refuses, a
            budget below one evaluation interval or one the agent cannot split, or an out
            folder holding this agent's results for an env without ``resume`` (or with a
            resume whose settings differ).
    """
    if not isinstance(source, AgentSource):  # an older duck-typed source would fail mid-run instead
        raise TypeError(f"the agent source must subclass harness.sources.AgentSource (docs/agent_api.md), "
                        f"got {type(source).__name__}")
    known = source.names()
    if spec.agent not in known:
        raise HarnessError(f"unknown agent {spec.agent!r}; known agents: {', '.join(known)}")
    env_ids = []
    for env_id in spec.env_ids:
        try:
            env_ids.append(registry.get(env_id).id)
        except registry.UnknownEnvironmentError as exc:
            raise HarnessError(str(exc)) from None
    if len(set(env_ids)) != len(env_ids):
        raise HarnessError(f"an environment is listed twice: {', '.join(spec.env_ids)}")
    spec = dataclasses.replace(spec, env_ids=tuple(env_ids))
    if spec.eval_every <= 0 or spec.eval_episodes <= 0:
        raise HarnessError(f"--eval-every and --eval-episodes must be positive, got "
                           f"{spec.eval_every} and {spec.eval_episodes}")
    if spec.steps < spec.eval_every:
        raise HarnessError(f"the budget of {spec.steps} steps is smaller than one evaluation interval "
                           f"({spec.eval_every}); raise --steps or lower --eval-every")
    if not spec.seeds:
        raise HarnessError("no seeds given")
    if len(set(spec.seeds)) != len(spec.seeds):
        raise HarnessError(f"a seed is listed twice: {list(spec.seeds)}")
    if spec.n_envs is not None and spec.n_envs <= 0:
        raise HarnessError(f"--n-envs must be positive, got {spec.n_envs}")
    problem = _recordable_problem(spec)
    if problem:  # what the result entry could not record: refused before the work, not after it
        raise HarnessError(f"{problem}; nothing was run or written")
    # a --set the agent refuses, a play phase that does not fit the budget: before anything runs
    resolved = {env_id: resolve_config(spec, env_id, source) for env_id in spec.env_ids}
    if spec.backend not in ("local", "ray"):
        raise HarnessError(f"unknown backend {spec.backend!r}; use local or ray")
    if spec.out.exists() and not spec.out.is_dir():
        raise HarnessError(f"--out {spec.out} exists and is not a folder")
    layout = Layout(spec.out)
    for env_id in spec.env_ids:
        run_dir, result = layout.run_dir(spec.agent, env_id), layout.result(spec.agent, env_id)
        if not (run_dir.exists() or result.exists()):
            continue
        if not spec.resume:
            raise HarnessError(
                f"{spec.out} already holds results of {spec.agent} on {env_id} "
                f"({result if result.exists() else run_dir}); pass --resume to continue that run, "
                "or choose another --out")
        manifest = run_dir / RUN_FILE
        if manifest.is_file():
            previous = json.loads(manifest.read_text())
            mine = spec.fingerprint(env_id)
            differing = [k for k in mine if k != "steps" and previous.get(k) != mine[k]]
            if differing:
                raise HarnessError(
                    f"--resume: the run in {run_dir} used different settings ("
                    + "; ".join(f"{k}: was {previous.get(k)!r}, now {mine[k]!r}" for k in differing)
                    + "); rerun with the same options or choose another --out")
            if spec.steps < previous["steps"]:
                raise HarnessError(f"--resume: --steps {spec.steps} is below the run's budget "
                                   f"{previous['steps']}; a budget can only grow")
        for seed in spec.seeds:
            progress_path = layout.seed_dir(spec.agent, env_id, seed) / PROGRESS_FILE
            if (refusal := resume_refusal(saved_seed_field(progress_path, "code"), f"seed {seed} of {spec.agent} on {env_id} "
                                          f"in {run_dir}", "choose another --out")):
                raise HarnessError(f"--resume: {refusal}")
    return spec, resolved


def resolve_config(spec: RunSpec, env_id: str, source: AgentSource) -> ResolvedConfig:
    """What the source makes of the run's ``--set`` overrides on ``env_id``, asked once per run.

    The run's budget is the training length: the source's ``budget_overrides`` makes ``steps``
    the learning-rate schedule's span and the replay buffer's bound (both in the config hash);
    the training envs take the ``--env-set`` options the evaluation env takes.

    Raises:
        HarnessError: a ``--set`` key or value the agent refuses (``check_overrides``), or a
            budget it cannot take (``budget_overrides`` raised ``ValueError``).
    """
    overrides = dict(spec.config_overrides)
    if overrides and (problem := source.check_overrides(spec.agent, env_id, dict(overrides))):
        raise HarnessError(f"--set: {problem}; nothing was run or written")
    try:
        made_with = source.budget_overrides(spec.agent, env_id, int(spec.steps), dict(overrides))
    except ValueError as exc:
        raise HarnessError(str(exc)) from None
    if spec.env_options:
        made_with = {**made_with, "env_options": dict(spec.env_options)}
    try:
        built = source.config(spec.agent, env_id, dict(made_with), spec.n_envs)
    except (KeyError, TypeError, ValueError) as exc:
        message = exc.args[0] if isinstance(exc, KeyError) and exc.args else exc  # KeyError's str quotes it
        raise HarnessError(f"--set: {first_line(message, type(exc).__name__)}; nothing was run or written") from None
    config, config_hash = (None, None) if built is None else (_jsonable(built[0]), str(built[1]))
    return ResolvedConfig(overrides=made_with, variant=source.variant(spec.agent, env_id, dict(overrides)),
                          paper_budget=source.paper_budget(spec.agent, env_id), config=config,
                          config_hash=config_hash)


MAX_SEED = 2**31 - 1
"""The largest seed: NumPy's legacy seeding takes at most 2**32 - 1, and the seeds derived from a
run's seed (one per env, per evaluation) must stay below it."""


def _recordable_problem(spec: RunSpec) -> str | None:
    """Why the run's result entry could not be written (the leaderboard schema's bounds on
    steps, seeds and notes), or None."""
    from musclebench.leaderboard.schema import MAX_NOTES_CHARS, MAX_STEPS
    from musclebench.leaderboard.validate import _text_problem

    if not 0 < spec.steps <= MAX_STEPS:
        return f"--steps must be positive and at most {MAX_STEPS:.0e} (what a result entry records), got {spec.steps}"
    bad = [seed for seed in spec.seeds if not 0 <= seed <= MAX_SEED]
    if bad:
        return f"seeds must be integers from 0 to {MAX_SEED}, got {bad[:3]}"
    if spec.notes is not None and (problem := _text_problem(spec.notes, MAX_NOTES_CHARS)):
        return f"--notes {problem}"
    return None


# -------------------------------------------------------------------------------- running


def run(spec: RunSpec, source: AgentSource) -> RunReport:
    """Check, run and write. Returns what was written and which seeds failed."""
    started = time.perf_counter()
    spec, resolved = prepare(spec, source)
    layout = Layout(spec.out)
    with contextlib.ExitStack() as locks:
        # One process per (agent, env) run folder: a second one, --resume or not, is refused.
        for env_id in spec.env_ids:
            run_dir = layout.run_dir(spec.agent, env_id)
            locks.enter_context(folder_lock(run_dir, f"the run of {spec.agent} on {env_id} in {run_dir}"))
        return _run_locked(spec, source, resolved, layout, started)


def _run_locked(spec: RunSpec, source: AgentSource, resolved: dict[str, ResolvedConfig], layout: Layout,
                started: float) -> RunReport:
    from harness.results import write_outputs

    for env_id in spec.env_ids:
        manifest = layout.run_dir(spec.agent, env_id) / RUN_FILE
        # the settings --resume checks, and what this session resolved (not compared: a budget may grow)
        try:
            write_json_atomic(manifest, {**spec.fingerprint(env_id), "resolved": resolved[env_id].as_json()})
        except OSError as exc:  # a full disk: one line, not the OSError's traceback
            raise HarnessError(f"cannot write {manifest}: {exc.strerror or exc}; free some space or choose "
                               "another --out, then rerun with --resume") from None
    tasks = [(env_id, seed) for env_id in spec.env_ids for seed in spec.seeds]
    if spec.backend == "ray":
        records, failures = _run_ray(spec, tasks, source, resolved)
    else:
        records, failures = _run_local(spec, tasks, source, resolved)
    entries, paths = {}, []
    failed_envs = {f.env_id for f in failures}
    for env_id in spec.env_ids:
        if env_id in failed_envs:
            continue
        env_records = [records[(env_id, seed)] for seed in spec.seeds]
        entries[env_id] = write_outputs(spec, env_id, env_records, source, resolved[env_id])
        paths.append(layout.result(spec.agent, env_id))
    return RunReport(entries, failures, paths, time.perf_counter() - started, resolved)


def _run_one(spec: RunSpec, env_id: str, seed: int, source: AgentSource, resolved: ResolvedConfig) -> dict[str, Any]:
    """One seed, checked for non-finite returns: in this process, or as a Ray task. A Ray task
    gets one CPU; Ray sets OMP_NUM_THREADS to it, and the reference agents set their learner's
    threads from their config (torch_threads): the harness itself knows no learning framework."""
    record = run_seed(spec, env_id, seed, source, resolved)
    check_finite(record)
    return record


def _failure(env_id: str, seed: int, exc: BaseException) -> SeedFailure:
    return SeedFailure(env_id, seed, f"{type(exc).__name__}: {exc}",
                       "".join(traceback.format_exception(exc)))


def _run_local(spec, tasks, source, resolved):
    records, failures = {}, []
    for position, (env_id, seed) in enumerate(tasks):
        if not spec.progress_bar:  # no bar: say what runs, so minutes of silence do not read as a hang
            print(f"start: {spec.agent} on {env_id} seed {seed} ({position + 1} of {len(tasks)}): "
                  f"{spec.steps:,} steps, evaluation every {spec.eval_every:,}", file=sys.stderr, flush=True)
        try:
            records[(env_id, seed)] = _run_one(spec, env_id, seed, source, resolved[env_id])
            if not spec.progress_bar:
                final = records[(env_id, seed)]["curve"][-1]
                print(f"done: {spec.agent} on {env_id} seed {seed}: step {final['step']}, "
                      f"return {sum(final['returns']) / len(final['returns']):.2f}", file=sys.stderr, flush=True)
        except KeyboardInterrupt:
            raise
        except Exception as exc:  # noqa: BLE001 - one seed's failure must not lose the others
            failure = _failure(env_id, seed, exc)
            print(f"error: {failure}", file=sys.stderr)
            failures.append(failure)
    return records, failures


def _run_ray(spec, tasks, source, resolved):
    try:
        import ray
    except ImportError as exc:
        raise HarnessError(f"--backend ray needs Ray: pip install 'musclebench[ray]' ({exc})") from None
    started_here = False
    if not ray.is_initialized():
        if spec.address:
            ray.init(address=spec.address, log_to_driver=True)
        else:
            ray.init(num_cpus=2, include_dashboard=False, log_to_driver=True)
        started_here = True
    records, failures = {}, []
    try:
        remote = ray.remote(num_cpus=1, max_retries=0)(_run_one)
        quiet = dataclasses.replace(spec, progress_bar=False)  # bars from workers interleave
        pending = {remote.remote(quiet, env_id, seed, source, resolved[env_id]): (env_id, seed)
                   for env_id, seed in tasks}
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            ref = done[0]
            env_id, seed = pending.pop(ref)
            try:
                record = ray.get(ref)
            except Exception as exc:  # noqa: BLE001 - RayTaskError, worker crash, ...
                cause = (exc.cause if isinstance(exc, ray.exceptions.RayTaskError) else None) or exc
                failure = _failure(env_id, seed, cause)
                print(f"error: {failure}", file=sys.stderr)
                failures.append(failure)
                continue
            records[(env_id, seed)] = record
            final = record["curve"][-1]
            print(f"done: {spec.agent} on {env_id} seed {seed}: step {final['step']}, "
                  f"return {sum(final['returns']) / len(final['returns']):.2f}", file=sys.stderr)
    finally:
        if started_here:
            ray.shutdown()
    return records, failures


# ---------------------------------------------------------------------------------- video


def record_video(spec: RunSpec, env_id: str, source: AgentSource, *, max_steps: int = 500,
                 frame_every: int = 2) -> Path | None:
    """One deterministic episode of the first seed's final policy (first evaluation seed).

    MP4 when imageio has an FFmpeg or PyAV plugin, GIF otherwise. Without an offscreen GL
    backend it prints why and returns None (set MUJOCO_GL=egl or MUJOCO_GL=osmesa).
    """
    import gymnasium
    import numpy as np

    layout = Layout(spec.out)
    checkpoint = layout.seed_dir(spec.agent, env_id, spec.seeds[0]) / CHECKPOINT_DIR
    try:
        try:
            env = gymnasium.make(env_id, render_mode="rgb_array", width=320, height=240, **spec.env_options)
        except TypeError:  # an env without a frame-size argument renders at its own size
            env = gymnasium.make(env_id, render_mode="rgb_array", **spec.env_options)
        observation, _ = env.reset(seed=spec.eval_seeds[0])
        first = env.render()
    except Exception as exc:  # noqa: BLE001 - GL problems surface as many exception types
        print(f"video skipped: offscreen rendering is unavailable ({type(exc).__name__}: {exc}). "
              f"Set MUJOCO_GL=egl (GPU/EGL) or MUJOCO_GL=osmesa (software) and rerun with --video "
              f"(MUJOCO_GL is {os.environ.get('MUJOCO_GL')!r}).", file=sys.stderr)
        return None
    agent = source.load_policy(spec.agent, checkpoint)  # to play it: no replay buffer, no training envs
    frames = [np.asarray(first)]
    try:
        for step in range(max_steps):
            action = agent.predict(observation, deterministic=True)
            observation, _, terminated, truncated, _ = env.step(action)
            if step % frame_every == frame_every - 1:
                frames.append(np.asarray(env.render()))
            if terminated or truncated:
                break
    finally:
        env.close()
        agent.close()
    fps = max(1, round(1.0 / (env.unwrapped.dt * frame_every)))
    return _write_frames(layout, spec.agent, env_id, frames, fps)


GIF_BUDGET = 2 * 1024 * 1024  # bytes: a video kept in the repository stays small


def _write_frames(layout: Layout, agent: str, env_id: str, frames, fps: int) -> Path:
    import imageio.v3 as iio
    import numpy as np

    mp4 = layout.video(agent, env_id, ".mp4")
    mp4.parent.mkdir(parents=True, exist_ok=True)
    try:
        iio.imwrite(mp4, frames, fps=fps)
        return mp4
    except Exception:  # noqa: BLE001 - no FFmpeg/PyAV plugin installed: fall back to GIF
        mp4.unlink(missing_ok=True)
    # GIF: one palette for the whole clip (from the first frame) and no dithering, so that the
    # still background is the same bytes in every frame and the encoder keeps only what moved;
    # a palette and dither per frame made a 1.8 s MyoLegs clip 2.5 MB.
    from PIL import Image

    # A camera that follows a walker moves the whole background, so nothing stays still: over
    # GIF_BUDGET every other frame goes (the clip keeps its length in time) until it fits
    # (a 10 s MyoLegs walk: 6.2 MB at 50 frames/s).
    images = [Image.fromarray(np.asarray(frame, dtype=np.uint8)) for frame in frames]
    palette = images[0].quantize(colors=256)
    clip = [image.quantize(palette=palette, dither=Image.Dither.NONE) for image in images]
    gif = layout.video(agent, env_id, ".gif")
    duration = 1000 / fps
    while True:
        clip[0].save(gif, format="GIF", save_all=True, append_images=clip[1:], duration=round(duration),
                     loop=0, optimize=True)
        if gif.stat().st_size <= GIF_BUDGET or len(clip) <= 2:
            return gif
        clip, duration = clip[::2], 2 * duration
