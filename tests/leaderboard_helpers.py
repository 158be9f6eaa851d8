"""Result entries and board files for the leaderboard tests (test_leaderboard_validate.py,
test_leaderboard_render.py, test_leaderboard_boards.py, test_trust_leaderboard.py) and the
reference-result scripts (test_results_report.py, test_publish_result.py)."""
from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from musclebench.leaderboard import validate_entry, validate_paths

ENV = "musclebench/MyoLegsWalk-v0"
REPO_ROOT = Path(__file__).resolve().parents[1]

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


def reference_entry(agent, per_seed_curve, steps_of, play_steps=0, success=(0.2, 0.4, 0.6),
                    env="musclebench/MyoHandReorient100-v0"):
    """A valid schema-2 entry from each point's per-seed scores."""
    curve = [{"step": s, "mean": float(np.mean(v)), "std": float(np.std(v)), "per_seed": list(v)}
             for s, v in zip(steps_of, per_seed_curve)]
    finals = list(per_seed_curve[-1])
    protocol = {"eval_every": steps_of[1] - steps_of[0], "eval_episodes": 2, "eval_seeds": [10000, 10001],
                "n_envs": 80, "deterministic": True, "backend": "local"}
    if play_steps:
        protocol["play_steps"] = play_steps
    entry = {
        "schema_version": 2, "agent": agent, "agent_config_hash": "0123456789ab", "env": env,
        "musclebench_version": "0.1.0", "git_commit": "a" * 40, "steps": steps_of[-1], "seeds": [0, 1, 2],
        "final_returns": finals, "mean": float(np.mean(finals)), "std": float(np.std(finals)), "curve": curve,
        "task_metrics": {"success_rate": {"mean": float(np.mean(success)), "std": float(np.std(success)),
                                          "per_seed": list(success)}},
        "protocol": protocol, "steps_per_second": 1000.0, "wall_seconds": 10.0, "hardware": {"cpu": "x"},
        "date": "2026-01-02T03:04:05+00:00", "assets": {"model": "myohand"},
    }
    assert validate_entry(entry) == []
    return entry


def write(path: Path, data) -> Path:
    path.write_text(data if isinstance(data, str) else yaml.safe_dump(data, sort_keys=False))
    return path


def board(path: Path, *entries) -> Path:
    return write(path, {"env": ENV, "entries": list(entries)})


def problems_of(path: Path) -> str:
    return "\n".join(str(p) for p in validate_paths([path]))


def recorded(entry, **config_changes):
    """``entry`` as schema version 3 writes it: with its env's configuration (the default, with
    ``config_changes``) and that configuration's hash beside the model's."""
    from musclebench.envs.base import config_sha256, default_task_config

    config = {**default_task_config(entry["env"]), **config_changes}
    curve = [dict(point) for point in entry["curve"]]
    for point in curve:  # each seed's score, as version 2 has them (two seeds)
        point.setdefault("per_seed", [point["mean"] - point["std"], point["mean"] + point["std"]])
    curve[-1].update(mean=entry["mean"], std=entry["std"], per_seed=list(entry["final_returns"]))
    return {**entry, "schema_version": 3, "curve": curve, "env_config": config,
            "assets": {**entry["assets"], "env_config_sha256": config_sha256(config)}}


def make_v2_entry(**changes):
    """A version-2 entry: per-seed scores at every point, task metrics, a play phase."""
    entry = make_entry(
        schema_version=2,
        steps=4000,
        curve=[{"step": 0, "mean": 3.0, "std": 1.0, "per_seed": [2.0, 4.0]},
               {"step": 2000, "mean": 5.0, "std": 0.0, "per_seed": [5.0, 5.0],
                "metrics": {"fall_rate": [1.0, 0.5]}},
               {"step": 4000, "mean": 12.0, "std": 2.0, "per_seed": [10.0, 14.0],
                "metrics": {"fall_rate": [0.0, 0.5]}}],
        task_metrics={"fall_rate": {"mean": 0.25, "std": 0.25, "per_seed": [0.0, 0.5]}},
        protocol={"eval_every": 2000, "eval_episodes": 2, "eval_seeds": [10000, 10001], "n_envs": 4,
                  "deterministic": True, "backend": "local", "play_steps": 2000})
    entry.update(changes)
    return entry
