"""The base class every musclebench environment derives from.

The base owns what the tasks share (see ``docs/design.md``):

* the control step of 0.01 s, made of ``k = 0.01 / timestep`` physics steps taken by one
  ``mujoco.mj_step(model, data, nstep=k)`` call;
* the action space ``Box(-1, 1, (n_muscles,))`` and the sigmoid normalization of the paper
  (Appendix C.1), ``ctrl = 1 / (1 + exp(-5 (a - 0.5)))``;
* validation of actions (shape, NaN, inf) before anything touches the simulation
  (:mod:`musclebench.envs.actions`);
* the observation buffer: one preallocated float32 vector, assembled from named blocks that
  write into their own slice (:mod:`musclebench.envs.observation`; the common blocks -- time,
  joint positions and velocities, muscle forces, lengths, velocities and activations -- come
  with the base, from :mod:`musclebench.envs.common_blocks`);
* the reward as a weighted sum of named terms (:mod:`musclebench.envs.rewards`): the weights
  are the keyword arguments ``<term>_weight`` (defaults from the terms), every term is reported
  in ``info``, and the common terms ``action_regularization`` and ``done`` are computed here;
* the instability guard: a MuJoCo warning (bad qacc, qpos, qvel) or a non-finite state ends
  the episode with ``info["sim_unstable"] = True``, a finite observation and the task's usual
  ``info`` keys (of the last finite state); stepping again without ``reset()`` raises
  :class:`UnstableEpisodeError`;
* seeding and rendering (the keyword arguments ``render_mode``, ``width``, ``height`` and
  ``camera_name``, taken here once for every task; drawing in :mod:`musclebench.envs.rendering`);
* the episode in progress as plain data (``get_sim_state``, ``set_sim_state``: the mixin
  :class:`musclebench.envs.state.EpisodeState`), so that a checkpoint resumes training
  mid-episode exactly where it stopped;
* the configuration record (:meth:`MuscleEnv.env_config`, :func:`task_config`): every
  constructor option with the value the env was built with, defaults included, render options
  aside, and its hash (:func:`config_sha256`), which every result entry records (``docs/harness.md``).

A task subclass declares only what is its own: its observation blocks, its reward terms, its
termination and its reset distribution. Its constructor takes its own parameters and passes
``**options`` (reward weights and render options) on to this one.
"""
from __future__ import annotations

import functools
import hashlib
import importlib
import inspect
import json
import math
import os
from collections.abc import Mapping
from typing import Any, ClassVar

import gymnasium
import mujoco
import numpy as np

from musclebench.envs.actions import action_problem, normalize_action
from musclebench.envs.common_blocks import CommonBlocks
from musclebench.envs.observation import ObservationBlock, ObservationBuffer
from musclebench.envs.options import check_render_options, check_reset_options
from musclebench.envs.rendering import Rendering, human_render_error, human_render_problem
from musclebench.envs.rewards import ACTION_REGULARIZATION, DONE, RewardSum, RewardTerm, weights_from_keywords
from musclebench.envs.state import EpisodeState

__all__ = [
    "CONTROL_DT", "RENDER_OPTIONS", "MuscleEnv", "UnstableEpisodeError", "config_sha256", "default_task_config",
    "task_config",
]

CONTROL_DT = 0.01
"""Seconds of simulated time per environment step, for every environment of the paper."""

_INSTABILITY_WARNINGS = (
    mujoco.mjtWarning.mjWARN_BADQACC,
    mujoco.mjtWarning.mjWARN_BADQPOS,
    mujoco.mjtWarning.mjWARN_BADQVEL,
)


RENDER_OPTIONS = frozenset({"render_mode", "width", "height", "camera_name"})
"""Constructor keywords that change how an env is drawn, not the task: never part of its configuration."""

EPISODE_LENGTH = "max_episode_steps"
"""The key of the episode length (Gymnasium's ``TimeLimit``) in :func:`task_config`."""


class UnstableEpisodeError(RuntimeError):
    """``step()`` was called after an unstable termination without ``reset()``."""


