"""Analysis of the dynamical synergistic representation (paper Figure 5a, Figures A.1 to A.3).

``analyze(env_id, out_dir)`` runs one rollout per seed of the largest sample size (the rollout of
``n`` frames is the prefix of a longer one with the same seed, so every smaller sample size is a
prefix), clusters every prefix, and writes:

* ``grouping_matrix.png``: ``P``, the probability over seeds that two muscles share a group,
  at the largest sample size, muscles ordered left leg then right leg (Figure 5a);
* ``grouping_matrix_sizes.png``: ``P_n`` at a few sample sizes (Figure A.2);
* ``convergence.png``: ``||P_n - P_max||_F`` against the sample size ``n`` (Figure A.3);
* ``cluster_count.png``: maximum and minimum distance between medoids against K (Figure A.1a);
* ``tsne.png``: t-SNE of the muscles from the distance matrix, coloured by group (Figure A.1b);
* ``summary.json`` and ``summary.md``: every number behind the figures, symmetry counts, timings.

Seeds run in parallel processes (``workers``); each returns only labels and one distance matrix.
"""
from __future__ import annotations

import concurrent.futures
import json
import multiprocessing
import time
from pathlib import Path
from typing import Any

import numpy as np

from synergy.clustering import cluster, most_frequent_loss_choice
from synergy.generate import COMMAND
from synergy.grouping import same_group_matrix, side_of
from synergy.parameters import RESTARTS, check_group_count, defaults_for
from synergy.rollout import rollout
from synergy.similarity import check_similarity, distance_matrix, similarity_matrix

BASE_SAMPLE_SIZE = 100  # the paper's sizes: 100 * 2^k up to the largest


def sample_sizes(max_steps: int, base: int = BASE_SAMPLE_SIZE) -> list[int]:
    if max_steps < base:
        raise ValueError(f"the largest sample size must be at least {base} frames, got {max_steps}")
    sizes = []
    n = base
    while n < max_steps:
        sizes.append(n)
        n *= 2
    sizes.append(max_steps)
    return sizes


def symmetry(groups: list[list[int]], names: tuple[str, ...]) -> dict[str, int]:
    """How many groups mix both legs, and how many have their left/right mirror as a group."""
    sides = [side_of(n) for n in names]
    both = sum(1 for g in groups if {sides[i] for i in g} >= {"l", "r"})
    index = {n: i for i, n in enumerate(names)}
    group_sets = {frozenset(g) for g in groups}
    mirrored = 0
    one_sided = 0
    for g in groups:
        g_sides = {sides[i] for i in g}
        if len(g_sides) != 1 or None in g_sides:
            continue
        one_sided += 1
        flipped = {"l": "r", "r": "l"}
        mirror = {index.get(names[i][:-1] + flipped[sides[i]]) for i in g}
        if None not in mirror and frozenset(mirror) in group_sets:
            mirrored += 1
    return {"groups": len(groups), "groups_with_both_legs": both, "one_leg_groups": one_sided, "one_leg_groups_with_mirror": mirrored}


def _seed_job(job: dict[str, Any]) -> dict[str, Any]:
    start = time.perf_counter()
    lengths, sim, info = rollout(job["env"], steps=job["max_steps"], seed=job["seed"])
    rollout_seconds = time.perf_counter() - start
    groups_by_size = {}
    start = time.perf_counter()
    distance = None
    upstream_rule_same = None
    for n in job["sizes"]:
        distance = distance_matrix(similarity_matrix(lengths[:n], kind=job["similarity"]))
        last = n == job["sizes"][-1]
        clustering = cluster(distance, job["groups"], restarts=job["restarts"], seed=job["seed"], keep_all=last)
        groups_by_size[n] = clustering.groups
        if last:
            upstream_rule_same = most_frequent_loss_choice(clustering) == clustering.groups
    cluster_seconds = time.perf_counter() - start
    criterion = []
    for k in job["k_values"]:
        clustering = cluster(distance, k, restarts=job["criterion_restarts"], seed=job["seed"])
        medoid_distances = distance[np.ix_(clustering.medoids, clustering.medoids)][np.triu_indices(k, 1)]
        criterion.append((float(medoid_distances.max()), float(medoid_distances.min())))
    return {
        "seed": job["seed"],
        "names": sim.muscle_names,
        "label": sim.label,
        "model_key": sim.model_key,
        "info": info,
        "groups_by_size": groups_by_size,
        "distance": distance.astype(np.float32),
        "criterion": criterion,
        "rollout_seconds": rollout_seconds,
        "cluster_seconds": cluster_seconds,
        "upstream_rule_same": upstream_rule_same,
    }


