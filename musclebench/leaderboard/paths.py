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


def shipped_boards_dir() -> Path | None:
    """``leaderboards/`` of the source tree: the boards the project ships (None in an installed
    package, where every boards folder is the user's own)."""
    candidate = REPO_ROOT / "leaderboards"
    return candidate if candidate.is_dir() else None


def is_shipped_boards_dir(path: str | os.PathLike[str]) -> bool:
    """Whether ``path`` is the shipped boards folder (where ``MIN_BOARD_STEPS`` applies)."""
    shipped = shipped_boards_dir()
    try:
        return shipped is not None and Path(path).resolve() == shipped.resolve()
    except OSError:
        return False


def default_docs_dir() -> Path:
    candidate = REPO_ROOT / "docs"
    return candidate if candidate.is_dir() else Path.cwd() / "docs"


def board_filename(env_id: str) -> str:
    return f"{registry.get(env_id).name}.yaml"


def board_path(env_id: str, boards_dir: str | os.PathLike[str] | None = None) -> Path:
    return Path(boards_dir or default_boards_dir()) / board_filename(env_id)
