"""Ostrich-Run step cost: Gymnasium env and dm_control environment against raw ``mj_step``.

Run as a script (``python benchmarks/bench_ostrich.py``); it prints the seconds per control
step of each path and the ratios, all measured in the same run:

* ``raw``: ``data.ctrl[:] = sigmoid(action); mujoco.mj_step(model, data, nstep=4)``;
* ``gymnasium``: ``OstrichRunEnv.step`` (the unwrapped env; target <= 1.15 x raw);
* ``gymnasium.make``: the same through ``gymnasium.make``'s wrappers;
* ``dm_control``: ``ostrich.load().step`` (``legacy_step=False``, the default of ``load``);
* ``dm_control legacy``: the same with dm_control's legacy step, for reference.

Every path starts each block from the same reset state and applies the same actions, so the
physics is identical (the trajectories are the same bit for bit) and the ratios measure only
the overhead around ``mj_step``. Falls are disabled so that no path resets inside a block.
The paths take turns in chunks of steps, timed in thread CPU time; each chunk counts with its
fastest repetition, which keeps the comparison fair on a machine shared with other processes.
"""
from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import mujoco
import numpy as np

if "MUSCLEBENCH_ASSETS" not in os.environ:
    _shared = Path(__file__).resolve().parents[2] / "shared" / "assets"
    if _shared.is_dir():
        os.environ["MUSCLEBENCH_ASSETS"] = str(_shared)

import gymnasium  # noqa: E402

import musclebench  # noqa: E402,F401
from musclebench.envs import ostrich  # noqa: E402
from musclebench.envs.actions import normalize_action  # noqa: E402

NO_FALLS = {"min_head_height": -np.inf, "min_pelvis_height": -np.inf, "torso_angle_range": (-np.inf, np.inf)}


def main(steps: int = 300, repeats: int = 5, seed: int = 0, chunk: int = 10) -> dict[str, float]:
    env = ostrich.OstrichRunEnv(**NO_FALLS)
    wrapped = gymnasium.make("musclebench/OstrichRun-v0", **NO_FALLS)
    dm_env = ostrich.load(**NO_FALLS)
    dm_legacy = ostrich.load(environment_kwargs={"legacy_step": True}, **NO_FALLS)
    model = env.model
    raw_data = mujoco.MjData(model)

    env.reset(seed=seed)
    qpos0 = env.data.qpos.copy()
    actions = np.random.default_rng(seed).uniform(-1, 1, (steps, env.n_muscles)).astype(np.float32)
    # Exactly the env's arithmetic (float32 action into the float64 ctrl), so raw follows the
    # same trajectory bit for bit.
    ctrls = np.empty((steps, model.nu))
    for action, ctrl in zip(actions, ctrls):
        normalize_action(action, out=ctrl)

    def reset_raw():
        mujoco.mj_resetData(model, raw_data)
        raw_data.qpos[:] = qpos0
        mujoco.mj_forward(model, raw_data)

    def raw_step(ctrl):
        raw_data.ctrl[:] = ctrl
        mujoco.mj_step(model, raw_data, nstep=env.frame_skip)

    def reset_dm(environment):
        environment.reset()
        with environment.physics.reset_context():
            environment.physics.data.qpos[:] = qpos0
            environment.physics.data.qvel[:] = 0.0

    paths = {
        "raw": (reset_raw, raw_step, ctrls),
        "gymnasium": (lambda: env.reset(seed=seed), env.step, actions),
        "gymnasium.make": (lambda: wrapped.reset(seed=seed), wrapped.step, actions),
        "dm_control": (lambda: reset_dm(dm_env), dm_env.step, actions),
        "dm_control legacy": (lambda: reset_dm(dm_legacy), dm_legacy.step, actions),
    }
    final_qpos = {
        "raw": raw_data.qpos,
        "gymnasium": env.data.qpos,
        "gymnasium.make": wrapped.unwrapped.data.qpos,
        "dm_control": dm_env.physics.data.qpos,
        "dm_control legacy": dm_legacy.physics.data.qpos,
    }
    # The paths take turns, ``chunk`` steps each (steps i..i+chunk of every path, then the next
    # chunk), so a burst of load from other processes hits all paths alike while each path's
    # data stays in cache for its chunk. Time is this thread's CPU time (time descheduled does
    # not count). Every path runs the same steps with the same physics.
    n_chunks = steps // chunk
    seconds = {name: np.zeros((repeats, n_chunks)) for name in paths}
    same_trajectory = {name: True for name in paths}
    for block in range(repeats):
        for reset, _, _ in paths.values():
            reset()
        for c in range(n_chunks):
            for name, (_, step, inputs) in paths.items():
                start = time.thread_time()
                for i in range(c * chunk, (c + 1) * chunk):
                    step(inputs[i])
                seconds[name][block, c] = (time.thread_time() - start) / chunk
        for name in paths:
            same_trajectory[name] &= bool(np.array_equal(final_qpos[name], final_qpos["raw"]))

    # Each chunk's least-disturbed repetition (the minimum over blocks) filters out preemption
    # and cache flushes by other processes; a path's cost is the sum over chunks of those minima.
    best = {name: times.min(axis=0).sum() / n_chunks for name, times in seconds.items()}
    summary = {name: best[name] / best["raw"] for name in paths}
    print(
        f"Ostrich-Run, {repeats} blocks x {n_chunks * chunk} control steps in chunks of {chunk}, "
        f"{model.nu} muscles, mj_step(nstep={env.frame_skip})"
    )
    print(f"{'path':<20}{'us/step':>10}{'x raw':>8}{'x gymnasium':>13}{'us over raw':>13}  same final qpos as raw")
    for name in paths:
        print(
            f"{name:<20}{best[name] * 1e6:>10.1f}{best[name] / best['raw']:>8.3f}"
            f"{best[name] / best['gymnasium']:>13.3f}{(best[name] - best['raw']) * 1e6:>13.1f}"
            f"  {same_trajectory[name]}"
        )
    env.close()
    wrapped.close()
    return summary


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--chunk", type=int, default=10, help="steps a path takes before the next path's turn")
    arguments = parser.parse_args()
    main(arguments.steps, arguments.repeats, arguments.seed, arguments.chunk)