class MuscleEnv(CommonBlocks, Rendering, EpisodeState, gymnasium.Env):
    """Base class of the musclebench environments (see the module docstring).

    Subclasses build their model, then call ``super().__init__(model, **options)``, where
    ``options`` are the reward weights (``<term>_weight`` for each of ``reward_terms``; the
    terms' ``default_weight`` where not given) and the render options. They implement
    :meth:`_observation_blocks`, :meth:`_write_reward_terms`, :meth:`_is_terminated` and
    :meth:`_reset_state`, and declare ``reward_terms``.
    """

    metadata: ClassVar[dict[str, Any]] = {
        "render_modes": ["human", "rgb_array"],
        "render_fps": int(round(1.0 / CONTROL_DT)),
    }
    reward_terms: ClassVar[tuple[RewardTerm, ...]] = ()
    default_camera_config: ClassVar[dict[str, Any]] = {"distance": 3.0, "elevation": -15.0, "azimuth": 90.0}
    reset_options: ClassVar[dict[str, str]] = {}
    """The keys ``reset(options=...)`` accepts, each with what it does; any other is refused."""

    def __init__(
        self,
        model: mujoco.MjModel,
        *,
        render_mode: str | None = None,
        width: int = 480,
        height: int = 480,
        camera_name: str | None = None,
        **weights: float,
    ):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"{type(self).__name__}: render_mode must be one of {self.metadata['render_modes']} "
                f"or None, got {render_mode!r}"
            )
        # Only the modes that can work in this process: where no window can open, "human" is
        # refused here with a Python error (GLFW would abort the interpreter at the first frame),
        # and Gymnasium's check_env checks the modes that remain.
        human_problem = human_render_problem()
        if human_problem is not None:
            if render_mode == "human":
                raise ValueError(human_render_error(type(self).__name__, human_problem))
            self.metadata = {**self.metadata, "render_modes": [m for m in self.metadata["render_modes"] if m != "human"]}
        check_render_options(type(self).__name__, model, width, height, camera_name)
        self.model = model
        self.data = mujoco.MjData(model)
        self.frame_skip = int(round(CONTROL_DT / model.opt.timestep))
        if self.frame_skip < 1 or abs(self.frame_skip * model.opt.timestep - CONTROL_DT) > 1e-9:
            raise ValueError(
                f"{type(self).__name__}: the model timestep {model.opt.timestep} does not divide "
                f"the control step {CONTROL_DT} s"
            )
        self.muscle_ids = np.flatnonzero(model.actuator_dyntype == mujoco.mjtDyn.mjDYN_MUSCLE)
        self.n_muscles = int(self.muscle_ids.size)
        if self.n_muscles == 0:
            raise ValueError(f"{type(self).__name__}: the model has no muscle actuators")
        # When every actuator is a muscle (every model here) the sigmoid writes straight into ctrl.
        self._ctrl_is_muscles = self.n_muscles == model.nu
        self.muscle_names = tuple(model.actuator(int(i)).name for i in self.muscle_ids)
        self.action_space = gymnasium.spaces.Box(-1.0, 1.0, shape=(self.n_muscles,), dtype=np.float32)
        self._action_shape = (self.n_muscles,)
        self._excitation = np.zeros(self.n_muscles)

        self._reward = RewardSum(
            self.reward_terms,
            weights_from_keywords(
                self.reward_terms, weights, type(self).__name__, ", its render options render_mode, width, height, camera_name"
            ),
            type(self).__name__,
            provided={ACTION_REGULARIZATION: self._action_regularization, DONE: self._done},
        )
        self.reward_weights = self._reward.weights

        self._observation_buffer = ObservationBuffer(self._observation_blocks())
        self.observation_layout = self._observation_buffer.layout
        self._observation = self._observation_buffer.vector
        self.observation_space = gymnasium.spaces.Box(
            -np.inf, np.inf, shape=(self.observation_layout.size,), dtype=np.float32
        )

        # A view into MjData's warning counters: reading it costs no Python-level struct access.
        self._warning_counts = self.data.warning.number
        self._instability_ids = [int(w) for w in _INSTABILITY_WARNINGS]
        self._state_spec = mujoco.mjtState.mjSTATE_INTEGRATION
        self._saved_state = np.zeros(mujoco.mj_stateSize(model, self._state_spec))
        self.step_count = 0
        self._terminated = False
        self._ended_unstable = False
        self.render_mode = render_mode
        self._render_width, self._render_height = width, height
        self._camera_name = camera_name
        self._renderer = None

    @classmethod
    def weight_keywords(cls) -> dict[str, float]:
        """The keyword arguments that set reward weights, with their defaults."""
        return {term.keyword: term.default_weight for term in cls.reward_terms}

    @classmethod
    def parameters(cls) -> dict[str, Any]:
        """Every constructor keyword argument of the task and its default, render options aside:
        the task's own (its signature), then the reward weights."""
        own = {
            name: parameter.default
            for name, parameter in inspect.signature(cls.__init__).parameters.items()
            if name != "self" and parameter.kind not in (parameter.VAR_POSITIONAL, parameter.VAR_KEYWORD)
        }
        return {**own, **cls.weight_keywords()}

    # ------------------------------------------------------------------ configuration record
    def __init_subclass__(cls, **kwargs: Any):
        super().__init_subclass__(**kwargs)
        init = cls.__dict__.get("__init__")
        if init is not None and not getattr(init, "_records_options", False):
            cls.__init__ = _recording_init(init)

    @classmethod
    def option_defaults(cls) -> dict[str, Any]:
        """Every option the constructor takes, with its default, render options aside:
        :meth:`parameters` (the task's keywords and the reward weights), then the keywords of
        the classes above it that its ``**options`` reach."""
        defaults = {name: value for name, value in cls.parameters().items() if name not in RENDER_OPTIONS}
        for klass in cls.__mro__:
            if klass is MuscleEnv or not issubclass(klass, MuscleEnv):
                break
            if "__init__" not in klass.__dict__:
                continue
            parameters = inspect.signature(klass.__init__).parameters
            for name, parameter in list(parameters.items())[1:]:
                if (parameter.kind not in (parameter.VAR_POSITIONAL, parameter.VAR_KEYWORD)
                        and parameter.default is not parameter.empty and name not in RENDER_OPTIONS):
                    defaults.setdefault(name, parameter.default)
            if not any(p.kind is p.VAR_KEYWORD for p in parameters.values()):
                break  # nothing passes further up
        return defaults

    @classmethod
    def resolve_options(cls, options: dict[str, Any]) -> dict[str, Any]:
        """Hook: the effective value of every option, from the passed-or-default ones.

        A task whose default stands for a value chosen at construction (e.g. ``None`` meaning
        "the start's own noise") overrides this to return the chosen value, so that the record
        shows it and an in-place change of that choice changes the hash. A pure function of
        ``options``: no model is built.
        """
        return options

    @classmethod
    def config_of(cls, **kwargs: Any) -> dict[str, Any]:
        """The configuration of ``cls(**kwargs)`` without building it: every option of
        :meth:`option_defaults` with its effective value (:meth:`resolve_options`), the defaults
        included, render options aside, as plain JSON values. A passed keyword that no
        signature names is recorded all the same."""
        options = cls.option_defaults()
        options.update((name, value) for name, value in kwargs.items() if name not in RENDER_OPTIONS)
        resolved = cls.resolve_options(options)
        return {str(name): _jsonable(value, f"{cls.__name__}: option {name}") for name, value in resolved.items()}

    def env_config(self) -> dict[str, Any]:
        """This env's configuration: every constructor option with the value it was built with
        (its default where none was passed), render options aside; JSON-able. The values are
        those each constructor of the task received (a subclass's choice for its parent's option
        included). The episode length is a wrapper's (Gymnasium's ``TimeLimit``):
        :func:`task_config` adds it."""
        return type(self).config_of(**getattr(self, "_received_options", {}))

    # ------------------------------------------------------------------ task hooks
    def _observation_blocks(self) -> list[ObservationBlock]:
        raise NotImplementedError

    def _write_reward_terms(self, write) -> None:
        """Pass this step's unweighted value of every task term to ``write``, by name, in one call:
        ``write(velocity=..., position=...)``. ``action_regularization`` and ``done`` (when
        declared) are filled in by the base."""
        raise NotImplementedError

    def _is_terminated(self) -> bool:
        raise NotImplementedError

    def _reset_state(self) -> None:
        """Set qpos, qvel (and anything else) of the freshly reset ``data`` using ``self.np_random``."""
        raise NotImplementedError

    def _after_physics(self) -> None:
        """Compute derived quantities the observation and reward both need (called once per step)."""

    def _step_info(self) -> dict[str, Any]:
        """Task-specific entries for ``info`` (beyond the reward terms)."""
        return {}

    # ------------------------------------------------------------------ common reward terms
    def _action_regularization(self) -> float:
        """‖muscle activations‖ / n_muscles."""
        act = self.data.act
        return math.sqrt(act @ act) / self.n_muscles

    def _done(self) -> float:
        """1.0 on the step the episode terminates."""
        return float(self._terminated)

    def evaluate_reward_terms(self) -> dict[str, float]:
        """The raw value of every term for the current state (as the next step's reward would
        compute them from the derived quantities of the last ``_after_physics``)."""
        self._reward.compute(self._write_reward_terms)
        return self._reward.as_dict()

    # ------------------------------------------------------------------ timing
    @property
    def dt(self) -> float:
        """Control step in seconds (``frame_skip`` physics steps; checked in ``__init__``)."""
        return CONTROL_DT

    # ------------------------------------------------------------------ gymnasium API
    def validate_action(self, action: Any) -> np.ndarray:
        """Return the action as an array, or raise ``ValueError`` naming the env and the problem."""
        array = np.asarray(action)
        problem = action_problem(array, self._action_shape)
        if problem is not None:
            raise ValueError(f"{self._env_name()}: {problem}")
        return array

    def step(self, action):
        if self._ended_unstable:
            raise UnstableEpisodeError(
                f"{self._env_name()}: step() after the episode ended on an unstable simulation "
                "(info['sim_unstable'] was True); call reset() before stepping again"
            )
        action = self.validate_action(action)
        data, model = self.data, self.model
        warnings_before = self._instability_warning_count()
        mujoco.mj_getState(model, data, self._saved_state, self._state_spec)

        if self._ctrl_is_muscles:
            normalize_action(action, out=data.ctrl)
        else:
            data.ctrl[self.muscle_ids] = normalize_action(action, out=self._excitation)
        mujoco.mj_step(model, data, nstep=self.frame_skip)
        self.step_count += 1

        # MuJoCo checks qpos, qvel and qacc at every substep and warns (and resets) on NaN, inf
        # or divergence; a non-finite value that escapes it shows up in the observation below.
        if self._instability_warning_count() != warnings_before:
            return self._unstable_step()

        self._after_physics()
        self._write_observation()
        terminated = self._is_terminated()
        self._terminated = terminated
        reward = self._reward.compute(self._write_reward_terms)
        if not (np.isfinite(reward) and np.isfinite(self._observation).all()):
            return self._unstable_step()

        info = self._reward.info()
        info["sim_unstable"] = False
        info.update(self._step_info())
        if self.render_mode == "human":
            self.render()
        return self._observation.copy(), reward, terminated, False, info

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        check_reset_options(self._env_name(), options, self.reset_options)
        super().reset(seed=seed)
        mujoco.mj_resetData(self.model, self.data)
        self.step_count = 0
        self._terminated = False
        self._ended_unstable = False
        self._reset_state()
        mujoco.mj_forward(self.model, self.data)
        self._after_physics()
        self._write_observation()
        if self.render_mode == "human":
            self.render()
        return self._observation.copy(), {"sim_unstable": False, **self._step_info()}

    # ------------------------------------------------------------------ internals
    def _env_name(self) -> str:
        spec = getattr(self, "spec", None)
        return spec.id if spec is not None else type(self).__name__

    def _write_observation(self) -> None:
        self._observation_buffer.write()

    def _instability_warning_count(self) -> int:
        counts = self._warning_counts
        first, second, third = self._instability_ids
        return int(counts[first] + counts[second] + counts[third])

    def _unstable_step(self):
        """End the episode after a diverged physics step, returning the last finite state."""
        mujoco.mj_setState(self.model, self.data, self._saved_state, self._state_spec)
        mujoco.mj_forward(self.model, self.data)
        self._after_physics()
        self._write_observation()
        np.nan_to_num(self._observation, copy=False, nan=0.0, posinf=0.0, neginf=0.0)
        self._reward.clear()
        info = self._reward.info()
        info["sim_unstable"] = True
        # The task's own entries, of the restored (last finite) state, so that every step's
        # info has the same keys.
        for key, value in self._step_info().items():
            info[key] = value if not isinstance(value, float) or math.isfinite(value) else 0.0
        self._terminated = True
        self._ended_unstable = True
        return self._observation.copy(), 0.0, True, False, info

    def reward_table(self) -> list[tuple[str, float, str]]:
        """Rows (term, signed weight, description) for documentation."""
        return self._reward.table()


