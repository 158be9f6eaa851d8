"""MyoHand (MyoSuite, via ``myo-sim``) with the Reorient100 object set.

The ``myo-sim`` scene is a fixed torso and right arm (no joints above the forearm) whose hand
has 23 joints and 39 muscles, standing on the scene's pedestal (a cylinder whose top is at
z = 0.015, floor plane at z = -0.4, both 1.5 m below the hand, so they do not matter for the
task and are left in place). The hand collides through capsules and boxes with
``contype=1, conaffinity=0``; the object added here has ``contype=conaffinity=1`` so that it
touches the hand and the floor.

What :func:`build` adds (``mujoco.MjSpec`` composition, no XML editing):

* body ``Object`` with the joints ``OBJTx, OBJTy, OBJTz`` (slides along world x, y, z) and
  ``OBJRx, OBJRy, OBJRz`` (hinges about the body's x, y, z axes), the last 6 of nq = nv = 29.
  Its frame is placed 6 cm above the palm (:attr:`HandScene.object_start_pos`) with the start
  orientation euler (0, 1.27, 0) (MyoSuite's); the task lowers it onto the palm with ``OBJTz``
  at reset. The hinges carry a small armature (:data:`HINGE_ARMATURE`, against the Euler-angle
  gimbal lock; MyoSuite's joints have none). One geom
  ``object`` whose type and size are rewritten per episode (:func:`apply_object_shape`), and
  two sites ``object_top`` / ``object_bottom`` on the body's z axis (the object axis);
* body ``target`` (mocap, beside the hand) with a semi-transparent copy of the object,
  ``contype = conaffinity = 0``, and its own ``target_top`` / ``target_bottom`` sites; the
  task sets its orientation per episode through ``data.mocap_quat``;
* world site ``eps_ball`` (the position target), moved per episode to where the object starts.

The object geometry is rewritten in place rather than switching between four pre-built
geoms: one geom keeps the model free of hidden colliders, and MuJoCo dispatches collisions
on ``geom_type`` at run time, so type, ``geom_size``, ``geom_rbound`` and ``geom_aabb`` are
all that the collision pipeline reads. The body's inertia is rewritten too (solid body of
mass 1.2 kg of the drawn shape; MyoSuite keeps the inertia compiled for its XML capsule), and
:func:`apply_object_shape` calls ``mj_setConst`` so that the derived constants (subtree
masses, inverse weights used by the constraint solver) follow.

Object set (:data:`OBJECT_SIZES`): 4 shape types x 25 geometries. MyoSuite gives a 25-entry
table per type; musclebench takes only each size component's range from it
(``docs/decisions.md``, MyoHand-Reorient100), so the 25 sizes of a type are
``linspace(low, high, 25)`` per component (all components rise together, so the
smallest entry has every component at its lower bound).
"""
from __future__ import annotations

import dataclasses

import mujoco
import numpy as np

from musclebench import assets
from musclebench.models import compiled

OBJECT_MASS = 1.2
"""kg, every object (MyoSuite)."""

START_EULER = (0.0, 1.27, 0.0)
"""Start orientation of the object, MuJoCo intrinsic xyz euler angles (MyoSuite)."""

PALM_UP_PRONATION = -1.5
"""``pro_sup_r`` at reset: the forearm turned so that the palm faces up."""

HINGE_ARMATURE = 1e-5
"""kg m^2 added to each object hinge. Three hinges in series are Euler angles: when OBJRy is at
±90 degrees (relative to the start, i.e. inside the target range) OBJRx and OBJRz align and the
mass matrix is singular, which blew up 11 of 200 random-action episodes (QACC warnings) without
it and none with it. 1e-5 is about a tenth of the smallest principal moment in the object set
(9.4e-5, the thinnest capsule about its axis)."""

