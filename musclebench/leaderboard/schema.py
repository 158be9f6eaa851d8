"""The schema of a leaderboard result entry: its fields, limits, identity and problems.

A result entry is what ``python -m agents.evaluate`` writes for one (agent, environment) pair.

Entry fields (``required`` unless marked optional):

======================  ==========================================================================
field                   meaning
======================  ==========================================================================
schema_version          int: :data:`SCHEMA_VERSION` (3) is written; 2 and 1 are still read (no env
                        configuration: entries written before version 3; version 1 also has no
                        per-seed curve and no task metrics)
agent                   agent name (``sac``, ``dynsyn``, ``sar``...)
variant                 optional; the agent's configuration when it is an ablation of the agent,
                        named by the config keys it changes: ``<agent>[key=value,...]``, e.g.
                        ``dynsyn[groups=random]``, ``dynsyn[n_groups=20]`` (the harness writes it
                        from the agent's ``variant``; at most :data:`MAX_VARIANT_CHARS` characters
                        from a safe set). Entries without it are the agent itself
agent_config_hash       first 12 hex chars of sha256 of the agent's canonical JSON config
agent_config            optional; the resolved config itself
env                     a registry id, ``musclebench/<Name>-v0``
env_config              version 3 (required there): the env's configuration, every constructor
                        option with its value, defaults included, render options aside, and the
                        episode length ``max_episode_steps`` (``musclebench.envs.base.task_config``);
                        its hash is ``assets.env_config_sha256``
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
                        evaluation (``harness/metrics.py``: success_rate, drop_rate,
                        forward_velocity, distance, fall_rate, position_error,
                        orientation_error)
protocol                ``{eval_every, eval_episodes, eval_seeds, n_envs, deterministic, backend}``;
                        optional ``play_steps``: steps of a play phase before the agent's training
                        phase (SAR, Table A.3), where its curve starts in figures; optional
                        ``resumed_at``: per seed, the steps where it continued from a checkpoint,
                        and optional ``resumed_exactly``: per seed, whether each of those
                        continued the episodes in progress (its curve after a resume is an
                        uninterrupted run's only where it did)
steps_per_second        training throughput of one seed: env steps / seconds inside ``learn``,
                        averaged over seeds
wall_seconds            wall-clock seconds spent on the seeds (setup, training, evaluation,
                        checkpoints), summed over seeds and over resumed sessions
hardware                mapping: cpu, cores, memory, gpu, platform, python, torch...
date                    ISO 8601 date and time the entry was written
assets                  mapping: provenance of the model files (see ``docs/harness.md``), the
                        compiled model's ``env_model_sha256`` and, version 3, ``env_config_sha256``:
                        sha256 of ``env_config``'s canonical JSON (``config_sha256``), which
                        validation recomputes
notes                   optional free text (e.g. "harness smoke budget, not a paper result")
======================  ==========================================================================

Two entries are the same result (a duplicate) when their :func:`entry_identity` agrees:
``(agent, variant, agent_config_hash, env, env_config_sha256, steps, sorted seeds, git_commit)``.
Boards and figures name an entry by :func:`entry_label` (its variant, else its agent), so a
variant is never shown as its plain agent; a board ranks together only the entries whose env
configuration is the env's default (:func:`env_config_status`) and labels the others with what
their configuration changes (:func:`board_label`); it ranks entries built on model files not
recorded as verified (:func:`unverified_assets`) apart from the others, and marks their rows.
"""
from __future__ import annotations

import dataclasses
import datetime as _dt
from collections.abc import Mapping, Sequence
from typing import Any

from musclebench import registry

SCHEMA_VERSION = 3
READABLE_SCHEMA_VERSIONS = (1, 2, 3)
ENV_CONFIG_VERSION = 3  # the first version that records the env configuration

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
    Field("variant", (str,), required=False),
    Field("agent_config_hash", (str,)),
    Field("agent_config", (dict,), required=False),
    Field("env", (str,)),
    Field("env_config", (dict,), required=False),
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

# Limits of an entry's values (the limits of the file it is read from are in yamlio).
MAX_NOTES_CHARS = 2_000
MAX_STRING_CHARS = 1_000  # any other string of an entry
MAX_VARIANT_CHARS = 160  # ``agent[key=value,...]``: a legend entry and a table cell, not free text
MAX_ABS_NUMBER = 1e15  # any number of an entry
MAX_STEPS = 10**12
# The shipped boards (leaderboards/ of the source tree) hold results, not smoke runs of the
# pipeline: validate and submit refuse an entry there that trained fewer steps per seed. Tests
# and users exercise the pipeline on boards of their own (--boards), which take any budget.
MIN_BOARD_STEPS = 100_000
MAX_ENV_CONFIG_LABEL_CHARS = 120  # what a board row and a legend show of a non-default configuration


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


# ----------------------------------------------------------------------------- text helpers


