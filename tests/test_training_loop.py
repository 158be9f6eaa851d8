"""The training loop's speed options (agents/common/agent.py, agents/common/precision.py): ``overlap`` and ``precision``.

``overlap: false`` must be SB3's loop exactly; ``overlap: true`` may change only which policy
picks the next step's actions (the one before the last step's updates). Every transition, the
auto-resets, terminal observations, truncation bootstrapping, the DynSyn bound schedule, SAR's
action mapping, checkpoints and determinism are checked with the updates overlapping for real
(one sampler worker process).
"""
from __future__ import annotations

import copy
import json

import numpy as np
import pytest
import torch as th
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.vec_env import DummyVecEnv

from agents import toy_task
from agents.common import precision
from agents.common.agent import make_env
from agents.dynsyn.agent import DynSynAgent, weight_bound
from agents.sac import SACAgent
from agents.sar import SARAgent, Synergies

ENV = toy_task.FALL_ENV_ID
N_ENVS = 4
GRADIENT_STEPS = 2
CONFIG = dict(net_arch=[32, 32], gradient_steps=GRADIENT_STEPS, n_workers=1, buffer_size=5000, learning_starts=64,
              learning_rate_schedule="constant", torch_threads=1)
STEPS = 600  # 150 vectorized steps: dozens of terminations and truncations


def make(agent_class=SACAgent, overlap=True, seed=5, **extra):
    return agent_class(ENV, seed=seed, config_overrides={**CONFIG, "overlap": overlap, **extra}, n_envs=N_ENVS)


def replay(agent):
    buffer = agent.model.replay_buffer
    filled = buffer.pos
    return {name: getattr(buffer, name)[: filled + 1].copy()
            for name in ("observations", "actions", "rewards", "dones", "timeouts")}


def policy_state(agent):
    return {key: value.clone() for key, value in agent.model.policy.state_dict().items()}


def assert_same_run(runs):
    """Two runs' replays and policy states agree exactly; returns the first run's state."""
    (replay_a, state_a), (replay_b, state_b) = runs
    for key in replay_a:
        np.testing.assert_array_equal(replay_a[key], replay_b[key], err_msg=key)
    assert_same_state(state_a, state_b)
    return state_a


def assert_same_state(a, b):
    for key, value in a.items():
        assert th.equal(value, b[key]), key


def record_steps(agent):
    """(num_timesteps, gradient updates done) when each vectorized step's actions go to the workers."""
    log = []
    env = agent.model.env
    original = env.step_async

    def step_async(actions):
        log.append((agent.model.num_timesteps, agent.model._n_updates))
        original(actions)

    env.step_async = step_async
    return log


def replay_in_fresh_envs(agent, seed, env_action=lambda a: a):
    """Step fresh in-process copies of the envs with the stored actions; compare with the buffer.

    Checks every stored observation (including the first of each auto-reset episode), reward,
    done flag, truncation flag and the final observation of each truncated episode.
    """
    buffer = agent.model.replay_buffer
    venv = DummyVecEnv([lambda: make_env(ENV) for _ in range(N_ENVS)])
    venv.seed(seed)
    observation = venv.reset()
    np.testing.assert_array_equal(buffer.observations[0], observation)
    ends = {"terminated": 0, "truncated": 0}
    for t in range(buffer.pos):
        observation, rewards, dones, infos = venv.step(env_action(buffer.actions[t]))
        expected = observation.copy()
        if t == buffer.pos - 1:  # the newest slot still holds the terminal observation of an ended episode
            for i in np.flatnonzero(dones):
                expected[i] = infos[i]["terminal_observation"]
        np.testing.assert_allclose(buffer.observations[t + 1], expected, rtol=1e-5, atol=1e-6, err_msg=f"step {t}")
        if t < buffer.pos - 1:  # an auto-reset observation is stored exactly
            np.testing.assert_array_equal(buffer.observations[t + 1], observation, err_msg=f"step {t}")
        np.testing.assert_allclose(buffer.rewards[t], rewards, rtol=1e-6, err_msg=f"step {t}")
        np.testing.assert_array_equal(buffer.dones[t], dones, err_msg=f"step {t}")
        for i, info in enumerate(infos):
            truncated = info["TimeLimit.truncated"]
            assert buffer.timeouts[t, i] == truncated, (t, i)
            if dones[i]:
                ends["truncated" if truncated else "terminated"] += 1
            if truncated:  # bootstrapping reads the true final observation from the side store
                slot = buffer.final_slot[t, i]
                # SB3 stores it through VecNormalize's normalize -> unnormalize: equal to float32 rounding
                np.testing.assert_allclose(buffer.final_observations[i, slot], info["terminal_observation"],
                                           rtol=1e-5, atol=1e-6)
    venv.close()
    return ends


