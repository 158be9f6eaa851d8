"""A tiny muscle-driven task for testing the agents in seconds.

``agents.toy_task:PointMassMuscles-v0``: a point mass in the plane pulled by six "muscles". Muscles
``i`` and ``i + 3`` pull along the same direction (0, 120 and 240 degrees) with gains 1.0 and
0.7, so the task has a real synergy structure (``GROUPS``). Each muscle has the paper's sigmoid
excitation ``1 / (1 + exp(-5 (a - 0.5)))`` and first-order activation dynamics; muscles only pull.

| obs slice | content |
|---|---|
| 0:2 | position (target at the origin) |
| 2:4 | velocity |
| 4:10 | muscle activations |

Reward: ``-|position|`` per step; 50 steps per episode (time limit, no termination). A policy
that does not steer (zero net force) scores about -38 on average, a good one about -10.

``FALL_ENV_ID`` is the same task with a termination: the episode also ends when the mass leaves
the disc of radius ``fall_radius`` = 1.2 (a "fall"), so that tests see terminations, truncations
and auto-resets together.
"""
from __future__ import annotations

import gymnasium as gym
import numpy as np

from musclebench.envs.state import SimStateError, generator_state, plain_attributes, restore_attributes, set_generator_state

GROUPS = [[0, 3], [1, 4], [2, 5]]
ENV_ID = "agents.toy_task:PointMassMuscles-v0"
FALL_ENV_ID = "agents.toy_task:PointMassMusclesFall-v0"
MAX_EPISODE_STEPS = 50


class PointMassMuscles(gym.Env):
    metadata = {"render_modes": []}

    def __init__(self, max_force: float = 4.0, damping: float = 2.0, dt: float = 0.05,
                 fall_radius: float | None = None):
        angles = np.deg2rad([0.0, 120.0, 240.0, 0.0, 120.0, 240.0])
        gains = np.array([1.0, 1.0, 1.0, 0.7, 0.7, 0.7])
        self._pull = (np.stack([np.cos(angles), np.sin(angles)], axis=1) * gains[:, None] * max_force)
        self.damping, self.dt = damping, dt
        self.fall_radius = None if fall_radius is None else float(fall_radius)
        self.n_muscles = 6
        self.action_space = gym.spaces.Box(-1.0, 1.0, (6,), dtype=np.float32)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (10,), dtype=np.float32)
        self._state = np.zeros(10)

    def muscle_activations(self) -> np.ndarray:
        return self._state[4:].copy()

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self._state[:] = 0.0
        self._state[:2] = self.np_random.uniform(-1.0, 1.0, 2)
        return self._state.astype(np.float32), {}

    def get_sim_state(self) -> dict:
        """The episode in progress as plain data (as ``MuscleEnv.get_sim_state``): a checkpoint resumes it."""
        return {"env": type(self).__qualname__, "rng": generator_state(self._np_random),
                "attributes": plain_attributes(self)}

    def set_sim_state(self, state: dict) -> None:
        if state.get("env") != type(self).__qualname__:
            raise SimStateError(f"the saved episode state is of a {state.get('env')!r} env, not a PointMassMuscles")
        restore_attributes(self, state["attributes"], type(self).__qualname__)
        if state["rng"] is not None:
            set_generator_state(self.np_random, state["rng"], type(self).__qualname__)

    def step(self, action):
        action = np.asarray(action, dtype=np.float64)
        if action.shape != (6,) or not np.isfinite(action).all():
            raise ValueError(f"PointMassMuscles: action must be 6 finite numbers, got {action!r}")
        excitation = 1.0 / (1.0 + np.exp(-5.0 * (action - 0.5)))
        activation = self._state[4:]
        activation += 0.5 * (excitation - activation)
        force = activation @ self._pull
        velocity = self._state[2:4]
        velocity += self.dt * (force - self.damping * velocity)
        self._state[:2] += self.dt * velocity
        distance = float(np.linalg.norm(self._state[:2]))
        fell = self.fall_radius is not None and distance > self.fall_radius
        return self._state.astype(np.float32), -distance, fell, False, {}


def mean_return(agent, episodes: int = 10, env_id: str = ENV_ID) -> float:
    """Mean return of ``agent.predict`` (deterministic) over ``episodes`` episodes on seeds 1000.."""
    env = gym.make(env_id)
    returns = []
    try:
        for episode in range(episodes):
            observation, _ = env.reset(seed=1000 + episode)
            total, done = 0.0, False
            while not done:
                observation, reward, terminated, truncated, _ = env.step(agent.predict(observation))
                total += reward
                done = terminated or truncated
            returns.append(total)
    finally:
        env.close()
    return float(np.mean(returns))


if "PointMassMuscles-v0" not in gym.registry:
    gym.register("PointMassMuscles-v0", entry_point=PointMassMuscles, max_episode_steps=MAX_EPISODE_STEPS)
if "PointMassMusclesFall-v0" not in gym.registry:
    gym.register("PointMassMusclesFall-v0", entry_point=PointMassMuscles, max_episode_steps=MAX_EPISODE_STEPS,
                 kwargs={"fall_radius": 1.2})
