"""An agent's SB3 models in a checkpoint and back: save, load (or play the policy), save while learning.

A corrupt or incomplete latest checkpoint is reported and the previous kept one is used instead;
when none is usable, the error lists why.

Resuming restores everything the checkpoint holds, the training envs' episodes in progress
included (format 4, :mod:`agents.common.sampler_state`): the resumed run is the uninterrupted
one, bit for bit. A checkpoint without them (format 2 or 3, an env that cannot save its
episode, or one whose saved episodes do not fit the envs rebuilt) resumes with the envs reset,
with seeds derived from the seed and the step counter, and says so on stderr.
"""
from __future__ import annotations

import io
import os
import random
import sys
from pathlib import Path
from typing import Any

import numpy as np
import torch as th
from stable_baselines3.common.callbacks import BaseCallback

from agents.common.checkpoint.format import (
    FORMAT_VERSION, POLICY_ONLY_STATE, CheckpointError, WrongAgentError, encode, one_line, read_state,
    verify_checkpoint,
)
from agents.common.checkpoint.store import (
    ChunkLinker, checkpoint_candidates, newest_verified, none_usable, replay_dropped, write_step_directory,
)
from agents.common.replay import ReplayFormatError
from agents.common.sampler_state import NOT_STARTED, restore_sampler_state, sampler_state
from musclebench.envs.state import SimStateError


def save_checkpoint(agent, directory: Path) -> Path:
    """Write a complete checkpoint of ``agent`` under ``directory``; returns the step directory."""
    agent.flush_updates()  # updates queued by ``overlap`` belong to the state being saved
    models = agent._models()
    samplers, not_saved = {}, {}
    for name, model, vecnorm in models:
        samplers[name], why = sampler_state(model, vecnorm)
        if why is not None:
            not_saved[name] = why

    def write(tmp: Path, linker: ChunkLinker) -> None:
        state = {
            "format": FORMAT_VERSION,
            "models": {name: _model_state(model, vecnorm) for name, model, vecnorm in models},
            "rng": rng_states(models[0][1]),
            "extra": agent._extra_state(),
            "samplers": samplers,
        }
        buffer = io.BytesIO()  # serialized first: a full disk is then an OSError naming ENOSPC
        th.save(encode(state), buffer)
        with open(tmp / "state.pt", "wb") as handle:
            handle.write(buffer.getbuffer())
        for name, model, _ in models:
            model.replay_buffer.save(tmp / f"replay_{name}", previous=linker.replay_dir(f"replay_{name}"),
                                     link=linker)

    fields = {
        "agent": agent.name, "env_id": agent.env_id, "seed": agent.seed,
        "config": agent.config.as_dict(), "config_hash": agent.config_hash,
        "models": [name for name, _, _ in models],
        "log_dir": None if agent.log_dir is None else str(agent.log_dir),
        # the same folder from where the checkpoint is, so that a copied or moved run logs where it now is
        LOG_DIR_FROM_ROOT: log_dir_from_root(agent.log_dir, Path(directory)),
        # what a resume continues: the episodes in progress, or fresh ones (and why)
        "episodes_not_saved": not_saved,
    }
    own = getattr(agent, "_checkpoints_of_its_own", None)
    if own is None:
        own = agent._checkpoints_of_its_own = set()
    final = write_step_directory(Path(directory), agent.num_timesteps, write, fields,
                                 keep=max(int(agent.config.checkpoint_keep), 1), own=own)
    own.add(final.resolve())
    return final


POLICY_EXPORT = "policy_export"
"""The manifest field of a checkpoint written by :func:`export_policy`: where its policy came from."""

CRITIC_PREFIXES = ("critic.", "critic_target.")
"""The policy tensors that only training reads (SB3's SAC policy: the twin critics and their targets)."""


