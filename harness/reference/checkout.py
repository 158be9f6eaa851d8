"""The checkout whose code a reference run executes: its commit, and a child process that imports it.

``ROOT`` is the repository root of the running code, the checkout that holds this ``harness``
package: run as ``python -m harness.reference.set`` from a worktree, the current folder comes
first on ``sys.path``, so that is the worktree's code, never another checkout's editable install.
The children are started with ``PYTHONPATH=ROOT`` (:func:`child_env`) so that they import the same
code, and the set checks that they do (:func:`imported_roots`) and that every entry records the
checkout's commit. Shared by ``harness.reference.set`` and ``harness.reference.rerun``.
"""
from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]  # harness/reference/checkout.py -> the repository root
CODE_PATHS = ("musclebench", "synergy", "agents", "harness", "assets", "pyproject.toml", "setup.py")


class RequestError(Exception):
    """The set cannot start as asked (the message names the fix)."""


def git(root: Path, *args: str) -> str:
    return subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True, check=True,
                          timeout=60).stdout.strip()


def source_commit(root: Path = ROOT, *, allow_dirty: bool = False) -> str:
    """HEAD of ``root``; refuses uncommitted changes to the code unless ``allow_dirty``."""
    try:
        commit = git(root, "rev-parse", "HEAD")
        dirty = git(root, "status", "--porcelain", "--", *CODE_PATHS)
    except (OSError, subprocess.SubprocessError) as exc:
        raise RequestError(f"{root} is not a git checkout ({exc}); run the set from a git worktree of main") from None
    if dirty and not allow_dirty:
        first = dirty.splitlines()[0]
        raise RequestError(f"{root} has uncommitted changes to the code ({first} ...); run the set from a clean "
                           "worktree at a fixed commit (git worktree add --detach DIR COMMIT), or pass --allow-dirty")
    return commit


def imported_roots(root: Path, python: str) -> dict[str, str]:
    """Where a child process started like the runs imports the project's packages and its shipped data from."""
    code = ("import json, agents, harness, musclebench, synergy; from musclebench.assets.resolve import shipped_data_dir; "
            "roots = {m.__name__: m.__file__ for m in (agents, harness, musclebench, synergy)}; "
            "roots['shipped data'] = str(shipped_data_dir()); print(json.dumps(roots))")
    out = subprocess.run([python, "-c", code], cwd=root, env=child_env(root), capture_output=True, text=True,
                         timeout=300)
    if out.returncode != 0:
        raise RequestError(f"{python} cannot import the project's packages in {root}: "
                           f"{out.stderr.strip().splitlines()[-1] if out.stderr.strip() else out.returncode}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def child_env(root: Path) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(root), *filter(None, [env.get("PYTHONPATH")])])
    return env
