"""Ostrich-Run: run the OstrichRL ostrich forward as fast as possible (paper, Appendix B).

The task is written once, in dm_control's terms, and served two ways:

* :func:`load` returns a ``dm_control.rl.control.Environment`` (control step 0.01 s = 4 physics
  steps of 0.0025 s, 1000 steps);
* :class:`OstrichRunEnv` is ``musclebench/OstrichRun-v0``, a :class:`~musclebench.envs.base.MuscleEnv`
  with the conventions of every musclebench environment.

Where the logic lives: :class:`OstrichPhysics` (a ``dm_control.mujoco.Physics``, in
:mod:`musclebench.envs.ostrich_physics`) names the quantities -- head height, pelvis height,
feet heights, torso angle, centre-of-mass velocity, muscle state. :class:`OstrichRun` (a ``dm_control.suite.base.Task``) is the only place that
turns them into the observation, the reward terms, the termination test and the reset pose.
The Gymnasium env holds an ``OstrichRun`` and an ``OstrichPhysics`` that wraps the env's own
``MjData`` (no copy: ``wrapper.MjData(env.data)`` shares the buffers) and delegates every one of
those four things to the task. Both paths step with one ``mj_step(nstep=4)`` (the dm_control
environment is built with ``legacy_step=False``), so for the same state and the same actions
they produce the same observations, rewards and terminations, bit for bit. Both observe
through the same :class:`~musclebench.envs.observation.ObservationBuffer`, check actions with
the same :func:`~musclebench.envs.actions.validate_action` and sum the reward with the same
:class:`~musclebench.envs.rewards.RewardSum`.
"""
from __future__ import annotations

import collections
import dataclasses
from collections.abc import Mapping
from typing import Any

import numpy as np
from dm_control.rl import control
from dm_control.suite import base as suite_base
from dm_env import specs

from musclebench.envs.actions import normalize_action, validate_action
from musclebench.envs.base import CONTROL_DT, MuscleEnv
from musclebench.envs.observation import ObservationBlock, ObservationBuffer, ObservationLayout
from musclebench.envs.ostrich_physics import OstrichPhysics
from musclebench.envs.rewards import RewardSum, RewardTerm, weights_from_keywords
from musclebench.models import ostrich as ostrich_model

__all__ = ["EPISODE_STEPS", "REWARD_TERMS", "OstrichRun", "OstrichRunEnv", "RunConditions", "load"]

EPISODE_STEPS = 1000
TIME_LIMIT = EPISODE_STEPS * CONTROL_DT  # seconds; dm_control counts episodes in time

REWARD_TERMS = (RewardTerm("velocity", +1.0, 1.0, "centre-of-mass velocity along world x (m/s)"),)

# Upstream observes these with clipping at ±100 (OstrichRL run.py); activations are in [0, 1]
# and lengths are small, so only velocities and scaled forces can reach the clip.
_CLIP = 100.0
_FORCE_SCALE = 1e-3


@dataclasses.dataclass(frozen=True)
class RunConditions:
    """When a run ends by a fall, and how it starts (Table A.2; OstrichRL's reset).

    The episode ends when the head is below ``min_head_height`` (m), the pelvis below
    ``min_pelvis_height`` (m), or the torso angle (root pitch) outside ``torso_angle_range``
    (rad). At reset each joint is drawn uniformly in ``reset_range_scale`` x its range.
    """

    min_head_height: float = 0.9
    min_pelvis_height: float = 0.6
    torso_angle_range: tuple[float, float] = (-0.8, 0.8)
    reset_range_scale: float = 0.2

    def __post_init__(self):
        low, high = (float(v) for v in self.torso_angle_range)
        if not low < high:
            raise ValueError(f"torso_angle_range must be (low, high) with low < high, got {self.torso_angle_range}")
        if not 0.0 <= self.reset_range_scale <= 1.0:
            raise ValueError(
                f"reset_range_scale must be in [0, 1] (a fraction of each joint range), got {self.reset_range_scale}"
            )
        for name, value in (
            ("min_head_height", float(self.min_head_height)),
            ("min_pelvis_height", float(self.min_pelvis_height)),
            ("torso_angle_range", (low, high)),
            ("reset_range_scale", float(self.reset_range_scale)),
        ):
            object.__setattr__(self, name, value)

    @classmethod
    def take_from(cls, options: dict[str, Any]) -> RunConditions:
        """The conditions among ``options`` (removed from it); defaults for the others."""
        names = [field.name for field in dataclasses.fields(cls)]
        return cls(**{name: options.pop(name) for name in names if name in options})


