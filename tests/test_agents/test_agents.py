"""Tests of the reference agents (agents/): configs, DynSyn expansion, replay, sampler, learning, checkpoints."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch as th

from agents import toy_task
from agents.common.config import config_hash
from agents.registry import load_config
from agents.dynsyn.policy import DynSynActor, expansion_indices, validate_groups
from agents.dynsyn.agent import DynSynAgent, weight_bound
from agents.common.replay import CompactReplayBuffer
from agents.sac import SACAgent
from agents.sar import SARAgent, Synergies, SynergyVecWrapper

REPO = Path(__file__).resolve().parents[2]
TOY = toy_task.ENV_ID
# Test-sized SAC: small nets, in-process envs, one update per env step.
TOY_CONFIG = dict(net_arch=[64, 64], gradient_steps=1, n_workers=0, buffer_size=20_000, learning_starts=100,
                  learning_rate_schedule="constant", torch_threads=1)


evaluate = toy_task.mean_return


# ---------------------------------------------------------------------------------------- configs
def test_config_follows_tables_a3_a4():
    sac = load_config("sac", "musclebench/MyoLegsWalk-v0")
    assert (sac.gamma, sac.tau, sac.buffer_size, sac.n_envs) == (0.98, 0.02, 3_000_000, 80)
    assert (sac.batch_size, sac.learning_starts, sac.gradient_steps, sac.train_freq) == (256, 100, 4, 1)
    assert sac.net_arch == [256, 256] and sac.total_timesteps == 3_000_000
    assert sac.normalize_observation and not sac.normalize_reward and sac.clip_observation == 10
    dynsyn = load_config("dynsyn", "musclebench/MyoLegsWalkHilly-v0")
    assert (dynsyn.weight_start, dynsyn.weight_rate, dynsyn.gamma) == (1e6, 5e-8, 0.98)
    sar = load_config("sar", "musclebench/MyoLegsWalkRough-v0")
    assert (sar.play_timesteps, sar.total_timesteps, sar.synergy_dim) == (0, 3_000_000, 20)
    assert load_config("sar", "musclebench/MyoLegsWalk-v0").play_timesteps == 1_500_000


def test_config_overrides_and_errors():
    config = load_config("sac", TOY, {"gamma": 0.9})
    assert config.gamma == 0.9 and config_hash(config) != config_hash(load_config("sac", TOY))
    plain = config.as_dict()
    assert config_hash(config) == config_hash(plain) == config_hash(dict(reversed(list(plain.items()))))
    with pytest.raises(KeyError, match="unknown config keys"):
        load_config("sac", TOY, {"gama": 0.9})
    with pytest.raises(KeyError, match="known agents"):
        load_config("ppo", TOY)


def test_typed_configs_check_every_value_when_loaded():
    """A wrong type or a value out of range is a one-line error naming the key, at load time."""
    with pytest.raises(TypeError, match="config key 'batch_size' must be int, got 25.6"):
        load_config("sac", TOY, {"batch_size": 25.6})
    with pytest.raises(TypeError, match="config key 'overlap' must be bool"):
        load_config("sac", TOY, {"overlap": "yes"})
    with pytest.raises(ValueError, match="config key 'gamma' must be <= 1"):
        load_config("sac", TOY, {"gamma": 2})
    with pytest.raises(ValueError, match="config key 'precision' must be one of fp32, bf16, auto"):
        load_config("sac", TOY, {"precision": "fp16"})
    with pytest.raises(ValueError, match="config key 'blend_weight' must lie in"):
        load_config("sar", TOY, {"blend_weight": 1.5})
    with pytest.raises(KeyError, match="unknown config keys for agent 'sac'.*weight_start"):
        load_config("sac", TOY, {"weight_start": 10})  # DynSyn's key is not SAC's
    assert load_config("dynsyn", TOY, {"weight_start": 10}).weight_start == 10


def test_the_typed_config_hashes_as_the_yaml_gave_it():
    """The hash recorded in result entries is the hash of the plain YAML values (ints stay ints)."""
    import json

    config = load_config("sar", "musclebench/MyoLegsWalk-v0")
    plain = config.as_dict()
    assert type(plain["return_percentile"]) is int and type(plain["learning_starts"]) is int
    canonical = json.dumps(plain, sort_keys=True, separators=(",", ":"), default=str)
    import hashlib

    assert config_hash(config) == hashlib.sha256(canonical.encode()).hexdigest()[:12]


# ---------------------------------------------------------------------------------------- DynSyn
GROUPS = [[5, 2], [0, 3], [1, 4]]  # deliberately unsorted: the actor sorts members and groups


def make_actor(groups=GROUPS, n_muscles=6):
    obs_space = gym.spaces.Box(-np.inf, np.inf, (4,), np.float32)
    act_space = gym.spaces.Box(-1, 1, (n_muscles,), np.float32)
    from torch import nn

    return DynSynActor(obs_space, act_space, net_arch=[8], features_extractor=nn.Flatten(), features_dim=4,
                       groups=groups)


def test_groups_are_validated():
    assert validate_groups(GROUPS, 6) == [[0, 3], [1, 4], [2, 5]]
    for bad in ([[0, 1], [1, 2, 3, 4, 5]], [[0, 1, 2]], [[0, 1, 2, 3, 4, 6]], [[], [0, 1, 2, 3, 4, 5]]):
        with pytest.raises(ValueError, match="partition|empty"):
            validate_groups(bad, 6)


def test_expansion_indices_follow_group_concatenation_order():
    group_of_muscle, weight_column = expansion_indices([[0, 3], [1, 4, 5], [2]], 6)
    assert group_of_muscle.tolist() == [0, 1, 2, 0, 1, 1]
    # first members read the constant columns 0..2; muscles 3, 4, 5 read weights 0, 1, 2 (columns 3..5)
    assert weight_column.tolist() == [0, 1, 2, 3, 4, 5]
    _, weight_column = expansion_indices([[0, 5], [1, 2], [3, 4]], 6)
    assert weight_column.tolist() == [0, 1, 4, 2, 5, 3]


def test_dynsyn_expansion_is_exact():
    actor = make_actor([[0, 5], [1, 2], [3, 4]])
    group_action = th.tensor([[0.5, -0.8, 0.95], [-0.2, 0.3, 1.0]])
    raw = th.tensor([[10.0, -10.0, 0.2], [0.0, 10.0, 10.0]])  # weights of muscles 5, 2, 4

    actor.set_weight_bound(0.0)  # before a_D: every member takes exactly its group's action
    expected = group_action[:, [0, 1, 1, 2, 2, 0]]
    assert th.equal(actor.expand(group_action, raw), expected)

    actor.set_weight_bound(0.05)
    out = actor.expand(group_action, raw)
    w5 = 1 + np.clip(0.1 * np.tanh([10.0, 0.0]), -0.05, 0.05)
    w2 = 1 + np.clip(0.1 * np.tanh([-10.0, 10.0]), -0.05, 0.05)
    w4 = 1 + np.clip(0.1 * np.tanh([0.2, 10.0]), -0.05, 0.05)
    manual = np.stack([
        group_action[:, 0].numpy(), group_action[:, 1].numpy(), group_action[:, 1].numpy() * w2,
        group_action[:, 2].numpy(), group_action[:, 2].numpy() * w4, group_action[:, 0].numpy() * w5,
    ], axis=1)
    np.testing.assert_allclose(out.numpy(), np.clip(manual, -1, 1), rtol=1e-6)
    assert out.abs().max() <= 1.0
    assert out[1, 4] == 1.0  # 1.0 * 1.05 is clipped

    actor.set_weight_bound(1.0)  # c above kappa: the weight is still bounded by kappa = 0.1
    out = actor.expand(th.full((1, 3), 0.5), th.full((1, 3), 50.0))
    np.testing.assert_allclose(out.numpy(), [[0.5, 0.5, 0.55, 0.5, 0.55, 0.55]], rtol=1e-6)


def test_dynsyn_actor_outputs_and_entropy_over_groups():
    actor = make_actor()
    obs = th.randn(7, 4)
    actions, log_prob = actor.action_log_prob(obs)
    assert actions.shape == (7, 6) and log_prob.shape == (7,)
    assert th.equal(actions[:, 0], actions[:, 3]) and th.equal(actions[:, 2], actions[:, 5])
    assert actor.action_dist.action_dim == 3 and actor.weight_mu.out_features == 3
    deterministic = actor(obs, deterministic=True)
    assert th.equal(deterministic, actor(obs, deterministic=True))


def test_weight_bound_schedule():
    assert weight_bound(0, 1e6, 5e-8, 0.1) == 0.0
    assert weight_bound(1_000_000, 1e6, 5e-8, 0.1) == 0.0
    assert weight_bound(2_000_000, 1e6, 5e-8, 0.1) == pytest.approx(0.05)
    assert weight_bound(3_000_000, 1e6, 5e-8, 0.1) == pytest.approx(0.1)
    assert weight_bound(9_000_000, 1e6, 5e-8, 0.1) == pytest.approx(0.1)
    assert weight_bound(40_000_000, 3e7, 5e-9, 0.1) == pytest.approx(0.05)


# ---------------------------------------------------------------------------------------- replay
def test_compact_replay_bootstraps_from_true_final_observation():
    obs_space = gym.spaces.Box(-np.inf, np.inf, (1,), np.float32)
    act_space = gym.spaces.Box(-1, 1, (1,), np.float32)
    buffer = CompactReplayBuffer(20, obs_space, act_space, device="cpu", n_envs=2, min_episode_steps=3)
    assert buffer.observations.dtype == np.float32 and not hasattr(buffer, "next_observations")
    # env 0 truncates at t=2 (final obs 102, reset to 200); env 1 terminates at t=1 (final 301, reset 400)
    rows = [
        (np.array([[0.0], [300.0]]), np.array([[1.0], [300.5]]), [False, False], [{}, {}]),
        (np.array([[1.0], [300.5]]), np.array([[2.0], [301.0]]), [False, True],
         [{}, {"TimeLimit.truncated": False}]),
        (np.array([[2.0], [400.0]]), np.array([[102.0], [401.0]]), [True, False],
         [{"TimeLimit.truncated": True}, {}]),
        (np.array([[200.0], [401.0]]), np.array([[201.0], [402.0]]), [False, False], [{}, {}]),
    ]
    for t, (obs, next_obs, done, infos) in enumerate(rows):
        buffer.add(obs, next_obs, np.zeros((2, 1)), np.array([t, t]), np.array(done), infos)
    samples = buffer._get_samples(np.array([0, 1, 2, 3] * 50))
    obs = samples.observations.numpy().ravel()
    next_obs = samples.next_observations.numpy().ravel()
    dones = samples.dones.numpy().ravel()
    truth = {0.0: (1.0, 0), 1.0: (2.0, 0), 2.0: (102.0, 0), 200.0: (201.0, 0),
             300.0: (300.5, 0), 300.5: (None, 1), 400.0: (401.0, 0), 401.0: (402.0, 0)}
    for o, n, d in zip(obs, next_obs, dones, strict=True):
        expected_next, expected_done = truth[float(o)]
        assert d == expected_done
        if expected_next is not None:  # a terminated transition's next obs is masked by done
            assert n == expected_next


def test_compact_replay_save_load(tmp_path):
    obs_space = gym.spaces.Box(-np.inf, np.inf, (3,), np.float32)
    act_space = gym.spaces.Box(-1, 1, (2,), np.float32)
    buffer = CompactReplayBuffer(10, obs_space, act_space, device="cpu", n_envs=1, min_episode_steps=2)
    for t in range(13):
        buffer.add(np.full((1, 3), t), np.full((1, 3), t + 1), np.full((1, 2), t / 20), np.array([t]),
                   np.array([t % 4 == 3]), [{"TimeLimit.truncated": t % 4 == 3}])
    buffer.save(tmp_path / "replay")
    copy = CompactReplayBuffer(10, obs_space, act_space, device="cpu", n_envs=1, min_episode_steps=2)
    copy.load(tmp_path / "replay")
    assert (copy.pos, copy.full) == (buffer.pos, buffer.full)
    for name in CompactReplayBuffer._ARRAYS:
        np.testing.assert_array_equal(getattr(copy, name), getattr(buffer, name))


# ---------------------------------------------------------------------------------------- sampler
def test_batched_vec_env_matches_dummy_vec_env():
    from stable_baselines3.common.vec_env import DummyVecEnv

    from agents.common.vec_env import BatchedSubprocVecEnv

    fns = [lambda: gym.make(TOY) for _ in range(5)]
    batched = BatchedSubprocVecEnv(fns, n_workers=2)
    dummy = DummyVecEnv(fns)
    try:
        assert batched.n_workers == 2
        for venv in (batched, dummy):
            venv.seed(7)
        np.testing.assert_array_equal(batched.reset(), dummy.reset())
        rng = np.random.default_rng(0)
        for _ in range(toy_task.MAX_EPISODE_STEPS + 3):
            action = rng.uniform(-1, 1, (5, 6)).astype(np.float32)
            a, b = batched.step(action), dummy.step(action)
            for x, y in zip(a[:3], b[:3], strict=True):
                np.testing.assert_allclose(x, y, rtol=1e-6)
            for info_a, info_b in zip(a[3], b[3], strict=True):
                assert info_a["TimeLimit.truncated"] == info_b["TimeLimit.truncated"]
                if "terminal_observation" in info_b:
                    np.testing.assert_array_equal(info_a["terminal_observation"], info_b["terminal_observation"])
        assert batched.get_attr("n_muscles", indices=[4]) == [6]
        assert len(batched.env_method("muscle_activations")) == 5
    finally:
        batched.close()
        dummy.close()


@pytest.mark.parametrize("how, said", [(signal.SIGKILL, "was killed by signal 9 (SIGKILL: on Linux most often the "
                                                         "kernel's out-of-memory killer; see dmesg)"),
                                       (signal.SIGTERM, "was killed by signal 15")])
def test_a_dead_sampler_worker_is_named_with_how_it_ended(how, said):
    """A worker killed under the learner (the OOM killer did it to a Legs-Walk run) is one line
    naming the worker, its envs and the signal, not a bare EOFError; close() still returns."""
    from agents.common.vec_env import BatchedSubprocVecEnv, SamplerWorkerDied

    batched = BatchedSubprocVecEnv([lambda: gym.make(TOY) for _ in range(4)], n_workers=2)
    try:
        batched.reset()
        os.kill(batched.processes[1].pid, how)
        batched.processes[1].join(timeout=30)
        with pytest.raises(SamplerWorkerDied) as caught:
            batched.step(np.zeros((4, *batched.action_space.shape), np.float32))
        assert str(caught.value) == f"sampler worker 1 (pid {batched.processes[1].pid}, envs 2-3) {said}"
    finally:
        batched.close()
    assert batched.closed


# ---------------------------------------------------------------------------------------- learning
@pytest.mark.parametrize("agent_class, extra, steps", [
    (SACAgent, {}, 5000),
    (DynSynAgent, {"groups": toy_task.GROUPS, "weight_start": 1500, "weight_rate": 1e-4}, 3000),
])
def test_agent_learns_toy_task(agent_class, extra, steps):
    agent = agent_class(TOY, seed=0, config_overrides={**TOY_CONFIG, **extra}, n_envs=2)
    try:
        before = evaluate(agent)
        agent.learn(steps)
        after = evaluate(agent)
    finally:
        agent.close()
    print(f"{agent_class.name}: return {before:.1f} -> {after:.1f}")
    assert agent.num_timesteps == steps
    assert after > before + 10.0, (before, after)


def test_sar_learns_toy_task(tmp_path):
    config = {**TOY_CONFIG, "play_timesteps": 3000, "synergy_dim": 3, "preview_episodes": 10,
              "collection_episodes": 30}
    agent = SARAgent(TOY, seed=0, config_overrides=config, n_envs=2, log_dir=tmp_path)
    try:
        before = evaluate(agent)
        agent.learn(3000)
        assert agent.phase == "train" and agent.synergies.dim == 3
        # the fitted synergies are kept beside the logs, for a generalization task's synergy_path
        kept = Synergies.load(tmp_path / "sar_synergies.npz")
        assert np.array_equal(kept.matrix, agent.synergies.matrix)
        assert agent.model.action_space.shape == (3 + 6,)
        agent.learn(4500)  # a fresh SAC on [synergies, muscles]: it dips first, then learns
        after = evaluate(agent)
        assert agent.num_timesteps == 7500
    finally:
        agent.close()
    print(f"sar: return {before:.1f} -> {after:.1f}")
    assert after > before + 10.0, (before, after)


def test_sar_synergies_round_trip():
    rng = np.random.default_rng(0)
    sources = rng.laplace(size=(3000, 4))
    activations = 0.4 + 0.1 * sources @ rng.normal(size=(4, 12))  # rank-4 data in 12 muscles
    synergies = Synergies.fit(activations, dim=4, seed=0)
    codes = synergies.transform(activations)
    assert codes.min() == pytest.approx(-1) and codes.max() == pytest.approx(1)
    chained = synergies.pca.inverse_transform(synergies.ica.inverse_transform(synergies.scaler.inverse_transform(codes)))
    np.testing.assert_allclose(synergies.inverse(codes), chained, atol=1e-5)
    np.testing.assert_allclose(synergies.inverse(codes), activations, atol=1e-5)

    from stable_baselines3.common.vec_env import DummyVecEnv

    venv = DummyVecEnv([lambda: gym.make("Pendulum-v1")] * 2)
    with pytest.raises(ValueError, match="12 muscles"):
        SynergyVecWrapper(venv, synergies, 0.66)


def test_sar_synergies_do_not_depend_on_the_blas_thread_count():
    """docs/decisions.md, "SAR's fit on one BLAS thread": on this data FastICA's result moved by
    up to 0.28 between one and two BLAS threads before the fit was pinned."""
    from threadpoolctl import threadpool_limits

    activations = np.random.default_rng(0).random((5000, 39)) ** 3
    fitted = []
    for threads in (1, 2):
        with threadpool_limits(limits=threads):
            fitted.append(Synergies.fit(activations, dim=20, seed=0))
    assert np.array_equal(fitted[0].matrix, fitted[1].matrix)
    assert np.array_equal(fitted[0].offset, fitted[1].offset)


# ---------------------------------------------------------------------------------------- checkpoints
def test_checkpoint_round_trip_continues_run(tmp_path):
    config = {**TOY_CONFIG, "groups": toy_task.GROUPS, "weight_start": 0, "weight_rate": 1e-4}
    agent = DynSynAgent(TOY, seed=3, config_overrides=config, n_envs=2)
    try:
        agent.learn(400)
        path = agent.save_checkpoint(tmp_path)
        restored = DynSynAgent.load_checkpoint(tmp_path)
    finally:
        agent.close()
    try:
        assert path.parent == tmp_path and restored.num_timesteps == 400
        assert restored.config_hash == agent.config_hash
        for key, value in agent.model.policy.state_dict().items():
            assert th.equal(value, restored.model.policy.state_dict()[key]), key
        assert restored.model.actor.weight_bound.item() == pytest.approx(0.04)
        np.testing.assert_array_equal(restored.vec_env.obs_rms.mean, agent.vec_env.obs_rms.mean)
        np.testing.assert_array_equal(restored.model.replay_buffer.observations, agent.model.replay_buffer.observations)
        assert restored.model.log_ent_coef.item() == agent.model.log_ent_coef.item()
        obs = np.zeros(10, np.float32)
        np.testing.assert_array_equal(restored.predict(obs), agent.predict(obs))
        restored.learn(100)
        assert restored.num_timesteps == 500
    finally:
        restored.close()


KILL_SCRIPT = """
import sys
from stable_baselines3.common.callbacks import BaseCallback
from agents.sac import SACAgent
from agents import toy_task

