"""Training steps per second of DynSyn-SAC, SAR (training phase) and DEP-RL vs SAC on the same env, in one run.

Each agent uses the env's Table A.3 configuration except for the sizes given here (envs,
buffer); learning starts after the warm-up so that every measured step includes its gradient
updates. DEP-RL runs without its prefill (``dep_warmup_steps`` 0: the walks' 2e5 DEP-only steps
would be the whole benchmark); its controllers still step and learn at every step of every env,
its interventions draw as in training, and its replay samples 2-step returns. Target: DynSyn >=
0.95x SAC.

All agents are built and warmed up first; then ``--repeats`` rounds each train every agent for
``--steps`` steps, the order rotated from round to round, so that a drift of the machine (the
hypervisor's steal, another process) falls on every agent alike and no agent is always first.
Each agent's rate is the median of its rounds (the spread is printed beside it).

    python benchmarks/bench_agents.py --env musclebench/MyoLegsWalk-v0 --steps 8000 --repeats 3
"""
from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time

import numpy as np

from agents.registry import make_agent
from agents.sar import Synergies


def rate_of(agent, steps: int) -> float:
    """Environment steps per second of ``agent.learn(steps)``, its updates included."""
    start, before = time.perf_counter(), agent.num_timesteps
    agent.learn(steps)
    return (agent.num_timesteps - before) / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="musclebench/MyoLegsWalk-v0")
    parser.add_argument("--steps", type=int, default=2000, help="measured steps per agent and round")
    parser.add_argument("--repeats", type=int, default=3, help="rounds, the agents' order rotated each round")
    parser.add_argument("--envs", type=int, default=80)
    parser.add_argument("--buffer", type=int, default=200_000)
    args = parser.parse_args()
    if args.steps < 1 or args.repeats < 1:
        parser.error(f"--steps and --repeats must be >= 1, got {args.steps} and {args.repeats}")
    import gymnasium as gym

    env = gym.make(args.env)
    n_muscles = env.action_space.shape[0]
    env.close()
    common = {"buffer_size": args.buffer}
    with tempfile.TemporaryDirectory() as tmp:
        rng = np.random.default_rng(0)
        synergy_path = os.path.join(tmp, "synergies.npz")
        Synergies.fit(rng.uniform(0, 1, (2000, n_muscles)), dim=20).save(synergy_path)  # cost does not depend on values
        overrides = {
            "sac": common,
            "dynsyn": common,
            "sar": {**common, "play_timesteps": 0, "synergy_path": synergy_path},
            "deprl": {**common, "dep_warmup_steps": 0},
        }
        agents = {}
        try:
            for name, config in overrides.items():
                agents[name] = make_agent(name, args.env, seed=0, n_envs=args.envs, config_overrides=config)
                agent = agents[name]
                agent.learn(max(int(agent.config.learning_starts) * 2, args.envs * 2))  # warm-up, env start
            names = list(agents)
            rates: dict[str, list[float]] = {name: [] for name in names}
            for round_index in range(args.repeats):
                order = names[round_index % len(names):] + names[:round_index % len(names)]
                for name in order:
                    rates[name].append(rate_of(agents[name], args.steps))
                print(f"round {round_index + 1} of {args.repeats}: order {', '.join(order)}", flush=True)
        finally:
            for agent in agents.values():
                agent.close()
    medians = {name: statistics.median(values) for name, values in rates.items()}
    print(f"env {args.env}, {args.envs} envs, {args.steps} measured steps per agent and round, "
          f"{args.repeats} round(s); median (min to max)")
    for name, rate in medians.items():
        print(f"{name:7s}: {rate:8.1f} env steps/s ({min(rates[name]):.1f} to {max(rates[name]):.1f})  "
              f"({rate / medians['sac']:.3f}x SAC)")


if __name__ == "__main__":
    main()
