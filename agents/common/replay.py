"""A replay buffer that stores each observation once, in float32, and still bootstraps through time limits.

SB3's ``ReplayBuffer(optimize_memory_usage=True)`` keeps one observation array and reads the next
observation of transition ``t`` from slot ``t + 1``. With vectorized envs that auto-reset, slot
``t + 1`` of an env whose episode ended holds the first observation of the *next* episode, not
the terminal one. For a termination that is harmless (the target is masked by ``done``); for a
time-limit truncation the target must bootstrap from the true final observation, which is why
SB3 refuses ``handle_timeout_termination=True`` together with the optimization.

:class:`CompactReplayBuffer` lifts that restriction: truncated transitions (at most one per
episode) put their final observation in a small side store, and sampling substitutes it.
The side store is per env and sized ``ceil(buffer_size / min_episode_steps) + 2`` slots, which
is enough because an env can truncate at most once every ``min_episode_steps`` steps (the time
limit). An owner table checks every lookup, so a too-small side store fails loudly instead of
returning a wrong observation.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.buffers import ReplayBuffer
from stable_baselines3.common.type_aliases import ReplayBufferSamples


class CompactReplayBuffer(ReplayBuffer):
    """Float32 observations stored once; exact next observations for truncated transitions.

    ``min_episode_steps`` is the shortest number of steps after which the env can be truncated
    (its time limit); it sizes the side store of final observations.
    """

    def __init__(
        self,
        buffer_size: int,
        observation_space,
        action_space,
        device="auto",
        n_envs: int = 1,
        optimize_memory_usage: bool = True,
        handle_timeout_termination: bool = True,
        min_episode_steps: int = 1,
    ):
        if not optimize_memory_usage or not handle_timeout_termination:
            raise ValueError(
                "CompactReplayBuffer always stores observations once and handles time limits; "
                "use SB3's ReplayBuffer for other combinations"
            )
        if min_episode_steps < 1:
            raise ValueError(f"min_episode_steps must be >= 1, got {min_episode_steps}")
        super().__init__(
            buffer_size, observation_space, action_space, device, n_envs=n_envs,
            optimize_memory_usage=True, handle_timeout_termination=False,
        )
        self.handle_timeout_termination = True
        if self.observations.dtype == np.float64:  # halve memory; the networks compute in float32
            self.observations = np.zeros(self.observations.shape, dtype=np.float32)
        self.final_capacity = -(-self.buffer_size // min_episode_steps) + 2
        self.final_observations = np.zeros(
            (self.n_envs, self.final_capacity, *self.obs_shape), dtype=self.observations.dtype
        )
        # Which buffer slot owns each side-store entry (-1: none), and where each slot's final obs is.
        self.final_owner = np.full((self.n_envs, self.final_capacity), -1, dtype=np.int64)
        self.final_slot = np.full((self.buffer_size, self.n_envs), -1, dtype=np.int32)
        self.final_cursor = np.zeros(self.n_envs, dtype=np.int64)

    def add(self, obs, next_obs, action, reward, done, infos: list[dict[str, Any]]) -> None:
        pos = self.pos
        self.final_slot[pos] = -1
        super().add(obs, next_obs, action, reward, done, infos)
        for env_index, info in enumerate(infos):
            truncated = bool(info.get("TimeLimit.truncated", False))
            self.timeouts[pos, env_index] = truncated
            if truncated:
                cursor = int(self.final_cursor[env_index])
                self.final_observations[env_index, cursor] = next_obs[env_index]
                self.final_owner[env_index, cursor] = pos
                self.final_slot[pos, env_index] = cursor
                self.final_cursor[env_index] = (cursor + 1) % self.final_capacity

    def _restore_final_observations(self, next_obs: np.ndarray, rows: np.ndarray, env_indices: np.ndarray) -> None:
        """``next_obs[i]`` = the true final observation where transition (rows[i], env_indices[i])
        was truncated (the side store), in place."""
        truncated = np.flatnonzero(self.timeouts[rows, env_indices])
        if truncated.size:
            rows, envs = rows[truncated], env_indices[truncated]
            slots = self.final_slot[rows, envs]
            if np.any(slots < 0) or np.any(self.final_owner[envs, slots] != rows):
                raise RuntimeError(
                    f"{type(self).__name__}: a truncated transition lost its final observation; "
                    "min_episode_steps is larger than the env's shortest truncated episode"
                )
            next_obs[truncated] = self.final_observations[envs, slots]

    def _get_samples(self, batch_inds: np.ndarray, env=None) -> ReplayBufferSamples:
        env_indices = np.random.randint(0, high=self.n_envs, size=(len(batch_inds),))
        next_obs = self.observations[(batch_inds + 1) % self.buffer_size, env_indices]
        self._restore_final_observations(next_obs, batch_inds, env_indices)
        data = (
            self._normalize_obs(self.observations[batch_inds, env_indices], env),
            self.actions[batch_inds, env_indices],
            self._normalize_obs(next_obs, env),
            (self.dones[batch_inds, env_indices] * (1 - self.timeouts[batch_inds, env_indices])).reshape(-1, 1),
            self._normalize_reward(self.rewards[batch_inds, env_indices].reshape(-1, 1), env),
        )
        return ReplayBufferSamples(*tuple(map(self.to_torch, data)))

    # ------------------------------------------------------------------ persistence
    _ARRAYS = ("observations", "actions", "rewards", "dones", "timeouts", "final_observations",
               "final_owner", "final_slot", "final_cursor")

    def nbytes(self) -> int:
        """Bytes held by the stored arrays (what a full buffer occupies in memory)."""
        return int(sum(getattr(self, name).nbytes for name in self._ARRAYS))

    def save(self, directory: Path) -> None:
        """Write the filled part of every array as ``.npy`` files into ``directory``."""
        directory.mkdir(parents=True, exist_ok=True)
        filled = self.buffer_size if self.full else self.pos
        for name in self._ARRAYS:
            array = getattr(self, name)
            if name in ("observations", "actions", "rewards", "dones", "timeouts", "final_slot"):
                # slot pos holds the next observation of the last transition: keep it too
                array = array[: min(filled + 1, self.buffer_size)]
            with open(directory / f"{name}.npy", "wb") as handle:
                np.save(handle, array)
                handle.flush()
        np.save(directory / "position.npy", np.array([self.pos, int(self.full)], dtype=np.int64))

    def load(self, directory: Path) -> None:
        """Fill this (freshly allocated, same-shaped) buffer from :meth:`save` output."""
        for name in self._ARRAYS:
            stored = np.load(directory / f"{name}.npy", mmap_mode="r")
            target = getattr(self, name)
            if stored.shape[1:] != target.shape[1:] or stored.shape[0] > target.shape[0]:
                raise ValueError(
                    f"replay buffer file {directory / name}.npy has shape {stored.shape}, "
                    f"incompatible with this buffer's {target.shape}"
                )
            target[: stored.shape[0]] = stored
        self.pos, full = (int(v) for v in np.load(directory / "position.npy"))
        self.full = bool(full)
