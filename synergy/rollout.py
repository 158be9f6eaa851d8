"""Step 1 of Algorithm 1: a rollout of a model with every muscle held at one excitation.

``N_s`` frames (one frame = one env control step of 0.01 s = ``frame_skip`` physics steps).
Every ``T`` frames the randomized joint velocities are drawn from ``U(-A_c, A_c)`` and written
into ``qvel``; the held joints are put back at their pose with zero velocity before every frame.
Every muscle's length is recorded after every frame into a preallocated ``(N_s, N_m)`` float32
buffer.

* *Excitation.* The paper's Algorithm 1 steps the "zero action"; every environment of the paper
  maps actions through the sigmoid, so the zero action is the excitation ``f(0) = 0.0759``. That
  is also what upstream steps. ``action=`` changes it (``action=-inf`` is not accepted; use a
  large negative number for ~0 excitation).
* *Held joints.* Upstream zeroes the root velocity and sets a small upward velocity every step
  so the body hovers off the floor; here every free joint (the body's root, or the manipulated
  object of MyoHand) plus the per-model ``held_joints`` is put back every frame at its reset pose
  raised by ``lift`` metres, with zero velocity. The body hangs in the air like on a stand, no
  part touches the floor and nothing drifts; the object of MyoHand is 1 m above the hand (upstream
  moves it 1 m away too). The limbs are unaffected: muscle lengths depend on joint angles only.
* *Recording.* ``actuator_length`` after ``mj_step`` is the one MuJoCo computed at the start of
  the frame's last physics step (2 ms before the frame ends), as upstream records it.
"""
from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from typing import Any

import mujoco
import numpy as np

from synergy.parameters import SEGMENT_LENGTH, resolve_parameters


@dataclasses.dataclass
class Simulation:
    """What the rollout drives: a compiled model, its data in the initial state, and the muscles.

    ``label`` names the model in errors and in the output file (an env id, or a test's name).
    """

    model: mujoco.MjModel
    data: mujoco.MjData
    frame_skip: int
    muscle_ids: np.ndarray
    label: str
    model_key: str = "custom"

    @property
    def muscle_names(self) -> tuple[str, ...]:
        return tuple(self.model.actuator(int(i)).name for i in self.muscle_ids)

    @classmethod
    def from_model(cls, model: mujoco.MjModel, *, label: str, control_dt: float = 0.01) -> "Simulation":
        """A simulation of a bare model in its ``qpos0`` state (used by tests and custom models)."""
        frame_skip = int(round(control_dt / model.opt.timestep))
        if frame_skip < 1:
            raise ValueError(f"{label}: timestep {model.opt.timestep} is longer than the control step {control_dt}")
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        muscle_ids = np.flatnonzero(model.actuator_dyntype == mujoco.mjtDyn.mjDYN_MUSCLE)
        return cls(model, data, frame_skip, muscle_ids, label)


def standard_env_id(env_id: str) -> str:
    """The registry id whose model a grouping of ``env_id`` is generated on (its standard task)."""
    from musclebench import registry

    return registry.get(env_id).standard_id


def simulation_from_env(env_id: str, seed: int) -> Simulation:
    """The env's model and data after ``reset(seed=seed)`` (the task's own initial pose)."""
    import gymnasium

    import musclebench  # noqa: F401  (registers the ids)
    from musclebench import registry

    entry = registry.get(env_id)  # raises UnknownEnvironmentError with the known ids
    env = gymnasium.make(entry.id).unwrapped
    env.reset(seed=seed)
    return Simulation(env.model, env.data, env.frame_skip, np.asarray(env.muscle_ids), entry.id, entry.model)


@dataclasses.dataclass(frozen=True)
class HoldPlan:
    """Which degrees of freedom are randomized and which are held, and the held pose."""

    held_joint_names: tuple[str, ...]
    held_qpos: np.ndarray  # qpos indices
    held_qpos_values: np.ndarray
    held_dofs: np.ndarray  # qvel indices
    randomized_dofs: np.ndarray  # qvel indices


