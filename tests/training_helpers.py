"""What the training-loop tests share (tests/test_agents/test_training_loop.py, tests/test_agents/test_precision.py,
tests/test_agents/test_update.py): a small agent on the toy task that falls, and exact comparisons of runs."""
from __future__ import annotations

import numpy as np
import torch as th

from agents import toy_task
from agents.sac import SACAgent


ENV = toy_task.FALL_ENV_ID
N_ENVS = 4
GRADIENT_STEPS = 2
CONFIG = dict(net_arch=[32, 32], gradient_steps=GRADIENT_STEPS, n_workers=1, buffer_size=5000, learning_starts=64,
              learning_rate_schedule="constant", torch_threads=1)
STEPS = 600  # 150 vectorized steps: dozens of terminations and truncations


def make(agent_class=SACAgent, overlap=True, seed=5, **extra):
    return agent_class(ENV, seed=seed, config_overrides={**CONFIG, "overlap": overlap, **extra}, n_envs=N_ENVS)


def replay(agent):
    buffer = agent.model.replay_buffer
    filled = buffer.pos
    return {name: getattr(buffer, name)[: filled + 1].copy()
            for name in ("observations", "actions", "rewards", "dones", "timeouts")}


def policy_state(agent):
    return {key: value.clone() for key, value in agent.model.policy.state_dict().items()}


def assert_same_run(runs):
    """Two runs' replays and policy states agree exactly; returns the first run's state."""
    (replay_a, state_a), (replay_b, state_b) = runs
    for key in replay_a:
        np.testing.assert_array_equal(replay_a[key], replay_b[key], err_msg=key)
    assert_same_state(state_a, state_b)
    return state_a


def assert_same_state(a, b):
    for key, value in a.items():
        assert th.equal(value, b[key]), key
