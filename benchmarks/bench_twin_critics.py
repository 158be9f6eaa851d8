"""The twin critics as one batched product against SB3's two separate MLPs, interleaved in one process.

SB3's ``ContinuousCritic`` evaluates its two Q-networks one after the other on the same
concatenated (observation, action) input. Batched, the first layers become one product with the
two weight matrices stacked (``[2 H, I]``) and the later layers one ``baddbmm`` over the stacked
``[2, H, H]`` and ``[2, 1, H]`` weights; the parameters stay the critic's own, so the gradients
reach them through ``cat``/``stack``. The benchmark times the forward and backward pass of both
critics (batch 256, the gradients of every weight, as in the critic loss) both ways, in fp32 and,
where the CPU computes bf16 natively, under bf16 autocast, rounds interleaved (A B A B ...), and
prints each way's median ms, the median of the per-round ratios batched / separate, and whether
the batched values and gradients equal SB3's bit for bit::

    OMP_NUM_THREADS=1 python benchmarks/bench_twin_critics.py [--env ID] [--rounds 5]

The sizes are the env's (observation + action inputs, ``[256, 256]`` hidden layers, Tables A.3/A.4).
"""
from __future__ import annotations

import argparse
import os
import statistics
import time

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3.sac.policies import ContinuousCritic
from torch.nn import functional as F

from agents.common.precision import cpu_info

BATCH, NET_ARCH = 256, [256, 256]


def build_critic(obs_dim: int, act_dim: int) -> ContinuousCritic:
    from stable_baselines3.common.torch_layers import FlattenExtractor

    obs_space = gym.spaces.Box(-np.inf, np.inf, (obs_dim,), dtype=np.float32)
    act_space = gym.spaces.Box(-1.0, 1.0, (act_dim,), dtype=np.float32)
    th.manual_seed(0)
    return ContinuousCritic(obs_space, act_space, net_arch=list(NET_ARCH), features_extractor=FlattenExtractor(obs_space),
                            features_dim=obs_dim, n_critics=2, share_features_extractor=False)


def batched_q(critic: ContinuousCritic, obs: th.Tensor, actions: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
    """Both Q-values from the critic's own parameters in three products (module docstring)."""
    layers = [[m for m in q if isinstance(m, th.nn.Linear)] for q in critic.q_networks]
    x = th.cat([obs, actions], dim=1)
    first = [q[0] for q in layers]
    h = F.linear(x, th.cat([l.weight for l in first]), th.cat([l.bias for l in first])).relu()
    h = h.view(x.shape[0], 2, -1).transpose(0, 1)
    for depth in range(1, len(layers[0])):
        weight = th.stack([q[depth].weight for q in layers]).transpose(1, 2)
        bias = th.stack([q[depth].bias for q in layers]).unsqueeze(1)
        h = th.baddbmm(bias, h, weight)
        if depth < len(layers[0]) - 1:
            h = h.relu()
    return h[0], h[1]


def forward_backward(critic, way, obs, actions):
    critic.zero_grad(set_to_none=True)
    q1, q2 = way(critic, obs, actions)
    (q1.sum() + q2.sum()).backward()
    return (q1.detach(), q2.detach()), [p.grad.clone() for p in critic.parameters()]


def separate_q(critic, obs, actions):
    return critic(obs, actions)


def compare(obs_dim: int, act_dim: int, precision: str, rounds: int, calls: int) -> dict:
    critic = build_critic(obs_dim, act_dim)
    gen = th.Generator().manual_seed(1)
    obs, actions = th.randn(BATCH, obs_dim, generator=gen), th.rand(BATCH, act_dim, generator=gen) * 2 - 1
    region = (lambda: th.autocast("cpu", dtype=th.bfloat16)) if precision == "bf16" else (
        lambda: th.autocast("cpu", enabled=False))
    with region():
        (sep_q, sep_g), (bat_q, bat_g) = (forward_backward(critic, w, obs, actions) for w in (separate_q, batched_q))
    exact = all(th.equal(a.float(), b.float()) for a, b in zip(sep_q, bat_q)) and all(
        th.equal(a, b) for a, b in zip(sep_g, bat_g))
    times = {"separate": [], "batched": []}
    with region():
        for _ in range(rounds):
            for name, way in (("separate", separate_q), ("batched", batched_q)):
                start = time.perf_counter()
                for _ in range(calls):
                    forward_backward(critic, way, obs, actions)
                times[name].append((time.perf_counter() - start) / calls * 1e3)
    ratio = float(np.median(np.array(times["batched"]) / np.array(times["separate"])))
    return {"precision": precision, "separate_ms": statistics.median(times["separate"]),
            "batched_ms": statistics.median(times["batched"]), "ratio": ratio, "bit_identical": exact}


def main(argv: list[str] | None = None) -> None:
    from musclebench import registry

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="musclebench/LegsWalk-v0", help="registered env id whose sizes to use")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--calls", type=int, default=20, help="forward-backward passes per window")
    args = parser.parse_args(argv)
    if args.rounds < 1 or args.calls < 1:
        parser.error("--rounds and --calls must be >= 1")
    try:
        entry = registry.get(args.env)
    except KeyError:
        raise SystemExit(f"bench_twin_critics: {args.env!r} is not a registered musclebench env") from None
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    th.set_num_threads(1)
    obs_dim, act_dim = int(entry.observation_size), int(entry.n_muscles)
    info = cpu_info()
    print(f"CPU: {info['model']}; native bf16: {info['bf16_native']}; torch {th.__version__}, 1 thread; "
          f"{args.env} sizes (obs {obs_dim}, actions {act_dim}), batch {BATCH}, {args.rounds} rounds of {args.calls}")
    for precision in ("fp32", "bf16") if info["bf16_native"] else ("fp32",):
        r = compare(obs_dim, act_dim, precision, args.rounds, args.calls)
        print(f"  {precision}: separate {r['separate_ms']:.2f} ms, batched {r['batched_ms']:.2f} ms per forward-backward "
              f"of both critics; batched / separate {r['ratio']:.3f}; bit-identical: {r['bit_identical']}", flush=True)


if __name__ == "__main__":
    main()
