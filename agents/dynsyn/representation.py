"""Algorithm 1 of the paper: the dynamical synergistic representation (muscle grouping).

``generate(env_id, seed=s)`` is a pure function of the model and the seed:

1. **Rollout.** ``N_s`` frames (one frame = one env control step of 0.01 s = ``frame_skip``
   physics steps) with every muscle held at the excitation of the zero policy action. Every
   ``T`` frames the randomized joint velocities are drawn from ``U(-A_c, A_c)`` and written into
   ``qvel``; the held joints (see below) are put back at their pose with zero velocity before
   every frame. Every muscle's length is recorded after every frame into a preallocated
   ``(N_s, N_m)`` float32 buffer.
2. **Similarity** (Equation 3). Each muscle's length is min-max normalized over the whole
   rollout, the rollout is cut into ``N = N_s // L`` segments of ``L`` frames, and
   ``R_ij`` is the mean over segments of the (non-centred) cosine similarity of the two
   muscles' normalized lengths. Distance ``D = max(1 - R, 0)`` with a zero diagonal.
   ``similarity="pearson"`` (not the paper's) centres each segment first; see
   :func:`similarity_matrix` and docs/dynsyn_representation.md for what it changes.
3. **Clustering.** FasterPAM k-medoids (``kmedoids`` package) on the precomputed ``D`` with
   ``restarts`` random initializations (seeds ``seed, seed + 1, ...``); the run with the lowest
   loss is kept (ties: the first).

Choices and where they come from (upstream's: docs/decisions.md, "DynSyn representation"):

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
* *Normalization.* Min-max per muscle over all frames, as upstream; a constant muscle (zero
  span) normalizes to 0 and then has similarity 0 with every muscle. A segment in which a
  normalized length is all zero contributes similarity 0 (upstream's ``+eps`` in the denominator
  gives the same).
* *Segments.* ``L = 100`` frames, as upstream (5 000 segments of 100 frames at ``N_s = 5e5``);
  trailing frames that do not fill a segment are not used (``params["frames_used"]``).
* *Restart selection.* Upstream keeps the loss value that occurs most often among its 20 runs;
  here the lowest loss, which is the objective k-medoids minimizes. At ``N_s = 5e5`` the two
  rules picked the same grouping for 7 of 10 seeds on Legs and 4 of 10 on MyoLegs
  (docs/dynsyn_representation.md).

The computation of ``R``: the cosine of two segments is the dot product of the segments scaled
to unit norm, so ``sum_k cos_k = X^T X`` where ``X`` is the whole normalized rollout with each
muscle's column scaled to unit norm within each segment. One matrix product per chunk of
segments, accumulated in float64.
"""
from __future__ import annotations

import dataclasses
import importlib.metadata
import importlib.resources
import json
import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

FORMAT_VERSION = 1
SEGMENT_LENGTH = 100
RESTARTS = 20
MAX_ITER = 10_000
CONTROL_PERIOD = 10
STEPS = 500_000


@dataclasses.dataclass(frozen=True)
class ModelDefaults:
    """Algorithm 1's parameters for one musculoskeletal model (Table A.3, DynSyn rows).

    ``held_joints`` are joints held in place in addition to every free joint (for models whose
    root is made of scalar joints); ``lift`` is how far (m) the held joints' pose is raised.
    """

    amplitude: float  # A_c
    groups: int  # N_g
    held_joints: tuple[str, ...] = ()
    lift: float = 2.0
    steps: int = STEPS  # N_s
    period: int = CONTROL_PERIOD  # T
    notes: str = ""


# Keyed by the registry's model key. A_c and N_g from Table A.3 (upstream's yaml has
# N_g = 40 for Arm and 200 for FullBody; the paper's 25 and 100 are kept).
_PELVIS = ("pelvis_tx", "pelvis_ty", "pelvis_tz", "pelvis_tilt", "pelvis_list", "pelvis_rotation")

