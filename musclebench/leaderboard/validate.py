"""Validation of boards and result files: every problem, one line each, duplicates included.

A file may be a board (``{env, entries}``), one result entry, or a list of result entries.
Entries are checked against :data:`~musclebench.leaderboard.schema.FIELDS`, for safe names,
bounded and finite numbers, consistent means and SDs, a recorded env configuration whose hash
is its own (schema version 3), and for repeats across all files read. A board of the shipped
folder (``leaderboards/`` of the source tree) also refuses entries under
:data:`~musclebench.leaderboard.schema.MIN_BOARD_STEPS` steps per seed.
"""
from __future__ import annotations

import datetime as _dt
import math
import os
import re
import unicodedata
from collections.abc import Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

from musclebench import registry
from musclebench.leaderboard.paths import board_filename, is_shipped_boards_dir
from musclebench.leaderboard.schema import (
    _FIELD_BY_NAME,
    _PROTOCOL_INTS,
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
    Problem,
    ValidationError,
    _canonical_env,
    _short,
    describe_entry,
    entry_identity,
)
from musclebench.leaderboard.yamlio import load_yaml


# Names that end up in tables, file names and shell commands: a conservative character set.
_SAFE_PATTERNS: dict[str, tuple[re.Pattern[str], str]] = {
    "agent": (re.compile(r"[A-Za-z0-9][A-Za-z0-9_.+-]{0,63}"),
              "1-64 characters from A-Z a-z 0-9 _ . + -, starting with a letter or digit"),
    "agent_config_hash": (re.compile(r"[0-9a-f]{12}"), "12 lowercase hex characters"),
    "git_commit": (re.compile(r"[0-9a-f]{7,40}|unknown"), "7-40 lowercase hex characters, or 'unknown'"),
    "musclebench_version": (re.compile(r"[0-9A-Za-z][0-9A-Za-z.+!_-]{0,63}"),
                            "a version such as 0.1.0 (1-64 of 0-9 A-Z a-z . + ! _ -)"),
}


# ``<agent>[key=value,...]``: config keys and values from a conservative set (no spaces, quotes,
# brackets inside, Markdown or HTML), the agent part the entry's own agent.
_VARIANT_BODY = re.compile(r"[A-Za-z0-9_.:+=-]+(,[A-Za-z0-9_.:+=-]+)*")


def _variant_problem(variant: str, agent: str) -> str | None:
    """Why ``variant`` is not a variant label of ``agent``, or None."""
    if len(variant) > MAX_VARIANT_CHARS:
        return f"is {len(variant):,} characters long (at most {MAX_VARIANT_CHARS})"
    prefix = f"{agent}["
    if not (variant.startswith(prefix) and variant.endswith("]")
            and _VARIANT_BODY.fullmatch(variant[len(prefix):-1])):
        return (f"must be {agent}[key=value,...] (the entry's agent, then config keys and values from "
                f"A-Z a-z 0-9 _ . : + = - separated by commas), got {_short(variant)}")
    return None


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
    if "variant" in entry and (message := _variant_problem(entry["variant"], entry["agent"])):
        problems.append(problem("variant", message))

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
    problems += _validate_curve(entry["curve"], problem, _curve_step_limit(entry))
    if version == 1:
        for name in ("task_metrics",):
            if name in entry:
                problems.append(problem(name, "is a schema-version-2 field (set schema_version: 2)"))
        for i, point in enumerate(entry["curve"]):
            if isinstance(point, Mapping) and ({"per_seed", "metrics"} & set(point)):
                problems.append(problem(f"curve[{i}]", "per_seed and metrics are schema-version-2 fields "
                                        "(set schema_version: 2)"))
    elif version >= 2 and not problems:
        problems += _validate_per_seed(entry, problem)
    problems += _validate_env_config(entry, version, problem)
    protocol = entry["protocol"]
    play = protocol.get("play_steps")
    if play is not None and (not _is_int(play) or not 0 <= play <= entry["steps"]):
        problems.append(problem("protocol.play_steps", f"must be an integer from 0 to steps ({entry['steps']}), "
                                f"got {_short(play)}"))
    resumed = protocol.get("resumed_at")
    if resumed is not None and (message := _resumed_problem(resumed, len(entry["seeds"]), entry["steps"])):
        problems.append(problem("protocol.resumed_at", message))
    exactly = protocol.get("resumed_exactly")
    if exactly is not None and (message := _resumed_exactly_problem(exactly, resumed)):
        problems.append(problem("protocol.resumed_exactly", message))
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


_OPTION_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]{0,63}")
_CONFIG_HASH = re.compile(r"[0-9a-f]{64}")


