"""The walk task: MyoLegs-Walk (flat, Hilly, Rough) and Legs-Walk (flat, Fast, Diagnal).

One implementation serves every walking body and variant; they differ by constructor
arguments (body, terrain, target velocity, weights), never by copies of code.
"""
from __future__ import annotations

import math

import mujoco
import numpy as np

from musclebench.envs.base import MuscleEnv
from musclebench.envs.observation import ObservationBlock
from musclebench.envs.rewards import RewardTerm, action_regularization_term, done_term
from musclebench.envs import walk_keyframes
from musclebench.envs.walk_bodies import (
    BODIES, STANDING_CLEARANCE, satisfy_joint_coupling_velocities, satisfy_joint_couplings, standing_qpos,
)
from musclebench.models import ground
from musclebench.models import terrain as terrain_module

__all__ = ["STARTS", "WalkEnv"]

STARTS = ("stride", "random", "stand")
"""The values of ``WalkEnv(start=...)``; the first is the default (upstream's)."""

# reset_noise_scale=None: each start's own noise (WalkEnv's docstring, "Reset").
_DEFAULT_NOISE = {
    ("myosuite_keyframe", "stride"): 0.0,
    ("myosuite_keyframe", "random"): walk_keyframes.RANDOM_NOISE_SD,
    ("myosuite_keyframe", "stand"): 0.01,
    ("gait_cycle", "stride"): 0.0,
    ("gait_cycle", "random"): 0.0,
    ("gait_cycle", "stand"): 0.01,
}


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
    | phase | 1 | gait phase in [0, 1): (steps / hip_period + phase0) mod 1 (phase0: see Reset) |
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

    Reset (``start``; the default is upstream's, ``docs/decisions.md``):

    | start | MyoLegs | Legs |
    |---|---|---|
    | ``"stride"`` (default) | MyoSuite's walk keyframe 2 (its ``reset_type="init"``): the right leg in mid-swing, root 1.0 m up moving 1.5 m/s forward, the keyframe's joint velocities | frame ``stride_frame`` of the shipped gait cycle (``walking_gait.npz``; default: the frame where right minus left hip flexion is largest, the pose of phase 0 of the hip reference), with the cycle's joint velocities |
    | ``"random"`` | MyoSuite's ``reset_type="random"``: key 2 or its mirror key 3 (probability 1/2), N(0, ``reset_noise_scale``) on every coordinate but the root height and rotation | a uniformly drawn frame of the gait cycle; the gait phase starts at that frame's offset from ``stride_frame`` (see below) |
    | ``"stand"`` | the standing pose, velocity zero (the first version's only start) | the same |

    ``reset_noise_scale`` (rad) defaults by start: ``"stand"`` U(±0.01) on the joint angles;
    ``"stride"`` none (MyoSuite's keyframe start is deterministic); ``"random"`` MyoLegs
    N(0, 0.02) (MyoSuite's), Legs none. A number replaces the default scale: the half-width of
    the uniform noise (``"stand"``, ``"stride"``, Legs ``"random"``) or the SD of MyoLegs'
    ``"random"`` noise. ``initial_forward_velocity`` (m/s) is added to the root's velocity
    along the heading, whatever the start.

    Every start sets the joints that a joint equality drives (the knee translations and
    rotations, the patella) from their driver, positions and velocities: MyoSuite's keyframes
    carry its standing keyframe's values there, which violate the equalities at the stride's
    knee angle. Root frame: MyoSuite's root quaternion is composed with +90 degrees (its
    1.57 rad) about z (``musclebench.envs.walk_keyframes``). Height: on flat ground the MyoLegs keyframe keeps its
    1.0 m root (its lowest point 2.4 cm up, as upstream); the gait-cycle start and the standing
    pose are moved vertically until their lowest point is 2 mm above the floor, and the
    gait-cycle start to the origin of the ground plane. On a terrain any start is moved
    vertically until its lowest point is 2 mm above the terrain under it (the feet stand on
    the ground where they are, not above the highest bump nearby). Rough terrain is redrawn at
    every reset from the reset seed; the hilly profile is fixed.

    The gait phase is ``(steps / hip_period + phase0) mod 1``; ``phase0`` is 0 except for the
    Legs ``"random"`` start, where it is the start frame's fraction of the gait cycle after
    ``stride_frame`` (so the hip reference meets the pose where phase 0 meets the stride frame).

    The torso orientation is the quaternion of the body named ``torso`` (MyoLegs). The
    MS-Human-700 Legs model has no joint between the pelvis and the sternum, so its torso is
    rigid: the ``sternum`` body stands for it and turns exactly with the pelvis
    (``docs/decisions.md``).
    """

    reward_terms = (
        RewardTerm("velocity", +1.0, 5.0, "COM velocity tracking, forward and lateral"),
        RewardTerm("cyclic_hip", -1.0, 10.0, "distance of the hip flexions to the cyclic reference"),
        RewardTerm("reference_rotation", +1.0, 10.0, "root orientation kept at its reset value"),
        RewardTerm("joint_angle", +1.0, 5.0, "hip adduction and rotation kept near zero"),
        action_regularization_term(1.0),
        done_term(100.0),
    )

    def __init__(
        self,
        body: str = "myolegs",
        terrain: str = "flat",
        *,
        target_forward_velocity: float = 1.2,
        target_lateral_velocity: float = 0.0,
        min_height: float = 0.8,
        min_height_above_feet: float = 0.61,
        max_rotation: float = 0.8,
        hip_period: int = 100,
        hip_amplitude: float = 0.8,
        velocity_kernel: str = "gaussian",
        start: str = "stride",
        stride_frame: int | None = None,
        reset_noise_scale: float | None = None,
        initial_forward_velocity: float = 0.0,
        hill_height: float = 0.63,
        rough_range: tuple[float, float] = (-0.02, 0.06),
        **options,
    ):
        """``options``: the reward weights ``<term>_weight`` (defaults: ``reward_terms``) and the
        render options of :class:`~musclebench.envs.base.MuscleEnv`."""
        if body not in BODIES:
            raise ValueError(f"unknown walking body {body!r}; choose one of {sorted(BODIES)}")
        if terrain not in terrain_module.TERRAINS:
            raise ValueError(f"unknown terrain {terrain!r}; choose one of {terrain_module.TERRAINS}")
        if velocity_kernel not in ("gaussian", "sqrt"):
            raise ValueError(f"velocity_kernel must be 'gaussian' or 'sqrt', got {velocity_kernel!r}")
        if hip_period < 1:
            raise ValueError(f"hip_period must be a positive number of steps, got {hip_period}")
        if start not in STARTS:
            raise ValueError(f"WalkEnv(body={body!r}): start={start!r} is not one of {', '.join(map(repr, STARTS))}")
        if reset_noise_scale is not None and not reset_noise_scale >= 0:
            raise ValueError(f"WalkEnv(body={body!r}): reset_noise_scale must be None or non-negative, got {reset_noise_scale!r}")
        self.body = BODIES[body]
        self.body_name = body
        self.terrain = terrain
        self.target_velocity = np.array([target_forward_velocity, target_lateral_velocity])
        self.min_height = min_height
        self.min_height_above_feet = min_height_above_feet
        self.max_rotation = max_rotation
        self.hip_period = hip_period
        self.hip_amplitude = hip_amplitude
        self.velocity_kernel = velocity_kernel
        self.start = start
        self.reset_noise_scale = reset_noise_scale
        self._noise_scale = _DEFAULT_NOISE[(self.body.stride, start)] if reset_noise_scale is None else float(reset_noise_scale)
        self.initial_forward_velocity = initial_forward_velocity
        self.hill_height = hill_height
        self.rough_range = rough_range

        # On flat ground the walk never writes to its model, so a sampler worker's envs may share
        # one (musclebench.models, "shared"); a terrain's heightfield is written at every reset.
        model = self.body.build(terrain, shared=terrain == "flat")
        self._bind(model)
        self._bind_stride(model, stride_frame)
        # A side view that follows the walker.
        self.default_camera_config = {
            "type": mujoco.mjtCamera.mjCAMERA_TRACKING,
            "trackbodyid": self._root_id,
            "distance": 3.5,
            "elevation": -15.0,
            "azimuth": float(np.degrees(np.arctan2(self._forward[1], self._forward[0]))) + 90.0,
        }
        super().__init__(model, **options)
        self._heights = (
            terrain_module.hilly_profile(hill_height) if terrain == "hilly" else np.zeros((terrain_module.HFIELD_ROWS, terrain_module.HFIELD_COLS))
        )

    @classmethod
    def resolve_options(cls, options: dict) -> dict:
        """``reset_noise_scale=None`` is recorded as the start's own noise (``_DEFAULT_NOISE``), so an
        in-place change of that table changes the configuration's hash. ``stride_frame=None``
        stays None: it names the rule (the gait-cycle frame of largest right-minus-left hip
        flexion), whose frame is fixed by the shipped gait file, verified by its digests."""
        resolved = dict(options)
        body = BODIES.get(resolved.get("body"))
        if resolved.get("reset_noise_scale") is None and body is not None:
            noise = _DEFAULT_NOISE.get((body.stride, resolved.get("start")))
            if noise is not None:
                resolved["reset_noise_scale"] = float(noise)
        return resolved

    def _bind(self, model: mujoco.MjModel) -> None:
        """Resolve names to ids once, so the step touches only arrays."""
        body = self.body
        self._root_id = model.body(body.root_body).id
        self._pelvis_id = model.body(body.pelvis_body).id
        self._torso_id = model.body(body.torso_body).id
        self._feet_ids = np.array([model.body(name).id for name in body.feet_bodies])
        # Python ints: the reward reads these few scalars one by one (cheaper than fancy indexing).
        self._hip_flexion_qpos = tuple(int(model.jnt_qposadr[model.joint(j).id]) for j in body.hip_flexion_joints)
        self._hip_regularized_qpos = tuple(int(model.jnt_qposadr[model.joint(j).id]) for j in body.hip_regularized_joints)
        forward = np.array([*body.forward, 0.0])
        self._forward = forward / np.linalg.norm(forward)
        self._lateral = np.cross([0.0, 0.0, 1.0], self._forward)
        self._heading_frame = np.stack([self._forward, self._lateral])  # (2, 3): world -> (f, l)
        self._standing_qpos = standing_qpos(model, body.root_height_qpos, STANDING_CLEARANCE)
        self._ground = ground.ground_geoms(model)
        self._root_quat0 = np.zeros(4)
        self._forward_in_root = np.zeros(3)
        self._com_velocity = np.zeros(2)
        self._com_height = 0.0
        # qvel per unit of forward speed on the root's translations, for the initial forward push.
        self._root_forward_push = self._root_translation_push(model)

    def _bind_stride(self, model: mujoco.MjModel, stride_frame: int | None) -> None:
        """Prepare the in-stride starts: MyoSuite's keyframes or the gait cycle's frames."""
        self._phase0 = 0.0
        if self.body.stride == "myosuite_keyframe":
            if stride_frame is not None:
                raise ValueError(f"WalkEnv(body={self.body_name!r}): stride_frame applies to a gait-cycle start (Legs), "
                                 "not to MyoSuite's keyframe")
            self._keyframes = {}
            for key in (walk_keyframes.DEFAULT_KEY, walk_keyframes.MIRROR_KEY):
                qpos, qvel = walk_keyframes.myolegs_keyframe(key, model)
                satisfy_joint_couplings(model, qpos)
                satisfy_joint_coupling_velocities(model, qpos, qvel)
                self._keyframes[key] = (qpos, qvel)
            return
        self._gait = None
        self.stride_frame = None
        if self.start == "stand" and stride_frame is None:
            return  # the standing start needs no motion file
        from musclebench.envs.gait import GaitReference

        reference = GaitReference.from_file()
        if reference.nq < model.nq:
            raise ValueError(f"the gait cycle has {reference.nq} coordinates per frame, the {self.body_name} model {model.nq}")
        left, right = self._hip_flexion_qpos
        # The gait cycle's qpos and qvel (central differences, as FullBody-Gait's reference) of the
        # model's coordinates: the first nq of the full body's, same names and order.
        self._gait = (reference.qpos[:, : model.nq].copy(), reference.qvel[:, : model.nq].copy())
        hip_difference = self._gait[0][:, right] - self._gait[0][:, left]
        default_frame = int(np.argmax(hip_difference))
        if stride_frame is None:
            stride_frame = default_frame
        elif not 0 <= stride_frame < reference.n_frames:
            raise ValueError(f"WalkEnv(body={self.body_name!r}): stride_frame must be a frame of the "
                             f"{reference.n_frames}-frame gait cycle, got {stride_frame!r}")
        self.stride_frame = int(stride_frame)
        self._stride_pose = self._gait_pose(model, self.stride_frame)

    def _gait_pose(self, model: mujoco.MjModel, frame: int) -> tuple[np.ndarray, np.ndarray]:
        """(qpos, qvel) of a gait-cycle frame: couplings satisfied, root moved to the origin of the
        ground plane, lowest point 2 mm above the floor."""
        qpos, qvel = self._gait[0][frame].copy(), self._gait[1][frame].copy()
        qpos[list(self.body.root_horizontal_qpos)] = 0.0
        satisfy_joint_couplings(model, qpos)
        satisfy_joint_coupling_velocities(model, qpos, qvel)
        qpos[self.body.root_height_qpos] += ground.height_to_touch_floor(model, qpos, self.body.root_height_qpos, STANDING_CLEARANCE)
        return qpos, qvel

    def _root_translation_push(self, model: mujoco.MjModel) -> np.ndarray:
        """qvel (nv,) that moves the root forward at 1 m/s (free joint or slide joints).

        Slide joints are weighted by their world axis at ``qpos0``, because a root built of
        slides (MS-Human-700: pelvis_tz, _ty, _tx) need not list them in x, y order.
        """
        push = np.zeros(model.nv)
        data = mujoco.MjData(model)
        mujoco.mj_kinematics(model, data)
        for j in range(model.njnt):
            if model.jnt_bodyid[j] != self._root_id:
                continue
            dof = model.jnt_dofadr[j]
            if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
                push[dof : dof + 2] = self._forward[:2]
                return push
            if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_SLIDE:
                push[dof] = data.xaxis[j] @ self._forward
        return push

    # ------------------------------------------------------------------ observation
    def _observation_blocks(self) -> list[ObservationBlock]:
        data = self.data
        start = self.body.qpos_observation_start
        # Row views into MjData, bound once: indexing them per step costs no copies.
        left_foot, right_foot = (data.xpos[i] for i in self._feet_ids)
        pelvis = data.xpos[self._pelvis_id]

        def com_velocity(out):
            out[:] = self._com_velocity

        def torso_orientation(out):
            out[:] = data.xquat[self._torso_id]

        def feet_heights(out):
            out[0] = left_foot[2]
            out[1] = right_foot[2]

        def com_height(out):
            out[0] = self._com_height

        def feet_relative(out):
            np.subtract(left_foot, pelvis, out=out[:3], casting="same_kind")
            np.subtract(right_foot, pelvis, out=out[3:], casting="same_kind")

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
        return (self.step_count / self.hip_period + self._phase0) % 1.0

    def _after_physics(self) -> None:
        mujoco.mj_subtreeVel(self.model, self.data)
        self._com_velocity[:] = self._heading_frame @ self.data.subtree_linvel[self._root_id]
        self._com_height = float(self.data.subtree_com[self._root_id, 2])

    # ------------------------------------------------------------------ reward, termination
    def _write_reward_terms(self, write) -> None:
        # Scalar math on a handful of numbers: numpy's per-call overhead would dominate here.
        data = self.data
        forward_error = self.target_velocity[0] - self._com_velocity[0]
        lateral_error = self.target_velocity[1] - self._com_velocity[1]
        if self.velocity_kernel == "gaussian":
            velocity = math.exp(-forward_error * forward_error) + math.exp(-lateral_error * lateral_error)
        else:
            velocity = math.exp(-math.sqrt(abs(forward_error))) + math.exp(-math.sqrt(abs(lateral_error)))
        qpos = data.qpos
        angle = 2.0 * math.pi * self._phase()
        hip_left, hip_right = (qpos[i] for i in self._hip_flexion_qpos)
        quat_error = data.xquat[self._root_id] - self._root_quat0
        a, b, c, d = self._hip_regularized_qpos
        write(
            velocity=velocity,
            cyclic_hip=math.hypot(
                self.hip_amplitude * math.cos(angle + math.pi) - hip_left,
                self.hip_amplitude * math.cos(angle) - hip_right,
            ),
            reference_rotation=math.exp(-5.0 * math.sqrt(quat_error @ quat_error)),
            joint_angle=math.exp(-1.25 * (abs(qpos[a]) + abs(qpos[b]) + abs(qpos[c]) + abs(qpos[d]))),  # -5 x mean of 4
        )

    def _heading_deviation(self) -> float:
        """|heading · lateral|: sine of the yaw away from the reset heading."""
        # lateral · (R f_root) = <R, lateral f_root^T>: one dot with the flat rotation matrix.
        return abs(float(self.data.xmat[self._root_id] @ self._heading_probe))

    def _fallen(self) -> bool:
        """The fall half of the termination: the COM below its height limit."""
        if self.terrain == "flat":
            return self._com_height < self.min_height
        feet_height = self.data.xpos[self._feet_ids, 2].mean()
        return bool(self._com_height - feet_height < self.min_height_above_feet)

    def _is_terminated(self) -> bool:
        return bool(self._fallen() or self._heading_deviation() > self.max_rotation)

    def _step_info(self) -> dict:
        return {
            "forward_velocity": float(self._com_velocity[0]),
            "lateral_velocity": float(self._com_velocity[1]),
            "com_height": self._com_height,
            "phase": self._phase(),
            # Task metrics (read by the harness's evaluation, never by the reward): the COM's
            # position along the forward heading (m; distance walked = last - reset value) and
            # whether the COM is below its fall limit (a termination by falling, not turning).
            "com_forward_position": float(self._forward @ self.data.subtree_com[self._root_id]),
            "fallen": bool(self._fallen()),
        }

    # ------------------------------------------------------------------ reset
    def _reset_state(self) -> None:
        model, data = self.model, self.data
        if self.terrain == "rough":
            self._heights = terrain_module.rough_profile(self.np_random, *self.rough_range)
        if self.terrain != "flat":
            terrain_module.write_heightfield(model, self._heights)
            self._upload_heightfield()
        qpos, qvel = self._start_state()
        if self.terrain != "flat":
            # Start above the highest terrain near the start; stand_on_ground lowers it below.
            qpos[self.body.root_height_qpos] += max(terrain_module.height_at(self._heights, 0.0, 0.0, radius=0.4), 0.0)
        data.qpos[:] = qpos
        if self.terrain != "flat":
            # The feet on the terrain under them (2 mm above its highest point below the body).
            ground.stand_on_ground(model, data, self.body.root_height_qpos, self._ground, STANDING_CLEARANCE)
        data.qvel[:] = qvel
        if self.initial_forward_velocity:
            data.qvel[:] += self.initial_forward_velocity * self._root_forward_push
        mujoco.mj_kinematics(model, data)
        self._root_quat0[:] = data.xquat[self._root_id]
        self._forward_in_root[:] = data.xmat[self._root_id].reshape(3, 3).T @ self._forward
        self._heading_probe = np.outer(self._lateral, self._forward_in_root).ravel()

    def _start_state(self) -> tuple[np.ndarray, np.ndarray]:
        """(qpos, qvel) of the start (``start``), noise drawn, couplings satisfied, on flat ground."""
        model, rng, scale = self.model, self.np_random, self._noise_scale
        self._phase0 = 0.0
        if self.start == "stand":
            qpos = self._standing_qpos.copy()
            joint_qpos = self._non_root_qpos(model)
            qpos[joint_qpos] += rng.uniform(-scale, scale, joint_qpos.size)
            satisfy_joint_couplings(model, qpos)
            return qpos, np.zeros(model.nv)
        if self.body.stride == "myosuite_keyframe":
            if self.start == "stride":
                qpos, qvel = (a.copy() for a in self._keyframes[walk_keyframes.DEFAULT_KEY])
                if scale:
                    joint_qpos = self._non_root_qpos(model)
                    qpos[joint_qpos] += rng.uniform(-scale, scale, joint_qpos.size)
            else:  # MyoSuite's "random": key 2 or its mirror, normal noise but on root height and rotation
                key = walk_keyframes.DEFAULT_KEY if rng.uniform() < 0.5 else walk_keyframes.MIRROR_KEY
                qpos, qvel = (a.copy() for a in self._keyframes[key])
                kept = qpos[2:7].copy()
                qpos += rng.normal(0.0, scale, model.nq)
                qpos[2:7] = kept
            satisfy_joint_couplings(model, qpos)
            satisfy_joint_coupling_velocities(model, qpos, qvel)
            return qpos, qvel
        # Gait cycle (Legs).
        frames = self._gait[0].shape[0]
        if self.start == "stride":
            frame = self.stride_frame
            qpos, qvel = (a.copy() for a in self._stride_pose)
        else:
            frame = int(rng.integers(frames))
            qpos, qvel = self._gait_pose(model, frame)
            self._phase0 = ((frame - self.stride_frame) % frames) / frames
        if scale:
            joint_qpos = self._non_root_qpos(model)
            qpos[joint_qpos] += rng.uniform(-scale, scale, joint_qpos.size)
            satisfy_joint_couplings(model, qpos)
            satisfy_joint_coupling_velocities(model, qpos, qvel)
            qpos[self.body.root_height_qpos] += ground.height_to_touch_floor(
                model, qpos, self.body.root_height_qpos, STANDING_CLEARANCE
            )
        return qpos, qvel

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

    def _constant_attributes(self) -> frozenset[str]:  # only a rough terrain is drawn at each reset
        return frozenset() if self.terrain == "rough" else frozenset({"_heights"})

    def _restore_model(self, saved) -> None:  # the terrain: a rough one's heights are drawn at reset
        if self.terrain != "flat":
            terrain_module.write_heightfield(self.model, self._heights)
            self._upload_heightfield()

    def _upload_heightfield(self) -> None:
        viewer = getattr(self._renderer, "viewer", None) if self._renderer is not None else None
        context = getattr(viewer, "con", None)
        if context is not None:
            mujoco.mjr_uploadHField(self.model, context, self.model.hfield(terrain_module.HFIELD_NAME).id)
