"""FullBody-Gait: the 700-muscle MS-Human-700 imitates a motion-capture walking cycle.

:class:`GaitReference` is the reference trajectory (the cycle repeated, moving forward);
:class:`GaitEnv` is the task.
"""
from __future__ import annotations

import math
import os
from pathlib import Path

import mujoco
import numpy as np

from musclebench import assets
from musclebench.envs.base import MuscleEnv
from musclebench.envs.observation import ObservationBlock
from musclebench.envs.rewards import RewardTerm, done_term
from musclebench.models import ground, ms_human

GAIT_FILE = "walking_gait.npz"
_REQUIRED_ARRAYS = ("qpos_traj", "framerate", "velocity", "period")

# MS-Human-700's root: qpos[0] = pelvis_tz (world -y, lateral), qpos[1] = pelvis_ty (up),
# qpos[2] = pelvis_tx (world +x, forward). The cycle moves the body along the two horizontal ones.
CYCLE_DOFS = (0, 2)


class GaitReference:
    """One gait cycle of joint positions, repeated: the reference for any time ``t >= 0``.

    The cycle has ``n_frames`` frames at ``framerate``; its period is ``n_frames / framerate``
    (1.17 s for ``walking_gait.npz``: 117 frames at 100 Hz). Time ``t`` maps to frame
    ``k = rint(t * framerate)``, cycle ``k // n_frames`` and frame ``k % n_frames`` of the cycle;
    every completed cycle adds ``cycle_offset`` (the cycle's displacement of the root along
    ``cycle_dofs``), so the reference walks on instead of jumping back. The displacement is
    that from the first to the last frame plus one more frame at the last frame's speed, so
    that frame ``n_frames`` continues frame ``n_frames - 1`` at the same pace (the file's last
    frame is the one before the cycle closes).

    Reference velocities are central differences over the repeated trajectory (wrapping with
    the offset), so the velocity at a cycle boundary is the walking speed, not a jump back.
    ``velocity`` is the file's mean forward walking speed (m/s), the task's velocity target.
    """

    def __init__(
        self,
        qpos: np.ndarray,
        framerate: float,
        velocity: float,
        *,
        period: float | None = None,
        cycle_dofs: tuple[int, ...] = CYCLE_DOFS,
    ):
        qpos = np.asarray(qpos, dtype=float)
        if qpos.ndim != 2 or qpos.shape[0] < 3:
            raise ValueError(f"the reference qpos must be (n_frames >= 3, nq), got shape {qpos.shape}")
        if not np.isfinite(qpos).all():
            raise ValueError("the reference qpos contains NaN or inf")
        if not (framerate > 0 and math.isfinite(framerate)):
            raise ValueError(f"the framerate must be positive, got {framerate}")
        n_frames, nq = qpos.shape
        if period is not None and abs(period * framerate - n_frames) > 1e-6:
            raise ValueError(
                f"the cycle's period {period} s at {framerate} Hz does not match its {n_frames} frames"
            )
        if any(not 0 <= dof < nq for dof in cycle_dofs):
            raise ValueError(f"cycle_dofs {cycle_dofs} out of range for {nq} coordinates")
        self.qpos = qpos
        self.n_frames = n_frames
        self.framerate = float(framerate)
        self.period = n_frames / self.framerate
        self.velocity = float(velocity)
        self.cycle_dofs = tuple(cycle_dofs)
        self.cycle_offset = np.zeros(nq)
        dofs = list(cycle_dofs)
        self.cycle_offset[dofs] = qpos[-1, dofs] - qpos[0, dofs] + (qpos[-1, dofs] - qpos[-2, dofs])
        extended = np.vstack([qpos[-1] - self.cycle_offset, qpos, qpos[0] + self.cycle_offset])
        self.qvel = (extended[2:] - extended[:-2]) * (0.5 * self.framerate)

    @classmethod
    def from_file(cls, path: str | os.PathLike[str] | None = None, **kwargs) -> GaitReference:
        """Read a gait file (default: ``walking_gait.npz`` of the ``motion`` asset).

        Only the named numeric arrays are read (``allow_pickle=False``); the file's object array
        of descriptions is never loaded.
        """
        path = Path(path) if path is not None else assets.asset_file("motion", GAIT_FILE)
        with assets.parse_errors_named("motion", path), np.load(path, allow_pickle=False) as archive:
            missing = [key for key in _REQUIRED_ARRAYS if key not in archive.files]
            if missing:
                raise ValueError(f"gait file {path} lacks the arrays {missing} (it has {archive.files})")
            arrays = {key: archive[key] for key in _REQUIRED_ARRAYS}
        return cls(
            arrays["qpos_traj"],
            float(arrays["framerate"]),
            float(arrays["velocity"]),
            period=float(arrays["period"]),
            **kwargs,
        )

    @property
    def nq(self) -> int:
        return self.qpos.shape[1]

    def frame(self, time: float) -> tuple[int, int]:
        """``(cycle, frame)`` of the reference at ``time`` (s)."""
        if not time >= 0.0:
            raise ValueError(f"reference time must be non-negative and finite, got {time}")
        return divmod(int(round(time * self.framerate)), self.n_frames)

    def qpos_at(self, time: float, out: np.ndarray | None = None) -> np.ndarray:
        """Reference joint positions at ``time``, written into ``out`` when given."""
        cycle, frame = self.frame(time)
        out = np.empty(self.nq) if out is None else out
        np.multiply(self.cycle_offset, cycle, out=out)
        out += self.qpos[frame]
        return out

    def qvel_at(self, time: float, out: np.ndarray | None = None) -> np.ndarray:
        """Reference joint velocities at ``time`` (the same for every cycle)."""
        _, frame = self.frame(time)
        out = np.empty(self.nq) if out is None else out
        out[:] = self.qvel[frame]
        return out


