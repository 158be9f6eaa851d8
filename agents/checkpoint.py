"""Checkpoints that survive being killed at any moment.

Layout of a checkpoint directory ``D``::

    D/latest.json                  {"step_dir": "step_000123456", "num_timesteps": 123456}
    D/step_000123456/manifest.json agent name, env id, seed, resolved config, step counter
    D/step_000123456/state.pt      policy (actor, critics, target critics), optimizers, entropy
                                   coefficient, step/update counters, VecNormalize statistics,
                                   RNG states (python, numpy, torch, action-space sampler), extras
    D/step_000123456/replay_<m>/   the filled part of each replay buffer (.npy)

A checkpoint is written into a hidden temporary directory, every file flushed and fsynced, then
renamed into place (``os.replace``: atomic on POSIX); ``latest.json`` is replaced the same way
last. A process killed mid-write leaves a ``.tmp-*`` directory that the next save removes and
``latest.json`` still names the previous complete checkpoint. Older checkpoints beyond
``checkpoint_keep`` are deleted after the pointer moved.

Resuming restores everything above; the envs themselves are reset (episodes in progress at the
checkpoint are restarted, with seeds derived from the seed and the step counter), since MuJoCo
state in worker processes is not part of a checkpoint.
"""
from __future__ import annotations

import json
import os
import shutil
from pathlib import Path
from typing import Any

import torch as th
from stable_baselines3.common.callbacks import BaseCallback

from agents.base import restore_rng_states, rng_states

FORMAT_VERSION = 1


