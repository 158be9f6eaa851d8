"""Data shipped with musclebench (installed as the package ``musclebench_assets``).

- ``upstream.json``: the pinned third-party files (repository, commit, size, SHA-256, git blob id)
  that :mod:`musclebench.assets` downloads and verifies.

The DynSyn muscle groupings ship with the code that makes them, in ``synergy/groupings/``.
"""