SHAPE_TYPES: tuple[str, ...] = ("capsule", "ellipsoid", "cylinder", "box")
_MJ_GEOM = {
    "capsule": mujoco.mjtGeom.mjGEOM_CAPSULE,
    "ellipsoid": mujoco.mjtGeom.mjGEOM_ELLIPSOID,
    "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER,
    "box": mujoco.mjtGeom.mjGEOM_BOX,
}
SIZE_RANGES: dict[str, tuple[tuple[float, float], ...]] = {
    # (low, high) of each MuJoCo size component; capsule and cylinder: radius, half-length.
    "capsule": ((0.0125, 0.0213), (0.0218, 0.0491), (0.0, 0.0)),
    "ellipsoid": ((0.00856, 0.02843), (0.0256, 0.04456), (0.02606, 0.04493)),
    "cylinder": ((0.0110, 0.0213), (0.0204, 0.0440), (0.0, 0.0)),
    "box": ((0.01542, 0.02472), (0.0158, 0.0248), (0.0151, 0.02438)),
}
SIZES_PER_TYPE = 25


def _object_sizes() -> tuple[tuple[str, np.ndarray], ...]:
    table = []
    for shape in SHAPE_TYPES:
        lows, highs = np.array(SIZE_RANGES[shape]).T
        for size in np.linspace(lows, highs, SIZES_PER_TYPE):
            table.append((shape, size))
    return tuple(table)


OBJECT_SIZES: tuple[tuple[str, np.ndarray], ...] = _object_sizes()
"""The 100 objects as (shape type, MuJoCo geom size), 25 per type in :data:`SHAPE_TYPES` order."""

_PALM_GEOMS = ("2mcskin_coll_r", "3mcskin_coll_r", "4mcski_r", "5mcskin_r")  # metacarpal skins 2-5
TARGET_OFFSET = np.array([0.12, 0.0, 0.06])
"""Where the target marker is drawn relative to the object start (m): beside and above the hand."""


@dataclasses.dataclass(frozen=True)
class HandScene:
    """The compiled scene and the indices the task reads every step."""

    model: mujoco.MjModel
    object_body: int
    object_geom: int
    target_body: int
    target_mocap: int
    target_geom: int
    object_top_site: int
    object_bottom_site: int
    target_top_site: int
    target_bottom_site: int
    eps_ball_site: int
    object_qpos: int  # first of the object's 6 qpos (OBJTx)
    object_dof: int  # first of its 6 dofs
    hand_nq: int
    palm_center: np.ndarray  # world position on the palm surface (pro_sup = -1.5), m
    object_start_pos: np.ndarray  # the Object body frame at qpos = 0
    object_start_quat: np.ndarray


def palm_center(spec: mujoco.MjSpec) -> np.ndarray:
    """Centre of the palm's surface with the forearm palm-up, measured on the compiled hand.

    The centre of the metacarpal skin capsules 2-5 in x and y; z is the highest top of
    those capsules (the surface an object lying across them rests on).
    """
    with assets.quiet_spec_attach():
        model = spec.compile()
    data = mujoco.MjData(model)
    data.qpos[model.joint("pro_sup_r").qposadr[0]] = PALM_UP_PRONATION
    mujoco.mj_forward(model, data)
    ids = [model.geom(name).id for name in _PALM_GEOMS]
    centre = data.geom_xpos[ids].mean(axis=0)
    tops = data.geom_xpos[ids, 2] + model.geom_size[ids, 0]
    return np.array([centre[0], centre[1], tops.max()])


def _start_quat() -> np.ndarray:
    quat = np.zeros(4)
    mujoco.mju_euler2Quat(quat, np.array(START_EULER), "xyz")
    return quat


