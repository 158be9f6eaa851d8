"""The reference pipeline's figures (:mod:`harness.reference.report` writes them): the atomic PNG
writer, the task metrics over training, the reward per step by term, and the rollout sheet.

The rollout sheet shows the frames of each agent's best-seed rollout side by side: what the
policies do, on one page. A GIF plays in a browser but not in every Markdown viewer, and two
GIFs side by side never play in step. :func:`plot_rollout_sheet` reads the rollout GIFs
``harness.reference.best_seed`` wrote (``<agent>__<Env>.gif``: one deterministic episode of the
best seed's final policy) and draws one row per agent, ``frames`` frames each, evenly spaced
from the first (the reset state) to the last (the episode's end), every frame labelled with its
time in the episode: the sum of the GIF's frame durations before it, which
``harness.runner.record_video`` sets to the time of the control steps a frame covers. A rollout
recorded as MP4 (where an FFmpeg plugin is installed) is not read here and leaves its agent
out; with no GIF at all there is no sheet.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from musclebench.leaderboard import METRIC_LABELS


def save_png(fig, path: Path) -> Path:
    """Lay out ``fig``, write it to ``path`` atomically (cropped to its content) and close it."""
    import matplotlib.pyplot as plt

    from musclebench.fileio import atomic_output

    fig.tight_layout()
    try:
        with atomic_output(path, suffix=".png") as tmp:
            fig.savefig(tmp, bbox_inches="tight")
    finally:
        plt.close(fig)
    return path


class RolloutSheetError(Exception):
    """A rollout GIF that cannot be read; the message is one line."""


def gif_frames(path: Path, count: int) -> tuple[list[np.ndarray], list[float]]:
    """``count`` frames of the GIF at ``path``, evenly spaced from its first to its last (all of
    them when it has fewer), as RGB arrays, and the time in seconds at which each is shown."""
    from PIL import Image, UnidentifiedImageError

    if count < 2:
        raise ValueError(f"a rollout sheet needs at least 2 frames per agent, got {count}")
    try:
        with Image.open(path) as image:
            total = int(getattr(image, "n_frames", 1))
            starts, elapsed = [], 0.0
            for index in range(total):
                image.seek(index)
                starts.append(elapsed)
                elapsed += float(image.info.get("duration", 0) or 0) / 1000.0
            picks = sorted({round(k * (total - 1) / (count - 1)) for k in range(count)}) if total > 1 else [0]
            frames = []
            for index in picks:
                image.seek(index)
                frames.append(np.asarray(image.convert("RGB")))
    except (OSError, UnidentifiedImageError, EOFError, SyntaxError, ValueError, Image.DecompressionBombError) as exc:
        detail = (str(exc).strip().splitlines() or [""])[0]
        raise RolloutSheetError(f"{path}: not a readable GIF ({type(exc).__name__}: {detail})") from None
    return frames, [starts[index] for index in picks]


def plot_rollout_sheet(gifs: Sequence[tuple[str, Path]], path: Path, title: str, frames: int = 6) -> Path | None:
    """One row per ``(agent, gif)`` whose GIF exists, ``frames`` frames each (module docstring),
    written to ``path``; None (and nothing written) when none of the GIFs exists."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    rows = [(agent, gif_frames(gif, frames)) for agent, gif in gifs if gif.suffix == ".gif" and gif.is_file()]
    if not rows:
        return None
    columns = max(len(picked) for _, (picked, _) in rows)
    height, width = rows[0][1][0][0].shape[:2]
    panel = 1.9
    fig, axes = plt.subplots(len(rows), columns, squeeze=False, dpi=120,
                             figsize=(panel * columns, panel * height / width * len(rows) + 0.6))
    for r, (agent, (picked, times)) in enumerate(rows):
        for c in range(columns):
            ax = axes[r][c]
            ax.set_xticks([])
            ax.set_yticks([])
            for spine in ax.spines.values():
                spine.set_visible(False)
            if c >= len(picked):
                continue
            ax.imshow(picked[c])
            ax.set_title(f"t = {times[c]:.2f} s", fontsize=7)
            if c == 0:
                ax.set_ylabel(agent, fontsize=9, fontweight="bold")
    fig.suptitle(title, fontsize=10, fontweight="bold")
    return save_png(fig, path)


