"""The boards: one ``<Name>.yaml`` per registry id, created empty by :func:`init_boards`,
extended only by :func:`submit` (validate, check for repeats, write all or nothing) under one
lock per boards folder. The shipped boards (``leaderboards/`` of the source tree) take no entry
under ``MIN_BOARD_STEPS`` steps per seed; a boards folder of the user's own (``--boards``) takes any."""
from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

from musclebench import registry
from musclebench.fileio import LockRefused, exclusive_lock, write_all_atomic
from musclebench.leaderboard.paths import board_path, default_boards_dir, is_shipped_boards_dir
from musclebench.leaderboard.schema import Problem, ValidationError, describe_entry, entry_identity
from musclebench.leaderboard.validate import _check_entries, _entries_of, short_run_problem
from musclebench.leaderboard.yamlio import dump_yaml, load_yaml, write_yaml_atomic


def init_boards(boards_dir: str | os.PathLike[str] | None = None) -> list[Path]:
    """Create ``<Name>.yaml`` with ``entries: []`` for every registry id that has none."""
    created = []
    for entry in registry.entries():
        path = board_path(entry.id, boards_dir)
        if not path.exists():
            write_yaml_atomic(path, {"env": entry.id, "entries": []})
            created.append(path)
    return created


LOCK_NAME = ".submit.lock"


@contextlib.contextmanager
def _boards_lock(boards_dir: Path) -> Iterator[None]:
    """Exclusive lock over every board of a folder, on a lock file that is never deleted.

    Deleting a lock file after release lets a waiting process lock the old, unlinked file while
    a newcomer locks a fresh one: both then rewrite the board and one update is lost. The file
    ``<boards>/.submit.lock`` stays (git-ignored; it names the process holding it).

    Blocking: the holder only reads, checks and rewrites boards, a bounded amount of work
    (every file is at most ``MAX_FILE_BYTES``), and the kernel wakes the next waiter at once.
    """
    path = Path(boards_dir) / LOCK_NAME
    with contextlib.ExitStack() as held:
        try:
            held.enter_context(exclusive_lock(path))
        except LockRefused as exc:  # a planted link: refused, its target untouched
            raise ValidationError([Problem(str(path), None, None, f"not used: {exc}")]) from None
        yield


def _read_board(path: Path, env_id: str) -> tuple[dict[str, Any], list[Problem]]:
    """A board as ``{env, entries}`` (empty when the file does not exist) and its problems."""
    if not path.exists():
        return {"env": env_id, "entries": []}, []
    try:
        data = load_yaml(path)
    except ValidationError as exc:
        return {}, list(exc.problems)
    problems = _check_entries(data, str(path), {}, shipped=is_shipped_boards_dir(path.parent))
    if not problems and not (isinstance(data, Mapping) and "entries" in data):
        problems.append(Problem(str(path), None, None, "is not a board (expected a mapping with env and entries)"))
    if problems:
        return {}, problems
    return {"env": data["env"], "entries": list(data.get("entries") or [])}, []


def submit(result_path: str | os.PathLike[str], boards_dir: str | os.PathLike[str] | None = None) -> Path:
    """Validate a result file and merge its entries into their boards, all or nothing.

    The file may hold one entry, a list of entries, or a board (what ``validate`` accepts).
    Every entry is validated and checked against the current boards before anything is
    written; then each board is written to a temporary file and all are moved into place, while
    one lock on the boards folder keeps concurrent submits from losing each other's entries.

    Returns:
        The board of the last entry.

    Raises:
        ValidationError: an entry is invalid, repeats another, is already on its board, trained
            fewer than ``MIN_BOARD_STEPS`` steps per seed for a shipped board, or a board it goes
            to is invalid. No board is changed then.
    """
    result_path = str(result_path)
    boards_dir = Path(boards_dir or default_boards_dir())
    data = load_yaml(result_path)
    seen: dict[tuple, str] = {}
    problems = _check_entries(data, result_path, seen)
    if problems:
        raise ValidationError(problems)
    _, entries, _ = _entries_of(data, result_path)
    numbered = len(entries) > 1
    if is_shipped_boards_dir(boards_dir):
        problems = [p for index, entry in enumerate(entries, 1)
                    if (p := short_run_problem(entry, result_path, describe_entry(entry, index if numbered else None)))]
        if problems:
            raise ValidationError(problems)
    by_board: dict[Path, tuple[str, list[tuple[int, dict[str, Any]]]]] = {}
    for index, entry in enumerate(entries, 1):
        env_id = registry.get(entry["env"]).id
        path = board_path(env_id, boards_dir)
        by_board.setdefault(path, (env_id, []))[1].append((index, dict(entry, env=env_id)))
    with _boards_lock(boards_dir):
        updated: dict[Path, dict[str, Any]] = {}
        for path, (env_id, new) in by_board.items():
            board, board_problems = _read_board(path, env_id)
            problems += board_problems
            if board_problems:
                continue
            on_board = {entry_identity(e): i for i, e in enumerate(board["entries"], 1)}
            for index, entry in new:
                if entry_identity(entry) in on_board:
                    problems.append(Problem(result_path, describe_entry(entry, index if numbered else None), None,
                                            f"already on the board {path} as entry {on_board[entry_identity(entry)]}"))
            board["entries"] += [entry for _, entry in new]
            updated[path] = board
        if problems:
            raise ValidationError(problems)
        write_all_atomic({path: dump_yaml(board) for path, board in updated.items()})
    return list(by_board)[-1]
