"""The observation vector as data: named blocks, their layout, and the buffer they write into.

A task lists :class:`ObservationBlock` s; :class:`ObservationBuffer` lays them out once
(:class:`ObservationLayout`: names and slices) and gives each block its own float32 view of
one preallocated vector, so that assembling an observation is one call per block and no copy.
The Gymnasium base and the dm_control form of Ostrich-Run both observe through it.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np


@dataclasses.dataclass(frozen=True)
class ObservationBlock:
    """One named part of the observation vector.

    ``write`` receives the block's own float32 view of the observation buffer and fills it.
    ``description`` is what the env card shows.
    """

    name: str
    size: int
    write: Callable[[np.ndarray], Any]
    description: str = ""


class ObservationLayout:
    """Names and slices of the observation vector, available as ``env.unwrapped.observation_layout``."""

    def __init__(self, blocks: Sequence[ObservationBlock]):
        names = [block.name for block in blocks]
        if len(set(names)) != len(names):
            raise ValueError(f"observation block names must be unique, got {names}")
        self.blocks = tuple(blocks)
        self.slices: dict[str, slice] = {}
        start = 0
        for block in blocks:
            self.slices[block.name] = slice(start, start + block.size)
            start += block.size
        self.size = start

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self.slices)

    def split(self, observation: np.ndarray) -> dict[str, np.ndarray]:
        """The observation as a dict of named parts (views, no copies)."""
        return {name: observation[..., sl] for name, sl in self.slices.items()}

    def table(self) -> list[tuple[str, int, str, str]]:
        """Rows (name, size, index range, description) for documentation."""
        return [
            (b.name, b.size, f"{self.slices[b.name].start}:{self.slices[b.name].stop}", b.description)
            for b in self.blocks
        ]

    def __repr__(self) -> str:
        """The table: one line per block (name, size, index range, description)."""
        rows = self.table()
        name_width = max(len("block"), *(len(r[0]) for r in rows))
        range_width = max(len("indices"), *(len(r[2]) for r in rows))
        lines = [f"ObservationLayout({self.size} values, {len(rows)} blocks)",
                 f"  {'block':<{name_width}}  {'size':>5}  {'indices':<{range_width}}  content"]
        lines += [f"  {n:<{name_width}}  {k:>5}  {r:<{range_width}}  {d}" for n, k, r, d in rows]
        return "\n".join(lines)


class ObservationBuffer:
    """The blocks bound to one preallocated float32 vector: ``write()`` fills ``vector``.

    ``layout`` names the parts; each block writes into its own view of ``vector``.
    """

    def __init__(self, blocks: Sequence[ObservationBlock]):
        self.layout = ObservationLayout(blocks)
        self.vector = np.zeros(self.layout.size, dtype=np.float32)
        self._writers = [(block.write, self.vector[self.layout.slices[block.name]]) for block in self.layout.blocks]

    def write(self) -> np.ndarray:
        """Run every block's writer; returns ``vector`` (not a copy)."""
        for write, view in self._writers:
            write(view)
        return self.vector
