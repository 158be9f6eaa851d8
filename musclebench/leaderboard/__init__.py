"""Leaderboards: the schema of a result entry, validation, submission and rendering.

One file per environment id, ``leaderboards/<Name>.yaml`` (``Name`` as in the registry,
e.g. ``MyoLegsWalk``)::

    env: musclebench/MyoLegsWalk-v0
    entries: [...]          # result entries, the schema in musclebench.leaderboard.schema

A result entry is what ``python -m agents.evaluate`` writes for one (agent, environment) pair.
The harness imports the schema from here; this package imports nothing from ``agents`` or
``harness`` and needs neither torch nor stable-baselines3 (matplotlib only for rendering).

Command line::

    python -m musclebench.leaderboard validate [PATH ...]    # boards, result entries, lists of entries
    python -m musclebench.leaderboard submit RESULT.yaml     # validate, merge into the boards, all or nothing
    python -m musclebench.leaderboard render                 # docs/leaderboards.md + figures
    python -m musclebench.leaderboard init                   # one empty board per registry id

Modules, one job each:

============  =================================================================================
schema        the entry's fields and limits, :class:`Problem`, :class:`ValidationError`, identity
yamlio        bounded YAML reading (:func:`load_yaml`), plain YAML writing (:func:`dump_yaml`)
validate      every problem of boards and result files (:func:`validate_paths`)
boards        board files, :func:`init_boards`, :func:`submit` under the boards lock
figures       learning-curve figures, one stable colour per agent (:func:`agent_color`)
render        ``docs/leaderboards.md`` (:func:`render`)
paths         where the boards and docs folders are
cli           ``python -m musclebench.leaderboard``
============  =================================================================================

Files are read within limits (:data:`MAX_FILE_BYTES`, :data:`MAX_NODES` after alias expansion,
:data:`MAX_DEPTH`, scalar lengths, number magnitudes) and every failure is one line naming the
file, the entry (numbered from 1 in file order) and the field; agent names, hashes, commits and
versions are restricted to safe character sets, free text to printable characters, and what is
rendered is escaped. The trust model of the whole project is in ``docs/trust.md``.
"""
from __future__ import annotations

from musclebench.assets import asset_tree_digest
from musclebench.fileio import write_text_atomic  # re-exported for the harness, until it imports fileio
from musclebench.leaderboard.boards import LOCK_NAME, init_boards, submit
from musclebench.leaderboard.cli import main
from musclebench.leaderboard.figures import (
    AGENT_COLORS,
    AGENT_PALETTE,
    agent_color,
    entry_series,
    line_styles,
    plot_learning_curves,
)
from musclebench.leaderboard.paths import REPO_ROOT, board_filename, board_path, default_boards_dir, default_docs_dir
from musclebench.leaderboard.render import METRIC_LABELS, _md, budget_groups, render  # noqa: F401 (_md: tests)
from musclebench.leaderboard.schema import (
    FIELDS,
    MAX_ABS_NUMBER,
    MAX_NOTES_CHARS,
    MAX_STEPS,
    MAX_STRING_CHARS,
    MAX_VARIANT_CHARS,
    MIN_BOARD_STEPS,
    READABLE_SCHEMA_VERSIONS,
    SCHEMA_VERSION,
    Field,
    Problem,
    ValidationError,
    describe_entry,
    entry_identity,
    entry_label,
)
from musclebench.leaderboard.validate import validate_entry, validate_paths
from musclebench.leaderboard.yamlio import (
    MAX_DEPTH,
    MAX_FILE_BYTES,
    MAX_FLOAT_CHARS,
    MAX_INT_CHARS,
    MAX_NODES,
    MAX_SCALAR_CHARS,
    dump_yaml,
    load_yaml,
    write_yaml_atomic,
)

__all__ = [
    "AGENT_COLORS",
    "AGENT_PALETTE",
    "FIELDS",
    "LOCK_NAME",
    "MAX_ABS_NUMBER",
    "MAX_DEPTH",
    "MAX_FILE_BYTES",
    "MAX_FLOAT_CHARS",
    "MAX_INT_CHARS",
    "MAX_NODES",
    "MAX_NOTES_CHARS",
    "MAX_SCALAR_CHARS",
    "MAX_STEPS",
    "MAX_STRING_CHARS",
    "MAX_VARIANT_CHARS",
    "METRIC_LABELS",
    "MIN_BOARD_STEPS",
    "READABLE_SCHEMA_VERSIONS",
    "REPO_ROOT",
    "SCHEMA_VERSION",
    "Field",
    "Problem",
    "ValidationError",
    "agent_color",
    "asset_tree_digest",
    "board_filename",
    "board_path",
    "budget_groups",
    "default_boards_dir",
    "default_docs_dir",
    "describe_entry",
    "dump_yaml",
    "entry_identity",
    "entry_label",
    "entry_series",
    "line_styles",
    "init_boards",
    "load_yaml",
    "main",
    "plot_learning_curves",
    "render",
    "submit",
    "validate_entry",
    "validate_paths",
    "write_text_atomic",
    "write_yaml_atomic",
]
