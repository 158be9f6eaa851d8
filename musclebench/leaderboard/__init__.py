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
    python -m musclebench.leaderboard --boards DIR submit RESULT.yaml   # a boards folder of your own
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

The shipped boards (``leaderboards/`` of the source tree) take no entry under
:data:`MIN_BOARD_STEPS` steps per seed (``validate`` and ``submit`` refuse it); a boards folder of
one's own (``--boards DIR``) takes any budget. Every entry of schema version 3 records its env's
configuration with its hash (``env_config``, ``assets.env_config_sha256``), which ``validate``
recomputes; a board ranks together only entries on the env's default configuration.
"""
from __future__ import annotations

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
from musclebench.leaderboard.paths import (
    REPO_ROOT,
    board_filename,
    board_path,
    default_boards_dir,
    default_docs_dir,
    is_shipped_boards_dir,
    shipped_boards_dir,
)
from musclebench.leaderboard.render import (
    METRIC_LABELS,
    UNVERIFIED_MARK,
    asset_groups,
    budget_groups,
    config_groups,
    render,
)
from musclebench.leaderboard.schema import (
    ENV_CONFIG_VERSION,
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
    board_label,
    describe_entry,
    entry_identity,
    entry_label,
    env_config_hash,
    env_config_status,
    unverified_assets,
)
from musclebench.leaderboard.validate import short_run_problem, validate_entry, validate_paths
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
    "ENV_CONFIG_VERSION",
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
    "UNVERIFIED_MARK",
    "Field",
    "Problem",
    "ValidationError",
    "agent_color",
    "asset_groups",
    "board_label",
    "board_filename",
    "board_path",
    "budget_groups",
    "config_groups",
    "default_boards_dir",
    "default_docs_dir",
    "describe_entry",
    "dump_yaml",
    "entry_identity",
    "entry_label",
    "entry_series",
    "env_config_hash",
    "env_config_status",
    "line_styles",
    "init_boards",
    "is_shipped_boards_dir",
    "load_yaml",
    "main",
    "plot_learning_curves",
    "render",
    "shipped_boards_dir",
    "short_run_problem",
    "submit",
    "unverified_assets",
    "validate_entry",
    "validate_paths",
    "write_yaml_atomic",
]
