"""SAR (Berg et al. 2023), the paper's synergy baseline (Table A.3; docs/agents.md, SAR).

1. Play phase: plain SAC for ``play_timesteps`` (M) environment steps.
2. Collection: the play policy (stochastic) runs ``preview_episodes`` episodes; the
   ``return_percentile``-th percentile of their returns is the threshold. Then
   ``collection_episodes`` more episodes run, and the per-step muscle activations of those whose
   return exceeds the threshold are kept.
3. Fit (scikit-learn): PCA(``synergy_dim``) -> FastICA (defaults) -> MinMaxScaler to [-1, 1].
4. Training phase: a new SAC on the action [a_syn (synergy_dim), a_orig (n_muscles)], mapped to
   the env by ``blend_weight * synergy_inverse(a_syn) + (1 - blend_weight) * a_orig``, clipped
   to [-1, 1] (a :class:`SynergyVecWrapper` under the observation normalization).

The three inverse transforms are affine, so ``synergy_inverse`` is one precomputed matrix product
``a_syn @ W + b`` (exactly equal to scikit-learn's chained ``inverse_transform``).
As in the SAR tutorial, activations (in [0, 1]) are decoded straight into the policy's action
space ([-1, 1], before the env's sigmoid).
Generalization tasks (``play_timesteps`` 0, Table A.4) load the synergies of their standard task
from ``synergy_path``. ``num_timesteps`` counts play and training steps, not collection steps.
"""
from __future__ import annotations

import dataclasses
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import VecEnvWrapper

from agents.common.agent import Agent, make_vec_env
from agents.common.config import SACConfig
from agents.sar.synergies import Synergies, plain_params


