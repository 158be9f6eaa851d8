"""Checkpoint cost of a growing Legs-Walk-sized replay buffer: chunked and hardlinked vs whole files.

One :class:`agents.common.replay.CompactReplayBuffer` of Legs-Walk's sizes (488 float32
observations, 100 actions, 80 envs, time limit 1000) is filled with random transitions; every
``--interval`` transitions it is checkpointed twice through
``agents.common.checkpoint.store.write_step_directory`` (temporary directory, fsync, manifest of
SHA-256s, rename, ``latest.json``, keep 2), once with the chunk writer (:meth:`save`, unchanged
chunks hardlinked from the previous checkpoint) and once with the whole-file writer of checkpoint
format 2 (:meth:`save_whole_files`), each into its own root. The table gives each checkpoint's
wall time and the bytes written (files not linked), and the disk the two kept checkpoints hold
(hardlinked files counted once). docs/agents.md ("Checkpoints") quotes a run.

    python benchmarks/bench_checkpoint.py                    # 1e6 transitions, a checkpoint every 1e5
    python benchmarks/bench_checkpoint.py --transitions 3e6  # the paper's budget: ~7 GB of replay

Needs the buffer's arrays in memory (2,261 MiB at 1e6 transitions) and four times that of free
disk (two kept whole-file checkpoints, one being written, the chunked root; checked before
starting); the temporary folder is deleted at the end.
"""
from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th

from agents.common.checkpoint.format import verify_checkpoint
from agents.common.checkpoint.store import write_step_directory
from agents.common.replay import CHUNK_BYTES, CompactReplayBuffer

MIB = 2 ** 20


def make_buffer(transitions: int, n_envs: int, n_obs: int, n_actions: int, episode: int) -> CompactReplayBuffer:
    obs_space = gym.spaces.Box(-np.inf, np.inf, (n_obs,), np.float32)
    act_space = gym.spaces.Box(-1, 1, (n_actions,), np.float32)
    return CompactReplayBuffer(transitions, obs_space, act_space, device="cpu", n_envs=n_envs,
                               min_episode_steps=episode)


def fill(buffer: CompactReplayBuffer, start: int, rows: int, episode: int, rng: np.random.Generator) -> None:
    """``rows`` vectorized steps of random data; env ``e`` truncates when ``t + 13 e`` hits the time limit."""
    n = buffer.n_envs
    obs = rng.standard_normal((n, *buffer.obs_shape), dtype=np.float32)
    for t in range(start, start + rows):
        next_obs = rng.standard_normal((n, *buffer.obs_shape), dtype=np.float32)
        truncated = [(t + 13 * e) % episode == episode - 1 for e in range(n)]
        buffer.add(obs, next_obs, rng.uniform(-1, 1, (n, buffer.action_dim)).astype(np.float32),
                   rng.standard_normal(n, dtype=np.float32), np.array(truncated),
                   [{"TimeLimit.truncated": x} for x in truncated])
        obs = next_obs


def checkpoint(root: Path, step: int, buffer: CompactReplayBuffer, chunked: bool) -> tuple[float, int, Path]:
    """(seconds, bytes written, step directory) of one checkpoint of ``buffer`` under ``root``."""
    def write(tmp: Path, linker) -> None:
        th.save({"format": 3, "step": step}, tmp / "state.pt")  # a stand-in for the networks
        if chunked:
            buffer.save(tmp / "replay_main", previous=linker.replay_dir("replay_main"), link=linker)
        else:
            buffer.save_whole_files(tmp / "replay_main")

    started = time.perf_counter()
    step_dir = write_step_directory(root, step, write, {"bench": "checkpoint"}, keep=2)
    seconds = time.perf_counter() - started
    written = sum(p.stat().st_size for p in step_dir.rglob("*") if p.is_file() and p.stat().st_nlink == 1)
    return seconds, written, step_dir


