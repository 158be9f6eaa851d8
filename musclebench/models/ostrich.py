"""The OstrichRL ostrich (La Barbera et al. 2021, MIT): 120 muscles, 56 degrees of freedom.

The root is six joints (slides ``root_x``, ``root_y``, ``root_z`` and hinges ``root_rot_x``,
``root_rot_y``, ``root_rot_z``), so ``qpos`` and ``qvel`` have the same length (56) and every
coordinate is an angle or a distance: no quaternion. The 50 other joints are limited hinges.
The 120 actuators are MuJoCo muscles (``dyntype="muscle"``) with ``ctrlrange="-1 1"``; MuJoCo's
muscle dynamics clamp the excitation to [0, 1], so the sigmoid's (0, 1) output is used as is.

``ostrich.xml`` already carries the whole scene -- a floor plane at z = 0, a light, the
``side`` and ``back`` tracking cameras -- and a ``subtreelinvel`` sensor on the ``ostrich``
body (the centre-of-mass velocity the task rewards). The builder only checks that the floor and
the sensor are there and adds them if a different copy of the files lacks them, so the task
never depends on which copy the asset layer found.
"""
from __future__ import annotations

import mujoco

from musclebench import assets
from musclebench.models import compiled

ROOT_BODY = "ostrich"
COM_VELOCITY_SENSOR = "torso_subtreelinvel"
TIMESTEP = 0.0025  # 4 physics steps per 0.01 s control step


@compiled
def build() -> mujoco.MjModel:
    """Compile the ostrich scene from ``assets.resolve("ostrich") / "ostrich.xml"``."""
    path = assets.resolve("ostrich") / "ostrich.xml"
    if not path.is_file():
        raise FileNotFoundError(
            f"the ostrich asset folder {path.parent} has no ostrich.xml; point MUSCLEBENCH_ASSETS "
            "at a folder with ostrich/ostrich.xml or unset it to download the pinned files"
        )
    with assets.parse_errors_named("ostrich", path):  # names the file and its source
        spec = mujoco.MjSpec.from_file(str(path))
    _ensure_floor(spec)
    _ensure_com_velocity_sensor(spec)
    model = spec.compile()
    if abs(model.opt.timestep - TIMESTEP) > 1e-12:
        raise ValueError(
            f"{path}: timestep {model.opt.timestep} s, expected {TIMESTEP} s (4 physics steps per "
            "0.01 s control step); the ostrich files differ from the pinned OstrichRL version"
        )
    return model


def _ensure_floor(spec: mujoco.MjSpec) -> None:
    if any(geom.type == mujoco.mjtGeom.mjGEOM_PLANE for geom in spec.worldbody.geoms):
        return
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[50.0, 50.0, 0.2])


def _ensure_com_velocity_sensor(spec: mujoco.MjSpec) -> None:
    for sensor in spec.sensors:
        if sensor.name == COM_VELOCITY_SENSOR:
            if sensor.type != mujoco.mjtSensor.mjSENS_SUBTREELINVEL or sensor.objname != ROOT_BODY:
                raise ValueError(
                    f"ostrich.xml: sensor {COM_VELOCITY_SENSOR!r} must be a subtreelinvel of body "
                    f"{ROOT_BODY!r}"
                )
            return
    spec.add_sensor(
        name=COM_VELOCITY_SENSOR,
        type=mujoco.mjtSensor.mjSENS_SUBTREELINVEL,
        objtype=mujoco.mjtObj.mjOBJ_BODY,
        objname=ROOT_BODY,
    )
