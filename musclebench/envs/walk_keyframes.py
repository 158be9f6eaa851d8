"""MyoSuite's walk keyframes of MyoLegs, as data, and their pose in musclebench's root frame.

Source: MyoSuite 3.0.0 (PyPI), model file ``myosuite/envs/myo/assets/leg/myolegs_with_torso.xml``,
``<keyframe>`` keys 2 and 3. ``myoLegWalk-v0`` and its terrain variants reset to key 2 by
default (``reset_type="init"``); ``reset_type="random"`` picks key 2 or key 3 (its mirror, left
and right legs swapped) with probability 1/2 each and adds N(0, 0.02) to every coordinate but
the root height and rotation. MyoSuite 2.8.4's ``walk_v0`` (the version DynSyn's code pins)
resets the same way.

The numbers are copied as MyoSuite stores them, in its model's coordinates. Its joint names,
order and qpos/dof addresses are those of the myo-sim MyoLegs model musclebench builds (29
joints, nq 35, nv 34: :data:`JOINT_NAMES`), except for the root frame: MyoSuite's root body
carries a -90 degree yaw that myo-sim's ``Full Body`` root has built into its legs, so the root
quaternion is composed with +90 degrees (MyoSuite's 1.57 rad, :data:`ROOT_YAW`) about z to put
every leg body where MyoSuite has it (``tests/test_musclebench/test_myosuite_parity.py`` checks the leg bodies).

The keys carry key 0's values for the joints that MuJoCo's joint equalities drive from the knee
angle (the knee translations and rotations, the patella): at key 2's right knee of 1.227 rad
they violate the equalities by up to 0.74 rad (the right patella rotation), which MyoSuite's
constraint solver pulls in over the first steps. :func:`myolegs_keyframe` returns the raw
keyframe; the walk env sets the driven joints from their equalities
(:func:`musclebench.envs.walk_bodies.satisfy_joint_couplings`).
"""
from __future__ import annotations

import mujoco
import numpy as np

SOURCE = "MyoSuite 3.0.0, myosuite/envs/myo/assets/leg/myolegs_with_torso.xml, <keyframe> key {index}"
"""Where the numbers come from (format with the key index)."""

DEFAULT_KEY = 2
"""MyoSuite's ``reset_type="init"`` keyframe: the right leg in mid-swing, 1.5 m/s forward."""

MIRROR_KEY = 3
"""Key 2 with the legs swapped; ``reset_type="random"`` draws it half of the time."""

RANDOM_NOISE_SD = 0.02
"""SD of the normal noise of MyoSuite's ``reset_type="random"`` (all coordinates but root height and rotation)."""

ROOT_YAW = 1.57
"""Rotation (rad, about world z) composed with MyoSuite's root quaternion for musclebench's root frame.

MyoSuite's model turns its legs by ``euler="0 0 1.57"`` inside the root (and its keyframes'
root yaw is -1.57 rad): its number, not pi/2, puts musclebench's leg bodies where MyoSuite's
are to float precision (pi/2 leaves them 0.5 mm off, 0.8 mrad of yaw). The composed root
quaternion of the keyframes is then the identity to 1e-7."""

JOINT_NAMES = (
    "root",
    "hip_flexion_r", "hip_adduction_r", "hip_rotation_r",
    "knee_angle_translation2_r", "knee_angle_translation1_r", "knee_angle_r",
    "knee_angle_rotation2_r", "knee_angle_rotation3_r",
    "ankle_angle_r", "subtalar_angle_r", "mtp_angle_r",
    "knee_angle_beta_translation2_r", "knee_angle_beta_translation1_r", "knee_angle_beta_rotation1_r",
    "hip_flexion_l", "hip_adduction_l", "hip_rotation_l",
    "knee_angle_translation2_l", "knee_angle_translation1_l", "knee_angle_l",
    "knee_angle_rotation2_l", "knee_angle_rotation3_l",
    "ankle_angle_l", "subtalar_angle_l", "mtp_angle_l",
    "knee_angle_beta_translation2_l", "knee_angle_beta_translation1_l", "knee_angle_beta_rotation1_l",
)
"""MyoSuite 3.0.0's joint order of ``myolegs_with_torso.xml`` (the free root first, then one per coordinate)."""

