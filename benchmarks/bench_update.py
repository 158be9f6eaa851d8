"""The learner's update against stock stable-baselines3 SAC, interleaved in one process.

For each env size (``--envs``; observation and action sizes from the env registry, which the
env tests hold to the envs' spaces), the benchmark builds, side by side in this process:

* ``sb3-fp32``: stock ``stable_baselines3.SAC`` (its own ``SAC.train``, its ``ReplayBuffer`` with
  stored next observations, observations normalized by ``VecNormalize`` at sampling), fp32;
* ``ours-fp32``: the project's model (``agents.sac.SACAgent``: ``MuscleSAC`` with the update of
  ``agents.common.update``, the compact replay buffer), ``precision: fp32``;
* ``ours-bf16``: the same with ``precision: bf16``, only where the CPU computes bf16 natively
  (AVX512-BF16 or AMX-BF16 in ``/proc/cpuinfo``; never assumed);

all at the paper's sizes (Tables A.3/A.4): MLPs of 256 x 256, batch 256, 4 gradient steps per
call, 80 envs in the replay buffer. The replay buffers hold the same random transitions and the
normalizers the same statistics. Every round times one window of each model in turn
(A B C A B C ...), so that the load of a shared machine hits them alike; a window is
``--calls`` calls of ``train(gradient_steps=4, batch_size=256)``, and its time per call is "ms
per 4 updates". Reported: the median over the rounds of each model's ms per 4 updates, and the
median of the per-round ratios to ``sb3-fp32`` (the ratio that the interleaving makes robust)::

    OMP_NUM_THREADS=1 python benchmarks/bench_update.py
    OMP_NUM_THREADS=1 python benchmarks/bench_update.py --envs musclebench/LegsWalk-v0 --rounds 30

The learner runs on one torch thread (``torch_threads: 1``, as in training). It prints the CPU
model (``lscpu``) and whether bf16 is native, and with ``--json`` writes the numbers to a file.

``--floor`` adds where each model's time goes against the matrix products it cannot do without:
each model's calls are profiled once (``torch.profiler`` with FLOP counts) after the timed
rounds, and the benchmark prints, per model, the time of its matrix products (``aten::mm``,
``addmm``, ``bmm``, ``baddbmm``) per call, their share of the profiled time, their GFLOP per call
and rate, and the rate of one 1024 x 1024 x 1024 product in the same precision, measured in the
same run (the rate this core reaches on a large product). Two floors follow, as ratios to
stock SB3's measured time: ``gemm floor``, the ratio the model would reach if everything but its
matrix products took no time, and ``peak floor``, if its products also ran at the large
product's rate. A target below the ``gemm floor`` can only be reached with fewer FLOPs or faster
products, not by trimming the rest of the update::

    OMP_NUM_THREADS=1 python benchmarks/bench_update.py --floor
"""
from __future__ import annotations

import argparse
import datetime
import json
import os
import statistics
import subprocess
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3.common.logger import Logger

from agents.common.precision import cpu_info

DEFAULT_ENVS = ("musclebench/LegsWalk-v0", "musclebench/MyoHandReorient100-v0")
N_ENVS, BATCH, GRADIENT_STEPS, NET_ARCH = 80, 256, 4, [256, 256]
GEMM_OPS = frozenset({"aten::mm", "aten::addmm", "aten::bmm", "aten::baddbmm", "aten::_addmm_activation"})
PEAK_SIZE = 1024


class SizedEnv(gym.Env):
    """An env of the given sizes; the update never steps it (the replay buffer is filled directly)."""

    def __init__(self, obs_dim: int = 10, act_dim: int = 2):
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (obs_dim,), dtype=np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (act_dim,), dtype=np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        return np.zeros(self.observation_space.shape, dtype=np.float32), {}

    def step(self, action):
        return np.zeros(self.observation_space.shape, dtype=np.float32), 0.0, False, False, {}


