"""The DEP-RL agent (agents/deprl/agent.py): DEP's interventions inside the agent, a fresh run's
prefill on a real body, exact checkpoints, the agent suite SAC, DynSyn and SAR pass
(tests/test_agents/test_agents.py), and the harness on every env id."""
from __future__ import annotations

import json

import numpy as np
import pytest
import torch as th
import yaml

import musclebench  # noqa: F401  registers the ids
from musclebench import registry as env_registry

import benchmark_scripts  # tests/benchmark_scripts.py
from agents import toy_task
from agents.common.checkpoint.format import CheckpointError
from agents.deprl import DepRLAgent
from agents.registry import AGENTS, load_agent, load_config
from agents.sac import SACAgent
from deprl_helpers import runs_of

TOY = toy_task.ENV_ID
TOY_SENSORS = list(range(4, 10))  # the toy task has no muscle lengths: its six activations
# dep_warmup_steps 100: a prefill of 25 vectorized steps of 4 envs (the toy task's default is Tonic's 1e4)
TOY_CONFIG = dict(net_arch=[64, 64], gradient_steps=1, n_workers=0, buffer_size=20_000, learning_starts=100,
                  torch_threads=1, dep_sensors=TOY_SENSORS, dep_warmup_steps=100)


# ---------------------------------------------------------------------------------------- DEP inside the agent
def make(p, seed=0, **extra):
    config = {**TOY_CONFIG, "intervention_proba": p, "test_episode_every": 0, **extra}
    return DepRLAgent(TOY, seed=seed, config_overrides=config, n_envs=4)


def record(agent):
    """(policy actions, executed actions, intervening mask, DEP's actions) of every vectorized step."""
    wrapper, log = agent.dep_switch, []
    original, act = wrapper.step_async, wrapper.dep.act

    def dep_act(sensors):
        excitation = act(sensors)
        log[-1]["dep"] = wrapper.dep_action(excitation)
        return excitation

    def step_async(actions):
        log.append({"policy": np.array(actions, copy=True)})
        original(actions)
        log[-1].update(executed=wrapper.executed.copy(), mask=wrapper.intervening.copy())

    wrapper.dep.act = dep_act
    wrapper.step_async = step_async
    return log


@pytest.mark.parametrize("overlap", [True, False])
def test_with_probability_one_every_action_is_deps_and_stored(overlap):
    agent = make(1.0, overlap=overlap, learning_starts=40)
    try:
        log = record(agent)
        agent.learn(400)
        actions = agent.model.replay_buffer.actions[: agent.model.replay_buffer.pos]
    finally:
        agent.close()
    assert len(log) == 100 == len(actions)
    for step, entry in zip(log, actions, strict=True):
        assert step["mask"].all()
        np.testing.assert_array_equal(step["executed"], step["dep"].astype(np.float32))
        np.testing.assert_array_equal(entry, step["executed"])  # the replay holds what the envs executed
    assert not np.allclose(log[-1]["executed"], log[-1]["policy"])


def test_with_probability_zero_no_dep_action_is_executed():
    agent = make(0.0, dep_warmup_steps=0)
    try:
        log = record(agent)
        agent.learn(400)
        actions = agent.model.replay_buffer.actions[: agent.model.replay_buffer.pos]
    finally:
        agent.close()
    for step, entry in zip(log, actions, strict=True):
        assert not step["mask"].any()
        np.testing.assert_array_equal(entry, step["policy"])