def export_policy(directory: Path, dest: Path, agent_class: type) -> Path:
    """Copy the policy of the newest verified checkpoint in ``directory`` into a checkpoint of
    its own under ``dest`` (a checkpoint root); returns its step directory.

    The copy holds what a policy-only load reads and nothing else: per model the policy's
    tensors without the critics (:data:`CRITIC_PREFIXES`), the step and update counters and the
    observation normalization; of the agent's own state what it plays with
    (``agent_class._policy_extra``). Left out: critics, optimizers, RNG states, the training
    envs' episodes in progress and the replay buffer (measured on Legs-Walk DEP-RL's seed 0 at
    3e6 steps: 0.98 MB against an 18.4 MB ``state.pt`` and 6.7 GB of replay). It is the form in which a finished seed of a long
    run travels to another machine (``harness.reference.carry``, docs/harness.md): its manifest
    keeps the source's fields (agent, env, seed, config and its hash) and adds
    :data:`POLICY_EXPORT` (the source step and the SHA-256 of its ``state.pt``);
    ``load_checkpoint(..., policy_only=True)`` plays it with the source's actions, a load for
    training refuses it in one line.

    Raises:
        CheckpointError: no checkpoint under ``directory`` verifies (as a policy-only load
            verifies it), it is of another agent, or ``dest`` cannot be written.
    """
    step_dir, manifest = newest_verified(Path(directory), policy_only=True)
    if manifest["agent"] != agent_class.name:
        raise WrongAgentError(f"checkpoint {step_dir} holds a {manifest['agent']!r} agent, not {agent_class.name!r}")
    state = read_state(step_dir)
    kept = ("num_timesteps", "n_updates", "episode_num", "vecnormalize")
    played = {
        "format": FORMAT_VERSION,
        "models": {name: {"policy": {key: tensor for key, tensor in model["policy"].items()
                                     if not key.startswith(CRITIC_PREFIXES)},
                          **{key: model[key] for key in kept}}
                   for name, model in state["models"].items()},
        "rng": {}, "samplers": {},
        "extra": agent_class._policy_extra(state["extra"]),
    }
    fields = {key: value for key, value in manifest.items()
              if key not in ("format", "num_timesteps", "files", LOG_DIR_FROM_ROOT)}
    # a played policy logs nowhere (restored_log_dir); the source's folder names a machine's path
    fields.update({
        "log_dir": None, "replay_dropped": replay_dropped(manifest),
        "episodes_not_saved": {name: "a policy export holds no episodes" for name in state["models"]},
        POLICY_EXPORT: {"source_step": step_dir.name, "source_format": manifest["format"],
                        "source_state_sha256": manifest["files"][POLICY_ONLY_STATE]["sha256"]},
    })

    def write(tmp: Path, linker: ChunkLinker) -> None:
        buffer = io.BytesIO()
        th.save(encode(played), buffer)
        (tmp / POLICY_ONLY_STATE).write_bytes(buffer.getbuffer())

    return write_step_directory(Path(dest), int(manifest["num_timesteps"]), write, fields, keep=1)


LOG_DIR_FROM_ROOT = "log_dir_from_checkpoints"
"""The manifest field with the agent's ``log_dir`` relative to the checkpoint root, when the log
folder lies in the folder that holds the root (``..`` for the agent's own ``log_dir/checkpoints``,
``../logs`` for a harness seed's ``checkpoints`` beside its ``logs``); absent otherwise."""


def log_dir_from_root(log_dir: Path | None, root: Path) -> str | None:
    """``log_dir`` relative to the checkpoint root ``root``, where it lies in ``root``'s parent folder
    (then a copy of that folder carries both); ``None`` for a log folder elsewhere or none."""
    if log_dir is None:
        return None
    run = root.absolute().parent
    log_dir = Path(os.path.abspath(log_dir))
    if log_dir != run and run not in log_dir.parents:
        return None
    return Path("..", log_dir.relative_to(run)).as_posix()


def restored_log_dir(step_dir: Path, manifest: dict[str, Any], policy_only: bool) -> Path | None:
    """Where an agent loaded from ``step_dir`` writes its logs (TensorBoard, SAR's synergies, its
    own periodic checkpoints): nowhere for a policy played (``policy_only``); the folder the run
    now holds beside its checkpoints, where the manifest places it there (a run copied to
    another folder or machine logs into its copy, never into the original); else the saved one.

    Raises:
        CheckpointError: the manifest's relative log folder is not one a checkpoint writes (it
            climbs out of the run's folder).
    """
    saved = manifest.get("log_dir")
    if policy_only or saved is None:
        return None
    relative = manifest.get(LOG_DIR_FROM_ROOT)
    if relative is None:
        return Path(saved)  # format 4 before the field, or a log folder away from the checkpoints
    parts = Path(relative).parts if isinstance(relative, str) and "\x00" not in relative and len(relative) <= 255 else ()
    if not parts or parts[0] != ".." or ".." in parts[1:] or Path(relative).is_absolute():
        raise CheckpointError(f"{step_dir / 'manifest.json'}: {LOG_DIR_FROM_ROOT} is {relative!r}, not a folder "
                              "beside the checkpoint root ('..' or '../<name>')")
    return Path(os.path.normpath(step_dir.absolute().parent / relative))


