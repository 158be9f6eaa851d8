"""The evaluation protocol, one code path for every agent and every backend.

For one (agent, env, seed): build the agent with its config for the env, evaluate the
deterministic policy at step 0, then alternate ``agent.learn(eval_every)`` with an evaluation of
``eval_episodes`` episodes, each on a fixed seed ``10_000 + i`` in a fresh
``gymnasium.make(env_id)``. After every chunk the agent is checkpointed and the curve so far is
written (``progress.json``), so that ``--resume`` continues from the last evaluation.
"""
from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import sys
import time
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from musclebench import fileio

from harness.machine import code_identity, hardware, model_sha256, resume_refusal
from harness.sources import AgentSource
from harness.spec import (CHECKPOINT_DIR, LOCK_FILE, PROGRESS_FILE, HarnessError, Layout, ResolvedConfig, RunSpec,
                          first_line, saved_seed_field)


@contextlib.contextmanager
def folder_lock(folder: Path, what: str) -> Iterator[None]:
    """Hold an exclusive lock on ``folder/.lock`` or refuse at once with a one-line error.

    The lock is the kernel's (``musclebench.fileio.exclusive_lock``): it ends with the process,
    however it ends, so a killed run never leaves a stale lock behind. The file records the
    holder's pid and host, which the refusal names.

    Raises:
        HarnessError: another process holds the lock, ``folder/.lock`` is a symbolic link or
            not a file (never followed, never written: ``musclebench.fileio.exclusive_lock``),
            or the folder cannot be created or written (read-only, full, under a file).
    """
    path = folder / LOCK_FILE
    with contextlib.ExitStack() as held:
        try:
            folder.mkdir(parents=True, exist_ok=True)
            held.enter_context(fileio.exclusive_lock(path, blocking=False))
        except fileio.LockBusy as busy:
            holder = f" (pid {busy.pid})" if busy.pid is not None else ""
            raise HarnessError(f"{what} is in use by another process{holder}, holding {path}; wait for it to "
                               "finish, or choose another --out") from None
        except fileio.LockRefused as refused:  # a planted link at the lock path: its target stays untouched
            raise HarnessError(f"{what} cannot be locked: {refused}") from None
        except OSError as exc:  # a read-only or full --out, a file where a folder should be
            raise HarnessError(f"{what} cannot be written: {exc.strerror or exc} ({exc.filename or folder}); "
                               "choose a writable --out with free space") from None
        yield


def write_json_atomic(path: Path, data: Any) -> None:
    fileio.write_json_atomic(path, data, indent=1, sort_keys=True)


# ---------------------------------------------------------------------------- evaluation


def evaluate_policy(agent: Any, env_id: str, seeds: Sequence[int], env: Any = None) -> tuple[list[float], list[int]]:
    """Undiscounted return and length of one deterministic episode per seed.

    ``env``: an evaluation env of ``env_id`` to reuse (never a training env); by default a fresh
    ``gymnasium.make(env_id)``, closed afterwards. Each episode starts from ``reset(seed=s)``,
    which determines it completely, so reusing the env does not change the numbers.
    """
    returns, lengths, _ = evaluate_episodes(agent, env_id, seeds, env)
    return returns, lengths


def evaluate_episodes(agent: Any, env_id: str, seeds: Sequence[int], env: Any = None, *,
                      reward_terms: list[dict[str, float]] | None = None,
                      ) -> tuple[list[float], list[int], list[dict[str, float]]]:
    """:func:`evaluate_policy` plus each episode's task metrics (``harness.metrics``).

    ``reward_terms``: a list to which each episode's sum of every reward term's contribution
    (:class:`harness.metrics.RewardTermSums`) is appended; the harness's own evaluation passes
    none.
    """
    import gymnasium

    from harness.metrics import EpisodeMetrics, RewardTermSums

    owned = env is None
    env = gymnasium.make(env_id) if owned else env
    returns, lengths, metrics = [], [], []
    try:
        for seed in seeds:
            observation, info = env.reset(seed=int(seed))
            episode = EpisodeMetrics(info)
            terms = RewardTermSums.of_env(env) if reward_terms is not None else None
            total, length = 0.0, 0
            while True:
                action = agent.predict(observation, deterministic=True)
                observation, reward, terminated, truncated, info = env.step(action)
                episode.step(info, terminated)
                if terms is not None:
                    terms.step(info)
                total += float(reward)
                length += 1
                if terminated or truncated:
                    break
            returns.append(total)
            lengths.append(length)
            metrics.append(episode.result())
            if terms is not None:
                reward_terms.append(terms.result())
    finally:
        if owned:
            env.close()
    return returns, lengths, metrics