# ------------------------------------------------------------------------------------ overlap off
def test_overlap_off_is_sb3s_own_loop():
    runs = []
    # one agent at a time: SB3 seeds the global RNGs (replay sampling, policy noise) when it builds a model
    for learn in (lambda a: a.learn(STEPS),
                  lambda a: OffPolicyAlgorithm.learn(a.model, total_timesteps=STEPS, reset_num_timesteps=False)):
        agent = make(overlap=False)
        try:
            learn(agent)
            runs.append((replay(agent), policy_state(agent), agent.model._n_updates))
        finally:
            agent.close()
    (ours, our_state, our_updates), (stock, stock_state, stock_updates) = runs
    for key, value in stock.items():
        np.testing.assert_array_equal(ours[key], value, err_msg=key)
    assert_same_state(our_state, stock_state)
    assert our_updates == stock_updates > 0


# ------------------------------------------------------------------------------------ overlap on
def test_overlap_lags_the_actions_by_one_vectorized_step_and_skips_no_update():
    logs = {}
    for overlap in (False, True):
        agent = make(overlap=overlap)
        try:
            logs[overlap] = record_steps(agent)
            agent.learn(STEPS)
            assert agent.model.overlap is overlap and agent.sampler_workers() == 1
            logs[overlap].append((agent.num_timesteps, agent.model._n_updates))
        finally:
            agent.close()
    sequential, overlapped = logs[False], logs[True]
    assert [s for s, _ in sequential] == [s for s, _ in overlapped]
    learning = [i for i, (s, n) in enumerate(sequential) if n > 0]
    assert learning, "no update happened"
    for i in learning[:-1]:  # while stepping, exactly one vectorized step's updates are still queued
        assert overlapped[i][1] == sequential[i][1] - GRADIENT_STEPS, sequential[i]
    assert overlapped[-1] == sequential[-1]  # learn() ends with every update done


@pytest.mark.parametrize("overlap", [False, True])
def test_every_transition_auto_reset_and_truncation_is_exact(overlap):
    agent = make(overlap=overlap)
    try:
        agent.learn(STEPS)
        ends = replay_in_fresh_envs(agent, seed=5)
    finally:
        agent.close()
    assert ends["terminated"] > 0 and ends["truncated"] > 0, ends


def test_runs_are_deterministic_either_way_and_overlap_changes_the_run():
    states = {}
    for overlap in (False, True):
        runs = []
        for _ in range(2):
            agent = make(overlap=overlap)
            try:
                agent.learn(STEPS)
                runs.append((replay(agent), policy_state(agent)))
            finally:
                agent.close()
        states[overlap] = assert_same_run(runs)
    assert any(not th.equal(states[False][k], states[True][k]) for k in states[False])


def test_chunked_learning_flushes_at_each_chunk_end():
    agent = make(overlap=True)
    try:
        for _ in range(3):
            agent.learn(200)
            assert not agent.model.env.pending
            vector_steps_learning = sum(1 for s in range(N_ENVS, agent.num_timesteps + 1, N_ENVS) if s > 64)
            assert agent.model._n_updates == GRADIENT_STEPS * vector_steps_learning
    finally:
        agent.close()


