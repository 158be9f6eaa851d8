"""The SAC update (agents/common/update.py): SB3's ``SAC.train`` bit for bit on SB3's batches, the
float32 fetch of the replay, the bf16 update, fused Adam; and benchmarks/bench_update.py."""
from __future__ import annotations

import copy
import json

import numpy as np
import pytest
import torch as th

from agents import toy_task
from agents.common import precision
from agents.dynsyn.agent import DynSynAgent
from agents.sac import SACAgent
from training_helpers import make, policy_state


def trained(agent_class=SACAgent, **extra):
    """An agent after a short run (replay filled, optimizers with state), in-process envs."""
    agent = make(agent_class, overlap=False, seed=3, n_workers=0, gradient_steps=4, **extra)
    agent.learn(400)
    return agent


def update_outcome(agent, update):
    """(weights, optimizer states, log entropy coefficient, RNG states) after ``update()`` from the
    agent's present state, which is restored afterwards."""
    model = agent.model
    optimizers = (model.actor.optimizer, model.critic.optimizer, model.ent_coef_optimizer)
    saved = (policy_state(agent), [copy.deepcopy(o.state_dict()) for o in optimizers],
             model.log_ent_coef.detach().clone(), np.random.get_state(), th.get_rng_state(), model._n_updates)
    try:
        update()
        return (policy_state(agent), [copy.deepcopy(o.state_dict()["state"]) for o in optimizers],
                model.log_ent_coef.detach().clone(), np.random.get_state()[1].copy(), th.get_rng_state())
    finally:
        model.policy.load_state_dict(saved[0])
        for optimizer, state in zip(optimizers, saved[1]):
            optimizer.load_state_dict(copy.deepcopy(state))
        with th.no_grad():
            model.log_ent_coef.copy_(saved[2])
        np.random.set_state(saved[3])
        th.set_rng_state(saved[4])
        model._n_updates = saved[5]


def assert_same_outcome(a, b, exact=True):
    (state_a, opt_a, ent_a, np_a, th_a), (state_b, opt_b, ent_b, np_b, th_b) = a, b
    compare = th.equal if exact else (lambda x, y: th.allclose(x, y, rtol=1e-4, atol=1e-5))
    for key, value in state_a.items():
        assert compare(value, state_b[key]), key
    for states_a, states_b in zip(opt_a, opt_b):
        for index, state in states_a.items():
            for name, value in state.items():
                assert compare(value, states_b[index][name]), (index, name)
    assert compare(ent_a, ent_b)
    np.testing.assert_array_equal(np_a, np_b)  # the same replay draws...
    assert th.equal(th_a, th_b)  # ...and the same policy noise


@pytest.mark.parametrize("agent_class", [SACAgent, DynSynAgent])
def test_update_is_sb3s_train_bit_for_bit_on_sb3s_batches(monkeypatch, agent_class):
    """With SB3's own batches, the lean update (critics detached in the actor loss, closed-form
    log-probabilities, foreach Polyak, no per-step .item()) gives SB3's weights exactly."""
    from stable_baselines3 import SAC

    from agents.common import update

    extra = dict(groups=toy_task.GROUPS, weight_start=0, weight_rate=1e-3) if agent_class is DynSynAgent else {}
    agent = trained(agent_class, **extra)
    try:
        model = agent.model
        if agent_class is DynSynAgent:
            assert model.actor.weight_bound.item() > 0  # the corrections are live
        stock = update_outcome(agent, lambda: SAC.train(model, gradient_steps=4, batch_size=256))
        monkeypatch.setattr(update, "fetch_batches", update.sb3_batches)
        lean = update_outcome(agent, lambda: model.train(gradient_steps=4, batch_size=256))
        assert_same_outcome(stock, lean)
        monkeypatch.undo()
        # the float32 fetch: the same draws, observations normalized in float32 (rounding only)
        fetched = update_outcome(agent, lambda: model.train(gradient_steps=4, batch_size=256))
        assert_same_outcome(stock, fetched, exact=False)
    finally:
        agent.close()


def test_float32_fetch_draws_sb3s_transitions():
    from agents.common.update import sb3_batches

    agent = trained()
    try:
        model, buffer = agent.model, agent.model.replay_buffer
        assert buffer.timeouts[:buffer.pos].any()  # truncated transitions read the side store
        state = np.random.get_state()
        stock = sb3_batches(model, 64, 4)
        after_stock = np.random.get_state()[1].copy()
        np.random.set_state(state)
        lean = buffer.sample_steps(64, 4, model._vec_normalize_env)
        np.testing.assert_array_equal(np.random.get_state()[1], after_stock)
        for ours, theirs in zip(lean, stock, strict=True):
            for name, a, b in zip(("obs", "actions", "next_obs", "dones", "rewards"), ours[:5], theirs[:5]):
                assert a.dtype == th.float32 and a.shape == b.shape, name
                if name in ("obs", "next_obs"):
                    assert th.allclose(a, b, rtol=1e-5, atol=1e-5), name
                else:
                    assert th.equal(a, b), name
            assert ours[5] is None and theirs[5] is None
    finally:
        agent.close()


def test_bf16_update_one_region_per_loss_is_the_per_module_computation(monkeypatch):
    """One autocast region per loss (weights cast once per region) computes what the per-module
    regions compute: the same weights after the update, bit for bit."""
    import contextlib

    from agents.common import update

    monkeypatch.setattr(precision, "cpu_info", lambda: {"model": "Test CPU", "arch": "x86_64", "bf16_native": True,
                                                        "bf16_flags": ["amx_bf16"]})
    agent = trained(precision="bf16")
    try:
        model = agent.model
        assert model.precision == "bf16"
        one_region = update_outcome(agent, lambda: model.train(gradient_steps=4, batch_size=256))
        monkeypatch.setattr(update, "autocast_region", lambda _precision: contextlib.nullcontext())
        per_module = update_outcome(agent, lambda: model.train(gradient_steps=4, batch_size=256))
        assert_same_outcome(one_region, per_module)
    finally:
        agent.close()