def _clip_into(values: np.ndarray, bound: float, out: np.ndarray) -> None:
    """``out[:] = clip(values, -bound, bound)``; two ufuncs cost a fraction of ``np.clip``'s wrapper."""
    np.maximum(values, -bound, out=out, casting="same_kind")
    np.minimum(out, bound, out=out)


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
        termination_discount: float = 0.0,
        normalize_actions: bool = True,
        random: Any = None,
        **options: Any,
    ):
        """``options``: the :class:`RunConditions` and the reward weight ``velocity_weight``
        (default: ``REWARD_TERMS``)."""
        self.conditions = RunConditions.take_from(options)
        if not 0.0 <= termination_discount <= 1.0:
            raise ValueError(f"termination_discount must be in [0, 1], got {termination_discount}")
        super().__init__(random=random)
        self.termination_discount = float(termination_discount)
        self.normalize_actions = bool(normalize_actions)
        self._reward = RewardSum(REWARD_TERMS, weights_from_keywords(REWARD_TERMS, options, "OstrichRun"), "OstrichRun")
        self._bound_physics: OstrichPhysics | None = None
        self._observations: ObservationBuffer | None = None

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

    def write_reward_terms(self, physics: OstrichPhysics, write) -> None:
        """Pass the unweighted reward terms to ``write`` by name: the COM's x velocity."""
        write(velocity=physics.horizontal_velocity())

    def termination_reason(self, physics: OstrichPhysics) -> str | None:
        """Which fall condition holds (``"head_height"``, ``"pelvis_height"``, ``"torso_angle"``), or None."""
        conditions = self.conditions
        if physics.head_height() < conditions.min_head_height:
            return "head_height"
        if physics.pelvis_height() < conditions.min_pelvis_height:
            return "pelvis_height"
        angle = physics.torso_angle()
        low, high = conditions.torso_angle_range
        if angle < low or angle > high:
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
        scale = self.conditions.reset_range_scale
        qpos[physics.joint_qpos] = random.uniform(low * scale, high * scale)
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
        action = validate_action(action, (physics.n_muscles,), "OstrichRun")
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
        vector = self._observations.write()
        # Copies: dm_control users keep TimeSteps, and the buffer is rewritten every step.
        return collections.OrderedDict((name, vector[sl].copy()) for name, sl in layout.slices.items())

    def get_reward(self, physics: OstrichPhysics) -> float:
        return self._reward.compute(self.write_reward_terms, physics)

    def get_termination(self, physics: OstrichPhysics) -> float | None:
        return None if self.termination_reason(physics) is None else self.termination_discount

    def _bind(self, physics: OstrichPhysics) -> ObservationLayout:
        """Build (once per physics) the observation writers bound to that physics' arrays."""
        if physics is not self._bound_physics:
            self._observations = ObservationBuffer(self.observation_blocks(physics))
            self._bound_physics = physics
        return self._observations.layout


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

    def __init__(self, **options: Any):
        """``options``: the :class:`RunConditions` (``min_head_height``, ``min_pelvis_height``,
        ``torso_angle_range``, ``reset_range_scale``), the reward weight ``velocity_weight``
        (default: ``REWARD_TERMS``) and the render options of :class:`~musclebench.envs.base.MuscleEnv`."""
        conditions = RunConditions.take_from(options)
        weights = {key: options[key] for key in self.weight_keywords() if key in options}
        self.task = OstrichRun(**dataclasses.asdict(conditions), **weights)
        self.termination: str | None = None
        # never written to: a worker's envs share the one compiled model (musclebench.models), whose
        # buffer (meshes, textures) is about 138 MiB
        super().__init__(ostrich_model.build(shared=True), **options)

    @classmethod
    def parameters(cls) -> dict[str, Any]:
        return {**dataclasses.asdict(RunConditions()), **super().parameters()}

    def _observation_blocks(self) -> list[ObservationBlock]:
        # The base calls this once, right after creating self.data: the moment to wrap it.
        self.physics = OstrichPhysics.wrap(self.data)
        return self.task.observation_blocks(self.physics)

    def _write_reward_terms(self, write) -> None:
        self.task.write_reward_terms(self.physics, write)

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