def plan_holds(sim: Simulation, held_joints: Sequence[str] = (), lift: float = 2.0) -> HoldPlan:
    """Hold every free joint and the named joints at the current pose raised by ``lift`` (m).

    A free joint is raised along world z; a held slide joint by ``lift`` times the z component
    of its world axis (three orthogonal root slides together rise by ``lift``).
    """
    model, data = sim.model, sim.data
    mujoco.mj_forward(model, data)
    held = [j for j in range(model.njnt) if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE]
    for name in held_joints:
        joint_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if joint_id < 0:
            raise ValueError(f"{sim.label}: held joint {name!r} is not a joint of the model")
        if joint_id not in held:
            held.append(joint_id)
    held.sort()
    qpos_ids: list[int] = []
    qpos_values: list[float] = []
    dof_ids: list[int] = []
    width = {int(mujoco.mjtJoint.mjJNT_FREE): (7, 6), int(mujoco.mjtJoint.mjJNT_BALL): (4, 3),
             int(mujoco.mjtJoint.mjJNT_SLIDE): (1, 1), int(mujoco.mjtJoint.mjJNT_HINGE): (1, 1)}
    for j in held:
        jtype = int(model.jnt_type[j])
        nq, nv = width[jtype]
        qadr, vadr = model.jnt_qposadr[j], model.jnt_dofadr[j]
        values = data.qpos[qadr:qadr + nq].copy()
        if jtype == mujoco.mjtJoint.mjJNT_FREE:
            values[2] += lift
        elif jtype == mujoco.mjtJoint.mjJNT_SLIDE:
            values[0] += lift * data.xaxis[j][2]
        qpos_ids.extend(range(qadr, qadr + nq))
        qpos_values.extend(values.tolist())
        dof_ids.extend(range(vadr, vadr + nv))
    held_dofs = np.array(sorted(dof_ids), dtype=np.intp)
    randomized = np.setdiff1d(np.arange(model.nv), held_dofs).astype(np.intp)
    return HoldPlan(
        tuple(model.joint(j).name for j in held),
        np.array(qpos_ids, dtype=np.intp),
        np.array(qpos_values),
        held_dofs,
        randomized,
    )


def _as_slice(indices: np.ndarray) -> slice | np.ndarray:
    """A slice when the indices are contiguous (slice assignment is cheaper than fancy indexing)."""
    if indices.size and np.array_equal(indices, np.arange(indices[0], indices[0] + indices.size)):
        return slice(int(indices[0]), int(indices[0] + indices.size))
    return indices


