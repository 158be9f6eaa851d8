"""DynSyn (paper, Section 4): the dynamical synergistic representation and the DynSyn agent.

- :mod:`agents.dynsyn.representation`: Algorithm 1, the muscle grouping generated from a
  model's dynamics (``python -m agents.dynsyn generate``).
- :mod:`agents.dynsyn.analysis`: stability, convergence and cluster-count figures
  (``python -m agents.dynsyn analyze``).
- :mod:`agents.dynsyn.policy`: the actor with the group-action and weight heads.

Nothing is imported here so that each part loads only what it needs.
"""
