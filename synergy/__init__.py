"""DynSyn's dynamical synergistic representation (paper Section 4.1, Algorithm 1), without torch.

A model's muscles are grouped by how their lengths change together while the joints are moved at
random. One module per job:

- :mod:`synergy.rollout`: the random-excitation rollout of a model (step 1);
- :mod:`synergy.similarity`: Equation 3 and its centred variant, the distance (step 2);
- :mod:`synergy.clustering`: k-medoids (FasterPAM) and the choice among its restarts (step 3);
- :mod:`synergy.parameters`: the constants and the per-model table (Table A.3);
- :mod:`synergy.generate`: the three steps end to end, and the command recorded in each file;
- :mod:`synergy.grouping`: :class:`Grouping`, the partition's one check, its JSON file, and the
  shipped groupings (``synergy/groupings/<model>.json``);
- :mod:`synergy.analysis` and :mod:`synergy.figures`: stability, convergence, cluster count;
- :mod:`synergy.cli`: ``python -m synergy generate|analyze`` (also ``python -m agents.dynsyn``).

It may import numpy, scipy, MuJoCo, kmedoids and musclebench, never torch or the agents; the
DynSyn learner (agents/) consumes its groupings. ``import synergy`` loads the grouping only.
"""
from synergy.grouping import Grouping, GroupingFileError, default_path, load_default

__all__ = ["Grouping", "GroupingFileError", "default_path", "load_default"]