def disk_use(root: Path) -> int:
    """Bytes of the files under ``root``, each inode once."""
    seen, total = set(), 0
    for path in root.rglob("*"):
        if path.is_file():
            stat = path.stat()
            if (stat.st_dev, stat.st_ino) not in seen:
                seen.add((stat.st_dev, stat.st_ino))
                total += stat.st_size
    return total


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--transitions", type=float, default=1e6, help="buffer size and transitions added")
    parser.add_argument("--interval", type=float, default=1e5, help="transitions between checkpoints")
    parser.add_argument("--n-envs", type=int, default=80)
    parser.add_argument("--obs", type=int, default=488)
    parser.add_argument("--actions", type=int, default=100)
    parser.add_argument("--episode", type=int, default=1000, help="time limit (sizes the side store)")
    parser.add_argument("--dir", type=Path, default=None, help="parent of the temporary folder")
    args = parser.parse_args(argv)
    transitions, interval, n = int(args.transitions), int(args.interval), args.n_envs
    buffer = make_buffer(transitions, n, args.obs, args.actions, args.episode)
    replay = buffer.nbytes()
    parent = Path(args.dir or tempfile.gettempdir())
    free = shutil.disk_usage(parent).free
    if free < 4 * replay:
        print(f"error: {parent} has {free / 2**30:.1f} GiB free; this run needs about {4 * replay / 2**30:.1f} "
              "(two kept whole-file checkpoints, one being written, and the chunked root)", file=sys.stderr)
        return 2
    print(f"buffer: {transitions:,} transitions ({buffer.buffer_size:,} rows x {n} envs), obs {args.obs} float32, "
          f"{args.actions} actions; {replay / MIB:,.0f} MiB of arrays; chunks of {buffer.chunk_rows} rows "
          f"({CHUNK_BYTES // MIB} MiB of observations); checkpoint every {interval:,} transitions; in {parent}")
    rng = np.random.default_rng(0)
    rows_per_interval = max(1, interval // n)
    work = Path(tempfile.mkdtemp(prefix="bench-checkpoint-", dir=parent))
    rows = []
    try:
        added = 0
        while added < buffer.buffer_size:
            count = min(rows_per_interval, buffer.buffer_size - added)
            fill(buffer, added, count, args.episode, rng)
            added += count
            step = added * n
            new = checkpoint(work / "chunked", step, buffer, chunked=True)
            old = checkpoint(work / "whole", step, buffer, chunked=False)
            rows.append((step, *new[:2], *old[:2], disk_use(work / "chunked"), disk_use(work / "whole")))
            print(f"  step {step:>10,}: chunked {new[0]:6.2f} s {new[1] / MIB:8.1f} MiB | whole {old[0]:6.2f} s "
                  f"{old[1] / MIB:8.1f} MiB", flush=True)
        verify_checkpoint(new[2])
        verify_checkpoint(old[2])
        check = make_buffer(transitions, n, args.obs, args.actions, args.episode)
        check.load(new[2] / "replay_main")
        for name in CompactReplayBuffer._ARRAYS:
            assert np.array_equal(getattr(check, name), getattr(buffer, name)), name
        del check
    finally:
        shutil.rmtree(work, ignore_errors=True)

    print()
    print("| env steps | chunked s | chunked MiB written | whole-file s | whole-file MiB written | "
          "kept on disk, chunked / whole (MiB) |")
    print("|---:|---:|---:|---:|---:|---:|")
    for step, new_s, new_b, old_s, old_b, new_disk, old_disk in rows:
        print(f"| {step:,} | {new_s:.2f} | {new_b / MIB:,.1f} | {old_s:.2f} | {old_b / MIB:,.1f} | "
              f"{new_disk / MIB:,.0f} / {old_disk / MIB:,.0f} |")
    new_total_s, new_total_b = sum(r[1] for r in rows), sum(r[2] for r in rows)
    old_total_s, old_total_b = sum(r[3] for r in rows), sum(r[4] for r in rows)
    print(f"| all {len(rows)} | {new_total_s:.2f} | {new_total_b / MIB:,.1f} | {old_total_s:.2f} | "
          f"{old_total_b / MIB:,.1f} | {rows[-1][5] / MIB:,.0f} / {rows[-1][6] / MIB:,.0f} |")
    print()
    print(f"whole-file / chunked: {old_total_s / new_total_s:.1f}x the time, {old_total_b / new_total_b:.1f}x the "
          f"bytes written; the last checkpoint alone: {rows[-1][3] / rows[-1][1]:.1f}x the time, "
          f"{rows[-1][4] / rows[-1][2]:.1f}x the bytes")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