def env_sizes(env_id: str) -> tuple[int, int]:
    """(observation size, number of muscles) of a registered env."""
    from musclebench import registry

    try:
        entry = registry.get(env_id)
    except KeyError:
        raise SystemExit(f"bench_update: {env_id!r} is not a registered musclebench env") from None
    return int(entry.observation_size), int(entry.n_muscles)


def fill(buffer, vec_normalize, rows: int, seed: int) -> None:
    """The same random transitions in every buffer, and the same normalizer statistics."""
    rng = np.random.default_rng(seed)
    obs_shape = buffer.observations.shape
    buffer.observations[:rows + 1] = rng.normal(1.0, 2.0, (rows + 1, *obs_shape[1:])).astype(np.float32)
    if getattr(buffer, "next_observations", None) is not None and not buffer.optimize_memory_usage:
        buffer.next_observations[:rows] = buffer.observations[1:rows + 1]
    buffer.actions[:rows] = rng.uniform(-1, 1, (rows, *buffer.actions.shape[1:])).astype(np.float32)
    buffer.rewards[:rows] = rng.normal(size=(rows, buffer.n_envs)).astype(np.float32)
    buffer.dones[:rows] = (rng.random((rows, buffer.n_envs)) < 0.01).astype(np.float32)
    buffer.pos, buffer.full = rows, False
    rms = vec_normalize.obs_rms
    rms.mean = rng.normal(1.0, 0.5, obs_shape[2:])
    rms.var = rng.uniform(0.5, 4.0, obs_shape[2:])
    rms.count = 1e6


def build_stock(obs_dim: int, act_dim: int, rows: int):
    from stable_baselines3 import SAC
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    venv = VecNormalize(DummyVecEnv([lambda: SizedEnv(obs_dim, act_dim)] * N_ENVS), norm_obs=True, norm_reward=False,
                        clip_obs=10.0, gamma=0.98)
    model = SAC("MlpPolicy", venv, learning_rate=1e-3, buffer_size=(rows + 2) * N_ENVS, learning_starts=0, batch_size=BATCH,
                tau=0.02, gamma=0.98, gradient_steps=GRADIENT_STEPS, policy_kwargs={"net_arch": list(NET_ARCH)},
                seed=0, device="cpu")
    model.set_logger(Logger(folder=None, output_formats=[]))  # the logger train() writes to; no files
    fill(model.replay_buffer, venv, rows, seed=1)
    return model


def sized_env_id(obs_dim: int, act_dim: int) -> str:
    """A Gymnasium id of :class:`SizedEnv` with these sizes, registered in this process."""
    env_id = f"bench_update/Sized{obs_dim}x{act_dim}-v0"
    if env_id not in gym.registry:
        gym.register(env_id, entry_point=SizedEnv, max_episode_steps=1000,
                     kwargs={"obs_dim": obs_dim, "act_dim": act_dim})
    return env_id


def build_ours(obs_dim: int, act_dim: int, rows: int, precision: str):
    from agents.sac import SACAgent

    agent = SACAgent(sized_env_id(obs_dim, act_dim), seed=0, n_envs=N_ENVS, config_overrides={
        "n_workers": 0, "buffer_size": (rows + 2) * N_ENVS, "total_timesteps": (rows + 2) * N_ENVS, "precision": precision,
        "overlap": False, "net_arch": list(NET_ARCH), "batch_size": BATCH, "gradient_steps": GRADIENT_STEPS,
        "torch_threads": 1})
    fill(agent.model.replay_buffer, agent.vec_env, rows, seed=1)
    return agent


def profile_gemms(model, calls: int) -> dict:
    """The matrix products of ``calls`` calls of ``train(4 updates)``: their self time and FLOPs per
    call, and the profiled total (``torch.profiler``, CPU activity, FLOP counts from the shapes)."""
    from torch.profiler import ProfilerActivity, profile

    with profile(activities=[ProfilerActivity.CPU], with_flops=True) as prof:
        for _ in range(calls):
            model.train(gradient_steps=GRADIENT_STEPS, batch_size=BATCH)
    gemm_us = total_us = flops = 0.0
    for event in prof.key_averages():
        total_us += event.self_cpu_time_total
        if event.key in GEMM_OPS:
            gemm_us += event.self_cpu_time_total
            flops += event.flops
    if gemm_us <= 0 or flops <= 0:
        raise RuntimeError("bench_update --floor: the profiler recorded no matrix product of the update")
    return {"gemm_ms": gemm_us / 1e3 / calls, "gflop": flops / 1e9 / calls, "profiled_ms": total_us / 1e3 / calls,
            "gemm_share": gemm_us / total_us, "gemm_gflops": flops / gemm_us / 1e3}


