"""Learning-curve figures: mean ± SD across seeds against environment steps, one colour per agent."""
from __future__ import annotations

import hashlib
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from musclebench.fileio import atomic_output
from musclebench.leaderboard.schema import entry_label

# The paper's agents keep the colours of its figures (DEP-RL, its fourth baseline, orange); every
# other agent name gets one from AGENT_PALETTE, chosen by a hash of the name (the same in every
# figure, whatever else it shows). The palette holds none of the fixed colours.
AGENT_COLORS = {"dynsyn": "#d62728", "sac": "#1f77b4", "sar": "#2ca02c", "deprl": "#ff7f0e"}
AGENT_PALETTE = ("#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf")
# A second, third... series of the same agent in one figure (another budget, or a variant such
# as dynsyn[groups=random]): same colour, another line style. The agent's own series come first,
# so the plain agent keeps the solid line and its variants are drawn dashed, dotted...
_LINE_STYLES = ("-", "--", ":", "-.")


def agent_color(agent: str) -> str:
    """The colour of ``agent`` in every figure: :data:`AGENT_COLORS`, else a palette colour
    picked by the name's sha256 (stable across runs, machines and the order of entries)."""
    if agent in AGENT_COLORS:
        return AGENT_COLORS[agent]
    digest = hashlib.sha256(agent.encode("utf-8")).digest()
    return AGENT_PALETTE[int.from_bytes(digest[:8], "big") % len(AGENT_PALETTE)]


def plot_learning_curves(series: Sequence[Mapping[str, Any]], path: str | os.PathLike[str], *,
                         title: str) -> Path:
    """Mean ± SD across seeds against environment steps, one line per series, in the style of
    the paper's Figures 5-7 (shaded SD band, steps on x, return on y).

    Each series: ``{"label", "agent", "steps": [...], "mean": [...], "std": [...]}`` and optionally
    ``"variant"`` (:func:`entry_series` fills it). The line's colour is :func:`agent_color` of its
    agent; repeated agents change line style, the plain agent's series before its variants'.
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(figsize=(4.8, 3.6), dpi=150)
    styles = line_styles(series)
    for item, style in zip(series, styles):
        steps = np.asarray(item["steps"], dtype=float)
        mean = np.asarray(item["mean"], dtype=float)
        std = np.asarray(item["std"], dtype=float)
        color = agent_color(str(item.get("agent", item["label"])))
        ax.plot(steps, mean, color=color, linestyle=style, linewidth=1.6, label=item["label"])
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
    try:
        with atomic_output(path, suffix=".png") as tmp:
            fig.savefig(tmp)
    finally:
        plt.close(fig)
    return path


def line_styles(series: Sequence[Mapping[str, Any]]) -> list[str]:
    """The line style of each series: per agent, its plain series first (solid, then dashed...),
    then its variants', each series its own style while they last."""
    order = sorted(range(len(series)), key=lambda i: bool(series[i].get("variant")))  # stable
    seen: dict[str, int] = {}
    styles = [""] * len(series)
    for i in order:
        agent = str(series[i].get("agent", series[i]["label"]))
        styles[i] = _LINE_STYLES[seen.get(agent, 0) % len(_LINE_STYLES)]
        seen[agent] = seen.get(agent, 0) + 1
    return styles


def entry_series(entry: Mapping[str, Any], label: str | None = None) -> dict[str, Any]:
    """The curve to plot. An entry with a play phase (``protocol.play_steps``, SAR) starts at the
    end of it, as in the paper's figures (Figure 6 caption: SAR begins at M timesteps); its steps
    already count the play phase."""
    play = (entry.get("protocol") or {}).get("play_steps") or 0
    curve = [p for p in entry["curve"] if p["step"] >= play] or entry["curve"][-1:]
    return {
        "label": label or entry_label(entry),
        "agent": entry["agent"],
        "variant": entry.get("variant"),
        "steps": [p["step"] for p in curve],
        "mean": [p["mean"] for p in curve],
        "std": [p["std"] for p in curve],
    }
