"""Ostrich-Run: run the OstrichRL ostrich forward as fast as possible (paper, Appendix B).

The task is written once, in dm_control's terms, and served two ways:

* :func:`load` returns a ``dm_control.rl.control.Environment`` (control step 0.01 s = 4 physics
  steps of 0.0025 s, 1000 steps);
* :class:`OstrichRunEnv` is ``musclebench/OstrichRun-v0``, a :class:`~musclebench.envs.base.MuscleEnv`
  with the conventions of every musclebench environment.

Where the logic lives: :class:`OstrichPhysics` (a ``dm_control.mujoco.Physics``) names the
quantities -- head height, pelvis height, feet heights, torso angle, centre-of-mass velocity,
muscle state. :class:`OstrichRun` (a ``dm_control.suite.base.Task``) is the only place that
turns them into the observation, the reward terms, the termination test and the reset pose.
The Gymnasium env holds an ``OstrichRun`` and an ``OstrichPhysics`` that wraps the env's own
``MjData`` (no copy: ``wrapper.MjData(env.data)`` shares the buffers) and delegates every one of
those four things to the task. Both paths step with one ``mj_step(nstep=4)`` (the dm_control
environment is built with ``legacy_step=False``), so for the same state and the same actions
they produce the same observations, rewards and terminations, bit for bit.
"""
from __future__ import annotations

import collections
from collections.abc import Mapping
from typing import Any

import mujoco
import numpy as np
from dm_control import mujoco as dm_mujoco
from dm_control.mujoco import wrapper
from dm_control.rl import control
from dm_control.suite import base as suite_base
from dm_env import specs

from musclebench.envs.base import CONTROL_DT, MuscleEnv, ObservationBlock, ObservationLayout, RewardTerm, normalize_action
from musclebench.models import ostrich as ostrich_model

EPISODE_STEPS = 1000
TIME_LIMIT = EPISODE_STEPS * CONTROL_DT  # seconds; dm_control counts episodes in time

REWARD_TERMS = (RewardTerm("velocity", +1.0, "centre-of-mass velocity along world x (m/s)"),)

# Upstream observes these with clipping at ±100 (OstrichRL run.py); activations are in [0, 1]
# and lengths are small, so only velocities and scaled forces can reach the clip.
_CLIP = 100.0
_FORCE_SCALE = 1e-3


def _clip_into(values: np.ndarray, bound: float, out: np.ndarray) -> None:
    """``out[:] = clip(values, -bound, bound)``; two ufuncs cost a fraction of ``np.clip``'s wrapper."""
    np.maximum(values, -bound, out=out, casting="same_kind")
    np.minimum(out, bound, out=out)


