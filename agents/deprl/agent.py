"""DEP-RL (Schumacher et al., ICLR 2023) on this project's SAC: DEP takes over from the policy for stretches.

The paper's baseline (Tables A.3/A.4; docs/agents.md, "DEP-RL"). The training envs are wrapped,
under the observation normalization, in a :class:`DepSwitchVecWrapper`: at every vectorized step
it runs one DEP controller per env (:mod:`agents.deprl.dep`) on the muscle lengths read from the
raw observation (the env's ``observation_layout`` block ``dep_sensors``), asks the
:class:`agents.deprl.dep.InterventionSchedule` which envs DEP drives, and replaces those envs'
policy actions by DEP's. The replay buffer stores the executed actions (:class:`DepSAC`), with
n-step returns (``n_step``; :mod:`agents.deprl.replay`).

The prefill (``dep_warmup_steps``, upstream's ``steps_before_batches``): while fewer than
``dep_warmup_steps`` environment steps (summed over the envs) have been taken, DEP drives every
env, its controller learning from the first step, and the replay stores DEP's executed actions;
SAC's first gradient update comes after it (SB3's ``learning_starts`` is raised to
``dep_warmup_steps`` when that is larger), as in the ``deprl`` package (0.3.2), whose agent acts
with DEP alone and whose replay gives no batch before ``steps_before_batches``. DEP's learning
step for the next vectorized step runs right after the actions went to the sampler's workers,
while they step.

``predict`` is the policy's (evaluation never uses DEP). Checkpoints hold the controllers' and
the schedule's state as plain arrays (:meth:`DepRLAgent._extra_state`).
"""
from __future__ import annotations

import dataclasses
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import VecEnvWrapper

from agents.common.agent import Agent
from agents.common.config import SACConfig
from agents.common.loop import MuscleSAC
from agents.deprl.dep import DEP, NORMALIZATIONS, Q_NORMS, InterventionSchedule
from agents.deprl.replay import NStepCompactReplayBuffer

SCHEDULE_SEED_OFFSET = 7_919  # the schedule's generator: seed + this (apart from SB3's seeding)


class DepSwitchVecWrapper(VecEnvWrapper):
    """Replaces the actions of the envs DEP drives; :attr:`executed` holds what the envs received.

    ``sensors``: indices of the raw observation that DEP reads (one per muscle).
    """

    def __init__(self, venv, sensors: np.ndarray, dep: DEP, schedule: InterventionSchedule):
        super().__init__(venv)
        n_muscles = int(venv.action_space.shape[0])
        if len(sensors) != n_muscles or dep.n != n_muscles or dep.n_env != venv.num_envs:
            raise ValueError(f"DEP needs one sensor per muscle ({n_muscles}) and one controller per env "
                             f"({venv.num_envs}); got {len(sensors)} sensors, {dep.n_env} x {dep.n} controllers")
        self.sensors, self.dep, self.schedule = np.asarray(sensors, dtype=np.int64), dep, schedule
        low, high = venv.action_space.low.astype(np.float64), venv.action_space.high.astype(np.float64)
        self._low, self._half_range = low, (high - low) / 2.0
        self.warmup = False  # set by DepSAC before each step: DEP drives every env
        self.executed: np.ndarray | None = None
        self.intervening = np.zeros(venv.num_envs, dtype=bool)
        self._observation: np.ndarray | None = None

    def dep_action(self, excitation: np.ndarray) -> np.ndarray:
        """DEP's excitation in [-1, 1] mapped linearly onto the env's action space."""
        return (self._low + (excitation + 1.0) * self._half_range).astype(self.action_space.dtype)

    def reset(self):
        observation = self.venv.reset()
        self._observation = observation
        self.schedule.new_episodes(np.ones(self.num_envs, dtype=bool))
        return observation

    def step_async(self, actions: np.ndarray) -> None:
        if self._observation is None:
            raise RuntimeError("DepSwitchVecWrapper: step before reset")
        executed = np.array(actions, dtype=self.action_space.dtype).reshape(self.num_envs, -1)
        excitation = self.dep.act(self._observation[:, self.sensors])
        mask = self.schedule.step(force=self.warmup)
        if mask.any():
            executed[mask] = self.dep_action(excitation[mask])
        self.executed, self.intervening = executed, mask
        self.venv.step_async(executed)
        self.dep.learn()  # for the next step, while the workers step this one

    def step_wait(self):
        observation, rewards, dones, infos = self.venv.step_wait()
        self._observation = observation
        self.schedule.new_episodes(dones)
        return observation, rewards, dones, infos


