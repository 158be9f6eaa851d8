"""Algorithm 1's parameters: the constants and the per-model table (paper Table A.3, DynSyn rows).

Upstream's choices these follow, and where musclebench departs from them: docs/decisions.md,
"DynSyn representation".
"""
from __future__ import annotations

import dataclasses

import numpy as np

SEGMENT_LENGTH = 100  # L, frames per segment of the similarity (upstream's)
RESTARTS = 20  # k-medoids random starts
MAX_ITER = 10_000  # k-medoids iterations per start
CONTROL_PERIOD = 10  # T, frames between velocity draws
STEPS = 500_000  # N_s, rollout frames


@dataclasses.dataclass(frozen=True)
class ModelDefaults:
    """Algorithm 1's parameters for one musculoskeletal model.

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
    """The given values, the model's defaults for those left ``None`` (a model without defaults needs them all)."""
    base = MODEL_DEFAULTS.get(model_key)

    def pick(value, name):
        if value is not None:
            return value
        if base is None:
            raise ValueError(f"model {model_key!r} has no DynSyn defaults; pass {name}= explicitly")
        return getattr(base, name)

    return ResolvedParameters(
        groups=pick(groups, "groups"),
        steps=pick(steps, "steps"),
        amplitude=float(pick(amplitude, "amplitude")),
        period=pick(period, "period"),
        lift=base.lift if base is not None else 2.0,
        held_joints=base.held_joints if base is not None else (),
    )


def check_group_count(groups, n_muscles: int | None = None, label: str = "the model") -> None:
    """Raise unless ``groups`` is an integer from 1 to ``n_muscles`` (no upper bound while the model is unknown)."""
    if not isinstance(groups, (int, np.integer)) or isinstance(groups, bool):
        raise TypeError(f"the number of groups must be an integer, got {groups!r}")
    if n_muscles is None:
        if groups < 1:
            raise ValueError(f"the number of groups must be at least 1, got {groups}")
    elif groups < 1 or groups > n_muscles:
        raise ValueError(f"the number of groups must be between 1 and the number of muscles ({n_muscles}) of {label}, got {groups}")
