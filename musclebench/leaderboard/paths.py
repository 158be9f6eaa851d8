"""Where the boards and the docs live: the source tree's folders when running from one."""
from __future__ import annotations

import os
from pathlib import Path

from musclebench import registry

# musclebench/leaderboard/paths.py -> the repository (or site-packages) root
REPO_ROOT = Path(__file__).resolve().parents[2]


def default_boards_dir() -> Path:
    """``leaderboards/`` of the source tree when running from one, else of the working folder."""
    candidate = REPO_ROOT / "leaderboards"
    return candidate if candidate.is_dir() else Path.cwd() / "leaderboards"


def default_docs_dir() -> Path:
    candidate = REPO_ROOT / "docs"
    return candidate if candidate.is_dir() else Path.cwd() / "docs"


def board_filename(env_id: str) -> str:
    return f"{registry.get(env_id).name}.yaml"


def board_path(env_id: str, boards_dir: str | os.PathLike[str] | None = None) -> Path:
    return Path(boards_dir or default_boards_dir()) / board_filename(env_id)