def _fsync_tree(directory: Path) -> None:
    for path in directory.rglob("*"):
        if path.is_file():
            with open(path, "rb") as handle:
                os.fsync(handle.fileno())
    fd = os.open(directory, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _write_json_atomic(path: Path, data: dict) -> None:
    tmp = path.with_name(f".tmp-{path.name}-{os.getpid()}")
    with open(tmp, "w") as handle:
        json.dump(data, handle, indent=1, sort_keys=True, default=str)
        handle.flush()
        os.fsync(handle.fileno())
    os.replace(tmp, path)


def _model_state(model, vec_normalize) -> dict[str, Any]:
    state = {
        "policy": model.policy.state_dict(),
        "actor_optimizer": model.actor.optimizer.state_dict(),
        "critic_optimizer": model.critic.optimizer.state_dict(),
        "num_timesteps": int(model.num_timesteps),
        "n_updates": int(model._n_updates),
        "episode_num": int(model._episode_num),
        "vecnormalize": {
            "obs_mean": vec_normalize.obs_rms.mean, "obs_var": vec_normalize.obs_rms.var,
            "obs_count": vec_normalize.obs_rms.count,
            "ret_mean": vec_normalize.ret_rms.mean, "ret_var": vec_normalize.ret_rms.var,
            "ret_count": vec_normalize.ret_rms.count,
        },
    }
    if getattr(model, "log_ent_coef", None) is not None:
        state["log_ent_coef"] = model.log_ent_coef.detach().clone()
        state["ent_coef_optimizer"] = model.ent_coef_optimizer.state_dict()
    return state


def _restore_model_state(model, vec_normalize, state: dict[str, Any]) -> None:
    model.policy.load_state_dict(state["policy"])
    model.actor.optimizer.load_state_dict(state["actor_optimizer"])
    model.critic.optimizer.load_state_dict(state["critic_optimizer"])
    model.num_timesteps = state["num_timesteps"]
    model._n_updates = state["n_updates"]
    model._episode_num = state["episode_num"]
    if "log_ent_coef" in state:
        with th.no_grad():
            model.log_ent_coef.copy_(state["log_ent_coef"])
        model.ent_coef_optimizer.load_state_dict(state["ent_coef_optimizer"])
    stats = state["vecnormalize"]
    vec_normalize.obs_rms.mean, vec_normalize.obs_rms.var = stats["obs_mean"], stats["obs_var"]
    vec_normalize.obs_rms.count = stats["obs_count"]
    vec_normalize.ret_rms.mean, vec_normalize.ret_rms.var = stats["ret_mean"], stats["ret_var"]
    vec_normalize.ret_rms.count = stats["ret_count"]
    # The next learn() resets the envs (SB3 resets when _last_obs is None), with fresh seeds.
    model._last_obs = None
    model._last_original_obs = None


def save_checkpoint(agent, directory: Path) -> Path:
    """Write a complete checkpoint of ``agent`` under ``directory``; returns the step directory."""
    directory.mkdir(parents=True, exist_ok=True)
    for stale in directory.glob(".tmp-*"):
        shutil.rmtree(stale, ignore_errors=True) if stale.is_dir() else stale.unlink(missing_ok=True)
    step = agent.num_timesteps
    final = directory / f"step_{step:012d}"
    if final.is_dir() and (final / "manifest.json").is_file():
        _write_json_atomic(directory / "latest.json", {"step_dir": final.name, "num_timesteps": step})
        return final
    tmp = directory / f".tmp-{final.name}-{os.getpid()}"
    tmp.mkdir()
    models = agent._models()
    state = {
        "format": FORMAT_VERSION,
        "models": {name: _model_state(model, vecnorm) for name, model, vecnorm in models},
        "rng": rng_states(models[0][1]),
        "extra": agent._extra_state(),
    }
    with open(tmp / "state.pt", "wb") as handle:
        th.save(state, handle)
    for name, model, _ in models:
        model.replay_buffer.save(tmp / f"replay_{name}")
    manifest = {
        "format": FORMAT_VERSION, "agent": agent.name, "env_id": agent.env_id, "seed": agent.seed,
        "config": agent.config, "config_hash": agent.config_hash, "num_timesteps": step,
        "models": [name for name, _, _ in models],
        "log_dir": None if agent.log_dir is None else str(agent.log_dir),
    }
    with open(tmp / "manifest.json", "w") as handle:
        json.dump(manifest, handle, indent=1, sort_keys=True, default=str)
    _fsync_tree(tmp)
    os.replace(tmp, final)
    _write_json_atomic(directory / "latest.json", {"step_dir": final.name, "num_timesteps": step})
    keep = max(int(agent.config.get("checkpoint_keep", 2)), 1)
    for old in sorted(directory.glob("step_*"))[:-keep]:
        if old.name != final.name:
            shutil.rmtree(old, ignore_errors=True)
    return final


def resolve_checkpoint(directory: Path) -> Path:
    """The step directory for ``directory`` (a checkpoint root with latest.json, or a step directory)."""
    directory = Path(directory)
    if (directory / "manifest.json").is_file():
        return directory
    pointer = directory / "latest.json"
    if not pointer.is_file():
        raise FileNotFoundError(f"no checkpoint in {directory}: neither manifest.json nor latest.json exists")
    with open(pointer) as handle:
        step_dir = directory / json.load(handle)["step_dir"]
    if not (step_dir / "manifest.json").is_file():
        raise FileNotFoundError(f"{pointer} names {step_dir.name}, which is missing or incomplete")
    return step_dir


def load_checkpoint(directory: Path, **agent_kwargs):
    """Rebuild the agent of a checkpoint and restore its state; training continues with ``learn``."""
    from agents.registry import AGENTS

    step_dir = resolve_checkpoint(directory)
    with open(step_dir / "manifest.json") as handle:
        manifest = json.load(handle)
    if manifest["agent"] not in AGENTS:
        raise KeyError(f"checkpoint {step_dir} is of unknown agent {manifest['agent']!r}; known: {list(AGENTS)}")
    state = th.load(step_dir / "state.pt", weights_only=False)
    agent_class = AGENTS[manifest["agent"]]
    agent = agent_class._for_restore(manifest, state["extra"], **agent_kwargs)
    for name, model, vecnorm in agent._models():
        _restore_model_state(model, vecnorm, state["models"][name])
        model.replay_buffer.load(step_dir / f"replay_{name}")
        vecnorm.seed(agent.seed + agent.num_timesteps)
    restore_rng_states(agent._models()[0][1], state["rng"])
    agent._restore_extra_state(state["extra"])
    agent._last_checkpoint_step = agent.num_timesteps
    return agent


class PeriodicCheckpoint(BaseCallback):
    """Save every ``interval`` environment steps, at the start of a rollout.

    At that point the step counter, the replay buffer, the last observation and the number of
    gradient updates agree (the previous step's training has run), so a resumed run repeats no
    update and skips none.
    """

    def __init__(self, agent, directory: Path, interval: int):
        super().__init__()
        self.agent, self.directory, self.interval = agent, Path(directory), int(interval)

    def _on_rollout_start(self) -> None:
        step = self.agent.num_timesteps
        if step - self.agent._last_checkpoint_step >= self.interval:
            save_checkpoint(self.agent, self.directory)
            self.agent._last_checkpoint_step = step

    def _on_step(self) -> bool:
        return True
