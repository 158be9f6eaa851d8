"""Result entries for the leaderboard tests (test_leaderboard.py, test_trust_leaderboard.py)."""
from __future__ import annotations

import copy
from typing import Any

ENV = "musclebench/MyoLegsWalk-v0"

# The required fields only, schema version 1 (still read: the boards before per-seed curves).
_MINIMAL: dict[str, Any] = {
    "schema_version": 1,
    "agent": "sac",
    "agent_config_hash": "0123456789ab",
    "env": ENV,
    "musclebench_version": "0.1.0",
    "git_commit": "f" * 40,
    "steps": 2000,
    "seeds": [0, 1],
    "final_returns": [10.0, 14.0],
    "mean": 12.0,
    "std": 2.0,
    "curve": [{"step": 2000, "mean": 12.0, "std": 2.0}],
    "protocol": {"eval_every": 1000, "eval_episodes": 2, "eval_seeds": [10000, 10001]},
    "steps_per_second": 120.5,
    "wall_seconds": 33.0,
    "hardware": {"cpu": "test cpu"},
    "date": "2026-01-02T03:04:05+00:00",
    "assets": {"model": "myolegs"},
}
# What the harness also writes: the dirty flag, a first evaluation point, the full protocol.
_FULL: dict[str, Any] = {
    **_MINIMAL,
    "git_dirty": False,
    "curve": [{"step": 0, "mean": 3.0, "std": 1.0}, {"step": 2000, "mean": 12.0, "std": 2.0}],
    "protocol": {**_MINIMAL["protocol"], "n_envs": 4, "deterministic": True, "backend": "local"},
    "hardware": {"cpu": "test cpu", "logical_cores": 2},
}
# The field order of the YAML the tests write (the order the harness writes).
_ORDER = ["schema_version", "agent", "agent_config_hash", "env", "musclebench_version", "git_commit", "git_dirty",
          "steps", "seeds", "final_returns", "mean", "std", "curve", "protocol", "steps_per_second", "wall_seconds",
          "hardware", "date", "assets"]


def make_entry(*, minimal: bool = False, **changes: Any) -> dict[str, Any]:
    """A valid result entry (a fresh copy) with ``changes`` applied; ``minimal``: required
    fields only, each as short as it can be (the hostile-input tests edit its YAML text)."""
    base = _MINIMAL if minimal else _FULL
    entry = {key: copy.deepcopy(base[key]) for key in _ORDER if key in base}
    entry.update(changes)
    return entry
