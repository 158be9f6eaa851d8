"""The reference agents by name (the interface: docs/agent_api.md).

Each agent class declares its name, config files and typed config once (``Agent.name``,
``config_files``, ``config_class``); adding an agent is its class, its YAML under
``agents/configs/`` and its line in :data:`AGENT_CLASSES`.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

from agents.common.agent import Agent
from agents.common.config import SACConfig
from agents.deprl import DepRLAgent
from agents.dynsyn.agent import DynSynAgent
from agents.sac import SACAgent
from agents.sar import SARAgent

AGENT_CLASSES: tuple[type[Agent], ...] = (SACAgent, DynSynAgent, SARAgent, DepRLAgent)
AGENTS: dict[str, type[Agent]] = {cls.name: cls for cls in AGENT_CLASSES}


def agent_class(name: str) -> type[Agent]:
    """The class of agent ``name``; ``KeyError`` naming the known agents."""
    if name not in AGENTS:
        raise KeyError(f"unknown agent {name!r}; known agents: {', '.join(AGENTS)}")
    return AGENTS[name]


def load_config(name: str, env_id: str, overrides: dict | None = None) -> SACConfig:
    """The checked config of agent ``name`` on ``env_id`` (``Agent.load_config``)."""
    return agent_class(name).load_config(env_id, overrides)


def load_agent(directory: str | Path, *, policy_only: bool = False) -> Agent:
    """The agent of any reference agent's checkpoint, by the name its manifest records
    (``policy_only``: to play its policy only, see ``Agent.load_checkpoint``)."""
    from agents.common.checkpoint.store import checkpoint_agent

    name = checkpoint_agent(Path(directory), policy_only=policy_only)
    return agent_class(name).load_checkpoint(directory, policy_only=policy_only)


def runtime_facts() -> dict:
    """What the agents' framework knows about this machine, for result entries: torch's version
    and threads, the GPU, and the CPU's bf16 capability (what decides ``precision: auto`` and
    what bf16 results depend on)."""
    import torch

    from agents.common.precision import cpu_info

    cpu = cpu_info()
    return {
        "torch": torch.__version__,
        "torch_threads": torch.get_num_threads(),
        "gpu": torch.cuda.get_device_name(0) if torch.cuda.is_available() else None,
        "cpu_arch": cpu["arch"],
        "cpu_bf16_native": cpu["bf16_native"],
        "cpu_bf16_flags": list(cpu["bf16_flags"]),
        "torch_cpu_capability": cpu["torch_capability"],
    }


def make_agent(name: str, env_id: str, **options: Any) -> Agent:
    """Build agent ``name`` ("sac", "dynsyn", "sar", "deprl") for ``env_id`` with its Table A.3/A.4 config.

    ``options`` are those of :class:`agents.common.agent.Agent`: ``seed``, ``config_overrides``,
    ``n_envs``, ``log_dir``, ``verbose``, ``training`` (a run's training mode, kept on this machine).
    """
    return agent_class(name)(env_id, **options)
