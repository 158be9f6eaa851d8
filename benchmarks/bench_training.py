"""Training throughput at the paper's configuration, against its sequential and overlap bounds, in one run.

For one env and the agents (sac, dynsyn, sar's training phase), each in the training modes

* ``seq-fp32``: SB3's alternating loop (``overlap: false``, ``precision: fp32``), the baseline;
* ``ovl-fp32-spare``: updates overlapped with sampling, fp32, on one worker fewer than the cores
  (the learner's core kept free: the default before the sampler shared it);
* ``ovl-fp32``: updates overlapped with sampling (``overlap: true``), fp32, the default sampler: a
  worker per core, below the learner's priority, taking the learner's core while it waits;
* ``ovl-bf16``: the same in bf16 autocast (only where the CPU has native bf16);
* ``before``: the default training of before the leaner update and the shared sampler: overlapped,
  ``precision: auto``, one worker fewer than the cores, stock SB3 ``SAC.train`` (with the Adam
  that is fused since, the one part of the update it cannot undo);

the benchmark measures, after learning has started (``learning_starts`` and a few vectorized
steps of warm-up), and all in the same process:

* ``rate``: environment steps per second of ``agent.learn`` over ``--steps`` vectorized steps
  (the paper's 80 envs and 4 gradient updates of batch 256 per vectorized step, Tables A.3/A.4);
* ``t_sample``: one vectorized step of collection alone (policy actions, env step, replay
  store; updates switched off), with the sampler's workers of that mode: every usable core in
  ``seq`` mode, the cores the learner leaves free in ``ovl`` mode;
* ``t_update``: one vectorized step's gradient updates alone (``model.train``), no sampling.

The agents of one mode are built side by side (SAC with one other at a time by default,
``--side-by-side``) and each of ``--repeats`` rounds times one window of every agent in turn, so
that slow drifts of a shared machine hit them alike. An agent's rate and times are its best
window (interference only ever slows a window down); its ratio to SAC is the median over the
rounds of its rate divided by SAC's rate in the same round. The modes themselves run one after
another, and the VM's speed can drift by more between them than a mode changes; ``--interleave``
builds SAC once per mode, side by side, and interleaves the windows of every mode, so that a
mode's ratio to ``before`` is a median of same-round ratios, the comparison a speed target needs.

From these, the bounds the rate is judged against (C cores, t_sample[k]: with k workers):

* sequential bound = n_envs / (t_sample[C] + t_update[fp32]);
* spare-core bound (the learner's core kept free) = n_envs / max(t_sample[C - 1], t_update);
* shared bound (the sampler takes the learner's core while it waits) = n_envs /
  max(t_update, t_sample[C] + t_update / C): while the learner computes, C - 1 cores sample,
  the rest of the time C do;

with t_update of the mode's precision. A mode's own bound (``x bound``) is the one of its sampler.

Results go to ``docs/figures/training/bench_training.json`` (one record per env and agent,
replaced when measured again) and the table ``bench_training.md`` beside it, with the wall
time a 3e6-step run takes at each measured rate and the CPU it was measured on::

    python benchmarks/bench_training.py --env musclebench/LegsWalk-v0
    python benchmarks/bench_training.py --env musclebench/FullBodyGait-v0 --agents sac --steps 10
    python benchmarks/bench_training.py --env musclebench/LegsWalk-v0 --agents sac --interleave \
        --modes seq-fp32 before ovl-fp32-spare ovl-fp32 ovl-bf16

Nothing else may run on the machine meanwhile (pause background training first).
"""
from __future__ import annotations

import argparse
import datetime
import functools
import json
import os
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
os.environ.setdefault("MUSCLEBENCH_ASSETS", str(REPO.parent / "shared" / "assets"))  # before the envs load

from stable_baselines3 import SAC  # noqa: E402

from agents.common.precision import cpu_info  # noqa: E402
import agents.common.agent as agent_module  # noqa: E402
from agents.registry import make_agent  # noqa: E402
from agents.sar import Synergies  # noqa: E402
from agents.common.vec_env import usable_cores  # noqa: E402

