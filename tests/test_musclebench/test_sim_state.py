"""An episode in progress saved as plain data and continued in another env (``MuscleEnv.get_sim_state``).

What a checkpoint needs to resume training mid-episode as the uninterrupted run
(``agents.common.sampler_state``): for every registered env, the steps after ``set_sim_state``
are the saved env's, bit for bit, through terminations and resets (which draw from the restored
random generator), and the state survives the checkpoint's plain-data round trip.
"""
from __future__ import annotations

import io

import gymnasium
import numpy as np
import pytest
import torch as th

from agents.common.checkpoint.format import decode, encode
from musclebench import registry
from musclebench.envs.state import SimStateError, plain_attributes, restore_attributes

ENTRIES = [
    pytest.param(entry, id=entry.name, marks=[pytest.mark.slow] if entry.slow else [])
    for entry in registry.entries()
]
STEPS = 30
RESET_AT = 12  # a reset without a seed in the middle: the restored generator draws the next start


def _play(env, actions) -> list[tuple]:
    """Every step's observation, reward, termination and numeric info; a reset where an episode
    ends and at RESET_AT."""
    record = []
    for k, action in enumerate(actions):
        observation, reward, terminated, truncated, info = env.step(action)
        numbers = {key: value for key, value in info.items() if isinstance(value, (bool, int, float, str))}
        record.append((observation.tobytes(), reward, terminated, truncated, numbers))
        if terminated or truncated or k == RESET_AT:
            observation, _ = env.reset()
            record.append(("reset", observation.tobytes()))
    return record


def _through_a_checkpoint(state):
    """The state as a checkpoint stores and reads it: encoded, ``torch.save``, ``weights_only`` load, decoded."""
    buffer = io.BytesIO()
    th.save(encode(state), buffer)
    buffer.seek(0)
    return decode(th.load(buffer, weights_only=True))


@pytest.mark.parametrize("entry", ENTRIES)
def test_a_saved_episode_continues_bit_for_bit_in_another_env(entry):
    first, second = gymnasium.make(entry.id).unwrapped, gymnasium.make(entry.id).unwrapped
    try:
        actions = np.random.default_rng(0).uniform(-1, 1, (10 + STEPS, *first.action_space.shape))
        actions = actions.astype(first.action_space.dtype)
        first.reset(seed=3)
        for action in actions[:10]:  # mid-episode: off the start, the muscles active
            if first.step(action)[2]:
                first.reset()
        state = first.get_sim_state()
        second.reset(seed=97)  # another episode (another object, terrain, target) to be overwritten
        second.step(actions[0])
        second.set_sim_state(_through_a_checkpoint(state))
        expected, got = _play(first, actions[10:]), _play(second, actions[10:])
        assert len(got) == len(expected)
        for k, (a, b) in enumerate(zip(expected, got, strict=True)):
            assert a == b, f"{entry.id}: record {k} differs after set_sim_state"
    finally:
        first.close()
        second.close()


@pytest.mark.parametrize("env_id, heights", [("musclebench/LegsWalk-v0", False),
                                               ("musclebench/MyoLegsWalkHilly-v0", False),
                                               ("musclebench/MyoLegsWalkRough-v0", True)])
def test_a_saved_episode_holds_no_configuration_and_no_scratch(env_id, heights):
    """A checkpoint holds 80 of these: a flat or hilly walk's terrain (78 KiB, fixed by its
    configuration) and a step's scratch copy of the physics are not the episode; a rough
    walk's terrain, drawn at each reset, is."""
    env = gymnasium.make(env_id).unwrapped
    try:
        env.reset(seed=0)
        env.step(env.action_space.sample())
        saved = env.get_sim_state()["attributes"]
    finally:
        env.close()
    assert ("_heights" in saved) is heights
    assert "_saved_state" not in saved and "_excitation" not in saved
    assert "step_count" in saved


def test_a_state_of_another_env_or_model_is_refused_in_one_line():
    walk = gymnasium.make("musclebench/LegsWalk-v0").unwrapped
    arm = gymnasium.make("musclebench/ArmLocate-v0").unwrapped
    try:
        walk.reset(seed=0)
        arm.reset(seed=0)
        with pytest.raises(SimStateError, match="of a 'LocateEnv' env, this is a 'WalkEnv'"):
            walk.set_sim_state(arm.get_sim_state())
        state = walk.get_sim_state()
        state["physics"] = state["physics"][:-1]
        with pytest.raises(SimStateError, match="physics state has .* numbers, this model's"):
            walk.set_sim_state(state)
    finally:
        walk.close()
        arm.close()


def test_plain_attributes_copy_data_and_restore_in_place():
    class Holder:
        pass

    holder = Holder()
    buffer = np.zeros(4)
    holder.view, holder.count, holder.name, holder.values = buffer[1:3], 2, "a", [1.0, 2.0]
    holder.model = object()  # not data: left to its owner
    holder.objects = np.array([object()], dtype=object)
    saved = plain_attributes(holder)
    assert set(saved) == {"view", "count", "name", "values"}
    buffer[:] = 9.0
    holder.count, holder.values = 5, []
    restore_attributes(holder, saved, "holder")
    assert holder.count == 2 and holder.values == [1.0, 2.0]
    assert np.array_equal(buffer, [9.0, 0.0, 0.0, 9.0])  # written through the view, in place
    with pytest.raises(SimStateError, match="holder: the saved attributes are not a mapping"):
        restore_attributes(holder, ["view"], "holder")
