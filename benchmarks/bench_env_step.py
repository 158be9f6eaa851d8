"""env.step against the raw physics it wraps, for every registered environment.

Both sides start from the same reset state and replay the same action sequence, so they
simulate identical trajectories: the difference is the environment's own work (action
validation and normalization, observation assembly, reward, termination, instability guard).
The raw side is ``data.ctrl[:] = excitation; mj_step(model, data, nstep=frame_skip)`` with the
excitations precomputed. Rounds alternate between the two and the fastest round of each is
kept; time is the thread's CPU time (``time.thread_time``), so a core shared with other
processes inflates neither side. Target: ratio <= 1.15.

Run as a script (prints a table)::

    python benchmarks/bench_env_step.py [--steps 300] [--rounds 5] [--env ID ...] [--parts]

``--parts`` adds, per env, what each piece of the step's own work costs when it runs alone in
a loop (warm caches), next to the whole step with ``mj_step`` replaced by a no-op and the
overhead measured in place (env.step minus the raw physics). The gap between the warm sum and
the overhead in place is what the Python work costs after ``mj_step`` has filled the caches
with the simulation's data (docs/design.md, "What the step costs").

or under pytest-benchmark (one benchmark per env, the ratio in ``extra_info``)::

    pytest benchmarks/bench_env_step.py --benchmark-enable --benchmark-only
"""
from __future__ import annotations

import argparse
import sys
import time

import gymnasium
import mujoco
import numpy as np

import musclebench  # noqa: F401  (registers the ids)
from musclebench import registry
from musclebench.envs.actions import normalize_action


def _actions(n_steps: int, n_muscles: int, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-1, 1, (n_steps, n_muscles)).astype(np.float32)


def measure(env_id: str, steps: int = 300, rounds: int = 5) -> dict[str, float]:
    """Per-step seconds of env.step and of the raw physics, and their ratio."""
    env = gymnasium.make(env_id).unwrapped
    model, data = env.model, env.data
    actions = _actions(steps, env.n_muscles)
    # Row by row from the float32 actions: the same arithmetic as env.step, bit for bit.
    excitations = np.stack([normalize_action(action) for action in actions])
    env.reset(seed=0)
    # The whole integration state, the solver's warm start included: without it the two sides'
    # trajectories drift apart (contacts, solver iterations) and so does their cost.
    state_spec = mujoco.mjtState.mjSTATE_INTEGRATION
    start = np.zeros(mujoco.mj_stateSize(model, state_spec))
    mujoco.mj_getState(model, data, start, state_spec)
    raw_data = mujoco.MjData(model)
    best_env = best_raw = np.inf
    for _ in range(rounds):
        mujoco.mj_setState(model, raw_data, start, state_spec)
        mujoco.mj_forward(model, raw_data)
        tic = time.thread_time()
        for excitation in excitations:
            raw_data.ctrl[env.muscle_ids] = excitation
            mujoco.mj_step(model, raw_data, nstep=env.frame_skip)
        best_raw = min(best_raw, (time.thread_time() - tic) / steps)

        env.reset(seed=0)
        mujoco.mj_setState(model, data, start, state_spec)
        mujoco.mj_forward(model, data)
        tic = time.thread_time()
        for action in actions:
            env.step(action)  # termination ignored: both sides keep simulating the same trajectory
        best_env = min(best_env, (time.thread_time() - tic) / steps)
        if not np.array_equal(raw_data.qpos, data.qpos):
            raise RuntimeError(f"{env_id}: the env and the raw physics simulated different trajectories")
    env.close()
    return {"env_us": best_env * 1e6, "raw_us": best_raw * 1e6, "ratio": best_env / best_raw}