# qpos (35): root x, y, z, quaternion (w, x, y, z), then one value per hinge/slide of JOINT_NAMES[1:].
# qvel (34): root linear (world frame), root angular (root frame), then one per hinge/slide.
KEY_QPOS: dict[int, tuple[float, ...]] = {
    2: (
        0.0, 0.0, 1.0, 0.707388, 0.0, 0.0, -0.706825,
        -0.2326, -0.0279385, -0.041886, 0.00247908, 0.00101098, 1.227, 0.0275069, 0.136817,
        0.1672, -0.00117055, -0.000125295, -0.0302192, 0.0395202, -0.194029,
        -0.1652, -0.0279385, -0.041886, 0.00247908, 0.0010198, 0.0888, 0.0275069, 0.136817,
        -0.019, -0.00117055, -0.000125295, -0.0302192, 0.0395202, -0.194029,
    ),
    3: (
        0.0, 0.0, 1.0, 0.707388, 0.0, 0.0, -0.706825,
        -0.1652, -0.0279385, -0.041886, 0.00247908, 0.00101098, 0.0888, 0.0275069, 0.136817,
        -0.019, -0.00117055, -0.000125295, -0.0302192, 0.0395202, -0.194029,
        -0.2326, -0.0279385, -0.041886, 0.00247908, 0.0010198, 1.227, 0.0275069, 0.136817,
        0.1672, -0.00117055, -0.000125295, -0.0302192, 0.0395202, -0.194029,
    ),
}
KEY_QVEL: dict[int, tuple[float, ...]] = {
    2: (
        0.0, -1.5, 0.0, 0.0, 0.0, 0.0,
        4.9066, 0.0, 0.0, 0.0, 0.0, -3.597, 0.0, 0.0, 0.633, 0.0, 0.0, 0.0, 0.0, 0.0,
        0.175, 0.0, 0.0, 0.0, 0.0, 0.175, 0.0, 0.0, 0.988, 0.0, 0.0, 0.0, 0.0, 0.0,
    ),
    3: (
        0.0, -1.5, 0.0, 0.0, 0.0, 0.0,
        -0.576, 0.0, 0.0, 0.0, 0.0, 0.175, 0.0, 0.0, 0.988, 0.0, 0.0, 0.0, 0.0, 0.0,
        4.9066, 0.0, 0.0, 0.0, 0.0, -3.597, 0.0, 0.0, 0.633, 0.0, 0.0, 0.0, 0.0, 0.0,
    ),
}


def root_yaw_quaternion() -> np.ndarray:
    """The unit quaternion of :data:`ROOT_YAW` about world z."""
    quat = np.zeros(4)
    mujoco.mju_axisAngle2Quat(quat, np.array([0.0, 0.0, 1.0]), ROOT_YAW)
    return quat


def to_musclebench_frame(qpos: np.ndarray, qvel: np.ndarray | None = None) -> None:
    """Rewrite a MyoSuite MyoLegs state in musclebench's root frame, in place.

    The root quaternion becomes ``q R(+90 deg z)``; the root's angular velocity, which MuJoCo
    expresses in the root's own frame, is rotated into the new frame. Joint coordinates are
    unchanged.
    """
    yaw = root_yaw_quaternion()
    composed = np.zeros(4)
    mujoco.mju_mulQuat(composed, np.asarray(qpos[3:7], dtype=float), yaw)
    qpos[3:7] = composed
    if qvel is not None:
        inverse = np.zeros(4)
        mujoco.mju_negQuat(inverse, yaw)
        angular = np.zeros(3)
        mujoco.mju_rotVecQuat(angular, np.asarray(qvel[3:6], dtype=float), inverse)
        qvel[3:6] = angular


def to_myosuite_frame(qpos: np.ndarray, qvel: np.ndarray | None = None) -> None:
    """The inverse of :func:`to_musclebench_frame`, in place."""
    yaw = root_yaw_quaternion()
    inverse = np.zeros(4)
    mujoco.mju_negQuat(inverse, yaw)
    composed = np.zeros(4)
    mujoco.mju_mulQuat(composed, np.asarray(qpos[3:7], dtype=float), inverse)
    qpos[3:7] = composed
    if qvel is not None:
        angular = np.zeros(3)
        mujoco.mju_rotVecQuat(angular, np.asarray(qvel[3:6], dtype=float), yaw)
        qvel[3:6] = angular


def myolegs_keyframe(index: int = DEFAULT_KEY, model: mujoco.MjModel | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``(qpos, qvel)`` of MyoSuite's keyframe ``index`` in musclebench's root frame (raw: the
    driven knee joints as the keyframe stores them), the root quaternion normalized as MuJoCo
    compiles it.

    With ``model``, checks that its joints are MyoSuite's, in MyoSuite's order.
    """
    if index not in KEY_QPOS:
        raise ValueError(f"MyoSuite's MyoLegs walk keyframes are {sorted(KEY_QPOS)}, not {index!r}")
    if model is not None:
        names = tuple(model.joint(j).name for j in range(model.njnt))
        if names != JOINT_NAMES or model.nq != len(KEY_QPOS[index]) or model.nv != len(KEY_QVEL[index]):
            raise ValueError(
                "the model's joints are not MyoSuite's MyoLegs joints in MyoSuite's order "
                f"(nq {model.nq}, nv {model.nv}; {names[:3]}...): the keyframe does not apply"
            )
    qpos = np.array(KEY_QPOS[index], dtype=float)
    qpos[3:7] /= np.linalg.norm(qpos[3:7])  # as MuJoCo's compiler normalizes a keyframe's quaternion
    qvel = np.array(KEY_QVEL[index], dtype=float)
    to_musclebench_frame(qpos, qvel)
    return qpos, qvel
