"""The walk task: MyoLegs-Walk (flat, Hilly, Rough) and Legs-Walk (flat, Fast, Diagnal).

One implementation serves every walking body and variant; they differ by constructor
arguments (body, terrain, target velocity, weights), never by copies of code.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Callable

import mujoco
import numpy as np

from musclebench.envs.base import MuscleEnv, ObservationBlock, RewardTerm
from musclebench.models import terrain as terrain_module


@dataclasses.dataclass(frozen=True)
class WalkBody:
    """What the walk task needs to know about a legged musculoskeletal model.

    ``forward`` is the world direction the body faces at reset (unit vector in the ground
    plane); the lateral direction is ``forward`` turned 90 degrees to the left.
    ``qpos_observation_start`` is the first joint coordinate observed (2 skips the root's
    horizontal position). ``root_height_qpos`` is the qpos index of the root's vertical
    position, used to stand the body on the ground at reset.
    """

    build: Callable[[str], mujoco.MjModel]
    root_body: str
    pelvis_body: str
    torso_body: str
    feet_bodies: tuple[str, str]  # (left, right)
    hip_flexion_joints: tuple[str, str]  # (left, right)
    hip_regularized_joints: tuple[str, ...]  # adduction and rotation, both legs
    forward: tuple[float, float]
    qpos_observation_start: int
    root_height_qpos: int


def _build_myolegs(terrain: str) -> mujoco.MjModel:
    from musclebench.models import myolegs

    return myolegs.build(terrain)


BODIES: dict[str, WalkBody] = {
    "myolegs": WalkBody(
        build=_build_myolegs,
        root_body="Full Body",
        pelvis_body="pelvis",
        torso_body="torso",
        feet_bodies=("talus_l", "talus_r"),
        hip_flexion_joints=("hip_flexion_l", "hip_flexion_r"),
        hip_regularized_joints=("hip_adduction_l", "hip_adduction_r", "hip_rotation_l", "hip_rotation_r"),
        forward=(0.0, -1.0),
        qpos_observation_start=2,
        root_height_qpos=2,
    ),
}


def standing_qpos(model: mujoco.MjModel, root_height_qpos: int, clearance: float = 0.002) -> np.ndarray:
    """``qpos0`` with the root lowered or raised until the lowest foot touches the floor plane."""
    data = mujoco.MjData(model)
    data.qpos[:] = model.qpos0
    data.qpos[root_height_qpos] -= 0.1  # start in the ground so the floor contacts exist
    floor_geoms = {
        g for g in range(model.ngeom)
        if model.geom_bodyid[g] == 0 and model.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE
    }
    for _ in range(3):
        mujoco.mj_forward(model, data)
        distances = [
            data.contact.dist[i] for i in range(data.ncon)
            if data.contact.geom1[i] in floor_geoms or data.contact.geom2[i] in floor_geoms
        ]
        if distances:
            data.qpos[root_height_qpos] -= min(distances) - clearance
            return data.qpos.copy()
        data.qpos[root_height_qpos] -= 0.1
    raise RuntimeError("could not find the floor contact of the model's feet")


class WalkEnv(MuscleEnv):
    """Walk forward at a target velocity with a rhythmic gait (paper, Appendix B).

    Observation (MyoLegs: 403 values; Legs: 488, as in Table A.1). The paper lists simulation
    time among the parts; the upstream MyoSuite layout that has the Table A.1 size carries the
    gait phase instead, and that is what is observed here.

    | block | size (MyoLegs) | content |
    |---|---|---|
    | qpos | nq - 2 (33) | joint positions without the root's horizontal position (Legs: all) |
    | qvel | nv (34) | joint velocities x 0.01 s |
    | com_velocity | 2 | centre-of-mass velocity (forward, lateral) in the body's heading frame (m/s) |
    | torso_orientation | 4 | torso quaternion (w, x, y, z) |
    | feet_heights | 2 | height of the left and right foot (talus) (m) |
    | com_height | 1 | centre-of-mass height (m) |
    | feet_relative_positions | 6 | left and right foot minus pelvis, world frame (m) |
    | phase | 1 | gait phase in [0, 1): (steps / hip_period) mod 1 |
    | muscle_length, muscle_velocity, muscle_force, muscle_activation | 4 x n_muscles | muscle state |

    Reward ``R = w_v R_v - w_c R_c + w_r R_r + w_j R_j - w_a R_a - w_d R_d``:

    | term | weight (default) | value |
    |---|---|---|
    | velocity | +5 | exp(-(v_f* - v_f)^2) + exp(-(v_l* - v_l)^2), COM velocity in the heading frame |
    | cyclic_hip | -10 | ‖[0.8 cos(2πφ + π), 0.8 cos(2πφ)] - [q_hip_flexion_l, q_hip_flexion_r]‖ |
    | reference_rotation | +10 | exp(-‖5 (q_root - q_root at reset)‖), root quaternion |
    | joint_angle | +5 | exp(-5 mean(\\|q\\|)) over hip adduction and rotation of both legs |
    | action_regularization | -1 (Legs: 0) | ‖activation‖ / n_muscles |
    | done | -100 | 1 on the step the episode terminates |

    The velocity term is a Gaussian of the error as upstream computes it (the paper's
    ``exp(-sqrt(.))`` is a typo; ``velocity_kernel="sqrt"`` gives ``exp(-sqrt(|.|))``). The
    phase offset π is on the left hip, as upstream. Table A.2's action regularization (weight 1)
    is kept for MyoLegs (upstream leaves it unweighted).

    Termination: COM height below ``min_height`` (flat ground) or COM height above the mean
    foot height below ``min_height_above_feet`` (terrains, where absolute height is
    meaningless); or the heading turned so far that |heading · lateral| > ``max_rotation``
    (0.8: about 53 degrees of yaw).

    Reset: the model's standing pose (``qpos0`` with the feet on the ground, raised by the
    terrain height under the start), joint angles perturbed by U(±``reset_noise_scale``) rad,
    velocities zero plus ``initial_forward_velocity`` on the root. Rough terrain is redrawn at
    every reset from the reset seed; the hilly profile is fixed.
    """

    reward_terms = (
        RewardTerm("velocity", +1.0, "COM velocity tracking, forward and lateral"),
        RewardTerm("cyclic_hip", -1.0, "distance of the hip flexions to the cyclic reference"),
        RewardTerm("reference_rotation", +1.0, "root orientation kept at its reset value"),
        RewardTerm("joint_angle", +1.0, "hip adduction and rotation kept near zero"),
        RewardTerm("action_regularization", -1.0, "norm of the muscle activations / n_muscles"),
        RewardTerm("done", -1.0, "1 when the episode terminates (fall or turn)"),
    )

    def __init__(
        self,
        body: str = "myolegs",
        terrain: str = "flat",
        *,
        target_forward_velocity: float = 1.2,
        target_lateral_velocity: float = 0.0,
        velocity_weight: float = 5.0,
        cyclic_hip_weight: float = 10.0,
        reference_rotation_weight: float = 10.0,
        joint_angle_weight: float = 5.0,
        action_regularization_weight: float = 1.0,
        done_weight: float = 100.0,
        min_height: float = 0.8,
        min_height_above_feet: float = 0.61,
        max_rotation: float = 0.8,
        hip_period: int = 100,
        hip_amplitude: float = 0.8,
        velocity_kernel: str = "gaussian",
        reset_noise_scale: float = 0.01,
        initial_forward_velocity: float = 0.0,
        hill_height: float = 0.63,
        rough_range: tuple[float, float] = (-0.02, 0.06),
        render_mode: str | None = None,
        width: int = 480,
        height: int = 480,
        camera_name: str | None = None,
    ):
        if body not in BODIES:
            raise ValueError(f"unknown walking body {body!r}; choose one of {sorted(BODIES)}")
        if terrain not in terrain_module.TERRAINS:
            raise ValueError(f"unknown terrain {terrain!r}; choose one of {terrain_module.TERRAINS}")
        if velocity_kernel not in ("gaussian", "sqrt"):
            raise ValueError(f"velocity_kernel must be 'gaussian' or 'sqrt', got {velocity_kernel!r}")
        if hip_period < 1:
            raise ValueError(f"hip_period must be a positive number of steps, got {hip_period}")
        self.body = BODIES[body]
        self.terrain = terrain
        self.target_velocity = np.array([target_forward_velocity, target_lateral_velocity])
        self.min_height = min_height
        self.min_height_above_feet = min_height_above_feet
        self.max_rotation = max_rotation
        self.hip_period = hip_period
        self.hip_amplitude = hip_amplitude
        self.velocity_kernel = velocity_kernel
        self.reset_noise_scale = reset_noise_scale
        self.initial_forward_velocity = initial_forward_velocity
        self.hill_height = hill_height
        self.rough_range = rough_range

        model = self.body.build(terrain)
        self._bind(model)
        super().__init__(
            model,
            reward_weights={
                "velocity": velocity_weight,
                "cyclic_hip": cyclic_hip_weight,
                "reference_rotation": reference_rotation_weight,
                "joint_angle": joint_angle_weight,
                "action_regularization": action_regularization_weight,
                "done": done_weight,
            },
            render_mode=render_mode,
            width=width,
            height=height,
            camera_name=camera_name,
        )
        self._heights = (
            terrain_module.hilly_profile(hill_height) if terrain == "hilly" else np.zeros((terrain_module.HFIELD_ROWS, terrain_module.HFIELD_COLS))
        )

    def _bind(self, model: mujoco.MjModel) -> None:
        """Resolve names to ids once, so the step touches only arrays."""
        body = self.body
        self._root_id = model.body(body.root_body).id
        self._pelvis_id = model.body(body.pelvis_body).id
        self._torso_id = model.body(body.torso_body).id
        self._feet_ids = np.array([model.body(name).id for name in body.feet_bodies])
        self._hip_flexion_qpos = np.array([model.jnt_qposadr[model.joint(j).id] for j in body.hip_flexion_joints])
        self._hip_regularized_qpos = np.array([model.jnt_qposadr[model.joint(j).id] for j in body.hip_regularized_joints])
        forward = np.array([*body.forward, 0.0])
        self._forward = forward / np.linalg.norm(forward)
        self._lateral = np.cross([0.0, 0.0, 1.0], self._forward)
        self._heading_frame = np.stack([self._forward, self._lateral])  # (2, 3): world -> (f, l)
        self._standing_qpos = standing_qpos(model, body.root_height_qpos)
        self._root_quat0 = np.zeros(4)
        self._forward_in_root = np.zeros(3)
        self._com_velocity = np.zeros(2)
        self._com_height = 0.0
        # The root's translational degrees of freedom, for the initial forward push.
        self._root_linear_dofs = self._root_translation_dofs(model)

    def _root_translation_dofs(self, model: mujoco.MjModel) -> np.ndarray:
        """qvel indices of the root's x and y translation (free joint or slide joints)."""
        joints = [j for j in range(model.njnt) if model.jnt_bodyid[j] == self._root_id]
        dofs = []
        for j in joints:
            if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
                return np.array([model.jnt_dofadr[j], model.jnt_dofadr[j] + 1])
            if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_SLIDE and len(dofs) < 2:
                dofs.append(model.jnt_dofadr[j])
        return np.array(dofs, dtype=int)

    # ------------------------------------------------------------------ observation
    def _observation_blocks(self) -> list[ObservationBlock]:
        data = self.data
        start = self.body.qpos_observation_start

        def com_velocity(out):
            out[:] = self._com_velocity

        def torso_orientation(out):
            out[:] = data.xquat[self._torso_id]

        def feet_heights(out):
            out[:] = data.xpos[self._feet_ids, 2]

        def com_height(out):
            out[0] = self._com_height

        def feet_relative(out):
            out.reshape(2, 3)[:] = data.xpos[self._feet_ids] - data.xpos[self._pelvis_id]

        def phase(out):
            out[0] = self._phase()

        return [
            self.qpos_block(start=start),
            self.qvel_block(scale=self.dt),
            ObservationBlock("com_velocity", 2, com_velocity, "COM velocity (forward, lateral) in the heading frame (m/s)"),
            ObservationBlock("torso_orientation", 4, torso_orientation, "torso quaternion (w, x, y, z)"),
            ObservationBlock("feet_heights", 2, feet_heights, "left and right foot height (m)"),
            ObservationBlock("com_height", 1, com_height, "centre-of-mass height (m)"),
            ObservationBlock("feet_relative_positions", 6, feet_relative, "left, right foot minus pelvis position (m)"),
            ObservationBlock("phase", 1, phase, "gait phase (steps / hip_period) mod 1"),
            *self.muscle_blocks(),
        ]

    def _phase(self) -> float:
        return (self.step_count / self.hip_period) % 1.0

    def _after_physics(self) -> None:
        mujoco.mj_subtreeVel(self.model, self.data)
        self._com_velocity[:] = self._heading_frame @ self.data.subtree_linvel[self._root_id]
        self._com_height = float(self.data.subtree_com[self._root_id, 2])

    # ------------------------------------------------------------------ reward, termination
    def _compute_reward_terms(self, values: np.ndarray) -> None:
        data = self.data
        error = self.target_velocity - self._com_velocity
        if self.velocity_kernel == "gaussian":
            values[0] = np.exp(-(error**2)).sum()
        else:
            values[0] = np.exp(-np.sqrt(np.abs(error))).sum()
        angle = 2.0 * np.pi * self._phase()
        hip_reference = self.hip_amplitude * np.array([np.cos(angle + np.pi), np.cos(angle)])
        values[1] = np.linalg.norm(hip_reference - data.qpos[self._hip_flexion_qpos])
        values[2] = np.exp(-np.linalg.norm(5.0 * (data.xquat[self._root_id] - self._root_quat0)))
        values[3] = np.exp(-5.0 * np.abs(data.qpos[self._hip_regularized_qpos]).mean())
        values[4] = np.linalg.norm(data.act) / self.n_muscles
        values[5] = float(self._terminated)

    def _heading_deviation(self) -> float:
        """|heading · lateral|: sine of the yaw away from the reset heading."""
        heading = self.data.xmat[self._root_id].reshape(3, 3) @ self._forward_in_root
        return float(abs(heading @ self._lateral))

    def _is_terminated(self) -> bool:
        if self.terrain == "flat":
            fallen = self._com_height < self.min_height
        else:
            feet_height = self.data.xpos[self._feet_ids, 2].mean()
            fallen = self._com_height - feet_height < self.min_height_above_feet
        return bool(fallen or self._heading_deviation() > self.max_rotation)

    def _step_info(self) -> dict:
        return {
            "forward_velocity": float(self._com_velocity[0]),
            "lateral_velocity": float(self._com_velocity[1]),
            "com_height": self._com_height,
            "phase": self._phase(),
        }

    # ------------------------------------------------------------------ reset
    def _reset_state(self) -> None:
        model, data = self.model, self.data
        if self.terrain == "rough":
            self._heights = terrain_module.rough_profile(self.np_random, *self.rough_range)
        if self.terrain != "flat":
            terrain_module.write_heightfield(model, self._heights)
            self._upload_heightfield()
        qpos = self._standing_qpos.copy()
        if self.terrain != "flat":
            qpos[self.body.root_height_qpos] += max(terrain_module.height_at(self._heights, 0.0, 0.0, radius=0.4), 0.0)
        joint_qpos = self._non_root_qpos(model)
        qpos[joint_qpos] += self.np_random.uniform(-self.reset_noise_scale, self.reset_noise_scale, joint_qpos.size)
        data.qpos[:] = qpos
        data.qvel[:] = 0.0
        if self.initial_forward_velocity and self._root_linear_dofs.size == 2:
            data.qvel[self._root_linear_dofs] = self.initial_forward_velocity * self._forward[:2]
        mujoco.mj_kinematics(model, data)
        self._root_quat0[:] = data.xquat[self._root_id]
        self._forward_in_root[:] = data.xmat[self._root_id].reshape(3, 3).T @ self._forward

    def _non_root_qpos(self, model: mujoco.MjModel) -> np.ndarray:
        """qpos indices of the hinge joints that are free to perturb.

        Skipped: the root's joints, and joints driven by a joint equality (MyoLegs' knee
        translations and rotations follow the knee angle), which a perturbation would violate.
        """
        if not hasattr(self, "_joint_qpos_cache"):
            driven = {
                int(model.eq_obj1id[e]) for e in range(model.neq)
                if model.eq_type[e] == mujoco.mjtEq.mjEQ_JOINT
            }
            self._joint_qpos_cache = np.array([
                model.jnt_qposadr[j] for j in range(model.njnt)
                if model.jnt_bodyid[j] != self._root_id
                and model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE
                and j not in driven
            ], dtype=int)
        return self._joint_qpos_cache

    def _upload_heightfield(self) -> None:
        viewer = getattr(self._renderer, "viewer", None) if self._renderer is not None else None
        context = getattr(viewer, "con", None)
        if context is not None:
            mujoco.mjr_uploadHField(self.model, context, self.model.hfield(terrain_module.HFIELD_NAME).id)