def load_checkpoint(directory: Path, agent_class: type, *, policy_only: bool = False, **agent_kwargs):
    """Rebuild an ``agent_class`` agent from a checkpoint and restore its state; training continues with ``learn``.

    ``directory``: a checkpoint root (the newest verified step directory is used, with a message
    on stderr when that is not the one ``latest.json`` names) or one step directory. The
    checkpoint must be of ``agent_class`` (its manifest names the agent); the class to use for
    any checkpoint is ``agents.registry.load_agent``'s business, not this module's.

    ``policy_only``: the agent to *play* the saved policy (``predict``), not to train on: one env
    in this process, an empty one-transition replay buffer, and of the files only ``state.pt``
    verified and read (:func:`policy_config`). Its ``predict`` gives the full load's actions;
    ``learn`` and ``save_checkpoint`` refuse. Loading the final checkpoint of a 3e6-step
    Legs-Walk run this way needs no 7 GB buffer and no 80 envs (a video, a reward breakdown,
    beside a training run).

    Raises:
        CheckpointError: no candidate is complete, uncorrupted and plain data, or the checkpoint
            is of another agent.
    """
    directory = Path(directory)
    problems: list[str] = []
    for step_dir in checkpoint_candidates(directory):
        try:
            agent = _load_step(step_dir, agent_class, agent_kwargs, policy_only)
        except CheckpointError as exc:
            if isinstance(exc, WrongAgentError):
                raise
            problems.append(str(exc))
            print(f"warning: checkpoint {step_dir} is not usable: {exc}", file=sys.stderr)
            continue
        if problems:
            print(f"warning: resuming from the previous checkpoint {step_dir} (step {agent.num_timesteps}) "
                  f"instead", file=sys.stderr)
        return agent
    raise CheckpointError(none_usable(directory, problems))


def policy_config(config: dict[str, Any]) -> dict[str, Any]:
    """A checkpoint's config for playing its policy: one env in this process, a one-transition
    replay buffer. Nothing here shapes the networks, the observation normalization or an
    action: those come from the checkpoint unchanged."""
    return {**config, "n_envs": 1, "n_workers": 0, "buffer_size": 1}


def _load_step(step_dir: Path, agent_class: type, agent_kwargs: dict[str, Any], policy_only: bool = False):
    manifest = verify_checkpoint(step_dir, only=(POLICY_ONLY_STATE,) if policy_only else None)
    if not policy_only and manifest.get(POLICY_EXPORT):
        raise CheckpointError(f"{step_dir}: it holds only the policy of a finished run (exported from its "
                              f"{manifest[POLICY_EXPORT].get('source_step')}: no critics, optimizers or replay "
                              "buffer); its policy can be played or evaluated, not trained further")
    if not policy_only and manifest.get("replay_dropped"):
        raise CheckpointError(f"{step_dir}: its replay buffer was dropped after the run finished "
                              "(harness.reference.publish --drop-replay); its policy can be played or evaluated, "
                              "not trained further")
    if manifest["agent"] != agent_class.name:
        raise WrongAgentError(f"checkpoint {step_dir} holds a {manifest['agent']!r} agent, not {agent_class.name!r}: "
                              f"load it with agents.registry.load_agent, or the {manifest['agent']!r} agent's "
                              "load_checkpoint")
    state = read_state(step_dir)
    if state["format"] != manifest["format"]:
        raise CheckpointError(f"{step_dir / 'state.pt'} has format {state['format']}, its manifest says "
                              f"{manifest['format']}")
    layout = "whole" if manifest["format"] == 2 else "chunks"
    agent_kwargs = {"log_dir": restored_log_dir(step_dir, manifest, policy_only), **agent_kwargs}
    try:
        if policy_only:
            manifest = {**manifest, "config": policy_config(manifest["config"])}
        agent = agent_class._for_restore(manifest, state["extra"], **agent_kwargs)
    except _DOES_NOT_FIT as exc:
        raise CheckpointError(f"{step_dir} does not fit the {manifest.get('agent')} agent it names: "
                              f"{type(exc).__name__}: {one_line(exc)}") from None
    continued = not policy_only
    try:
        for name, model, vecnorm in agent._models():
            if policy_only:
                _restore_played_policy(model, vecnorm, state["models"][name])
            else:
                _restore_model_state(model, vecnorm, state["models"][name])
            if not policy_only:
                model.replay_buffer.load(step_dir / f"replay_{name}", layout=layout)
                notes = manifest.get("episodes_not_saved")
                why = notes.get(name) if isinstance(notes, dict) else None
                if _continue_episodes(step_dir, name, model, vecnorm, state.get("samplers", {}).get(name), why):
                    continue
                continued = continued and why == NOT_STARTED  # then the fresh reset is the uninterrupted one's
            else:
                continued = False
            vecnorm.seed(agent.seed + agent.num_timesteps)
        if policy_only:
            agent._restore_policy_state(state["extra"])
            agent.policy_only = True
        else:
            restore_rng_states(agent._models()[0][1], state["rng"])
            agent._restore_extra_state(state["extra"])
    except ReplayFormatError as exc:
        agent.close()
        raise CheckpointError(str(exc)) from None
    except _DOES_NOT_FIT as exc:
        agent.close()
        raise CheckpointError(f"{step_dir} does not fit the {manifest['agent']} agent it names: "
                              f"{type(exc).__name__}: {one_line(exc)}") from None
    agent.episodes_continued = continued
    agent._last_checkpoint_step = agent.num_timesteps
    agent._checkpoints_of_its_own = {step_dir.resolve()}  # a later save at this step keeps it
    return agent


