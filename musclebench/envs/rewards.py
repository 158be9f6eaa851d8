"""Reward terms as data, and the per-step weighted sum of one environment.

A task declares its terms once, as a tuple of :class:`RewardTerm` (name, sign, default weight,
meaning). Everything else follows from that tuple:

* the constructor keyword arguments ``<name>_weight`` (defaults: the terms' ``default_weight``,
  the paper's Table A.2), resolved by :func:`weights_from_keywords`;
* the reward ``sum(sign * weight * value)`` and the ``info`` entries ``reward_<name>`` (signed,
  weighted contribution) and ``<name>`` (raw value), kept by :class:`RewardSum`.

Each step the task passes its values *by name* to ``write(name=value, ...)``, a function whose
keyword-only parameters are the task's term names, built once per env. Python's argument
binding then checks what a hand-written check would, at no cost of its own: a term left out or
a name not declared is a ``TypeError`` naming it, and a name given twice does not compile.
:meth:`RewardSum.compute` adds that ``write`` was called exactly once. The terms every task
computes the same way (:func:`action_regularization_term`, :func:`done_term`) are filled in by
the env base, not by the task.
"""
from __future__ import annotations

import dataclasses
import keyword
import math
import numbers
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np


@dataclasses.dataclass(frozen=True)
class RewardTerm:
    """A named reward term. The env's reward is ``sum(sign * weight * value)`` over its terms.

    The weight is the constructor keyword argument ``<name>_weight`` (:attr:`keyword`), whose
    default is ``default_weight`` (Table A.2).
    """

    name: str
    sign: float
    default_weight: float
    description: str

    def __post_init__(self):
        if not self.name.isidentifier() or keyword.iskeyword(self.name):
            raise ValueError(f"a reward term's name must be a Python identifier, got {self.name!r}")

    @property
    def keyword(self) -> str:
        """The constructor keyword argument that sets this term's weight."""
        return f"{self.name}_weight"


ACTION_REGULARIZATION = "action_regularization"
DONE = "done"


def action_regularization_term(default_weight: float) -> RewardTerm:
    """``‖muscle activations‖ / n_muscles``, penalized; its value is computed by the env base."""
    return RewardTerm(ACTION_REGULARIZATION, -1.0, default_weight, "norm of the muscle activations / n_muscles")


def done_term(default_weight: float, when: str = "the episode terminates (fall or turn)") -> RewardTerm:
    """1 on the step the episode terminates, penalized; its value is computed by the env base."""
    return RewardTerm(DONE, -1.0, default_weight, f"1 when {when}")


MAX_WEIGHT = 1e6
"""The largest magnitude a reward weight may have. The paper's weights (Table A.2) are at most
100; a weight of 1e300 turns every reward into ``inf`` after a few steps, which the instability
guard would take for a diverged simulation and end every episode at its first step."""


