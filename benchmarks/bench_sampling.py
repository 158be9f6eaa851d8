"""Sampling throughput (env steps/s) of agents.common.vec_env.BatchedSubprocVecEnv vs a single-env loop and SB3's SubprocVecEnv.

All three in one run, on the same env, with random actions (no policy), so the numbers isolate
the sampler. SB3's SubprocVecEnv uses one process per env (``--subproc-envs``, 8 by default to
keep it affordable); the batched sampler runs ``--envs`` (80, the paper's count) envs on
``--workers`` processes (default: usable cores).

    python benchmarks/bench_sampling.py --env musclebench/MyoLegsWalk-v0
"""
from __future__ import annotations

import argparse
import functools
import time

import gymnasium as gym
import numpy as np

import musclebench  # noqa: F401
from agents.common.agent import make_env
from agents.common.vec_env import BatchedSubprocVecEnv, usable_cores


def single_env_rate(env_id: str, steps: int) -> float:
    env = gym.make(env_id)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (steps, *env.action_space.shape)).astype(np.float32)
    start = time.perf_counter()
    for action in actions:
        _, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            env.reset()
    rate = steps / (time.perf_counter() - start)
    env.close()
    return rate


def vec_rate(venv, vec_steps: int) -> float:
    venv.seed(0)
    venv.reset()
    rng = np.random.default_rng(0)
    shape = (venv.num_envs, *venv.action_space.shape)
    venv.step(rng.uniform(-1, 1, shape).astype(np.float32))  # warm-up
    start = time.perf_counter()
    for _ in range(vec_steps):
        venv.step(rng.uniform(-1, 1, shape).astype(np.float32))
    rate = vec_steps * venv.num_envs / (time.perf_counter() - start)
    venv.close()
    return rate


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="musclebench/MyoLegsWalk-v0")
    parser.add_argument("--envs", type=int, default=80)
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--subproc-envs", type=int, default=8)
    parser.add_argument("--seconds", type=float, default=10.0, help="rough time per measurement")
    args = parser.parse_args()
    from stable_baselines3.common.vec_env import SubprocVecEnv

    fn = functools.partial(make_env, args.env)
    probe = single_env_rate(args.env, 200)
    steps = max(int(probe * args.seconds), 200)
    single = single_env_rate(args.env, steps)
    batched_venv = BatchedSubprocVecEnv([fn] * args.envs, n_workers=args.workers)
    workers = batched_venv.n_workers
    batched = vec_rate(batched_venv, max(int(steps / args.envs), 20))
    subproc = vec_rate(SubprocVecEnv([fn] * args.subproc_envs), max(int(steps / args.subproc_envs), 20))
    print(f"env {args.env}, usable cores {usable_cores()}")
    print(f"single env loop                     : {single:9.0f} env steps/s")
    print(f"SB3 SubprocVecEnv ({args.subproc_envs} procs, {args.subproc_envs} envs): {subproc:9.0f} env steps/s  ({subproc / single:.2f}x single)")
    print(f"BatchedSubprocVecEnv ({workers} procs, {args.envs} envs): {batched:9.0f} env steps/s  "
          f"({batched / single:.2f}x single, {batched / subproc:.2f}x SubprocVecEnv)")


if __name__ == "__main__":
    main()