def _one_line(exc: BaseException) -> str:
    return _short(" ".join(str(exc).split()), 300)


def _short(value: Any, limit: int = 60) -> str:
    text = value if isinstance(value, str) else repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _single_line(text: str) -> str:
    return "".join(ch if ch.isprintable() else ch.encode("unicode_escape").decode("ascii") for ch in text)


# ------------------------------------------------------------------------------- identity


def entry_identity(entry: Mapping[str, Any]) -> tuple:
    """What makes two entries the same result: agent, config, env, budget, seeds, code."""
    seeds = entry.get("seeds")
    seeds = tuple(sorted(seeds)) if isinstance(seeds, list) and all(
        isinstance(s, int) for s in seeds) else repr(seeds)
    return (
        entry.get("agent"),
        entry.get("variant"),
        entry.get("agent_config_hash"),
        _canonical_env(entry.get("env")),
        env_config_hash(entry),
        entry.get("steps"),
        seeds,
        entry.get("git_commit"),
    )


def entry_label(entry: Mapping[str, Any]) -> str:
    """How boards and figures name an entry: its ``variant`` (``dynsyn[groups=random]``), else its agent."""
    variant = entry.get("variant")
    return str(variant) if variant else str(entry.get("agent"))


def env_config_hash(entry: Mapping[str, Any]) -> str | None:
    """The entry's recorded ``assets.env_config_sha256`` (None before schema version 3)."""
    assets = entry.get("assets")
    value = assets.get("env_config_sha256") if isinstance(assets, Mapping) else None
    return value if isinstance(value, str) else None


DEFAULT, VARIANT, NOT_RECORDED = "default", "variant", "not recorded"


def unverified_assets(entry: Mapping[str, Any]) -> tuple[str, ...]:
    """The downloaded model folders of an entry not recorded as verified: each folder its env's
    model is built from (:data:`musclebench.models.provenance.MODEL_ASSETS`) and each other
    folder its ``assets`` records (``source: musclebench.assets``, or a ``verified`` flag) whose
    record lacks ``verified: true`` (a local copy that differs from the pinned files or that
    nothing pins, an entry that did not record it, or no record at all; docs/trust.md). Empty
    for a verified entry and for a myo-sim model, which has no downloaded folder. Boards rank
    such entries apart and mark them."""
    from musclebench.models.provenance import MODEL_ASSETS

    assets = entry.get("assets")
    assets = assets if isinstance(assets, Mapping) else {}
    try:
        declared = MODEL_ASSETS.get(registry.get(str(entry.get("env"))).model, ())
    except registry.UnknownEnvironmentError:
        declared = ()
    recorded = [str(name) for name, record in assets.items() if isinstance(record, Mapping)
                and (record.get("source") == "musclebench.assets" or "verified" in record)]
    names = list(dict.fromkeys([*recorded, *declared]))
    return tuple(name for name in names
                 if not (isinstance(assets.get(name), Mapping) and assets[name].get("verified") is True))


def env_config_status(entry: Mapping[str, Any]) -> tuple[str, str | None]:
    """Whether an entry ran on its env's default configuration: ``(DEFAULT, None)``,
    ``(VARIANT, "key=value,...")`` naming what differs from the default (a key the entry lacks
    as ``key=?``), or ``(NOT_RECORDED, None)`` for an entry from before configurations were
    recorded (schema version 1 and 2). The default is the current code's
    (:func:`musclebench.envs.base.default_task_config`): an entry run before a default changed
    in place becomes a variant."""
    config = entry.get("env_config")
    if not isinstance(config, Mapping):
        return NOT_RECORDED, None
    from musclebench.envs.base import _canonical, default_task_config

    default = default_task_config(entry["env"])
    try:
        ours, theirs = _canonical(dict(config)), _canonical(default)
    except TypeError:
        return VARIANT, "unreadable"
    changed = [f"{key}={_compact(config[key]) if key in config else '?'}"
               for key in sorted(set(theirs) | set(ours)) if ours.get(key, _MISSING) != theirs.get(key, _MISSING)]
    if not changed:
        return DEFAULT, None
    text = ",".join(changed)
    return VARIANT, text if len(text) <= MAX_ENV_CONFIG_LABEL_CHARS else text[:MAX_ENV_CONFIG_LABEL_CHARS - 3] + "..."


_MISSING = object()


def _compact(value: Any) -> str:
    import json

    return value if isinstance(value, str) else json.dumps(value, separators=(",", ":"))


def board_label(entry: Mapping[str, Any]) -> str:
    """How a board and its figure name an entry: :func:`entry_label`, and for an entry not run on
    its env's default configuration what that configuration changes, ``sac {env: start=stand}``,
    or ``sac {env: not recorded}``."""
    status, changed = env_config_status(entry)
    label = entry_label(entry)
    if status == DEFAULT:
        return label
    return f"{label} {{env: {changed if status == VARIANT else NOT_RECORDED}}}"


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

