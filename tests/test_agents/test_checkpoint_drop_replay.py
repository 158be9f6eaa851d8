"""A finished run's replay buffers dropped (``agents.common.checkpoint.store.drop_replay``, what
``harness.reference.publish --drop-replay`` calls): the policy still plays as before, a training
load is refused in one line, the call is safe to repeat and to interrupt, and a checkpoint whose
``state.pt`` does not verify is left as it is."""
from __future__ import annotations

import json

import numpy as np
import pytest

from agents import toy_task
from agents.common.checkpoint import store
from agents.common.checkpoint.format import MANIFEST, CheckpointError, verify_checkpoint
from agents.registry import load_agent
from agents.sac import SACAgent

CONFIG = dict(net_arch=[16, 16], gradient_steps=1, n_workers=0, buffer_size=2_000, learning_starts=50,
              learning_rate_schedule="constant", torch_threads=1, checkpoint_keep=2)


@pytest.fixture
def finished(tmp_path):
    """A checkpoint root of a toy-task SAC run after 200 steps, and the policy's actions there."""
    root = tmp_path / "checkpoint"
    agent = SACAgent(toy_task.ENV_ID, seed=0, config_overrides=CONFIG, n_envs=2)
    try:
        agent.learn(200)
        agent.save_checkpoint(root)
        observations = np.random.default_rng(0).normal(size=(6, *agent.vec_env.observation_space.shape)).astype(np.float32)
        actions = [agent.predict(o) for o in observations]
    finally:
        agent.close()
    return root, observations, actions


def replay_bytes(step_dir):
    return sum(p.stat().st_size for p in step_dir.glob("replay_*/**/*") if p.is_file())


def test_the_policy_plays_as_before_and_training_it_further_is_refused(finished):
    root, observations, actions = finished
    [step_dir] = list(root.glob("step_*"))
    held = replay_bytes(step_dir)
    assert held > 0
    assert SACAgent.drop_replay(root) == held
    assert not list(step_dir.glob("replay_*"))
    manifest = verify_checkpoint(step_dir)  # the whole checkpoint verifies: nothing listed is missing
    assert not any(name.startswith("replay_") for name in manifest["files"])
    assert manifest["replay_dropped"]["bytes"] == held and manifest["replay_dropped"]["files"] > 0
    played = load_agent(root, policy_only=True)
    try:
        for observation, action in zip(observations, actions):
            np.testing.assert_array_equal(played.predict(observation), action)
    finally:
        played.close()
    with pytest.raises(CheckpointError, match="replay buffer was dropped.*not trained further"):
        load_agent(root)
    # again: nothing left to free, the manifest stays as it is
    before = (step_dir / MANIFEST).read_bytes()
    assert SACAgent.drop_replay(root) == 0
    assert (step_dir / MANIFEST).read_bytes() == before


def test_a_drop_interrupted_after_the_manifest_finishes_on_the_next_call(finished):
    root, _, _ = finished
    [step_dir] = list(root.glob("step_*"))
    manifest = json.loads((step_dir / MANIFEST).read_text())
    held = replay_bytes(step_dir)
    replay = {n: e for n, e in manifest["files"].items() if n.startswith("replay_")}
    # the state a crash between the manifest's rewrite and the deletion leaves
    (step_dir / MANIFEST).write_text(json.dumps({
        **manifest, "files": {n: e for n, e in manifest["files"].items() if n not in replay},
        "replay_dropped": {"files": len(replay), "bytes": held}}))
    with pytest.raises(CheckpointError, match="does not list"):
        verify_checkpoint(step_dir)
    assert store.drop_replay(step_dir) == held
    assert verify_checkpoint(step_dir)["replay_dropped"] == {"files": len(replay), "bytes": held}


def test_a_checkpoint_whose_state_does_not_verify_keeps_its_replay(finished):
    root, _, _ = finished
    [step_dir] = list(root.glob("step_*"))
    state = step_dir / "state.pt"
    data = bytearray(state.read_bytes())
    data[len(data) // 2] ^= 0xFF
    state.write_bytes(bytes(data))
    held = replay_bytes(step_dir)
    manifest = (step_dir / MANIFEST).read_bytes()
    with pytest.raises(CheckpointError, match="state.pt is corrupt"):
        store.drop_replay(step_dir)
    assert replay_bytes(step_dir) == held and (step_dir / MANIFEST).read_bytes() == manifest