MODEL_DEFAULTS: dict[str, ModelDefaults] = {
    "fullbody": ModelDefaults(amplitude=5.0, groups=100, held_joints=_PELVIS, notes="pelvis's six scalar root joints held 2 m up"),
    "legs": ModelDefaults(amplitude=10.0, groups=40, held_joints=_PELVIS, notes="pelvis's six scalar root joints held 2 m up"),
    "myolegs": ModelDefaults(amplitude=10.0, groups=40, notes="free root joint held 2 m up"),
    "arm": ModelDefaults(
        amplitude=5.0, groups=25, lift=1.0, held_joints=("objTx", "objTy", "objTz", "objRx", "objRy", "objRz"),
        notes="the bottle's six scalar joints held 1 m above its reset pose",
    ),
    "myohand": ModelDefaults(
        amplitude=100.0, groups=25, lift=1.0,
        held_joints=("OBJTx", "OBJTy", "OBJTz", "OBJRx", "OBJRy", "OBJRz"),
        notes="the die's six scalar joints held 1 m above its reset pose",
    ),
    "ostrich": ModelDefaults(
        amplitude=10.0, groups=40, held_joints=("root_x", "root_y", "root_z", "root_rot_x", "root_rot_y", "root_rot_z"),
        notes="the six scalar root joints held 2 m up",
    ),
}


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


# ---------------------------------------------------------------------------- rollout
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


# ---------------------------------------------------------------------------- similarity
SIMILARITIES = {
    "cosine": "mean over segments of the non-centred cosine similarity (Equation 3)",
    "pearson": "mean over segments of the Pearson correlation (cosine of the segment-centred lengths)",
}


def check_similarity(kind: str) -> None:
    """Raise ``ValueError`` naming the choices unless ``kind`` is a key of :data:`SIMILARITIES`."""
    if kind not in SIMILARITIES:
        raise ValueError(f"unknown similarity {kind!r}; choose one of: {', '.join(SIMILARITIES)}")


def similarity_matrix(
    lengths: np.ndarray, segment_length: int = SEGMENT_LENGTH, chunk_segments: int = 64, *, kind: str = "cosine",
) -> np.ndarray:
    """Equation 3: mean over segments of the cosine similarity of min-max normalized lengths.

    ``lengths`` is ``(frames, n_muscles)``; only the first ``(frames // segment_length) *
    segment_length`` frames are used. Returns the float64 ``(n_muscles, n_muscles)`` matrix.

    ``kind="pearson"`` centres each muscle's normalized length within each segment before the
    cosine (the segment's Pearson correlation). The non-centred cosine of Equation 3 rates two
    muscles alike whenever both sit near the same end of their range, even if they never move
    together; the centred one compares only how the lengths change. A muscle that does not move
    within a segment contributes 0 there, as a constant muscle does in the cosine.
    """
    check_similarity(kind)
    lengths = np.asarray(lengths)
    if lengths.ndim != 2:
        raise ValueError(f"muscle lengths must be a (frames, muscles) array, got shape {lengths.shape}")
    if segment_length < 1:
        raise ValueError(f"segment_length must be at least 1, got {segment_length}")
    n_segments = lengths.shape[0] // segment_length
    if n_segments < 1:
        raise ValueError(
            f"{lengths.shape[0]} frames are fewer than one segment of {segment_length} frames; "
            f"use at least {segment_length} steps"
        )
    used = lengths[: n_segments * segment_length]
    low = used.min(axis=0).astype(np.float32)
    span = (used.max(axis=0) - low).astype(np.float32)
    constant = span == 0
    span[constant] = 1.0  # normalizes to all zeros: similarity 0 with everything
    n_muscles = used.shape[1]
    still_norm = 1e-6 * math.sqrt(segment_length) if kind == "pearson" else 0.0
    total = np.zeros((n_muscles, n_muscles))
    chunk = np.empty((chunk_segments * segment_length, n_muscles), dtype=np.float32)
    for start in range(0, n_segments, chunk_segments):
        count = min(chunk_segments, n_segments - start)
        block = chunk[: count * segment_length]
        np.subtract(used[start * segment_length:(start + count) * segment_length], low, out=block)
        block /= span
        segments = block.reshape(count, segment_length, n_muscles)
        if kind == "pearson":
            segments -= segments.mean(axis=1, keepdims=True)
        norms = np.sqrt(np.einsum("slm,slm->sm", segments, segments))
        # segments that are all zero stay zero; a centred constant segment leaves float32 residue
        # around 1e-8 that the threshold keeps from being scaled up into noise
        still = norms <= still_norm
        np.divide(1.0, norms, out=norms, where=~still)
        norms[still] = 0.0
        segments *= norms[:, None, :]
        total += block.T @ block
    similarity = total / n_segments
    similarity = 0.5 * (similarity + similarity.T)
    return similarity


