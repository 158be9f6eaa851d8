"""Where a run ran: the facts that explain its numbers (machine, compiled model).

The harness knows no learning framework: what the agents' framework adds (torch version and
threads, the CPU's bf16 capability that decides ``precision: auto``) comes from the agent
source's ``runtime_facts()``, and how an agent trains (precision, overlap, sampler workers) from
its ``training_mode(name, agent)`` (``harness/sources.py``).
"""
from __future__ import annotations

import functools
import os
import platform
import socket
import subprocess
from pathlib import Path
from typing import Any

import numpy as np

from harness.sources import AgentSource


REPO_ROOT = Path(__file__).resolve().parents[1]
_CODE_PATHS = ("musclebench", "synergy", "agents", "harness", "assets", "pyproject.toml", "setup.py")

@functools.cache
def git_state() -> tuple[str, bool]:
    """(commit, dirty) of the source tree the harness runs from; ("unknown", False) outside git.

    Dirty means uncommitted changes (untracked files included) under the code paths, not in
    result folders that may sit inside the checkout.
    """
    def git(*args: str) -> str:
        return subprocess.run(["git", "-C", str(REPO_ROOT), *args], capture_output=True, text=True,
                              check=True, timeout=30).stdout.strip()

    try:
        commit = git("rev-parse", "HEAD")
        dirty = bool(git("status", "--porcelain", "--", *_CODE_PATHS))
    except (OSError, subprocess.SubprocessError):
        return "unknown", False
    return commit, dirty


def code_identity() -> dict[str, Any]:
    """The code a seed is trained with, as its ``progress.json`` keeps it (``code``): the git
    commit and dirty flag of :func:`git_state` and musclebench's version (what names the code
    where it is installed from a wheel, outside git)."""
    import musclebench

    commit, dirty = git_state()
    return {"git_commit": commit, "git_dirty": dirty, "musclebench_version": musclebench.__version__}


def other_code(saved: Any, now: dict[str, Any]) -> str | None:
    """How the code ``now`` differs from the ``saved`` :func:`code_identity` of a seed's progress,
    in words, or None when it is the same code (the same commit; or, where either commit is
    unknown, the same version). A record without one (a seed started before it was kept) says
    nothing and is None."""
    if not isinstance(saved, dict):
        return None
    commits = saved.get("git_commit"), now.get("git_commit")
    if "unknown" not in commits and None not in commits:
        return None if commits[0] == commits[1] else f"commit {str(commits[0])[:12]}, this code is at {commits[1][:12]}"
    versions = saved.get("musclebench_version"), now.get("musclebench_version")
    return None if versions[0] == versions[1] else f"musclebench {versions[0]}, this code is {versions[1]}"


def resume_refusal(saved: Any, seed: str, otherwise: str) -> str | None:
    """The one-line refusal of a resume of ``seed`` (words naming it: "seed 0 of sac on ENV in
    DIR") whose ``progress.json`` keeps the code identity ``saved``, with this code; None when
    :func:`other_code` finds it the same code. ``otherwise`` is the second way out ("choose
    another --out"). The runner asks it before anything runs, the protocol per seed (which also
    covers a seed run in a Ray task): one message, so the two never drift apart."""
    changed = other_code(saved, code_identity())
    if changed is None:
        return None
    commit = saved.get("git_commit") if isinstance(saved.get("git_commit"), str) else None
    target = commit[:12] if commit and commit != "unknown" else "<commit>"
    return (f"{seed} was trained at {changed}: resume it with the code that trained it (git worktree add "
            f"--detach DIR {target}, then run from DIR), or {otherwise}")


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
        "cpu": cpu_model(),
        "logical_cores": os.cpu_count(),
    }
    try:
        pages, page_size = os.sysconf("SC_PHYS_PAGES"), os.sysconf("SC_PAGE_SIZE")
        info["memory_gib"] = round(pages * page_size / 2**30, 1)
    except (ValueError, OSError, AttributeError):
        pass
    info.update(source.runtime_facts())
    return info


def cpu_model() -> str:
    """This machine's CPU model name, as every record of the harness writes it (``hardware.cpu``)."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()