OUT = REPO / "docs" / "figures" / "training"
# mode: (overlap, precision, sampler, update): sampler "spare" keeps the learner's core free
# (cores - 1 workers), None is the agent's default (a worker per core, niced, in the idle
# scheduling class where niceness is capped), "nice" the same workers niced only (the default
# before), "idle" always in the idle class;
# update "sb3" is stock SB3 SAC.train (before agents.common.update), "lean" the agents' own
MODES = {"seq-fp32": (False, "fp32", None, "lean"), "before": (True, "auto", "spare", "sb3"),
         "ovl-fp32-spare": (True, "fp32", "spare", "lean"), "ovl-fp32": (True, "fp32", None, "lean"),
         "ovl-bf16-nice": (True, "bf16", "nice", "lean"), "ovl-bf16-idle": (True, "bf16", "idle", "lean"),
         "ovl-bf16": (True, "bf16", None, "lean")}
RUN_STEPS = 3_000_000


def _timed(function, repeats: int) -> float:
    start = time.perf_counter()
    for _ in range(repeats):
        function()
    return (time.perf_counter() - start) / repeats


def measure_side_by_side(keys: list[tuple[str, str]], env_id: str, args, extras: dict) -> dict[tuple[str, str], dict]:
    """Every (agent, mode) of ``keys``, built side by side, their windows interleaved.

    Each repeat times one window of every agent in turn (rate, then collection alone, then the
    updates alone), so slow drifts of the machine hit all of them alike; per-round ratios of
    their rates are therefore comparable where best rates of runs one after another are not.
    """
    agents = {}
    try:
        for name, mode in keys:
            overlap, precision, sampler, update = MODES[mode]
            overrides = {"buffer_size": args.buffer, "overlap": overlap, "precision": precision, **extras.get(name, {})}
            if sampler == "spare":
                overrides["n_workers"] = max(1, usable_cores() - 1)
            agent_module.SAMPLER_IDLE = {"nice": "never", "idle": "always"}.get(sampler, "capped")  # read at the start
            agent = agents[(name, mode)] = make_agent(name, env_id, seed=0, n_envs=args.envs, config_overrides=overrides)
            if update == "sb3":  # the update before agents.common.update (its Adam fused since)
                agent.model.train = functools.partial(SAC.train, agent.model)
            agent.learn(int(agent.config.learning_starts) + agent.config.n_envs * args.warmup)
        windows = {key: {"rates": [], "t_samples": [], "t_updates": []} for key in agents}
        for _ in range(args.repeats):
            for key, agent in agents.items():
                model, n_envs, w = agent.model, agent.config.n_envs, windows[key]
                gradient_steps = model.gradient_steps
                start, before = time.perf_counter(), agent.num_timesteps
                agent.learn(args.steps * n_envs)
                w["rates"].append((agent.num_timesteps - before) / (time.perf_counter() - start))
                model.gradient_steps = 0  # collection alone: policy actions, env step, replay store
                start = time.perf_counter()
                agent.learn(args.component_steps * n_envs)
                w["t_samples"].append((time.perf_counter() - start) / args.component_steps)
                model.gradient_steps = gradient_steps
                w["t_updates"].append(_timed(
                    lambda: model.train(gradient_steps=gradient_steps, batch_size=model.batch_size),
                    args.component_steps))
        results = {}
        for (name, mode), agent in agents.items():
            w = windows[(name, mode)]
            # best window: interference from outside only ever slows a window down
            results[(name, mode)] = {
                "rate": max(w["rates"]), "t_sample": min(w["t_samples"]), "t_update": min(w["t_updates"]), **w,
                "workers": agent.sampler_workers(), "worker_nice": agent.sampler_nice(),
                "worker_idle": agent.model.env.venv.venv.idle if MODES[mode][0] else "never",
                "n_envs": agent.config.n_envs,
                "gradient_steps": agent.model.gradient_steps, "batch_size": agent.model.batch_size,
                "net_arch": list(agent.config.net_arch), "precision": agent.precision,
            }
        return results
    finally:
        agent_module.SAMPLER_IDLE = "capped"
        for agent in agents.values():
            agent.close()


def _median_ratio(windows: dict, of: tuple[str, str], to: tuple[str, str]) -> tuple[float, list[float]]:
    ratios = np.array(windows[of]["rates"]) / np.array(windows[to]["rates"])
    return float(np.median(ratios)), ratios.tolist()