def distance_matrix(similarity: np.ndarray) -> np.ndarray:
    """``D = max(1 - R, 0)`` with an exact zero diagonal (a muscle's distance to itself)."""
    distance = np.maximum(1.0 - similarity, 0.0)
    np.fill_diagonal(distance, 0.0)
    return distance


# ---------------------------------------------------------------------------- clustering
@dataclasses.dataclass(frozen=True)
class Clustering:
    groups: list[list[int]]
    medoids: list[int]  # medoid of each group, in group order
    loss: float
    restart_losses: list[float]
    chosen_restart: int
    restart_groups: list[list[list[int]]] | None = None  # every restart's groups, when asked for


def canonical_groups(labels: np.ndarray, medoids: Sequence[int]) -> tuple[list[list[int]], list[int]]:
    """Groups as ascending index lists sorted by their first index; medoids in the same order."""
    labels = np.asarray(labels)
    groups = [np.flatnonzero(labels == g).tolist() for g in range(len(medoids))]
    order = sorted(range(len(groups)), key=lambda g: groups[g][0])
    return [groups[g] for g in order], [int(medoids[g]) for g in order]


def cluster(
    distance: np.ndarray, groups: int, *, restarts: int = RESTARTS, seed: int = 0, max_iter: int = MAX_ITER, keep_all: bool = False
) -> Clustering:
    """FasterPAM on the precomputed distance, ``restarts`` random starts, lowest loss kept."""
    import kmedoids

    n = distance.shape[0]
    check_group_count(groups, n)
    if restarts < 1:
        raise ValueError(f"restarts must be at least 1, got {restarts}")
    distance = np.ascontiguousarray(distance, dtype=np.float64)
    best = None
    losses = []
    every = [] if keep_all else None
    for restart in range(restarts):
        # One thread: the result must not depend on the machine's core count.
        result = kmedoids.fasterpam(distance, groups, max_iter=max_iter, init="random", random_state=seed + restart, n_cpu=1)
        loss = float(result.loss)
        losses.append(loss)
        if every is not None:
            every.append(canonical_groups(np.asarray(result.labels), np.asarray(result.medoids))[0])
        if best is None or loss < best[0]:
            best = (loss, restart, np.asarray(result.labels), np.asarray(result.medoids))
    loss, chosen, labels, medoids = best
    group_list, medoid_list = canonical_groups(labels, medoids)
    return Clustering(group_list, medoid_list, loss, losses, chosen, every)


def check_group_count(groups: int, n_muscles: int, label: str = "the model") -> None:
    if not isinstance(groups, (int, np.integer)) or isinstance(groups, bool):
        raise TypeError(f"the number of groups must be an integer, got {groups!r}")
    if groups < 1 or groups > n_muscles:
        raise ValueError(f"the number of groups must be between 1 and the number of muscles ({n_muscles}) of {label}, got {groups}")