@compiled
def build() -> HandScene:
    """Compile MyoHand with the object, the target marker and the position target."""
    spec = assets.load_myo_sim_spec("myohand")
    palm = palm_center(spec)
    start_quat = _start_quat()
    shape, size = OBJECT_SIZES[0]
    # Nominal start: above the palm by the largest half-extent of the set; each episode
    # lowers the object onto the palm with the OBJTz slide (see ReorientEnv._reset_state).
    start_pos = palm + np.array([0.0, 0.0, 0.06])

    obj = spec.worldbody.add_body(name="Object", pos=start_pos, quat=start_quat)
    obj.explicitinertial = True
    obj.mass = OBJECT_MASS
    obj.inertia = solid_inertia(shape, size)
    for name, axis in (("OBJTx", (1, 0, 0)), ("OBJTy", (0, 1, 0)), ("OBJTz", (0, 0, 1))):
        # Slide axes are given in the body frame; rotating them back makes them world x, y, z.
        world_axis = np.zeros(3)
        inverse = np.zeros(4)
        mujoco.mju_negQuat(inverse, start_quat)
        mujoco.mju_rotVecQuat(world_axis, np.array(axis, dtype=float), inverse)
        obj.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=world_axis)
    for name, axis in (("OBJRx", (1, 0, 0)), ("OBJRy", (0, 1, 0)), ("OBJRz", (0, 0, 1))):
        obj.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_HINGE, axis=axis, armature=HINGE_ARMATURE)
    obj.add_geom(
        name="object", type=_MJ_GEOM[shape], size=size, contype=1, conaffinity=1, condim=3,
        rgba=[0.85, 0.45, 0.15, 1.0], group=0,
    )
    obj.add_site(name="object_top", pos=[0, 0, 0.05], size=[0.004, 0, 0], rgba=[0.1, 0.8, 0.1, 1])
    obj.add_site(name="object_bottom", pos=[0, 0, -0.05], size=[0.004, 0, 0], rgba=[0.8, 0.1, 0.1, 1])

    target = spec.worldbody.add_body(name="target", mocap=True, pos=start_pos + TARGET_OFFSET)
    target.add_geom(
        name="target", type=_MJ_GEOM[shape], size=size, contype=0, conaffinity=0,
        rgba=[0.15, 0.45, 0.85, 0.3], group=1,
    )
    target.add_site(name="target_top", pos=[0, 0, 0.05], size=[0.004, 0, 0], rgba=[0.1, 0.8, 0.1, 0.3])
    target.add_site(name="target_bottom", pos=[0, 0, -0.05], size=[0.004, 0, 0], rgba=[0.8, 0.1, 0.1, 0.3])
    spec.worldbody.add_site(name="eps_ball", pos=start_pos, size=[0.075, 0, 0], rgba=[0.2, 0.8, 0.2, 0.1], group=3)

    with assets.quiet_spec_attach():
        model = spec.compile()
    object_body = model.body("Object").id
    first_joint = model.joint("OBJTx").id
    names = [model.joint(int(model.body_jntadr[object_body]) + i).name for i in range(model.body_jntnum[object_body])]
    if names != ["OBJTx", "OBJTy", "OBJTz", "OBJRx", "OBJRy", "OBJRz"] or model.jnt_qposadr[first_joint] != model.nq - 6:
        raise RuntimeError(f"the object joints must be the last 6 coordinates, got {names}")
    return HandScene(
        model=model,
        object_body=object_body,
        object_geom=model.geom("object").id,
        target_body=model.body("target").id,
        target_mocap=int(model.body_mocapid[model.body("target").id]),
        target_geom=model.geom("target").id,
        object_top_site=model.site("object_top").id,
        object_bottom_site=model.site("object_bottom").id,
        target_top_site=model.site("target_top").id,
        target_bottom_site=model.site("target_bottom").id,
        eps_ball_site=model.site("eps_ball").id,
        object_qpos=int(model.jnt_qposadr[first_joint]),
        object_dof=int(model.jnt_dofadr[first_joint]),
        hand_nq=int(model.nq - 6),
        palm_center=palm,
        object_start_pos=start_pos,
        object_start_quat=start_quat,
    )


def solid_inertia(shape: str, size: np.ndarray, mass: float = OBJECT_MASS) -> np.ndarray:
    """Principal moments of inertia (body = geom frame) of a uniform solid of ``mass``."""
    if shape == "box":
        x, y, z = 2 * np.asarray(size[:3])
        return mass / 12 * np.array([y**2 + z**2, x**2 + z**2, x**2 + y**2])
    if shape == "ellipsoid":
        a, b, c = size[:3]
        return mass / 5 * np.array([b**2 + c**2, a**2 + c**2, a**2 + b**2])
    if shape == "cylinder":
        r, h = size[0], 2 * size[1]
        side = mass * (3 * r**2 + h**2) / 12
        return np.array([side, side, mass * r**2 / 2])
    if shape == "capsule":
        # A cylinder of length 2L plus two hemispheres, the mass split by volume.
        r, half = size[0], size[1]
        v_cyl, v_sph = np.pi * r**2 * 2 * half, 4 / 3 * np.pi * r**3
        m_cyl, m_sph = mass * v_cyl / (v_cyl + v_sph), mass * v_sph / (v_cyl + v_sph)
        axial = m_cyl * r**2 / 2 + 2 / 5 * m_sph * r**2
        # Hemispheres: own inertia 83/320 m r^2 about the centre of mass, at 3r/8 from the flat face.
        hemisphere = m_sph * (83 / 320 * r**2 + (half + 3 * r / 8) ** 2)
        side = m_cyl * (3 * r**2 + (2 * half) ** 2) / 12 + hemisphere
        return np.array([side, side, axial])
    raise ValueError(f"unknown object shape {shape!r}; choose one of {SHAPE_TYPES}")


