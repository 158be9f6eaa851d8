"""Leaderboards: the schema of a result entry, validation, submission and rendering.

One file per environment id, ``leaderboards/<Name>.yaml`` (``Name`` as in the registry,
e.g. ``MyoLegsWalk``)::

    env: musclebench/MyoLegsWalk-v0
    entries: [...]          # result entries, the schema below

A result entry is what ``python -m agents.evaluate`` writes for one (agent, environment) pair.
The harness imports the schema from here; this module imports nothing from ``agents`` and
needs neither torch nor stable-baselines3 (matplotlib only for :func:`render`).

Command line::

    python -m musclebench.leaderboard validate [PATH ...]    # boards, result entries, lists of entries
    python -m musclebench.leaderboard submit RESULT.yaml     # validate, merge into the boards, all or nothing
    python -m musclebench.leaderboard render                 # docs/leaderboards.md + figures
    python -m musclebench.leaderboard init                   # one empty board per registry id

Entry fields (``required`` unless marked optional):

======================  ==========================================================================
field                   meaning
======================  ==========================================================================
schema_version          int: :data:`SCHEMA_VERSION` (2) is written; 1 is still read (no per-seed
                        curve, no task metrics: the boards written before version 2)
agent                   agent name (``sac``, ``dynsyn``, ``sar``...)
agent_config_hash       first 12 hex chars of sha256 of the agent's canonical JSON config
agent_config            optional; the resolved config itself
env                     a registry id, ``musclebench/<Name>-v0``
musclebench_version     the installed package version
git_commit              commit of the code that ran; ``git_dirty`` (optional bool) says whether
                        the working tree had uncommitted changes
steps                   training budget per seed, environment steps summed over parallel envs
seeds                   training seeds, at least one, no repeats
final_returns           per seed (same order as ``seeds``): mean return of the final evaluation
mean, std               mean and population SD (ddof=0) of ``final_returns``
curve                   list of ``{step, mean, std, per_seed, metrics}``: evaluation points, mean
                        and SD across seeds; version 2: ``per_seed`` is each seed's score (same
                        order as ``seeds``; the last point's equals ``final_returns``) and the
                        optional ``metrics`` maps a task metric to its per-seed values
task_metrics            optional (version 2): task metric -> ``{mean, std, per_seed}`` at the final
                        evaluation (``agents/harness/metrics.py``: success_rate, drop_rate,
                        forward_velocity, distance, fall_rate)
protocol                ``{eval_every, eval_episodes, eval_seeds, n_envs, deterministic, backend}``;
                        optional ``play_steps``: steps of a play phase before the agent's training
                        phase (SAR, Table A.3), where its curve starts in figures
steps_per_second        training throughput of one seed: env steps / seconds inside ``learn``,
                        averaged over seeds
wall_seconds            wall-clock seconds spent on the seeds (setup, training, evaluation,
                        checkpoints), summed over seeds and over resumed sessions
hardware                mapping: cpu, cores, memory, gpu, platform, python, torch...
date                    ISO 8601 date and time the entry was written
assets                  mapping: provenance of the model files (see ``docs/harness.md``)
notes                   optional free text (e.g. "harness smoke budget, not a paper result")
======================  ==========================================================================

Two entries are the same result (a duplicate) when their :func:`entry_identity` agrees:
``(agent, agent_config_hash, env, steps, sorted seeds, git_commit)``.

Files are read within limits (:data:`MAX_FILE_BYTES`, :data:`MAX_NODES` after alias expansion,
:data:`MAX_DEPTH`, scalar lengths, number magnitudes) and every failure is one line naming the
file, the entry (numbered from 1 in file order) and the field; agent names, hashes, commits and
versions are restricted to safe character sets, free text to printable characters, and what is
rendered is escaped. The trust model of the whole project is in ``docs/trust.md``.
"""
from __future__ import annotations

import argparse
import dataclasses
import datetime as _dt
import hashlib
import math
import os
import re
import sys
import tempfile
import time
import unicodedata
from collections.abc import Iterable, Iterator, Mapping, Sequence
import contextlib
from pathlib import Path
from typing import Any

import yaml

from musclebench import registry

__all__ = [
    "SCHEMA_VERSION",
    "FIELDS",
    "Problem",
    "ValidationError",
    "asset_tree_digest",
    "board_path",
    "dump_yaml",
    "entry_identity",
    "load_yaml",
    "plot_learning_curves",
    "render",
    "submit",
    "validate_entry",
    "validate_paths",
    "write_yaml_atomic",
]

SCHEMA_VERSION = 2
READABLE_SCHEMA_VERSIONS = (1, 2)

_NUMBER = (int, float)


@dataclasses.dataclass(frozen=True)
class Field:
    name: str
    types: tuple[type, ...]
    required: bool = True
    description: str = ""


FIELDS: tuple[Field, ...] = (
    Field("schema_version", (int,)),
    Field("agent", (str,)),
    Field("agent_config_hash", (str,)),
    Field("agent_config", (dict,), required=False),
    Field("env", (str,)),
    Field("musclebench_version", (str,)),
    Field("git_commit", (str,)),
    Field("git_dirty", (bool,), required=False),
    Field("steps", (int,)),
    Field("seeds", (list,)),
    Field("final_returns", (list,)),
    Field("mean", _NUMBER),
    Field("std", _NUMBER),
    Field("curve", (list,)),
    Field("protocol", (dict,)),
    Field("steps_per_second", _NUMBER),
    Field("wall_seconds", _NUMBER),
    Field("hardware", (dict,)),
    Field("date", (str, _dt.date)),
    Field("assets", (dict,)),
    Field("task_metrics", (dict,), required=False),
    Field("notes", (str,), required=False),
)
_FIELD_BY_NAME = {f.name: f for f in FIELDS}
_PROTOCOL_INTS = ("eval_every", "eval_episodes")

REPO_ROOT = Path(__file__).resolve().parents[1]


