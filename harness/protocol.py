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
import os
import platform
import socket
import time
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from musclebench import registry
from musclebench.leaderboard import write_text_atomic

EVAL_SEED_BASE = 10_000
PROGRESS_FILE = "progress.json"
CHECKPOINT_DIR = "checkpoint"
RUN_FILE = "run.json"
LOCK_FILE = ".lock"


class HarnessError(Exception):
    """A problem with the user's request (unknown agent, bad budget, occupied out folder)."""


@dataclasses.dataclass(frozen=True)
class RunSpec:
    """Everything that defines one harness invocation for one agent."""

    agent: str
    env_ids: tuple[str, ...]
    steps: int
    seeds: tuple[int, ...]
    eval_every: int
    eval_episodes: int
    out: Path
    n_envs: int | None = None
    config_overrides: dict[str, Any] = dataclasses.field(default_factory=dict)
    backend: str = "local"
    address: str | None = None
    resume: bool = False
    video: bool = False
    progress_bar: bool = True
    notes: str | None = None

    @property
    def eval_seeds(self) -> list[int]:
        return [EVAL_SEED_BASE + i for i in range(self.eval_episodes)]

    def fingerprint(self, env_id: str) -> dict[str, Any]:
        """What must agree between a run and its resumption (``steps`` may grow)."""
        return {
            "agent": self.agent,
            "env": env_id,
            "steps": self.steps,
            "seeds": list(self.seeds),
            "eval_every": self.eval_every,
            "eval_episodes": self.eval_episodes,
            "eval_seeds": self.eval_seeds,
            "n_envs": self.n_envs,
            "config_overrides": self.config_overrides,
        }


# ---------------------------------------------------------------------------- out folder


class Layout:
    """Paths inside the out folder; every backend writes the same ones."""

    def __init__(self, out: Path):
        self.out = Path(out)

    @staticmethod
    def env_name(env_id: str) -> str:
        return registry.get(env_id).name

    def run_dir(self, agent: str, env_id: str) -> Path:
        return self.out / "runs" / agent / self.env_name(env_id)

    def seed_dir(self, agent: str, env_id: str, seed: int) -> Path:
        return self.run_dir(agent, env_id) / f"seed_{seed}"

    def result(self, agent: str, env_id: str) -> Path:
        return self.out / "results" / f"{agent}__{self.env_name(env_id)}.yaml"

    def curve_csv(self, agent: str, env_id: str) -> Path:
        return self.out / "curves" / f"{agent}__{self.env_name(env_id)}.csv"

    def figure(self, env_id: str) -> Path:
        return self.out / "figures" / f"{self.env_name(env_id)}.png"

    def video(self, agent: str, env_id: str, suffix: str) -> Path:
        return self.out / "videos" / f"{agent}__{self.env_name(env_id)}{suffix}"


@contextlib.contextmanager
def folder_lock(folder: Path, what: str) -> Iterator[None]:
    """Hold an exclusive lock on ``folder/.lock`` or refuse at once with a one-line error.

    The lock is the kernel's (``flock``): it ends with the process, however it ends, so a killed
    run never leaves a stale lock behind; the file itself stays (deleting it would let two
    processes lock different files of the same name).

    Raises:
        HarnessError: another process holds the lock.
    """
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / LOCK_FILE
    try:
        import fcntl
    except ImportError:  # pragma: no cover - Windows: no run lock
        yield
        return
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = ""
            with contextlib.suppress(OSError, ValueError):
                holder = f" (pid {int(os.pread(fd, 32, 0).decode().split()[0])})"
            raise HarnessError(f"{what} is in use by another process{holder}, holding {path}; wait for it to "
                               "finish, or choose another --out") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()} {socket.gethostname()}\n".encode(), 0)
        try:
            yield
        finally:
            fcntl.flock(fd, fcntl.LOCK_UN)
    finally:
        os.close(fd)


def write_json_atomic(path: Path, data: Any) -> None:
    write_text_atomic(path, json.dumps(data, indent=1, sort_keys=True) + "\n")


# ---------------------------------------------------------------------------- evaluation


