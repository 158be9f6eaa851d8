"""Model builders: each compiles one scene from its assets (MuJoCo ``MjSpec`` -> ``MjModel``).

Compiling is the slow part of making an env (about a second for MyoLegs, more for MS-Human),
and a sampler worker makes dozens of identical envs. Inside :func:`reuse_compiled`, a builder
marked :func:`compiled` compiles once per distinct arguments and hands every later caller a deep
copy of that result (``copy.deepcopy`` of an ``MjModel`` is an exact copy of the compiled
struct, so each env still owns its model and may change it). Outside the block every call
compiles afresh and resolves and verifies its assets (docs/trust.md) as usual.
"""
from __future__ import annotations

import contextlib
import copy
import functools
from collections.abc import Callable, Iterator
from typing import Any, TypeVar

T = TypeVar("T")
_reused: dict[tuple, Any] | None = None


@contextlib.contextmanager
def reuse_compiled() -> Iterator[None]:
    """Within the block, builders marked :func:`compiled` compile once per arguments (module docstring)."""
    global _reused
    outer = _reused
    if outer is None:
        _reused = {}
    try:
        yield
    finally:
        if outer is None:
            _reused = None


def compiled(builder: Callable[..., T]) -> Callable[..., T]:
    """Mark a model builder whose result :func:`reuse_compiled` may reuse (as deep copies)."""

    @functools.wraps(builder)
    def build(*args, **kwargs):
        if _reused is None:
            return builder(*args, **kwargs)
        key = (builder.__module__, builder.__qualname__, args, tuple(sorted(kwargs.items())))
        if key not in _reused:
            _reused[key] = builder(*args, **kwargs)
        return copy.deepcopy(_reused[key])

    return build
