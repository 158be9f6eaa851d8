"""MS-Human-700 (MuJoCo Menagerie ``ms_human_700``): the full body and its Legs and Arm models.

=============  ===============================  =======  ======  ====================================
key            robot file                       muscles  nq=nv   scene added here
=============  ===============================  =======  ======  ====================================
``legs``       ``MS-Human-700-Locomotion.xml``  100      36      floor and light (``scene_locomotion``)
``arm``        ``MS-Human-700-Manipulation.xml`` 81      48      floor, light; the bottle's target
                                                                 marker made a mocap body
``fullbody``   ``MS-Human-700.xml``             700      85      floor and light (``scene``)
=============  ===============================  =======  ======  ====================================

The robot files have no floor; the Menagerie ships one ``scene*.xml`` per robot file that
includes it and adds a floor plane at z = 0, a light and a camera, and that is what is loaded
(through :mod:`musclebench.assets`, so ``MUSCLEBENCH_ASSETS`` is honoured).

Frames: the base is a chain of three slide joints (``pelvis_tz``, ``pelvis_ty``, ``pelvis_tx``)
and three hinges inside a pelvis body turned 90 degrees about x (an OpenSim, y-up base). In
world coordinates ``pelvis_tx`` moves along +x (forward: the body faces +x), ``pelvis_ty``
along +z (up) and ``pelvis_tz`` along -y (to the body's right).

Timing: the Menagerie files use a 0.002 s timestep; :data:`TIMESTEP` is set explicitly so that
five physics steps make the 0.01 s control step even if an upstream release changes it
(docs/decisions.md: the upstream DynSyn configs of these models use frame skip 5).
"""
from __future__ import annotations

import mujoco

from musclebench import assets
from musclebench.models import terrain as terrain_module
from musclebench.models import compiled

ASSET = "ms_human_700"
TIMESTEP = 0.002

SCENES = {
    "legs": "scene_locomotion.xml",
    "arm": "scene_manipulation.xml",
    "fullbody": "scene.xml",
}
"""The Menagerie scene (floor + light + the robot file) of each model key."""

TARGET_BODY = "target"
"""The Arm model's semi-transparent bottle marker (no collisions), moved by the task."""


def load_spec(model: str) -> mujoco.MjSpec:
    """The uncompiled scene of ``model`` ("legs", "arm" or "fullbody") with the fixed timestep."""
    if model not in SCENES:
        raise ValueError(f"unknown MS-Human-700 model {model!r}; choose one of {sorted(SCENES)}")
    path = assets.asset_file(ASSET, SCENES[model])
    with assets.parse_errors_named(ASSET, path):  # names the file and its source
        spec = mujoco.MjSpec.from_file(str(path))
    spec.option.timestep = TIMESTEP
    return spec


@compiled
def build_legs(terrain: str = "flat") -> mujoco.MjModel:
    """The Legs model (100 muscles, 36 joints) on the floor, optionally with a terrain heightfield."""
    if terrain not in terrain_module.TERRAINS:
        raise ValueError(f"unknown terrain {terrain!r}; choose one of {terrain_module.TERRAINS}")
    spec = load_spec("legs")
    if terrain != "flat":
        terrain_module.add_heightfield(spec)
    return spec.compile()


@compiled
def build_arm() -> mujoco.MjModel:
    """The Arm model (81 muscles) with the water bottle on its table and a movable target marker.

    The marker body becomes a mocap body so that each reset can place it through
    ``data.mocap_pos`` / ``data.mocap_quat`` (part of the simulation state, restored with it).
    """
    spec = load_spec("arm")
    spec.body(TARGET_BODY).mocap = True
    return spec.compile()


@compiled
def build_fullbody() -> mujoco.MjModel:
    """The full MS-Human-700 body (700 muscles, 85 joints) on the floor."""
    return load_spec("fullbody").compile()
