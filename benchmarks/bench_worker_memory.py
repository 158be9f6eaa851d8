"""Memory of one sampler worker's envs: one shared compiled model against a copy per env.

A sampler worker (``agents.common.vec_env.BatchedSubprocVecEnv``) builds its envs inside
``musclebench.models.reuse_compiled``. Envs that never write to their model share the one
compiled ``MjModel`` there (the flat walks, the full-body gait, the arm); before, every env held
a deep copy. This builds ``--envs`` envs the way a worker does, once each way, each in a fresh
process, resets and steps every env once, and prints the process's resident memory (VmRSS of
``/proc/self/status``) and the build time, with the ratio of the two.

    python benchmarks/bench_worker_memory.py --env musclebench/LegsWalk-v0 --envs 40

Measure on a quiet machine for the times; the memory does not depend on what runs beside it,
but the baseline needs about 100 MB per Legs env: mind the free memory beside a training run.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

CHILD = """
import json, sys, time
import gymnasium, numpy as np
import musclebench
from musclebench.models import reuse_compiled

def rss_mib():
    for line in open("/proc/self/status"):
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0

env_id, count, share = sys.argv[1], int(sys.argv[2]), sys.argv[3] == "1"
before = rss_mib()
start = time.perf_counter()
with reuse_compiled(share=share):
    envs = [gymnasium.make(env_id) for _ in range(count)]
built = time.perf_counter() - start
for i, env in enumerate(envs):
    env.reset(seed=i)
    env.step(np.zeros(env.action_space.shape, dtype=np.float32))
models = len({id(env.unwrapped.model) for env in envs})
print(json.dumps({"rss_mib": rss_mib(), "rss_before_mib": before, "build_s": built, "models": models}))
"""


def measure(env_id: str, count: int, share: bool) -> dict:
    done = subprocess.run([sys.executable, "-c", CHILD, env_id, str(count), "1" if share else "0"], cwd=ROOT,
                          capture_output=True, text=True, timeout=3600)
    if done.returncode != 0:
        raise SystemExit(f"error: building {count} envs of {env_id} failed: {done.stderr.strip().splitlines()[-1:]}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="musclebench/LegsWalk-v0")
    parser.add_argument("--envs", type=int, default=40, help="envs in the worker (the paper trains 80)")
    args = parser.parse_args(argv)
    if args.envs < 1:
        parser.error("--envs must be at least 1")
    copies = measure(args.env, args.envs, share=False)
    shared = measure(args.env, args.envs, share=True)
    print(f"{args.envs} envs of {args.env} in one process")
    print("| models | resident memory (MiB) | per env (MiB) | build (s) |")
    print("|---|---:|---:|---:|")
    for label, row in (("a copy per env (baseline)", copies), ("shared", shared)):
        per_env = (row["rss_mib"] - row["rss_before_mib"]) / args.envs
        print(f"| {label}: {row['models']} | {row['rss_mib']:.0f} | {per_env:.1f} | {row['build_s']:.1f} |")
    print(f"memory, shared / copies: {shared['rss_mib'] / copies['rss_mib']:.3f}; "
          f"build time, shared / copies: {shared['build_s'] / copies['build_s']:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
