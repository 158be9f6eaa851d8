"""The walking bodies (MyoLegs, MS-Human-700 Legs) and their standing pose.

:class:`WalkBody` is what the walk task (:mod:`musclebench.envs.walk`) needs to know about a
legged model: body and joint names, the direction it faces, which coordinates it observes.
:func:`standing_qpos` puts a body on its feet, joint couplings satisfied.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Callable

import mujoco
import numpy as np

from musclebench.models import ground


@dataclasses.dataclass(frozen=True)
class WalkBody:
    """What the walk task needs to know about a legged musculoskeletal model.

    ``forward`` is the world direction the body faces at reset (unit vector in the ground
    plane); the lateral direction is ``forward`` turned 90 degrees to the left.
    ``qpos_observation_start`` is the first joint coordinate observed (2 skips the root's
    horizontal position). ``root_height_qpos`` is the qpos index of the root's vertical
    position, used to stand the body on the ground at reset. ``stride`` names where the
    in-stride start comes from: ``"myosuite_keyframe"`` (MyoSuite's walk keyframes,
    :mod:`musclebench.envs.walk_keyframes`) or ``"gait_cycle"`` (the first ``nq`` coordinates of
    the shipped motion-capture gait cycle, :class:`musclebench.envs.gait.GaitReference`).
    ``root_horizontal_qpos`` are the qpos indices of the root's horizontal position (a start
    taken from motion capture is moved to the origin along them).
    """

    build: Callable[..., mujoco.MjModel]  # (terrain, shared=False): musclebench.models.compiled
    root_body: str
    torso_body: str
    forward: tuple[float, float]
    qpos_observation_start: int
    root_height_qpos: int
    stride: str
    root_horizontal_qpos: tuple[int, int]
    # OpenSim's gait2392 names, which MyoLegs and MS-Human-700 both keep.
    pelvis_body: str = "pelvis"
    feet_bodies: tuple[str, str] = ("talus_l", "talus_r")  # (left, right)
    hip_flexion_joints: tuple[str, str] = ("hip_flexion_l", "hip_flexion_r")  # (left, right)
    hip_regularized_joints: tuple[str, ...] = ("hip_adduction_l", "hip_adduction_r", "hip_rotation_l", "hip_rotation_r")


def _build_myolegs(terrain: str, shared: bool = False) -> mujoco.MjModel:
    from musclebench.models import myolegs

    return myolegs.build(terrain, shared=shared)


def _build_legs(terrain: str, shared: bool = False) -> mujoco.MjModel:
    from musclebench.models import ms_human

    return ms_human.build_legs(terrain, shared=shared)


BODIES: dict[str, WalkBody] = {
    "myolegs": WalkBody(
        build=_build_myolegs, root_body="Full Body", torso_body="torso",
        forward=(0.0, -1.0), qpos_observation_start=2, root_height_qpos=2,
        stride="myosuite_keyframe", root_horizontal_qpos=(0, 1),
    ),
    # MS-Human-700 Legs: the root is three slide joints (pelvis_tz, _ty, _tx: world -y, +z, +x)
    # and three hinges; the body faces +x. All 36 coordinates are observed (36 + 36 + 16 + 400
    # = 488, Table A.1). No joint links the pelvis to the sternum: the sternum stands for the rigid torso.
    "legs": WalkBody(
        build=_build_legs, root_body="pelvis", torso_body="sternum",
        forward=(1.0, 0.0), qpos_observation_start=0, root_height_qpos=1,
        stride="gait_cycle", root_horizontal_qpos=(0, 2),
    ),
}


def satisfy_joint_couplings(model: mujoco.MjModel, qpos: np.ndarray) -> None:
    """Set every joint driven by a joint equality to the value its polynomial prescribes.

    MuJoCo's joint equality reads ``q1 - q1_0 = c0 + c1 (q2 - q2_0) + ... + c4 (q2 - q2_0)^4``
    (``_0``: the ``qpos0`` values). The knees of MyoLegs and MS-Human-700 have couplings with a
    non-zero ``c0``, so ``qpos0`` itself violates them by centimetres; starting from it would
    make the constraint solver snap the knees on the first step.
    """
    for e in range(model.neq):
        if model.eq_type[e] != mujoco.mjtEq.mjEQ_JOINT or not model.eq_active0[e]:
            continue
        driven = model.jnt_qposadr[model.eq_obj1id[e]]
        coefficients = model.eq_data[e, :5]
        if model.eq_obj2id[e] < 0:
            qpos[driven] = model.qpos0[driven] + coefficients[0]
            continue
        driver = model.jnt_qposadr[model.eq_obj2id[e]]
        x = qpos[driver] - model.qpos0[driver]
        qpos[driven] = model.qpos0[driven] + sum(c * x**k for k, c in enumerate(coefficients))


def satisfy_joint_coupling_velocities(model: mujoco.MjModel, qpos: np.ndarray, qvel: np.ndarray) -> None:
    """Set the velocity of every joint driven by a joint equality to the derivative of its
    polynomial times the driver's velocity (the equality's time derivative), at ``qpos``.

    A start that moves (a stride) otherwise leaves the driven joints still while the knee
    turns, and the constraint solver jerks them along on the first step.
    """
    for e in range(model.neq):
        if model.eq_type[e] != mujoco.mjtEq.mjEQ_JOINT or not model.eq_active0[e]:
            continue
        driven = model.jnt_dofadr[model.eq_obj1id[e]]
        if model.eq_obj2id[e] < 0:
            qvel[driven] = 0.0
            continue
        driver_qpos = model.jnt_qposadr[model.eq_obj2id[e]]
        x = qpos[driver_qpos] - model.qpos0[driver_qpos]
        slope = sum(k * c * x ** (k - 1) for k, c in enumerate(model.eq_data[e, :5]) if k)
        qvel[driven] = slope * qvel[model.jnt_dofadr[model.eq_obj2id[e]]]


STANDING_CLEARANCE = 0.002
"""Height (m) of the lowest point of the body above the ground in the standing pose at reset."""


def standing_qpos(model: mujoco.MjModel, root_height_qpos: int, clearance: float = STANDING_CLEARANCE) -> np.ndarray:
    """``qpos0`` with its joint couplings satisfied and the root lowered or raised until the
    lowest foot touches the floor plane."""
    qpos = model.qpos0.copy()
    satisfy_joint_couplings(model, qpos)
    qpos[root_height_qpos] += ground.height_to_touch_floor(model, qpos, root_height_qpos, clearance)
    return qpos