def evaluate_policy(agent: Any, env_id: str, seeds: Sequence[int], env: Any = None) -> tuple[list[float], list[int]]:
    """Undiscounted return and length of one deterministic episode per seed.

    ``env``: an evaluation env of ``env_id`` to reuse (never a training env); by default a fresh
    ``gymnasium.make(env_id)``, closed afterwards. Each episode starts from ``reset(seed=s)``,
    which determines it completely, so reusing the env does not change the numbers.
    """
    returns, lengths, _ = evaluate_episodes(agent, env_id, seeds, env)
    return returns, lengths


def evaluate_episodes(agent: Any, env_id: str, seeds: Sequence[int],
                      env: Any = None) -> tuple[list[float], list[int], list[dict[str, float]]]:
    """:func:`evaluate_policy` plus each episode's task metrics (``agents.harness.metrics``)."""
    import gymnasium

    from agents.harness.metrics import EpisodeMetrics

    owned = env is None
    env = gymnasium.make(env_id) if owned else env
    returns, lengths, metrics = [], [], []
    try:
        for seed in seeds:
            observation, info = env.reset(seed=int(seed))
            episode = EpisodeMetrics(info)
            total, length = 0.0, 0
            while True:
                action = agent.predict(observation, deterministic=True)
                observation, reward, terminated, truncated, info = env.step(action)
                episode.step(info, terminated)
                total += float(reward)
                length += 1
                if terminated or truncated:
                    break
            returns.append(total)
            lengths.append(length)
            metrics.append(episode.result())
    finally:
        if owned:
            env.close()
    return returns, lengths, metrics


def budget_overrides(agent: str, env_id: str, steps: int, overrides: dict[str, Any] | None) -> dict[str, Any]:
    """The config overrides that make ``steps`` the whole training budget of a seed.

    For every agent, ``total_timesteps = steps`` (the learning-rate schedule spans it and the
    replay buffer holds at most that many transitions). An agent whose config has a play phase
    counted apart (SAR: ``play_timesteps`` comes on top of ``total_timesteps``, Table A.3) gets
    the budget split in its config's proportion, ``play = steps * M / (M + N)``, and
    ``total_timesteps = steps - play``: 1.5e6 + 1.5e6 in the paper, so a 1e6 run plays 5e5 steps.
    ``--set`` values win: ``play_timesteps`` given alone leaves ``steps - play`` to training.

    Raises:
        HarnessError: a play phase longer than the budget.
    """
    overrides = dict(overrides or {})
    try:
        from agents.config import AGENT_FILES, load_config
    except ImportError:  # the agents are another package; without them there is nothing to split
        AGENT_FILES, load_config = {}, None
    if agent in AGENT_FILES:
        config = load_config(agent, env_id)
        if "play_timesteps" in config:
            play = overrides.get("play_timesteps")
            if play is None:
                m, n = int(config["play_timesteps"]), int(config["total_timesteps"])
                play = int(steps) * m // (m + n) if m + n > 0 else 0
            play = int(play)
            if not 0 <= play <= steps:
                raise HarnessError(f"{agent} on {env_id}: play_timesteps {play} does not fit the budget of {steps} "
                                   "steps; lower --set play_timesteps or raise --steps")
            return {"play_timesteps": play, "total_timesteps": int(steps) - play, **overrides}
    return {"total_timesteps": int(steps), **overrides}


def model_sha256(env: Any) -> str:
    """sha256 of an env's compiled MjModel as MJB bytes (``mujoco.mj_saveModel``)."""
    import hashlib

    import mujoco

    model = env.unwrapped.model
    buffer = np.zeros(mujoco.mj_sizeModel(model), dtype=np.uint8)
    mujoco.mj_saveModel(model, None, buffer)
    return hashlib.sha256(buffer.tobytes()).hexdigest()


def training_mode(agent: Any) -> dict[str, Any]:
    """How the agent trains, where it says (musclebench's agents do): the precision in use (the
    config may say ``auto``), whether updates overlap sampling, and the sampler's worker count."""
    mode: dict[str, Any] = {}
    if getattr(agent, "precision", None) is not None:
        mode["precision"] = str(agent.precision)
    config = getattr(agent, "config", None)
    if isinstance(config, dict) and "overlap" in config:
        mode["overlap"] = bool(config["overlap"])
    if callable(getattr(agent, "sampler_workers", None)):
        mode["sampler_workers"] = int(agent.sampler_workers())
    return mode