def default_boards_dir() -> Path:
    """``leaderboards/`` of the source tree when running from one, else of the working folder."""
    candidate = REPO_ROOT / "leaderboards"
    return candidate if candidate.is_dir() else Path.cwd() / "leaderboards"


def default_docs_dir() -> Path:
    candidate = REPO_ROOT / "docs"
    return candidate if candidate.is_dir() else Path.cwd() / "docs"


# ----------------------------------------------------------------------------- problems


@dataclasses.dataclass(frozen=True)
class Problem:
    """One reason a file or entry is not valid."""

    path: str
    entry: str | None
    field: str | None
    message: str

    def __str__(self) -> str:
        parts = [self.path]
        if self.entry is not None:
            parts.append(self.entry)
        if self.field is not None:
            parts.append(f"field {_short(self.field, 80)!r}")
        return _single_line(": ".join(parts) + f": {self.message}")


class ValidationError(ValueError):
    """Raised by :func:`submit` and :func:`load_yaml`; ``problems`` lists every reason."""

    def __init__(self, problems: Sequence[Problem]):
        self.problems = tuple(problems)
        super().__init__("\n".join(str(p) for p in self.problems))


# ---------------------------------------------------------------------------------- YAML


# Limits of what a leaderboard file may be. A board of a few dozen full entries (each with its
# agent config and a curve of a hundred points) is well inside them; every hostile input
# (billion laughs, deep nesting, megabytes of text, thousands of digits) is refused in a fraction
# of a second, before anything is built from it.
MAX_FILE_BYTES = 1 << 20
MAX_NODES = 50_000  # YAML nodes after alias expansion (a full entry with a 100-point curve: ~900)
MAX_DEPTH = 32
MAX_INT_CHARS = 20  # 2**63 has 19 digits
MAX_FLOAT_CHARS = 40
MAX_SCALAR_CHARS = 10_000
MAX_NOTES_CHARS = 2_000
MAX_STRING_CHARS = 1_000  # any other string of an entry
MAX_ABS_NUMBER = 1e15  # any number of an entry
MAX_STEPS = 10**12
# The shipped boards (leaderboards/) hold results, not smoke runs of the pipeline: every entry
# trained at least this many steps per seed (tests/test_leaderboard.py checks it). Tests and
# users exercise the pipeline on boards of their own (--boards).
MIN_BOARD_STEPS = 100_000

_INT_TAG = "tag:yaml.org,2002:int"
_FLOAT_TAG = "tag:yaml.org,2002:float"
_TIMESTAMP_TAG = "tag:yaml.org,2002:timestamp"


class _LimitExceeded(Exception):
    def __init__(self, labels: Sequence[Any], message: str, mark: Any = None):
        self.labels = tuple(labels)
        line = f" (line {mark.line + 1})" if mark is not None else ""
        super().__init__(message + line)


class _BoundedComposer(yaml.composer.Composer):
    """PyYAML's composer counting as it goes: nodes after alias expansion, nesting depth, and
    the length of every scalar, each checked before the next event is read."""

    def __init__(self) -> None:
        super().__init__()
        self._expanded = 0
        self._anchor_sizes: dict[str, int] = {}
        self._labels: list[Any] = []

    def _count(self, n: int, mark: Any) -> None:
        self._expanded += n
        if self._expanded > MAX_NODES:
            raise _LimitExceeded(self._labels, f"more than {MAX_NODES:,} YAML nodes once aliases are "
                                 "expanded (an alias bomb, or far too much data)", mark)

    def compose_node(self, parent: Any, index: Any) -> Any:
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            node = super().compose_node(parent, index)
            self._count(self._anchor_sizes.get(event.anchor, 1), event.start_mark)
            return node
        event = self.peek_event()
        if isinstance(index, yaml.ScalarNode):
            label: Any = _short(str(index.value), 40)
        elif isinstance(index, int) and not isinstance(index, bool):
            label = index
        else:
            label = None  # a mapping key, or the document
        if label is not None:
            self._labels.append(label)
        if len(self._labels) > MAX_DEPTH:
            raise _LimitExceeded(self._labels[:MAX_DEPTH], f"nested deeper than {MAX_DEPTH} levels",
                                 event.start_mark)
        start = self._expanded
        node = super().compose_node(parent, index)
        self._count(1, event.start_mark)
        if event.anchor is not None:
            self._anchor_sizes[event.anchor] = self._expanded - start
        if isinstance(node, yaml.ScalarNode):
            self._check_scalar(node)
        if label is not None:
            self._labels.pop()
        return node

    def _check_scalar(self, node: Any) -> None:
        value, tag = node.value, node.tag
        limit = {_INT_TAG: MAX_INT_CHARS, _FLOAT_TAG: MAX_FLOAT_CHARS}.get(tag, MAX_SCALAR_CHARS)
        if len(value) > limit:
            kind = {_INT_TAG: "an integer", _FLOAT_TAG: "a number"}.get(tag, "a text")
            raise _LimitExceeded(self._labels, f"{kind} of {len(value):,} characters (at most {limit:,})",
                                 node.start_mark)
        if tag == _TIMESTAMP_TAG:
            try:
                yaml.constructor.SafeConstructor.construct_yaml_timestamp(self, node)
            except (ValueError, OverflowError) as exc:
                raise _LimitExceeded(self._labels, f"not a valid date: {_short(value)} ({exc})",
                                     node.start_mark) from None


if getattr(yaml, "__with_libyaml__", False):
    from yaml._yaml import CParser as _Parser  # events from libyaml, composed in Python

    class _BoundedLoader(_BoundedComposer, _Parser, yaml.constructor.SafeConstructor, yaml.resolver.Resolver):
        def __init__(self, stream: str) -> None:
            _Parser.__init__(self, stream)
            _BoundedComposer.__init__(self)
            yaml.constructor.SafeConstructor.__init__(self)
            yaml.resolver.Resolver.__init__(self)
