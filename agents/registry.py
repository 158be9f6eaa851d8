"""The reference agents by name (the interface: docs/agent_api.md)."""
from __future__ import annotations

from pathlib import Path

from agents.base import Agent
from agents.dynsyn_sac import DynSynAgent
from agents.sac import SACAgent
from agents.sar import SARAgent

AGENTS: dict[str, type[Agent]] = {"sac": SACAgent, "dynsyn": DynSynAgent, "sar": SARAgent}


def agent_class(name: str) -> type[Agent]:
    """The class of agent ``name``; ``KeyError`` naming the known agents."""
    if name not in AGENTS:
        raise KeyError(f"unknown agent {name!r}; known agents: {', '.join(AGENTS)}")
    return AGENTS[name]


def runtime_facts() -> dict:
    """What the agents' framework knows about this machine, for result entries: torch's version
    and threads, the GPU, and the CPU's bf16 capability (what decides ``precision: auto`` and
    what bf16 results depend on)."""
    import torch

    from agents.precision import cpu_info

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


def make_agent(
    name: str,
    env_id: str,
    *,
    seed: int = 0,
    config_overrides: dict | None = None,
    n_envs: int | None = None,
    log_dir: str | Path | None = None,
    verbose: int = 0,
) -> Agent:
    """Build agent ``name`` ("sac", "dynsyn", "sar") for ``env_id`` with its Table A.3/A.4 config."""
    if name not in AGENTS:
        raise KeyError(f"unknown agent {name!r}; known agents: {', '.join(AGENTS)}")
    return AGENTS[name](
        env_id, seed=seed, config_overrides=config_overrides, n_envs=n_envs, log_dir=log_dir, verbose=verbose
    )
