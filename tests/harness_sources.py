"""The agent sources the harness's tests run: a small contract agent (docs/agent_api.md) and
its :class:`harness.sources.AgentSource`, with the helpers the tests share.

:class:`LinearRandomSearch` is a small but real learner that satisfies the agent contract and
resumes exactly, so that the harness's own behaviour (chunks, checkpoints, resume, failures) is
checked in seconds. Imported as ``harness_sources`` (``tests/`` is on ``sys.path``).
"""
from __future__ import annotations

import contextlib
import hashlib
import json
import os
from pathlib import Path

import gymnasium
import numpy as np

import musclebench  # noqa: F401  registers the ids

from harness.sources import AgentSource
from harness.spec import PROGRESS_FILE, Layout, RunSpec

ENV = "musclebench/MyoLegsWalk-v0"
# The --set options that make a reference agent's run on ENV take seconds (the envs in this process).
SMALL = ["--set", "learning_starts=20", "--set", "batch_size=32", "--set", "buffer_size=1000",
         "--set", "n_workers=0"]


def linear_config(overrides: dict | None, n_envs: int | None) -> tuple[dict, str]:
    """(config, hash) of a new :class:`LinearRandomSearch` made with ``overrides`` and ``n_envs``."""
    config = {"step_size": 0.05, "noise": 0.05, "rollout_steps": 40, "n_envs": int(n_envs or 1)}
    config.update(overrides or {})
    return config, hashlib.sha256(json.dumps(config, sort_keys=True).encode()).hexdigest()[:12]


class LinearRandomSearch:
    """Basic random search (antithetic perturbations) on a linear policy of normalized observations.

    Honest about steps: ``learn(k)`` steps the environment exactly ``k`` times. Checkpoints hold
    weights, observation statistics, the step counter and the RNG state, so a resumed run
    reproduces an uninterrupted one bit for bit.
    """

    name = "linear"

    def __init__(self, env_id, *, seed=0, config_overrides=None, n_envs=None, log_dir=None, _state=None):
        self.env_id = env_id
        self.seed = int(seed)
        self.config, self.config_hash = linear_config(config_overrides, n_envs)
        self.env = gymnasium.make(env_id)
        obs_size = self.env.observation_space.shape[0]
        act_size = self.env.action_space.shape[0]
        self.rng = np.random.default_rng(seed)
        self.weights = np.zeros((act_size, obs_size))
        self.obs_sum = np.zeros(obs_size)
        self.obs_sq_sum = np.zeros(obs_size)
        self.obs_count = 0
        self._num_timesteps = 0
        if _state is not None:
            self.weights = _state["weights"]
            self.obs_sum, self.obs_sq_sum = _state["obs_sum"], _state["obs_sq_sum"]
            self.obs_count = int(_state["obs_count"])
            self._num_timesteps = int(_state["num_timesteps"])
            self.rng.bit_generator.state = json.loads(str(_state["rng"]))

    @property
    def num_timesteps(self):
        return self._num_timesteps

    def _normalize(self, observation):
        if self.obs_count < 2:
            return np.asarray(observation, dtype=np.float64)
        mean = self.obs_sum / self.obs_count
        std = np.sqrt(np.maximum(self.obs_sq_sum / self.obs_count - mean**2, 1e-8))
        return np.clip((observation - mean) / std, -10, 10)

    def _act(self, weights, observation):
        return np.clip(weights @ self._normalize(observation), -1, 1).astype(np.float32)

    def _rollout(self, weights, seed, target):
        observation, _ = self.env.reset(seed=seed)
        total = 0.0
        for _ in range(self.config["rollout_steps"]):
            if self._num_timesteps >= target:
                break
            observation, reward, terminated, truncated, _ = self.env.step(self._act(weights, observation))
            self._num_timesteps += 1
            self.obs_sum += observation
            self.obs_sq_sum += np.square(observation, dtype=np.float64)
            self.obs_count += 1
            total += reward
            if terminated or truncated:
                break
        return total

    def learn(self, steps, *, on_step=None):
        target = self._num_timesteps + int(steps)
        while self._num_timesteps < target:
            delta = self.rng.standard_normal(self.weights.shape)
            seed = int(self.rng.integers(2**31))
            noise = self.config["noise"]
            plus = self._rollout(self.weights + noise * delta, seed, target)
            minus = self._rollout(self.weights - noise * delta, seed, target)
            self.weights += self.config["step_size"] * (plus - minus) * delta / max(abs(plus) + abs(minus), 1e-8)

    def predict(self, observation, deterministic=True):
        return self._act(self.weights, np.asarray(observation))

    def save_checkpoint(self, directory):
        directory = Path(directory)
        directory.mkdir(parents=True, exist_ok=True)
        tmp = directory / "state.tmp.npz"
        np.savez(tmp, weights=self.weights, obs_sum=self.obs_sum, obs_sq_sum=self.obs_sq_sum,
                 obs_count=self.obs_count, num_timesteps=self._num_timesteps,
                 rng=json.dumps(self.rng.bit_generator.state), config=json.dumps(self.config), seed=self.seed,
                 env_id=self.env_id)
        os.replace(tmp, directory / "state.npz")
        return directory

    @classmethod
    def load_checkpoint(cls, directory):
        with np.load(Path(directory) / "state.npz") as data:
            state = {k: data[k] for k in data.files}
        config = json.loads(str(state["config"]))
        return cls(str(state["env_id"]), seed=int(state["seed"]), config_overrides=config, _state=state)

    def close(self):
        self.env.close()


