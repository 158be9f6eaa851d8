"""Algorithm 1 of the paper, end to end: rollout, similarity, clustering, the :class:`Grouping`.

``generate(env_id, seed=s)`` is a pure function of the model and the seed; ``generate_sweep``
clusters one rollout for several numbers of groups (the cluster-count ablation, Figure 7a). The steps live in
:mod:`synergy.rollout`, :mod:`synergy.similarity` and :mod:`synergy.clustering`; the per-model
parameters in :mod:`synergy.parameters`. The grouping records in ``params`` every parameter,
the package versions and the command that regenerates it (:func:`command_line`).
"""
from __future__ import annotations

import importlib.metadata
from collections.abc import Callable, Sequence
from typing import Any

from synergy.clustering import RESTART_SELECTION, cluster
from synergy.grouping import Grouping
from synergy.parameters import MAX_ITER, RESTARTS, SEGMENT_LENGTH, check_group_count, resolve_parameters
from synergy.rollout import Simulation, rollout
from synergy.similarity import SIMILARITIES, check_similarity, distance_matrix, similarity_matrix

# The command recorded in each file: the one the README documents (``python -m synergy`` is the
# same command line), so a regenerated file is the shipped file byte for byte.
COMMAND = "python -m agents.dynsyn"


def command_line(env_id: str, groups: int, steps: int, seed: int, extra: dict[str, Any]) -> str:
    """The command that regenerates a file (the output path aside)."""
    parts = [f"{COMMAND} generate", f"--env {env_id}", f"--groups {groups}", f"--steps {steps}", f"--seed {seed}"]
    parts += [f"--{k.replace('_', '-')} {v:g}" if isinstance(v, float) else f"--{k.replace('_', '-')} {v}" for k, v in extra.items()]
    return " ".join(parts)


def _versions() -> dict[str, str]:
    out = {}
    for package in ("musclebench", "mujoco", "numpy", "kmedoids"):
        try:
            out[package] = importlib.metadata.version(package)
        except importlib.metadata.PackageNotFoundError:
            out[package] = "unknown"
    return out


def generate(env_id: str, *, groups: int | None = None, **options: Any) -> Grouping:
    """Algorithm 1 on the model of ``env_id`` (its standard task); a pure function of the seed.

    ``options`` are those of :func:`generate_sweep` (``steps``, ``seed``, ``amplitude``,
    ``period``, ``restarts``, ``action``, ``similarity``, ``model_provider``, ``progress``);
    parameters left ``None`` take the model's defaults from ``synergy.parameters.MODEL_DEFAULTS``.
    ``similarity="pearson"`` centres the lengths per segment (see ``similarity_matrix``).
    ``model_provider(seed) -> Simulation`` replaces the env's model (tests, custom models).
    """
    (grouping,) = generate_sweep(env_id, [groups], **options)
    return grouping


def generate_sweep(
    env_id: str,
    groups: Sequence[int | None],
    *,
    steps: int | None = None,
    seed: int = 0,
    amplitude: float | None = None,
    period: int | None = None,
    restarts: int = RESTARTS,
    action: float = 0.0,
    similarity: str = "cosine",
    model_provider: Callable[[int], Simulation] | None = None,
    progress: Callable[[int], Any] | None = None,
) -> list[Grouping]:
    """Algorithm 1 for several numbers of groups from ONE rollout and one distance matrix.

    The rollout and the similarity do not depend on the number of groups (only step 3 does), so
    ``generate_sweep(env, [K1, K2])[i]`` is exactly ``generate(env, groups=Ki)``, byte for byte
    in its file, at the cost of one rollout. ``None`` in ``groups`` is the model's N_g.
    """
    check_similarity(similarity)  # before the rollout, not after it
    groups = list(groups)
    if not groups:
        raise ValueError("generate_sweep needs at least one number of groups")
    for count in groups:
        if count is not None:  # type and lower bound before the rollout, upper bound once the model is known
            check_group_count(count)
    if restarts < 1:
        raise ValueError(f"restarts must be at least 1, got {restarts}")
    lengths, sim, info = rollout(
        env_id, steps=steps, seed=seed, amplitude=amplitude, period=period, action=action,
        model_provider=model_provider, progress=progress,
    )
    counts = [resolve_parameters(sim.model_key, groups=count, steps=1, amplitude=0.0, period=1).groups for count in groups]
    for count in counts:
        check_group_count(count, lengths.shape[1], sim.label)
    distance = distance_matrix(similarity_matrix(lengths, SEGMENT_LENGTH, kind=similarity))
    del lengths
    n_segments = info["steps"] // SEGMENT_LENGTH
    extra: dict[str, Any] = {}
    if amplitude is not None:
        extra["amplitude"] = info["amplitude"]
    if period is not None:
        extra["period"] = info["period"]
    if restarts != RESTARTS:
        extra["restarts"] = restarts
    if action != 0.0:
        extra["action"] = float(action)
    if similarity != "cosine":
        extra["similarity"] = similarity
    out = []
    for n_groups in counts:
        clustering = cluster(distance, n_groups, restarts=restarts, seed=seed)
        params = {
            **info,
            "seed": seed,
            "groups": n_groups,
            "segment_length": SEGMENT_LENGTH,
            "segments": n_segments,
            "frames_used": n_segments * SEGMENT_LENGTH,
            "normalization": "min-max per muscle over all frames",
            "similarity": SIMILARITIES[similarity],
            "distance": "max(1 - R, 0), zero diagonal",
            "clustering": "kmedoids.fasterpam, init random, random_state seed + restart, n_cpu 1",
            "restarts": restarts,
            "max_iter": MAX_ITER,
            "restart_selection": RESTART_SELECTION,
            "chosen_restart": clustering.chosen_restart,
            "restart_losses": [round(v, 9) for v in clustering.restart_losses],
            "command": command_line(sim.label, n_groups, info["steps"], seed, extra) if model_provider is None else None,
            "versions": _versions(),
        }
        out.append(Grouping(
            env=sim.label, model=sim.model_key, muscles=sim.muscle_names, groups=clustering.groups,
            medoids=clustering.medoids, loss=round(clustering.loss, 9), params=params,
        ))
    return out
