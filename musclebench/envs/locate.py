"""Arm-Locate: grasp the water bottle and carry it to a random target pose (paper, Appendix B)."""
from __future__ import annotations

import math

import mujoco
import numpy as np

from musclebench.envs.base import MuscleEnv
from musclebench.envs.observation import ObservationBlock
from musclebench.envs.rewards import RewardTerm, action_regularization_term, checked_weight, done_term
from musclebench.models import ms_human

OBJECT_BODY = "waterbottle"
PALM_SITE = "palm_site"

POSITION_WEIGHT = 50.0
ORIENTATION_WEIGHT = 5.0
"""The paper's weights of the two factors R_p and R_o; their product weighs the product term."""

CAMERA_LOOKAT_ABOVE = 0.15
"""How far above the bottle's start the camera looks (m): the middle of the targets' heights
(``target_position_low/high``: 0.1 to 0.3 m above the start)."""

SUCCESS_POSITION = 0.025
SUCCESS_TILT = 0.262
"""A step is a success when the bottle is within 0.025 m of the target position and 0.262 rad
(15 degrees) of its tilt: the paper defines no success for Arm-Locate; these are the thresholds
of MyoSuite's relocate task (``pos_th``, ``rot_th``), the closest published task of the same kind
(docs/decisions.md, "Arm-Locate's success")."""


def _wrap_angle(angle: np.ndarray) -> np.ndarray:
    return np.mod(angle + np.pi, 2.0 * np.pi) - np.pi


def tilt_angles(xmat: np.ndarray) -> tuple[float, float]:
    """The tilt (alpha, beta) of a body whose world rotation is ``xmat`` (3 x 3, or MuJoCo's flat 9).

    The rotation is written ``R = Rz(yaw) Ry(beta) Rx(alpha)`` with z the world vertical, so a
    rotation about the vertical changes only ``yaw``; ``alpha`` and ``beta`` depend on the
    world's vertical as seen from the body (the bottom row of R) alone. ``beta`` is in
    [-pi/2, pi/2]; ``alpha`` is undefined only where ``beta = ±pi/2`` (the body's x axis vertical).
    """
    flat = np.ravel(xmat)
    r20, r21, r22 = float(flat[6]), float(flat[7]), float(flat[8])
    return math.atan2(r21, r22), math.atan2(-r20, math.hypot(r21, r22))


def yaw_angle(xmat: np.ndarray) -> float:
    """The yaw of ``R = Rz(yaw) Ry(beta) Rx(alpha)`` (see :func:`tilt_angles`), in (-pi, pi]."""
    flat = np.ravel(xmat)
    return math.atan2(float(flat[3]), float(flat[0]))


def tilt_quaternion(alpha: float, beta: float, yaw: float = 0.0) -> np.ndarray:
    """Quaternion (w, x, y, z) of ``Rz(yaw) Ry(beta) Rx(alpha)``: the inverse of :func:`tilt_angles`."""
    result = np.array([1.0, 0.0, 0.0, 0.0])
    for axis, angle in ((2, yaw), (1, beta), (0, alpha)):
        factor = np.zeros(4)
        factor[0] = math.cos(0.5 * angle)
        factor[1 + axis] = math.sin(0.5 * angle)
        mujoco.mju_mulQuat(result, result.copy(), factor)
    return result