def measure_mode(names: list[str], env_id: str, mode: str, args, extras: dict) -> dict[str, dict]:
    """Every agent of ``names`` in one training mode, side by side; each one's ratio to SAC is the
    median of its per-round ratios."""
    measured = measure_side_by_side([(name, mode) for name in names], env_id, args, extras)
    results = {name: result for (name, _), result in measured.items()}
    if "sac" in results:
        for name, result in results.items():
            result["vs_sac"], result["vs_sac_windows"] = _median_ratio(measured, (name, mode), ("sac", mode))
    return results


def measure_modes_interleaved(env_id: str, modes: list[str], args, extras: dict) -> dict[str, dict[str, dict]]:
    """SAC in every mode of ``modes`` side by side (``--interleave``): each mode's ratio to
    ``before`` (``vs_before_median``) is the median over the rounds of its rate over ``before``'s
    rate in the same round."""
    measured = measure_side_by_side([("sac", mode) for mode in modes], env_id, args, extras)
    by_mode = {mode: {"sac": result} for (_, mode), result in measured.items()}
    for mode in modes:
        result = by_mode[mode]["sac"]
        result["vs_sac"] = 1.0
        if "before" in modes:
            result["vs_before_median"], result["vs_before_windows"] = _median_ratio(
                measured, ("sac", mode), ("sac", "before"))
    return by_mode


