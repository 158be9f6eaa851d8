"""The reference pipeline's figure files: the atomic PNG writer, and the rollout sheet.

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

from collections.abc import Sequence
from pathlib import Path

import numpy as np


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
