"""The leaderboard page: ``docs/leaderboards.md``, a table per environment, training budget and
env configuration, best mean first, and one learning-curve figure per environment with entries.

Only entries on the env's default configuration are ranked together; an entry run on another
configuration (another start, weight, episode length...) is ranked in a table of its own and
labelled with what it changes, ``sac {env: start=stand}``, and entries from before
configurations were recorded (schema versions 1 and 2) likewise, ``sac {env: not recorded}``.
Entries built on model files not recorded as verified (a local copy that differs from the pinned
files or that nothing pins, :func:`~musclebench.leaderboard.schema.unverified_assets`) are ranked
in tables of their own after the verified ones, their rows marked :data:`UNVERIFIED_MARK` with a
footnote naming the folders."""
from __future__ import annotations

import os
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from musclebench import registry
from musclebench.fileio import write_text_atomic
from musclebench.leaderboard.figures import entry_series, plot_learning_curves
from musclebench.leaderboard.paths import default_boards_dir, default_docs_dir
from musclebench.leaderboard.schema import (
    DEFAULT,
    NOT_RECORDED,
    ValidationError,
    _single_line,
    board_label,
    env_config_hash,
    env_config_status,
    unverified_assets,
)
from musclebench.leaderboard.validate import validate_paths
from musclebench.leaderboard.yamlio import load_yaml


def _sorted_entries(entries: Sequence[Mapping[str, Any]]) -> list[Mapping[str, Any]]:
    return sorted(entries, key=lambda e: (-e["mean"], -e["steps"], str(e["date"])))


def budget_groups(entries: Sequence[Mapping[str, Any]]) -> list[tuple[int, list[Mapping[str, Any]]]]:
    """``(steps, entries)`` per training budget, largest budget first, each ranked best mean first:
    entries are only ranked against entries of the same budget."""
    budgets = sorted({int(e["steps"]) for e in entries}, reverse=True)
    return [(b, _sorted_entries([e for e in entries if int(e["steps"]) == b])) for b in budgets]


def config_groups(entries: Sequence[Mapping[str, Any]]) -> list[tuple[str, str | None, list[Mapping[str, Any]]]]:
    """``(status, changed, entries)`` per env configuration among ``entries``, in their order:
    the default first, then each other recorded configuration, then the unrecorded
    (:func:`~musclebench.leaderboard.schema.env_config_status`). Entries are ranked only within one."""
    groups: dict[tuple[int, str], tuple[str, str | None, list[Mapping[str, Any]]]] = {}
    for entry in entries:
        status, changed = env_config_status(entry)
        order = {DEFAULT: 0, NOT_RECORDED: 2}.get(status, 1)
        key = (order, env_config_hash(entry) or "" if status != DEFAULT else "")
        groups.setdefault(key, (status, changed, []))[2].append(entry)
    return [groups[key] for key in sorted(groups)]


def asset_groups(entries: Sequence[Mapping[str, Any]]) -> list[tuple[bool, list[Mapping[str, Any]]]]:
    """``(verified, entries)``: the entries whose model files are all recorded as verified, then
    the others (:func:`~musclebench.leaderboard.schema.unverified_assets`), each in the order
    given, empty groups left out. Entries are ranked only within one."""
    verified = [e for e in entries if not unverified_assets(e)]
    unverified = [e for e in entries if unverified_assets(e)]
    return [(flag, group) for flag, group in ((True, verified), (False, unverified)) if group]


UNVERIFIED_MARK = "†"
"""Marks the row (and the figure's legend) of an entry built on model files not recorded as verified."""

_UNVERIFIED_LINE = (f"Model files: not verified. The entries below ({UNVERIFIED_MARK}) ran on model files that "
                    "differ from the pinned ones or that nothing pins (a local copy; "
                    "[trust.md](trust.md)); ranked only among themselves.")


_CONFIG_LINES = {
    DEFAULT: "Env configuration: the default.",
    NOT_RECORDED: "Env configuration: not recorded (entries of schema version 1 or 2, written before results "
                  "recorded it; ranked only among themselves).",
}


METRIC_LABELS = {"success_rate": "success", "drop_rate": "drop", "forward_velocity": "velocity m/s",
                 "distance": "distance m", "fall_rate": "fall", "position_error": "position error m",
                 "orientation_error": "tilt error rad"}


