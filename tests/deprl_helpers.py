"""What the DEP-RL tests share (tests/test_agents/test_deprl_dep.py, tests/test_agents/test_deprl_agent.py)."""
from __future__ import annotations

import numpy as np


def runs_of(mask: np.ndarray) -> list[int]:
    """Lengths of the runs of True in a 1-D boolean array, but one cut off by its end."""
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    stops = np.flatnonzero(edges == -1)
    lengths = stops - np.flatnonzero(edges == 1)
    return list(lengths[stops < len(mask)])
