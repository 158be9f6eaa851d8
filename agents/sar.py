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
import json
import zipfile
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import VecEnvWrapper

from agents.base import Agent, make_vec_env
from agents.config import load_config


@dataclasses.dataclass
class Synergies:
    """A fitted SAR representation: scikit-learn transforms and their composed affine inverse."""

    pca: Any
    ica: Any
    scaler: Any
    matrix: np.ndarray  # (synergy_dim, n_muscles)
    offset: np.ndarray  # (n_muscles,)
    params: dict[str, Any] = dataclasses.field(default_factory=dict)

    @property
    def dim(self) -> int:
        return int(self.matrix.shape[0])

    @property
    def n_muscles(self) -> int:
        return int(self.matrix.shape[1])

    @classmethod
    def fit(cls, activations: np.ndarray, dim: int, seed: int = 0, **params) -> Synergies:
        from sklearn.decomposition import PCA, FastICA
        from sklearn.preprocessing import MinMaxScaler

        activations = np.asarray(activations, dtype=np.float64)
        if activations.ndim != 2 or activations.shape[0] < dim or activations.shape[1] < dim:
            raise ValueError(
                f"SAR needs at least synergy_dim={dim} samples and muscles, got activations of shape {activations.shape}"
            )
        pca = PCA(n_components=dim, random_state=seed).fit(activations)
        components = pca.transform(activations)
        ica = FastICA(random_state=seed).fit(components)
        sources = ica.transform(components)
        scaler = MinMaxScaler(feature_range=(-1, 1)).fit(sources)
        # scaler^-1: s = (a - min_) / scale_ ; ica^-1: z = s @ mixing.T + mean ; pca^-1: x = z @ components + mean
        inverse_scale = 1.0 / scaler.scale_
        ica_map = inverse_scale[:, None] * ica.mixing_.T
        matrix = ica_map @ pca.components_
        offset = ((-scaler.min_ * inverse_scale) @ ica.mixing_.T + ica.mean_) @ pca.components_ + pca.mean_
        return cls(pca, ica, scaler, matrix.astype(np.float32), offset.astype(np.float32),
                   {"dim": dim, "seed": seed, "samples": int(activations.shape[0]), **params})

    def transform(self, activations: np.ndarray) -> np.ndarray:
        """Activations -> synergy actions (the forward chain; used to check round trips)."""
        return self.scaler.transform(self.ica.transform(self.pca.transform(activations)))

    def inverse(self, synergy_action: np.ndarray) -> np.ndarray:
        return synergy_action @ self.matrix + self.offset

    # Persistence holds arrays and plain values only (never a pickle): the scikit-learn
    # transforms are rebuilt from their constructor parameters and fitted arrays.
    _ESTIMATORS = ("pca", "ica", "scaler")

    def to_state(self) -> dict[str, Any]:
        """Plain data (numpy arrays, numbers, strings) from which :meth:`from_state` rebuilds this."""
        state: dict[str, Any] = {"matrix": np.asarray(self.matrix), "offset": np.asarray(self.offset),
                                 "params": _plain_params(self.params, "params")}
        for name in self._ESTIMATORS:
            estimator = getattr(self, name)
            fitted = {key: _fitted_value(value, f"{name}.{key}") for key, value in vars(estimator).items()
                      if key.endswith("_") and not key.startswith("_")}
            state[name] = {"params": _plain_params(estimator.get_params(deep=False), f"{name} parameters"),
                           "fitted": fitted}
        return state

    @classmethod
    def from_state(cls, state: dict[str, Any]) -> Synergies:
        from sklearn.decomposition import PCA, FastICA
        from sklearn.preprocessing import MinMaxScaler

        classes = {"pca": PCA, "ica": FastICA, "scaler": MinMaxScaler}  # fixed: never named by the file
        estimators = {}
        for name in cls._ESTIMATORS:
            part = state[name]
            estimator = classes[name](**_plain_params(part["params"], f"{name} parameters"))
            for key, value in part["fitted"].items():
                if not (isinstance(key, str) and key.endswith("_")):
                    raise ValueError(f"synergy state: unexpected {name} attribute {key!r}")
                setattr(estimator, key, value)
            estimators[name] = estimator
        return cls(estimators["pca"], estimators["ica"], estimators["scaler"],
                   np.asarray(state["matrix"], dtype=np.float32), np.asarray(state["offset"], dtype=np.float32),
                   dict(state["params"]))

    def save(self, path: str | Path) -> None:
        """Write an ``.npz`` of arrays plus one JSON text of the plain values (no pickle)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        arrays: dict[str, np.ndarray] = {}
        plain = _split_arrays(self.to_state(), "", arrays)
        arrays["__plain__"] = np.array(json.dumps(plain))
        with open(path, "wb") as handle:  # a handle: numpy would append .npz to a bare name
            np.savez(handle, **arrays)

    @classmethod
    def load(cls, path: str | Path) -> Synergies:
        try:
            with np.load(path, allow_pickle=False) as archive:
                arrays = {key: archive[key] for key in archive.files}
            plain = json.loads(str(arrays.pop("__plain__")))
            return cls.from_state(_join_arrays(plain, arrays))
        except (OSError, ValueError, KeyError, TypeError, zipfile.BadZipFile) as exc:
            raise ValueError(f"{path} is not a SAR synergy file written by Synergies.save "
                             f"({type(exc).__name__}: {exc}); regenerate it with agent.synergies.save(path)") from None


def _plain_params(params: dict[str, Any], where: str) -> dict[str, Any]:
    out = {}
    for key, value in params.items():
        if isinstance(value, np.generic):
            value = value.item()
        if isinstance(value, (tuple, list)) and all(isinstance(v, (bool, int, float, str)) for v in value):
            value = tuple(value)  # feature_range=(-1, 1)
        elif not isinstance(value, (bool, int, float, str, type(None))):
            raise TypeError(f"{where}: {key}={value!r} is not a plain value")
        out[key] = value
    return out


def _fitted_value(value: Any, where: str) -> Any:
    if isinstance(value, np.ndarray):
        if value.dtype.hasobject:
            raise TypeError(f"{where}: an object array cannot be stored")
        return value
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (bool, int, float, str, type(None))):
        return value
    raise TypeError(f"{where}: a {type(value).__name__} cannot be stored")


def _split_arrays(value: Any, where: str, arrays: dict[str, np.ndarray]) -> Any:
    """``value`` with each array replaced by ``{"__array__": key}`` and stored in ``arrays``."""
    if isinstance(value, np.ndarray):
        key = f"a{len(arrays)}"
        arrays[key] = value
        return {"__array__": key}
    if isinstance(value, dict):
        return {k: _split_arrays(v, f"{where}.{k}", arrays) for k, v in value.items()}
    return value


def _join_arrays(value: Any, arrays: dict[str, np.ndarray]) -> Any:
    if isinstance(value, dict):
        if set(value) == {"__array__"}:
            return arrays[value["__array__"]]
        return {k: _join_arrays(v, arrays) for k, v in value.items()}
    return value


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


def collect_activations(agent: Agent, model, vec_normalize, config: dict) -> tuple[np.ndarray, dict[str, Any]]:
    """Steps 2 of the module docstring; returns (activations (samples, n_muscles), statistics)."""
    n_envs = min(int(config["n_envs"]), int(config["preview_episodes"]) + int(config["collection_episodes"]))
    venv = make_vec_env(agent.env_id, n_envs, config["n_workers"], wrappers=(ActivationInfo,))
    try:
        venv.seed(agent.seed + 1_000_003)
        observation = venv.reset()
        returns = np.zeros(n_envs)
        episode_activations: list[list[np.ndarray]] = [[] for _ in range(n_envs)]
        preview_returns: list[float] = []
        kept: list[np.ndarray] = []
        threshold = None
        collected = steps = 0
        target_preview, target_collect = int(config["preview_episodes"]), int(config["collection_episodes"])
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
                        threshold = float(np.percentile(preview_returns, config["return_percentile"]))
                else:
                    collected += 1
                    if returns[i] > threshold:
                        kept.append(np.asarray(episode_activations[i]))
                returns[i] = 0.0
                episode_activations[i] = []
        if not kept:
            raise RuntimeError(
                f"SAR: no collection episode beat the {config['return_percentile']}th-percentile return "
                f"{threshold}; increase collection_episodes"
            )
        stats = {"threshold": threshold, "kept_episodes": len(kept), "collection_steps": steps}
        return np.concatenate(kept), stats
    finally:
        venv.close()


class SARAgent(Agent):
    """SAR: SAC play phase, synergies from the best rollouts, SAC on [synergies, muscles]."""

    name = "sar"

    @classmethod
    def paper_budget(cls, env_id: str) -> int:
        """Play plus training phase (Table A.3: 1.5e6 + 1.5e6 on the standard tasks)."""
        config = load_config(cls.name, env_id)
        return int(config["play_timesteps"]) + int(config["total_timesteps"])

    @classmethod
    def budget_overrides(cls, env_id: str, steps: int, overrides: dict[str, Any]) -> dict[str, Any]:
        """The budget split in the config's proportion of play to training: ``play = steps * M / (M + N)``
        and ``total_timesteps = steps - play`` (1.5e6 + 1.5e6 in the paper, so a 1e6 run plays 5e5
        steps). ``play_timesteps`` given alone leaves ``steps - play`` to training.

        Raises:
            ValueError: a play phase longer than the budget.
        """
        config = load_config(cls.name, env_id)
        play = overrides.get("play_timesteps")
        if play is None:
            m, n = int(config["play_timesteps"]), int(config["total_timesteps"])
            play = int(steps) * m // (m + n) if m + n > 0 else 0
        play = int(play)
        if not 0 <= play <= steps:
            raise ValueError(f"{cls.name} on {env_id}: play_timesteps {play} does not fit the budget of {steps} "
                             "steps; lower --set play_timesteps or raise --steps")
        return {"play_timesteps": play, "total_timesteps": int(steps) - play, **overrides}

    def _build(self) -> None:
        self.play_timesteps = int(self.config["play_timesteps"])
        self.synergies: Synergies | None = None
        self.collection_stats: dict[str, Any] = {}
        self._play_steps_done = 0
        if self.play_timesteps > 0:
            self.phase = "play"
            self.vec_env, self.model = self._build_model(self.config, total_timesteps=self.play_timesteps)
        else:
            path = self.config["synergy_path"]
            if path is None:
                raise FileNotFoundError(
                    f"SAR on {self.env_id}: play_timesteps is 0 (Table A.4), so the synergies of the standard "
                    f"task are needed; train SAR on it and pass config_overrides={{'synergy_path': ...}} "
                    f"(agent.synergies.save(path) writes one)"
                )
            self._start_training_phase(Synergies.load(path))

    def _start_training_phase(self, synergies: Synergies) -> None:
        self.synergies = synergies
        self.phase = "train"
        blend = float(self.config["blend_weight"])
        self.vec_env, self.model = self._build_model(
            self.config, action_wrapper=lambda venv: SynergyVecWrapper(venv, synergies, blend)
        )
        self._synergy_wrapper = self.vec_env.venv

    def _end_play_phase(self) -> None:
        activations, self.collection_stats = collect_activations(self, self.model, self.vec_env, self.config)
        synergies = Synergies.fit(activations, int(self.config["synergy_dim"]), seed=self.seed, **self.collection_stats)
        self._play_steps_done = self.model.num_timesteps
        self.vec_env.close()
        self._start_training_phase(synergies)

    @property
    def num_timesteps(self) -> int:
        return self._play_steps_done + int(self.model.num_timesteps)

    def learn(self, steps: int, *, on_step=None, callback=None, progress_bar: bool = False) -> None:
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
                "collection_stats": _plain_params(self.collection_stats, "collection_stats")}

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