def _validate_env_config(entry: Mapping[str, Any], version: Any, problem) -> list[Problem]:
    """Version 3: ``env_config`` is a mapping of option names to plain values and
    ``assets.env_config_sha256`` is its hash; earlier versions hold neither."""
    from musclebench.envs.base import config_sha256

    config = entry.get("env_config")
    recorded = entry["assets"].get("env_config_sha256")
    if version not in READABLE_SCHEMA_VERSIONS:
        return []  # refused for its version already
    if not (_is_int(version) and version >= ENV_CONFIG_VERSION):
        return [problem(name, f"is a schema-version-{ENV_CONFIG_VERSION} field (set schema_version: "
                              f"{ENV_CONFIG_VERSION})")
                for name, value in (("env_config", config), ("assets.env_config_sha256", recorded))
                if value is not None]
    if config is None:
        return [problem("env_config", f"missing (required in schema version {ENV_CONFIG_VERSION}: the env's "
                                      "configuration, musclebench.envs.base.task_config)")]
    bad = next((k for k in config if not (isinstance(k, str) and _OPTION_NAME.fullmatch(k))), None)
    if bad is not None:
        return [problem("env_config", f"option name {_short(bad)} must be 1-64 of A-Z a-z 0-9 _, not starting "
                                      "with a digit")]
    try:
        actual = config_sha256(config)
    except TypeError as exc:
        return [problem("env_config", str(exc))]
    if not isinstance(recorded, str) or not _CONFIG_HASH.fullmatch(recorded):
        return [problem("assets.env_config_sha256", f"must be the 64 lowercase hex characters of the sha256 of "
                                                    f"env_config, got {_short(recorded)}")]
    if recorded != actual:
        return [problem("assets.env_config_sha256", f"is {recorded[:12]}..., but env_config hashes to "
                                                    f"{actual[:12]}...: the configuration or its hash was "
                                                    "changed after the harness wrote them")]
    return []


def _resumed_problem(resumed: Any, n_seeds: int, steps: int) -> str | None:
    """Why ``protocol.resumed_at`` is not one ascending list of steps in 0..steps per seed, or None."""
    if not isinstance(resumed, list) or len(resumed) != n_seeds:
        return f"must be one list of steps per seed ({n_seeds}), got {_short(resumed, 80)}"
    for seed_steps in resumed:
        if (not isinstance(seed_steps, list) or not all(_is_int(s) and 0 <= s <= steps for s in seed_steps)
                or seed_steps != sorted(seed_steps)):
            return f"must hold ascending integer steps from 0 to steps ({steps}), got {_short(seed_steps, 80)}"
    return None


def _resumed_exactly_problem(exactly: Any, resumed: Any) -> str | None:
    """Why ``protocol.resumed_exactly`` is not one list of booleans per seed, as long as that
    seed's ``resumed_at``, or None."""
    if not isinstance(resumed, list):
        return "needs protocol.resumed_at beside it"
    shape = [len(steps) if isinstance(steps, list) else None for steps in resumed]
    if (not isinstance(exactly, list) or len(exactly) != len(resumed)
            or any(not isinstance(flags, list) or len(flags) != n or not all(isinstance(f, bool) for f in flags)
                   for flags, n in zip(exactly, shape, strict=False))):
        return f"must be one list of true/false per seed, as long as its resumed_at, got {_short(exactly, 80)}"
    return None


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


def _curve_step_limit(entry: Mapping[str, Any]) -> int:
    """The last step a curve point may have: the budget, passed by less than one step of every
    env (an agent stepping ``n_envs`` envs at once stops at the first count at or past it)."""
    n_envs = 1
    for source in (entry.get("protocol"), entry.get("agent_config")):
        if isinstance(source, Mapping) and _is_int(source.get("n_envs")) and source["n_envs"] > 0:
            n_envs = source["n_envs"]
            break
    return entry["steps"] + n_envs - 1


def _validate_curve(curve: list, problem, last_step: int) -> list[Problem]:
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
        elif point["step"] > last_step:
            problems.append(problem(f"{name}.step", f"{point['step']} is beyond the entry's budget: at most "
                                    f"{last_step} (steps, plus n_envs - 1 for the last vectorized step)"))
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
    (what :func:`submit` accepts). Entries are numbered from 1 in file order. A board in the
    shipped boards folder also refuses entries under ``MIN_BOARD_STEPS`` steps per seed.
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
        problems += _check_entries(data, path, seen, shipped=is_shipped_boards_dir(Path(path).parent))
    return problems


def short_run_problem(entry: Mapping[str, Any], path: str, where: str) -> Problem | None:
    """The refusal of an entry under ``MIN_BOARD_STEPS`` steps per seed by a shipped board."""
    if entry["steps"] >= MIN_BOARD_STEPS:
        return None
    return Problem(path, where, "steps", f"{entry['steps']:,} steps per seed is under the {MIN_BOARD_STEPS:,} the "
                   "shipped boards (leaderboards/) take; put smoke and short runs on a boards folder of your own: "
                   "python -m musclebench.leaderboard --boards DIR submit FILE")


def _check_entries(data: Any, path: str, seen: dict[tuple, str], *, shipped: bool = False) -> list[Problem]:
    """Problems of one parsed file; records the identities of its valid entries in ``seen``.
    ``shipped``: the file is a board of the shipped folder (no entries under MIN_BOARD_STEPS)."""
    env, entries, problems = _entries_of(data, path)
    numbered = env is not None or isinstance(data, list)
    board = isinstance(data, Mapping) and "entries" in data
    for index, entry in enumerate(entries, 1):
        entry_problems = validate_entry(entry, path=path, index=index if numbered else None, env=env)
        problems += entry_problems
        if entry_problems:
            continue
        identity = entry_identity(entry)
        where = describe_entry(entry, index if numbered else None)
        if shipped and board and (short := short_run_problem(entry, path, where)) is not None:
            problems.append(short)
        if identity in seen:
            problems.append(Problem(path, where, None, f"duplicate of {seen[identity]} (same agent, variant, "
                                    "agent_config_hash, env, env configuration, steps, seeds and git_commit)"))
        else:
            seen[identity] = f"{path}: {where}"
    return problems