else:  # pragma: no cover - PyYAML without libyaml
    class _BoundedLoader(yaml.reader.Reader, yaml.scanner.Scanner, yaml.parser.Parser,  # type: ignore[no-redef]
                         _BoundedComposer, yaml.constructor.SafeConstructor, yaml.resolver.Resolver):
        def __init__(self, stream: str) -> None:
            yaml.reader.Reader.__init__(self, stream)
            yaml.scanner.Scanner.__init__(self)
            yaml.parser.Parser.__init__(self)
            _BoundedComposer.__init__(self)
            yaml.constructor.SafeConstructor.__init__(self)
            yaml.resolver.Resolver.__init__(self)


def _where(labels: Sequence[Any]) -> tuple[str | None, str | None]:
    """(entry, field) of a position inside a board, a list of entries or a single entry."""
    labels = list(labels)
    entry = None
    if labels[:1] == ["entries"] and len(labels) > 1 and isinstance(labels[1], int):
        entry, labels = f"entry {labels[1] + 1}", labels[2:]
    elif labels and isinstance(labels[0], int):
        entry, labels = f"entry {labels[0] + 1}", labels[1:]
    return entry, _field_path(labels) or None


def _field_path(labels: Sequence[Any]) -> str:
    text = ""
    for label in labels:
        text += f"[{label}]" if isinstance(label, int) else (f".{label}" if text else str(label))
    return text


def load_yaml(path: str | os.PathLike[str]) -> Any:
    """Parse a file with PyYAML's safe constructor, within the limits above.

    No Python object tags are ever constructed; a file over :data:`MAX_FILE_BYTES`, an alias
    expansion over :data:`MAX_NODES` nodes, nesting deeper than :data:`MAX_DEPTH`, an integer
    of more than :data:`MAX_INT_CHARS` characters, an overlong text or an invalid date is
    refused with one :class:`Problem` naming the file, the entry and the field.
    """
    path = Path(path)

    def refuse(message: str, entry: str | None = None, field: str | None = None) -> ValidationError:
        return ValidationError([Problem(str(path), entry, field, message)])

    try:
        with open(path, "rb") as fh:
            raw = fh.read(MAX_FILE_BYTES + 1)
        if len(raw) > MAX_FILE_BYTES:
            raise refuse(f"larger than {MAX_FILE_BYTES:,} bytes, the limit of a leaderboard file")
        text = raw.decode("utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise refuse(f"cannot read: {_one_line(exc)}") from exc
    loader = _BoundedLoader(text)
    try:
        return loader.get_single_data()
    except _LimitExceeded as exc:
        entry, field = _where(exc.labels)
        raise refuse(str(exc), entry, field) from None
    except yaml.constructor.ConstructorError as exc:
        raise refuse(f"not plain YAML (tags such as !!python/object are refused): {_one_line(exc)}") from exc
    except yaml.YAMLError as exc:
        raise refuse(f"not valid YAML: {_one_line(exc)}") from exc
    except (ValueError, OverflowError, TypeError, RecursionError) as exc:  # constructor edge cases
        raise refuse(f"not valid YAML: {type(exc).__name__}: {_one_line(exc)}") from exc
    finally:
        loader.dispose()


_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)  # libyaml's emitter writes the same text, faster


def dump_yaml(data: Any) -> str:
    return yaml.dump(_plain(data), Dumper=_DUMPER, sort_keys=False, default_flow_style=None, width=100,
                     allow_unicode=False)


def write_yaml_atomic(path: str | os.PathLike[str], data: Any) -> Path:
    """Write YAML through a temporary file in the same folder and ``os.replace`` it."""
    return write_text_atomic(path, dump_yaml(data))


def write_text_atomic(path: str | os.PathLike[str], text: str) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def _plain(value: Any) -> Any:
    """numpy scalars and tuples to the plain types safe_dump accepts."""
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, (bool, type(None), _dt.date)):
        return value
    if isinstance(value, str):
        return str(value)  # str subclasses (torch's version string) are not safe_dump-able
    if hasattr(value, "item") and callable(value.item):  # numpy scalar
        return value.item()
    if isinstance(value, int):
        return int(value)
    if isinstance(value, float):
        return float(value)
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    return value


def _one_line(exc: BaseException) -> str:
    return _short(" ".join(str(exc).split()), 300)


def _short(value: Any, limit: int = 60) -> str:
    text = value if isinstance(value, str) else repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _single_line(text: str) -> str:
    return "".join(ch if ch.isprintable() else ch.encode("unicode_escape").decode("ascii") for ch in text)


# ---------------------------------------------------------------------------- validation


def entry_identity(entry: Mapping[str, Any]) -> tuple:
    """What makes two entries the same result: agent, config, env, budget, seeds, code."""
    seeds = entry.get("seeds")
    seeds = tuple(sorted(seeds)) if isinstance(seeds, list) and all(
        isinstance(s, int) for s in seeds) else repr(seeds)
    return (
        entry.get("agent"),
        entry.get("agent_config_hash"),
        _canonical_env(entry.get("env")),
        entry.get("steps"),
        seeds,
        entry.get("git_commit"),
    )


def _canonical_env(env: Any) -> Any:
    try:
        return registry.get(env).id if isinstance(env, str) else env
    except registry.UnknownEnvironmentError:
        return env


def describe_entry(entry: Any, index: int | None) -> str:
    """``entry N (agent=..., env=..., steps=...)``; ``index`` counts from 1 in file order."""
    where = "entry" if index is None else f"entry {index}"
    if isinstance(entry, Mapping):
        return (f"{where} (agent={_short(entry.get('agent'), 40)}, env={_short(entry.get('env'), 60)}, "
                f"steps={_short(entry.get('steps'), 24)})")
    return where