def _continue_episodes(step_dir: Path, name: str, model, vecnorm, saved: dict[str, Any] | None,
                       why: str | None) -> bool:
    """Put the checkpoint's episodes in progress back into the rebuilt envs; False (with the
    reason on stderr) when the next ``learn`` has to reset them instead. ``why``: the manifest's
    reason for holding none."""
    if saved is None:
        if why != NOT_STARTED:
            print(f"note: checkpoint {step_dir} holds no episodes in progress for {name!r} "
                  f"({why or 'a checkpoint of format 3 or older'}): the training envs start fresh episodes, so the "
                  "run goes on as a valid run of its protocol but not bit for bit the uninterrupted one",
                  file=sys.stderr)
        return False
    try:
        restore_sampler_state(model, vecnorm, saved)
    except (SimStateError, KeyError, TypeError) as exc:
        model._last_obs = model._last_original_obs = None
        print(f"warning: checkpoint {step_dir}: its episodes in progress do not fit the envs rebuilt for {name!r} "
              f"({type(exc).__name__}: {one_line(exc)}); the training envs start fresh episodes", file=sys.stderr)
        return False
    return True


# What restoring a verified but re-signed state of the wrong shapes or types raises.
_DOES_NOT_FIT = (KeyError, ValueError, RuntimeError, TypeError, AttributeError, IndexError, OverflowError)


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
    if "log_ent_coef" in state:
        with th.no_grad():
            model.log_ent_coef.copy_(state["log_ent_coef"])
        model.ent_coef_optimizer.load_state_dict(state["ent_coef_optimizer"])
    _restore_counters_and_normalization(model, vec_normalize, state)


def _restore_played_policy(model, vec_normalize, state: dict[str, Any]) -> None:
    """What ``predict`` reads of a model's state: every policy tensor but the critics' (SB3's
    SAC acts through ``policy.actor`` alone), the counters and the observation normalization.
    A full checkpoint and its :func:`export_policy` copy restore the same actor."""
    loaded = model.policy.load_state_dict(state["policy"], strict=False)
    missing = [key for key in loaded.missing_keys if not key.startswith(CRITIC_PREFIXES)]
    if missing or loaded.unexpected_keys:
        raise KeyError(f"the saved policy lacks {missing[:3]} or holds unknown tensors "
                       f"{list(loaded.unexpected_keys)[:3]}")
    _restore_counters_and_normalization(model, vec_normalize, state)


def _restore_counters_and_normalization(model, vec_normalize, state: dict[str, Any]) -> None:
    model.num_timesteps = state["num_timesteps"]
    model._n_updates = state["n_updates"]
    model._episode_num = state["episode_num"]
    stats = state["vecnormalize"]
    vec_normalize.obs_rms.mean, vec_normalize.obs_rms.var = stats["obs_mean"], stats["obs_var"]
    vec_normalize.obs_rms.count = stats["obs_count"]
    vec_normalize.ret_rms.mean, vec_normalize.ret_rms.var = stats["ret_mean"], stats["ret_var"]
    vec_normalize.ret_rms.count = stats["ret_count"]
    # Until the saved episodes are put back (_continue_episodes), the next learn() would reset the
    # envs (SB3 resets when _last_obs is None).
    model._last_obs = None
    model._last_original_obs = None


def rng_states(model) -> dict[str, Any]:
    return {
        "python": random.getstate(),
        "numpy": np.random.get_state(),
        "torch": th.get_rng_state(),
        "action_space": model.action_space.np_random.bit_generator.state,
    }


def restore_rng_states(model, states: dict[str, Any]) -> None:
    random.setstate(states["python"])
    np.random.set_state(states["numpy"])
    th.set_rng_state(states["torch"])
    model.action_space.np_random.bit_generator.state = states["action_space"]