def test_dynsyn_bound_schedule_is_unchanged_by_overlap():
    extra = dict(groups=[[0, 3], [1, 4], [2, 5]], weight_start=200, weight_rate=2e-4)
    seen = {}
    for overlap in (False, True):
        agent = make(DynSynAgent, overlap=overlap, **extra)
        calls, actions = [], []
        train = agent.model.train

        def recording_train(*args, _agent=agent, _train=train, _calls=calls, **kwargs):
            _calls.append((_agent.model.num_timesteps, _agent.model.actor.weight_bound.item()))
            return _train(*args, **kwargs)

        agent.model.train = recording_train
        env = agent.model.env
        step_async = env.step_async

        def recording_step(a, _agent=agent, _step=step_async, _actions=actions):
            _actions.append((_agent.model.num_timesteps, _agent.model.actor.weight_bound.item()))
            _step(a)

        env.step_async = recording_step
        try:
            agent.learn(STEPS)
        finally:
            agent.close()
        for step, bound in calls + actions:  # updates and actions of step t use c(t)
            assert bound == pytest.approx(weight_bound(step, 200, 2e-4, 0.1)), (step, bound)
        assert calls and max(b for _, b in calls) > 0.0
        seen[overlap] = [s for s, _ in calls]
    assert seen[True] == seen[False]  # the same updates at the same steps


def test_sar_training_phase_with_overlap_maps_every_action_exactly(tmp_path):
    rng = np.random.default_rng(0)
    path = tmp_path / "synergies.npz"
    Synergies.fit(rng.uniform(0, 1, (500, 6)), dim=3).save(path)
    agent = make(SARAgent, overlap=True, play_timesteps=0, synergy_path=str(path), synergy_dim=3)
    try:
        assert agent.model.action_space.shape == (3 + 6,)
        agent.learn(STEPS)
        wrapper = agent._synergy_wrapper
        ends = replay_in_fresh_envs(agent, seed=5, env_action=lambda a: wrapper.blend(a))
    finally:
        agent.close()
    assert ends["terminated"] > 0 and ends["truncated"] > 0, ends


def test_checkpoints_with_overlap_hold_every_update_and_resume(tmp_path):
    runs = []
    for name in ("a", "b"):
        agent = SACAgent(ENV, seed=2, config_overrides={**CONFIG, "overlap": True, "checkpoint_interval": 200},
                         n_envs=N_ENVS, log_dir=tmp_path / name)
        try:
            agent.learn(STEPS)
        finally:
            agent.close()
        runs.append(tmp_path / name / "checkpoints")
    for directory in runs:
        step_dirs = sorted(directory.glob("step_*"))
        assert step_dirs, "no periodic checkpoint written"
        for step_dir in step_dirs:
            manifest = json.loads((step_dir / "manifest.json").read_text())
            restored = SACAgent.load_checkpoint(step_dir)
            try:
                step = restored.num_timesteps
                assert step == manifest["num_timesteps"]
                # a checkpoint taken while updates were queued holds them done
                learning_steps = sum(1 for s in range(N_ENVS, step + 1, N_ENVS) if s > 64)
                assert restored.model._n_updates == GRADIENT_STEPS * learning_steps
            finally:
                restored.close()
    # the same seed gives the same checkpoints
    a, b = (SACAgent.load_checkpoint(d) for d in runs)
    try:
        assert a.num_timesteps == b.num_timesteps
        assert_same_state(policy_state(a), policy_state(b))
        a.learn(100)
        assert a.num_timesteps == b.num_timesteps + 100 and not a.model.env.pending
    finally:
        a.close()
        b.close()


# ------------------------------------------------------------------------------------ precision
def test_precision_resolution_and_refusal(monkeypatch):
    with pytest.raises(ValueError, match="precision must be one of"):
        precision.resolve_precision("fp16")
    monkeypatch.setattr(precision, "cpu_info", lambda: {"model": "Test CPU", "arch": "x86_64", "bf16_native": False,
                                                        "bf16_flags": []})
    assert precision.resolve_precision("auto") == "fp32"
    assert precision.resolve_precision("fp32") == "fp32"
    with pytest.raises(ValueError, match="native bf16.*Test CPU.*precision=auto or precision=fp32"):
        precision.resolve_precision("bf16")
    with pytest.raises(ValueError, match="native bf16"):
        make(overlap=False, precision="bf16")
    monkeypatch.setattr(precision, "cpu_info", lambda: {"model": "Test CPU", "arch": "x86_64", "bf16_native": True,
                                                        "bf16_flags": ["amx_bf16"]})
    assert precision.resolve_precision("auto") == "bf16"


def test_cpu_info_reads_the_flags():
    info = precision.cpu_info()
    assert set(info) >= {"model", "arch", "bf16_native", "bf16_flags", "torch_capability"}
    assert info["bf16_native"] == bool(info["bf16_flags"])