# ---------------------------------------------------------------------------- representation
@dataclasses.dataclass
class Representation:
    """A muscle grouping: ``groups`` partition ``range(len(muscles))`` (actuator order)."""

    env: str
    model: str
    muscles: tuple[str, ...]
    groups: list[list[int]]
    medoids: list[int]
    loss: float
    params: dict[str, Any]

    def __post_init__(self) -> None:
        self.muscles = tuple(self.muscles)
        validate_partition(self.groups, len(self.muscles), self.env)
        if len(self.medoids) != len(self.groups) or any(m not in g for m, g in zip(self.medoids, self.groups)):
            raise ValueError(f"{self.env}: each group needs exactly one medoid that belongs to it")

    @property
    def n_groups(self) -> int:
        return len(self.groups)

    @property
    def group_of_muscle(self) -> np.ndarray:
        out = np.empty(len(self.muscles), dtype=np.int64)
        for g, members in enumerate(self.groups):
            out[members] = g
        return out

    def to_dict(self) -> dict[str, Any]:
        return {
            "format_version": FORMAT_VERSION,
            "env": self.env,
            "model": self.model,
            "n_muscles": len(self.muscles),
            "n_groups": self.n_groups,
            "muscles": list(self.muscles),
            "groups": self.groups,
            "medoids": self.medoids,
            "loss": self.loss,
            "params": self.params,
        }

    def to_json(self, path: str | Path) -> Path:
        """Write the file (no timestamps: the same seed gives the same bytes); atomic."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_text(_format_json(self.to_dict()))
        tmp.replace(path)
        return path

    @classmethod
    def from_dict(cls, data: dict[str, Any], source: str = "representation") -> "Representation":
        missing = [k for k in ("env", "model", "muscles", "groups", "medoids", "loss", "params") if k not in data]
        if missing:
            raise ValueError(f"{source}: missing keys {missing}")
        return cls(
            env=data["env"], model=data["model"], muscles=tuple(data["muscles"]),
            groups=[list(map(int, g)) for g in data["groups"]], medoids=[int(m) for m in data["medoids"]],
            loss=float(data["loss"]), params=dict(data["params"]),
        )

    @classmethod
    def from_json(cls, path: str | Path) -> "Representation":
        path = Path(path)
        return cls.from_dict(json.loads(path.read_text()), source=str(path))


def validate_partition(groups: Sequence[Sequence[int]], n_muscles: int, label: str = "representation") -> None:
    """Raise ``ValueError`` unless ``groups`` is a canonical partition of ``range(n_muscles)``."""
    seen = [g for group in groups for g in group]
    if sorted(seen) != list(range(n_muscles)):
        raise ValueError(f"{label}: groups must partition the {n_muscles} muscle indices exactly once each")
    if any(not group for group in groups):
        raise ValueError(f"{label}: empty group")
    if any(list(group) != sorted(group) for group in groups) or [g[0] for g in groups] != sorted(g[0] for g in groups):
        raise ValueError(f"{label}: groups must be ascending and sorted by their first index")


def _format_json(data: dict[str, Any]) -> str:
    """Readable and stable: one key per line, one group per line."""
    lines = []
    for key, value in data.items():
        if key == "groups":
            inner = ",\n".join("  " + json.dumps(g, separators=(",", ":")) for g in value)
            text = "[\n" + inner + "\n ]"
        elif key == "params":
            text = json.dumps(value, indent=2, sort_keys=True).replace("\n", "\n ")
        else:
            text = json.dumps(value, separators=(", ", ": "))
        lines.append(f" {json.dumps(key)}: {text}")
    return "{\n" + ",\n".join(lines) + "\n}\n"


def _versions() -> dict[str, str]:
    out = {}
    for package in ("musclebench", "mujoco", "numpy", "kmedoids"):
        try:
            out[package] = importlib.metadata.version(package)
        except importlib.metadata.PackageNotFoundError:
            out[package] = "unknown"
    return out


def command_line(env_id: str, groups: int, steps: int, seed: int, extra: dict[str, Any]) -> str:
    """The command that regenerates a file (the output path aside)."""
    parts = ["python -m agents.dynsyn generate", f"--env {env_id}", f"--groups {groups}", f"--steps {steps}", f"--seed {seed}"]
    parts += [f"--{k.replace('_', '-')} {v:g}" if isinstance(v, float) else f"--{k.replace('_', '-')} {v}" for k, v in extra.items()]
    return " ".join(parts)


def defaults_for(model_key: str) -> ModelDefaults:
    if model_key not in MODEL_DEFAULTS:
        raise KeyError(f"no DynSyn defaults for model {model_key!r}; known models: {', '.join(MODEL_DEFAULTS)}")
    return MODEL_DEFAULTS[model_key]


@dataclasses.dataclass(frozen=True)
class ResolvedParameters:
    groups: int
    steps: int
    amplitude: float
    period: int
    lift: float
    held_joints: tuple[str, ...]


def resolve_parameters(model_key: str, *, groups=None, steps=None, amplitude=None, period=None) -> ResolvedParameters:
    base = MODEL_DEFAULTS.get(model_key)
    def pick(value, name, fallback):
        if value is not None:
            return value
        if base is None:
            raise ValueError(f"model {model_key!r} has no DynSyn defaults; pass {name}= explicitly")
        return getattr(base, name) if fallback is None else fallback
    return ResolvedParameters(
        groups=pick(groups, "groups", None),
        steps=pick(steps, "steps", None),
        amplitude=float(pick(amplitude, "amplitude", None)),
        period=pick(period, "period", None),
        lift=base.lift if base is not None else 2.0,
        held_joints=base.held_joints if base is not None else (),
    )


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
    from musclebench.envs.base import normalize_action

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


def generate(
    env_id: str,
    *,
    groups: int | None = None,
    steps: int | None = None,
    seed: int = 0,
    amplitude: float | None = None,
    period: int | None = None,
    restarts: int = RESTARTS,
    action: float = 0.0,
    similarity: str = "cosine",
    model_provider: Callable[[int], Simulation] | None = None,
    progress: Callable[[int], Any] | None = None,
) -> Representation:
    """Algorithm 1 on the model of ``env_id`` (its standard task); a pure function of the seed.

    Parameters left ``None`` take the model's defaults from :data:`MODEL_DEFAULTS`.
    ``similarity="pearson"`` centres the lengths per segment (see :func:`similarity_matrix`).
    ``model_provider(seed) -> Simulation`` replaces the env's model (tests, custom models).
    """
    check_similarity(similarity)  # before the rollout, not after it
    if groups is not None:  # type and lower bound before the rollout, upper bound once the model is known
        if not isinstance(groups, (int, np.integer)) or isinstance(groups, bool):
            raise TypeError(f"the number of groups must be an integer, got {groups!r}")
        if groups < 1:
            raise ValueError(f"the number of groups must be at least 1, got {groups}")
    if restarts < 1:
        raise ValueError(f"restarts must be at least 1, got {restarts}")
    lengths, sim, info = rollout(
        env_id, steps=steps, seed=seed, amplitude=amplitude, period=period, action=action,
        model_provider=model_provider, progress=progress,
    )
    n_groups = resolve_parameters(sim.model_key, groups=groups, steps=1, amplitude=0.0, period=1).groups
    check_group_count(n_groups, lengths.shape[1], sim.label)
    clustering = cluster(
        distance_matrix(similarity_matrix(lengths, SEGMENT_LENGTH, kind=similarity)), n_groups, restarts=restarts, seed=seed,
    )
    extra: dict[str, Any] = {}
    if amplitude is not None:
        extra["amplitude"] = info["amplitude"]
    if period is not None:
        extra["period"] = info["period"]
    if restarts != RESTARTS:
        extra["restarts"] = restarts
    if action != 0.0:
        extra["action"] = float(action)
    if similarity != "cosine":
        extra["similarity"] = similarity
    n_segments = lengths.shape[0] // SEGMENT_LENGTH
    params = {
        **info,
        "seed": seed,
        "groups": n_groups,
        "segment_length": SEGMENT_LENGTH,
        "segments": n_segments,
        "frames_used": n_segments * SEGMENT_LENGTH,
        "normalization": "min-max per muscle over all frames",
        "similarity": SIMILARITIES[similarity],
        "distance": "max(1 - R, 0), zero diagonal",
        "clustering": "kmedoids.fasterpam, init random, random_state seed + restart, n_cpu 1",
        "restarts": restarts,
        "max_iter": MAX_ITER,
        "restart_selection": "lowest loss (first on ties)",
        "chosen_restart": clustering.chosen_restart,
        "restart_losses": [round(v, 9) for v in clustering.restart_losses],
        "command": command_line(sim.label, n_groups, info["steps"], seed, extra) if model_provider is None else None,
        "versions": _versions(),
    }
    return Representation(
        env=sim.label, model=sim.model_key, muscles=sim.muscle_names, groups=clustering.groups,
        medoids=clustering.medoids, loss=round(clustering.loss, 9), params=params,
    )


def default_path(model_key: str):
    """The shipped grouping of a model (a ``Traversable`` inside ``musclebench_assets``)."""
    return importlib.resources.files("musclebench_assets") / "dynsyn" / f"{model_key}.json"


def load_default(env_id: str) -> Representation:
    """The shipped grouping of the env's model (generalization tasks share their model's file)."""
    from musclebench import registry

    entry = registry.get(env_id)
    path = default_path(entry.model)
    if not path.is_file():
        raise FileNotFoundError(
            f"no shipped DynSyn grouping for model {entry.model!r} (expected assets/dynsyn/{entry.model}.json); "
            f"make it with: python -m agents.dynsyn generate --env {entry.standard_id} --out assets/dynsyn/{entry.model}.json"
        )
    return Representation.from_dict(json.loads(path.read_text()), source=str(path))
