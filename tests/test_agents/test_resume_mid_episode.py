"""A checkpoint holds the training envs' episodes in progress: a resumed run is the uninterrupted one.

``agents.common.sampler_state`` (checkpoint format 4): N/2 steps, a checkpoint, N/2 more steps
give the same replay buffer and weights, bit for bit, as N/2 steps, the checkpoint, a load and N/2
steps, with the envs in a sampler worker or in this process, on a real musculoskeletal walk whose
episodes end in falls. A checkpoint without the episodes (an env that cannot save one, or saved
episodes that do not fit) resumes with fresh episodes and says so.
"""
from __future__ import annotations

import json

import pytest
import torch as th
from training_helpers import assert_same_run, policy_state, replay

from agents.common import sampler_state as sampler_module
from agents.common.checkpoint import sb3 as sb3_checkpoint
from agents.registry import load_agent
from agents.sac import SACAgent

WALK = "musclebench/LegsWalk-v0"
CONFIG = dict(net_arch=[32, 32], gradient_steps=1, buffer_size=5000, learning_starts=64, torch_threads=1,
              learning_rate_schedule="constant", overlap=True)
HALF = 200  # steps each side of the checkpoint: with 2 envs, falls and resets on both sides


def _walker(n_workers: int, seed: int = 6) -> SACAgent:
    return SACAgent(WALK, seed=seed, config_overrides={**CONFIG, "n_workers": n_workers}, n_envs=2)


def _saved_walker(directory, n_workers: int = 0, steps: int = 100):
    """The step directory of a walker trained ``steps`` steps and saved into ``directory``."""
    agent = _walker(n_workers)
    try:
        agent.learn(steps)
        return agent.save_checkpoint(directory)
    finally:
        agent.close()


@pytest.mark.parametrize("n_workers", [1, 0], ids=["sampler-worker", "in-process"])
def test_a_resumed_walk_is_the_uninterrupted_one_bit_for_bit(tmp_path, n_workers, capsys):
    first = _walker(n_workers)
    try:
        first.learn(HALF)
        first.save_checkpoint(tmp_path)
        falls_before = first.model._episode_num
        first.learn(HALF)
        straight = (replay(first), policy_state(first))
        assert first.model._episode_num > falls_before  # episodes ended (and the envs reset) after the checkpoint
    finally:
        first.close()
    manifest = json.loads(next(tmp_path.glob("step_*/manifest.json")).read_text())
    assert manifest["format"] == 4 and manifest["episodes_not_saved"] == {}
    resumed = load_agent(tmp_path)
    try:
        assert resumed.episodes_continued is True
        resumed.learn(HALF)
        assert_same_run([straight, (replay(resumed), policy_state(resumed))])
    finally:
        resumed.close()
    assert "fresh episodes" not in capsys.readouterr().err


def test_a_checkpoint_without_the_episodes_resumes_with_fresh_ones_and_says_so(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(sb3_checkpoint, "sampler_state", lambda model, vecnorm: (None, "the env cannot save one"))
    manifest = json.loads((_saved_walker(tmp_path) / "manifest.json").read_text())
    assert manifest["episodes_not_saved"] == {"main": "the env cannot save one"}
    resumed = load_agent(tmp_path)
    try:
        assert resumed.model._last_obs is None and resumed.episodes_continued is False  # the next learn resets
        resumed.learn(50)
        assert resumed.num_timesteps == 150
    finally:
        resumed.close()
    err = capsys.readouterr().err
    assert "holds no episodes in progress for 'main' (the env cannot save one)" in err and "start fresh episodes" in err


def test_saved_episodes_that_do_not_fit_fall_back_to_fresh_ones_in_one_line(tmp_path, monkeypatch, capsys):
    _saved_walker(tmp_path)

    def refuse(model, vecnorm, state):
        raise sampler_module.SimStateError("the saved env was wrapped in ['A'], this one in ['B']")

    monkeypatch.setattr(sb3_checkpoint, "restore_sampler_state", refuse)
    resumed = load_agent(tmp_path)
    try:
        assert resumed.model._last_obs is None
        resumed.learn(50)
    finally:
        resumed.close()
    lines = [line for line in capsys.readouterr().err.splitlines() if "do not fit" in line]
    assert len(lines) == 1 and "SimStateError: the saved env was wrapped in ['A']" in lines[0]


def test_an_env_without_get_sim_state_is_named():
    import gymnasium as gym

    class Bare(gym.Env):
        observation_space = gym.spaces.Box(-1, 1, (1,))
        action_space = gym.spaces.Box(-1, 1, (1,))

    with pytest.raises(sampler_module.NotRestorable, match="the env .*Bare cannot save an episode in progress"):
        sampler_module.env_state(gym.wrappers.TimeLimit(Bare(), 5))


def test_the_saved_episodes_are_plain_data(tmp_path):
    step = _saved_walker(tmp_path, n_workers=1)
    state = th.load(step / "state.pt", weights_only=True)  # tensors and plain containers only
    envs = state["samplers"]["main"]["envs"]
    assert len(envs) == 2 and envs[0]["env"]["env"] == "WalkEnv"
    layers = {layer["class"]: layer["attributes"] for layer in envs[0]["wrappers"]}
    assert isinstance(layers["TimeLimit"]["_elapsed_steps"], int)  # where the episode's time limit stands
    assert isinstance(layers["Monitor"]["rewards"], list)  # the episode's rewards so far, for its info


@pytest.mark.parametrize("save_at", [200, 700], ids=["in-play-phase", "in-synergy-phase"])
def test_a_resumed_sar_run_is_the_uninterrupted_one_across_its_phases(tmp_path, save_at):
    """SAR saved in its play phase and resumed through the synergy fit, or saved after it (the
    synergy actions wrap the sampler): the same replay and weights as without the stop."""
    from agents import toy_task
    from agents.sar import SARAgent

    config = dict(net_arch=[32, 32], gradient_steps=1, n_workers=1, buffer_size=5000, learning_starts=64,
                  torch_threads=1, play_timesteps=400, synergy_dim=3, preview_episodes=2, collection_episodes=4)
    total = 1000
    first = SARAgent(toy_task.FALL_ENV_ID, seed=2, config_overrides=config, n_envs=2, log_dir=tmp_path / "logs")
    try:
        first.learn(save_at)
        first.save_checkpoint(tmp_path / "checkpoint")
        first.learn(total - save_at)
        assert first.phase == "train"
        straight = (replay(first), policy_state(first))
    finally:
        first.close()
    resumed = load_agent(tmp_path / "checkpoint")
    try:
        resumed.learn(total - save_at)
        assert_same_run([straight, (replay(resumed), policy_state(resumed))])
    finally:
        resumed.close()


def test_a_checkpoint_before_the_first_episode_resumes_as_the_uninterrupted_run(tmp_path, capsys):
    """Saved at step 0 (the harness's first save), nothing is in progress: the resumed run resets
    its envs with the uninterrupted run's seeds, says nothing, and counts as exact."""
    first = _walker(0)
    try:
        first.save_checkpoint(tmp_path)
        first.learn(100)
        straight = (replay(first), policy_state(first))
    finally:
        first.close()
    manifest = json.loads(next(tmp_path.glob("step_*/manifest.json")).read_text())
    assert manifest["episodes_not_saved"] == {"main": sampler_module.NOT_STARTED}
    resumed = load_agent(tmp_path)
    try:
        assert resumed.episodes_continued is True
        resumed.learn(100)
        assert_same_run([straight, (replay(resumed), policy_state(resumed))])
    finally:
        resumed.close()
    assert "fresh episodes" not in capsys.readouterr().err
