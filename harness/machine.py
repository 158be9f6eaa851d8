"""Where a run ran: the facts that explain its numbers (machine, compiled model).

The harness knows no learning framework: what the agents' framework adds (torch version and
threads, the CPU's bf16 capability that decides ``precision: auto``) comes from the agent
source's ``runtime_facts()``, and how an agent trains (precision, overlap, sampler workers) from
its ``training_mode(name, agent)`` (``harness/sources.py``).
"""
from __future__ import annotations

import os
import platform
import socket
from pathlib import Path
from typing import Any

import numpy as np

from harness.sources import AgentSource


def model_sha256(env: Any) -> str:
    """sha256 of an env's compiled MjModel as MJB bytes (``mujoco.mj_saveModel``)."""
    import hashlib

    import mujoco

    model = env.unwrapped.model
    buffer = np.zeros(mujoco.mj_sizeModel(model), dtype=np.uint8)
    mujoco.mj_saveModel(model, None, buffer)
    return hashlib.sha256(buffer.tobytes()).hexdigest()


def hardware(source: AgentSource) -> dict[str, Any]:
    """Where this process runs: the facts that explain a throughput number.

    ``source``: the agent source; its ``runtime_facts()`` adds what the agents' framework knows (musclebench's agents: torch version and threads, GPU, the CPU's bf16
    capability that decides ``precision: auto`` and that bf16 results depend on).
    """
    info: dict[str, Any] = {
        "node": socket.gethostname(),
        "platform": platform.platform(),
        "python": platform.python_version(),
        "cpu": _cpu_model(),
        "logical_cores": os.cpu_count(),
    }
    try:
        pages, page_size = os.sysconf("SC_PHYS_PAGES"), os.sysconf("SC_PAGE_SIZE")
        info["memory_gib"] = round(pages * page_size / 2**30, 1)
    except (ValueError, OSError, AttributeError):
        pass
    info.update(source.runtime_facts())
    return info


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()
