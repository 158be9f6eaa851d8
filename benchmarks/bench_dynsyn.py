"""DynSyn representation generation against raw physics, per model.

    python benchmarks/bench_dynsyn.py [--frames 2000] [--models myolegs legs ...] [--repeats 3]

For each model (its standard env) this measures, in the same process and from the same
initial state:

* ``rollout``: the generation loop (:func:`rollout_muscle_lengths`: velocity draws, holds,
  recording every frame into the preallocated buffer);
* ``raw_same``: the same physics trajectory with nothing else: the velocity draws precomputed,
  the holds applied, ``mj_step(model, data, nstep=frame_skip)`` per frame, nothing recorded;
* ``raw_free``: ``mj_step(model, data, nstep=frame_skip)`` per frame from the same start with no
  intervention at all (the body falls; a different trajectory, shown for scale).

It prints the ratios rollout / raw_same (target <= 1.2) and rollout / raw_free, the time of the
similarity and clustering stages at the default ``N_s``, and the time a default generation
(``N_s = 5e5``) would take, EXTRAPOLATED from the measured per-frame time (labelled as such).
The best of ``repeats`` runs is reported for each timing.
"""
from __future__ import annotations

import argparse
import time

import mujoco
import numpy as np

from synergy.clustering import cluster
from synergy.parameters import MODEL_DEFAULTS
from synergy.rollout import plan_holds, rollout_muscle_lengths, simulation_from_env
from synergy.similarity import distance_matrix, similarity_matrix


def _best(fn, repeats: int) -> float:
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def bench_model(model_key: str, frames: int, repeats: int) -> dict:
    from musclebench import registry

    entry = next(e for e in registry.entries() if e.model == model_key and e.standard is None)
    defaults = MODEL_DEFAULTS[model_key]
    sim = simulation_from_env(entry.id, 0)
    model, data = sim.model, sim.data
    plan = plan_holds(sim, defaults.held_joints, defaults.lift)
    start_state = np.empty(mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_INTEGRATION))
    mujoco.mj_getState(model, data, start_state, mujoco.mjtState.mjSTATE_INTEGRATION)

    def restore():
        mujoco.mj_setState(model, data, start_state, mujoco.mjtState.mjSTATE_INTEGRATION)
        mujoco.mj_forward(model, data)

    lengths_holder = {}

    def run_rollout():
        restore()
        lengths_holder["x"], _ = rollout_muscle_lengths(
            sim, steps=frames, amplitude=defaults.amplitude, period=defaults.period, seed=0, plan=plan, excitation=0.0759
        )

    rng = np.random.Generator(np.random.PCG64(0))
    draws = rng.random((frames // defaults.period + 1, plan.randomized_dofs.size)) * 2 * defaults.amplitude - defaults.amplitude

    def run_raw_same():
        restore()
        data.ctrl[sim.muscle_ids] = 0.0759
        qpos, qvel, fs = data.qpos, data.qvel, sim.frame_skip
        for t in range(frames):
            if t % defaults.period == 0:
                qvel[plan.randomized_dofs] = draws[t // defaults.period]
            qpos[plan.held_qpos] = plan.held_qpos_values
            qvel[plan.held_dofs] = 0.0
            mujoco.mj_step(model, data, fs)

    def run_raw_free():
        restore()
        fs = sim.frame_skip
        for _ in range(frames):
            mujoco.mj_step(model, data, fs)

    rollout = _best(run_rollout, repeats)
    raw_same = _best(run_raw_same, repeats)
    raw_free = _best(run_raw_free, repeats)

    # Similarity and clustering at the default N_s: tile the measured rollout to 5e5 frames
    # (their cost depends only on the array shape and the number of muscles).
    tiled = np.resize(lengths_holder["x"], (defaults.steps, sim.muscle_ids.size)).astype(np.float32)
    start = time.perf_counter()
    similarity = similarity_matrix(tiled)
    similarity_seconds = time.perf_counter() - start
    start = time.perf_counter()
    cluster(distance_matrix(similarity), defaults.groups)
    cluster_seconds = time.perf_counter() - start
    per_frame = rollout / frames
    return {
        "model": model_key, "env": entry.id, "muscles": int(sim.muscle_ids.size), "frames": frames,
        "rollout_us_per_frame": per_frame * 1e6, "raw_same_us_per_frame": raw_same / frames * 1e6,
        "raw_free_us_per_frame": raw_free / frames * 1e6,
        "ratio_vs_raw_same": rollout / raw_same, "ratio_vs_raw_free": rollout / raw_free,
        "similarity_s_at_default": similarity_seconds, "cluster_s_at_default": cluster_seconds,
        "extrapolated_default_generation_s": per_frame * defaults.steps + similarity_seconds + cluster_seconds,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--frames", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--models", nargs="*", default=None, help="model keys (default: every registered model)")
    args = parser.parse_args()
    from musclebench import registry

    models = args.models or sorted({e.model for e in registry.entries()})
    print("| model | muscles | rollout µs/frame | raw same-trajectory µs/frame | ratio (target <= 1.2) | raw free-fall µs/frame | ratio | similarity s @5e5 | clustering s | default N_s=5e5 generation (EXTRAPOLATED) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for model_key in models:
        r = bench_model(model_key, args.frames, args.repeats)
        print(
            f"| {r['model']} | {r['muscles']} | {r['rollout_us_per_frame']:.0f} | {r['raw_same_us_per_frame']:.0f} | "
            f"{r['ratio_vs_raw_same']:.3f} | {r['raw_free_us_per_frame']:.0f} | {r['ratio_vs_raw_free']:.2f} | "
            f"{r['similarity_s_at_default']:.2f} | {r['cluster_s_at_default']:.2f} | "
            f"{r['extrapolated_default_generation_s'] / 60:.1f} min |",
            flush=True,
        )


if __name__ == "__main__":
    main()