# ------------------------------------------------------------------------------- one seed


def _progress_function(bar):
    """``on_step`` for ``agent.learn``: moves the bar to the agent's step count (a plain callable,
    no framework type: ``docs/agent_api.md``)."""
    def on_step(num_timesteps: int) -> bool:
        bar.update(max(0, int(num_timesteps) - bar.n))
        return True

    return on_step


class _EvalLog:
    """Evaluation scalars next to the agent's own TensorBoard logs (quietly absent without it).

    Written with TensorBoard's own writer, not a learning framework's.
    """

    def __init__(self, log_dir: Path):
        try:
            from tensorboard.summary import Writer

            self.writer = Writer(str(log_dir / "eval"))  # beside the agent's own logs
        except Exception:  # noqa: BLE001 - TensorBoard is a convenience, never a reason to fail
            self.writer = None

    def add(self, step: int, returns: list[float], lengths: list[int]) -> None:
        if self.writer is not None:
            self.writer.add_scalar("eval/mean_return", float(np.mean(returns)), step)
            self.writer.add_scalar("eval/mean_episode_length", float(np.mean(lengths)), step)
            self.writer.flush()

    def close(self) -> None:
        if self.writer is not None:
            self.writer.close()


def run_seed(spec: RunSpec, env_id: str, seed: int, source: AgentSource, resolved: ResolvedConfig) -> dict[str, Any]:
    """Train and evaluate one seed (or continue it from its checkpoint); returns its record.

    ``resolved``: what the source made of the run's overrides on ``env_id``
    (``harness.runner.prepare``); a new agent is made with its ``overrides``.

    The record is what ``progress.json`` holds: the curve (step, per-episode returns and
    lengths), training seconds and steps, wall seconds, the agent's config and hash, hardware,
    the code that trains it (``code``: git commit, dirty flag, musclebench version; a resume with
    other code is refused), and ``resumed_at``, the step of each continuation from a checkpoint (none: absent), with
    ``resumed_exactly``, whether each continued the episodes in progress there.
    """
    layout = Layout(spec.out)
    seed_dir = layout.seed_dir(spec.agent, env_id, seed)
    with folder_lock(seed_dir, f"the run of {spec.agent} on {env_id} seed {seed} in {seed_dir}"):
        return _run_seed_locked(spec, env_id, seed, source, resolved)


def _has_checkpoint(checkpoint_dir: Path) -> bool:
    # Any file: an agent of the harness contract may lay out its checkpoint its own way. Hidden
    # entries are temporaries of an interrupted save (the agents' ``.tmp-*`` folders, the atomic
    # writers' ``.<name>.<random>.tmp``), never a checkpoint: a first save killed midway leaves
    # a seed that --resume starts afresh.
    return checkpoint_dir.is_dir() and any(not p.name.startswith(".") for p in checkpoint_dir.iterdir())


def _recorded_modes(spec: RunSpec, env_id: str, seed: int, progress: dict[str, Any] | None) -> dict[int, dict]:
    """The training modes this run's seeds recorded (``progress.json``'s ``training``), by seed:
    this seed's own record and every other seed's."""
    recorded = {seed: progress["training"]} if progress and isinstance(progress.get("training"), dict) \
        and progress["training"] else {}
    layout = Layout(spec.out)
    for other in spec.seeds:
        other_mode = saved_seed_field(layout.seed_dir(spec.agent, env_id, other) / PROGRESS_FILE, "training")
        if other != seed and isinstance(other_mode, dict) and other_mode:
            recorded[other] = other_mode
    return recorded