def rollout_muscle_lengths(
    sim: Simulation,
    *,
    steps: int,
    amplitude: float,
    period: int,
    seed: int,
    plan: HoldPlan,
    excitation: float,
    progress: Callable[[int], Any] | None = None,
    progress_every: int = 1000,
) -> tuple[np.ndarray, dict[str, int]]:
    """Run the random-velocity rollout; return the ``(steps, n_muscles)`` float32 muscle lengths.

    The velocity draws happen in the same order whatever ``steps`` is, so a rollout of ``n``
    steps is the prefix of a longer one with the same seed (the convergence analysis uses this).
    ``progress(n)`` is called with the number of frames done since the last call.
    """
    model, data = sim.model, sim.data
    rng = np.random.Generator(np.random.PCG64(seed))
    lengths = np.empty((steps, sim.muscle_ids.size), dtype=np.float32)
    muscles = _as_slice(sim.muscle_ids)
    data.ctrl[muscles] = excitation
    actuator_length, qpos, qvel = data.actuator_length, data.qpos, data.qvel
    randomized = _as_slice(plan.randomized_dofs)
    held_qpos = _as_slice(plan.held_qpos)
    held_values = plan.held_qpos_values
    held_dofs = _as_slice(plan.held_dofs)
    has_held = plan.held_dofs.size > 0
    sample = np.empty(plan.randomized_dofs.size)
    step, frame_skip = mujoco.mj_step, sim.frame_skip
    bad_qacc = data.warning[mujoco.mjtWarning.mjWARN_BADQACC]
    auto_resets = 0
    warnings_seen = bad_qacc.number
    reported = 0
    for t in range(steps):
        if t % period == 0:
            # MuJoCo resets the data (ctrl included) on a diverged acceleration; count it and
            # put the excitation back. Checked once per period: the reset is rare.
            if bad_qacc.number != warnings_seen:
                auto_resets += bad_qacc.number - warnings_seen
                warnings_seen = bad_qacc.number
                data.ctrl[muscles] = excitation
            rng.random(out=sample)
            sample *= 2.0 * amplitude
            sample -= amplitude
            qvel[randomized] = sample
            if progress is not None and t - reported >= progress_every:
                progress(t - reported)
                reported = t
        if has_held:
            qpos[held_qpos] = held_values
            qvel[held_dofs] = 0.0
        step(model, data, frame_skip)
        lengths[t] = actuator_length[muscles]
    if progress is not None:
        progress(steps - reported)
    auto_resets += bad_qacc.number - warnings_seen
    if not np.isfinite(lengths).all():
        raise FloatingPointError(f"{sim.label}: the rollout produced non-finite muscle lengths")
    return lengths, {"simulation_resets": int(auto_resets)}


def rollout(
    env_id: str,
    *,
    steps: int | None = None,
    seed: int = 0,
    amplitude: float | None = None,
    period: int | None = None,
    action: float = 0.0,
    model_provider: Callable[[int], Simulation] | None = None,
    progress: Callable[[int], Any] | None = None,
) -> tuple[np.ndarray, Simulation, dict[str, Any]]:
    """Step 1 of Algorithm 1 alone: the muscle lengths, the simulation and the rollout facts."""
    from musclebench.envs.actions import normalize_action

    if model_provider is None:
        env_id = standard_env_id(env_id)
        sim = simulation_from_env(env_id, seed)
    else:
        sim = model_provider(seed)
    if sim.muscle_ids.size == 0:
        raise ValueError(f"{sim.label}: the model has no muscle actuators")
    resolved = resolve_parameters(sim.model_key, steps=steps, amplitude=amplitude, period=period, groups=0)
    if resolved.steps < SEGMENT_LENGTH:
        raise ValueError(
            f"{sim.label}: {resolved.steps} steps are fewer than one segment of {SEGMENT_LENGTH} frames; "
            f"use --steps {SEGMENT_LENGTH} or more"
        )
    if resolved.period < 1:
        raise ValueError(f"the control period T must be at least 1 frame, got {resolved.period}")
    if not (math.isfinite(resolved.amplitude) and resolved.amplitude >= 0):
        raise ValueError(f"the control amplitude A_c must be a finite non-negative number, got {resolved.amplitude}")
    if not math.isfinite(action):
        raise ValueError(f"action must be a finite number, got {action}")
    plan = plan_holds(sim, resolved.held_joints, resolved.lift)
    excitation = float(normalize_action(np.array([action]))[0])
    lengths, facts = rollout_muscle_lengths(
        sim, steps=resolved.steps, amplitude=resolved.amplitude, period=resolved.period, seed=seed,
        plan=plan, excitation=excitation, progress=progress,
    )
    info = {
        "steps": resolved.steps,
        "amplitude": resolved.amplitude,
        "period": resolved.period,
        "action": float(action),
        "excitation": round(excitation, 12),
        "frame_seconds": sim.frame_skip * float(sim.model.opt.timestep),
        "frame_skip": sim.frame_skip,
        "held_joints": list(plan.held_joint_names),
        "held_lift_m": resolved.lift,
        "randomized_dofs": int(plan.randomized_dofs.size),
        "total_dofs": int(sim.model.nv),
        **facts,
    }
    return lengths, sim, info