def test_bf16_computes_the_networks_in_bf16_and_keeps_fp32_state(monkeypatch):
    monkeypatch.setattr(precision, "cpu_info", lambda: {"model": "Test CPU", "arch": "x86_64", "bf16_native": True,
                                                        "bf16_flags": ["amx_bf16"]})
    fp32, bf16 = make(overlap=False, precision="fp32", seed=1), make(overlap=False, precision="bf16", seed=1)
    try:
        assert fp32.precision == "fp32" and bf16.precision == "bf16"
        assert list(fp32.model.policy.state_dict()) == list(bf16.model.policy.state_dict())
        assert_same_state(policy_state(fp32), policy_state(bf16))  # same initial weights
        converted = [type(m).__name__ for m in bf16.model.policy.modules() if type(m).__name__.startswith("Bf16")]
        assert "Bf16Sequential" in converted and "Bf16Linear" in converted
        obs = th.as_tensor(np.random.default_rng(0).normal(size=(64, 10)), dtype=th.float32)
        with th.no_grad():
            a32 = fp32.model.actor(obs, deterministic=True)
            a16 = bf16.model.actor(obs, deterministic=True)
        assert a16.dtype == th.float32
        assert not th.equal(a32, a16)  # rounded through bf16...
        assert th.allclose(a32, a16, atol=0.05)  # ...but the same function
        for agent in (fp32, bf16):
            agent.learn(300)
        for agent in (fp32, bf16):
            assert all(p.dtype == th.float32 for p in agent.model.policy.parameters())
            for optimizer in (agent.model.actor.optimizer, agent.model.critic.optimizer):
                for state in optimizer.state.values():
                    assert state["exp_avg"].dtype == th.float32 and state["exp_avg_sq"].dtype == th.float32
        assert bf16.model._n_updates == fp32.model._n_updates > 0
    finally:
        fp32.close()
        bf16.close()


def test_convert_to_bf16_is_idempotent_and_keeps_parameters():
    module = th.nn.Sequential(th.nn.Linear(4, 8), th.nn.ReLU(), th.nn.Linear(8, 2))
    holder = th.nn.Module()
    holder.trunk, holder.head = module, th.nn.Linear(2, 1)
    before = {k: v.clone() for k, v in holder.state_dict().items()}
    assert precision.convert_to_bf16(holder) == 2
    assert precision.convert_to_bf16(holder) == 0
    assert_same_state(before, holder.state_dict())
    out = holder.head(holder.trunk(th.ones(3, 4)))
    assert out.dtype == th.float32
    out.sum().backward()
    assert holder.trunk[0].weight.grad.dtype == th.float32


# ------------------------------------------------------------------------------------ the update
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


# ------------------------------------------------------------------------------------ the sampler's share
def test_overlapped_sampler_takes_every_core_below_the_learner_and_changes_no_result():
    import os

    from agents.common.agent import SAMPLER_NICE
    from agents.common.vec_env import usable_cores

    runs = []
    for workers in (1, None):  # one worker, and the default: one per usable core
        agent = make(overlap=True, n_workers=workers)
        try:
            venv = agent.model.env.venv.venv  # OverlapVecEnv -> VecNormalize -> BatchedSubprocVecEnv
            if workers is None:
                assert agent.sampler_workers() == venv.n_workers == min(usable_cores(), N_ENVS)
                assert agent.sampler_nice() == venv.nice == SAMPLER_NICE
                venv.get_attr("spec")  # a round trip to every worker: each has set its priority
                own = os.getpriority(os.PRIO_PROCESS, 0)
                for process in venv.processes:  # each worker below the learner's priority
                    assert os.getpriority(os.PRIO_PROCESS, process.pid) == min(19, own + SAMPLER_NICE)
            agent.learn(STEPS)
            runs.append((replay(agent), policy_state(agent)))
        finally:
            agent.close()
    # which worker steps which env, and at which priority, changes nothing in the run
    assert_same_run(runs)
    sequential = make(overlap=False)
    try:
        assert sequential.sampler_nice() == 0  # without overlap the learner waits anyway
    finally:
        sequential.close()


def test_bench_update_times_every_model_at_the_envs_sizes(tmp_path):
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parent))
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