def _training_mode_refusal(spec: RunSpec, env_id: str, seed: int, mode: dict[str, Any],
                           recorded: dict[int, dict]) -> str | None:
    """Why this seed may not train in ``mode`` here, or None.

    An entry's seeds train in one mode (precision, overlap, sampler workers:
    ``harness.results._training_mode``), and one seed in one mode throughout. ``precision: auto``
    and the default worker count resolve on the machine; the seed is made or loaded in the mode
    ``recorded`` (``AgentSource.make_in_mode``), but a source that cannot keep it, a config that
    names another mode or a CPU that cannot train in the run's (bf16 without native bf16) would
    go on in another: a resumed seed would mix two modes in one curve, a new seed would make the
    run's entry unwritable when its last seed ends, hours later. Refused before any step.
    """
    differing = {s: m for s, m in recorded.items() if m != mode} if mode else {}
    if not differing:
        return None
    which, theirs = next(iter(sorted(differing.items())))
    changed = ", ".join(f"{key} {theirs.get(key)!r} -> {mode.get(key)!r}" for key in sorted({*mode, *theirs})
                        if theirs.get(key) != mode.get(key))
    return (f"seed {seed} of {spec.agent} on {env_id} would train in another mode on this machine than seed "
            f"{which} trained in ({changed}); an entry's seeds train alike (docs/harness.md, \"Determinism\"): "
            "continue this run on a machine like the one it started on, or start it in a new out folder")


def _cpus(progress: dict[str, Any], machine: dict[str, Any]) -> list[str]:
    """The CPU models this seed has trained on, in order (a record from before this list: the CPU
    of its last session), with this session's."""
    previous = progress.get("hardware")
    cpus = [str(c) for c in progress.get("cpus") or ([previous["cpu"]] if isinstance(previous, dict)
                                                      and previous.get("cpu") else [])]
    return cpus if machine.get("cpu") in cpus else [*cpus, str(machine.get("cpu"))]


