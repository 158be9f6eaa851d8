"""The figures of :func:`synergy.analysis.analyze` (paper Figure 5a, Figures A.1 to A.3), as PNG files.

Rendering only: every number comes from the summary and the per-seed results ``analyze`` made.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from synergy.grouping import display_order, group_of_muscle, side_of


def write_figures(out_dir: Path, summary: dict[str, Any], grouping: dict[int, np.ndarray], seed0: dict[str, Any], names) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sizes = summary["sample_sizes"]
    order = display_order(names)
    n_left = sum(1 for n in names if side_of(n) == "l")
    title = f"{summary['env'].split('/')[-1]}, {summary['groups']} groups, {summary['seeds']} seeds"

    def heatmap(ax, matrix, label):
        image = ax.imshow(matrix[np.ix_(order, order)], cmap="viridis", vmin=0, vmax=1, interpolation="nearest")
        if n_left:
            for position in (n_left - 0.5,):
                ax.axhline(position, color="w", lw=0.6)
                ax.axvline(position, color="w", lw=0.6)
        ax.set_title(label, fontsize=9)
        ax.set_xticks([])
        ax.set_yticks([])
        return image

    fig, ax = plt.subplots(figsize=(5.2, 4.5), dpi=100)
    image = heatmap(ax, grouping[sizes[-1]], f"P (same group), {sizes[-1]} samples\n{title}")
    if n_left:
        ax.set_xlabel("left leg | right leg (mirrored order)")
        ax.set_ylabel("left leg | right leg")
    fig.colorbar(image, ax=ax, fraction=0.046)
    fig.tight_layout()
    fig.savefig(out_dir / "grouping_matrix.png")
    plt.close(fig)

    shown = [n for n in (100, 1600, 25600) if n in grouping] + [sizes[-1]]
    fig, axes = plt.subplots(1, len(shown), figsize=(2.4 * len(shown), 2.6), dpi=100)
    for ax, n in zip(np.atleast_1d(axes), shown):
        heatmap(ax, grouping[n], f"n = {n}")
    fig.suptitle(f"P_n at sample sizes n ({title})", fontsize=9)
    fig.tight_layout()
    fig.savefig(out_dir / "grouping_matrix_sizes.png")
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(5, 3.4), dpi=100)
    ax.semilogx(sizes[:-1], summary["frobenius_to_largest"][:-1], "o-")
    ax.set_xlabel("samples n (frames)")
    ax.set_ylabel(f"||P_n - P_{sizes[-1]}||_F")
    ax.set_title(f"Convergence of the grouping matrix\n{title}", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out_dir / "convergence.png")
    plt.close(fig)

    if summary["criterion_k"]:
        fig, ax = plt.subplots(figsize=(5, 3.4), dpi=100)
        ks = summary["criterion_k"]
        ax.plot(ks, summary["criterion_max_mean"], label="max distance between medoids")
        ax.plot(ks, summary["criterion_min_mean"], label="min distance between medoids")
        ax.axvline(summary["groups"], color="k", ls="--", lw=0.8, label=f"N_g = {summary['groups']}")
        ax.set_xlabel("number of groups K")
        ax.set_ylabel("distance 1 - R")
        ax.set_title(f"Cluster-count criterion (mean over {summary['seeds']} seeds)", fontsize=9)
        ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)
        fig.tight_layout()
        fig.savefig(out_dir / "cluster_count.png")
        plt.close(fig)

    from sklearn.manifold import TSNE

    distance = seed0["distance"].astype(np.float64)
    perplexity = min(30.0, (len(names) - 1) / 3.0)
    embedding = TSNE(n_components=2, metric="precomputed", init="random", perplexity=perplexity, random_state=0).fit_transform(distance)
    groups = seed0["groups_by_size"][sizes[-1]]
    labels = group_of_muscle(groups, len(names))
    fig, ax = plt.subplots(figsize=(5.2, 4.5), dpi=100)
    markers = {"l": "o", "r": "^", None: "s"}
    for side, marker in markers.items():
        mask = np.array([side_of(n) == side for n in names])
        if mask.any():
            ax.scatter(embedding[mask, 0], embedding[mask, 1], c=labels[mask], cmap="tab20", vmin=0, vmax=len(groups) - 1,
                       marker=marker, s=22, edgecolors="k", linewidths=0.3,
                       label={"l": "left (_l)", "r": "right (_r)", None: "other"}[side])
    ax.set_title(f"t-SNE of the distance 1 - R (seed 0), colour = group\n{title}", fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out_dir / "tsne.png")
    plt.close(fig)