def hardware() -> dict[str, Any]:
    """Where this process runs: the facts that explain a throughput number."""
    info: dict[str, Any] = {
        "node": socket.gethostname(),
        "platform": platform.platform(),
        "python": platform.python_version(),
        "cpu": _cpu_model(),
        "logical_cores": os.cpu_count(),
    }
    try:
        pages, page_size = os.sysconf("SC_PHYS_PAGES"), os.sysconf("SC_PAGE_SIZE")
        info["memory_gib"] = round(pages * page_size / 2**30, 1)
    except (ValueError, OSError, AttributeError):
        pass
    try:
        import torch

        info["torch"] = torch.__version__
        info["torch_threads"] = torch.get_num_threads()
        info["gpu"] = torch.cuda.get_device_name(0) if torch.cuda.is_available() else None
        from agents.precision import cpu_info

        cpu = cpu_info()  # what decides precision=auto, and what bf16 results depend on
        info.update(cpu_arch=cpu["arch"], cpu_bf16_native=cpu["bf16_native"], cpu_bf16_flags=list(cpu["bf16_flags"]),
                    torch_cpu_capability=cpu["torch_capability"])
    except ImportError:
        info["gpu"] = None
    return info


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


# ------------------------------------------------------------------------------- one seed


def _progress_callback(bar):
    """An SB3 callback moving the bar at every vectorized step; None without SB3."""
    try:
        from stable_baselines3.common.callbacks import BaseCallback
    except ImportError:
        return None

    class _Progress(BaseCallback):
        def _on_step(self) -> bool:
            bar.update(max(0, self.model.num_timesteps - bar.n))
            return True

    return _Progress()


class _EvalLog:
    """Evaluation scalars next to the agent's own TensorBoard logs (quietly absent without it)."""

    def __init__(self, log_dir: Path):
        try:
            from torch.utils.tensorboard import SummaryWriter

            self.writer = SummaryWriter(str(log_dir / "eval"))  # beside the agent's own logs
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


def run_seed(spec: RunSpec, env_id: str, seed: int, source: Any, *, bar_position: int = 0) -> dict[str, Any]:
    """Train and evaluate one seed (or continue it from its checkpoint); returns its record.

    The record is what ``progress.json`` holds: the curve (step, per-episode returns and
    lengths), training seconds and steps, wall seconds, the agent's config and hash, hardware.
    """
    layout = Layout(spec.out)
    seed_dir = layout.seed_dir(spec.agent, env_id, seed)
    with folder_lock(seed_dir, f"the run of {spec.agent} on {env_id} seed {seed} in {seed_dir}"):
        return _run_seed_locked(spec, env_id, seed, source, bar_position)


def _has_checkpoint(checkpoint_dir: Path) -> bool:
    # Any file: an agent of the harness contract may lay out its checkpoint its own way.
    return checkpoint_dir.is_dir() and any(checkpoint_dir.iterdir())


