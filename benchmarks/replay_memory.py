"""Replay-buffer memory per environment at the paper's buffer size, measured on allocated buffers.

For every environment of Table A.1 (observation and action sizes from the musclebench registry
where the env is registered, from Table A.1 otherwise) a small buffer (``--probe`` transitions,
80 envs) of ``agents.common.replay.CompactReplayBuffer`` and of SB3's default ``ReplayBuffer`` is
allocated; the bytes its arrays hold, divided by the transitions, are scaled to ``--size``
transitions (3e6, Table A.3) and to the configured default (agents/configs/sac.yaml).

    python benchmarks/replay_memory.py
"""
from __future__ import annotations

import argparse

import gymnasium as gym
import numpy as np
from stable_baselines3.common.buffers import ReplayBuffer

from agents.registry import load_config
from agents.common.replay import CompactReplayBuffer

# Table A.1: (action dims, state dims, episode length); registry values win when registered.
TABLE_A1 = {
    "FullBodyGait": (700, 2971, 3000), "LegsWalk": (100, 488, 1000), "MyoLegsWalk": (80, 403, 1000),
    "ArmLocate": (81, 442, 200), "MyoHandReorient100": (39, 200, 50), "OstrichRun": (120, 596, 1000),
}
GIB = 2 ** 30


def sizes(name: str) -> tuple[int, int, int]:
    from musclebench import registry

    try:
        entry = registry.get(name)
        return entry.n_muscles, entry.observation_size, entry.max_episode_steps
    except KeyError:
        return TABLE_A1[name]


def bytes_per_transition(buffer_class, n_actions: int, n_obs: int, episode: int, probe: int, **kwargs) -> float:
    obs_space = gym.spaces.Box(-np.inf, np.inf, (n_obs,), np.float32)
    act_space = gym.spaces.Box(-1, 1, (n_actions,), np.float32)
    buffer = buffer_class(probe, obs_space, act_space, device="cpu", n_envs=80, **kwargs)
    if isinstance(buffer, CompactReplayBuffer):
        # the side store of final observations scales with transitions / episode length
        total = buffer.nbytes()
    else:
        total = sum(getattr(buffer, n).nbytes for n in ("observations", "next_observations", "actions",
                                                         "rewards", "dones", "timeouts"))
    return total / (buffer.buffer_size * buffer.n_envs)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=float, default=3e6)
    parser.add_argument("--probe", type=int, default=80_000)
    args = parser.parse_args()
    print(f"{'env':20s} {'obs':>5s} {'act':>4s} {'SB3 GiB':>8s} {'compact GiB':>12s} {'default size':>12s} {'default GiB':>11s}")
    for name in TABLE_A1:
        n_actions, n_obs, episode = sizes(name)
        sb3 = bytes_per_transition(ReplayBuffer, n_actions, n_obs, episode, args.probe)
        compact = bytes_per_transition(CompactReplayBuffer, n_actions, n_obs, episode, args.probe,
                                       min_episode_steps=episode)
        default = load_config("sac", name).buffer_size if name in ("MyoLegsWalk",) else _default_size(name)
        print(f"{name:20s} {n_obs:5d} {n_actions:4d} {sb3 * args.size / GIB:8.2f} {compact * args.size / GIB:12.2f} "
              f"{default:12.0f} {compact * default / GIB:11.2f}")


def _default_size(name: str) -> int:
    import yaml

    from agents.common.config import CONFIG_DIR

    data = yaml.safe_load(open(CONFIG_DIR / "sac.yaml"))
    return int((data["envs"].get(name) or {}).get("buffer_size", data["default"]["buffer_size"]))


if __name__ == "__main__":
    main()
