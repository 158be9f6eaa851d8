"""Per-environment hyperparameters as data (paper Tables A.3 and A.4), read the same way by every agent.

``agents/configs/sac.yaml`` holds the SAC settings every agent starts from; ``dynsyn.yaml`` and
``sar.yaml`` add what is specific to those agents. Each file has a ``default`` section and an
``envs`` section keyed by the registry name of a task (``MyoLegsWalk``, ``FullBodyGait``...).

The resolved configuration of agent ``A`` on env ``E`` is, later layers winning::

    sac.default, sac.envs[standard(E)], sac.envs[E], A.default, A.envs[standard(E)], A.envs[E], overrides

where ``standard(E)`` is the standard task a generalization task reuses (registry ``standard_id``).
An id that is not in the musclebench registry (a test task, a user's own env) gets the
``default`` sections only.
"""
from __future__ import annotations

import copy
import hashlib
import json
from pathlib import Path
from typing import Any

import yaml

CONFIG_DIR = Path(__file__).resolve().parent / "configs"
AGENT_FILES = {"sac": ("sac",), "dynsyn": ("sac", "dynsyn"), "sar": ("sac", "sar")}


def _read(name: str) -> dict[str, Any]:
    path = CONFIG_DIR / f"{name}.yaml"
    with open(path) as handle:
        data = yaml.safe_load(handle) or {}
    unknown = set(data) - {"default", "envs"}
    if unknown:
        raise ValueError(f"{path}: unknown top-level keys {sorted(unknown)}; expected 'default' and 'envs'")
    return data


def env_names(env_id: str) -> tuple[str | None, str | None]:
    """(registry name, registry name of its standard task), or (None, None) for an unregistered id."""
    from musclebench import registry

    try:
        entry = registry.get(env_id)
    except KeyError:
        return None, None
    standard = registry.get(entry.standard_id).name if entry.standard is not None else entry.name
    return entry.name, standard


def load_config(agent: str, env_id: str, overrides: dict[str, Any] | None = None) -> dict[str, Any]:
    """The resolved configuration of ``agent`` on ``env_id`` (see the module docstring)."""
    if agent not in AGENT_FILES:
        raise KeyError(f"unknown agent {agent!r}; known agents: {', '.join(sorted(AGENT_FILES))}")
    name, standard = env_names(env_id)
    config: dict[str, Any] = {}
    for file_name in AGENT_FILES[agent]:
        data = _read(file_name)
        config.update(copy.deepcopy(data.get("default") or {}))
        envs = data.get("envs") or {}
        for key in dict.fromkeys(k for k in (standard, name) if k is not None):
            config.update(copy.deepcopy(envs.get(key) or {}))
    if overrides:
        unknown = set(overrides) - set(config)
        if unknown:
            raise KeyError(
                f"unknown config keys for agent {agent!r}: {sorted(unknown)}; known keys: {sorted(config)}"
            )
        config.update(copy.deepcopy(overrides))
    # YAML reads 3e6 as a string unless written with a dot; integers are written out in the files.
    for key in ("buffer_size", "total_timesteps", "n_envs", "batch_size", "learning_starts", "play_timesteps"):
        if key in config and config[key] is not None:
            config[key] = int(config[key])
    return config


def config_hash(config: dict[str, Any]) -> str:
    """sha256 of the canonical JSON of a config, first 12 hex characters."""
    canonical = json.dumps(config, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(canonical.encode()).hexdigest()[:12]