# Names that end up in tables, file names and shell commands: a conservative character set.
_SAFE_PATTERNS: dict[str, tuple[re.Pattern[str], str]] = {
    "agent": (re.compile(r"[A-Za-z0-9][A-Za-z0-9_.+-]{0,63}"),
              "1-64 characters from A-Z a-z 0-9 _ . + -, starting with a letter or digit"),
    "agent_config_hash": (re.compile(r"[0-9a-f]{12}"), "12 lowercase hex characters"),
    "git_commit": (re.compile(r"[0-9a-f]{7,40}|unknown"), "7-40 lowercase hex characters, or 'unknown'"),
    "musclebench_version": (re.compile(r"[0-9A-Za-z][0-9A-Za-z.+!_-]{0,63}"),
                            "a version such as 0.1.0 (1-64 of 0-9 A-Z a-z . + ! _ -)"),
}


def _text_problem(text: str, limit: int) -> str | None:
    if len(text) > limit:
        return f"is {len(text):,} characters long (at most {limit:,})"
    bad = next((ch for ch in text if not ch.isprintable() or unicodedata.category(ch) in ("Cf", "Zl", "Zp")), None)
    if bad is not None:
        return f"holds the control character {bad!r} (newlines and other control characters are refused)"
    return None


def _bounds(value: Any, prefix: str) -> Iterator[tuple[str, str]]:
    """(field path, message) for every overlong or unsafe text and out-of-range number inside."""
    stack = [(prefix, value)]
    while stack:
        where, item = stack.pop()
        if isinstance(item, Mapping):
            for key, sub in item.items():
                if isinstance(key, str) and (message := _text_problem(key, 100)):
                    yield where or "<key>", f"a key {message}"
                stack.append((f"{where}.{key}" if where else str(key), sub))
        elif isinstance(item, list):
            stack.extend((f"{where}[{i}]", sub) for i, sub in enumerate(item))
        elif isinstance(item, str):
            limit = MAX_NOTES_CHARS if where == "notes" else MAX_STRING_CHARS
            if message := _text_problem(item, limit):
                yield where, message
        elif _is_number(item) and math.isfinite(item) and abs(item) > MAX_ABS_NUMBER:
            yield where, f"must be at most {MAX_ABS_NUMBER:.0e} in magnitude, got {_short(item, 30)}"


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _non_finite(value: Any, prefix: str) -> Iterable[tuple[str, Any]]:
    """(field path, value) of every NaN or infinite number anywhere inside ``value``."""
    if isinstance(value, Mapping):
        for key, item in value.items():
            yield from _non_finite(item, f"{prefix}.{key}" if prefix else str(key))
    elif isinstance(value, list):
        for i, item in enumerate(value):
            yield from _non_finite(item, f"{prefix}[{i}]")
    elif isinstance(value, float) and not math.isfinite(value):
        yield prefix, value


def validate_entry(entry: Any, *, path: str = "<entry>", index: int | None = None,
                   env: str | None = None) -> list[Problem]:
    """Every problem of one result entry (empty when it is valid).

    ``env``: the board's environment; the entry must be for the same one.
    """
    where = describe_entry(entry, index)

    def problem(field: str | None, message: str) -> Problem:
        return Problem(path, where, field, message)

    if not isinstance(entry, Mapping):
        return [problem(None, f"must be a mapping, got {type(entry).__name__}")]
    problems: list[Problem] = []
    for field in FIELDS:
        if field.name not in entry:
            if field.required:
                problems.append(problem(field.name, "missing (required)"))
            continue
        value = entry[field.name]
        ok = isinstance(value, field.types) and not (isinstance(value, bool) and bool not in field.types)
        if not ok:
            expected = " or ".join(t.__name__ for t in field.types)
            problems.append(problem(field.name, f"must be {expected}, got {type(value).__name__} ({_short(value)})"))
    for key in entry:
        if key not in _FIELD_BY_NAME:
            problems.append(problem(str(key), "unknown field"))
    for field_path, value in _non_finite(dict(entry), ""):
        problems.append(problem(field_path, f"must be a finite number, got {value}"))
    for field_path, message in _bounds(dict(entry), ""):
        problems.append(problem(field_path, message))
    if problems:
        return problems
    for name, (pattern, rule) in _SAFE_PATTERNS.items():
        if not pattern.fullmatch(entry[name]):
            problems.append(problem(name, f"must be {rule}, got {_short(entry[name])}"))

    version = entry["schema_version"]
    if version not in READABLE_SCHEMA_VERSIONS:
        problems.append(problem("schema_version", f"must be one of {list(READABLE_SCHEMA_VERSIONS)} "
                                f"({SCHEMA_VERSION} is written), got {version}"))
    try:
        canonical = registry.get(entry["env"]).id
    except registry.UnknownEnvironmentError as exc:
        problems.append(problem("env", str(exc)))
        canonical = None
    if canonical is not None and env is not None and canonical != _canonical_env(env):
        problems.append(problem("env", f"is {entry['env']!r}, but the board is for {env!r}"))
    if not 0 < entry["steps"] <= MAX_STEPS:
        problems.append(problem("steps", f"must be positive and at most {MAX_STEPS:.0e}, got {entry['steps']}"))
    seeds = entry["seeds"]
    if not seeds:
        problems.append(problem("seeds", "must list at least one seed"))
    elif not all(_is_int(s) for s in seeds):
        problems.append(problem("seeds", f"must be integers, got {_short(seeds, 80)}"))
    elif len(set(seeds)) != len(seeds):
        problems.append(problem("seeds", f"repeats a seed: {_short(seeds, 80)}"))
    returns = entry["final_returns"]
    if not all(_is_number(r) for r in returns):
        problems.append(problem("final_returns", f"must be numbers, got {_short(returns, 80)}"))
    elif len(returns) != len(seeds):
        problems.append(problem("final_returns", f"has {len(returns)} values for {len(seeds)} seeds"))
    elif returns:
        mean = sum(returns) / len(returns)
        std = math.sqrt(sum((r - mean) ** 2 for r in returns) / len(returns))
        if not math.isclose(entry["mean"], mean, rel_tol=1e-6, abs_tol=1e-6):
            problems.append(problem("mean", f"is {entry['mean']}, but the mean of final_returns is {mean}"))
        if not math.isclose(entry["std"], std, rel_tol=1e-6, abs_tol=1e-6):
            problems.append(problem("std", f"is {entry['std']}, but the SD (ddof=0) of final_returns is {std}"))
    if entry["std"] < 0:
        problems.append(problem("std", f"must be >= 0, got {entry['std']}"))
    problems += _validate_curve(entry["curve"], problem)
    if version == 1:
        for name in ("task_metrics",):
            if name in entry:
                problems.append(problem(name, "is a schema-version-2 field (set schema_version: 2)"))
        for i, point in enumerate(entry["curve"]):
            if isinstance(point, Mapping) and ({"per_seed", "metrics"} & set(point)):
                problems.append(problem(f"curve[{i}]", "per_seed and metrics are schema-version-2 fields "
                                        "(set schema_version: 2)"))
    elif version == 2 and not problems:
        problems += _validate_per_seed(entry, problem)
    protocol = entry["protocol"]
    play = protocol.get("play_steps")
    if play is not None and (not _is_int(play) or not 0 <= play <= entry["steps"]):
        problems.append(problem("protocol.play_steps", f"must be an integer from 0 to steps ({entry['steps']}), "
                                f"got {_short(play)}"))
    for key in _PROTOCOL_INTS:
        if not _is_int(protocol.get(key)) or protocol[key] <= 0:
            problems.append(problem(f"protocol.{key}", f"must be a positive integer, got {_short(protocol.get(key))}"))
    eval_seeds = protocol.get("eval_seeds")
    if not isinstance(eval_seeds, list) or not eval_seeds or not all(_is_int(s) for s in eval_seeds):
        problems.append(problem("protocol.eval_seeds", f"must be a non-empty list of integers, got {_short(eval_seeds, 80)}"))
    for key in ("steps_per_second", "wall_seconds"):
        if entry[key] <= 0:
            problems.append(problem(key, f"must be positive, got {entry[key]}"))
    if isinstance(entry["date"], str):
        try:
            _dt.datetime.fromisoformat(entry["date"])
        except ValueError:
            problems.append(problem("date", f"must be an ISO 8601 date, got {_short(entry['date'])}"))
    n_envs = protocol.get("n_envs")
    if n_envs is not None and (not _is_int(n_envs) or n_envs <= 0):
        problems.append(problem("protocol.n_envs", f"must be a positive integer or null, got {_short(n_envs)}"))
    return problems


