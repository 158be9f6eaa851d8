"""The n-step replay buffer of DEP-RL (agents/deprl/replay.py): one step samples as the compact
buffer, more steps sum the rewards and stop at episode ends."""
from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import torch as th

from agents.common.replay import CompactReplayBuffer
from agents.deprl import NStepCompactReplayBuffer


def filled_buffer(buffer_class, **kwargs):
    obs_space = gym.spaces.Box(-np.inf, np.inf, (3,), np.float32)
    act_space = gym.spaces.Box(-1, 1, (2,), np.float32)
    buffer = buffer_class(80, obs_space, act_space, n_envs=2, min_episode_steps=4, **kwargs)
    rng = np.random.default_rng(0)
    obs = rng.normal(size=(2, 3)).astype(np.float32)
    for t in range(30):
        next_obs = rng.normal(size=(2, 3)).astype(np.float32)
        done = np.array([t % 7 == 6, t % 5 == 4])
        infos = [{"TimeLimit.truncated": bool(t % 14 == 13)}, {}]
        buffer.add(obs, next_obs, rng.uniform(-1, 1, (2, 2)), np.array([t, 100 + t], np.float32), done, infos)
        obs = next_obs
    return buffer


def test_n_step_buffer_with_one_step_samples_as_the_compact_buffer():
    a, b = filled_buffer(CompactReplayBuffer), filled_buffer(NStepCompactReplayBuffer, n_steps=1, gamma=0.9)
    np.random.seed(4)
    x = a.sample(64)
    np.random.seed(4)
    y = b.sample(64)
    for field in ("observations", "actions", "next_observations", "dones", "rewards"):
        assert th.equal(getattr(x, field), getattr(y, field)), field


def test_n_step_buffer_sums_rewards_and_stops_at_episode_ends():
    buffer = filled_buffer(NStepCompactReplayBuffer, n_steps=2, gamma=0.5)
    rows = np.arange(30)
    np.random.seed(0)
    envs = np.random.randint(0, 2, size=30)  # the env of each sample, as _get_samples draws it
    np.random.seed(0)
    samples = buffer._get_samples(rows)
    assert buffer.dones.any() and buffer.timeouts.any()
    for t, e in zip(rows, envs, strict=True):
        ends = bool(buffer.dones[t, e]) or bool(buffer.timeouts[t, e]) or t == 29  # 29: the newest
        reward = buffer.rewards[t, e] + (0 if ends else 0.5 * buffer.rewards[t + 1, e])
        final = t if ends else t + 1
        assert samples.rewards[t, 0].item() == pytest.approx(reward)
        assert samples.discounts[t, 0].item() == pytest.approx(0.5 if ends else 0.25)
        assert samples.dones[t, 0].item() == buffer.dones[final, e] * (1 - buffer.timeouts[final, e])
        expected = (buffer.final_observations[e, buffer.final_slot[final, e]] if buffer.timeouts[final, e]
                    else buffer.observations[final + 1, e])
        np.testing.assert_array_equal(samples.next_observations[t].numpy(), expected)
