"""The agent interface the harness calls (see docs/agent_api.md) and the SAC machinery shared by all agents.

An :class:`Agent` owns a vectorized env (``agents.vec_env.BatchedSubprocVecEnv``: few processes,
many envs), SB3's ``VecNormalize`` on observations, and an SB3 ``SAC`` model whose replay memory
is :class:`agents.replay.CompactReplayBuffer`. Subclasses change only what is theirs: the policy
class (DynSyn), an action wrapper (SAR), extra callbacks and extra checkpoint state.
"""
from __future__ import annotations

import functools
import random
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th

import musclebench  # noqa: F401  registers the musclebench ids with Gymnasium
from stable_baselines3 import SAC
from stable_baselines3.common.callbacks import BaseCallback, CallbackList
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv, VecNormalize

from agents.config import config_hash, load_config
from agents.precision import apply_precision, resolve_precision
from agents.replay import CompactReplayBuffer
from agents.vec_env import BatchedSubprocVecEnv, OverlapVecEnv, usable_cores

ACTIVATIONS = {"relu": th.nn.ReLU, "tanh": th.nn.Tanh, "elu": th.nn.ELU}


class ScheduleByRun:
    """Learning-rate schedule over the configured run, not over one ``learn()`` call.

    SB3 passes ``progress_remaining``; :class:`MuscleSAC` computes it from the configured
    horizon so that calling ``learn`` in chunks follows the same schedule as one long call.
    """

    def __init__(self, initial: float, kind: str):
        if kind not in ("linear", "constant"):
            raise ValueError(f"learning_rate_schedule must be 'linear' or 'constant', got {kind!r}")
        self.initial, self.kind = float(initial), kind

    def __call__(self, progress_remaining: float) -> float:
        if self.kind == "constant":
            return self.initial
        return self.initial * max(progress_remaining, 0.0)


class MuscleSAC(SAC):
    """SB3 SAC with the run's learning-rate horizon and, optionally, updates overlapped with sampling.

    * Progress (for the learning-rate schedule) is measured against ``schedule_horizon``.
    * ``overlap``: the gradient updates of vectorized step k run while the workers step k + 1.
      ``learn`` queues them on the :class:`agents.vec_env.OverlapVecEnv` at the top of the env
      chain instead of running them, and the next ``env.step`` runs them between handing the
      actions to the workers and collecting the results. Step k + 1's actions therefore come
      from the policy before step k's updates (a lag of one vectorized step); everything else
      is as in SB3's loop: the updates of step k sample the replay buffer as it is after step k
      (k + 1 is stored after ``step_wait``), at step k's learning rate and DynSyn weight bound
      (both are set after step k and before k + 1 is stored). The queue is flushed at the end
      of every ``learn`` call and before a checkpoint, so neither ever leaves updates behind.
      ``overlap = False`` is SB3's order exactly.
    """

    schedule_horizon: int = 0
    overlap: bool = False

    def _update_current_progress_remaining(self, num_timesteps: int, total_timesteps: int) -> None:
        horizon = self.schedule_horizon or total_timesteps
        self._current_progress_remaining = 1.0 - float(num_timesteps) / float(horizon)

    def flush_updates(self) -> None:
        """Run the queued gradient updates now (no-op when none are queued)."""
        if isinstance(self.env, OverlapVecEnv):
            self.env.flush()

    def learn(self, total_timesteps: int, callback=None, log_interval: int = 4, tb_log_name: str = "run",
              reset_num_timesteps: bool = True, progress_bar: bool = False):
        """SB3's off-policy loop (``OffPolicyAlgorithm.learn``) with the updates optionally deferred."""
        total_timesteps, callback = self._setup_learn(total_timesteps, callback, reset_num_timesteps,
                                                      tb_log_name, progress_bar)
        callback.on_training_start(locals(), globals())
        overlap = self.overlap and isinstance(self.env, OverlapVecEnv)
        while self.num_timesteps < total_timesteps:
            rollout = self.collect_rollouts(
                self.env, train_freq=self.train_freq, action_noise=self.action_noise, callback=callback,
                learning_starts=self.learning_starts, replay_buffer=self.replay_buffer, log_interval=log_interval,
            )
            if not rollout.continue_training:
                break
            if self.num_timesteps > 0 and self.num_timesteps > self.learning_starts:
                gradient_steps = self.gradient_steps if self.gradient_steps >= 0 else rollout.episode_timesteps
                if gradient_steps > 0:
                    update = functools.partial(self.train, batch_size=self.batch_size, gradient_steps=gradient_steps)
                    if overlap:
                        self.env.defer(update)
                    else:
                        update()
        self.flush_updates()
        callback.on_training_end()
        return self