class DepSAC(MuscleSAC):
    """MuscleSAC whose replay buffer receives the executed actions (DEP's where DEP drove)."""

    dep_switch: DepSwitchVecWrapper | None = None
    dep_warmup_steps: int = 0  # the prefill: DEP drives every env while num_timesteps < this

    def _sample_action(self, learning_starts, action_noise=None, n_envs=1):
        actions = super()._sample_action(learning_starts, action_noise, n_envs)
        if self.dep_switch is not None:
            self.dep_switch.warmup = self.num_timesteps < self.dep_warmup_steps
        return actions

    def _store_transition(self, replay_buffer, buffer_action, new_obs, reward, dones, infos) -> None:
        if self.dep_switch is not None and self.dep_switch.executed is not None:
            buffer_action = self.policy.scale_action(self.dep_switch.executed)
        super()._store_transition(replay_buffer, buffer_action, new_obs, reward, dones, infos)


@dataclasses.dataclass(frozen=True)
class DepRLConfig(SACConfig):
    """SAC's settings plus DEP-RL's own (``agents/configs/deprl.yaml``; Tables A.3/A.4)."""

    dep_kappa: float
    dep_tau: int
    dep_time_dist: int
    dep_buffer_size: int
    dep_bias_rate: float
    dep_s4avg: int
    dep_sensor_delay: int
    dep_regularization: float
    dep_normalization: str
    dep_q_norm: str
    dep_with_learning: bool
    dep_sensors: str | list[int]
    dep_warmup_steps: int
    intervention_proba: float
    intervention_length: int
    test_episode_every: int
    n_step: int

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.dep_normalization not in NORMALIZATIONS:
            raise ValueError(f"config key 'dep_normalization' must be one of {', '.join(NORMALIZATIONS)}; "
                             f"got {self.dep_normalization!r}")
        if self.dep_q_norm not in Q_NORMS:
            raise ValueError(f"config key 'dep_q_norm' must be one of {', '.join(Q_NORMS)}; got {self.dep_q_norm!r}")
        if not 0.0 <= self.intervention_proba <= 1.0:
            raise ValueError(f"config key 'intervention_proba' must lie in [0, 1], got {self.intervention_proba!r}")
        for key, low in (("dep_kappa", 0), ("dep_bias_rate", 0), ("test_episode_every", 0), ("dep_warmup_steps", 0)):
            if getattr(self, key) < low or (key == "dep_kappa" and self.dep_kappa == 0):
                raise ValueError(f"config key {key!r} must be {'>' if key == 'dep_kappa' else '>='} 0, "
                                 f"got {getattr(self, key)!r}")
        for key, low in (("dep_tau", 3), ("dep_time_dist", 0), ("dep_s4avg", 1), ("dep_sensor_delay", 1),
                         ("intervention_length", 1), ("n_step", 1)):
            if getattr(self, key) < low:
                raise ValueError(f"config key {key!r} must be >= {low}, got {getattr(self, key)!r}")
        if self.dep_buffer_size < self.dep_tau + self.dep_time_dist:
            raise ValueError(f"config key 'dep_buffer_size' ({self.dep_buffer_size}) must hold dep_tau + "
                             f"dep_time_dist = {self.dep_tau + self.dep_time_dist} sensor readings")


