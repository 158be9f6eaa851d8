"""n-step returns on the compact replay buffer (DEP-RL's "Return steps 2", Table A.3).

:class:`NStepCompactReplayBuffer` stores exactly what :class:`agents.common.replay.CompactReplayBuffer`
stores; only sampling differs. A sampled transition ``t`` of env ``e`` looks ahead up to
``n_steps - 1`` more transitions of the same env and stops early at the first that ends an
episode (terminated or truncated) and at the newest stored one (``pos - 1``; the slot ``pos``
holds its next observation, and when the buffer is full the oldest slot is never reached). With
``d`` the last transition used:

    reward = sum_{k=0}^{d-t} gamma^k r_{t+k},   discount = gamma^(d-t+1),
    next observation = that of ``d`` (the true final observation if ``d`` was truncated),
    done = ``d`` terminated.

SB3's SAC bootstraps with the sample's ``discounts``. ``n_steps = 1`` samples exactly what the
parent samples (same random draws, same values).
"""
from __future__ import annotations

import numpy as np
from stable_baselines3.common.type_aliases import ReplayBufferSamples

from agents.common.replay import CompactReplayBuffer


class NStepCompactReplayBuffer(CompactReplayBuffer):
    def __init__(self, *args, n_steps: int = 1, gamma: float = 0.99, **kwargs):
        super().__init__(*args, **kwargs)
        if n_steps < 1:
            raise ValueError(f"n_steps must be >= 1, got {n_steps}")
        self.n_steps, self.gamma = int(n_steps), float(gamma)

    def _get_samples(self, batch_inds: np.ndarray, env=None) -> ReplayBufferSamples:
        if self.n_steps == 1:
            return super()._get_samples(batch_inds, env)
        env_indices = np.random.randint(0, high=self.n_envs, size=(len(batch_inds),))
        size = self.buffer_size
        # transitions stored after t in this env's stream: up to the newest one, pos - 1
        ahead = (self.pos - 1 - batch_inds) % size
        offsets = np.arange(self.n_steps)
        rows = (batch_inds[:, None] + offsets) % size
        cols = env_indices[:, None]
        ends = (self.dones[rows, cols] > 0) | (self.timeouts[rows, cols] > 0)
        usable = offsets[None, :] <= ahead[:, None]
        ends &= usable
        # the last transition used: the first that ends an episode, else as far as is stored
        last = np.where(ends.any(axis=1), ends.argmax(axis=1), np.minimum(ahead, self.n_steps - 1))
        used = offsets[None, :] <= last[:, None]
        rewards = self._normalize_reward(self.rewards[rows, cols], env)
        rewards = (rewards * (self.gamma ** offsets)[None, :] * used).sum(axis=1, keepdims=True)
        discounts = (self.gamma ** (last + 1)).reshape(-1, 1).astype(np.float32)
        final = rows[np.arange(len(batch_inds)), last]
        next_obs = self.observations[(final + 1) % size, env_indices]
        self._restore_final_observations(next_obs, final, env_indices)
        data = (
            self._normalize_obs(self.observations[batch_inds, env_indices], env),
            self.actions[batch_inds, env_indices],
            self._normalize_obs(next_obs, env),
            (self.dones[final, env_indices] * (1 - self.timeouts[final, env_indices])).reshape(-1, 1),
            rewards.astype(np.float32),
        )
        return ReplayBufferSamples(*tuple(map(self.to_torch, data)), discounts=self.to_torch(discounts))