def make_env(env_id: str, wrappers: tuple = ()) -> gym.Env:
    """One training env: ``gymnasium.make`` (which imports ``module:`` prefixes), SB3's Monitor, extra wrappers."""
    import musclebench  # noqa: F401  registers the ids in worker processes

    env = Monitor(gym.make(env_id))
    for wrapper in wrappers:
        env = wrapper(env)
    return env


def make_vec_env(env_id: str, n_envs: int, n_workers: int | None, wrappers: tuple = ()) -> VecEnv:
    """``n_workers == 0``: all envs in this process (SB3 DummyVecEnv); otherwise worker processes."""
    env_fns = [functools.partial(make_env, env_id, wrappers) for _ in range(n_envs)]
    if n_workers == 0:
        return DummyVecEnv(env_fns)
    return BatchedSubprocVecEnv(env_fns, n_workers=n_workers)


class _OnStep(BaseCallback):
    """A plain function as an SB3 callback: ``False`` from it stops training."""

    def __init__(self, function):
        super().__init__()
        self._function = function

    def _on_step(self) -> bool:
        return self._function() is not False


class _CallEveryStep(BaseCallback):
    def __init__(self, function):
        super().__init__()
        self._function = function

    def _on_training_start(self) -> None:
        self._function(self.model.num_timesteps)

    def _on_step(self) -> bool:
        self._function(self.model.num_timesteps)
        return True


