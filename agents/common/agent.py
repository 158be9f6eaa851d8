"""The agent interface the harness calls (see docs/agent_api.md), shared by the SB3-based learners.

An :class:`Agent` owns a vectorized env (``agents.common.vec_env.BatchedSubprocVecEnv``: few
processes, many envs), SB3's ``VecNormalize`` on observations, and a
:class:`agents.common.loop.MuscleSAC` model whose replay memory is
:class:`agents.common.replay.CompactReplayBuffer`. Subclasses change only what is theirs: the policy
class (DynSyn), an action wrapper (SAR), extra callbacks and extra checkpoint state.
"""
from __future__ import annotations

import functools
import sys
from pathlib import Path
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
import torch as th

import musclebench  # noqa: F401  registers the musclebench ids with Gymnasium
from stable_baselines3.common.callbacks import BaseCallback, CallbackList
from stable_baselines3.common.logger import HumanOutputFormat, Logger
from stable_baselines3.common.logger import configure as configure_logger
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv, VecNormalize

from agents.common.callbacks import CallEveryStep, LogScalars
from agents.common.checkpoint import sb3, store
from agents.common.config import SACConfig, config_hash, load_config
from agents.common.loop import MuscleSAC, ScheduleByRun
from agents.common.precision import apply_precision, cpu_info, resolve_precision
from agents.common.replay import CompactReplayBuffer
from agents.common.vec_env import BatchedSubprocVecEnv, OverlapVecEnv, usable_cores

ACTIVATIONS = {"relu": th.nn.ReLU, "tanh": th.nn.Tanh, "elu": th.nn.ELU}
SAMPLER_NICE = 5
"""Niceness of the sampler workers above the learner's when they share its core (``overlap`` on
every core): at +5, Linux's fair scheduler weighs the learner about 3x a worker, so it keeps a
core to itself while it computes, and the workers use that core whenever it waits."""
SAMPLER_IDLE = "capped"
"""When those workers also take Linux's idle scheduling class (:data:`agents.common.vec_env.IDLE_CLASS`):
only where niceness alone cannot put them :data:`SAMPLER_NICE` below the learner, as when the
learner runs under ``nice -n 19`` (there, niced +5, they would weigh as much as it does)."""
LOG_EVERY = 10_000
"""Env steps (the agent's, summed over envs) between two writes of the learner's scalars: the
last update's losses and entropy coefficient, the mean return and length of the last 100
training episodes, and the steps per second; to TensorBoard under ``log_dir/tensorboard/`` and,
with ``verbose``, to stdout. 300 points over a 3e6-step run."""


def make_env(env_id: str, wrappers: tuple = (), env_options: dict | None = None) -> gym.Env:
    """One training env: ``gymnasium.make`` (which imports ``module:`` prefixes) with the config's
    ``env_options``, SB3's Monitor, extra wrappers."""
    import musclebench  # noqa: F401  registers the ids in worker processes

    env = Monitor(gym.make(env_id, **dict(env_options or {})))
    for wrapper in wrappers:
        env = wrapper(env)
    return env


def make_vec_env(env_id: str, n_envs: int, n_workers: int | None, wrappers: tuple = (),
                 env_options: dict | None = None, worker_nice: int = 0, worker_idle: str = "never") -> VecEnv:
    """``n_workers == 0``: all envs in this process (SB3 DummyVecEnv); otherwise worker processes
    (``worker_nice``: their priority below this process's; ``worker_idle``: when in the idle class)."""
    env_fns = [functools.partial(make_env, env_id, wrappers, env_options) for _ in range(n_envs)]
    if n_workers == 0:
        return DummyVecEnv(env_fns)
    return BatchedSubprocVecEnv(env_fns, n_workers=n_workers, nice=worker_nice, idle=worker_idle)


def device_problem(device: str) -> str | None:
    """Why torch cannot train on ``device`` on this machine, in one line, or None: ``auto`` (SB3's
    choice: the GPU where there is one), ``cpu``, or a ``cuda``/``mps`` device this machine has."""
    if device == "auto":
        return None
    try:
        parsed = th.device(device)
    except (RuntimeError, TypeError, ValueError):
        return f"config key 'device' must be a torch device such as cpu, auto or cuda, got {device!r}"
    if parsed.type == "cpu":
        return None
    if parsed.type == "cuda":
        present = th.cuda.is_available() and (parsed.index is None or parsed.index < th.cuda.device_count())
    elif parsed.type == "mps":
        present = th.backends.mps.is_available()
    else:
        present = False
    if present:
        return None
    return f"config key 'device': this machine has no {device!r} device for torch; use cpu or auto"