class SynergyVecWrapper(VecEnvWrapper):
    """Action space [a_syn, a_orig] in [-1, 1]^(synergy_dim + n_muscles) -> blended muscle action."""

    def __init__(self, venv, synergies: Synergies, blend_weight: float):
        n_muscles = int(venv.action_space.shape[0])
        if synergies.n_muscles != n_muscles:
            raise ValueError(f"synergies are for {synergies.n_muscles} muscles, the env has {n_muscles}")
        action_space = gym.spaces.Box(-1.0, 1.0, (synergies.dim + n_muscles,), dtype=np.float32)
        super().__init__(venv, action_space=action_space)
        self.synergies, self.blend_weight = synergies, float(blend_weight)
        self._matrix = synergies.matrix * self.blend_weight
        self._offset = synergies.offset * self.blend_weight
        self._out = np.empty((venv.num_envs, n_muscles), dtype=np.float32)

    def blend(self, actions: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        actions = np.asarray(actions, dtype=np.float32).reshape(-1, self.action_space.shape[0])
        out = np.empty((actions.shape[0], self._matrix.shape[1]), dtype=np.float32) if out is None else out
        dim = self.synergies.dim
        np.matmul(actions[:, :dim], self._matrix, out=out)
        out += self._offset
        out += (1.0 - self.blend_weight) * actions[:, dim:]
        np.clip(out, -1.0, 1.0, out=out)
        return out

    def step_async(self, actions: np.ndarray) -> None:
        self.venv.step_async(self.blend(actions, self._out))

    def reset(self):
        return self.venv.reset()

    def step_wait(self):
        return self.venv.step_wait()


class ActivationInfo(gym.Wrapper):
    """Adds ``info["muscle_activation"]`` (a copy) after each step, for the collection rollouts."""

    def __init__(self, env):
        super().__init__(env)
        base = env.unwrapped
        if hasattr(base, "muscle_activations"):
            self._read = base.muscle_activations
        elif hasattr(base, "data") and hasattr(base, "muscle_ids"):
            act_ids = base.model.actuator_actadr[base.muscle_ids]
            self._read = lambda: base.data.act[act_ids].copy()
        else:
            raise TypeError(f"SAR cannot read muscle activations from {type(base).__name__}")

    def step(self, action):
        observation, reward, terminated, truncated, info = self.env.step(action)
        info["muscle_activation"] = self._read()
        return observation, reward, terminated, truncated, info


def collect_activations(agent: Agent, model, vec_normalize, config: SARConfig) -> tuple[np.ndarray, dict[str, Any]]:
    """Steps 2 of the module docstring; returns (activations (samples, n_muscles), statistics)."""
    n_envs = min(int(config.n_envs), int(config.preview_episodes) + int(config.collection_episodes))
    venv = make_vec_env(agent.env_id, n_envs, config.n_workers, wrappers=(ActivationInfo,), env_options=config.env_options)
    try:
        venv.seed(agent.seed + 1_000_003)
        observation = venv.reset()
        returns = np.zeros(n_envs)
        episode_activations: list[list[np.ndarray]] = [[] for _ in range(n_envs)]
        preview_returns: list[float] = []
        kept: list[np.ndarray] = []
        threshold = None
        collected = steps = 0
        target_preview, target_collect = int(config.preview_episodes), int(config.collection_episodes)
        while collected < target_collect:
            action, _ = model.predict(vec_normalize.normalize_obs(observation), deterministic=False)
            observation, rewards, dones, infos = venv.step(action)
            steps += n_envs
            returns += rewards
            for i in range(n_envs):
                episode_activations[i].append(infos[i]["muscle_activation"])
                if not dones[i]:
                    continue
                if threshold is None:
                    preview_returns.append(float(returns[i]))
                    if len(preview_returns) >= target_preview:
                        threshold = float(np.percentile(preview_returns, config.return_percentile))
                else:
                    collected += 1
                    if returns[i] > threshold:
                        kept.append(np.asarray(episode_activations[i]))
                returns[i] = 0.0
                episode_activations[i] = []
        if not kept:
            raise RuntimeError(
                f"SAR: no collection episode beat the {config.return_percentile}th-percentile return "
                f"{threshold}; increase collection_episodes"
            )
        stats = {"threshold": threshold, "kept_episodes": len(kept), "collection_steps": steps}
        return np.concatenate(kept), stats
    finally:
        venv.close()


@dataclasses.dataclass(frozen=True)
class SARConfig(SACConfig):
    """SAC's settings plus SAR's own (``agents/configs/sar.yaml``; Table A.3)."""

    play_timesteps: int
    synergy_dim: int
    blend_weight: float
    preview_episodes: int
    return_percentile: float
    collection_episodes: int
    synergy_path: str | None

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.play_timesteps < 0:
            raise ValueError(f"config key 'play_timesteps' must be >= 0, got {self.play_timesteps!r}")
        for key in ("synergy_dim", "preview_episodes", "collection_episodes"):
            if getattr(self, key) < 1:
                raise ValueError(f"config key {key!r} must be >= 1, got {getattr(self, key)!r}")
        if not 0.0 <= self.blend_weight <= 1.0:
            raise ValueError(f"config key 'blend_weight' must lie in [0, 1], got {self.blend_weight!r}")
        if not 0.0 <= self.return_percentile <= 100.0:
            raise ValueError(f"config key 'return_percentile' must lie in [0, 100], got {self.return_percentile!r}")


SYNERGY_FILE = "sar_synergies.npz"
"""The fitted synergies a run with a ``log_dir`` (every harness seed) keeps beside its logs."""


class SARAgent(Agent):
    """SAR: SAC play phase, synergies from the best rollouts, SAC on [synergies, muscles]."""

    name = "sar"
    config_files = ("sac", "sar")
    config_class = SARConfig

    @classmethod
    def check_overrides(cls, env_id: str, overrides: dict[str, Any]) -> str | None:
        """As :meth:`Agent.check_overrides`, and the synergies a run without a play phase needs
        are found and read before anything runs (their muscles against the env's)."""
        problem = super().check_overrides(env_id, overrides)
        if problem is not None:
            return problem
        config = cls.load_config(env_id, overrides)
        if config.play_timesteps > 0:
            return None
        if config.synergy_path is None:
            return (f"SAR on {env_id} has no play phase (play_timesteps 0, Table A.4), so it needs the synergies "
                    f"of the standard task: --set synergy_path=FILE (a SAR run keeps them as logs/{SYNERGY_FILE} in its "
                    "seed folder)")
        try:
            synergies = Synergies.load(config.synergy_path)
        except ValueError as exc:
            return " ".join(str(exc).split())
        from musclebench import registry

        try:
            n_muscles = registry.get(env_id).n_muscles
        except KeyError:
            return None
        if synergies.n_muscles != n_muscles:
            return (f"SAR on {env_id}: {config.synergy_path} holds synergies of {synergies.n_muscles} muscles, "
                    f"the env has {n_muscles}")
        return None

    @classmethod
    def paper_budget(cls, env_id: str) -> int:
        """Play plus training phase (Table A.3: 1.5e6 + 1.5e6 on the standard tasks)."""
        config = cls.load_config(env_id)
        return int(config.play_timesteps) + int(config.total_timesteps)

    @classmethod
    def budget_overrides(cls, env_id: str, steps: int, overrides: dict[str, Any]) -> dict[str, Any]:
        """The budget split in the config's proportion of play to training: ``play = steps * M / (M + N)``
        and ``total_timesteps = steps - play`` (1.5e6 + 1.5e6 in the paper, so a 1e6 run plays 5e5
        steps). ``play_timesteps`` given alone leaves ``steps - play`` to training.

        Raises:
            ValueError: a play phase longer than the budget.
        """
        config = cls.load_config(env_id)
        play = overrides.get("play_timesteps")
        if play is None:
            m, n = int(config.play_timesteps), int(config.total_timesteps)
            play = int(steps) * m // (m + n) if m + n > 0 else 0
        play = int(play)
        if not 0 <= play <= steps:
            raise ValueError(f"{cls.name} on {env_id}: play_timesteps {play} does not fit the budget of {steps} "
                             "steps; lower --set play_timesteps or raise --steps")
        return {"play_timesteps": play, "total_timesteps": int(steps) - play, **overrides}

    def _build(self) -> None:
        self.play_timesteps = int(self.config.play_timesteps)
        self.synergies: Synergies | None = None
        self.collection_stats: dict[str, Any] = {}
        self._play_steps_done = 0
        if self.play_timesteps > 0:
            self.phase = "play"
            self.vec_env, self.model = self._build_model(self.config, total_timesteps=self.play_timesteps,
                                                           log_name="play")
        else:
            path = self.config.synergy_path
            if path is None:
                raise FileNotFoundError(
                    f"SAR on {self.env_id}: play_timesteps is 0 (Table A.4), so the synergies of the standard "
                    f"task are needed; train SAR on it and pass --set synergy_path=FILE (in Python: "
                    f"config_overrides={{'synergy_path': FILE}}); a harness run of SAR keeps its fitted synergies "
                    f"as logs/{SYNERGY_FILE} in its seed folder"
                )
            self._start_training_phase(Synergies.load(path))

    def _start_training_phase(self, synergies: Synergies) -> None:
        self.synergies = synergies
        self.phase = "train"
        blend = float(self.config.blend_weight)
        self.vec_env, self.model = self._build_model(
            self.config, action_wrapper=lambda venv: SynergyVecWrapper(venv, synergies, blend)
        )
        self._synergy_wrapper = self.vec_env.venv

    def _end_play_phase(self) -> None:
        activations, self.collection_stats = collect_activations(self, self.model, self.vec_env, self.config)
        synergies = Synergies.fit(activations, int(self.config.synergy_dim), seed=self.seed, **self.collection_stats)
        if self.log_dir is not None:  # kept for the generalization tasks: --set synergy_path=<this file>
            self.log_dir.mkdir(parents=True, exist_ok=True)
            synergies.save(self.log_dir / SYNERGY_FILE)
        self._play_steps_done = self.model.num_timesteps
        self.vec_env.close()
        self._start_training_phase(synergies)

    @property
    def num_timesteps(self) -> int:
        return self._play_steps_done + int(self.model.num_timesteps)

    def learn(self, steps: int, *, on_step=None, callback=None, progress_bar: bool = False) -> None:
        self._refuse_policy_only("learn")
        if steps < 0:
            raise ValueError(f"steps must be >= 0, got {steps}")
        callback = self._callbacks(on_step, callback)
        remaining = int(steps)
        if self.phase == "play" and remaining > 0:
            play_left = self.play_timesteps - int(self.model.num_timesteps)
            chunk = min(remaining, play_left)
            if chunk > 0:
                before = int(self.model.num_timesteps)
                self._learn_model(self.model, chunk, callback, progress_bar)
                remaining -= int(self.model.num_timesteps) - before
            if int(self.model.num_timesteps) >= self.play_timesteps:
                self._end_play_phase()
        if self.phase == "train" and remaining > 0:
            self._learn_model(self.model, remaining, callback, progress_bar)

    def _env_action(self, model_action: np.ndarray) -> np.ndarray:
        if self.phase == "play":
            return model_action
        return self._synergy_wrapper.blend(model_action)

    def _extra_state(self) -> dict[str, Any]:
        # Plain data only (checkpoints load with torch.load(weights_only=True)): the synergies
        # as their arrays and parameters, rebuilt by Synergies.from_state.
        return {"phase": self.phase, "play_steps_done": self._play_steps_done,
                "synergies": None if self.synergies is None else self.synergies.to_state(),
                "collection_stats": plain_params(self.collection_stats, "collection_stats")}

    @classmethod
    def _for_restore(cls, manifest, extra, **kwargs):
        agent = super()._for_restore(manifest, extra, **kwargs)
        if extra["phase"] == "train" and agent.phase == "play":
            agent.vec_env.close()
            agent._start_training_phase(Synergies.from_state(extra["synergies"]))
        return agent

    def _restore_extra_state(self, state: dict[str, Any]) -> None:
        self._play_steps_done = int(state["play_steps_done"])
        self.collection_stats = state["collection_stats"]