# ---------------------------------------------------------------------- configuration record
def _recording_init(init):
    """``init`` keeping the options it receives in ``self._received_options``: every named
    keyword with its value (defaults included) and what its ``**options`` carries. Constructors
    run outermost first, so a class further up, which is called with what its subclass chose,
    has the last word."""
    signature = inspect.signature(init)
    first = next(iter(signature.parameters), None)

    @functools.wraps(init)
    def __init__(self, *args: Any, **kwargs: Any) -> None:
        try:
            bound = signature.bind(self, *args, **kwargs)
        except TypeError:  # the call itself is wrong: let the constructor say so
            return init(self, *args, **kwargs)
        bound.apply_defaults()
        received = self.__dict__.setdefault("_received_options", {})
        for name, value in bound.arguments.items():
            kind = signature.parameters[name].kind
            if name == first or kind is inspect.Parameter.VAR_POSITIONAL:
                continue
            if kind is inspect.Parameter.VAR_KEYWORD:
                received.update(value)
            else:
                received[name] = value
        return init(self, *args, **kwargs)

    __init__._records_options = True  # type: ignore[attr-defined]
    return __init__


def _jsonable(value: Any, where: str) -> Any:
    """``value`` as plain JSON: tuples and arrays as lists, numpy scalars as numbers, paths as text."""
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, (np.bool_,)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        if not math.isfinite(value):
            raise ValueError(f"{where} is {value}, not a finite number")
        return float(value)
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_jsonable(v, where) for v in (value.tolist() if isinstance(value, np.ndarray) else value)]
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v, f"{where}.{k}") for k, v in value.items()}
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    raise TypeError(f"{where} is a {type(value).__name__} ({value!r:.60}), which a configuration record "
                    "cannot hold (plain numbers, text, booleans, None and lists or mappings of them)")


