"""Training steps per second of DynSyn-SAC, SAR (training phase) and DEP-RL vs SAC on the same env, in one run.

Each agent uses the env's Table A.3 configuration except for the sizes given here (envs,
buffer); learning starts after the warm-up so that every measured step includes its gradient
updates. DEP-RL runs without its prefill (``dep_warmup_steps`` 0: the walks' 2e5 DEP-only steps
would be the whole benchmark); its controllers still step and learn at every step of every env,
its interventions draw as in training, and its replay samples 2-step returns. Target: DynSyn >=
0.95x SAC.

    python benchmarks/bench_agents.py --env musclebench/MyoLegsWalk-v0 --steps 2000
"""
from __future__ import annotations

import argparse
import os
import tempfile
import time

import numpy as np

from agents.registry import make_agent
from agents.sar import Synergies


def measure(name: str, env_id: str, steps: int, n_envs: int, overrides: dict) -> float:
    agent = make_agent(name, env_id, seed=0, n_envs=n_envs, config_overrides=overrides)
    try:
        agent.learn(max(int(agent.config.learning_starts) * 2, n_envs * 2))  # warm-up, env start
        start = time.perf_counter()
        before = agent.num_timesteps
        agent.learn(steps)
        return (agent.num_timesteps - before) / (time.perf_counter() - start)
    finally:
        agent.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="musclebench/MyoLegsWalk-v0")
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--envs", type=int, default=80)
    parser.add_argument("--buffer", type=int, default=200_000)
    args = parser.parse_args()
    import gymnasium as gym

    env = gym.make(args.env)
    n_muscles = env.action_space.shape[0]
    env.close()
    common = {"buffer_size": args.buffer}
    with tempfile.TemporaryDirectory() as tmp:
        rng = np.random.default_rng(0)
        synergy_path = os.path.join(tmp, "synergies.npz")
        Synergies.fit(rng.uniform(0, 1, (2000, n_muscles)), dim=20).save(synergy_path)  # cost does not depend on values
        rates = {
            "sac": measure("sac", args.env, args.steps, args.envs, common),
            "dynsyn": measure("dynsyn", args.env, args.steps, args.envs, common),
            "sar": measure("sar", args.env, args.steps, args.envs,
                           {**common, "play_timesteps": 0, "synergy_path": synergy_path}),
            "deprl": measure("deprl", args.env, args.steps, args.envs, {**common, "dep_warmup_steps": 0}),
        }
    print(f"env {args.env}, {args.envs} envs, {args.steps} measured steps per agent")
    for name, rate in rates.items():
        print(f"{name:7s}: {rate:8.1f} env steps/s  ({rate / rates['sac']:.3f}x SAC)")


if __name__ == "__main__":
    main()
