"""A finished run's policy exported into a checkpoint of its own (``Agent.export_policy``, what
``harness.reference.carry`` carries to another machine): it plays the source's actions for every
reference agent, holds no critics, optimizers, episodes, replay or DEP state, and refuses a load
for training in one line."""
from __future__ import annotations

import numpy as np
import pytest
import torch as th

from agents import toy_task
from agents.common.checkpoint.format import MANIFEST, CheckpointError, verify_checkpoint
from agents.common.checkpoint.sb3 import POLICY_EXPORT
from agents.deprl import DepRLAgent
from agents.dynsyn.agent import DynSynAgent
from agents.registry import load_agent
from agents.sac import SACAgent
from agents.sar import SARAgent

BASE = dict(net_arch=[16, 16], gradient_steps=1, n_workers=0, buffer_size=2_000, learning_starts=50,
            learning_rate_schedule="constant", torch_threads=1)
CASES = {
    "sac": (SACAgent, {}),
    "dynsyn": (DynSynAgent, {"groups": toy_task.GROUPS, "weight_start": 100, "weight_rate": 1e-3}),
    # the export is taken in the training phase: the fitted synergies shape every action
    "sar": (SARAgent, {"play_timesteps": 200, "synergy_dim": 3, "preview_episodes": 2, "collection_episodes": 4}),
    "deprl": (DepRLAgent, {"dep_sensors": list(range(4, 10)), "dep_warmup_steps": 60, "intervention_proba": 0.1,
                           "test_episode_every": 0}),
}


@pytest.mark.parametrize("name", list(CASES))
def test_the_export_plays_the_source_policy_and_holds_nothing_to_train_on(tmp_path, name):
    agent_class, extra = CASES[name]
    source, dest = tmp_path / "checkpoint", tmp_path / "carried"
    agent = agent_class(toy_task.ENV_ID, seed=1, config_overrides={**BASE, **extra}, n_envs=2, log_dir=tmp_path / "logs")
    try:
        agent.learn(400)
        agent.save_checkpoint(source)
        shape = agent.vec_env.observation_space.shape
        observations = np.random.default_rng(3).normal(size=(6, *shape)).astype(np.float32)
        actions = [agent.predict(o) for o in observations]
    finally:
        agent.close()
    step_dir = agent_class.export_policy(source, dest)
    [source_step] = sorted(source.glob("step_*"))
    assert step_dir.name == source_step.name
    manifest = verify_checkpoint(step_dir)  # complete on its own: every listed file is there
    assert set(manifest["files"]) == {"state.pt"}
    assert manifest[POLICY_EXPORT]["source_step"] == source_step.name
    replay = sum(p.stat().st_size for p in source_step.glob("replay_*/**/*") if p.is_file())
    assert replay > 0 and manifest["replay_dropped"]["bytes"] == replay  # what was left out, recorded
    assert manifest["seed"] == 1 and manifest["agent"] == name and manifest["num_timesteps"] == 400
    assert str(tmp_path) not in (step_dir / MANIFEST).read_text()  # no path of this machine travels with it
    assert (step_dir / "state.pt").stat().st_size < (source_step / "state.pt").stat().st_size / 2
    state = th.load(step_dir / "state.pt", weights_only=True)
    for model in state["models"].values():
        assert model["policy"] and not any(key.startswith("critic") for key in model["policy"])
        assert "actor_optimizer" not in model and "critic_optimizer" not in model
    assert state["samplers"] == {} and state["rng"] == {}
    if name == "deprl":
        assert state["extra"] == {}
    played = load_agent(dest, policy_only=True)
    try:
        assert played.num_timesteps == 400
        if name == "sar":
            assert played.phase == "train"
        for observation, action in zip(observations, actions):
            np.testing.assert_array_equal(played.predict(observation), action)
    finally:
        played.close()
    with pytest.raises(CheckpointError, match="only the policy of a finished run.*not trained further"):
        load_agent(dest)


def test_an_unusable_source_or_another_agents_checkpoint_is_one_error(tmp_path):
    with pytest.raises(CheckpointError, match="no checkpoint in"):
        SACAgent.export_policy(tmp_path / "nothing", tmp_path / "out")
    agent = SACAgent(toy_task.ENV_ID, seed=0, config_overrides=BASE, n_envs=2)
    try:
        agent.learn(100)
        agent.save_checkpoint(tmp_path / "checkpoint")
    finally:
        agent.close()
    with pytest.raises(CheckpointError, match="'sac' agent, not 'deprl'"):
        DepRLAgent.export_policy(tmp_path / "checkpoint", tmp_path / "out")
    [step_dir] = sorted((tmp_path / "checkpoint").glob("step_*"))
    (step_dir / "state.pt").write_bytes(b"damaged")
    with pytest.raises(CheckpointError, match="state.pt has 7 bytes"):
        SACAgent.export_policy(tmp_path / "checkpoint", tmp_path / "out")
    assert not (tmp_path / "out").exists() or not list((tmp_path / "out").glob("step_*/" + MANIFEST))