class LocateEnv(MuscleEnv):
    """Arm-Locate: the 81-muscle MS-Human-700 Arm grasps a water bottle lying on a table and
    carries it to a target position and orientation drawn at every reset.

    Observation (442 values, Table A.1; the parts listed in the paper's Appendix B, in the
    order of ``docs/decisions.md``):

    | block | size | content |
    |---|---|---|
    | time | 1 | simulation time (s) |
    | qpos | 48 | joint positions: 42 arm and hand joints, then the bottle's x, y, z slides and x, y, z hinges |
    | qvel | 48 | joint velocities |
    | muscle_length, muscle_velocity, muscle_force, muscle_activation | 4 x 81 | muscle state (force x 1e-3) |
    | object_position | 3 | bottle position, world frame (m) |
    | target_position | 3 | target position, world frame (m) |
    | object_orientation | 2 | bottle tilt (alpha, beta) of R = Rz(yaw) Ry(beta) Rx(alpha), world axes (rad) |
    | target_orientation | 2 | target tilt, same angles (rad) |
    | position_error | 3 | target - bottle position (m) |
    | orientation_error | 2 | target - bottle tilt, wrapped to [-π, π) (rad) |
    | palm_position | 3 | palm site position (m) |
    | palm_to_object | 3 | bottle - palm position (m) |

    Reward ``R = (w_p R_p) (w_o R_o) + w_r R_r - w_a R_a - w_d R_d`` (paper, Appendix B):

    | term | weight (default) | value |
    |---|---|---|
    | position_orientation | +w_p w_o = 50 x 5 | R_p R_o, R_p = exp(-10 sqrt(‖p_target - p_object‖)), R_o = exp(-2 ‖o_target - o_object‖) |
    | reach | +10 | exp(-10 ‖p_palm - p_object‖) |
    | action_regularization | -1 | ‖activation‖ / 81 |
    | done | -0 | 1 on the step the bottle falls off (Table A.2 has no penalty; upstream's is 0) |

    The paper multiplies the weighted factors, so the product is one term whose weight is
    ``position_weight * orientation_weight``; ``info`` also carries the factors ``position``
    (R_p) and ``orientation`` (R_o). The paper measures orientation "in Euler angle, except
    for the rotation of the bottle around the vertical axis": the bottle's world rotation is
    written ``R = Rz(yaw) Ry(beta) Rx(alpha)`` (z the world vertical) and the orientation is the
    tilt (alpha, beta), which a rotation about the vertical leaves unchanged
    (:func:`tilt_angles`). With the bottle lying on its side, alpha raises or lowers its neck
    and beta rolls it about its long axis; the yaw is ignored. Angle errors are wrapped, so a
    full turn is no error.

    Reset: the Menagerie model's keyframe (the palm at the bottle, which lies on its side on
    the table), joint angles of the arm optionally perturbed by U(±``reset_noise_scale``)
    (default 0, as the DynSyn configuration). The target (a semi-transparent bottle without
    collisions) is placed at the bottle's start position plus an offset drawn uniformly from
    the Table A.2 bounds, in world axes: x (-0.1, 0.1), y (-0.2, 0.2), z (0.1, 0.3) m (z is up,
    x points away from the body); its tilt is the bottle's start tilt plus U(±0.4) rad on each
    of the two tilt angles, and the marker keeps the bottle's start yaw.

    Termination: the bottle below ``min_object_height`` (0.8 m; the table top is at 0.92 m),
    i.e. it fell off the table. There is no other termination; episodes last 200 steps.

    ``info`` (besides every term's value and contribution): ``position`` and ``orientation`` (the
    factors R_p and R_o), ``position_distance`` (‖p_target - p_object‖, m),
    ``orientation_distance`` (the norm of the wrapped tilt error, rad), ``palm_distance`` (m),
    ``drop`` (1.0 once the bottle is below ``min_object_height``) and ``is_success``: the bottle
    within ``success_position`` (0.025 m) of the target position and ``success_tilt``
    (0.262 rad) of its tilt. The harness's task metrics read them (``harness/metrics.py``):
    the final position and tilt errors, the success and the drop of each evaluation episode.
    """

    reward_terms = (
        RewardTerm(
            "position_orientation", +1.0, POSITION_WEIGHT * ORIENTATION_WEIGHT,
            "R_p x R_o: bottle at the target position and tilt",
        ),
        RewardTerm("reach", +1.0, 10.0, "palm close to the bottle"),
        action_regularization_term(1.0),
        done_term(0.0, "the bottle falls off the table"),
    )
    default_camera_config = {"distance": 1.2, "elevation": -30.0, "azimuth": 135.0}
    """The view of videos and rollout sheets: the table from the front and to the side of the
    arm, looking at :data:`CAMERA_LOOKAT_ABOVE` above the bottle's start, so that the hand, the
    bottle and every target the task draws are in the frame (the base's 3 m side view drew the
    bottle a few pixels long). Rendering only: no observation, reward or dynamics depends on it."""

    def __init__(
        self,
        *,
        position_weight: float = POSITION_WEIGHT,
        orientation_weight: float = ORIENTATION_WEIGHT,
        target_position_low: tuple[float, float, float] = (-0.1, -0.2, 0.1),
        target_position_high: tuple[float, float, float] = (0.1, 0.2, 0.3),
        target_orientation_low: tuple[float, float] = (-0.4, -0.4),
        target_orientation_high: tuple[float, float] = (0.4, 0.4),
        min_object_height: float = 0.8,
        reset_noise_scale: float = 0.0,
        success_position: float = SUCCESS_POSITION,
        success_tilt: float = SUCCESS_TILT,
        **options,
    ):
        """``options``: the reward weights ``reach_weight``, ``action_regularization_weight`` and
        ``done_weight`` (defaults: ``reward_terms``) and the render options of
        :class:`~musclebench.envs.base.MuscleEnv`. The product term's weight is
        ``position_weight * orientation_weight``, the paper's two weights."""
        if "position_orientation_weight" in options:
            raise TypeError(
                "LocateEnv(): the product term's weight is position_weight * orientation_weight; "
                "pass those two instead of position_orientation_weight"
            )
        self.target_position_low = np.array(target_position_low, dtype=float)
        self.target_position_high = np.array(target_position_high, dtype=float)
        self.target_orientation_low = np.array(target_orientation_low, dtype=float)
        self.target_orientation_high = np.array(target_orientation_high, dtype=float)
        for name, low, high, size in (
            ("target_position", self.target_position_low, self.target_position_high, 3),
            ("target_orientation", self.target_orientation_low, self.target_orientation_high, 2),
        ):
            if low.shape != (size,) or high.shape != (size,):
                raise ValueError(f"{name}_low and {name}_high must have {size} values each, got {low.shape} and {high.shape}")
            if not np.all(low <= high):
                raise ValueError(f"{name}_low must not exceed {name}_high, got {low.tolist()} and {high.tolist()}")
        if reset_noise_scale < 0:
            raise ValueError(f"reset_noise_scale must be non-negative, got {reset_noise_scale}")
        for name, value in (("success_position", success_position), ("success_tilt", success_tilt)):
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a positive finite threshold (m or rad), got {value!r}")
        self.success_position = float(success_position)
        self.success_tilt = float(success_tilt)
        self.position_weight = checked_weight("LocateEnv", "position_weight", position_weight)
        self.orientation_weight = checked_weight("LocateEnv", "orientation_weight", orientation_weight)
        self.min_object_height = min_object_height
        self.reset_noise_scale = reset_noise_scale

        model = ms_human.build_arm(shared=True)  # never written to: a worker's envs may share it (musclebench.models)
        self._bind(model)
        super().__init__(model, position_orientation_weight=self.position_weight * self.orientation_weight, **options)
        self.default_camera_config = {**type(self).default_camera_config, "lookat": self._camera_lookat(model)}

    @classmethod
    def weight_keywords(cls) -> dict[str, float]:
        """The weights a user passes; the product term's comes from position_weight and orientation_weight."""
        keywords = super().weight_keywords()
        del keywords["position_orientation_weight"]
        return keywords

    def _camera_lookat(self, model: mujoco.MjModel) -> np.ndarray:
        """:data:`CAMERA_LOOKAT_ABOVE` above the bottle at the start keyframe (scratch data: the
        shared model is only read, and no attribute of the env changes)."""
        scratch = mujoco.MjData(model)
        scratch.qpos[:] = self._initial_qpos
        mujoco.mj_kinematics(model, scratch)
        return scratch.xpos[self._object_id] + np.array([0.0, 0.0, CAMERA_LOOKAT_ABOVE])

    def _bind(self, model: mujoco.MjModel) -> None:
        self._object_id = model.body(OBJECT_BODY).id
        self._palm_id = model.site(PALM_SITE).id
        self._target_mocap = int(model.body_mocapid[model.body(ms_human.TARGET_BODY).id])
        if model.nkey < 1:
            raise ValueError("the Arm model has no keyframe to start from")
        self._initial_qpos = model.key_qpos[0].copy()
        object_joints = {j for j in range(model.njnt) if model.jnt_bodyid[j] == self._object_id}
        driven = {int(model.eq_obj1id[e]) for e in range(model.neq) if model.eq_type[e] == mujoco.mjtEq.mjEQ_JOINT}
        # Joints coupled to another by an equality follow it; perturbing them would violate it.
        self._noisy_qpos = np.array([
            model.jnt_qposadr[j] for j in range(model.njnt)
            if j not in object_joints and j not in driven and model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE
        ], dtype=int)
        # Quantities the observation and the reward share, computed once per step.
        self._object_position = np.zeros(3)
        self._object_tilt = np.zeros(2)
        self._target_position = np.zeros(3)
        self._target_tilt = np.zeros(2)
        self._target_yaw = 0.0
        self._position_error = np.zeros(3)
        self._tilt_error = np.zeros(2)
        self._palm_position = np.zeros(3)
        self._palm_to_object = np.zeros(3)
        self._position_distance = 0.0
        self._tilt_distance = 0.0
        self._position_factor = 0.0
        self._orientation_factor = 0.0
        self._reach = 0.0

    # ------------------------------------------------------------------ observation
    def _vector_block(self, name: str, source: np.ndarray, description: str) -> ObservationBlock:
        def write(out: np.ndarray) -> None:
            out[:] = source

        return ObservationBlock(name, source.size, write, description)

    def _observation_blocks(self) -> list[ObservationBlock]:
        return [
            self.time_block(),
            self.qpos_block(),
            self.qvel_block(),
            *self.muscle_blocks(),
            self._vector_block("object_position", self._object_position, "bottle position (m)"),
            self._vector_block("target_position", self._target_position, "target position (m)"),
            self._vector_block("object_orientation", self._object_tilt, "bottle tilt (alpha, beta), invariant to yaw (rad)"),
            self._vector_block("target_orientation", self._target_tilt, "target tilt (alpha, beta) (rad)"),
            self._vector_block("position_error", self._position_error, "target - bottle position (m)"),
            self._vector_block("orientation_error", self._tilt_error, "target - bottle tilt, wrapped (rad)"),
            self._vector_block("palm_position", self._palm_position, "palm position (m)"),
            self._vector_block("palm_to_object", self._palm_to_object, "bottle - palm position (m)"),
        ]

    def _after_physics(self) -> None:
        data = self.data
        self._object_position[:] = data.xpos[self._object_id]
        self._object_tilt[:] = tilt_angles(data.xmat[self._object_id])
        self._palm_position[:] = data.site_xpos[self._palm_id]
        np.subtract(self._target_position, self._object_position, out=self._position_error)
        self._tilt_error[:] = _wrap_angle(self._target_tilt - self._object_tilt)
        np.subtract(self._object_position, self._palm_position, out=self._palm_to_object)
        error = self._position_error
        tilt_error = self._tilt_error
        reach = self._palm_to_object
        self._position_distance = math.sqrt(error @ error)
        self._tilt_distance = math.sqrt(tilt_error @ tilt_error)
        self._position_factor = math.exp(-10.0 * math.sqrt(self._position_distance))
        self._orientation_factor = math.exp(-2.0 * self._tilt_distance)
        self._reach = math.exp(-10.0 * math.sqrt(reach @ reach))

    # ------------------------------------------------------------------ reward, termination
    def _write_reward_terms(self, write) -> None:
        write(position_orientation=self._position_factor * self._orientation_factor, reach=self._reach)

    def _is_terminated(self) -> bool:
        return bool(self._object_position[2] < self.min_object_height)

    def _step_info(self) -> dict:
        position_distance = float(self._position_distance)
        orientation_distance = float(self._tilt_distance)
        dropped = self._is_terminated()
        return {
            "position": self._position_factor,
            "orientation": self._orientation_factor,
            "position_distance": position_distance,
            "orientation_distance": orientation_distance,
            "palm_distance": float(math.sqrt(self._palm_to_object @ self._palm_to_object)),
            "drop": float(dropped),
            "is_success": bool(not dropped and position_distance < self.success_position
                               and orientation_distance < self.success_tilt),
        }

    # ------------------------------------------------------------------ reset
    def _reset_state(self) -> None:
        model, data = self.model, self.data
        rng = self.np_random
        qpos = self._initial_qpos.copy()
        if self.reset_noise_scale:
            qpos[self._noisy_qpos] += rng.uniform(-self.reset_noise_scale, self.reset_noise_scale, self._noisy_qpos.size)
        data.qpos[:] = qpos
        data.qvel[:] = 0.0
        mujoco.mj_kinematics(model, data)
        start = data.xmat[self._object_id]
        self._target_yaw = yaw_angle(start)
        self._target_position[:] = data.xpos[self._object_id] + rng.uniform(self.target_position_low, self.target_position_high)
        self._target_tilt[:] = np.add(tilt_angles(start), rng.uniform(self.target_orientation_low, self.target_orientation_high))
        self.set_target(self._target_position, self._target_tilt)

    def set_target(self, position, tilt) -> None:
        """Place the target at ``position`` (m, world) with tilt ``tilt`` = (alpha, beta) (rad).

        The marker is drawn at the bottle's start yaw (the yaw is not part of the task).
        """
        position = np.asarray(position, dtype=float)
        tilt = np.asarray(tilt, dtype=float)
        if position.shape != (3,) or tilt.shape != (2,) or not (np.isfinite(position).all() and np.isfinite(tilt).all()):
            raise ValueError(f"target needs a finite position (3,) and tilt (2,), got {position!r} and {tilt!r}")
        self._target_position[:] = position
        self._target_tilt[:] = tilt
        self.data.mocap_pos[self._target_mocap] = position
        self.data.mocap_quat[self._target_mocap] = tilt_quaternion(*tilt, yaw=self._target_yaw)