def peak_rate(precision: str, windows: int = 10, calls: int = 3) -> float:
    """GFLOP/s of one ``PEAK_SIZE``-cubed ``linear`` on this thread, fp32 or under bf16 autocast: the
    best of ``windows`` windows (the rate this core reaches where a product is large)."""
    gen = th.Generator().manual_seed(0)
    a = th.randn(PEAK_SIZE, PEAK_SIZE, generator=gen)
    w = th.randn(PEAK_SIZE, PEAK_SIZE, generator=gen)
    region = (th.autocast("cpu", dtype=th.bfloat16) if precision == "bf16"
              else th.autocast("cpu", enabled=False))
    best = float("inf")
    with region, th.no_grad():
        th.nn.functional.linear(a, w)
        for _ in range(windows):
            start = time.perf_counter()
            for _ in range(calls):
                th.nn.functional.linear(a, w)
            best = min(best, (time.perf_counter() - start) / calls)
    return 2 * PEAK_SIZE ** 3 / best / 1e9


def add_floors(result: dict, profiles: dict[str, dict], peaks: dict[str, float]) -> None:
    """Per model: its products' profile, the large product's rate in its precision, and the floors
    as ratios to stock SB3's measured ms per 4 updates (module docstring)."""
    stock_ms = result["ms_per_4_updates"]["sb3-fp32"]
    result["floor"] = {}
    for name, prof in profiles.items():
        peak = peaks["bf16" if name.endswith("bf16") else "fp32"]
        result["floor"][name] = {
            **prof, "peak_gflops": peak,
            "flop_ratio_to_sb3": prof["gflop"] / profiles["sb3-fp32"]["gflop"],
            "gemm_floor_x_sb3": prof["gemm_ms"] / stock_ms,
            "peak_floor_x_sb3": prof["gflop"] / peak * 1e3 / stock_ms}


def print_floors(result: dict) -> None:
    print("  where the time goes (profiled once per model; floors as ratios to sb3-fp32's ms):")
    print(f"  {'model':10s} {'GEMM ms':>8s} {'share':>6s} {'GFLOP':>6s} {'GFLOP/s':>8s} {'large':>6s} "
          f"{'FLOPs x sb3':>11s} {'gemm floor':>10s} {'peak floor':>10s}")
    for name, f in result["floor"].items():
        print(f"  {name:10s} {f['gemm_ms']:8.1f} {f['gemm_share']:6.0%} {f['gflop']:6.2f} {f['gemm_gflops']:8.1f} "
              f"{f['peak_gflops']:6.1f} {f['flop_ratio_to_sb3']:11.3f} {f['gemm_floor_x_sb3']:10.3f} "
              f"{f['peak_floor_x_sb3']:10.3f}", flush=True)


def lscpu_model() -> str:
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, timeout=10).stdout
    except (OSError, subprocess.SubprocessError):
        return cpu_info()["model"]
    for line in out.splitlines():
        key, _, value = line.partition(":")
        if key.strip() == "Model name":
            return value.strip()
    return cpu_info()["model"]


