"""MyoLegs (MyoSuite, via ``myo-sim``): 80 muscles, a free-floating trunk and two 10-joint legs.

The ``myo-sim`` scene has a floor plane, a light and two cameras; it also stands the body on
a pedestal (a 1.05 m radius cylinder whose top is at z = 0, with the floor 0.4 m below). A
walk needs open ground, so the builder removes the pedestal and puts the floor at z = 0
(MyoSuite's ``noPedestal`` scene). The walk tasks optionally add the terrain heightfield
(:mod:`musclebench.models.terrain`).
The body faces world -y (its left foot is on +x); the walk task measures velocity along its
own heading.
"""
from __future__ import annotations

import mujoco

from musclebench import assets
from musclebench.models import compiled
from musclebench.models import terrain as terrain_module


@compiled
def build(terrain: str = "flat") -> mujoco.MjModel:
    """Compile the MyoLegs scene, with a heightfield for ``terrain`` in {"hilly", "rough"}."""
    if terrain not in terrain_module.TERRAINS:
        raise ValueError(f"unknown terrain {terrain!r}; choose one of {terrain_module.TERRAINS}")
    spec = assets.load_myo_sim_spec("myolegs")
    remove_pedestal(spec)
    if terrain != "flat":
        terrain_module.add_heightfield(spec)
    with assets.quiet_spec_attach():
        return spec.compile()


def remove_pedestal(spec: mujoco.MjSpec) -> None:
    """Delete the scene's pedestal cylinder and move the floor plane to z = 0."""
    for geom in list(spec.worldbody.geoms):
        if geom.type == mujoco.mjtGeom.mjGEOM_CYLINDER and geom.contype:
            spec.delete(geom)
        elif geom.type == mujoco.mjtGeom.mjGEOM_PLANE:
            geom.pos = [geom.pos[0], geom.pos[1], 0.0]