def analyze(
    env_id: str,
    out_dir: str | Path,
    *,
    max_steps: int = 102_400,
    seeds: int = 10,
    workers: int = 2,
    groups: int | None = None,
    k_max: int | None = None,
    criterion_restarts: int = 5,
    restarts: int = RESTARTS,
    similarity: str = "cosine",
    progress: bool = True,
) -> dict[str, Any]:
    from musclebench import registry

    entry = registry.get(env_id)
    env_id = entry.standard_id
    defaults = defaults_for(entry.model)
    groups = defaults.groups if groups is None else groups
    check_group_count(groups, entry.n_muscles, env_id)
    if seeds < 1:
        raise ValueError(f"seeds must be at least 1, got {seeds}")
    check_similarity(similarity)
    sizes = sample_sizes(max_steps)
    k_max = entry.n_muscles - 1 if k_max is None else min(k_max, entry.n_muscles - 1)
    k_values = list(range(2, k_max + 1))
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    jobs = [
        {"env": env_id, "seed": s, "max_steps": max_steps, "sizes": sizes, "groups": groups, "restarts": restarts,
         "k_values": k_values, "criterion_restarts": criterion_restarts, "similarity": similarity}
        for s in range(seeds)
    ]
    start = time.perf_counter()
    results = []
    if workers <= 1:
        for job in jobs:
            results.append(_seed_job(job))
            if progress:
                print(f"seed {job['seed']} done ({time.perf_counter() - start:.0f} s)", flush=True)
    else:
        with concurrent.futures.ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn")) as pool:
            for result in pool.map(_seed_job, jobs):
                results.append(result)
                if progress:
                    print(f"seed {result['seed']} done ({time.perf_counter() - start:.0f} s)", flush=True)
    wall_seconds = time.perf_counter() - start
    names = results[0]["names"]
    n_muscles = len(names)

    grouping = {n: np.mean([same_group_matrix(r["groups_by_size"][n], n_muscles) for r in results], axis=0) for n in sizes}
    final = grouping[sizes[-1]]
    frobenius = [float(np.linalg.norm(grouping[n] - final)) for n in sizes]
    criterion = np.array([r["criterion"] for r in results])  # (seeds, K, 2)
    seed0 = results[0]
    symmetry_seed0 = symmetry(seed0["groups_by_size"][sizes[-1]], names)
    symmetry_all = [symmetry(r["groups_by_size"][sizes[-1]], names) for r in results]
    identical = sum(r["groups_by_size"][sizes[-1]] == seed0["groups_by_size"][sizes[-1]] for r in results)
    off_diagonal = ~np.eye(n_muscles, dtype=bool)
    summary = {
        "env": env_id,
        "model": entry.model,
        "n_muscles": n_muscles,
        "groups": groups,
        "similarity": similarity,
        "seeds": seeds,
        "largest_sample_size": sizes[-1],
        "sample_sizes": sizes,
        "frobenius_to_largest": frobenius,
        "frobenius_to_largest_normalized": [f / n_muscles for f in frobenius],
        "pairs_certain_at_largest": float(np.mean((final[off_diagonal] == 0) | (final[off_diagonal] == 1))),
        "seeds_with_grouping_identical_to_seed0": int(identical),
        "upstream_restart_rule_agrees": [bool(r["upstream_rule_same"]) for r in results],
        "symmetry_seed0": symmetry_seed0,
        "muscles": list(names),
        "groups_seed0": seed0["groups_by_size"][sizes[-1]],
        "groups_with_both_legs_per_seed": [s["groups_with_both_legs"] for s in symmetry_all],
        "mirrored_groups_per_seed": [s["one_leg_groups_with_mirror"] for s in symmetry_all],
        "criterion_k": k_values,
        "criterion_max_mean": criterion[:, :, 0].mean(axis=0).tolist() if k_values else [],
        "criterion_min_mean": criterion[:, :, 1].mean(axis=0).tolist() if k_values else [],
        "criterion_restarts": criterion_restarts,
        "rollout_seconds_per_seed": [round(r["rollout_seconds"], 2) for r in results],
        "cluster_seconds_per_seed": [round(r["cluster_seconds"], 2) for r in results],
        "workers": workers,
        "wall_seconds": round(wall_seconds, 1),
        "rollout": {k: v for k, v in seed0["info"].items() if k != "steps"},
        "command": (
            f"{COMMAND} analyze --env {env_id} --out {out_dir} --steps {max_steps} --seeds {seeds} "
            f"--workers {workers} --groups {groups} --criterion-restarts {criterion_restarts}"
            + (f" --k-max {k_max}" if k_max != entry.n_muscles - 1 else "")
            + (f" --similarity {similarity}" if similarity != "cosine" else "")
        ),
    }
    from synergy.figures import write_figures

    write_figures(out_dir, summary, grouping, seed0, names)
    (out_dir / "summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    (out_dir / "summary.md").write_text(summary_markdown(summary))
    return summary


def summary_markdown(summary: dict[str, Any]) -> str:
    rows = "\n".join(
        f"| {n} | {f:.3f} | {f / summary['n_muscles']:.4f} |"
        for n, f in zip(summary["sample_sizes"], summary["frobenius_to_largest"])
    )
    sym = summary["symmetry_seed0"]
    return (
        f"# DynSyn representation analysis: {summary['env']}\n\n"
        f"{summary['n_muscles']} muscles, {summary['groups']} groups, {summary['seeds']} seeds, "
        f"largest sample {summary['largest_sample_size']} frames.\n\n"
        f"Command: `{summary['command']}`\n\n"
        f"| samples n | ‖P_n − P_max‖_F | / n_muscles |\n|---|---|---|\n{rows}\n\n"
        f"- Pairs whose P is exactly 0 or 1 at the largest sample: {summary['pairs_certain_at_largest']:.4f}\n"
        f"- Seeds whose grouping equals seed 0's: {summary['seeds_with_grouping_identical_to_seed0']} of {summary['seeds']}\n"
        f"- Upstream's most-frequent-loss rule picks the same grouping as lowest loss: "
        f"{sum(summary['upstream_restart_rule_agrees'])} of {summary['seeds']} seeds\n"
        f"- Symmetry (seed 0): {sym['groups_with_both_legs']} of {sym['groups']} groups contain muscles of both legs; "
        f"{sym['one_leg_groups_with_mirror']} of {sym['one_leg_groups']} one-leg groups have their mirror image as a group\n"
        f"- Groups with both legs, per seed: {summary['groups_with_both_legs_per_seed']}\n"
        f"- Rollout seconds per seed: {summary['rollout_seconds_per_seed']} ({summary['workers']} workers, "
        f"{summary['wall_seconds']} s wall)\n"
    )
