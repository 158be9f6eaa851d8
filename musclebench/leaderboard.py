"""Leaderboards: the schema of a result entry, validation, submission and rendering.

One file per environment id, ``leaderboards/<Name>.yaml`` (``Name`` as in the registry,
e.g. ``MyoLegsWalk``)::

    env: musclebench/MyoLegsWalk-v0
    entries: [...]          # result entries, the schema below

A result entry is what ``python -m agents.evaluate`` writes for one (agent, environment) pair.
The harness imports the schema from here; this module imports nothing from ``agents`` and
needs neither torch nor stable-baselines3 (matplotlib only for :func:`render`).

Command line::

    python -m musclebench.leaderboard validate [PATH ...]    # boards or single result files
    python -m musclebench.leaderboard submit RESULT.yaml     # validate, merge into its board
    python -m musclebench.leaderboard render                 # docs/leaderboards.md + figures
    python -m musclebench.leaderboard init                   # one empty board per registry id

Entry fields (``required`` unless marked optional):

======================  ==========================================================================
field                   meaning
======================  ==========================================================================
schema_version          int, :data:`SCHEMA_VERSION`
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
curve                   list of ``{step, mean, std}``: evaluation points, mean and SD across seeds
protocol                ``{eval_every, eval_episodes, eval_seeds, n_envs, deterministic, backend}``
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
"""
from __future__ import annotations

import argparse
import dataclasses
import datetime as _dt
import hashlib
import math
import os
import sys
import tempfile
from collections.abc import Iterable, Mapping, Sequence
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

SCHEMA_VERSION = 1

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
            parts.append(f"field {self.field!r}")
        return ": ".join(parts) + f": {self.message}"


class ValidationError(ValueError):
    """Raised by :func:`submit` and :func:`load_yaml`; ``problems`` lists every reason."""

    def __init__(self, problems: Sequence[Problem]):
        self.problems = tuple(problems)
        super().__init__("\n".join(str(p) for p in self.problems))


# ---------------------------------------------------------------------------------- YAML


