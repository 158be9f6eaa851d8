"""Heightfield terrains for the walk tasks (MyoLegs-Walk-Hilly and -Rough).

The terrain is a 100 x 100 heightfield spanning 14 m x 14 m centred on the origin (0.1414 m per
cell, 1 m of elevation per unit of data), added to a scene with :func:`add_heightfield` and
rewritten in place at each reset with :func:`write_heightfield`. The parameters are those of
MyoSuite's terrain walk environments (``docs/decisions.md``, MyoLegs-Walk); the profiles
are generated here.

* ``hilly``: a fixed profile. Along the walking direction the ground starts near 0 at the
  origin, falls into a trough and rises to a crest of ``hill_height``; behind the start
  (y > 2.9 m in world coordinates) it is a plateau at ``hill_height``.
* ``rough``: i.i.d. uniform bumps, redrawn from the environment's seeded generator at every
  reset, with heights in ``[rough_min, rough_max]`` (the floor plane stays active, so the part
  below 0 is flat ground).
"""
from __future__ import annotations

import mujoco
import numpy as np

HFIELD_NAME = "terrain"
HFIELD_ROWS = HFIELD_COLS = 100
HFIELD_HALF_SIZE = 7.0  # metres, in x and in y
HFIELD_ELEVATION = 1.0  # metres per unit of data
HFIELD_BASE = 0.001  # thickness below zero (MuJoCo requires a positive base)

TERRAINS = ("flat", "hilly", "rough")


def add_heightfield(spec: mujoco.MjSpec) -> None:
    """Add the (initially flat) terrain heightfield and its geom to the world of ``spec``."""
    spec.add_hfield(
        name=HFIELD_NAME,
        size=[HFIELD_HALF_SIZE, HFIELD_HALF_SIZE, HFIELD_ELEVATION, HFIELD_BASE],
        nrow=HFIELD_ROWS,
        ncol=HFIELD_COLS,
        userdata=np.zeros(HFIELD_ROWS * HFIELD_COLS).tolist(),
    )
    spec.worldbody.add_geom(
        name=HFIELD_NAME,
        type=mujoco.mjtGeom.mjGEOM_HFIELD,
        hfieldname=HFIELD_NAME,
        pos=[0.0, 0.0, 0.0],
        rgba=[0.55, 0.5, 0.42, 1.0],
        condim=3,
    )


def hilly_profile(hill_height: float = 0.63) -> np.ndarray:
    """The fixed hilly terrain: a (rows, cols) grid of heights in metres in [0, hill_height]."""
    plateau = np.full(3000, -2.0)
    wave = -2.0 + 0.5 * (np.sin(np.linspace(0.0, 3.0 * np.pi, 7000) + np.pi / 2.0) - 1.0)
    profile = np.concatenate([plateau, wave])
    profile = (profile - profile.min()) / (profile.max() - profile.min())
    grid = profile.reshape(HFIELD_ROWS, HFIELD_COLS) * hill_height
    return np.ascontiguousarray(grid[::-1, ::-1])


def rough_profile(rng: np.random.Generator, rough_min: float = -0.02, rough_max: float = 0.06) -> np.ndarray:
    """A random rough terrain drawn from ``rng``: heights uniform in [rough_min, rough_max]."""
    samples = rng.uniform(-0.5, 0.5, size=(HFIELD_ROWS, HFIELD_COLS))
    samples = (samples - samples.min()) / (samples.max() - samples.min())
    return samples * (rough_max - rough_min) + rough_min


def write_heightfield(model: mujoco.MjModel, heights: np.ndarray) -> None:
    """Write a grid of heights (metres, rows along y) into the model's terrain heightfield."""
    hfield = model.hfield(HFIELD_NAME)
    start = int(model.hfield_adr[hfield.id])
    model.hfield_data[start : start + heights.size] = heights.ravel() / HFIELD_ELEVATION


def height_at(heights: np.ndarray, x: float, y: float, radius: float = 0.0) -> float:
    """Highest terrain point within ``radius`` of (x, y) (world metres)."""
    cell = 2.0 * HFIELD_HALF_SIZE / (HFIELD_COLS - 1)
    cols = np.arange(HFIELD_COLS) * cell - HFIELD_HALF_SIZE
    rows = np.arange(HFIELD_ROWS) * cell - HFIELD_HALF_SIZE
    near_rows = np.abs(rows - y) <= max(radius, cell / 2)
    near_cols = np.abs(cols - x) <= max(radius, cell / 2)
    return float(heights[np.ix_(near_rows, near_cols)].max())