class GaitEnv(MuscleEnv):
    """FullBody-Gait: the full MS-Human-700 body (700 muscles, 85 joints) follows a walking cycle.

    Observation (2971 values, Table A.1 = 1 + 85 + 85 + 4 x 700; ``include_reference=True``
    appends the reference joint positions the paper also lists, 3056 values):

    | block | size | content |
    |---|---|---|
    | time | 1 | simulation time (s); it starts at the cycle phase the episode starts from |
    | qpos | 85 | joint positions (root: pelvis_tz lateral, _ty up, _tx forward, 3 rotations) |
    | qvel | 85 | joint velocities |
    | muscle_length, muscle_velocity, muscle_force, muscle_activation | 4 x 700 | muscle state (force x 1e-3) |
    | reference_qpos (option) | 85 | reference joint positions at the current time |

    Reward ``R = w_v R_v + w_q R_q + w_h 1[alive] - w_d 1[done]`` (paper, Appendix B, and
    Table A.2 read as: Pos. = w_q, Vel. = w_v, Concerned = w_h, Done = w_d):

    | term | weight (default) | value |
    |---|---|---|
    | velocity | +0.005 | exp(-(v_x - v_x^t)^2) + exp(-(v_y - v_y^t)^2), centre-of-mass velocity, world x (forward) and y |
    | position | -1 | ‖q - q^r‖_2 over all 85 joint positions (the paper's R_q = -‖q - q^r‖) |
    | alive | +1 | 1 while the episode goes on |
    | done | -10 | 1 on the step the body falls |

    The velocity target is (``velocity`` of the gait file, 1.04 m/s; 0). The reference is
    :class:`GaitReference` at the simulation time, so the root's horizontal coordinates in
    ``q^r`` advance by one stride per cycle and the body is asked to keep up with them.

    Termination: pelvis below ``min_pelvis_height`` (0.6 m), sternum below
    ``min_sternum_height`` (1.0 m), or the pelvis turned so that the lateral component of its
    forward axis exceeds ``max_rotation`` (0.8: about 53 degrees of yaw away from +x).

    Reset: a random frame of the cycle (uniform over its 117 frames); the reference pose and
    velocity of that frame, the simulation clock set to the frame's time; joint positions
    perturbed by U(±``reset_noise_scale``) (default 0, as DynSyn's configuration). The motion
    capture pose puts the feet up to 2.5 cm into the floor, so the start pose is raised until
    the lowest contact is ``ground_clearance`` above it (the reference itself is unchanged).
    """

    reward_terms = (
        RewardTerm("velocity", +1.0, 0.005, "COM velocity tracking, forward (to the gait's speed) and lateral"),
        RewardTerm("position", -1.0, 1.0, "distance of the joint positions to the reference"),
        RewardTerm("alive", +1.0, 1.0, "1 while the body has not fallen"),
        done_term(10.0),
    )

    def __init__(
        self,
        *,
        target_forward_velocity: float | None = None,
        target_lateral_velocity: float = 0.0,
        min_pelvis_height: float = 0.6,
        min_sternum_height: float = 1.0,
        max_rotation: float = 0.8,
        include_reference: bool = False,
        reset_noise_scale: float = 0.0,
        ground_clearance: float = 0.002,
        motion_file: str | os.PathLike[str] | None = None,
        **options,
    ):
        """``options``: the reward weights ``<term>_weight`` (defaults: ``reward_terms``) and the
        render options of :class:`~musclebench.envs.base.MuscleEnv`."""
        if reset_noise_scale < 0:
            raise ValueError(f"reset_noise_scale must be non-negative, got {reset_noise_scale}")
        model = ms_human.build_fullbody(shared=True)  # never written to: a worker's envs may share it (musclebench.models)
        self.reference = GaitReference.from_file(motion_file)
        if self.reference.nq != model.nq:
            raise ValueError(
                f"the gait file has {self.reference.nq} joint coordinates per frame, the model {model.nq}"
            )
        forward = self.reference.velocity if target_forward_velocity is None else target_forward_velocity
        self.target_velocity = np.array([forward, target_lateral_velocity], dtype=float)
        self.min_pelvis_height = min_pelvis_height
        self.min_sternum_height = min_sternum_height
        self.max_rotation = max_rotation
        self.include_reference = include_reference
        self.reset_noise_scale = reset_noise_scale
        self.ground_clearance = ground_clearance
        self._bind(model)
        super().__init__(model, **options)

    def _bind(self, model: mujoco.MjModel) -> None:
        self._pelvis_id = model.body("pelvis").id
        self._sternum_id = model.body("sternum").id
        self._root_height_qpos = model.jnt_qposadr[model.joint("pelvis_ty").id]
        self._floor_geoms = ground.floor_geoms(model)
        self._reference_qpos = np.zeros(model.nq)
        self._position_error = np.zeros(model.nq)
        self._com_velocity = np.zeros(2)

    # ------------------------------------------------------------------ observation
    def _observation_blocks(self) -> list[ObservationBlock]:
        blocks = [self.time_block(), self.qpos_block(), self.qvel_block(), *self.muscle_blocks()]
        if self.include_reference:
            reference = self._reference_qpos

            def write(out: np.ndarray) -> None:
                out[:] = reference

            blocks.append(ObservationBlock("reference_qpos", reference.size, write, "reference joint positions now"))
        return blocks

    def _after_physics(self) -> None:
        data = self.data
        self.reference.qpos_at(data.time, out=self._reference_qpos)
        mujoco.mj_subtreeVel(self.model, data)
        linvel = data.subtree_linvel[self._pelvis_id]
        self._com_velocity[0] = linvel[0]
        self._com_velocity[1] = linvel[1]

    # ------------------------------------------------------------------ reward, termination
    def _write_reward_terms(self, write) -> None:
        forward_error = self._com_velocity[0] - self.target_velocity[0]
        lateral_error = self._com_velocity[1] - self.target_velocity[1]
        error = np.subtract(self.data.qpos, self._reference_qpos, out=self._position_error)
        write(
            velocity=math.exp(-forward_error * forward_error) + math.exp(-lateral_error * lateral_error),
            position=math.sqrt(error @ error),
            alive=0.0 if self._terminated else 1.0,
        )

    def _heading_deviation(self) -> float:
        """Lateral (world y) component of the pelvis's forward axis: sine of its yaw from +x."""
        return abs(float(self.data.xmat[self._pelvis_id, 3]))  # row-major: element (y, x)

    def _is_terminated(self) -> bool:
        xpos = self.data.xpos
        return bool(
            xpos[self._pelvis_id, 2] < self.min_pelvis_height
            or xpos[self._sternum_id, 2] < self.min_sternum_height
            or self._heading_deviation() > self.max_rotation
        )

    def _step_info(self) -> dict:
        cycle, frame = self.reference.frame(self.data.time)
        return {
            "forward_velocity": float(self._com_velocity[0]),
            "lateral_velocity": float(self._com_velocity[1]),
            "pelvis_height": float(self.data.xpos[self._pelvis_id, 2]),
            "reference_cycle": cycle,
            "reference_frame": frame,
        }

    # ------------------------------------------------------------------ reset
    def _reset_state(self) -> None:
        model, data = self.model, self.data
        reference = self.reference
        start_frame = int(self.np_random.integers(reference.n_frames))
        data.time = start_frame / reference.framerate
        reference.qpos_at(data.time, out=data.qpos)
        reference.qvel_at(data.time, out=data.qvel)
        if self.reset_noise_scale:
            data.qpos[:] += self.np_random.uniform(-self.reset_noise_scale, self.reset_noise_scale, model.nq)
        data.qpos[self._root_height_qpos] += self._lift_to_ground()

    def _lift_to_ground(self) -> float:
        """How far to raise the root so the lowest floor contact is ``ground_clearance`` above it."""
        deepest = ground.deepest_floor_contact(self.model, self.data, self._floor_geoms)
        if deepest is None or deepest >= self.ground_clearance:
            return 0.0
        return self.ground_clearance - deepest