def _run_seed_locked(spec: RunSpec, env_id: str, seed: int, source: Any, bar_position: int) -> dict[str, Any]:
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
    if spec.resume and progress is None and _has_checkpoint(checkpoint_dir):
        # Never a silent restart: the checkpoint says training happened, the curve is gone.
        raise HarnessError(f"{seed_dir} has a checkpoint but no {PROGRESS_FILE} (the evaluation curve so far); "
                           f"restore it, or delete {seed_dir} to train this seed again from step 0")
    if progress is not None and progress.get("curve") and not _has_checkpoint(checkpoint_dir):
        raise HarnessError(f"{progress_path} records evaluations up to step {progress['curve'][-1].get('step')} but "
                           f"{checkpoint_dir} holds no checkpoint; restore it, or delete {seed_dir} to train this "
                           "seed again from step 0")
    if progress is not None and progress["curve"] and progress["curve"][-1]["step"] >= spec.steps:
        return progress  # this seed finished in an earlier session

    seed_dir.mkdir(parents=True, exist_ok=True)
    log_dir = seed_dir / "logs"  # the agent's TensorBoard files and the harness's eval/ scalars
    agent = None
    if progress is not None and _has_checkpoint(checkpoint_dir):
        agent = source.load(spec.agent, checkpoint_dir)
        # The checkpoint is written before progress.json; a session that died between the two
        # has a checkpoint ahead of the curve (evaluated again below) -- never behind it.
        progress["curve"] = [p for p in progress["curve"] if p["step"] <= agent.num_timesteps]
    else:
        # The run's budget is the training length: the learning-rate schedule spans it and the
        # replay buffer holds at most that many transitions (both recorded in the config hash).
        overrides = budget_overrides(spec.agent, env_id, spec.steps, spec.config_overrides)
        agent = source.make(spec.agent, env_id, seed=seed, config_overrides=overrides,
                            n_envs=spec.n_envs, log_dir=log_dir)
        progress = {
            "agent": spec.agent, "env": env_id, "seed": seed, "curve": [],
            "train_seconds": 0.0, "trained_steps": 0, "wall_seconds": 0.0,
        }
    progress.update(agent_config=_jsonable(agent.config), agent_config_hash=agent.config_hash,
                    hardware=hardware(), training=training_mode(agent))
    wall_before = progress["wall_seconds"]
    import gymnasium

    from agents.harness.metrics import mean_over_episodes

    # One evaluation env per seed and session, apart from the training envs (the MyoLegs model
    # takes seconds to compile; a fresh env per evaluation point would double a small run).
    eval_env = gymnasium.make(env_id)
    progress["env_model_sha256"] = model_sha256(eval_env)
    eval_log = _EvalLog(log_dir)
    bar = _make_bar(spec, env_id, seed, bar_position, agent.num_timesteps)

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
        callback = _progress_callback(bar) if bar is not None else None
        while agent.num_timesteps < spec.steps:
            chunk = min(spec.eval_every, spec.steps - agent.num_timesteps)
            before = agent.num_timesteps
            t0 = time.perf_counter()
            agent.learn(chunk, callback=callback, progress_bar=False)
            progress["train_seconds"] += time.perf_counter() - t0
            progress["trained_steps"] += agent.num_timesteps - before
            if agent.num_timesteps <= before:
                raise RuntimeError(f"{spec.agent}.learn({chunk}) did not advance num_timesteps ({before})")
            if bar is not None:
                bar.update(max(0, agent.num_timesteps - bar.n))
            record_evaluation()
            save()
        prune = getattr(agent, "prune_checkpoints", None)
        if callable(prune):  # finished: one checkpoint (with its replay buffer) is enough to extend it
            prune(checkpoint_dir, keep=1)
    finally:
        if bar is not None:
            bar.close()
        eval_log.close()
        eval_env.close()
        agent.close()
    progress["wall_seconds"] = wall_before + time.perf_counter() - started
    write_json_atomic(progress_path, progress)
    return progress


def _make_bar(spec: RunSpec, env_id: str, seed: int, position: int, initial: int):
    if not spec.progress_bar:
        return None
    from tqdm.auto import tqdm

    return tqdm(total=spec.steps, initial=min(initial, spec.steps), position=position, leave=True,
                desc=f"{spec.agent} {Layout.env_name(env_id)} seed {seed}", unit="step", dynamic_ncols=True)


def _jsonable(value: Any) -> Any:
    """The agent's config as plain JSON (tuples to lists, numpy scalars to numbers)."""
    return json.loads(json.dumps(value, default=lambda o: o.item() if hasattr(o, "item") else str(o)))


def seed_final_return(record: dict[str, Any]) -> float:
    return float(np.mean(record["curve"][-1]["returns"]))


def check_finite(record: dict[str, Any]) -> None:
    for point in record["curve"]:
        if not all(math.isfinite(r) for r in point["returns"]):
            raise RuntimeError(f"non-finite evaluation return at step {point['step']}: {point['returns']}")
