"""DynSyn-SAC (paper Section 4): the learner, in one place.

- :mod:`agents.dynsyn.policy`: the actor with the group-action and weight heads.
- :mod:`agents.dynsyn.agent`: :class:`DynSynAgent`, its typed config and the weight-bound schedule.
- ``python -m agents.dynsyn generate|analyze``: the representation's command line, which lives
  with the representation (Algorithm 1) in the torch-free package :mod:`synergy`
  (``python -m synergy``).

Nothing is imported here so that ``python -m agents.dynsyn`` loads no torch.
"""