_METRIC_NAME = re.compile(r"[a-z][a-z0-9_]{0,39}")


def _seed_values(values: Any, n_seeds: int) -> str | None:
    """Why ``values`` is not one number per seed, or None."""
    if not isinstance(values, list) or not all(_is_number(v) for v in values):
        return f"must be a list of numbers, one per seed, got {_short(values, 80)}"
    if len(values) != n_seeds:
        return f"has {len(values)} values for {n_seeds} seeds"
    return None


def _mean_sd(values: Sequence[float]) -> tuple[float, float]:
    mean = sum(values) / len(values)
    return mean, math.sqrt(sum((v - mean) ** 2 for v in values) / len(values))


def _close(a: float, b: float) -> bool:
    return math.isclose(a, b, rel_tol=1e-6, abs_tol=1e-6)


def _validate_per_seed(entry: Mapping[str, Any], problem) -> list[Problem]:
    """Version 2: every curve point's per-seed scores agree with its mean and SD, the last with
    ``final_returns``; per-seed task metrics have one value per seed."""
    problems: list[Problem] = []
    n_seeds = len(entry["seeds"])
    for i, point in enumerate(entry["curve"]):
        name = f"curve[{i}]"
        if "per_seed" not in point:
            problems.append(problem(f"{name}.per_seed", "missing (required in schema version 2: each seed's score)"))
            continue
        if message := _seed_values(point["per_seed"], n_seeds):
            problems.append(problem(f"{name}.per_seed", message))
            continue
        mean, sd = _mean_sd(point["per_seed"])
        if not (_close(point["mean"], mean) and _close(point["std"], sd)):
            problems.append(problem(name, f"mean {point['mean']} and std {point['std']} are not the mean and SD "
                                    f"(ddof=0) of per_seed {_short(point['per_seed'], 80)}"))
        metrics = point.get("metrics", {})
        if not isinstance(metrics, Mapping):
            problems.append(problem(f"{name}.metrics", f"must be a mapping, got {type(metrics).__name__}"))
            continue
        for key, values in metrics.items():
            if not (isinstance(key, str) and _METRIC_NAME.fullmatch(key)):
                problems.append(problem(f"{name}.metrics", f"metric name {_short(key)} must be 1-40 of a-z 0-9 _"))
            elif message := _seed_values(values, n_seeds):
                problems.append(problem(f"{name}.metrics.{key}", message))
    last = entry["curve"][-1]
    if not problems and not all(_close(a, b) for a, b in zip(last["per_seed"], entry["final_returns"])):
        problems.append(problem("final_returns", f"differ from the last curve point's per_seed "
                                f"{_short(last['per_seed'], 80)}"))
    for key, value in (entry.get("task_metrics") or {}).items():
        where = f"task_metrics.{key}"
        if not (isinstance(key, str) and _METRIC_NAME.fullmatch(key)):
            problems.append(problem("task_metrics", f"metric name {_short(key)} must be 1-40 of a-z 0-9 _"))
        elif not isinstance(value, Mapping) or set(value) != {"mean", "std", "per_seed"}:
            problems.append(problem(where, f"must be a mapping of mean, std, per_seed, got {_short(value, 80)}"))
        elif message := _seed_values(value["per_seed"], n_seeds):
            problems.append(problem(f"{where}.per_seed", message))
        elif not all(_is_number(value[k]) for k in ("mean", "std")):
            problems.append(problem(where, "mean and std must be numbers"))
        elif not all(_close(a, b) for a, b in zip((value["mean"], value["std"]), _mean_sd(value["per_seed"]))):
            problems.append(problem(where, f"mean {value['mean']} and std {value['std']} are not the mean and SD "
                                    f"(ddof=0) of per_seed {_short(value['per_seed'], 80)}"))
    return problems


