"""Step 3 of Algorithm 1: k-medoids (FasterPAM) on the precomputed distance, and the choice of restart.

``restarts`` random initializations (seeds ``seed, seed + 1, ...``), one thread each so that the
result does not depend on the machine's core count; the run with the lowest loss is kept (ties:
the first). Upstream keeps the loss value that occurs most often among its 20 runs
(:func:`most_frequent_loss_choice`); the lowest loss is the objective k-medoids minimizes. At
``N_s = 5e5`` the two rules picked the same grouping for 7 of 10 seeds on Legs and 4 of 10 on
MyoLegs (docs/dynsyn_representation.md).
"""
from __future__ import annotations

import dataclasses
from collections import Counter

import numpy as np

from synergy.grouping import groups_from_labels
from synergy.parameters import MAX_ITER, RESTARTS, check_group_count

RESTART_SELECTION = "lowest loss (first on ties)"


@dataclasses.dataclass(frozen=True)
class Clustering:
    groups: list[list[int]]  # canonical (synergy.grouping)
    medoids: list[int]  # medoid of each group, in group order
    loss: float
    restart_losses: list[float]
    chosen_restart: int
    restart_groups: list[list[list[int]]] | None = None  # every restart's groups, when asked for


def cluster(
    distance: np.ndarray, groups: int, *, restarts: int = RESTARTS, seed: int = 0, max_iter: int = MAX_ITER, keep_all: bool = False
) -> Clustering:
    """FasterPAM on the precomputed distance, ``restarts`` random starts, lowest loss kept."""
    import kmedoids

    n = distance.shape[0]
    check_group_count(groups, n)
    if restarts < 1:
        raise ValueError(f"restarts must be at least 1, got {restarts}")
    distance = np.ascontiguousarray(distance, dtype=np.float64)
    best = None
    losses = []
    every = [] if keep_all else None
    for restart in range(restarts):
        result = kmedoids.fasterpam(distance, groups, max_iter=max_iter, init="random", random_state=seed + restart, n_cpu=1)
        loss = float(result.loss)
        losses.append(loss)
        if every is not None:
            every.append(groups_from_labels(np.asarray(result.labels), np.asarray(result.medoids))[0])
        if best is None or loss < best[0]:
            best = (loss, restart, np.asarray(result.labels), np.asarray(result.medoids))
    loss, chosen, labels, medoids = best
    group_list, medoid_list = groups_from_labels(labels, medoids)
    return Clustering(group_list, medoid_list, loss, losses, chosen, every)


def most_frequent_loss_choice(clustering: Clustering) -> list[list[int]]:
    """Upstream's rule: the loss value that occurs most often (ties: smallest), its first run.

    Needs ``cluster(..., keep_all=True)``.
    """
    if clustering.restart_groups is None:
        raise ValueError("upstream's restart rule needs every restart's groups: cluster(..., keep_all=True)")
    rounded = [round(v, 9) for v in clustering.restart_losses]
    counts = Counter(rounded)
    top = max(counts.values())
    value = min(v for v, c in counts.items() if c == top)
    return clustering.restart_groups[rounded.index(value)]