def _metrics_cell(entry: Mapping[str, Any]) -> str:
    metrics = entry.get("task_metrics") or {}
    # One order on every row, whatever order the entry's file keeps: the known metrics as
    # METRIC_LABELS lists them, then any other by name.
    known = list(METRIC_LABELS)
    names = sorted(metrics, key=lambda n: (known.index(n), "") if n in METRIC_LABELS else (len(known), n))
    parts = [f"{METRIC_LABELS.get(name, name)} {metrics[name]['mean']:.2f} ± {metrics[name]['std']:.2f}"
             for name in names]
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
        "(definitions in `harness/metrics.py`). A SAR entry names its play phase (Table A.3);",
        "its curve starts at the end of it, as in the paper's figures. An ablation of an agent is",
        "named by the config keys it changes, e.g. `dynsyn[groups=random]` (paper Figure 7;",
        "[agents.md](agents.md)): a row of its own, drawn in its agent's colour with another line style.",
        "Every entry records its env configuration (each constructor option with its value, and the",
        "episode length); only entries on the env's default configuration are ranked together, the",
        "others in tables of their own, labelled with the options they change, e.g.",
        "`sac {env: start=stand}` ([harness.md](harness.md)). Entries whose model files are not",
        "recorded as verified (`assets.<folder>.verified` not true: a local copy that differs from the",
        "pinned files or that nothing pins, [trust.md](trust.md)) are ranked in tables of their own",
        f"after the verified ones, their rows marked {UNVERIFIED_MARK} with a footnote naming the folders.",
        "",
    ]
    for env_id, entries in boards.items():
        entry = registry.get(env_id)
        lines += [f"## {entry.paper_name} (`{env_id}`)", ""]
        if not entries:
            lines += ["No results yet.", ""]
            continue
        for budget, in_budget in budget_groups(entries):
            lines += [f"### {budget:,} steps per seed", ""]
            for status, changed, in_config in config_groups(in_budget):
                for verified, ranked in asset_groups(in_config):
                    lines += _table(status, changed, ranked, verified)
        ranked = [e for _, group in budget_groups(entries) for _, _, in_config in config_groups(group)
                  for _, members in asset_groups(in_config) for e in members]
        figure = figures / f"{entry.name}.png"
        series = []
        for e in ranked:
            mark = f" {UNVERIFIED_MARK}" if unverified_assets(e) else ""
            item = entry_series(e, f"{board_label(e)}{mark} ({e['steps']:,} steps, {len(e['seeds'])} seeds)")
            item["variant"] = item["variant"] or (env_config_status(e)[0] != DEFAULT)  # another line style
            series.append(item)
        plot_learning_curves(series, figure, title=entry.paper_name)
        relative = os.path.relpath(figure, docs_dir).replace(os.sep, "/")
        lines += [f"![{entry.paper_name} learning curves]({relative})", ""]
    out = docs_dir / "leaderboards.md"
    write_text_atomic(out, "\n".join(lines).rstrip() + "\n")
    return out


def _table(status: str, changed: str | None, ranked: Sequence[Mapping[str, Any]],
           verified: bool = True) -> list[str]:
    """One ranked table: the entries of one budget, one env configuration and one verification
    status of their model files."""
    heading = _CONFIG_LINES.get(status) or (f"Env configuration: not the default; it changes `{_md(changed)}` "
                                            "(ranked only among entries of this configuration).")
    lines = [heading, ""] + ([] if verified else [_UNVERIFIED_LINE, ""]) + [
             "| # | agent | return (mean ± SD) | task metrics (final, mean ± SD over seeds) | seeds | "
             "eval episodes | n_envs | date | commit | config |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for rank, e in enumerate(ranked, 1):
        protocol = e["protocol"]
        commit = str(e["git_commit"])[:10] + ("+dirty" if e.get("git_dirty") else "")
        agent = _md(board_label(e))
        if protocol.get("play_steps"):
            agent += f" (play {int(protocol['play_steps']):,})"
        if unverified_assets(e):
            agent += f" {UNVERIFIED_MARK}"
        lines.append(
            f"| {rank} | {agent} | {e['mean']:.2f} ± {e['std']:.2f} | {_metrics_cell(e)} | "
            f"{len(e['seeds'])} ({', '.join(map(str, e['seeds']))}) | {protocol['eval_episodes']} | "
            f"{_md(protocol.get('n_envs', ''))} | {_md(str(e['date'])[:10])} | `{_md(commit)}` | "
            f"`{_md(e['agent_config_hash'])}` |"
        )
    notes = [f"{rank}. {_md(e['notes'])}" for rank, e in enumerate(ranked, 1) if e.get("notes")]
    if notes:
        lines += ["", "Notes: " + " ".join(notes)]
    marked = [f"{rank}. {', '.join(_md(name) for name in unverified_assets(e))}"
              for rank, e in enumerate(ranked, 1) if unverified_assets(e)]
    if marked:
        lines += ["", f"{UNVERIFIED_MARK} Model folders not recorded as verified (`assets.<folder>.verified`): "
                  + "; ".join(marked) + "."]
    lines.append("")
    return lines