class OstrichPhysics(dm_mujoco.Physics):
    """dm_control Physics of the ostrich, with the quantities of the run task by name.

    Build it from a model with :meth:`from_mujoco_model`, or around an existing ``MjData`` with
    :meth:`wrap` (what the Gymnasium env does: the physics then reads and writes that data).
    Every accessor reads the current ``data``; position-dependent values (heights) are those of
    MuJoCo's last kinematics pass, as everywhere in MuJoCo after ``mj_step``.
    """

    HEAD_BODY = "head"
    PELVIS_GEOM = "pelvis"
    FEET_BODIES = ("r_pes", "l_pes")
    TORSO_ANGLE_JOINT = "root_rot_y"  # pitch of the root: the torso's forward/backward tilt
    ROOT_X_JOINT = "root_x"
    ROOT_JOINTS = ("root_x", "root_y", "root_z", "root_rot_x", "root_rot_y", "root_rot_z")

    @classmethod
    def from_mujoco_model(cls, model: mujoco.MjModel) -> OstrichPhysics:
        return cls.wrap(mujoco.MjData(model))

    @classmethod
    def wrap(cls, data: mujoco.MjData) -> OstrichPhysics:
        """A physics that shares ``data`` (and its model) instead of copying it."""
        return cls(wrapper.MjData(data))

    def _reload_from_data(self, data):
        super()._reload_from_data(data)
        self._bind()

    def after_reset(self):
        # dm_control's default recomputes with actuation disabled, which would report zero
        # muscle force at reset; the passive force of a stretched muscle is real, and the
        # Gymnasium path (plain mj_forward) reports it, so do the same here.
        self.forward()

    def _bind(self) -> None:
        """Resolve names to indices and keep views of the data arrays, once."""
        model, data = self.model.ptr, self.data.ptr
        if not np.all(model.actuator_dyntype == mujoco.mjtDyn.mjDYN_MUSCLE) or model.na != model.nu:
            raise ValueError("OstrichPhysics: every actuator of the ostrich must be a muscle with one activation")
        root_joints = [model.joint(name).id for name in self.ROOT_JOINTS]
        if [int(model.jnt_qposadr[j]) for j in root_joints] != list(range(6)) or model.nq != model.nv:
            raise ValueError("OstrichPhysics: the model's first six coordinates must be the root's slides and hinges")
        self._head_id = model.body(self.HEAD_BODY).id
        self._pelvis_geom_id = model.geom(self.PELVIS_GEOM).id
        self._feet_ids = np.array([model.body(name).id for name in self.FEET_BODIES])
        self._torso_angle_adr = int(model.jnt_qposadr[model.joint(self.TORSO_ANGLE_JOINT).id])
        self._root_x_adr = int(model.jnt_qposadr[model.joint(self.ROOT_X_JOINT).id])
        sensor = model.sensor(ostrich_model.COM_VELOCITY_SENSOR)
        adr = int(sensor.adr[0])
        self._xpos, self._geom_xpos = data.xpos, data.geom_xpos
        self._qpos, self._qvel, self._act = data.qpos, data.qvel, data.act
        self._com_velocity = data.sensordata[adr : adr + 3]
        self._muscle_force = data.actuator_force
        self._muscle_length = data.actuator_length
        self._muscle_velocity = data.actuator_velocity
        self.n_muscles = int(model.nu)
        # Hinge joints after the root, with their ranges, for the reset pose.
        self.joint_qpos = np.arange(6, model.nq)
        self.joint_ranges = model.jnt_range[6:].copy()

    # ------------------------------------------------------------------ named quantities
    def head_height(self) -> float:
        """Height of the ``head`` body's frame above the floor (m)."""
        return float(self._xpos[self._head_id, 2])

    def pelvis_height(self) -> float:
        """Height of the ``pelvis`` geom's centre (m)."""
        return float(self._geom_xpos[self._pelvis_geom_id, 2])

    def feet_heights(self, out: np.ndarray | None = None) -> np.ndarray:
        """Heights of the right and left foot (``r_pes``, ``l_pes`` bodies) (m)."""
        out = np.empty(2) if out is None else out
        out[0] = self._xpos[self._feet_ids[0], 2]
        out[1] = self._xpos[self._feet_ids[1], 2]
        return out

    def torso_angle(self) -> float:
        """Pitch of the root (``root_rot_y``, rad): positive tilts the head down."""
        return float(self._qpos[self._torso_angle_adr])

    def center_of_mass_velocity(self) -> np.ndarray:
        """Linear velocity of the whole body's centre of mass, world frame (m/s); a view."""
        return self._com_velocity

    def horizontal_velocity(self) -> float:
        """Centre-of-mass velocity along world x (m/s): the rewarded quantity."""
        return float(self._com_velocity[0])

    def joint_positions(self) -> np.ndarray:
        """qpos without the root's x position (its value is arbitrary in a run); a view."""
        return self._qpos[self._root_x_adr + 1 :]

    def joint_velocities(self) -> np.ndarray:
        return self._qvel

    def muscle_activations(self) -> np.ndarray:
        return self._act

    def muscle_forces(self) -> np.ndarray:
        return self._muscle_force

    def muscle_lengths(self) -> np.ndarray:
        return self._muscle_length

    def muscle_velocities(self) -> np.ndarray:
        return self._muscle_velocity


