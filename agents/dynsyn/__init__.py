"""DynSyn (paper, Section 4): the DynSyn agent's actor.

- :mod:`agents.dynsyn.policy`: the actor with the group-action and weight heads.
- ``python -m agents.dynsyn generate|analyze``: the representation's command line, which lives
  with the representation in the torch-free package :mod:`synergy` (``python -m synergy``).

Nothing is imported here so that each part loads only what it needs.
"""