def bench_size(env_id: str, args) -> dict:
    obs_dim, act_dim = env_sizes(env_id)
    models = {"sb3-fp32": build_stock(obs_dim, act_dim, args.rows)}
    agents = {"ours-fp32": build_ours(obs_dim, act_dim, args.rows, "fp32")}
    if cpu_info()["bf16_native"]:
        agents["ours-bf16"] = build_ours(obs_dim, act_dim, args.rows, "bf16")
    models.update({name: agent.model for name, agent in agents.items()})
    for name, model in models.items():  # the sizes are the env's, everywhere
        assert model.observation_space.shape == (obs_dim,) and model.action_space.shape == (act_dim,), name
        assert model.critic.qf0[0].in_features == obs_dim + act_dim, name
    try:
        for model in models.values():  # warm-up: first calls allocate
            for _ in range(3):
                model.train(gradient_steps=GRADIENT_STEPS, batch_size=BATCH)
        windows: dict[str, list[float]] = {name: [] for name in models}
        for _ in range(args.rounds):
            for name, model in models.items():
                start = time.perf_counter()
                for _ in range(args.calls):
                    model.train(gradient_steps=GRADIENT_STEPS, batch_size=BATCH)
                windows[name].append((time.perf_counter() - start) / args.calls * 1e3)
        profiles = ({name: profile_gemms(model, args.calls) for name, model in models.items()}
                    if args.floor else None)
    finally:
        for agent in agents.values():
            agent.close()
    stock = np.array(windows["sb3-fp32"])
    result = {"env": env_id, "obs_dim": obs_dim, "act_dim": act_dim, "ms_per_4_updates": {}, "ratio_to_sb3": {},
              "windows_ms": windows}
    for name, times in windows.items():
        result["ms_per_4_updates"][name] = statistics.median(times)
        result["ratio_to_sb3"][name] = float(np.median(np.array(times) / stock))
    if profiles is not None:
        add_floors(result, profiles, args.peaks)
    return result


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--envs", nargs="+", default=list(DEFAULT_ENVS), help="registered env ids whose sizes to use")
    parser.add_argument("--rounds", type=int, default=15, help="interleaved rounds (A B C per round)")
    parser.add_argument("--calls", type=int, default=5, help="train(4 updates) calls per window")
    parser.add_argument("--rows", type=int, default=2_000, help="filled replay rows (x 80 envs)")
    parser.add_argument("--json", type=Path, default=None, help="also write the results to this file")
    parser.add_argument("--floor", action="store_true",
                        help="also profile each model's matrix products and print the floors they set")
    args = parser.parse_args(argv)
    if args.rounds < 1 or args.calls < 1 or args.rows < 10:
        parser.error("--rounds and --calls must be >= 1 and --rows >= 10")
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    th.set_num_threads(1)
    info = cpu_info()
    flags = ", ".join(info["bf16_flags"]) or "none"
    print(f"CPU: {lscpu_model()} ({info['arch']}); native bf16: {info['bf16_native']} (flags: {flags}); "
          f"torch {th.__version__}, {th.get_num_threads()} thread", flush=True)
    args.peaks = {}
    if args.floor:  # once per run, before the models (the best window: the rate this core reaches)
        args.peaks = {p: peak_rate(p) for p in ("fp32", "bf16") if p == "fp32" or info["bf16_native"]}
        print("large product (" + ", ".join(f"{p} {rate:.1f} GFLOP/s" for p, rate in args.peaks.items()) + ")")
    results = []
    for env_id in args.envs:
        result = bench_size(env_id, args)
        results.append(result)
        print(f"{env_id} (obs {result['obs_dim']}, actions {result['act_dim']}): ms per 4 updates, median of "
              f"{args.rounds} interleaved windows of {args.calls} calls")
        for name, ms in result["ms_per_4_updates"].items():
            print(f"  {name:10s} {ms:7.1f} ms   x sb3-fp32 {result['ratio_to_sb3'][name]:.3f}", flush=True)
        if args.floor:
            print_floors(result)
    if args.json is not None:
        args.json.write_text(json.dumps({"date": datetime.datetime.now(datetime.timezone.utc).isoformat(),
                                         "cpu": {**info, "lscpu_model": lscpu_model()}, "torch": th.__version__,
                                         "rounds": args.rounds, "calls": args.calls, "large_product_gflops": args.peaks,
                                         "results": results}, indent=1))


if __name__ == "__main__":
    main()