def axis_half_extent(shape: str, size: np.ndarray) -> float:
    """Distance from the centre to the end of the object along its own z axis (marker offset)."""
    if shape == "capsule":
        return float(size[0] + size[1])
    if shape == "cylinder":
        return float(size[1])
    return float(size[2])


def vertical_half_extent(shape: str, size: np.ndarray, quat: np.ndarray) -> float:
    """How far the object reaches below its centre along world z, at orientation ``quat``."""
    down = np.zeros(3)
    inverse = np.zeros(4)
    mujoco.mju_negQuat(inverse, quat)
    mujoco.mju_rotVecQuat(down, np.array([0.0, 0.0, 1.0]), inverse)  # world z in the body frame
    u = np.abs(down)
    if shape == "box":
        return float(u @ size[:3])
    if shape == "ellipsoid":
        return float(np.linalg.norm(size[:3] * u))
    if shape == "capsule":
        return float(size[0] + size[1] * u[2])
    if shape == "cylinder":
        return float(size[0] * np.hypot(u[0], u[1]) + size[1] * u[2])
    raise ValueError(f"unknown object shape {shape!r}; choose one of {SHAPE_TYPES}")


def _bounds(shape: str, size: np.ndarray) -> tuple[float, np.ndarray]:
    """``geom_rbound`` and the ``geom_aabb`` half-sizes MuJoCo would compile for the shape."""
    if shape == "capsule":
        r, half = size[0], size[1]
        return r + half, np.array([r, r, r + half])
    if shape == "cylinder":
        r, half = size[0], size[1]
        return float(np.hypot(r, half)), np.array([r, r, half])
    if shape == "ellipsoid":
        return float(np.max(size[:3])), np.array(size[:3], dtype=float)
    if shape == "box":
        return float(np.linalg.norm(size[:3])), np.array(size[:3], dtype=float)
    raise ValueError(f"unknown object shape {shape!r}; choose one of {SHAPE_TYPES}")


def apply_object_shape(scene: HandScene, data: mujoco.MjData, index: int) -> None:
    """Give the object and the target marker object ``index`` of :data:`OBJECT_SIZES`.

    Writes geom type, size and bounds of both geoms, the marker sites, and the object's
    inertia, then recomputes the model's derived constants (``mj_setConst``).
    """
    if not 0 <= index < len(OBJECT_SIZES):
        raise ValueError(f"object index must be in [0, {len(OBJECT_SIZES)}), got {index}")
    model = scene.model
    shape, size = OBJECT_SIZES[index]
    rbound, half_sizes = _bounds(shape, size)
    for geom in (scene.object_geom, scene.target_geom):
        model.geom_type[geom] = _MJ_GEOM[shape]
        model.geom_size[geom] = size
        model.geom_rbound[geom] = rbound
        model.geom_aabb[geom, :3] = 0.0
        model.geom_aabb[geom, 3:] = half_sizes
    end = axis_half_extent(shape, size)
    for top, bottom in ((scene.object_top_site, scene.object_bottom_site), (scene.target_top_site, scene.target_bottom_site)):
        model.site_pos[top] = (0.0, 0.0, end)
        model.site_pos[bottom] = (0.0, 0.0, -end)
    body = scene.object_body
    model.body_mass[body] = OBJECT_MASS
    model.body_inertia[body] = solid_inertia(shape, size)
    model.body_ipos[body] = 0.0
    model.body_iquat[body] = (1.0, 0.0, 0.0, 0.0)
    mujoco.mj_setConst(model, data)
