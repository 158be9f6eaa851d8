"""The base class every musclebench environment derives from.

The base owns what the tasks share (see ``docs/design.md``):

* the control step of 0.01 s, made of ``k = 0.01 / timestep`` physics steps taken by one
  ``mujoco.mj_step(model, data, nstep=k)`` call;
* the action space ``Box(-1, 1, (n_muscles,))`` and the sigmoid normalization of the paper
  (Appendix C.1), ``ctrl = 1 / (1 + exp(-5 (a - 0.5)))``;
* validation of actions (shape, NaN, inf) before anything touches the simulation;
* the observation buffer: one preallocated float32 vector, assembled from named blocks that
  write into their own slice (the common blocks -- time, joint positions and velocities,
  muscle forces, lengths, velocities and activations -- are provided here);
* the reward as a weighted sum of named terms, every term reported in ``info``;
* the instability guard: a MuJoCo warning (bad qacc, qpos, qvel) or a non-finite state ends
  the episode with ``info["sim_unstable"] = True``, a finite observation and the task's usual
  ``info`` keys (of the last finite state); stepping again without ``reset()`` raises
  :class:`UnstableEpisodeError`;
* seeding and rendering.

A task subclass declares only what is its own: its observation blocks, its reward terms, its
termination and its reset distribution.
"""
from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any, ClassVar

import gymnasium
import mujoco
import numpy as np
from scipy.special import expit

CONTROL_DT = 0.01
"""Seconds of simulated time per environment step, for every environment of the paper."""

SIGMOID_STEEPNESS = 5.0
SIGMOID_CENTER = 0.5
SATURATION = 1000.0
"""|a - 0.5| beyond which the excitation is exactly 0.0 or 1.0 in float64 (expit(±5000))."""

_INSTABILITY_WARNINGS = (
    mujoco.mjtWarning.mjWARN_BADQACC,
    mujoco.mjtWarning.mjWARN_BADQPOS,
    mujoco.mjtWarning.mjWARN_BADQVEL,
)


def normalize_action(action: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """Map a policy action in [-1, 1] to a muscle excitation in (0, 1) (paper, Appendix C.1).

    ``f(a) = 1 / (1 + exp(-5 (a - 0.5)))``: f(-1) = 5.5e-4, f(0) = 0.076, f(1) = 0.924. The map
    is defined for every real number, so actions outside [-1, 1] are not clipped.

    The arithmetic is float64 whatever the action's dtype (a float16 action is widened exactly
    before the map, never rounded by float16 arithmetic). ``a - 0.5`` is limited to
    ±:data:`SATURATION` first: beyond it f is exactly 0.0 or 1.0 in float64 anyway, and the
    limit keeps ``5 (a - 0.5)`` from overflowing for actions near the float64 maximum.
    """
    out = np.empty(np.shape(action), dtype=np.float64) if out is None else out
    # Five ufunc calls with no temporaries (this runs every step); dtype= selects the float64 loop.
    np.subtract(action, SIGMOID_CENTER, out=out, dtype=np.float64)
    np.minimum(out, SATURATION, out=out)
    np.maximum(out, -SATURATION, out=out)
    np.multiply(out, SIGMOID_STEEPNESS, out=out)
    expit(out, out=out)
    return out


class UnstableEpisodeError(RuntimeError):
    """``step()`` was called after an unstable termination without ``reset()``."""


@dataclasses.dataclass(frozen=True)
class ObservationBlock:
    """One named part of the observation vector.

    ``write`` receives the block's own float32 view of the observation buffer and fills it.
    ``description`` is what the env card shows.
    """

    name: str
    size: int
    write: Callable[[np.ndarray], Any]
    description: str = ""


class ObservationLayout:
    """Names and slices of the observation vector, available as ``env.unwrapped.observation_layout``."""

    def __init__(self, blocks: Sequence[ObservationBlock]):
        names = [block.name for block in blocks]
        if len(set(names)) != len(names):
            raise ValueError(f"observation block names must be unique, got {names}")
        self.blocks = tuple(blocks)
        self.slices: dict[str, slice] = {}
        start = 0
        for block in blocks:
            self.slices[block.name] = slice(start, start + block.size)
            start += block.size
        self.size = start

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self.slices)

    def split(self, observation: np.ndarray) -> dict[str, np.ndarray]:
        """The observation as a dict of named parts (views, no copies)."""
        return {name: observation[..., sl] for name, sl in self.slices.items()}

    def table(self) -> list[tuple[str, int, str, str]]:
        """Rows (name, size, index range, description) for documentation."""
        return [
            (b.name, b.size, f"{self.slices[b.name].start}:{self.slices[b.name].stop}", b.description)
            for b in self.blocks
        ]

    def __repr__(self) -> str:
        """The table: one line per block (name, size, index range, description)."""
        rows = self.table()
        name_width = max(len("block"), *(len(r[0]) for r in rows))
        range_width = max(len("indices"), *(len(r[2]) for r in rows))
        lines = [f"ObservationLayout({self.size} values, {len(rows)} blocks)",
                 f"  {'block':<{name_width}}  {'size':>5}  {'indices':<{range_width}}  content"]
        lines += [f"  {n:<{name_width}}  {k:>5}  {r:<{range_width}}  {d}" for n, k, r, d in rows]
        return "\n".join(lines)