def load_yaml(path: str | os.PathLike[str]) -> Any:
    """Parse a file with ``yaml.safe_load``: no Python object tags are ever constructed."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ValidationError([Problem(str(path), None, None, f"cannot read: {exc}")]) from exc
    try:
        return yaml.safe_load(text)
    except yaml.constructor.ConstructorError as exc:
        raise ValidationError(
            [Problem(str(path), None, None, f"not plain YAML (tags such as !!python/object "
                                            f"are refused): {_one_line(exc)}")]
        ) from exc
    except yaml.YAMLError as exc:
        raise ValidationError([Problem(str(path), None, None, f"not valid YAML: {_one_line(exc)}")]) from exc


def dump_yaml(data: Any) -> str:
    return yaml.safe_dump(_plain(data), sort_keys=False, default_flow_style=None, width=100)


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
    return " ".join(str(exc).split())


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
    where = "entry" if index is None else f"entry {index}"
    if isinstance(entry, Mapping):
        return f"{where} (agent={entry.get('agent')!r}, env={entry.get('env')!r}, steps={entry.get('steps')!r})"
    return where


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
            problems.append(problem(field.name, f"must be {expected}, got {type(value).__name__} ({value!r:.60})"))
    for key in entry:
        if key not in _FIELD_BY_NAME:
            problems.append(problem(str(key), "unknown field"))
    for field_path, value in _non_finite(dict(entry), ""):
        problems.append(problem(field_path, f"must be a finite number, got {value}"))
    if problems:
        return problems

    if entry["schema_version"] != SCHEMA_VERSION:
        problems.append(problem("schema_version", f"must be {SCHEMA_VERSION}, got {entry['schema_version']}"))
    try:
        canonical = registry.get(entry["env"]).id
    except registry.UnknownEnvironmentError as exc:
        problems.append(problem("env", str(exc)))
        canonical = None
    if canonical is not None and env is not None and canonical != _canonical_env(env):
        problems.append(problem("env", f"is {entry['env']!r}, but the board is for {env!r}"))
    if entry["steps"] <= 0:
        problems.append(problem("steps", f"must be positive, got {entry['steps']}"))
    seeds = entry["seeds"]
    if not seeds:
        problems.append(problem("seeds", "must list at least one seed"))
    elif not all(_is_int(s) for s in seeds):
        problems.append(problem("seeds", f"must be integers, got {seeds!r}"))
    elif len(set(seeds)) != len(seeds):
        problems.append(problem("seeds", f"repeats a seed: {seeds!r}"))
    returns = entry["final_returns"]
    if not all(_is_number(r) for r in returns):
        problems.append(problem("final_returns", f"must be numbers, got {returns!r:.80}"))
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
    protocol = entry["protocol"]
    for key in _PROTOCOL_INTS:
        if not _is_int(protocol.get(key)) or protocol[key] <= 0:
            problems.append(problem(f"protocol.{key}", f"must be a positive integer, got {protocol.get(key)!r}"))
    eval_seeds = protocol.get("eval_seeds")
    if not isinstance(eval_seeds, list) or not eval_seeds or not all(_is_int(s) for s in eval_seeds):
        problems.append(problem("protocol.eval_seeds", f"must be a non-empty list of integers, got {eval_seeds!r}"))
    for key in ("steps_per_second", "wall_seconds"):
        if entry[key] <= 0:
            problems.append(problem(key, f"must be positive, got {entry[key]}"))
    if isinstance(entry["date"], str):
        try:
            _dt.datetime.fromisoformat(entry["date"])
        except ValueError:
            problems.append(problem("date", f"must be an ISO 8601 date, got {entry['date']!r}"))
    if not entry["agent"] or not entry["git_commit"]:
        problems.append(problem("agent" if not entry["agent"] else "git_commit", "must not be empty"))
    return problems


def _validate_curve(curve: list, problem) -> list[Problem]:
    problems = []
    if not curve:
        return [problem("curve", "must hold at least one evaluation point")]
    previous = -1
    for i, point in enumerate(curve):
        name = f"curve[{i}]"
        if not isinstance(point, Mapping) or set(point) < {"step", "mean", "std"}:
            problems.append(problem(name, f"must be a mapping with step, mean, std, got {point!r:.80}"))
            continue
        if not _is_int(point["step"]) or point["step"] < 0:
            problems.append(problem(f"{name}.step", f"must be a non-negative integer, got {point['step']!r}"))
        elif point["step"] <= previous:
            problems.append(problem(f"{name}.step", f"must increase, got {point['step']} after {previous}"))
        else:
            previous = point["step"]
        for key in ("mean", "std"):
            if not _is_number(point[key]):
                problems.append(problem(f"{name}.{key}", f"must be a number, got {point[key]!r}"))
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
            problems.append(Problem(path, None, "env", f"a board must name its env id, got {env!r}"))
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
        return None, [], [Problem(path, None, None, "empty file (expected a board or a result entry)")]
    return None, [data], []


def validate_paths(paths: Sequence[str | os.PathLike[str]]) -> list[Problem]:
    """Every problem in the given boards or result files, duplicates across all of them included."""
    problems: list[Problem] = []
    seen: dict[tuple, str] = {}
    for raw in paths:
        path = str(raw)
        try:
            data = load_yaml(path)
        except ValidationError as exc:
            problems += exc.problems
            continue
        env, entries, board_problems = _entries_of(data, path)
        problems += board_problems
        for index, entry in enumerate(entries):
            entry_problems = validate_entry(entry, path=path, index=index if env is not None or len(entries) > 1 else None, env=env)
            problems += entry_problems
            if entry_problems:
                continue
            identity = entry_identity(entry)
            where = describe_entry(entry, index)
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


def _load_board(path: Path, env_id: str) -> dict[str, Any]:
    if not path.exists():
        return {"env": env_id, "entries": []}
    problems = validate_paths([path])
    if problems:
        raise ValidationError(problems)
    data = load_yaml(path)
    return {"env": data["env"], "entries": list(data.get("entries") or [])}


def submit(result_path: str | os.PathLike[str], boards_dir: str | os.PathLike[str] | None = None) -> Path:
    """Validate a result file (one entry or a list of entries) and merge it into its board(s).

    Raises:
        ValidationError: the result or the board is invalid, or an entry is already there.
    """
    from filelock import FileLock

    result_path = str(result_path)
    data = load_yaml(result_path)
    entries = data if isinstance(data, list) else [data]
    problems = []
    for index, entry in enumerate(entries):
        problems += validate_entry(entry, path=result_path, index=index if len(entries) > 1 else None)
    if problems:
        raise ValidationError(problems)
    written = None
    for entry in entries:
        env_id = registry.get(entry["env"]).id
        path = board_path(env_id, boards_dir)
        path.parent.mkdir(parents=True, exist_ok=True)
        with FileLock(str(path) + ".lock"):
            board = _load_board(path, env_id)
            identity = entry_identity(entry)
            for index, existing in enumerate(board["entries"]):
                if entry_identity(existing) == identity:
                    raise ValidationError([Problem(result_path, describe_entry(entry, None), None,
                                                   f"already on the board {path} as entry {index}")])
            board["entries"].append(dict(entry, env=env_id))
            write_yaml_atomic(path, board)
        Path(str(path) + ".lock").unlink(missing_ok=True)
        written = path
    assert written is not None
    return written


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
    curve = entry["curve"]
    return {
        "label": label or entry["agent"],
        "agent": entry["agent"],
        "steps": [p["step"] for p in curve],
        "mean": [p["mean"] for p in curve],
        "std": [p["std"] for p in curve],
    }


def _sorted_entries(entries: Sequence[Mapping[str, Any]]) -> list[Mapping[str, Any]]:
    return sorted(entries, key=lambda e: (-e["mean"], -e["steps"], str(e["date"])))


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
        "(ddof=0) across training seeds. *Steps* is the training budget per seed. Small budgets are",
        "smoke runs of the pipeline, not reproductions of the paper's results.",
        "",
    ]
    for env_id, entries in boards.items():
        entry = registry.get(env_id)
        lines += [f"## {entry.paper_name} (`{env_id}`)", ""]
        if not entries:
            lines += ["No results yet.", ""]
            continue
        lines += [
            "| # | agent | return (mean ± SD) | steps per seed | seeds | eval episodes | n_envs | date | commit | config |",
            "|---|---|---|---|---|---|---|---|---|---|",
        ]
        ranked = _sorted_entries(entries)
        for rank, e in enumerate(ranked, 1):
            protocol = e["protocol"]
            commit = str(e["git_commit"])[:10] + ("+dirty" if e.get("git_dirty") else "")
            lines.append(
                f"| {rank} | {e['agent']} | {e['mean']:.2f} ± {e['std']:.2f} | {e['steps']:,} | "
                f"{len(e['seeds'])} ({', '.join(map(str, e['seeds']))}) | {protocol['eval_episodes']} | "
                f"{protocol.get('n_envs', '')} | {str(e['date'])[:10]} | `{commit}` | `{e['agent_config_hash']}` |"
            )
        notes = [f"{rank}. {e['notes']}" for rank, e in enumerate(ranked, 1) if e.get("notes")]
        if notes:
            lines += ["", "Notes: " + " ".join(notes)]
        figure = figures / f"{entry.name}.png"
        plot_learning_curves(
            [entry_series(e, f"{e['agent']} ({e['steps']:,} steps, {len(e['seeds'])} seeds)") for e in ranked],
            figure, title=entry.paper_name)
        relative = os.path.relpath(figure, docs_dir).replace(os.sep, "/")
        lines += ["", f"![{entry.paper_name} learning curves]({relative})", ""]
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
    submit_cmd.add_argument("result", type=Path)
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
