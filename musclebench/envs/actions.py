"""From a policy's action to the muscles: validation and the paper's sigmoid (Appendix C.1).

Every musclebench environment, and the dm_control form of Ostrich-Run, passes its actions
through these two functions, so a bad action is refused with the same message everywhere and
a good one reaches ``ctrl`` through the same arithmetic.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.special import expit

SIGMOID_STEEPNESS = 5.0
SIGMOID_CENTER = 0.5
SATURATION = 1000.0
"""|a - 0.5| beyond which the excitation is exactly 0.0 or 1.0 in float64 (expit(±5000))."""


def normalize_action(action: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """Map a policy action in [-1, 1] to a muscle excitation in (0, 1) (paper, Appendix C.1).

    ``f(a) = 1 / (1 + exp(-5 (a - 0.5)))``: f(-1) = 5.5e-4, f(0) = 0.076, f(1) = 0.924. The map
    is defined for every real number, so actions outside [-1, 1] are not clipped.

    The arithmetic is float64 whatever the action's dtype (a float16 action is widened exactly
    before the map, never rounded by float16 arithmetic). ``a - 0.5`` is limited to
    ±:data:`SATURATION` first: beyond it f is exactly 0.0 or 1.0 in float64 anyway, and the
    limit keeps ``5 (a - 0.5)`` from overflowing for actions near the float64 maximum.
    """
    out = np.empty(np.shape(action), dtype=np.float64) if out is None else out
    # Five ufunc calls with no temporaries (this runs every step); dtype= selects the float64 loop.
    np.subtract(action, SIGMOID_CENTER, out=out, dtype=np.float64)
    np.minimum(out, SATURATION, out=out)
    np.maximum(out, -SATURATION, out=out)
    np.multiply(out, SIGMOID_STEEPNESS, out=out)
    expit(out, out=out)
    return out


def action_problem(array: np.ndarray, shape: tuple[int]) -> str | None:
    """What is wrong with ``array`` as an action of ``shape`` (one value per muscle), or None.

    Checked: the shape, real numbers (no object or complex dtype), no NaN or inf.
    """
    if array.shape != shape:
        return f"action must have shape ({shape[0]},) (one value per muscle), got shape {array.shape}"
    kind = array.dtype.kind
    if kind not in "fiub":
        return f"action must be real numbers, got dtype {array.dtype}"
    # NaN propagates through maximum and minimum and inf is their result, so two reductions
    # answer the common case; unlike a sum they cannot overflow (no warning for huge actions).
    if kind == "f" and not (math.isfinite(np.maximum.reduce(array)) and math.isfinite(np.minimum.reduce(array))):
        bad = np.flatnonzero(~np.isfinite(array))
        return f"action contains NaN or inf at muscle indices {bad[:10].tolist()}{' ...' if bad.size > 10 else ''}"
    return None


def validate_action(action: Any, shape: tuple[int], owner: str) -> np.ndarray:
    """Return ``action`` as an array, or raise ``ValueError`` naming ``owner`` and the problem."""
    array = np.asarray(action)
    problem = action_problem(array, shape)
    if problem is not None:
        raise ValueError(f"{owner}: {problem}")
    return array