def checked_weight(owner: str, keyword: str, value: Any) -> float:
    """``value`` as a float, or an error naming the env (``owner``) and the keyword: a weight is
    a real number (not a bool, not text), finite and of magnitude at most :data:`MAX_WEIGHT`.

    Raises:
        TypeError: not a real number.
        ValueError: NaN, infinite, or beyond the bound.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{owner}(): {keyword} must be a number, got {value!r} ({type(value).__name__})")
    weight = float(value)
    if not math.isfinite(weight) or abs(weight) > MAX_WEIGHT:
        raise ValueError(f"{owner}(): {keyword} must be a finite number of magnitude at most {MAX_WEIGHT:g}, "
                         f"got {value!r}")
    return weight


def weights_from_keywords(
    terms: Sequence[RewardTerm], given: Mapping[str, float], owner: str, other_options: str = ""
) -> dict[str, float]:
    """Term name -> weight: ``given[<name>_weight]`` where passed, else the term's default.

    A keyword that names no term is a ``TypeError`` (as for any unexpected keyword argument)
    that lists the weights there are (and ``other_options``, the caller's other keywords). A
    weight that is not a finite number within :data:`MAX_WEIGHT` is refused naming the keyword
    and ``owner`` (:func:`checked_weight`).
    """
    keywords = {term.keyword for term in terms}
    unknown = sorted(set(given) - keywords)
    if unknown:
        raise TypeError(
            f"{owner}() got unexpected keyword argument(s) {unknown}; its reward weights are "
            f"{sorted(keywords)}{other_options}"
        )
    return {term.name: checked_weight(owner, term.keyword, given.get(term.keyword, term.default_weight))
            for term in terms}


def _keyword_writer(owner: str, slots: Sequence[tuple[str, int]], values: np.ndarray, calls: list[int]) -> Callable[..., None]:
    """``write(*, a, b, ...)`` storing each keyword into its slot of ``values`` and counting the call.

    Generated once (as :mod:`dataclasses` generates ``__init__``), so that the per-step call
    binds keywords to parameters in C: no dict is built and no name is looked up by hand.
    """
    parameters = ", ".join(name for name, _ in slots)
    lines = [f"def write({'*, ' + parameters if slots else ''}):"]
    lines += [f"    values[{slot}] = {name}" for name, slot in slots]
    lines.append("    calls[0] += 1")
    namespace: dict[str, Any] = {"values": values, "calls": calls}
    exec("\n".join(lines), namespace)  # noqa: S102 -- source built from validated identifiers only
    write = namespace["write"]
    write.__qualname__ = f"{owner}.write_reward_terms"
    return write


class RewardSum:
    """One env's reward: its terms and weights, this step's values and contributions.

    ``weights`` maps every term name to its weight (see :func:`weights_from_keywords`).
    ``provided`` maps the names of terms the caller computes itself (the env base's common
    terms) to a function returning the value; the task writes every other term through
    :attr:`write`. Arrays are preallocated; :meth:`compute` builds nothing per step but the
    reward float.
    """

    def __init__(
        self,
        terms: Sequence[RewardTerm],
        weights: Mapping[str, float],
        owner: str,
        provided: Mapping[str, Callable[[], float]] | None = None,
    ):
        names = [term.name for term in terms]
        if len(set(names)) != len(names):
            raise ValueError(f"{owner}: reward term names must be unique, got {names}")
        if set(weights) != set(names):
            raise ValueError(f"{owner}: reward weights {sorted(weights)} do not match the reward terms {sorted(names)}")
        provided = {name: value for name, value in (provided or {}).items() if name in names}
        self.owner = owner
        self.terms = tuple(terms)
        self.weights = {name: float(weights[name]) for name in names}
        self.signed_weights = np.array([term.sign * self.weights[term.name] for term in self.terms])
        self.values = np.zeros(len(self.terms))
        self.contributions = np.zeros(len(self.terms))
        self.task_terms = tuple(name for name in names if name not in provided)
        self._provided = tuple((names.index(name), value) for name, value in provided.items())
        self._calls = [0]
        self.write = _keyword_writer(owner, [(name, names.index(name)) for name in self.task_terms], self.values, self._calls)
        self._contribution_keys = tuple(f"reward_{name}" for name in names)
        self._names = tuple(names)

    def compute(self, write_terms: Callable[..., None], *args: Any) -> float:
        """One step: ``write_terms(*args, write)`` names the task's values, then the weighted sum."""
        calls = self._calls
        calls[0] = 0
        try:
            write_terms(*args, self.write)
        except TypeError as error:
            if self.write.__qualname__ in str(error):  # a term missing or unknown: say which exist
                raise TypeError(
                    f"{error} (the task must pass each of {list(self.task_terms)} exactly once; "
                    f"{[n for n in self._names if n not in self.task_terms]} are filled in by the env base)"
                ) from None
            raise
        if calls[0] != 1:
            raise RuntimeError(
                f"{self.owner}: write_reward_terms called write() {calls[0]} times in one step; "
                f"it must pass every term {list(self.task_terms)} in exactly one call"
            )
        values = self.values
        for slot, value in self._provided:
            values[slot] = value()
        contributions = np.multiply(self.signed_weights, values, out=self.contributions)
        return float(contributions.sum())

    def clear(self) -> None:
        """Every value and contribution 0 (the step of an unstable end reports no reward)."""
        self.values[:] = 0.0
        self.contributions[:] = 0.0

    def info(self) -> dict[str, Any]:
        """``reward_<name>`` (signed, weighted contribution) then ``<name>`` (raw value), every term."""
        info: dict[str, Any] = dict(zip(self._contribution_keys, self.contributions.tolist()))
        info.update(zip(self._names, self.values.tolist()))
        return info

    def as_dict(self) -> dict[str, float]:
        """This step's raw values by term name (for tests and analysis; not used per step)."""
        return dict(zip(self._names, self.values.tolist()))

    def table(self) -> list[tuple[str, float, str]]:
        """Rows (term, signed weight, description) for documentation."""
        return [(t.name, t.sign * self.weights[t.name], t.description) for t in self.terms]