def parts(env_id: str, steps: int = 2000, rounds: int = 3) -> dict[str, float]:
    """Microseconds of each piece of ``MuscleEnv.step``'s own work, each run alone in a loop."""
    import musclebench.envs.base as base_module
    from musclebench.envs.base import MuscleEnv

    env = gymnasium.make(env_id).unwrapped
    if not isinstance(env, MuscleEnv):
        env.close()
        return {}
    env.reset(seed=0)
    model, data = env.model, env.data
    actions = _actions(steps, env.n_muscles)
    out = data.ctrl if env._ctrl_is_muscles else env._excitation

    def info(_):
        entries = env._reward.info()
        entries["sim_unstable"] = False
        entries.update(env._step_info())

    pieces = {
        "validate the action": env.validate_action,
        "save the state": lambda _: mujoco.mj_getState(model, data, env._saved_state, env._state_spec),
        "sigmoid into ctrl": lambda a: normalize_action(a, out=out),
        "warning counters x2": lambda _: (env._instability_warning_count(), env._instability_warning_count()),
        "task's after-physics": lambda _: env._after_physics(),
        "observation": lambda _: env._write_observation(),
        "termination": lambda _: env._is_terminated(),
        "reward": lambda _: env._reward.compute(env._write_reward_terms),
        "finite checks": lambda _: bool(np.isfinite(1.0) and np.isfinite(env._observation).all()),
        "info dict": info,
        "observation copy": lambda _: env._observation.copy(),
    }
    result = {}
    for name, piece in pieces.items():
        best = np.inf
        for _ in range(rounds):
            tic = time.thread_time()
            for action in actions:
                piece(action)
            best = min(best, (time.thread_time() - tic) / steps)
        result[name] = best * 1e6
    result["sum of the pieces"] = sum(result.values())

    class _NoPhysics:  # the module's mujoco with mj_step a no-op: the whole step's own work, warm
        def __getattr__(self, name):
            return getattr(mujoco, name)

        @staticmethod
        def mj_step(*args, **kwargs):
            return None

    base_module.mujoco = _NoPhysics()
    try:
        best = np.inf
        for _ in range(rounds):
            env.reset(seed=0)
            tic = time.thread_time()
            for action in actions:
                env.step(action)
            best = min(best, (time.thread_time() - tic) / steps)
    finally:
        base_module.mujoco = mujoco
    result["whole step, mj_step a no-op"] = best * 1e6
    env.close()
    return result


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=300)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--env", action="append", help="env id (repeatable); default: every id")
    parser.add_argument("--include-slow", action="store_true", help="include the 700-muscle FullBody env")
    parser.add_argument("--parts", action="store_true", help="also the cost of each piece of the step's own work")
    args = parser.parse_args(argv)
    env_ids = args.env or [e.id for e in registry.entries() if args.include_slow or not e.slow]
    print(f"{'environment':40s} {'env.step us':>12s} {'mj_step us':>12s} {'ratio':>7s}")
    for env_id in env_ids:
        result = measure(env_id, args.steps, args.rounds)
        flag = "" if result["ratio"] <= 1.15 else "  (above the 1.15 target)"
        print(f"{env_id:40s} {result['env_us']:12.1f} {result['raw_us']:12.1f} {result['ratio']:7.3f}{flag}")
        if args.parts:
            pieces = parts(env_id)
            for name, us in pieces.items():
                print(f"    {name:36s} {us:8.2f} us")
            if pieces:
                print(f"    {'overhead in place (env.step - raw)':36s} {result['env_us'] - result['raw_us']:8.2f} us")
    return 0


try:
    import pytest

    @pytest.mark.parametrize("entry", [e for e in registry.entries() if not e.slow], ids=lambda e: e.name)
    def test_env_step_overhead(benchmark, entry):
        result = measure(entry.id, steps=100, rounds=3)
        benchmark.extra_info.update(result)
        env = gymnasium.make(entry.id).unwrapped
        env.reset(seed=0)
        actions = _actions(256, env.n_muscles)
        counter = iter(range(10**9))

        def step():
            env.step(actions[next(counter) % 256])

        benchmark(step)
        env.close()
        print(f"\n{entry.id}: env.step / mj_step = {result['ratio']:.3f}")
except ImportError:  # pytest is only needed for the benchmark-plugin mode
    pass


if __name__ == "__main__":
    sys.exit(main())