@dataclasses.dataclass(frozen=True)
class RewardTerm:
    """A named reward term. The env's reward is ``sum(sign * weight * value)`` over its terms.

    ``weight`` is the constructor keyword argument ``<name>_weight`` (default from Table A.2).
    """

    name: str
    sign: float
    description: str


class MuscleEnv(gymnasium.Env):
    """Base class of the musclebench environments (see the module docstring).

    Subclasses call ``super().__init__(model, reward_weights=..., ...)`` once their model is
    built and implement :meth:`_observation_blocks`, :meth:`_compute_reward_terms`,
    :meth:`_is_terminated` and :meth:`_reset_state`. They declare ``reward_terms``.
    """

    metadata: ClassVar[dict[str, Any]] = {
        "render_modes": ["human", "rgb_array"],
        "render_fps": int(round(1.0 / CONTROL_DT)),
    }
    reward_terms: ClassVar[tuple[RewardTerm, ...]] = ()
    default_camera_config: ClassVar[dict[str, Any]] = {"distance": 3.0, "elevation": -15.0, "azimuth": 90.0}

    def __init__(
        self,
        model: mujoco.MjModel,
        *,
        reward_weights: Mapping[str, float],
        render_mode: str | None = None,
        width: int = 480,
        height: int = 480,
        camera_name: str | None = None,
    ):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"{type(self).__name__}: render_mode must be one of {self.metadata['render_modes']} "
                f"or None, got {render_mode!r}"
            )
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

        unknown = set(reward_weights) - {term.name for term in self.reward_terms}
        missing = {term.name for term in self.reward_terms} - set(reward_weights)
        if unknown or missing:
            raise ValueError(
                f"{type(self).__name__}: reward weights do not match the reward terms "
                f"(unknown: {sorted(unknown)}, missing: {sorted(missing)})"
            )
        self.reward_weights = {term.name: float(reward_weights[term.name]) for term in self.reward_terms}
        self._signed_weights = np.array([t.sign * self.reward_weights[t.name] for t in self.reward_terms])
        self._reward_values = np.zeros(len(self.reward_terms))
        self._contribution_keys = tuple(f"reward_{term.name}" for term in self.reward_terms)
        self._term_keys = tuple(term.name for term in self.reward_terms)

        self.observation_layout = ObservationLayout(self._observation_blocks())
        self._observation = np.zeros(self.observation_layout.size, dtype=np.float32)
        self._block_writers = [
            (block.write, self._observation[self.observation_layout.slices[block.name]])
            for block in self.observation_layout.blocks
        ]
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

    # ------------------------------------------------------------------ task hooks
    def _observation_blocks(self) -> list[ObservationBlock]:
        raise NotImplementedError

    def _compute_reward_terms(self, values: np.ndarray) -> None:
        """Write the unweighted value of every reward term, in ``reward_terms`` order."""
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

    # ------------------------------------------------------------------ common blocks
    @property
    def dt(self) -> float:
        """Control step in seconds (``frame_skip`` physics steps; checked in ``__init__``)."""
        return CONTROL_DT

    def time_block(self) -> ObservationBlock:
        def write(out: np.ndarray) -> None:
            out[0] = self.data.time

        return ObservationBlock("time", 1, write, "simulation time (s)")

    def qpos_block(self, start: int = 0, stop: int | None = None, name: str = "qpos") -> ObservationBlock:
        stop = self.model.nq if stop is None else stop
        qpos = self.data.qpos

        def write(out: np.ndarray) -> None:
            out[:] = qpos[start:stop]

        return ObservationBlock(name, stop - start, write, f"joint positions qpos[{start}:{stop}]")

    def qvel_block(self, scale: float = 1.0, start: int = 0, stop: int | None = None, name: str = "qvel") -> ObservationBlock:
        stop = self.model.nv if stop is None else stop
        qvel = self.data.qvel

        def write(out: np.ndarray) -> None:
            np.multiply(qvel[start:stop], scale, out=out, casting="same_kind")

        suffix = "" if scale == 1.0 else f" x {scale:g}"
        return ObservationBlock(name, stop - start, write, f"joint velocities qvel[{start}:{stop}]{suffix}")

    def _actuator_block(self, name: str, source: np.ndarray, scale: float, clip: float | None, description: str) -> ObservationBlock:
        ids = self.muscle_ids
        contiguous = self._ctrl_is_muscles

        def write(out: np.ndarray) -> None:
            values = source if contiguous else source[ids]
            if scale != 1.0:
                np.multiply(values, scale, out=out, casting="same_kind")
            else:
                out[:] = values
            if clip is not None:  # two ufuncs: np.clip's Python wrapper costs more than both
                np.minimum(out, clip, out=out)
                np.maximum(out, -clip, out=out)

        return ObservationBlock(name, self.n_muscles, write, description)

    def muscle_length_block(self) -> ObservationBlock:
        return self._actuator_block("muscle_length", self.data.actuator_length, 1.0, None, "muscle-tendon lengths (m)")

    def muscle_velocity_block(self, clip: float | None = 100.0) -> ObservationBlock:
        return self._actuator_block(
            "muscle_velocity", self.data.actuator_velocity, 1.0, clip, f"muscle-tendon velocities (m/s), clipped to ±{clip:g}"
        )

    def muscle_force_block(self, scale: float = 1e-3, clip: float | None = 100.0) -> ObservationBlock:
        return self._actuator_block(
            "muscle_force", self.data.actuator_force, scale, clip, f"muscle forces (N) x {scale:g}, clipped to ±{clip:g}"
        )

    def muscle_activation_block(self) -> ObservationBlock:
        act = self.data.act
        act_ids = self.model.actuator_actadr[self.muscle_ids]
        contiguous = bool(np.all(act_ids == np.arange(self.n_muscles)))

        def write(out: np.ndarray) -> None:
            out[:] = act[: out.size] if contiguous else act[act_ids]

        return ObservationBlock("muscle_activation", self.n_muscles, write, "muscle activations in [0, 1]")

    def muscle_blocks(self, force_scale: float = 1e-3) -> list[ObservationBlock]:
        """The four muscle blocks in the order of the MyoSuite environments."""
        return [
            self.muscle_length_block(),
            self.muscle_velocity_block(),
            self.muscle_force_block(scale=force_scale),
            self.muscle_activation_block(),
        ]

    # ------------------------------------------------------------------ gymnasium API
    def validate_action(self, action: Any) -> np.ndarray:
        """Return the action as an array, or raise ``ValueError`` naming the env and the problem."""
        array = np.asarray(action)
        if array.shape != self._action_shape:
            raise ValueError(
                f"{self._env_name()}: action must have shape ({self.n_muscles},) "
                f"(one value per muscle), got shape {array.shape}"
            )
        if array.dtype.kind not in "fiub":
            raise ValueError(f"{self._env_name()}: action must be real numbers, got dtype {array.dtype}")
        # NaN propagates through maximum and minimum and inf is their result, so two reductions
        # answer the common case; unlike a sum they cannot overflow (no warning for huge actions).
        if array.dtype.kind == "f" and not (
            math.isfinite(np.maximum.reduce(array)) and math.isfinite(np.minimum.reduce(array))
        ):
            bad = np.flatnonzero(~np.isfinite(array))
            raise ValueError(
                f"{self._env_name()}: action contains NaN or inf at muscle indices {bad[:10].tolist()}"
                f"{' ...' if bad.size > 10 else ''}"
            )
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
        self._compute_reward_terms(self._reward_values)
        contributions = self._signed_weights * self._reward_values
        reward = float(contributions.sum())
        if not (np.isfinite(reward) and np.isfinite(self._observation).all()):
            return self._unstable_step()

        info = self._reward_info(contributions)
        info["sim_unstable"] = False
        info.update(self._step_info())
        if self.render_mode == "human":
            self.render()
        return self._observation.copy(), reward, terminated, False, info

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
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

    def render(self):
        if self.render_mode is None:
            gymnasium.logger.warn(
                f"{self._env_name()}: render() called without a render_mode; pass "
                "render_mode='rgb_array' (offscreen, set MUJOCO_GL=egl or osmesa on a headless "
                "machine) or 'human' to gymnasium.make"
            )
            return None
        if self._renderer is None:
            from gymnasium.envs.mujoco.mujoco_rendering import MujocoRenderer

            self._renderer = MujocoRenderer(
                self.model,
                self.data,
                default_cam_config=dict(self.default_camera_config),
                width=self._render_width,
                height=self._render_height,
                camera_name=self._camera_name,
                # Tendon-heavy models (700 muscles) draw thousands of visual geoms.
                max_geom=10000,
            )
        return self._renderer.render(self.render_mode)

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    # ------------------------------------------------------------------ internals
    def _env_name(self) -> str:
        spec = getattr(self, "spec", None)
        return spec.id if spec is not None else type(self).__name__

    def _write_observation(self) -> None:
        for write, view in self._block_writers:
            write(view)

    def _reward_info(self, contributions: np.ndarray) -> dict[str, Any]:
        info: dict[str, Any] = dict(zip(self._contribution_keys, contributions.tolist()))
        info.update(zip(self._term_keys, self._reward_values.tolist()))
        return info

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
        self._reward_values[:] = 0.0
        info = self._reward_info(self._reward_values)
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
        return [(t.name, t.sign * self.reward_weights[t.name], t.description) for t in self.reward_terms]