def bench_env(env_id: str, args) -> list[dict]:
    import gymnasium as gym

    env = gym.make(env_id)
    n_muscles = env.action_space.shape[0]
    env.close()
    modes = [m for m in args.modes if MODES[m][1] != "bf16" or cpu_info()["bf16_native"]]
    if "seq-fp32" not in modes:  # the baseline of every ratio and bound: measured in the same run
        print("  seq-fp32 added: every mode's ratio and bounds are taken against it", flush=True)
        modes.insert(0, "seq-fp32")
    by_mode: dict[str, dict[str, dict]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        synergy_path = os.path.join(tmp, "synergies.npz")
        rng = np.random.default_rng(0)  # the training phase's cost does not depend on the synergies' values
        Synergies.fit(rng.uniform(0, 1, (2000, n_muscles)), dim=20).save(synergy_path)
        extras = {"sar": {"play_timesteps": 0, "synergy_path": synergy_path}}
        names = list(args.agents)
        # Side by side: SAC with up to side_by_side - 1 other agents at a time (80 envs of the
        # MS-Human models take several GiB per agent); SAC's windows of every group are pooled.
        others = [n for n in names if n != "sac"]
        size = max(1, args.side_by_side - 1)
        groups = ([["sac", *others[i:i + size]] for i in range(0, len(others), size)] or [["sac"]]
                  if "sac" in names else [names[i:i + args.side_by_side] for i in range(0, len(names), args.side_by_side)])
        if args.interleave:
            if names != ["sac"]:
                raise SystemExit("--interleave measures SAC alone: pass --agents sac")
            by_mode = measure_modes_interleaved(env_id, modes, args, extras)
        for mode in ([] if args.interleave else modes):
            by_mode[mode] = {}
            for group in groups:
                for name, result in measure_mode(group, env_id, mode, args, extras).items():
                    if name in by_mode[mode]:  # SAC again: pool its windows
                        pooled = by_mode[mode][name]
                        for key in ("rates", "t_samples", "t_updates"):
                            pooled[key] = pooled[key] + result[key]
                        pooled.update(rate=max(pooled["rates"]), t_sample=min(pooled["t_samples"]),
                                      t_update=min(pooled["t_updates"]))
                    else:
                        by_mode[mode][name] = result

    for mode in modes:
        for name, m in by_mode[mode].items():
            median = "" if m.get("vs_before_median") is None else f"  x before (median of rounds) {m['vs_before_median']:.3f}"
            print(f"  {name:6s} {mode:14s}: {m['rate']:7.1f} steps/s  sample {m['t_sample'] * 1e3:6.1f} ms "
                  f"({m['workers']} workers)  update {m['t_update'] * 1e3:6.1f} ms{median}", flush=True)
    records = []
    cores = usable_cores()
    for name in args.agents:
        seq = by_mode["seq-fp32"][name]
        # sampling on C - 1 workers (the spare-core mode's) and on C (the sequential mode's, no learner)
        spare = by_mode.get("ovl-fp32-spare", {}).get(name, {"t_sample": float("nan")})
        for mode in modes:
            m = by_mode[mode][name]
            n_envs, t_update = m["n_envs"], m["t_update"]
            m = {**m, "env": env_id, "agent": name, "mode": mode,
                 "sequential_bound": seq["n_envs"] / (seq["t_sample"] + seq["t_update"]),
                 "spare_bound": n_envs / max(spare["t_sample"], t_update),
                 "shared_bound": n_envs / max(t_update, seq["t_sample"] + t_update / cores)}
            m["overlap_bound"] = (m["sequential_bound"] if not MODES[mode][0]
                                  else m["spare_bound"] if MODES[mode][2] == "spare" else m["shared_bound"])
            m["vs_seq"] = m["rate"] / seq["rate"]
            before = by_mode.get("before", {}).get(name)
            # interleaved modes: the median of the per-round ratios; else best rate over best rate
            m["vs_before"] = (m["vs_before_median"] if m.get("vs_before_median") is not None
                              else m["rate"] / before["rate"] if before else None)
            m["vs_overlap_bound"] = m["rate"] / m["overlap_bound"]
            m["hours_3e6"] = RUN_STEPS / m["rate"] / 3600
            records.append(m)
    for r in records:  # agents measured apart from SAC (--side-by-side 1): best rate / SAC's best rate
        if r.get("vs_sac") is None and "sac" in by_mode[r["mode"]]:
            r["vs_sac"] = r["rate"] / by_mode[r["mode"]]["sac"]["rate"]
        r.setdefault("vs_sac", None)
    return records


def _bound(value: float) -> str:
    return "" if value != value else f"{value:.0f}"  # NaN: not measured


def _ratio(value: float) -> str:
    return "" if value != value else f"{value:.2f}"  # NaN: its bound was not measured


def write_tables(records: list[dict], meta: dict) -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / "bench_training.json"
    data = json.loads(path.read_text()) if path.is_file() else {"envs": {}}
    env_id = records[0]["env"]
    data["envs"][env_id] = {"meta": meta, "records": records}
    path.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
    lines = [
        "# Training throughput (benchmarks/bench_training.py)",
        "",
        "Environment steps per second of `agent.learn` at the paper's configuration (80 envs, 4 updates of",
        "batch 256 per vectorized step), measured after learning started, with the two bounds measured in",
        "the same run (C cores, t_sample[k] with k workers): sequential = n_envs / (t_sample[C] +",
        "t_update[fp32]); spare core = n_envs / max(t_sample[C - 1], t_update), the learner's core kept",
        "free; shared = n_envs / max(t_update, t_sample[C] + t_update / C), the sampler taking the",
        "learner's core while it waits. `seq-fp32` is SB3's alternating loop (`overlap: false, precision:",
        "fp32`); `ovl-*` overlap updates with sampling, `ovl-fp32-spare` on C - 1 workers (the earlier",
        "default), `ovl-fp32`/`ovl-bf16` on C workers below the learner's priority (the default since:",
        "niced +5, in Linux's idle scheduling class where niceness is capped; `ovl-bf16-nice`: niced",
        "only, the default before; `ovl-bf16-idle`: always in the idle class).",
        "`before`: the default before the leaner update and the shared sampler (`precision: auto`, C - 1",
        "workers, stock SB3 `SAC.train`); x before: the best rate over its best rate (modes interleaved:",
        "the median over the rounds of the rate over `before`'s in the same round). x bound: the rate",
        "over the mode's own bound (sequential, spare core or shared).",
        "Rates and times: the best of the interleaved windows; x SAC: the median over the rounds of",
        "the agent's rate / SAC's rate in the same round (older rows: best rate / best rate).",
        "Written by the benchmark; do not edit by hand.",
        "",
    ]
    for env, block in sorted(data["envs"].items()):
        meta_env = block["meta"]
        lines += [
            f"## {env}",
            "",
            f"{meta_env['date']}, {meta_env['cpu']['model']} ({meta_env['cores']} cores, bf16 native: "
            f"{meta_env['cpu']['bf16_native']}), torch {meta_env['torch']}; best of {meta_env.get('repeats', 1)} "
            f"windows of {meta_env['steps']} vectorized steps per rate and {meta_env['component_steps']} per component"
            + (", every mode side by side, windows interleaved." if meta_env.get("interleave")
               else f", {meta_env['side_by_side']} agents side by side." if "side_by_side" in meta_env else "."),
            "",
            "| agent | mode | workers | steps/s | x seq-fp32 | x before | x SAC | t_sample ms | t_update ms "
            "| sequential bound | spare-core bound | shared bound | x bound | 3e6 steps (h) |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
        ]
        for r in block["records"]:
            vs_sac = "" if r["vs_sac"] is None else f"{r['vs_sac']:.3f}"
            # rows measured before the shared sampler have one overlap bound (the spare core's)
            spare = r.get("spare_bound", r["overlap_bound"] if r["mode"] != "seq-fp32" else float("nan"))
            shared = r.get("shared_bound", float("nan"))
            lines.append(
                f"| {r['agent']} | {r['mode']} | {r['workers']} | {r['rate']:.0f} | {r['vs_seq']:.2f} "
                f"| {'' if r.get('vs_before') is None else format(r['vs_before'], '.2f')} | {vs_sac} "
                f"| {r['t_sample'] * 1e3:.1f} | {r['t_update'] * 1e3:.1f} | {r['sequential_bound']:.0f} "
                f"| {_bound(spare)} | {_bound(shared)} | {_ratio(r['vs_overlap_bound'])} | {r['hours_3e6']:.2f} |")
        lines.append("")
    (OUT / "bench_training.md").write_text("\n".join(lines))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="musclebench/LegsWalk-v0", help="env id to measure")
    parser.add_argument("--agents", nargs="+", default=["sac", "dynsyn", "sar"], help="agents to measure")
    parser.add_argument("--modes", nargs="+", default=list(MODES), choices=list(MODES),
                        help="training modes (the bf16 ones are skipped on CPUs without native bf16)")
    parser.add_argument("--steps", type=int, default=50, help="measured vectorized steps for each rate")
    parser.add_argument("--component-steps", type=int, default=20,
                        help="vectorized steps timed for t_sample and for t_update")
    parser.add_argument("--warmup", type=int, default=5, help="vectorized steps after learning_starts before timing")
    parser.add_argument("--repeats", type=int, default=3,
                        help="measurement windows per mode; the best of them is reported")
    parser.add_argument("--envs", type=int, default=80, help="vectorized envs (the paper's 80)")
    parser.add_argument("--side-by-side", type=int, default=2,
                        help="agents alive at once (SAC and side_by_side - 1 others); memory grows with it")
    parser.add_argument("--buffer", type=int, default=100_000, help="replay capacity (does not change the cost)")
    parser.add_argument("--interleave", action="store_true",
                        help="SAC in every mode side by side, windows interleaved across modes (ratios to "
                             "`before` as medians of rounds; memory: one agent per mode)")
    parser.add_argument("--no-save", action="store_true", help="print only; do not update docs/figures/training")
    args = parser.parse_args()
    import torch

    meta = {"date": datetime.date.today().isoformat(), "cpu": cpu_info(), "cores": usable_cores(),
            "torch": torch.__version__, "steps": args.steps, "component_steps": args.component_steps,
            "repeats": args.repeats, "side_by_side": args.side_by_side, "interleave": bool(args.interleave)}
    print(f"{args.env}: {meta['cpu']['model']}, {meta['cores']} cores, bf16 native {meta['cpu']['bf16_native']}",
          flush=True)
    records = bench_env(args.env, args)
    for r in records:
        vs_sac = "" if r["vs_sac"] is None else f" {r['vs_sac']:.3f}x SAC"
        vs_before = "" if r.get("vs_before") is None else f" {r['vs_before']:.2f}x before,"
        print(f"{r['agent']:6s} {r['mode']}: {r['rate']:7.1f} steps/s {r['vs_seq']:.2f}x seq-fp32,{vs_before}{vs_sac}, "
              + (f"{_ratio(r['vs_overlap_bound'])}x its bound ({_bound(r['overlap_bound'])})"
                 if _ratio(r['vs_overlap_bound']) else "its bound not measured")
              + f"; bounds: sequential "
              f"{r['sequential_bound']:.0f}, spare core {r['spare_bound']:.0f}, shared {r['shared_bound']:.0f}; "
              f"3e6 steps in {r['hours_3e6']:.2f} h")
    if not args.no_save:
        write_tables(records, meta)
        print(f"wrote {OUT / 'bench_training.md'}")


if __name__ == "__main__":
    main()