def _time_limit(env: Any) -> int | None:
    """The episode length of the ``TimeLimit`` among ``env``'s wrappers; None without one."""
    while isinstance(env, gymnasium.Wrapper):
        if isinstance(env, gymnasium.wrappers.TimeLimit):
            return int(env._max_episode_steps)
        env = env.env
    return None


def task_config(env: Any) -> dict[str, Any]:
    """What a result records of the env it ran on: :meth:`MuscleEnv.env_config` of the
    unwrapped env and the episode length (``max_episode_steps``) of its ``TimeLimit`` (None
    without one), as ``gymnasium.make`` builds it."""
    config = env.unwrapped.env_config()
    config[EPISODE_LENGTH] = _time_limit(env)
    return config


def default_task_config(env_id: str) -> dict[str, Any]:
    """:func:`task_config` of ``gymnasium.make(env_id)``, computed without building the env:
    its class's options with the registry's keyword arguments and episode length."""
    from musclebench import registry

    entry = registry.get(env_id)
    module, _, name = entry.entry_point.partition(":")
    cls = getattr(importlib.import_module(module), name)
    return {**cls.config_of(**entry.kwargs), EPISODE_LENGTH: entry.max_episode_steps}


def _canonical(value: Any) -> Any:
    # Numbers as floats (a weight of 0 and of 0.0 is one configuration, as YAML may write either).
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, list):
        return [_canonical(v) for v in value]
    if isinstance(value, Mapping):
        return {str(k): _canonical(v) for k, v in value.items()}
    raise TypeError(f"a configuration holds a {type(value).__name__} ({value!r:.60}), not a JSON value")


def config_sha256(config: Mapping[str, Any]) -> str:
    """sha256 (hex) of a configuration's canonical JSON: keys sorted, numbers as floats, no spaces."""
    text = json.dumps(_canonical(dict(config)), sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()
