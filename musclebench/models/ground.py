"""Where a body meets the floor: shared by the tasks that stand a model on the ground at reset."""
from __future__ import annotations

import mujoco
import numpy as np


def floor_geoms(model: mujoco.MjModel) -> frozenset[int]:
    """The world's plane geoms (the floor)."""
    return frozenset(
        g for g in range(model.ngeom)
        if model.geom_bodyid[g] == 0 and model.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE
    )


def deepest_floor_contact(model: mujoco.MjModel, data: mujoco.MjData, floor: frozenset[int]) -> float | None:
    """Signed distance of the deepest contact with the floor (negative: penetration), or None.

    Runs ``mj_forward`` on ``data`` first so the contacts match its qpos.
    """
    mujoco.mj_forward(model, data)
    contact = data.contact
    distances = [
        float(contact.dist[i]) for i in range(data.ncon)
        if contact.geom1[i] in floor or contact.geom2[i] in floor
    ]
    return min(distances) if distances else None


def height_to_touch_floor(model: mujoco.MjModel, qpos: np.ndarray, root_height_qpos: int, clearance: float) -> float:
    """How far to move the root up (negative: down) so the lowest floor contact sits ``clearance`` above it.

    The body is first lowered into the floor so that the contacts exist (MuJoCo reports a
    contact only within its margin).
    """
    floor = floor_geoms(model)
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    for depth in (0.1, 0.3, 0.6):
        data.qpos[root_height_qpos] = qpos[root_height_qpos] - depth
        deepest = deepest_floor_contact(model, data, floor)
        if deepest is not None:
            return clearance - deepest - depth
    raise RuntimeError("no contact between the model and the floor within 0.6 m below its pose")


def ground_geoms(model: mujoco.MjModel) -> frozenset[int]:
    """The world's plane and heightfield geoms: the floor and, where there is one, the terrain."""
    kinds = (int(mujoco.mjtGeom.mjGEOM_PLANE), int(mujoco.mjtGeom.mjGEOM_HFIELD))
    return frozenset(
        g for g in range(model.ngeom)
        if model.geom_bodyid[g] == 0 and int(model.geom_type[g]) in kinds
        and model.geom_contype[g] | model.geom_conaffinity[g]
    )


def clearance(model: mujoco.MjModel, data: mujoco.MjData, ground: frozenset[int], reach: float = 0.3) -> float | None:
    """Smallest signed distance (m) between the body and the ``ground`` geoms at ``data.qpos``.

    Positive: the lowest point is above the ground; negative: it penetrates. MuJoCo reports a
    contact, with its signed distance, for pairs closer than their margin, so the ground's
    margins are widened to ``reach`` for one collision pass and restored. None: nothing is
    within ``reach``. Runs ``mj_forward`` (with the model's own margins) before returning.
    """
    ids = sorted(ground)
    saved = model.geom_margin[ids].copy()
    try:
        model.geom_margin[ids] = reach
        mujoco.mj_forward(model, data)
        contact = data.contact
        distances = [
            float(contact.dist[i]) for i in range(data.ncon)
            if contact.geom1[i] in ground or contact.geom2[i] in ground
        ]
    finally:
        model.geom_margin[ids] = saved
        mujoco.mj_forward(model, data)
    return min(distances) if distances else None


def stand_on_ground(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    root_height_qpos: int,
    ground: frozenset[int],
    clearance_target: float = 0.002,
    tolerance: float = 2e-4,
) -> float:
    """Move the root of the pose in ``data.qpos`` vertically until its lowest point sits
    ``clearance_target`` above the ground geoms (the terrain under the feet, wherever they are).

    The pose should start above the ground (within 0.3 m). A distance to a sloped surface does
    not change one for one with a vertical shift, so the shift is repeated until the clearance
    is within ``tolerance``. Returns the clearance reached.
    """
    for _ in range(6):
        current = clearance(model, data, ground)
        if current is None:
            raise RuntimeError(f"no ground within 0.3 m of the body (root height qpos[{root_height_qpos}] = "
                               f"{data.qpos[root_height_qpos]:.3f})")
        if abs(current - clearance_target) <= tolerance:
            return current
        data.qpos[root_height_qpos] += clearance_target - current
    return clearance(model, data, ground)