def _validate_curve(curve: list, problem) -> list[Problem]:
    problems = []
    if not curve:
        return [problem("curve", "must hold at least one evaluation point")]
    previous = -1
    for i, point in enumerate(curve):
        name = f"curve[{i}]"
        if not isinstance(point, Mapping) or set(point) < {"step", "mean", "std"}:
            problems.append(problem(name, f"must be a mapping with step, mean, std, got {_short(point, 80)}"))
            continue
        if not _is_int(point["step"]) or point["step"] < 0:
            problems.append(problem(f"{name}.step", f"must be a non-negative integer, got {_short(point['step'])}"))
        elif point["step"] <= previous:
            problems.append(problem(f"{name}.step", f"must increase, got {point['step']} after {previous}"))
        else:
            previous = point["step"]
        for key in ("mean", "std"):
            if not _is_number(point[key]):
                problems.append(problem(f"{name}.{key}", f"must be a number, got {_short(point[key])}"))
    return problems


def _entries_of(data: Any, path: str) -> tuple[str | None, list[Any], list[Problem]]:
    """A board (``{env, entries}``) or a single result entry, as (board env, entries, problems)."""
    if isinstance(data, Mapping) and "entries" in data:
        problems = []
        extra = set(data) - {"env", "entries"}
        if extra:
            problems.append(Problem(path, None, ", ".join(sorted(map(str, extra))), "unknown board key"))
        env = data.get("env")
        if not isinstance(env, str):
            problems.append(Problem(path, None, "env", f"a board must name its env id, got {_short(env)}"))
            env = None
        else:
            try:
                registry.get(env)
            except registry.UnknownEnvironmentError as exc:
                problems.append(Problem(path, None, "env", str(exc)))
                env = None
            expected = board_filename(env) if env else None
            if expected and Path(path).name.endswith(".yaml") and Path(path).name != expected \
                    and Path(path).parent.name == "leaderboards":
                problems.append(Problem(path, None, "env", f"board of {env!r} must be named {expected}"))
        entries = data.get("entries")
        if entries is None:
            entries = []
        if not isinstance(entries, list):
            problems.append(Problem(path, None, "entries", f"must be a list, got {type(entries).__name__}"))
            entries = []
        return env, list(entries), problems
    if data is None:
        return None, [], [Problem(path, None, None, "empty file (expected a board, a result entry or a list of entries)")]
    if isinstance(data, list):  # several result entries, as submit accepts them
        if not data:
            return None, [], [Problem(path, None, None, "empty list (expected at least one result entry)")]
        return None, data, []
    return None, [data], []


def validate_paths(paths: Sequence[str | os.PathLike[str]]) -> list[Problem]:
    """Every problem in the given boards or result files, duplicates across all of them included.

    A file may be a board (``{env, entries}``), one result entry, or a list of result entries
    (what :func:`submit` accepts). Entries are numbered from 1 in file order.
    """
    problems: list[Problem] = []
    seen: dict[tuple, str] = {}
    for raw in paths:
        path = str(raw)
        try:
            data = load_yaml(path)
        except ValidationError as exc:
            problems += exc.problems
            continue
        problems += _check_entries(data, path, seen)
    return problems


def _check_entries(data: Any, path: str, seen: dict[tuple, str]) -> list[Problem]:
    """Problems of one parsed file; records the identities of its valid entries in ``seen``."""
    env, entries, problems = _entries_of(data, path)
    numbered = env is not None or isinstance(data, list)
    for index, entry in enumerate(entries, 1):
        entry_problems = validate_entry(entry, path=path, index=index if numbered else None, env=env)
        problems += entry_problems
        if entry_problems:
            continue
        identity = entry_identity(entry)
        where = describe_entry(entry, index if numbered else None)
        if identity in seen:
            problems.append(Problem(path, where, None, f"duplicate of {seen[identity]} (same agent, "
                                    "agent_config_hash, env, steps, seeds and git_commit)"))
        else:
            seen[identity] = f"{path}: {where}"
    return problems


# ------------------------------------------------------------------------- boards, submit


def board_filename(env_id: str) -> str:
    return f"{registry.get(env_id).name}.yaml"


def board_path(env_id: str, boards_dir: str | os.PathLike[str] | None = None) -> Path:
    return Path(boards_dir or default_boards_dir()) / board_filename(env_id)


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
_LOCK_TIMEOUT_S = 120.0  # filelock fallback only


