"""What a fresh ``deprl`` run stores first: the actions of its first vectorized steps, measured.

Run as a script (``python benchmarks/deprl_prefill.py [--env ID] [--steps 300] [--n-envs N]
[--compare]``). It trains a fresh ``deprl`` agent (its config for the env, ``--n-envs`` envs,
default the config's 80) for ``--steps`` vectorized steps and reads back the actions the replay
buffer holds, shape (steps, envs, muscles). It prints, over those steps:

* ``sd``: the standard deviation of every stored action around its (env, muscle) series' mean,
  pooled (how much the stored actions vary);
* ``lag1``: the mean over the (env, muscle) series of the lag-1 autocorrelation
  ``sum (a_t - m)(a_{t+1} - m) / sum (a_t - m)^2`` (how smoothly they change; i.i.d. noise
  gives about 0, DEP's oscillations close to 1); constant series are left out and counted;
* ``dep_share``: the share of env steps DEP drove (the prefill: all of them while the run's
  ``num_timesteps`` is below ``dep_warmup_steps``);
* ``distinct_envs``: how many of the envs stored a series of actions of their own (DEP is
  deterministic: envs whose resets are all the same state, as the walks' default start, store
  the same series, however many there are).

``--compare`` measures the same run with ``dep_warmup_steps=0`` too (no prefill: the SB3
warm-up's uniform actions for ``learning_starts``, then the policy), as the reference the
prefill's actions are compared with. Each run is one process's work on the cores it finds; on
2 cores the default (80 envs x 300 steps) takes about a minute.
"""
from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

import numpy as np

if "MUSCLEBENCH_ASSETS" not in os.environ:
    _shared = Path(__file__).resolve().parents[2] / "shared" / "assets"
    if _shared.is_dir():
        os.environ["MUSCLEBENCH_ASSETS"] = str(_shared)


def action_stats(actions: np.ndarray) -> dict[str, float]:
    """``sd``, ``lag1``, the count of constant series and of distinct envs' series of stored
    actions (steps, envs, muscles)."""
    actions = np.asarray(actions, dtype=np.float64)
    if actions.ndim != 3 or actions.shape[0] < 3:
        raise ValueError(f"actions must be (steps >= 3, envs, muscles), got shape {actions.shape}")
    centred = actions - actions.mean(axis=0, keepdims=True)
    power = (centred ** 2).sum(axis=0)
    varying = power > 1e-12 * actions.shape[0]
    lag = (centred[:-1] * centred[1:]).sum(axis=0)
    lag1 = float((lag[varying] / power[varying]).mean()) if varying.any() else float("nan")
    distinct = np.unique(actions.transpose(1, 0, 2).reshape(actions.shape[1], -1), axis=0).shape[0]
    return {"sd": float(np.sqrt((centred ** 2).mean())), "lag1": lag1,
            "constant_series": int((~varying).sum()), "series": int(varying.size), "distinct_envs": int(distinct)}


def stored_actions(agent) -> np.ndarray:
    """The replay buffer's actions so far, oldest first, shape (vectorized steps, envs, muscles)."""
    buffer = agent.model.replay_buffer
    if buffer.full:
        raise ValueError("the replay buffer wrapped around: measure fewer steps than it holds")
    return np.array(buffer.actions[: buffer.pos], dtype=np.float64)


def measure(env_id: str, steps: int, *, n_envs: int | None = None, seed: int = 0,
            overrides: dict | None = None) -> dict:
    """Train a fresh ``deprl`` agent for ``steps`` vectorized steps; the stats of what it stored."""
    from agents.deprl import DepRLAgent

    agent = DepRLAgent(env_id, seed=seed, config_overrides=overrides or None, n_envs=n_envs)
    n = agent.vec_env.num_envs
    driven = []
    switch = agent.dep_switch
    original = switch.step_async

    def step_async(actions):
        original(actions)
        driven.append(switch.intervening.copy())

    switch.step_async = step_async
    try:
        start = time.perf_counter()
        agent.learn(steps * n)
        seconds = time.perf_counter() - start
        actions = stored_actions(agent)[:steps]
        updates = int(agent.model._n_updates)
        warmup = int(agent.config.dep_warmup_steps)
    finally:
        agent.close()
    return {"env": env_id, "n_envs": n, "steps": steps, "dep_warmup_steps": warmup, "seed": seed,
            **action_stats(actions), "dep_share": float(np.mean(driven[:steps])), "gradient_updates": updates,
            "seconds": round(seconds, 1)}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="musclebench/MyoLegsWalk-v0")
    parser.add_argument("--steps", type=int, default=300, help="vectorized steps to measure")
    parser.add_argument("--n-envs", type=int, default=None, help="default: the config's n_envs")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--compare", action="store_true", help="also measure the run without the prefill")
    args = parser.parse_args(argv)
    import musclebench  # noqa: F401  registers the ids

    runs = [("prefill", {})]
    if args.compare:
        runs.append(("no prefill", {"dep_warmup_steps": 0}))
    for name, overrides in runs:
        result = measure(args.env, args.steps, n_envs=args.n_envs, seed=args.seed, overrides=overrides)
        print(f"{name}: " + json.dumps(result))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