class Agent:
    """An agent of the benchmark (docs/agent_api.md). Construct through :func:`agents.registry.make_agent`."""

    # Each agent says once who it is: its registry name, its config files (later ones win,
    # agents/configs/*.yaml) and its typed config.
    name: ClassVar[str] = "sac"
    config_files: ClassVar[tuple[str, ...]] = ("sac",)
    config_class: ClassVar[type[SACConfig]] = SACConfig
    # The SB3 algorithm class (a subclass of MuscleSAC may hook into the loop: DEP-RL).
    model_class: ClassVar[type[MuscleSAC]] = MuscleSAC
    # True for an agent loaded with load_checkpoint(..., policy_only=True): it plays, never trains.
    policy_only: bool = False
    # True for an agent loaded from a checkpoint whose training envs' episodes in progress were
    # put back (agents.common.sampler_state): it continues the uninterrupted run, bit for bit.
    episodes_continued: bool = False
    # The precision the updates run in ("fp32" or "bf16"; the config may say "auto"), once built.
    precision: str | None = None

    def __init__(
        self,
        env_id: str,
        *,
        seed: int = 0,
        config_overrides: dict | None = None,
        n_envs: int | None = None,
        log_dir: str | Path | None = None,
        verbose: int = 0,
        training: dict[str, Any] | None = None,
        _config: dict[str, Any] | None = None,
    ):
        self.env_id = env_id
        self.seed = int(seed)
        self.verbose = verbose
        # The training mode of a run that started on another machine (training_mode's keys): what
        # ``precision: auto`` and the default worker count resolve to, instead of this machine's
        # answer (docs/agent_api.md, "Construction"). A key the config sets wins.
        self.training_pin = {key: training[key] for key in ("precision", "sampler_workers")
                             if training and training.get(key) is not None}
        self.log_dir = None if log_dir is None else Path(log_dir)
        if _config is not None:  # a checkpoint's plain values, checked again
            config = self.config_class.from_mapping(_config, agent=self.name)
        else:
            config = self.new_config(env_id, config_overrides, n_envs)
        self.config = config
        self.config_hash = config_hash(config)
        spec = gym.spec(env_id) if ":" not in env_id else None
        if spec is None:
            probe = gym.make(env_id, **config.env_options)
            spec = probe.spec
            probe.close()
        self.max_episode_steps = spec.max_episode_steps if spec is not None else None
        # Periodic checkpoints every ``checkpoint_interval`` steps inside ``learn`` go here (None: none;
        # the harness turns them off, it checkpoints after each evaluation chunk itself).
        self.checkpoint_dir = None if self.log_dir is None else self.log_dir / "checkpoints"
        self._last_checkpoint_step = 0
        self._build()

    # ------------------------------------------------------------------ configuration
    @classmethod
    def load_config(cls, env_id: str, overrides: dict[str, Any] | None = None) -> SACConfig:
        """This agent's checked config on ``env_id``: its ``config_files`` resolved (Tables A.3/A.4),
        then ``overrides`` (``KeyError`` for an unknown key, ``TypeError``/``ValueError`` for a bad value)."""
        return load_config(cls.config_files, cls.config_class, cls.name, env_id, overrides)

    @classmethod
    def new_config(cls, env_id: str, overrides: dict[str, Any] | None = None, n_envs: int | None = None) -> SACConfig:
        """The config a new agent on ``env_id`` is built with: :meth:`load_config`, then ``n_envs``
        (the harness resolves it once per run from this, before any seed is built)."""
        config = cls.load_config(env_id, overrides)
        if n_envs is not None:
            if int(n_envs) < 1:
                raise ValueError(f"n_envs must be >= 1, got {n_envs}")
            config = config.replace(n_envs=int(n_envs))
        return config

    @classmethod
    def new_config_and_hash(cls, env_id: str, overrides: dict[str, Any] | None = None,
                            n_envs: int | None = None) -> tuple[SACConfig, str]:
        """(:meth:`new_config`, its ``config_hash``): what a new agent's ``config`` and ``config_hash`` will be."""
        config = cls.new_config(env_id, overrides, n_envs)
        return config, config_hash(config)

    # ------------------------------------------------------------------ budgets (docs/agent_api.md)
    @classmethod
    def paper_budget(cls, env_id: str) -> int:
        """Training steps per seed of the paper's protocol (``total_timesteps``, Tables A.3/A.4)."""
        return int(cls.load_config(env_id).total_timesteps)

    @classmethod
    def budget_overrides(cls, env_id: str, steps: int, overrides: dict[str, Any]) -> dict[str, Any]:
        """Config overrides making ``steps`` the whole training budget: the learning-rate schedule
        spans it and the replay buffer holds at most that many transitions. ``overrides`` win."""
        return {"total_timesteps": int(steps), **overrides}

    @classmethod
    def check_overrides(cls, env_id: str, overrides: dict[str, Any]) -> str | None:
        """The problem with ``overrides`` (an unknown key, a bad value), or None."""
        try:
            config = cls.load_config(env_id, overrides)
        except KeyError as exc:
            return str(exc.args[0])
        except (TypeError, ValueError) as exc:  # a value of the wrong type or out of range
            return " ".join(str(exc).split())
        return device_problem(config.device)

    @classmethod
    def variant(cls, env_id: str, overrides: dict[str, Any] | None = None) -> str | None:
        """The variant label of a run with ``overrides`` (docs/agent_api.md): None, the agent itself.
        An agent whose configs hold ablations names them (DynSyn: ``dynsyn[groups=random]``)."""
        return None

    def training_mode(self) -> dict[str, Any]:
        """How this agent trains, for the result entry's ``protocol`` (docs/agent_api.md): the
        precision in use (the config may say ``auto``), whether updates overlap sampling, and the
        sampler's worker count."""
        mode: dict[str, Any] = {}
        if self.precision is not None:
            mode["precision"] = str(self.precision)
        mode["overlap"] = bool(self.config.overlap)
        mode["sampler_workers"] = int(self.sampler_workers())
        return mode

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

    def _replay_buffer(self, config: SACConfig) -> tuple[type[CompactReplayBuffer], dict[str, Any]]:
        """(replay buffer class, extra kwargs) of the model: the compact buffer here."""
        return CompactReplayBuffer, {}

    def sampler_workers(self, config: SACConfig | None = None) -> int:
        """Worker processes of the sampler: ``n_workers``, or by default one per usable core.

        With ``overlap`` the learner then shares a core with the workers, which run
        :data:`SAMPLER_NICE` below its priority (:meth:`sampler_nice`): the learner keeps its core
        while it computes the updates, and the workers take it while it waits for them, which it
        does whenever the updates take less than the sampling (docs/agents.md, "Training speed")."""
        config = self.config if config is None else config
        if config.n_workers is not None:
            return int(config.n_workers)
        if "sampler_workers" in self.training_pin:  # the run's count, which changes nothing in it
            return int(self.training_pin["sampler_workers"])
        return usable_cores()

    def resolved_precision(self, config: SACConfig | None = None) -> str:
        """``fp32`` or ``bf16``: the config's ``precision``, ``auto`` resolved for this CPU or,
        with a :attr:`training_pin`, to the precision the run's seeds trained in (a ``ValueError``
        naming the run's where this CPU cannot train in it: bf16 without native bf16)."""
        config = self.config if config is None else config
        pinned = self.training_pin.get("precision")
        return resolve_precision(str(config.precision)) if config.precision != "auto" or pinned is None \
            else self._pinned_precision(pinned)

    @staticmethod
    def _pinned_precision(pinned: Any) -> str:
        if str(pinned) == "bf16" and not (info := cpu_info())["bf16_native"]:
            raise ValueError(f"this run's seeds trained in precision 'bf16' (precision 'auto' on the CPU they started "
                             f"on); this {info['arch']} CPU ({info['model']}) has no native bf16 to go on in: continue "
                             "the run on a CPU with it, or start it in a new out folder")
        return resolve_precision(str(pinned))

    def sampler_nice(self, config: SACConfig | None = None) -> int:
        """How much lower the sampler workers' priority is than the learner's: :data:`SAMPLER_NICE`
        when updates overlap sampling on workers that leave the learner no core of its own, else 0."""
        config = self.config if config is None else config
        workers = self.sampler_workers(config)
        return SAMPLER_NICE if config.overlap and workers >= usable_cores() else 0

    def _build_model(self, config: SACConfig, action_wrapper=None, total_timesteps: int | None = None,
                     log_name: str = "train"):
        """(the normalized vec env, the SB3 model) for ``config``; with a ``log_dir`` the model's
        scalars go to TensorBoard in ``log_dir/tensorboard/<log_name>`` (:data:`LOG_EVERY`), with
        ``verbose`` to stdout, and otherwise nowhere."""
        if config.torch_threads:
            th.set_num_threads(int(config.torch_threads))
        precision = self.resolved_precision(config)
        venv = make_vec_env(self.env_id, config.n_envs, self.sampler_workers(config), env_options=config.env_options,
                            worker_nice=self.sampler_nice(config),
                            worker_idle=SAMPLER_IDLE if self.sampler_nice(config) > 0 else "never")
        if action_wrapper is not None:
            venv = action_wrapper(venv)
        venv = VecNormalize(
            venv,
            norm_obs=bool(config.normalize_observation),
            norm_reward=bool(config.normalize_reward),
            clip_obs=float(config.clip_observation),
            gamma=float(config.gamma),
        )
        policy, policy_kwargs = self._policy(venv)
        activation = str(config.activation).lower()
        if activation not in ACTIVATIONS:
            raise ValueError(f"activation must be one of {sorted(ACTIVATIONS)}, got {config.activation!r}")
        policy_kwargs = {
            "net_arch": {"pi": list(config.net_arch), "qf": list(config.net_arch)},
            "activation_fn": ACTIVATIONS[activation],
            # one fused kernel per optimizer step instead of a dozen ops per tensor
            # (agents.common.update); the moments stay float32
            "optimizer_kwargs": {"fused": True},
            **policy_kwargs,
        }
        ent_coef = config.ent_coef
        # The run's length: the learning-rate schedule spans it, and the replay buffer is capped
        # at the transitions it can collect. A longer buffer is never filled, and allocating it
        # (3e6 x 403 floats) costs seconds and gigabytes in short runs; no sample changes.
        horizon = int(total_timesteps if total_timesteps is not None else config.total_timesteps)
        replay_class, replay_kwargs = self._replay_buffer(config)
        model = self.model_class(
            policy,
            OverlapVecEnv(venv),
            learning_rate=ScheduleByRun(config.learning_rate, config.learning_rate_schedule),
            buffer_size=max(1, min(int(config.buffer_size), horizon + int(config.n_envs))),
            learning_starts=int(config.learning_starts),
            batch_size=int(config.batch_size),
            tau=float(config.tau),
            gamma=float(config.gamma),
            train_freq=int(config.train_freq),
            gradient_steps=int(config.gradient_steps),
            target_update_interval=int(config.target_update_interval),
            ent_coef=ent_coef if isinstance(ent_coef, str) else float(ent_coef),
            target_entropy=config.target_entropy if isinstance(config.target_entropy, str)
            else float(config.target_entropy),
            replay_buffer_class=replay_class,
            replay_buffer_kwargs={"min_episode_steps": int(self.max_episode_steps or 1), **replay_kwargs},
            optimize_memory_usage=True,
            policy_kwargs=policy_kwargs,
            seed=self.seed,
            device=config.device,
            verbose=self.verbose,
        )
        # One logger for the model's life: SB3 would make one at every learn() call (the
        # harness's 1e5-step chunks included), each a new TensorBoard event file, or without a
        # log folder an empty folder in the system's temporary directory.
        if self.log_dir is not None:
            formats = ["stdout", "tensorboard"] if self.verbose else ["tensorboard"]
            model.set_logger(configure_logger(str(self.log_dir / "tensorboard" / log_name), formats))
        else:
            model.set_logger(Logger(folder=None, output_formats=[HumanOutputFormat(sys.stdout)] if self.verbose else []))
        model.schedule_horizon = horizon
        model.overlap = bool(config.overlap)
        apply_precision(model.policy, precision)
        model.precision = precision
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
        self._refuse_policy_only("learn")
        if steps < 0:
            raise ValueError(f"steps must be >= 0, got {steps}")
        if steps == 0:
            return
        self._learn_model(self.model, steps, self._callbacks(on_step, callback), progress_bar)

    def _callbacks(self, on_step, callback) -> list[BaseCallback]:
        callbacks: list[BaseCallback] = []
        if on_step is not None:
            callbacks.append(CallEveryStep(lambda: on_step(self.num_timesteps)))
        if callback is not None:
            callbacks.extend(callback if isinstance(callback, list) else [callback])
        return callbacks

    def _learn_model(self, model, steps: int, callbacks: list[BaseCallback], progress_bar: bool) -> None:
        periodic: list[BaseCallback] = []
        if self.checkpoint_dir is not None and int(self.config.checkpoint_interval) > 0:
            periodic.append(sb3.PeriodicCheckpoint(self, self.checkpoint_dir, int(self.config.checkpoint_interval)))
        if self.log_dir is not None or self.verbose:
            periodic.append(LogScalars(LOG_EVERY, lambda: self.num_timesteps))
        callbacks = [*self._extra_callbacks(), *periodic, *callbacks]
        model.learn(
            total_timesteps=int(steps),
            callback=CallbackList(callbacks),
            reset_num_timesteps=False,
            progress_bar=progress_bar,
            log_interval=None,  # LogScalars writes the logger, every LOG_EVERY steps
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
        self._refuse_policy_only("save a checkpoint")
        return sb3.save_checkpoint(self, Path(directory))

    @staticmethod
    def prune_checkpoints(directory: str | Path, keep: int = 1) -> list[Path]:
        """Keep only the ``keep`` newest checkpoints in ``directory`` (the harness does it when a seed finishes)."""
        return store.prune_checkpoints(Path(directory), keep)

    @staticmethod
    def drop_replay(directory: str | Path) -> int:
        """Delete the replay buffers of every checkpoint in ``directory`` (a finished run's; its
        policy still plays, it can no longer be trained further); the bytes freed
        (``agents.common.checkpoint.store.drop_replay``)."""
        return sum(store.drop_replay(step_dir) for step_dir in sorted(Path(directory).glob("step_*"))
                   if step_dir.is_dir() and not step_dir.is_symlink())

    @classmethod
    def export_policy(cls, directory: str | Path, dest: str | Path) -> Path:
        """A checkpoint under ``dest`` that holds only the policy of the newest checkpoint in
        ``directory`` (0.98 MB for a Legs-Walk seed); it plays, it cannot train
        (``agents.common.checkpoint.sb3.export_policy``). Returns its step directory."""
        return sb3.export_policy(Path(directory), Path(dest), cls)

    @classmethod
    def _policy_extra(cls, extra: dict[str, Any]) -> dict[str, Any]:
        """What a policy export keeps of :meth:`_extra_state`: what :meth:`_restore_policy_state`
        reads. Default: all of it."""
        return extra

    @classmethod
    def load_checkpoint(cls, directory: str | Path, *, policy_only: bool = False,
                        training: dict[str, Any] | None = None) -> Agent:
        """The agent of a checkpoint of this class (``CheckpointError`` for another agent's:
        ``agents.registry.load_agent`` loads any). ``policy_only``: to play the policy, not to
        train (no replay buffer, one env; ``agents.common.checkpoint.sb3.load_checkpoint``).
        ``training``: the run's training mode, kept on this machine (:attr:`training_pin`); a
        precision this CPU cannot train in is refused before any checkpoint is read."""
        if training and training.get("precision") is not None:
            cls._pinned_precision(training["precision"])
        return sb3.load_checkpoint(Path(directory), cls, policy_only=policy_only,
                                   **({"training": training} if training else {}))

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

    def _restore_policy_state(self, state: dict[str, Any]) -> None:
        """What a policy-only load restores of :meth:`_extra_state`: all of it unless a subclass
        keeps training-only state there (DEP-RL's exploration controller)."""
        self._restore_extra_state(state)

    def _refuse_policy_only(self, what: str) -> None:
        if self.policy_only:
            raise RuntimeError(f"{self.name} on {self.env_id}: this agent was loaded with policy_only=True, to play its "
                               f"policy; it cannot {what} (load the checkpoint without policy_only to train on)")

    def _models(self) -> list[tuple[str, Any, VecNormalize]]:
        """The (name, SB3 model, VecNormalize) triples a checkpoint stores."""
        return [("main", self.model, self.vec_env)]
