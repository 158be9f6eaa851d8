"""DynSyn's dynamical synergistic representation (paper Section 4.1, Algorithm 1), without torch.

A model's muscles are grouped by how their lengths change together while the joints are moved at
random. One module per job:

- :mod:`synergy.rollout`: the random-excitation rollout of a model (step 1);
- :mod:`synergy.similarity`: Equation 3 and its centred variant, the distance (step 2);
- :mod:`synergy.clustering`: k-medoids (FasterPAM) and the choice among its restarts (step 3);
- :mod:`synergy.parameters`: the constants and the per-model table (Table A.3);
- :mod:`synergy.generate`: the three steps end to end (``generate_sweep``: one rollout clustered
  for several numbers of groups), and the command recorded in each file;
- :mod:`synergy.store`: the grouping for any number of groups, shipped, cached per user or
  generated once (the cluster-count ablation, paper Figure 7a);
- :mod:`synergy.grouping`: :class:`Grouping`, the partition's one check, its JSON file, the
  shipped groupings (``synergy/groupings/<model>.json``) and the seeded random partition of the
  random-grouping ablation (``random_groups``, paper Figure 7b);
- :mod:`synergy.analysis` and :mod:`synergy.figures`: stability, convergence, cluster count;
- :mod:`synergy.cli`: ``python -m synergy generate|sweep|analyze`` (also ``python -m agents.dynsyn``).

It may import numpy, scipy, MuJoCo, kmedoids and musclebench, never torch or the agents; the
DynSyn learner (agents/) consumes its groupings. ``import synergy`` loads the grouping only.
"""
from synergy.grouping import Grouping, GroupingFileError, default_path, load_default

__all__ = ["Grouping", "GroupingFileError", "default_path", "load_default"]