def plot_reward_per_step(rows: Sequence[Mapping[str, Any]], path: Path, title: str) -> Path:
    """Grouped horizontal bars: per reward term (and the whole return), each explained agent's
    reward per step over its best seed's final episodes, in the agent's colour. Terms that are
    0 for every agent (a weight of 0, a term that never fired) are left out."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    from musclebench.leaderboard import agent_color

    explained = [r for r in rows if "breakdown" in r]
    terms = [t for t in explained[0]["breakdown"]["per_step"]
             if any(r["breakdown"]["per_step"].get(t, 0.0) != 0.0 for r in explained)]
    labels = terms + ["return"]
    height = 0.8 / len(explained)
    fig, ax = plt.subplots(figsize=(5.6, 0.8 + 0.3 * len(labels) * max(1, len(explained)) ** 0.5), dpi=150)
    for k, r in enumerate(explained):
        b = r["breakdown"]
        values = [b["per_step"].get(t, 0.0) for t in terms] + [b["return_per_step"]]
        y = np.arange(len(labels)) + (k - (len(explained) - 1) / 2) * height
        ax.barh(y, values, height=height, color=agent_color(r["agent"]),
                label=f"{r['agent']} (seed {b['seed']}, {b['mean_length']:.0f} steps)")
    ax.set_yticks(np.arange(len(labels)), labels)
    ax.invert_yaxis()
    ax.axvline(0.0, color="black", linewidth=0.6)
    ax.set_xlabel("reward per step (best seed's final episodes)")
    ax.set_title(title, fontsize=10, fontweight="bold")
    ax.spines["top"].set_visible(False)
    ax.spines["right"].set_visible(False)
    ax.grid(True, axis="x", alpha=0.3, linewidth=0.6)
    ax.legend(frameon=False, fontsize=7, loc="upper center", bbox_to_anchor=(0.4, -0.12), ncol=min(3, len(explained)))
    return save_png(fig, path)


def metric_series(entry: Mapping[str, Any], name: str) -> dict[str, list[float]] | None:
    """One task metric of an entry over training: steps, and mean and SD over seeds of each
    evaluation point's per-seed values (``curve[i].metrics``), from the end of a play phase as
    the return's curve (:func:`musclebench.leaderboard.entry_series`); None without it."""

    play = (entry.get("protocol") or {}).get("play_steps") or 0
    points = [p for p in entry["curve"] if p["step"] >= play and name in (p.get("metrics") or {})]
    if not points:
        return None
    values = [np.asarray(p["metrics"][name], dtype=float) for p in points]
    return {"steps": [int(p["step"]) for p in points], "mean": [float(v.mean()) for v in values],
            "std": [float(v.std()) for v in values]}


def plot_task_metric_curves(env_results: Sequence[tuple[Path, Mapping[str, Any]]], path: Path, title: str) -> Path | None:
    """One panel per task metric the entries record at their evaluation points (a walk's
    distance, fall rate and forward velocity; a manipulation's success and errors): each
    agent's mean ± SD over seeds against steps, in its colour. Where a return says how much,
    these say whether the policies do the task as they train. None when no entry records one."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    from musclebench.leaderboard import agent_color

    entries = [result for _, result in env_results]
    recorded = {n for e in entries for p in e["curve"] for n in (p.get("metrics") or {})}
    names = [n for n in METRIC_LABELS if n in recorded] + sorted(recorded - set(METRIC_LABELS))
    if not names:
        return None
    fig, axes = plt.subplots(1, len(names), figsize=(3.4 * len(names), 3.0), dpi=150, squeeze=False)
    for ax, name in zip(axes[0], names, strict=True):
        for entry in entries:
            series = metric_series(entry, name)
            if series is None:
                continue
            steps, mean, std = (np.asarray(series[k], dtype=float) for k in ("steps", "mean", "std"))
            color = agent_color(entry["agent"])
            low, high = mean - std, mean + std
            if name.endswith("_rate"):  # a rate's band stays in [0, 1]
                low, high = np.clip(low, 0.0, 1.0), np.clip(high, 0.0, 1.0)
            ax.plot(steps, mean, color=color, linewidth=1.4, label=entry["agent"])
            ax.fill_between(steps, low, high, color=color, alpha=0.2, linewidth=0)
        ax.set_title(METRIC_LABELS.get(name, name), fontsize=9)
        ax.set_xlabel("Timesteps", fontsize=8)
        ax.ticklabel_format(axis="x", style="sci", scilimits=(0, 0))
        ax.tick_params(labelsize=7)
        ax.spines["top"].set_visible(False)
        ax.spines["right"].set_visible(False)
        ax.grid(True, alpha=0.3, linewidth=0.6)
    axes[0][0].legend(frameon=False, fontsize=7)
    fig.suptitle(title, fontsize=10, fontweight="bold")
    return save_png(fig, path)