class Agent:
    """An agent of the benchmark (docs/agent_api.md). Construct through :func:`agents.registry.make_agent`."""

    name = "sac"

    def __init__(
        self,
        env_id: str,
        *,
        seed: int = 0,
        config_overrides: dict | None = None,
        n_envs: int | None = None,
        log_dir: str | Path | None = None,
        verbose: int = 0,
        _config: dict | None = None,
    ):
        self.env_id = env_id
        self.seed = int(seed)
        self.verbose = verbose
        self.log_dir = None if log_dir is None else Path(log_dir)
        if _config is not None:
            config = dict(_config)
        else:
            config = load_config(self.name, env_id, config_overrides)
            if n_envs is not None:
                config["n_envs"] = int(n_envs)
        if config["n_envs"] < 1:
            raise ValueError(f"n_envs must be >= 1, got {config['n_envs']}")
        self.config = config
        self.config_hash = config_hash(config)
        spec = gym.spec(env_id) if ":" not in env_id else None
        if spec is None:
            probe = gym.make(env_id)
            spec = probe.spec
            probe.close()
        self.max_episode_steps = spec.max_episode_steps if spec is not None else None
        # Periodic checkpoints every ``checkpoint_interval`` steps inside ``learn`` go here (None: none;
        # the harness turns them off, it checkpoints after each evaluation chunk itself).
        self.checkpoint_dir = None if self.log_dir is None else self.log_dir / "checkpoints"
        self._last_checkpoint_step = 0
        self._build()

    # ------------------------------------------------------------------ budgets (docs/agent_api.md)
    @classmethod
    def paper_budget(cls, env_id: str) -> int:
        """Training steps per seed of the paper's protocol (``total_timesteps``, Tables A.3/A.4)."""
        return int(load_config(cls.name, env_id)["total_timesteps"])

    @classmethod
    def budget_overrides(cls, env_id: str, steps: int, overrides: dict[str, Any]) -> dict[str, Any]:
        """Config overrides making ``steps`` the whole training budget: the learning-rate schedule
        spans it and the replay buffer holds at most that many transitions. ``overrides`` win."""
        return {"total_timesteps": int(steps), **overrides}

    @classmethod
    def check_overrides(cls, env_id: str, overrides: dict[str, Any]) -> str | None:
        """The problem with ``overrides`` (an unknown key), or None."""
        try:
            load_config(cls.name, env_id, overrides)
        except KeyError as exc:
            return str(exc.args[0])
        return None

    # ------------------------------------------------------------------ construction
    def _build(self) -> None:
        self.vec_env, self.model = self._build_model(self.config, self._action_wrapper())

    def _action_wrapper(self):
        """A callable VecEnv -> VecEnv applied under the observation normalization (SAR); None here."""
        return None

    def _policy(self, venv: VecEnv) -> tuple[Any, dict[str, Any]]:
        """(SB3 policy class or name, extra policy kwargs) for the model on ``venv``."""
        return "MlpPolicy", {}

    def _extra_callbacks(self) -> list[BaseCallback]:
        return []

    def sampler_workers(self, config: dict | None = None) -> int:
        """Worker processes of the sampler: ``n_workers``, or by default one per usable core, less
        the learner's core when updates overlap sampling (``overlap``), so that the two never
        share a core."""
        config = self.config if config is None else config
        if config["n_workers"] is not None:
            return int(config["n_workers"])
        cores = usable_cores()
        return max(1, cores - 1) if config["overlap"] else cores

    def _build_model(self, config: dict, action_wrapper=None, total_timesteps: int | None = None):
        if config.get("torch_threads"):
            th.set_num_threads(int(config["torch_threads"]))
        precision = resolve_precision(str(config["precision"]))
        venv = make_vec_env(self.env_id, config["n_envs"], self.sampler_workers(config))
        if action_wrapper is not None:
            venv = action_wrapper(venv)
        venv = VecNormalize(
            venv,
            norm_obs=bool(config["normalize_observation"]),
            norm_reward=bool(config["normalize_reward"]),
            clip_obs=float(config["clip_observation"]),
            gamma=float(config["gamma"]),
        )
        policy, policy_kwargs = self._policy(venv)
        activation = str(config["activation"]).lower()
        if activation not in ACTIVATIONS:
            raise ValueError(f"activation must be one of {sorted(ACTIVATIONS)}, got {config['activation']!r}")
        policy_kwargs = {
            "net_arch": {"pi": list(config["net_arch"]), "qf": list(config["net_arch"])},
            "activation_fn": ACTIVATIONS[activation],
            **policy_kwargs,
        }
        ent_coef = config["ent_coef"]
        # The run's length: the learning-rate schedule spans it, and the replay buffer is capped
        # at the transitions it can collect. A longer buffer is never filled, and allocating it
        # (3e6 x 403 floats) costs seconds and gigabytes in short runs; no sample changes.
        horizon = int(total_timesteps if total_timesteps is not None else config["total_timesteps"])
        model = MuscleSAC(
            policy,
            OverlapVecEnv(venv),
            learning_rate=ScheduleByRun(config["learning_rate"], config["learning_rate_schedule"]),
            buffer_size=max(1, min(int(config["buffer_size"]), horizon + int(config["n_envs"]))),
            learning_starts=int(config["learning_starts"]),
            batch_size=int(config["batch_size"]),
            tau=float(config["tau"]),
            gamma=float(config["gamma"]),
            train_freq=int(config["train_freq"]),
            gradient_steps=int(config["gradient_steps"]),
            target_update_interval=int(config["target_update_interval"]),
            ent_coef=ent_coef if isinstance(ent_coef, str) else float(ent_coef),
            target_entropy=config["target_entropy"] if isinstance(config["target_entropy"], str)
            else float(config["target_entropy"]),
            replay_buffer_class=CompactReplayBuffer,
            replay_buffer_kwargs={"min_episode_steps": int(self.max_episode_steps or 1)},
            optimize_memory_usage=True,
            policy_kwargs=policy_kwargs,
            tensorboard_log=None if self.log_dir is None else str(self.log_dir / "tensorboard"),
            seed=self.seed,
            device=config["device"],
            verbose=self.verbose,
        )
        model.schedule_horizon = horizon
        model.overlap = bool(config["overlap"])
        apply_precision(model.policy, precision)
        self.precision = precision
        return venv, model

    # ------------------------------------------------------------------ API
    @property
    def num_timesteps(self) -> int:
        return int(self.model.num_timesteps)

    def learn(self, steps: int, *, on_step=None, callback=None, progress_bar: bool = False) -> None:
        """Train for ``steps`` more environment steps (summed over envs); the step counter is never reset.

        ``on_step(num_timesteps) -> bool | None``: called after every vectorized step with
        :attr:`num_timesteps` (the harness's progress; ``False`` stops training early). ``callback``:
        SB3 callbacks, for users of these SB3-based agents; the harness never passes one.
        """
        if steps < 0:
            raise ValueError(f"steps must be >= 0, got {steps}")
        if steps == 0:
            return
        self._learn_model(self.model, steps, self._callbacks(on_step, callback), progress_bar)

    def _callbacks(self, on_step, callback) -> list[BaseCallback]:
        callbacks: list[BaseCallback] = []
        if on_step is not None:
            callbacks.append(_OnStep(lambda: on_step(self.num_timesteps)))
        if callback is not None:
            callbacks.extend(callback if isinstance(callback, list) else [callback])
        return callbacks

    def _learn_model(self, model, steps: int, callbacks: list[BaseCallback], progress_bar: bool) -> None:
        periodic: list[BaseCallback] = []
        if self.checkpoint_dir is not None and int(self.config["checkpoint_interval"]) > 0:
            from agents.checkpoint import PeriodicCheckpoint

            periodic.append(PeriodicCheckpoint(self, self.checkpoint_dir, int(self.config["checkpoint_interval"])))
        callbacks = [*self._extra_callbacks(), *periodic, *callbacks]
        model.learn(
            total_timesteps=int(steps),
            callback=CallbackList(callbacks),
            reset_num_timesteps=False,
            progress_bar=progress_bar,
            log_interval=None if self.verbose == 0 else 10,
        )

    def _env_action(self, model_action: np.ndarray) -> np.ndarray:
        return model_action

    def predict(self, observation: np.ndarray, deterministic: bool = True) -> np.ndarray:
        """Env action in [-1, 1]^n_muscles for one RAW observation (normalization applied here)."""
        observation = np.asarray(observation, dtype=np.float32)
        expected = self.vec_env.observation_space.shape
        if observation.shape != expected:
            raise ValueError(f"{self.name} on {self.env_id}: observation must have shape {expected}, got {observation.shape}")
        normalized = self.vec_env.normalize_obs(observation[None])
        action, _ = self.model.predict(normalized, deterministic=deterministic)
        return np.clip(self._env_action(action), -1.0, 1.0)[0].astype(np.float32)

    def close(self) -> None:
        self.vec_env.close()

    # ------------------------------------------------------------------ checkpoints
    def flush_updates(self) -> None:
        """Run any gradient updates still queued by ``overlap`` (``learn`` and checkpoints do)."""
        for _, model, _ in self._models():
            model.flush_updates()

    def save_checkpoint(self, directory: str | Path) -> Path:
        from agents.checkpoint import save_checkpoint

        return save_checkpoint(self, Path(directory))

    @staticmethod
    def prune_checkpoints(directory: str | Path, keep: int = 1) -> list[Path]:
        """Keep only the ``keep`` newest checkpoints in ``directory`` (the harness does it when a seed finishes)."""
        from agents.checkpoint import prune_checkpoints

        return prune_checkpoints(Path(directory), keep)

    @classmethod
    def load_checkpoint(cls, directory: str | Path) -> Agent:
        from agents.checkpoint import load_checkpoint

        return load_checkpoint(Path(directory))

    @classmethod
    def _for_restore(cls, manifest: dict[str, Any], extra: dict[str, Any], **kwargs) -> Agent:
        """A fresh agent with the checkpoint's config, ready to receive the saved state."""
        kwargs.setdefault("log_dir", manifest.get("log_dir"))
        return cls(manifest["env_id"], seed=manifest["seed"], _config=manifest["config"], **kwargs)

    def _extra_state(self) -> dict[str, Any]:
        """Picklable state a subclass adds to checkpoints."""
        return {}

    def _restore_extra_state(self, state: dict[str, Any]) -> None:
        pass

    def _models(self) -> list[tuple[str, Any, VecNormalize]]:
        """The (name, SB3 model, VecNormalize) triples a checkpoint stores."""
        return [("main", self.model, self.vec_env)]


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
