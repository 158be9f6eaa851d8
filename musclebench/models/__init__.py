"""Model builders: each compiles one scene from its assets (MuJoCo ``MjSpec`` -> ``MjModel``).

Compiling is the slow part of making an env (about a second for MyoLegs, more for MS-Human),
and a sampler worker makes dozens of identical envs. Inside :func:`reuse_compiled`, a builder
marked :func:`compiled` compiles once per distinct arguments and hands every later caller a deep
copy of that result (``copy.deepcopy`` of an ``MjModel`` is an exact copy of the compiled
struct, so each env still owns its model and may change it). Outside the block every call
compiles afresh and resolves and verifies its assets (docs/trust.md) as usual.

A caller that never changes its model may ask for ``shared=True``: inside the block it then
gets the one compiled ``MjModel`` itself, the same object as every other such caller, and only
its ``MjData`` is its own (MuJoCo reads a model and never writes it while simulating). The
envs of a worker step one after another, so a change that a caller makes and undoes within one
call (``ground.clearance`` widens the ground's margins for one collision pass) is never seen
by another. A Legs model is about 85 MB (its meshes), so 80 Legs-Walk envs in one worker hold
one model instead of 80 (``benchmarks/bench_worker_memory.py``). Envs whose model changes
between episodes (MyoHand's object shapes, the rough terrain's heightfield) keep their copies.
"""
from __future__ import annotations

import contextlib
import copy
import functools
from collections.abc import Callable, Iterator
from typing import Any, TypeVar

T = TypeVar("T")
_reused: dict[tuple, Any] | None = None


_share = True


@contextlib.contextmanager
def reuse_compiled(*, share: bool = True) -> Iterator[None]:
    """Within the block, builders marked :func:`compiled` compile once per arguments (module
    docstring). ``share=False``: ``shared=True`` callers get copies too (the baseline of
    ``benchmarks/bench_worker_memory.py``); a nested block keeps the outer one's choice."""
    global _reused, _share
    outer = _reused
    if outer is None:
        _reused, _share = {}, share
    try:
        yield
    finally:
        if outer is None:
            _reused, _share = None, True


def compiled(builder: Callable[..., T]) -> Callable[..., T]:
    """Mark a model builder whose result :func:`reuse_compiled` may reuse: as deep copies, or
    with ``shared=True`` (a caller that never changes the model) as the one compiled object."""

    @functools.wraps(builder)
    def build(*args, shared: bool = False, **kwargs):
        if _reused is None:
            return builder(*args, **kwargs)
        key = (builder.__module__, builder.__qualname__, args, tuple(sorted(kwargs.items())))
        if key not in _reused:
            _reused[key] = builder(*args, **kwargs)
        return _reused[key] if shared and _share else copy.deepcopy(_reused[key])

    return build