@pytest.mark.parametrize("warmup", [100, 102])
def test_the_prefill_drives_every_env_with_dep_and_training_starts_after_it(warmup):
    """dep_warmup_steps W: DEP drives every env while num_timesteps < W (ceil(W / 4) vectorized
    steps of 4 envs), its C learning from the start; the replay stores DEP's actions; the first
    gradient update comes after the prefill even when learning_starts is smaller."""
    agent = make(0.0, learning_starts=40, dep_warmup_steps=warmup)
    n_prefill = -(-warmup // 4)
    try:
        assert agent.model.learning_starts == warmup == agent.training_starts
        log = record(agent)
        agent.learn(4 * (n_prefill - 1))
        assert agent.model._n_updates == 0
        agent.learn(4)  # the prefill's last step: an update may follow it (SB3: num_timesteps > learning_starts)
        assert agent.model._n_updates == (0 if warmup % 4 == 0 else 1)
        prefill_C = agent.dep_switch.dep.C_norm.copy()
        agent.learn(4 * 10)
        assert agent.model._n_updates > 0
        actions = agent.model.replay_buffer.actions[: agent.model.replay_buffer.pos]
    finally:
        agent.close()
    assert [bool(s["mask"].all()) for s in log] == [True] * n_prefill + [False] * 10
    assert not any(s["mask"].any() for s in log[n_prefill:])
    for step, entry in zip(log[:n_prefill], actions, strict=False):
        np.testing.assert_array_equal(entry, step["dep"].astype(np.float32))  # DEP's, stored
    assert np.abs(prefill_C).max() > 0  # C learned during the prefill
    dep_actions = np.array([s["dep"] for s in log[:n_prefill]])
    assert dep_actions[10:].std(axis=0).mean() > 0.05  # not one constant action


def test_interventions_follow_the_schedule_inside_the_agent():
    agent = make(0.05, seed=2, dep_warmup_steps=0, intervention_length=4)
    try:
        log = record(agent)
        agent.learn(8000)
    finally:
        agent.close()
    masks = np.array([s["mask"] for s in log])
    for e in range(4):
        assert all(r % 4 == 0 for r in runs_of(masks[:, e]))
    expected = 0.05 * 4 / (0.05 * 4 + 0.95)
    assert abs(masks.mean() - expected) < 0.05, masks.mean()
    for s in log:
        np.testing.assert_array_equal(s["executed"][~s["mask"]], s["policy"][~s["mask"]])
        np.testing.assert_array_equal(s["executed"][s["mask"]], s["dep"][s["mask"]].astype(np.float32))


# ---------------------------------------------------------------------------------------- real bodies
@pytest.mark.slow
def test_a_fresh_run_on_myolegs_stores_dep_oscillations_first(shared_assets):
    """A fresh deprl run on MyoLegs-Walk (its default config: a 2e5-step prefill) stores DEP's
    actions first: they vary and change smoothly (lag-1 autocorrelation well above that of the
    policy's actions, stored by the same run without the prefill). benchmarks/deprl_prefill.py
    measures the same at the default 80 envs."""
    prefill = benchmark_scripts.load("deprl_prefill")
    small = {"n_workers": 0, "net_arch": [64, 64], "gradient_steps": 1, "batch_size": 64, "buffer_size": 5000}
    dep = prefill.measure("musclebench/MyoLegsWalk-v0", 150, n_envs=2, overrides=small)
    policy = prefill.measure("musclebench/MyoLegsWalk-v0", 150, n_envs=2, overrides={**small, "dep_warmup_steps": 0})
    print(f"prefill: {dep}\nno prefill: {policy}")
    assert dep["dep_warmup_steps"] == 200_000 and dep["dep_share"] == 1.0 and dep["gradient_updates"] == 0
    assert dep["constant_series"] == 0
    assert dep["sd"] >= 0.05 and dep["lag1"] >= 0.6
    assert policy["dep_share"] < 0.05 and policy["gradient_updates"] > 0  # interventions only
    assert dep["lag1"] > policy["lag1"] + 0.3


# ---------------------------------------------------------------------------------------- checkpoints
def dep_arrays(agent) -> dict:
    return {**{f"dep.{k}": v for k, v in agent.dep_switch.dep.state().items()},
            "dep.C_norm": agent.dep_switch.dep.C_norm,
            **{f"schedule.{k}": v for k, v in agent.dep_switch.schedule.state().items() if k != "rng"},
            "schedule.rng": json.dumps(agent.dep_switch.schedule.state()["rng"], sort_keys=True)}


def snapshot(agent) -> dict:
    buffer = agent.model.replay_buffer
    filled = buffer.pos + 1
    return {"replay." + n: getattr(buffer, n)[:filled].copy() for n in ("observations", "actions", "rewards", "dones")} | {
        "policy." + k: v.clone() for k, v in agent.model.policy.state_dict().items()} | dep_arrays(agent) | {
        "obs_mean": agent.vec_env.obs_rms.mean.copy(), "steps": agent.num_timesteps, "updates": agent.model._n_updates}


def assert_same(a: dict, b: dict) -> None:
    assert a.keys() == b.keys()
    for key, value in a.items():
        if isinstance(value, th.Tensor):
            assert th.equal(value, b[key]), key
        else:
            np.testing.assert_array_equal(value, b[key], err_msg=key)


def test_checkpoint_and_resume_are_exact(tmp_path):
    """N/2 + save + N/2 = N/2 + save + load + N/2: replay, weights, DEP and schedule state, bit for
    bit. The checkpoint holds the episodes in progress (in a sampler worker), so the resumed run
    goes on with them, as the uninterrupted one does."""
    config = {**TOY_CONFIG, "intervention_proba": 0.05, "n_workers": 1, "learning_starts": 40}
    first = DepRLAgent(TOY, seed=4, config_overrides=config, n_envs=4)
    try:
        first.learn(400)
        first.save_checkpoint(tmp_path)
        at_save = snapshot(first)
        first.learn(400)
        straight = snapshot(first)
    finally:
        first.close()
    resumed = load_agent(tmp_path)
    try:
        assert isinstance(resumed, DepRLAgent)
        assert_same(snapshot(resumed), at_save)
        resumed.learn(400)
        assert_same(snapshot(resumed), straight)
        assert resumed.dep_switch.dep.t == 200
    finally:
        resumed.close()
    state = th.load(sorted(tmp_path.glob("step_*"))[-1] / "state.pt", weights_only=True)  # plain data only
    assert "dep" in state["extra"] and "schedule" in state["extra"]
    with pytest.raises(CheckpointError, match="'deprl' agent, not 'sac'"):
        SACAgent.load_checkpoint(tmp_path)


# ---------------------------------------------------------------------------------------- the agent suite
def test_config_follows_tables_a3_a4():
    walk = load_config("deprl", "musclebench/MyoLegsWalk-v0")
    assert (walk.dep_bias_rate, walk.dep_buffer_size, walk.intervention_length, walk.intervention_proba) == (
        0.002, 200, 5, 0.0004)
    assert (walk.dep_kappa, walk.dep_normalization, walk.dep_q_norm, walk.dep_regularization) == (
        1169.7, "independent", "l2", 32)
    assert (walk.dep_s4avg, walk.dep_sensor_delay, walk.dep_tau, walk.test_episode_every) == (2, 1, 40, 3)
    assert (walk.dep_time_dist, walk.dep_with_learning, walk.n_step, walk.ent_coef) == (5, True, 2, 0.2)
    assert (walk.learning_rate, walk.learning_rate_schedule, walk.n_envs) == (3e-4, "constant", 80)
    assert (walk.gamma, walk.batch_size, walk.total_timesteps) == (0.98, 256, 3_000_000)  # SAC's rows
    ostrich = load_config("deprl", "musclebench/OstrichRun-v0")
    assert (ostrich.dep_bias_rate, ostrich.dep_buffer_size, ostrich.intervention_length, ostrich.dep_kappa,
            ostrich.dep_s4avg, ostrich.dep_tau) == (0.03, 90, 4, 20, 1, 8)
    assert (ostrich.intervention_proba, ostrich.dep_time_dist, ostrich.total_timesteps) == (0.0004, 5, 5_000_000)
    for env_id in ("musclebench/LegsWalkDiagnal-v0", "musclebench/LegsWalkFast-v0",
                   "musclebench/MyoLegsWalkHilly-v0", "musclebench/MyoLegsWalkRough-v0"):  # Table A.4
        assert load_config("deprl", env_id).as_dict() == load_config("deprl", "musclebench/MyoLegsWalk-v0").as_dict()
    assert load_config("deprl", "musclebench/FullBodyGait-v0").total_timesteps == 50_000_000
    assert "deprl" in AGENTS and DepRLAgent.config_files == ("sac", "deprl")


def test_config_overrides_and_errors():
    assert load_config("deprl", TOY, {"dep_kappa": 3.0}).dep_kappa == 3.0
    with pytest.raises(KeyError, match="unknown config keys for agent 'deprl'"):
        load_config("deprl", TOY, {"kappa": 3.0})
    with pytest.raises(ValueError, match="'dep_normalization' must be one of"):
        load_config("deprl", TOY, {"dep_normalization": "rows"})
    with pytest.raises(ValueError, match="'intervention_proba' must lie in"):
        load_config("deprl", TOY, {"intervention_proba": 1.5})
    with pytest.raises(ValueError, match="'dep_buffer_size'"):
        load_config("deprl", TOY, {"dep_buffer_size": 10})
    with pytest.raises(TypeError, match="'intervention_length' must be int"):
        load_config("deprl", TOY, {"intervention_length": 2.5})
    assert DepRLAgent.check_overrides(TOY, {"dep_tau": 1}) is not None
    with pytest.raises(ValueError, match="no block 'muscle_length'"):
        DepRLAgent(TOY, config_overrides={**TOY_CONFIG, "dep_sensors": "muscle_length"}, n_envs=2)
    with pytest.raises(ValueError, match="one sensor per muscle"):
        DepRLAgent(TOY, config_overrides={**TOY_CONFIG, "dep_sensors": [4, 5]}, n_envs=2)


evaluate = toy_task.mean_return


def test_deprl_learns_toy_task():
    # the toy task is easy: interventions every ~250 steps per env, as often as they are helpful there
    agent = DepRLAgent(TOY, seed=0, config_overrides={**TOY_CONFIG, "intervention_proba": 0.004}, n_envs=2)
    try:
        before = evaluate(agent)
        agent.learn(5000)
        after = evaluate(agent)
    finally:
        agent.close()
    print(f"deprl: return {before:.1f} -> {after:.1f}")
    assert agent.num_timesteps == 5000
    assert after > before + 10.0, (before, after)


def test_predict_checks_the_observation_and_stays_in_bounds():
    agent = make(0.5)
    try:
        with pytest.raises(ValueError, match="observation must have shape"):
            agent.predict(np.zeros(7, np.float32))
        action = agent.predict(np.zeros(10, np.float32))
        assert action.shape == (6,) and action.dtype == np.float32 and np.abs(action).max() <= 1.0
        agent.learn(0)
        with pytest.raises(ValueError, match="steps must be >= 0"):
            agent.learn(-1)
    finally:
        agent.close()


def test_same_seed_same_run_other_seed_other_run():
    runs = []
    for seed in (7, 7, 8):
        agent = make(0.05, seed=seed, n_workers=1)
        try:
            agent.learn(600)
            runs.append(snapshot(agent))
        finally:
            agent.close()
    assert_same(runs[0], runs[1])
    assert not np.array_equal(runs[0]["replay.actions"], runs[2]["replay.actions"])


# ---------------------------------------------------------------------------------------- the harness
def _env_params():
    return [pytest.param(e.id, marks=[pytest.mark.slow] if e.slow else [], id=e.name)
            for e in env_registry.ENVIRONMENTS]


@pytest.mark.parametrize("env_id", _env_params())
def test_harness_runs_deprl_end_to_end(env_id, tmp_path, shared_assets):
    from harness import cli
    from harness.spec import Layout
    from musclebench import leaderboard

    out = tmp_path / "out"
    argv = ["deprl", "--env", env_id, "--out", str(out), "--steps", "200", "--eval-every", "100", "--seeds", "1",
            "--n-envs", "2", "--eval-episodes", "1", "--no-progress",
            "--set", "net_arch=[16,16]", "--set", "learning_starts=20", "--set", "batch_size=32",
            "--set", "buffer_size=1000", "--set", "n_workers=0", "--set", "intervention_proba=0.05"]
    assert cli.main(argv) == 0
    result = Layout(out).result("deprl", env_id)
    assert leaderboard.validate_paths([result]) == []
    entry = yaml.safe_load(result.read_text())
    assert entry["agent"] == "deprl" and [p["step"] for p in entry["curve"]] == [0, 100, 200]
    assert entry["agent_config"]["dep_kappa"] == load_config("deprl", env_id).dep_kappa