@contextlib.contextmanager
def _boards_lock(boards_dir: Path) -> Iterator[None]:
    """Exclusive lock over every board of a folder, on a lock file that is never deleted.

    Deleting a lock file after release lets a waiting process lock the old, unlinked file while
    a newcomer locks a fresh one: both then rewrite the board and one update is lost. The file
    ``<boards>/.submit.lock`` stays (it is empty and git-ignored).
    """
    boards_dir.mkdir(parents=True, exist_ok=True)
    lock_path = boards_dir / LOCK_NAME
    try:
        import fcntl
    except ImportError:  # pragma: no cover - Windows: filelock's msvcrt lock, also never deleted here
        from filelock import FileLock

        with FileLock(str(lock_path), timeout=_LOCK_TIMEOUT_S):
            yield
        return
    fd = os.open(lock_path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        # Blocking: the holder only reads, checks and rewrites boards, a bounded amount of work
        # (every file is at most MAX_FILE_BYTES), and the kernel wakes the next waiter at once.
        fcntl.flock(fd, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fd, fcntl.LOCK_UN)
    finally:
        os.close(fd)


def _read_board(path: Path, env_id: str) -> tuple[dict[str, Any], list[Problem]]:
    """A board as ``{env, entries}`` (empty when the file does not exist) and its problems."""
    if not path.exists():
        return {"env": env_id, "entries": []}, []
    try:
        data = load_yaml(path)
    except ValidationError as exc:
        return {}, list(exc.problems)
    problems = _check_entries(data, str(path), {})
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
        ValidationError: an entry is invalid, repeats another, is already on its board, or a
            board it goes to is invalid. No board is changed then.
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
        _replace_all({path: dump_yaml(board) for path, board in updated.items()})
    return list(by_board)[-1]


def _replace_all(texts: Mapping[Path, str]) -> None:
    """Write every file beside its target first, then move them all into place."""
    staged: list[tuple[str, Path]] = []
    try:
        for path, text in texts.items():
            fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
            staged.append((tmp, path))
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                fh.write(text)
                fh.flush()
                os.fsync(fh.fileno())
        for tmp, path in staged:
            os.replace(tmp, path)
    finally:
        for tmp, _ in staged:
            Path(tmp).unlink(missing_ok=True)


# -------------------------------------------------------------------------------- render

AGENT_COLORS = {"dynsyn": "#d62728", "sac": "#1f77b4", "sar": "#2ca02c"}
_FALLBACK_COLORS = ("#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf")


def plot_learning_curves(series: Sequence[Mapping[str, Any]], path: str | os.PathLike[str], *,
                         title: str) -> Path:
    """Mean ± SD across seeds against environment steps, one line per series, in the style of
    the paper's Figures 5-7 (shaded SD band, steps on x, return on y).

    Each series: ``{"label", "agent", "steps": [...], "mean": [...], "std": [...]}``.
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(figsize=(4.8, 3.6), dpi=150)
    fallback = iter(_FALLBACK_COLORS * 4)
    used: dict[str, str] = {}
    for item in series:
        steps = np.asarray(item["steps"], dtype=float)
        mean = np.asarray(item["mean"], dtype=float)
        std = np.asarray(item["std"], dtype=float)
        agent = str(item.get("agent", item["label"]))
        color = AGENT_COLORS.get(agent) if agent not in used else None
        color = color or next(fallback)
        used[agent] = color
        ax.plot(steps, mean, color=color, linewidth=1.6, label=item["label"])
        ax.fill_between(steps, mean - std, mean + std, color=color, alpha=0.2, linewidth=0)
    ax.set_title(title, fontsize=11, fontweight="bold")
    ax.set_xlabel("Timesteps")
    ax.set_ylabel("Return")
    ax.ticklabel_format(axis="x", style="sci", scilimits=(0, 0))
    ax.spines["top"].set_visible(False)
    ax.spines["right"].set_visible(False)
    ax.grid(True, alpha=0.3, linewidth=0.6)
    if series:
        ax.legend(frameon=False, fontsize=8)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=".png", dir=path.parent)
    os.close(fd)
    try:
        fig.savefig(tmp)
        os.replace(tmp, path)
    finally:
        Path(tmp).unlink(missing_ok=True)
        plt.close(fig)
    return path


def entry_series(entry: Mapping[str, Any], label: str | None = None) -> dict[str, Any]:
    """The curve to plot. An entry with a play phase (``protocol.play_steps``, SAR) starts at the
    end of it, as in the paper's figures (Figure 6 caption: SAR begins at M timesteps); its steps
    already count the play phase."""
    play = (entry.get("protocol") or {}).get("play_steps") or 0
    curve = [p for p in entry["curve"] if p["step"] >= play] or entry["curve"][-1:]
    return {
        "label": label or entry["agent"],
        "agent": entry["agent"],
        "steps": [p["step"] for p in curve],
        "mean": [p["mean"] for p in curve],
        "std": [p["std"] for p in curve],
    }


def _sorted_entries(entries: Sequence[Mapping[str, Any]]) -> list[Mapping[str, Any]]:
    return sorted(entries, key=lambda e: (-e["mean"], -e["steps"], str(e["date"])))


def budget_groups(entries: Sequence[Mapping[str, Any]]) -> list[tuple[int, list[Mapping[str, Any]]]]:
    """``(steps, entries)`` per training budget, largest budget first, each ranked best mean first:
    entries are only ranked against entries of the same budget."""
    budgets = sorted({int(e["steps"]) for e in entries}, reverse=True)
    return [(b, _sorted_entries([e for e in entries if int(e["steps"]) == b])) for b in budgets]


METRIC_LABELS = {"success_rate": "success", "drop_rate": "drop", "forward_velocity": "velocity m/s",
                 "distance": "distance m", "fall_rate": "fall"}


def _metrics_cell(entry: Mapping[str, Any]) -> str:
    metrics = entry.get("task_metrics") or {}
    parts = [f"{METRIC_LABELS.get(name, name)} {value['mean']:.2f} ± {value['std']:.2f}"
             for name, value in metrics.items()]
    return "; ".join(_md(p) for p in parts) or "–"


def _md(value: Any) -> str:
    """Text safe inside a Markdown table cell: no HTML, no cell breaks, no line breaks.

    Validation already restricts agent names to a safe set and refuses control characters in
    free text; this is the second line of defence for whatever reaches the page.
    """
    text = " ".join(_single_line(str(value)).split())
    text = text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    return re.sub(r"([\\`*_\[\]|#])", r"\\\1", text)


def render(boards_dir: str | os.PathLike[str] | None = None,
           docs_dir: str | os.PathLike[str] | None = None) -> Path:
    """Write ``docs/leaderboards.md`` (a table per env, best mean first) and one curve figure
    per env with entries under ``docs/figures/leaderboards/``.

    Raises:
        ValidationError: a board is invalid (nothing is written then).
    """
    boards_dir = Path(boards_dir or default_boards_dir())
    docs_dir = Path(docs_dir or default_docs_dir())
    paths = sorted(boards_dir.glob("*.yaml"))
    problems = validate_paths(paths)
    if problems:
        raise ValidationError(problems)
    boards: dict[str, list[Mapping[str, Any]]] = {e.id: [] for e in registry.entries()}
    for path in paths:
        data = load_yaml(path)
        boards.setdefault(registry.get(data["env"]).id, []).extend(data.get("entries") or [])
    figures = docs_dir / "figures" / "leaderboards"
    lines = [
        "# Leaderboards",
        "",
        "Generated by `python -m musclebench.leaderboard render` from `leaderboards/*.yaml`; do not",
        "edit by hand. Every entry was produced by `python -m agents.evaluate` (protocol in",
        "[harness.md](harness.md)): the final return is the mean undiscounted return of the",
        "deterministic policy over the evaluation episodes at the end of training, then mean ± SD",
        "(ddof=0) across training seeds. Entries are grouped by their training budget (steps per",
        "seed) and ranked only within it. Task metrics are measured on the same evaluation episodes",
        "(definitions in `agents/harness/metrics.py`). A SAR entry names its play phase (Table A.3);",
        "its curve starts at the end of it, as in the paper's figures.",
        "",
    ]
    for env_id, entries in boards.items():
        entry = registry.get(env_id)
        lines += [f"## {entry.paper_name} (`{env_id}`)", ""]
        if not entries:
            lines += ["No results yet.", ""]
            continue
        for budget, ranked in budget_groups(entries):
            lines += [
                f"### {budget:,} steps per seed", "",
                "| # | agent | return (mean ± SD) | task metrics (final, mean ± SD over seeds) | seeds | "
                "eval episodes | n_envs | date | commit | config |",
                "|---|---|---|---|---|---|---|---|---|---|",
            ]
            for rank, e in enumerate(ranked, 1):
                protocol = e["protocol"]
                commit = str(e["git_commit"])[:10] + ("+dirty" if e.get("git_dirty") else "")
                agent = _md(e["agent"])
                if protocol.get("play_steps"):
                    agent += f" (play {int(protocol['play_steps']):,})"
                lines.append(
                    f"| {rank} | {agent} | {e['mean']:.2f} ± {e['std']:.2f} | {_metrics_cell(e)} | "
                    f"{len(e['seeds'])} ({', '.join(map(str, e['seeds']))}) | {protocol['eval_episodes']} | "
                    f"{_md(protocol.get('n_envs', ''))} | {_md(str(e['date'])[:10])} | `{_md(commit)}` | "
                    f"`{_md(e['agent_config_hash'])}` |"
                )
            notes = [f"{rank}. {_md(e['notes'])}" for rank, e in enumerate(ranked, 1) if e.get("notes")]
            if notes:
                lines += ["", "Notes: " + " ".join(notes)]
            lines.append("")
        ranked = [e for _, group in budget_groups(entries) for e in group]
        figure = figures / f"{entry.name}.png"
        plot_learning_curves(
            [entry_series(e, f"{e['agent']} ({e['steps']:,} steps, {len(e['seeds'])} seeds)") for e in ranked],
            figure, title=entry.paper_name)
        relative = os.path.relpath(figure, docs_dir).replace(os.sep, "/")
        lines += [f"![{entry.paper_name} learning curves]({relative})", ""]
    out = docs_dir / "leaderboards.md"
    write_text_atomic(out, "\n".join(lines).rstrip() + "\n")
    return out


# ---------------------------------------------------------------------------- provenance


def asset_tree_digest(checksums: Mapping[str, str]) -> str:
    """One sha256 for a whole asset folder: over the sorted ``"<path>\\t<sha256>\\n"`` lines of
    :func:`musclebench.assets.asset_checksums`, so anyone can recompute and compare it."""
    digest = hashlib.sha256()
    for name in sorted(checksums):
        digest.update(f"{name}\t{checksums[name]}\n".encode())
    return digest.hexdigest()


# ----------------------------------------------------------------------------------- CLI


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m musclebench.leaderboard", description=__doc__.split("\n\n")[0])
    parser.add_argument("--boards", type=Path, default=None, help="leaderboard folder (default: leaderboards/)")
    commands = parser.add_subparsers(dest="command", required=True)
    validate_cmd = commands.add_parser("validate", help="check boards or result files")
    validate_cmd.add_argument("paths", nargs="*", type=Path, help="default: every leaderboards/*.yaml")
    submit_cmd = commands.add_parser("submit", help="validate a result and merge it into its board")
    submit_cmd.add_argument("result", type=Path, help="a result entry written by python -m agents.evaluate")
    render_cmd = commands.add_parser("render", help="write docs/leaderboards.md and the figures")
    render_cmd.add_argument("--docs", type=Path, default=None, help="docs folder (default: docs/)")
    commands.add_parser("init", help="create an empty board for every registry id that has none")
    args = parser.parse_args(argv)
    boards_dir = args.boards or default_boards_dir()
    try:
        if args.command == "validate":
            paths = args.paths or sorted(boards_dir.glob("*.yaml"))
            if not paths:
                print(f"no leaderboard files in {boards_dir}", file=sys.stderr)
                return 1
            problems = validate_paths(paths)
            for p in problems:
                print(p, file=sys.stderr)
            if problems:
                print(f"{len(problems)} problem(s) in {len(paths)} file(s)", file=sys.stderr)
                return 1
            print(f"{len(paths)} file(s) valid")
        elif args.command == "submit":
            path = submit(args.result, boards_dir)
            print(f"added {args.result} to {path}")
        elif args.command == "render":
            print(f"wrote {render(boards_dir, args.docs)}")
        elif args.command == "init":
            for path in init_boards(boards_dir):
                print(f"created {path}")
    except ValidationError as exc:
        print(exc, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