class Progress(BaseCallback):
    def _on_step(self):
        print("step", self.model.num_timesteps, flush=True)
        return True

if __name__ == "__main__":  # the sampler's forkserver re-imports this module
    config = dict(net_arch=[32, 32], gradient_steps=1, n_workers=1, buffer_size=5000, learning_starts=50,
                  checkpoint_interval=100, torch_threads=1)
    if sys.argv[2] == "resume":
        agent = SACAgent.load_checkpoint(sys.argv[1] + "/checkpoints")
    else:
        agent = SACAgent(toy_task.ENV_ID, seed=1, config_overrides=config, n_envs=2, log_dir=sys.argv[1])
    agent.learn(int(sys.argv[3]), callback=Progress())
    print("done", agent.num_timesteps, flush=True)
    agent.close()
"""


def test_sigkill_and_resume(tmp_path):
    script = tmp_path / "train.py"
    script.write_text(textwrap.dedent(KILL_SCRIPT))
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    process = subprocess.Popen([sys.executable, str(script), str(tmp_path), "new", "100000"], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True, env=env, cwd=REPO, start_new_session=True)
    last_step = 0
    try:
        deadline = time.time() + 120
        for line in process.stdout:
            if line.startswith("step"):
                last_step = int(line.split()[1])
            if last_step >= 460 or time.time() > deadline:
                break
        os.killpg(process.pid, signal.SIGKILL)  # the trainer and its sampler worker, mid-run
    finally:
        process.kill()
        process.wait()
    assert last_step >= 460, process.stderr.read()[-3000:]
    checkpoints = tmp_path / "checkpoints"
    saved = json.loads((checkpoints / "latest.json").read_text())["num_timesteps"]
    assert last_step - 100 - 2 <= saved <= last_step  # at most one interval (plus one vec step) lost
    assert len(list(checkpoints.glob("step_*"))) <= 2

    result = subprocess.run([sys.executable, str(script), str(tmp_path), "resume", "200"], capture_output=True,
                            text=True, env=env, cwd=REPO, timeout=120)
    assert result.returncode == 0, result.stderr[-2000:]
    steps = [int(line.split()[1]) for line in result.stdout.splitlines() if line.startswith("step")]
    assert steps[0] == saved + 2 and result.stdout.strip().endswith(f"done {saved + 200}")
    latest = json.loads((checkpoints / "latest.json").read_text())["num_timesteps"]
    assert latest > saved  # the resumed run kept checkpointing into the same directory


# ---------------------------------------------------------------------------------------- real env
@pytest.mark.parametrize("name", ["sac", "dynsyn", "sar", "deprl"])
def test_agents_run_on_myolegs_walk(name, shared_assets):
    from agents.registry import make_agent

    env_id = "musclebench/MyoLegsWalk-v0"
    overrides = {"buffer_size": 2000, "gradient_steps": 1, "n_workers": 1}
    if name == "dynsyn":
        overrides["groups"] = [list(range(i, 80, 40)) for i in range(40)]  # explicit test grouping, 40 pairs
    if name == "sar":
        # threshold = the lowest preview return, so that the kept set is almost surely non-empty
        overrides.update(play_timesteps=150, preview_episodes=2, collection_episodes=4, synergy_dim=5,
                         return_percentile=0)
    if name == "deprl":
        overrides["dep_warmup_steps"] = 100  # DEP's prefill, then SAC's updates with DEP's interventions
    agent = make_agent(name, env_id, seed=0, config_overrides=overrides, n_envs=4)
    try:
        agent.learn(300)
        assert agent.num_timesteps >= 300
        env = gym.make(env_id)
        observation, _ = env.reset(seed=0)
        action = agent.predict(observation)
        assert action.shape == (80,) and action.dtype == np.float32 and np.abs(action).max() <= 1.0
        env.step(action)
        if name == "dynsyn":
            np.testing.assert_array_equal(action[:40], action[40:])  # bound is 0 before a_D
    finally:
        agent.close()


def test_make_agent_rejects_unknown_names():
    from agents.registry import AGENTS, make_agent

    assert set(AGENTS) == {"sac", "dynsyn", "sar", "deprl"}
    with pytest.raises(KeyError, match="known agents"):
        make_agent("ppo", TOY)


def test_replay_capacity_is_capped_at_the_run_length():
    agent = SACAgent(TOY, seed=0, config_overrides={**TOY_CONFIG, "total_timesteps": 300}, n_envs=2)
    try:
        assert agent.model.buffer_size == 302  # 300 transitions + one vec step of slack
        assert agent.config.buffer_size == TOY_CONFIG["buffer_size"]  # the config keeps the paper's value
    finally:
        agent.close()
    agent = SACAgent(TOY, seed=0, config_overrides={**TOY_CONFIG, "total_timesteps": 10**7}, n_envs=2)
    try:
        assert agent.model.buffer_size == TOY_CONFIG["buffer_size"]
    finally:
        agent.close()


def test_dynsyn_groups_from_a_generated_file(tmp_path):
    from agents.dynsyn.agent import resolve_groups
    from synergy import load_default

    shipped = load_default("musclebench/MyoLegsWalk-v0")
    path = shipped.save(tmp_path / "myolegs.json")
    assert resolve_groups(str(path), "musclebench/MyoLegsWalkHilly-v0") == shipped.groups
    assert resolve_groups(path, "musclebench/MyoLegsWalk-v0") == shipped.groups
    with pytest.raises(ValueError, match="model 'myolegs'.*but the env uses model 'legs'"):
        resolve_groups(str(path), "musclebench/LegsWalk-v0")
    with pytest.raises(FileNotFoundError, match="does not exist"):
        resolve_groups(str(tmp_path / "missing.json"), "musclebench/MyoLegsWalk-v0")
