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
