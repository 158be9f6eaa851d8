"""The training loop's ``overlap`` option (agents/common/agent.py, agents/common/loop.py).

``overlap: false`` must be SB3's loop exactly; ``overlap: true`` may change only which policy
picks the next step's actions (the one before the last step's updates). Every transition, the
auto-resets, terminal observations, truncation bootstrapping, the DynSyn bound schedule, SAR's
action mapping, checkpoints and determinism are checked with the updates overlapping for real
(one sampler worker process).
"""
from __future__ import annotations

import json

import numpy as np
import pytest
import torch as th
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.vec_env import DummyVecEnv

from agents.common.agent import make_env
from agents.dynsyn.agent import DynSynAgent, weight_bound
from agents.sac import SACAgent
from agents.sar import SARAgent, Synergies
from training_helpers import (
    CONFIG, ENV, GRADIENT_STEPS, N_ENVS, STEPS, assert_same_run, assert_same_state, make, policy_state, replay,
)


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
