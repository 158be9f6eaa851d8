"""The reorient task: MyoHand-Reorient100 (paper, Appendix B; MyoSuite ``reorient_sar_v0``)."""
from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np

from musclebench.envs.base import MuscleEnv
from musclebench.envs.observation import ObservationBlock
from musclebench.envs.rewards import RewardTerm, action_regularization_term
from musclebench.models import myohand

_PLACEMENT_CLEARANCE = 2e-4  # m left between object and palm at reset
_PLACEMENT_ITERATIONS = 8


class ReorientEnv(MuscleEnv):
    """Turn an object lying on the palm of MyoHand to a target orientation, without dropping it.

    MyoHand (39 muscles, 23 hand joints) holds the forearm palm up. Every episode draws one of
    100 objects (4 shape types x 25 sizes, :data:`musclebench.models.myohand.OBJECT_SIZES`)
    and a target orientation; the object (1.2 kg) starts lying across the palm in MyoSuite's
    start orientation euler (0, 1.27, 0). Only the direction of the object's own z axis is
    rewarded: spin about that axis is free.

    Observation (200 values, Table A.1). The paper lists time among the parts; the upstream
    layout that has the Table A.1 size carries none, and neither does this one.

    | block | size | content |
    |---|---|---|
    | hand_qpos | 23 | hand joint positions qpos[:23] (rad) |
    | object_position | 3 | position of the ``Object`` body (m, world) |
    | object_velocity | 6 | object joint velocities qvel[-6:] x 0.01 s (slides x, y, z; hinges) |
    | object_axis | 3 | unit object axis: (top - bottom marker) / its length |
    | target_axis | 3 | unit target axis, same construction on the target marker |
    | position_error | 3 | object position - ``eps_ball`` (the start position) (m) |
    | axis_error | 3 | object_axis - target_axis |
    | muscle_length, muscle_velocity, muscle_force, muscle_activation | 4 x 39 | muscle state |

    Differences to upstream in the observation: MyoSuite divides top - bottom by the fixed
    length 0.07 of its XML object, so its ``obj_rot`` is not a unit vector once the object is
    resized; here both axes are unit vectors (the cosine in the reward is unaffected).
    MyoSuite observes the muscle velocities and forces raw; here they come from the base
    helpers (velocity clipped to ±100 m/s, force x ``muscle_force_scale`` = 1e-3 clipped to
    ±100); ``muscle_force_scale=1.0`` gives raw, unclipped forces as upstream.

    Reward, with d = ‖position_error‖ and c = cos(object_axis, target_axis):

    | term | weight (default) | value |
    |---|---|---|
    | position | -1 | d (m) |
    | orientation | +1 | c |
    | drop | -5 | [d > drop_threshold (0.075 m)] |
    | action_regularization | -5 | ‖muscle activations‖ / 39 |
    | bonus | +10 | [c > 0.9][d < 0.075] + 5 [c > 0.95][d < 0.075] |

    Termination: the object is dropped, d > ``drop_threshold``. Episodes last 50 steps
    (0.5 s; the registry's TimeLimit).

    Reset: hand joints 0 except ``pro_sup_r`` = -1.5 (palm up), velocities 0, activations 0.
    The object is drawn uniformly from the 100 and lowered along world z onto the palm until
    it just touches it (centred over metacarpals 2-5, measured on the myo-sim hand, not
    MyoSuite's world coordinates); ``eps_ball`` is moved to that start position. The target
    orientation is euler (U(-1, 1), U(-0.8, 1.2), 0), MuJoCo intrinsic xyz, shown by the
    semi-transparent ``target`` marker beside the hand. Unlike MyoSuite, the object's inertia is
    that of the drawn solid shape (MyoSuite keeps its XML capsule's).

    Physics notes (measured, 100 resets): with zero action (excitation 0.076) the fingers curl
    by themselves (MCP3 flexion about 1 rad after 0.3 s), which pushes the object toward the
    wrist; no object is dropped within 10 steps, but over the full 50 steps 16 of 29 cylinders
    and 21 of 23 capsules roll off (boxes and ellipsoids stay). With action -1 (no muscle tone)
    the 1.2 kg object presses the hand down and every object is dropped by step ~30. The object
    hinges (three Euler angles) have an armature of 1e-5 kg m^2 against the gimbal lock.

    ``info``: ``object_index``, ``object_type``, ``object_size`` (MuJoCo geom size),
    ``orientation_cosine`` (c), ``position_error`` (d), ``is_success`` (c > 0.9 and d < 0.075),
    besides every reward term.
    """

    reward_terms = (
        RewardTerm("position", -1.0, 1.0, "distance of the object to its start position (m)"),
        RewardTerm("orientation", +1.0, 1.0, "cosine between object axis and target axis"),
        RewardTerm("drop", -1.0, 5.0, "1 when the object is farther than drop_threshold from its start"),
        action_regularization_term(5.0),
        RewardTerm("bonus", +1.0, 10.0, "[c > 0.9][d < 0.075] + 5 [c > 0.95][d < 0.075]"),
    )
    default_camera_config = {"distance": 0.6, "elevation": -35.0, "azimuth": 200.0}

    def __init__(
        self,
        *,
        drop_threshold: float = 0.075,
        bonus_position_threshold: float = 0.075,
        bonus_cosine_thresholds: tuple[float, float] = (0.9, 0.95),
        bonus_high_factor: float = 5.0,
        target_euler_low: tuple[float, float, float] = (-1.0, -0.8, 0.0),
        target_euler_high: tuple[float, float, float] = (1.0, 1.2, 0.0),
        muscle_force_scale: float = 1e-3,
        **options,
    ):
        """``options``: the reward weights ``<term>_weight`` (defaults: ``reward_terms``) and the
        render options of :class:`~musclebench.envs.base.MuscleEnv`."""
        if not drop_threshold > 0:
            raise ValueError(f"drop_threshold must be a positive distance in metres, got {drop_threshold}")
        low_cos, high_cos = bonus_cosine_thresholds
        if not -1.0 <= low_cos <= high_cos <= 1.0:
            raise ValueError(
                f"bonus_cosine_thresholds must be (low, high) with -1 <= low <= high <= 1, got {bonus_cosine_thresholds}"
            )
        self._euler_low = np.asarray(target_euler_low, dtype=float)
        self._euler_high = np.asarray(target_euler_high, dtype=float)
        if self._euler_low.shape != (3,) or self._euler_high.shape != (3,) or (self._euler_low > self._euler_high).any():
            raise ValueError(
                f"target_euler_low/high must be 3 angles each with low <= high, got {target_euler_low}, {target_euler_high}"
            )
        if not muscle_force_scale > 0:
            raise ValueError(f"muscle_force_scale must be positive, got {muscle_force_scale}")
        self.drop_threshold = float(drop_threshold)
        self.bonus_position_threshold = float(bonus_position_threshold)
        self.bonus_cosine_thresholds = (float(low_cos), float(high_cos))
        self.bonus_high_factor = float(bonus_high_factor)
        self.muscle_force_scale = float(muscle_force_scale)

        self.scene = myohand.build()
        scene = self.scene
        self.default_camera_config = {**type(self).default_camera_config, "lookat": scene.palm_center.copy()}
        self._pro_sup_qpos = int(scene.model.joint("pro_sup_r").qposadr[0])
        self.object_index = 0
        self._object_axis = np.zeros(3)
        self._target_axis = np.zeros(3)
        self._position_error = np.zeros(3)
        self._distance = 0.0
        self._cosine = 0.0
        self._target_quat = np.zeros(4)
        super().__init__(scene.model, **options)

    # ------------------------------------------------------------------ observation
    def _observation_blocks(self) -> list[ObservationBlock]:
        data, scene = self.data, self.scene
        obj = scene.object_dof

        def object_position(out):
            out[:] = data.xpos[scene.object_body]

        def object_velocity(out):
            np.multiply(data.qvel[obj : obj + 6], self.dt, out=out, casting="same_kind")

        def object_axis(out):
            out[:] = self._object_axis

        def target_axis(out):
            out[:] = self._target_axis

        def position_error(out):
            out[:] = self._position_error

        def axis_error(out):
            np.subtract(self._object_axis, self._target_axis, out=out, casting="same_kind")

        if self.muscle_force_scale == 1.0:
            force = self.muscle_force_block(scale=1.0, clip=None)
        else:
            force = self.muscle_force_block(scale=self.muscle_force_scale)
        return [
            self.qpos_block(0, scene.hand_nq, name="hand_qpos"),
            ObservationBlock("object_position", 3, object_position, "object position (m, world)"),
            ObservationBlock("object_velocity", 6, object_velocity, "object joint velocities qvel[-6:] x 0.01 s"),
            ObservationBlock("object_axis", 3, object_axis, "unit object axis (top - bottom marker)"),
            ObservationBlock("target_axis", 3, target_axis, "unit target axis"),
            ObservationBlock("position_error", 3, position_error, "object position - eps_ball (m)"),
            ObservationBlock("axis_error", 3, axis_error, "object_axis - target_axis"),
            self.muscle_length_block(),
            self.muscle_velocity_block(),
            force,
            self.muscle_activation_block(),
        ]

    def _after_physics(self) -> None:
        # math.sqrt of a dot product: np.linalg.norm costs several microseconds per call.
        data, scene = self.data, self.scene
        site = data.site_xpos
        axis = self._object_axis
        np.subtract(site[scene.object_top_site], site[scene.object_bottom_site], out=axis)
        axis /= math.sqrt(axis @ axis)
        if self.step_count == 0:  # the target is a mocap body: its axis changes only at reset
            target = self._target_axis
            np.subtract(site[scene.target_top_site], site[scene.target_bottom_site], out=target)
            target /= math.sqrt(target @ target)
        error = self._position_error
        np.subtract(data.xpos[scene.object_body], site[scene.eps_ball_site], out=error)
        self._distance = math.sqrt(error @ error)
        self._cosine = float(axis @ self._target_axis)

    # ------------------------------------------------------------------ reward, termination
    def _write_reward_terms(self, write) -> None:
        d, c = self._distance, self._cosine
        near = d < self.bonus_position_threshold
        low, high = self.bonus_cosine_thresholds
        write(
            position=d,
            orientation=c,
            drop=float(d > self.drop_threshold),
            bonus=float(near and c > low) + self.bonus_high_factor * float(near and c > high),
        )

    def _is_terminated(self) -> bool:
        return self._distance > self.drop_threshold

    def _step_info(self) -> dict[str, Any]:
        shape, size = myohand.OBJECT_SIZES[self.object_index]
        return {
            "object_index": self.object_index,
            "object_type": shape,
            "object_size": tuple(float(s) for s in size),
            "orientation_cosine": self._cosine,
            "position_error": self._distance,
            "is_success": bool(self._cosine > self.bonus_cosine_thresholds[0] and self._distance < self.bonus_position_threshold),
        }

    # ------------------------------------------------------------------ reset
    def _reset_state(self) -> None:
        model, data, scene = self.model, self.data, self.scene
        self.object_index = int(self.np_random.integers(len(myohand.OBJECT_SIZES)))
        myohand.apply_object_shape(scene, data, self.object_index)  # uses data as scratch
        euler = self.np_random.uniform(self._euler_low, self._euler_high)
        mujoco.mju_euler2Quat(self._target_quat, euler, "xyz")
        data.mocap_quat[scene.target_mocap] = self._target_quat

        data.qpos[:] = 0.0
        data.qpos[self._pro_sup_qpos] = myohand.PALM_UP_PRONATION
        data.qvel[:] = 0.0
        self._place_object_on_palm()
        mujoco.mj_kinematics(model, data)
        model.site_pos[scene.eps_ball_site] = data.xpos[scene.object_body]

    def _model_state(self) -> dict:
        # The object's shape follows from object_index (an attribute); the start marker does not.
        return {"eps_ball": self.model.site_pos[self.scene.eps_ball_site].copy()}

    def _restore_model(self, saved) -> None:
        myohand.apply_object_shape(self.scene, self.data, self.object_index)  # uses data as scratch
        self.model.site_pos[self.scene.eps_ball_site] = saved["eps_ball"]

    def set_object(self, index: int) -> None:
        """Switch to object ``index`` of the 100 and put it back on the palm (for tests, demos).

        Call between ``reset`` and ``step``; the target orientation is kept.
        """
        self.object_index = int(index)
        # mj_setConst (inside apply_object_shape) uses data as scratch at qpos0.
        hand_qpos = self.data.qpos[: self.scene.hand_nq].copy()
        mocap_quat = self.data.mocap_quat.copy()
        myohand.apply_object_shape(self.scene, self.data, self.object_index)
        self.data.qpos[: self.scene.hand_nq] = hand_qpos
        self.data.mocap_quat[:] = mocap_quat
        self.data.qpos[self.scene.object_qpos : self.scene.object_qpos + 6] = 0.0
        self.data.qvel[:] = 0.0
        self._place_object_on_palm()
        mujoco.mj_kinematics(self.model, self.data)
        self.model.site_pos[self.scene.eps_ball_site] = self.data.xpos[self.scene.object_body]
        mujoco.mj_forward(self.model, self.data)
        self._after_physics()

    def _place_object_on_palm(self) -> None:
        """Lower the object (OBJTz) until its lowest point is on the palm, then lift it out of contact.

        The analytic start puts the object's lowest point at the top of the highest
        metacarpal; the thumb and the palm's curvature can still overlap it, so the object is
        raised by the deepest penetration until no contact with the hand remains.
        """
        model, data, scene = self.model, self.data, self.scene
        shape, size = myohand.OBJECT_SIZES[self.object_index]
        below = myohand.vertical_half_extent(shape, size, scene.object_start_quat)
        z = scene.object_qpos + 2
        data.qpos[z] = scene.palm_center[2] + below + _PLACEMENT_CLEARANCE - scene.object_start_pos[2]
        geom = scene.object_geom
        for _ in range(_PLACEMENT_ITERATIONS):
            mujoco.mj_kinematics(model, data)
            mujoco.mj_collision(model, data)
            contact = data.contact
            mine = (contact.geom1[: data.ncon] == geom) | (contact.geom2[: data.ncon] == geom)
            depth = -contact.dist[: data.ncon][mine].min(initial=0.0)
            if depth <= 0.0:
                return
            data.qpos[z] += depth + _PLACEMENT_CLEARANCE