def _run_seed_locked(spec: RunSpec, env_id: str, seed: int, source: AgentSource,
                     resolved: ResolvedConfig) -> dict[str, Any]:
    started = time.perf_counter()
    layout = Layout(spec.out)
    seed_dir = layout.seed_dir(spec.agent, env_id, seed)
    progress_path = seed_dir / PROGRESS_FILE
    checkpoint_dir = seed_dir / CHECKPOINT_DIR
    progress: dict[str, Any] | None = None
    if spec.resume and progress_path.is_file():
        try:
            progress = json.loads(progress_path.read_text())
        except ValueError as exc:
            raise HarnessError(f"{progress_path} is not valid JSON ({exc}); restore it, or delete {seed_dir} to "
                               "train this seed again from step 0") from None
    # The mode this run's seeds trained in, which this seed keeps here (its own, else the first seed's)
    recorded = _recorded_modes(spec, env_id, seed, progress)
    mode = recorded.get(seed) or (recorded[min(recorded)] if recorded else {})
    first_save = None  # the step-0 checkpoint of a first save killed before its progress.json
    if spec.resume and progress is None and _has_checkpoint(checkpoint_dir):
        unloadable = None  # why the checkpoint does not load here (a partial save, or the run's mode)
        try:
            first_save = source.load_in_mode(spec.agent, checkpoint_dir, mode)
        except Exception as exc:  # noqa: BLE001 -- any reason is reported, none is a restart
            unloadable = f"{type(exc).__name__}: {first_line(exc)}"
        if first_save is None or first_save.num_timesteps != 0:
            if first_save is not None:
                first_save.close()
            # Never a silent restart: the checkpoint says training happened, the curve is gone.
            why = f"; the checkpoint does not load here ({unloadable})" if unloadable else ""
            raise HarnessError(f"{seed_dir} has a checkpoint but no {PROGRESS_FILE} (the evaluation curve so far)"
                               f"{why}; restore it, or delete {seed_dir} to train this seed again from step 0")
    if progress is not None and progress.get("curve") and not _has_checkpoint(checkpoint_dir):
        raise HarnessError(f"{progress_path} records evaluations up to step {progress['curve'][-1].get('step')} but "
                           f"{checkpoint_dir} holds no checkpoint; restore it, or delete {seed_dir} to train this "
                           "seed again from step 0")
    if progress is not None and (refusal := resume_refusal(
            progress.get("code"), f"seed {seed} of {spec.agent} on {env_id} in {seed_dir}",
            f"delete {seed_dir} to train this seed again from step 0")):
        # A seed is one run of one code: a resume with other code would give a curve that no
        # commit reproduces, under the entry's one git_commit.
        raise HarnessError(refusal)
    if progress is not None and isinstance(progress.get("code"), dict) \
            and (progress["code"].get("git_dirty") or code_identity()["git_dirty"]):
        print(f"warning: seed {seed} of {spec.agent} on {env_id} started or resumes with uncommitted changes in the "
              "code: whether the code changed since it started cannot be checked", file=sys.stderr)
    if progress is not None and progress["curve"] and progress["curve"][-1]["step"] >= spec.steps:
        return progress  # this seed finished in an earlier session

    seed_dir.mkdir(parents=True, exist_ok=True)
    log_dir = seed_dir / "logs"  # the agent's TensorBoard files and the harness's eval/ scalars
    agent = None
    machine = hardware(source)
    if progress is not None and _has_checkpoint(checkpoint_dir):
        agent = source.load_in_mode(spec.agent, checkpoint_dir, mode)
        # The checkpoint is written before progress.json; a session that died between the two
        # has a checkpoint ahead of the curve (evaluated again below) -- never behind it.
        progress["curve"] = [p for p in progress["curve"] if p["step"] <= agent.num_timesteps]
        # Where this seed continued from a checkpoint, and whether the agent put back the
        # episodes in progress there (agent.episodes_continued, docs/agent_api.md): the curve up
        # to that step is the uninterrupted run's; after it, only if the episodes continued
        # (docs/harness.md, "Determinism"), which the re-run check of an entry needs to know
        # (harness.reference.rerun.resume_problem). An agent that does not say counts as not.
        progress["resumed_at"] = [*progress.get("resumed_at", []), int(agent.num_timesteps)]
        exact = progress.get("resumed_exactly", [False] * (len(progress["resumed_at"]) - 1))
        # on another CPU model the arithmetic differs in its last bits: not the uninterrupted run
        previous = progress.get("hardware")
        same_cpu = not isinstance(previous, dict) or previous.get("cpu") == machine.get("cpu")
        progress["resumed_exactly"] = [*exact, getattr(agent, "episodes_continued", False) is True and same_cpu]
    else:
        agent = first_save if first_save is not None else source.make_in_mode(
            spec.agent, env_id, mode, seed=seed, config_overrides=dict(resolved.overrides), n_envs=spec.n_envs,
            log_dir=log_dir)
        if first_save is None and resolved.config_hash is not None and agent.config_hash != resolved.config_hash:
            agent.close()
            raise HarnessError(f"the agent of seed {seed} was built with config hash {agent.config_hash}, not the "
                               f"{resolved.config_hash} the run resolved (run.json): the agent source makes another "
                               "config than it reports")
        progress = {
            "agent": spec.agent, "env": env_id, "seed": seed, "curve": [],
            "train_seconds": 0.0, "trained_steps": 0, "wall_seconds": 0.0, "code": code_identity(),
            # nothing was trained, but the run goes on from a loaded agent, not a made one
            # (from step 0, before any episode: the same as the uninterrupted run)
            **({"resumed_at": [0], "resumed_exactly": [True]} if first_save is not None else {}),
        }
    training = source.training_mode(spec.agent, agent)
    if refusal := _training_mode_refusal(spec, env_id, seed, training, recorded):
        agent.close()
        raise HarnessError(refusal)
    progress.update(agent_config=_jsonable(agent.config), agent_config_hash=agent.config_hash,
                    cpus=_cpus(progress, machine), hardware=machine, training=training)
    wall_before = progress["wall_seconds"]
    import gymnasium

    from harness.metrics import mean_over_episodes
    from musclebench.envs.base import task_config

    # One evaluation env per seed and session, apart from the training envs (the MyoLegs model
    # takes seconds to compile; a fresh env per evaluation point would double a small run).
    eval_env = gymnasium.make(env_id, **spec.env_options)
    progress["env_model_sha256"] = model_sha256(eval_env)
    # What the entry records of the env (every constructor option and the episode length) and
    # hashes beside the model's checksum (docs/harness.md, "The env configuration").
    progress["env_config"] = task_config(eval_env)
    eval_log = _EvalLog(log_dir)
    bar = _make_bar(spec, env_id, seed, agent.num_timesteps)

    def record_evaluation() -> None:
        step = int(agent.num_timesteps)
        returns, lengths, episodes = evaluate_episodes(agent, env_id, spec.eval_seeds, eval_env)
        progress["curve"].append({"step": step, "returns": returns, "lengths": lengths,
                                  "metrics": mean_over_episodes(episodes)})
        eval_log.add(step, returns, lengths)
        if bar is not None:
            bar.set_postfix(ret=f"{np.mean(returns):.1f}")

    def save() -> None:
        agent.save_checkpoint(checkpoint_dir)
        progress["wall_seconds"] = wall_before + time.perf_counter() - started
        write_json_atomic(progress_path, progress)

    try:
        if not progress["curve"] or progress["curve"][-1]["step"] < agent.num_timesteps:
            record_evaluation()
            save()
        on_step = _progress_function(bar) if bar is not None else None
        while agent.num_timesteps < spec.steps:
            chunk = min(spec.eval_every, spec.steps - agent.num_timesteps)
            before = agent.num_timesteps
            t0 = time.perf_counter()
            agent.learn(chunk, on_step=on_step)
            progress["train_seconds"] += time.perf_counter() - t0
            progress["trained_steps"] += agent.num_timesteps - before
            if agent.num_timesteps <= before:
                raise RuntimeError(f"{spec.agent}.learn({chunk}) did not advance num_timesteps ({before})")
            if bar is not None:
                bar.update(max(0, agent.num_timesteps - bar.n))
            record_evaluation()
            save()
        source.prune_checkpoints(spec.agent, checkpoint_dir)  # finished: the newest checkpoint extends it
    finally:
        if bar is not None:
            bar.close()
        eval_log.close()
        eval_env.close()
        agent.close()
    progress["wall_seconds"] = wall_before + time.perf_counter() - started
    write_json_atomic(progress_path, progress)
    return progress


def _make_bar(spec: RunSpec, env_id: str, seed: int, initial: int):
    if not spec.progress_bar:
        return None
    from tqdm.auto import tqdm

    return tqdm(total=spec.steps, initial=min(initial, spec.steps), position=0, leave=True,
                desc=f"{spec.agent} {Layout.env_name(env_id)} seed {seed}", unit="step", dynamic_ncols=True)


def _jsonable(value: Any) -> Any:
    """The agent's config as plain JSON: a dataclass (a typed config) as its fields, tuples to
    lists, numpy scalars to numbers."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        value = dataclasses.asdict(value)
    return json.loads(json.dumps(value, default=lambda o: o.item() if hasattr(o, "item") else str(o)))


def point_score(point: dict[str, Any]) -> float:
    """A seed's score at one evaluation point of its record: the mean of its episodes' returns
    (an entry's ``per_seed``)."""
    return float(np.mean(point["returns"]))


def seed_final_return(record: dict[str, Any]) -> float:
    return point_score(record["curve"][-1])


def check_finite(record: dict[str, Any]) -> None:
    for point in record["curve"]:
        if not all(math.isfinite(r) for r in point["returns"]):
            raise RuntimeError(f"non-finite evaluation return at step {point['step']}: {point['returns']}")