class OstrichRun(suite_base.Task):
    """The run task: observation, reward, termination and reset of Ostrich-Run.

    ``termination_discount`` is the dm_control discount of the step that ends an episode by a
    fall: 0.0 (default) makes it terminal, as ``terminated=True`` does for the Gymnasium env;
    OstrichRL returned 1.0 (bootstrap through falls) -- pass ``termination_discount=1.0`` for
    that. ``normalize_actions`` (dm_control only; the Gymnasium env always normalizes) maps the
    actions in [-1, 1] through the paper's sigmoid; False writes them to ``ctrl`` unchanged as
    OstrichRL did (MuJoCo then clamps the excitation to [0, 1]).
    """

    def __init__(
        self,
        *,
        velocity_weight: float = 1.0,
        min_head_height: float = 0.9,
        min_pelvis_height: float = 0.6,
        torso_angle_range: tuple[float, float] = (-0.8, 0.8),
        reset_range_scale: float = 0.2,
        termination_discount: float = 0.0,
        normalize_actions: bool = True,
        random: Any = None,
    ):
        low, high = (float(v) for v in torso_angle_range)
        if not low < high:
            raise ValueError(f"torso_angle_range must be (low, high) with low < high, got {torso_angle_range}")
        if not 0.0 <= reset_range_scale <= 1.0:
            raise ValueError(f"reset_range_scale must be in [0, 1] (a fraction of each joint range), got {reset_range_scale}")
        if not 0.0 <= termination_discount <= 1.0:
            raise ValueError(f"termination_discount must be in [0, 1], got {termination_discount}")
        super().__init__(random=random)
        self.velocity_weight = float(velocity_weight)
        self.min_head_height = float(min_head_height)
        self.min_pelvis_height = float(min_pelvis_height)
        self.torso_angle_range = (low, high)
        self.reset_range_scale = float(reset_range_scale)
        self.termination_discount = float(termination_discount)
        self.normalize_actions = bool(normalize_actions)
        self._signed_weights = np.array([REWARD_TERMS[0].sign * self.velocity_weight])
        self._reward_values = np.zeros(len(REWARD_TERMS))
        self._bound_physics: OstrichPhysics | None = None

    # ------------------------------------------------------------------ shared logic
    def observation_blocks(self, physics: OstrichPhysics) -> list[ObservationBlock]:
        """The 596 observed values (OstrichRL order), as blocks writing into float32 views."""
        n = physics.n_muscles
        nq_observed = physics.joint_positions().size

        def head_height(out):
            out[0] = physics.head_height()

        def pelvis_height(out):
            out[0] = physics.pelvis_height()

        def feet_heights(out):
            physics.feet_heights(out=out)

        def qpos(out):
            out[:] = physics.joint_positions()

        def qvel(out):
            _clip_into(physics.joint_velocities(), _CLIP, out)

        def activation(out):
            out[:] = physics.muscle_activations()

        def force(out):
            np.multiply(physics.muscle_forces(), _FORCE_SCALE, out=out, casting="same_kind")
            _clip_into(out, _CLIP, out)

        def length(out):
            out[:] = physics.muscle_lengths()

        def velocity(out):
            _clip_into(physics.muscle_velocities(), _CLIP, out)

        def horizontal_velocity(out):
            out[0] = physics.horizontal_velocity()

        clip = f"clipped to ±{_CLIP:g}"
        return [
            ObservationBlock("head_height", 1, head_height, "height of the head body (m)"),
            ObservationBlock("pelvis_height", 1, pelvis_height, "height of the pelvis geom (m)"),
            ObservationBlock("feet_heights", 2, feet_heights, "height of the right and left foot (r_pes, l_pes) (m)"),
            ObservationBlock("qpos", nq_observed, qpos, "joint positions qpos[1:] (all but the root's x)"),
            ObservationBlock("qvel", physics.joint_velocities().size, qvel, f"joint velocities, {clip}"),
            ObservationBlock("muscle_activation", n, activation, "muscle activations in [0, 1]"),
            ObservationBlock("muscle_force", n, force, f"muscle forces (N) x {_FORCE_SCALE:g}, {clip}"),
            ObservationBlock("muscle_length", n, length, "muscle-tendon lengths (m)"),
            ObservationBlock("muscle_velocity", n, velocity, f"muscle-tendon velocities (m/s), {clip}"),
            ObservationBlock("horizontal_velocity", 1, horizontal_velocity, "centre-of-mass velocity along x (m/s)"),
        ]

    def write_reward_terms(self, physics: OstrichPhysics, values: np.ndarray) -> None:
        """Unweighted reward terms, in ``REWARD_TERMS`` order: ``[v_x of the COM]``."""
        values[0] = physics.horizontal_velocity()

    def termination_reason(self, physics: OstrichPhysics) -> str | None:
        """Which fall condition holds (``"head_height"``, ``"pelvis_height"``, ``"torso_angle"``), or None."""
        if physics.head_height() < self.min_head_height:
            return "head_height"
        if physics.pelvis_height() < self.min_pelvis_height:
            return "pelvis_height"
        angle = physics.torso_angle()
        if angle < self.torso_angle_range[0] or angle > self.torso_angle_range[1]:
            return "torso_angle"
        return None

    def set_initial_pose(self, physics: OstrichPhysics, random) -> None:
        """Root at the model's standing frame (qpos[:6] = 0, body at z = 1.05), joints drawn
        uniformly in ``reset_range_scale`` x their range, velocities zero (OstrichRL's reset).

        ``random`` is a ``numpy.random.Generator`` or ``RandomState`` (both have ``uniform``).
        """
        qpos, qvel = physics.data.ptr.qpos, physics.data.ptr.qvel
        qpos[:6] = 0.0
        low, high = physics.joint_ranges[:, 0], physics.joint_ranges[:, 1]
        qpos[physics.joint_qpos] = random.uniform(low * self.reset_range_scale, high * self.reset_range_scale)
        qvel[:] = 0.0

    # ------------------------------------------------------------------ dm_control Task API
    def initialize_episode(self, physics: OstrichPhysics) -> None:
        self.set_initial_pose(physics, self.random)
        super().initialize_episode(physics)

    def action_spec(self, physics: OstrichPhysics) -> specs.BoundedArray:
        return specs.BoundedArray(
            shape=(physics.n_muscles,), dtype=np.float64, minimum=-1.0, maximum=1.0, name="muscle_actions"
        )

    def before_step(self, action, physics: OstrichPhysics) -> None:
        action = np.asarray(action)
        if action.shape != (physics.n_muscles,):
            raise ValueError(
                f"OstrichRun: action must have shape ({physics.n_muscles},) (one value per muscle), got {action.shape}"
            )
        if not np.issubdtype(action.dtype, np.number) or not np.isfinite(action).all():
            raise ValueError("OstrichRun: action must be finite real numbers (got NaN, inf or a non-numeric dtype)")
        ctrl = physics.data.ptr.ctrl
        if self.normalize_actions:
            normalize_action(action, out=ctrl)
        else:
            ctrl[:] = action

    def observation_spec(self, physics: OstrichPhysics) -> collections.OrderedDict:
        return collections.OrderedDict(
            (block.name, specs.Array(shape=(block.size,), dtype=np.float32, name=block.name))
            for block in self._bind(physics).blocks
        )

    def get_observation(self, physics: OstrichPhysics) -> collections.OrderedDict:
        layout = self._bind(physics)
        for write, view in self._writers:
            write(view)
        # Copies: dm_control users keep TimeSteps, and the buffer is rewritten every step.
        return collections.OrderedDict((name, self._buffer[sl].copy()) for name, sl in layout.slices.items())

    def get_reward(self, physics: OstrichPhysics) -> float:
        self.write_reward_terms(physics, self._reward_values)
        return float(self._signed_weights @ self._reward_values)

    def get_termination(self, physics: OstrichPhysics) -> float | None:
        return None if self.termination_reason(physics) is None else self.termination_discount

    def _bind(self, physics: OstrichPhysics) -> ObservationLayout:
        """Build (once per physics) the observation writers bound to that physics' arrays."""
        if physics is not self._bound_physics:
            self._layout = ObservationLayout(self.observation_blocks(physics))
            self._buffer = np.zeros(self._layout.size, dtype=np.float32)
            self._writers = [(b.write, self._buffer[self._layout.slices[b.name]]) for b in self._layout.blocks]
            self._bound_physics = physics
        return self._layout