class LinearSource(AgentSource):
    """An agent source holding the contract agent; ``crash_at``/``fail_seed`` inject faults."""

    def __init__(self, *, crash_at=None, fail_seed=None):
        self.crash_at = crash_at  # (seed, n): KeyboardInterrupt in the n-th learn call of seed
        self.fail_seed = fail_seed

    def names(self):
        return ("linear",)

    def _wrap(self, agent, seed):
        if self.crash_at is not None and self.crash_at[0] == seed:
            learn, calls = agent.learn, [0]

            def crashing_learn(steps, **kwargs):
                calls[0] += 1
                if calls[0] == self.crash_at[1]:
                    raise KeyboardInterrupt("simulated interruption")
                learn(steps, **kwargs)

            agent.learn = crashing_learn
        return agent

    def config(self, name, env_id, overrides, n_envs):
        return linear_config(overrides, n_envs)

    def make(self, name, env_id, *, seed, config_overrides, n_envs, log_dir):
        if seed == self.fail_seed:
            raise RuntimeError(f"simulated failure of seed {seed}")
        return self._wrap(LinearRandomSearch(env_id, seed=seed, config_overrides=config_overrides, n_envs=n_envs), seed)

    def load(self, name, directory):
        agent = LinearRandomSearch.load_checkpoint(directory)
        return self._wrap(agent, agent.seed)


def spec(out, **kwargs):
    values = dict(agent="linear", env_ids=(ENV,), steps=100, seeds=(0, 1), eval_every=50, eval_episodes=1,
                  out=Path(out), n_envs=None, progress_bar=False)
    values.update(kwargs)
    return RunSpec(**values)


def curves(out, agent="linear", env=ENV, seeds=(0, 1)):
    layout = Layout(Path(out))
    return {s: json.loads((layout.seed_dir(agent, env, s) / PROGRESS_FILE).read_text())["curve"] for s in seeds}


@contextlib.contextmanager
def killed_at_first_progress(monkeypatch, path: Path | None = None):
    """Inside the block the harness is killed (KeyboardInterrupt) where it would first write a
    progress.json (only the one at ``path``, where given): the seed's step-0 checkpoint is on
    disk, its curve is not. After the block the harness writes as before."""
    from harness import protocol

    real_write = protocol.write_json_atomic

    def killed(target, data):
        if (target == path) if path is not None else (Path(target).name == PROGRESS_FILE):
            raise KeyboardInterrupt("killed before progress.json")
        real_write(target, data)

    monkeypatch.setattr(protocol, "write_json_atomic", killed)
    try:
        yield
    finally:
        monkeypatch.setattr(protocol, "write_json_atomic", real_write)
