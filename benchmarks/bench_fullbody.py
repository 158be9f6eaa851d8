"""FullBody-Gait cost: env steps per second, per-step time against raw ``mj_step``, and memory.

Run: ``python benchmarks/bench_fullbody.py [--steps 500]`` (set ``MUSCLEBENCH_ASSETS`` to a local
asset folder, e.g. ``../shared/assets``, on a machine without internet).

Prints, all measured in this run on this machine:

* the time to build one environment (model compile, gait file) and its resident-memory
  cost (RSS after minus before ``gymnasium.make`` + ``reset``, MiB), for the first instance
  of the process (which also pays MuJoCo's process-wide mesh decoding and cache) and for a
  second one (what each further environment in the same process costs);
* env steps per second with random actions (resetting when an episode ends), and the same
  number of raw ``mujoco.mj_step(model, data, nstep=frame_skip)`` calls on the same model,
  with the ratio env / raw (the overhead of observation, reward and checks).
"""
from __future__ import annotations

import argparse
import gc
import time

import gymnasium
import mujoco
import numpy as np

import musclebench  # noqa: F401  (registers the ids)
import musclebench.envs.gait  # noqa: F401  (import cost is not the environment's memory)

ENV_ID = "musclebench/FullBodyGait-v0"


def rss_mib() -> float:
    """Resident set size of this process (Linux /proc)."""
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    raise RuntimeError("VmRSS not found in /proc/self/status")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=500, help="environment steps to time")
    args = parser.parse_args()

    gc.collect()
    before = rss_mib()
    start = time.perf_counter()
    env = gymnasium.make(ENV_ID)
    env.reset(seed=0)
    build_s = time.perf_counter() - start
    gc.collect()
    memory = rss_mib() - before
    base = env.unwrapped
    gc.collect()
    before_second = rss_mib()
    second = gymnasium.make(ENV_ID)
    second.reset(seed=0)
    gc.collect()
    memory_second = rss_mib() - before_second
    second.close()
    del second

    rng = np.random.default_rng(0)
    actions = rng.uniform(-1.0, 1.0, size=(args.steps, base.n_muscles)).astype(np.float32)
    for action in actions[:10]:  # warm up caches and lazily built buffers
        if env.step(action)[2]:
            env.reset()
    env.reset(seed=1)
    resets = 0
    start = time.perf_counter()
    for action in actions:
        _, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            env.reset()
            resets += 1
    env_s = time.perf_counter() - start

    model = base.model
    data = mujoco.MjData(model)
    data.qpos[:] = base.data.qpos
    excitations = 1.0 / (1.0 + np.exp(-5.0 * (actions.astype(np.float64) - 0.5)))
    start = time.perf_counter()
    for excitation in excitations:
        data.ctrl[:] = excitation
        mujoco.mj_step(model, data, nstep=base.frame_skip)
    raw_s = time.perf_counter() - start

    print(f"{ENV_ID}: {base.n_muscles} muscles, nq={model.nq}, obs {base.observation_space.shape[0]}, "
          f"frame_skip {base.frame_skip} x {model.opt.timestep} s")
    print(f"build (make + reset): {build_s:.2f} s")
    print(f"memory (RSS delta): first instance {memory:.1f} MiB, second instance {memory_second:.1f} MiB "
          f"(model buffer {model.nbuffer / 2**20:.1f} MiB)")
    print(f"env:  {args.steps / env_s:8.1f} steps/s  ({1e3 * env_s / args.steps:.3f} ms/step, {resets} resets included)")
    print(f"raw:  {args.steps / raw_s:8.1f} steps/s  ({1e3 * raw_s / args.steps:.3f} ms per mj_step(nstep={base.frame_skip}))")
    print(f"env / raw time per step: {env_s / raw_s:.3f}")
    env.close()


if __name__ == "__main__":
    main()