def sensor_indices(env_id: str, sensors: str | list[int], n_muscles: int) -> np.ndarray:
    """Indices of the observation DEP reads: the ``observation_layout`` block named ``sensors``
    (read once from a probe env), or the given list; one per muscle."""
    if isinstance(sensors, str):
        probe = gym.make(env_id)
        try:
            layout = getattr(probe.unwrapped, "observation_layout", None)
            if layout is None or sensors not in layout.slices:
                known = [] if layout is None else list(layout.names)
                raise ValueError(f"DEP-RL on {env_id}: the observation has no block {sensors!r} (blocks: {known}); "
                                 "set dep_sensors to a block name or a list of observation indices")
            block = layout.slices[sensors]
            indices = np.arange(block.start, block.stop)
        finally:
            probe.close()
    else:
        indices = np.asarray(sensors, dtype=np.int64)
    if indices.shape != (n_muscles,):
        raise ValueError(f"DEP-RL on {env_id}: DEP needs one sensor per muscle ({n_muscles}), "
                         f"dep_sensors gives {indices.size}")
    return indices


class DepRLAgent(Agent):
    """DEP-RL: SAC whose training envs DEP drives during interventions (module docstring)."""

    name = "deprl"
    config_files = ("sac", "deprl")
    config_class = DepRLConfig
    model_class = DepSAC

    def _action_wrapper(self):
        return self._switch

    def _switch(self, venv) -> DepSwitchVecWrapper:
        config = self.config
        n_muscles = int(venv.action_space.shape[0])
        sensors = sensor_indices(self.env_id, config.dep_sensors, n_muscles)
        dep = DEP(venv.num_envs, n_muscles, kappa=config.dep_kappa, tau=config.dep_tau,
                  time_dist=config.dep_time_dist, buffer_size=config.dep_buffer_size,
                  bias_rate=config.dep_bias_rate, s4avg=config.dep_s4avg, sensor_delay=config.dep_sensor_delay,
                  regularization=config.dep_regularization, normalization=config.dep_normalization,
                  q_norm=config.dep_q_norm, with_learning=config.dep_with_learning)
        schedule = InterventionSchedule(venv.num_envs, config.intervention_proba, config.intervention_length,
                                        config.test_episode_every, seed=self.seed + SCHEDULE_SEED_OFFSET)
        self.dep_switch = DepSwitchVecWrapper(venv, sensors, dep, schedule)
        return self.dep_switch

    def _replay_buffer(self, config) -> tuple[type, dict[str, Any]]:
        return NStepCompactReplayBuffer, {"n_steps": int(config.n_step), "gamma": float(config.gamma)}

    @property
    def training_starts(self) -> int:
        """SB3's ``learning_starts`` of the model: the first gradient update comes after the prefill."""
        return max(int(self.config.learning_starts), int(self.config.dep_warmup_steps))

    def _build(self) -> None:
        super()._build()
        self.model.dep_switch = self.dep_switch
        self.model.dep_warmup_steps = int(self.config.dep_warmup_steps)
        self.model.learning_starts = self.training_starts

    def _extra_state(self) -> dict[str, Any]:
        return {"dep": self.dep_switch.dep.state(), "schedule": self.dep_switch.schedule.state()}

    def _restore_extra_state(self, state: dict[str, Any]) -> None:
        self.dep_switch.dep.load_state(state["dep"])
        self.dep_switch.schedule.load_state(state["schedule"])

    def _restore_policy_state(self, state: dict[str, Any]) -> None:
        # DEP and its intervention schedule only explore during training (one row per training
        # env); predict never goes through them.
        pass

    @classmethod
    def _policy_extra(cls, extra: dict[str, Any]) -> dict[str, Any]:
        return {}  # DEP's controller state: 5.9 MB at Legs-Walk's 80 envs, none of it plays