def load(
    *,
    time_limit: float = TIME_LIMIT,
    random: Any = None,
    environment_kwargs: Mapping[str, Any] | None = None,
    **task_kwargs: Any,
) -> control.Environment:
    """Ostrich-Run as a dm_control environment (control step 0.01 s = 4 x 0.0025 s).

    ``task_kwargs`` go to :class:`OstrichRun` (weights, thresholds, ``termination_discount``,
    ``normalize_actions``); ``random`` seeds its reset (an int or a ``RandomState``);
    ``environment_kwargs`` go to ``control.Environment`` (e.g. ``flat_observation=True``).
    ``legacy_step`` defaults to False: dm_control's legacy step adds an ``mj_forward`` to every
    control step to refresh the kinematics (about +30 % per control step in plain MuJoCo calls)
    and would make this path's observations differ from the Gymnasium one's.
    """
    physics = OstrichPhysics.from_mujoco_model(ostrich_model.build())
    task = OstrichRun(random=random, **task_kwargs)
    kwargs = {"legacy_step": False, **(environment_kwargs or {})}
    return control.Environment(physics, task, time_limit=time_limit, control_timestep=CONTROL_DT, **kwargs)


class OstrichRunEnv(MuscleEnv):
    """Ostrich-Run (``musclebench/OstrichRun-v0``): run along +x as fast as possible.

    The OstrichRL ostrich: 120 muscles, 56 degrees of freedom (6 for the root: slides x, y, z
    and hinges about x, y, z). Episodes last 1000 steps of 0.01 s.

    Observation (596 values, Table A.1; OstrichRL's order):

    | block | size | content |
    |---|---|---|
    | head_height | 1 | height of the ``head`` body (m) |
    | pelvis_height | 1 | height of the ``pelvis`` geom (m) |
    | feet_heights | 2 | height of the right and left foot (``r_pes``, ``l_pes``) (m) |
    | qpos | 55 | joint positions qpos[1:] (all but the root's x position) |
    | qvel | 56 | joint velocities, clipped to ±100 |
    | muscle_activation | 120 | muscle activations in [0, 1] |
    | muscle_force | 120 | muscle forces (N) x 0.001, clipped to ±100 |
    | muscle_length | 120 | muscle-tendon lengths (m) |
    | muscle_velocity | 120 | muscle-tendon velocities (m/s), clipped to ±100 |
    | horizontal_velocity | 1 | centre-of-mass velocity along x (m/s) |

    Reward ``R = w_v v_x`` (Table A.2):

    | term | weight (default) | value |
    |---|---|---|
    | velocity | +1 | x velocity of the whole body's centre of mass (``subtreelinvel`` of ``ostrich``), m/s |

    Termination (Table A.2): head height below ``min_head_height`` (0.9 m), pelvis height below
    ``min_pelvis_height`` (0.6 m), or the torso angle (root pitch ``root_rot_y``) outside
    ``torso_angle_range`` (-0.8, 0.8) rad. ``info["termination"]`` names the condition.

    Reset (OstrichRL): root coordinates 0 (the body frame at its model height, z = 1.05 m),
    each of the 50 joints drawn from U(``reset_range_scale`` x [low, high]) of its range
    (default 1/5), all velocities 0, activations 0.

    Actions in [-1, 1] pass through the sigmoid of every musclebench env into ``ctrl``; the
    model's ``ctrlrange`` is [-1, 1], which leaves the sigmoid's (0, 1) untouched, and MuJoCo
    uses ``ctrl`` as the muscle excitation.

    The same task as a dm_control environment: :func:`load` (identical observations, rewards
    and terminations for the same states and actions; see ``docs/ostrich_dm_control.md``).
    """

    reward_terms = REWARD_TERMS
    default_camera_config = {"distance": 5.0, "elevation": -10.0, "azimuth": 90.0, "lookat": np.array([0.0, 0.0, 1.0])}

    def __init__(
        self,
        *,
        velocity_weight: float = 1.0,
        min_head_height: float = 0.9,
        min_pelvis_height: float = 0.6,
        torso_angle_range: tuple[float, float] = (-0.8, 0.8),
        reset_range_scale: float = 0.2,
        render_mode: str | None = None,
        width: int = 480,
        height: int = 480,
        camera_name: str | None = None,
    ):
        self.task = OstrichRun(
            velocity_weight=velocity_weight,
            min_head_height=min_head_height,
            min_pelvis_height=min_pelvis_height,
            torso_angle_range=torso_angle_range,
            reset_range_scale=reset_range_scale,
        )
        self.termination: str | None = None
        super().__init__(
            ostrich_model.build(),
            reward_weights={"velocity": velocity_weight},
            render_mode=render_mode,
            width=width,
            height=height,
            camera_name=camera_name,
        )

    def _observation_blocks(self) -> list[ObservationBlock]:
        # The base calls this once, right after creating self.data: the moment to wrap it.
        self.physics = OstrichPhysics.wrap(self.data)
        return self.task.observation_blocks(self.physics)

    def _compute_reward_terms(self, values: np.ndarray) -> None:
        self.task.write_reward_terms(self.physics, values)

    def _is_terminated(self) -> bool:
        self.termination = self.task.termination_reason(self.physics)
        return self.termination is not None

    def _reset_state(self) -> None:
        self.termination = None
        self.task.set_initial_pose(self.physics, self.np_random)

    def _step_info(self) -> dict[str, Any]:
        physics = self.physics
        return {
            "head_height": physics.head_height(),
            "pelvis_height": physics.pelvis_height(),
            "torso_angle": physics.torso_angle(),
            "termination": self.termination,
        }