def test_update_uses_fused_adam_and_detaches_the_critics():
    from stable_baselines3.common.utils import polyak_update as sb3_polyak

    from agents.common.update import polyak_update

    agent = trained()
    try:
        model = agent.model
        for optimizer in (model.actor.optimizer, model.critic.optimizer):
            assert optimizer.defaults["fused"] is True
        critic_params = list(model.critic.parameters())
        assert all(p.requires_grad for p in critic_params)  # restored after each actor loss
        model.train(gradient_steps=1, batch_size=64)
        assert all(p.requires_grad for p in critic_params)
        # the actor loss left no gradient on the critics (their last gradient is the critic loss's)
        sources = [p.grad.clone() for p in critic_params]
        critic_loss_grads = []
        original = model.critic.optimizer.step

        def record_step(*args, **kwargs):
            critic_loss_grads[:] = [p.grad.clone() for p in critic_params]
            return original(*args, **kwargs)

        model.critic.optimizer.step = record_step
        model.train(gradient_steps=1, batch_size=64)
        assert critic_loss_grads and not all(th.equal(a, b) for a, b in zip(sources, critic_loss_grads))
        for p, grad in zip(critic_params, critic_loss_grads, strict=True):
            assert th.equal(p.grad, grad)
        # the foreach Polyak update is SB3's, bit for bit
        targets = [th.randn(5, 3) for _ in range(3)]
        params = [th.randn(5, 3) for _ in range(3)]
        expected = [t.clone() for t in targets]
        sb3_polyak(params, expected, 0.02)
        polyak_update(params, targets, 0.02)
        assert all(th.equal(a, b) for a, b in zip(targets, expected))
    finally:
        agent.close()


def test_bench_update_times_every_model_at_the_envs_sizes(tmp_path):
    import benchmark_scripts

    bench = benchmark_scripts.load("bench_update")
    out = tmp_path / "update.json"
    bench.main(["--envs", "musclebench/MyoHandReorient100-v0", "--rounds", "2", "--calls", "1", "--rows", "20",
                "--json", str(out)])
    data = json.loads(out.read_text())
    (result,) = data["results"]
    assert (result["obs_dim"], result["act_dim"]) == (200, 39)  # the registry's sizes of the env
    expected = {"sb3-fp32", "ours-fp32"} | ({"ours-bf16"} if precision.cpu_info()["bf16_native"] else set())
    assert set(result["ms_per_4_updates"]) == expected
    assert all(len(w) == 2 and min(w) > 0 for w in result["windows_ms"].values())
    assert result["ratio_to_sb3"]["sb3-fp32"] == 1.0
    assert data["cpu"]["bf16_native"] == precision.cpu_info()["bf16_native"]
    with pytest.raises(SystemExit, match="not a registered musclebench env"):
        bench.env_sizes("musclebench/NoSuchEnv-v0")


def test_bench_update_floor_counts_the_products_the_update_cannot_do_without(tmp_path):
    import benchmark_scripts

    bench = benchmark_scripts.load("bench_update")
    out = tmp_path / "floor.json"
    bench.main(["--envs", "musclebench/MyoHandReorient100-v0", "--rounds", "1", "--calls", "1", "--rows", "20",
                "--floor", "--json", str(out)])
    (result,) = json.loads(out.read_text())["results"]
    floor = result["floor"]
    assert set(floor) == set(result["ms_per_4_updates"])
    for name, f in floor.items():
        assert 0 < f["gemm_share"] <= 1 and f["gemm_ms"] > 0 and f["peak_gflops"] > 0, name
        assert f["gemm_floor_x_sb3"] == pytest.approx(f["gemm_ms"] / result["ms_per_4_updates"]["sb3-fp32"])
    # the critics detached in the actor loss: a ninth fewer FLOPs than SB3's update at these sizes
    assert floor["sb3-fp32"]["flop_ratio_to_sb3"] == 1.0
    assert 0.85 < floor["ours-fp32"]["flop_ratio_to_sb3"] < 0.9
    if "ours-bf16" in floor:  # the same products, in bf16
        assert floor["ours-bf16"]["gflop"] == pytest.approx(floor["ours-fp32"]["gflop"])


def test_bench_twin_critics_batches_sb3s_two_critics_to_the_same_values():
    import benchmark_scripts

    bench = benchmark_scripts.load("bench_twin_critics")
    critic = bench.build_critic(30, 7)
    obs, actions = th.randn(16, 30), th.rand(16, 7)
    (sep_q, sep_g), (bat_q, bat_g) = (bench.forward_backward(critic, way, obs, actions)
                                      for way in (bench.separate_q, bench.batched_q))
    assert all(th.allclose(a, b, atol=1e-6) for a, b in zip(sep_q, bat_q))
    assert len(sep_g) == len(bat_g) == 12 and all(th.allclose(a, b, atol=1e-5) for a, b in zip(sep_g, bat_g))
    result = bench.compare(30, 7, "fp32", rounds=1, calls=1)
    assert result["separate_ms"] > 0 and result["batched_ms"] > 0 and result["ratio"] > 0
    with pytest.raises(SystemExit, match="not a registered musclebench env"):
        bench.main(["--env", "musclebench/NoSuchEnv-v0"])
