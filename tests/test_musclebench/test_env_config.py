"""The env configuration record (musclebench.envs.base): every constructor option with its value,
the episode length, and the hash every result entry carries beside ``env_model_sha256``."""
from __future__ import annotations

import importlib
import inspect
import json

import gymnasium
import pytest

import musclebench  # noqa: F401  registers the ids
from musclebench import registry
from musclebench.envs.base import (
    EPISODE_LENGTH,
    RENDER_OPTIONS,
    MuscleEnv,
    config_sha256,
    default_task_config,
    task_config,
)
from musclebench.envs.reorient import ReorientEnv

HAND = "musclebench/MyoHandReorient100-v0"  # the quickest model to build


def _env_class(entry):
    module, _, name = entry.entry_point.partition(":")
    return getattr(importlib.import_module(module), name)


def _own_keywords(cls):
    """The keywords of the task's own constructor signature (what a new option adds)."""
    return {name for name, p in inspect.signature(cls.__init__).parameters.items()
            if name != "self" and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)}


@pytest.mark.parametrize("entry", registry.entries(), ids=lambda e: e.name)
def test_the_record_lists_every_constructor_option_of_every_registered_env(entry):
    cls = _env_class(entry)
    config = default_task_config(entry.id)
    expected = (_own_keywords(cls) | set(cls.weight_keywords()) | set(cls.parameters())) - RENDER_OPTIONS
    assert set(config) == expected | {EPISODE_LENGTH}
    assert not RENDER_OPTIONS & set(config)
    for key, value in entry.kwargs.items():  # the registry's own settings, e.g. Legs' weights, Fast's velocity
        assert config[key] == value
    assert config[EPISODE_LENGTH] == entry.max_episode_steps
    assert json.loads(json.dumps(config)) == config  # plain JSON, as an entry holds it


@pytest.mark.parametrize("entry", [e for e in registry.entries() if not e.slow], ids=lambda e: e.name)
def test_a_made_env_records_its_default_configuration(entry):
    env = gymnasium.make(entry.id)
    try:
        assert task_config(env) == default_task_config(entry.id)
    finally:
        env.close()


def test_a_new_keyword_appears_in_the_record_without_being_listed_anywhere():
    """A keyword another engineer adds to a task's signature (e.g. ``start=`` of the walks) is
    recorded with its default and with the value passed."""

    class StartingReorient(ReorientEnv):
        def __init__(self, *, start: str = "stand", **options):
            self.start = start
            super().__init__(**options)

    assert StartingReorient.config_of()["start"] == "stand"
    env = StartingReorient(start="keyframe", bonus_weight=2.0)
    try:
        config = env.env_config()
        assert config["start"] == "keyframe" and config["bonus_weight"] == 2.0
        assert config["drop_threshold"] == 0.075  # the parent's options, their defaults included
    finally:
        env.close()


def test_a_subclass_choosing_its_parents_option_is_recorded_with_its_choice():
    class TightReorient(ReorientEnv):
        def __init__(self, **options):
            super().__init__(drop_threshold=0.05, **options)

    env = TightReorient(bonus_weight=1.0)
    try:
        config = env.env_config()
        assert config["drop_threshold"] == 0.05 and config["bonus_weight"] == 1.0
        assert set(config) == set(ReorientEnv.config_of())
    finally:
        env.close()


def test_a_changed_weight_or_episode_length_changes_the_hash_and_render_options_do_not():
    default = config_sha256(default_task_config(HAND))
    made = []

    def hash_of(**kwargs):
        env = gymnasium.make(HAND, **kwargs)
        made.append(env)
        return config_sha256(task_config(env)), task_config(env)

    try:
        assert hash_of()[0] == default
        changed, config = hash_of(bonus_weight=3.0)
        assert changed != default and config["bonus_weight"] == 3.0
        assert hash_of(bonus_weight=10.0)[0] == default  # the default, passed explicitly
        assert hash_of(bonus_weight=3)[0] == changed  # 3 and 3.0 are one configuration
        assert hash_of(drop_threshold=0.05)[0] != default
        shorter, config = hash_of(max_episode_steps=20)
        assert shorter != default and config[EPISODE_LENGTH] == 20
        assert hash_of(render_mode="rgb_array", width=64, height=48, camera_name=None)[0] == default
    finally:
        for env in made:
            env.close()


def test_the_hash_is_of_the_canonical_json_whatever_the_key_order():
    config = default_task_config(HAND)
    assert config_sha256(dict(reversed(list(config.items())))) == config_sha256(config)
    assert len(config_sha256(config)) == 64
    with pytest.raises(TypeError, match="not a JSON value"):
        config_sha256({"x": object()})


def test_an_option_no_record_can_hold_is_refused_naming_it():
    class Odd(ReorientEnv):
        def __init__(self, *, thing=None, **options):
            super().__init__(**options)

    assert Odd.config_of(thing=(1, 2))["thing"] == [1, 2]
    with pytest.raises(TypeError, match="option thing"):
        Odd.config_of(thing=object())
    with pytest.raises(ValueError, match="option thing is nan"):
        Odd.config_of(thing=float("nan"))


def test_every_task_derives_the_record_from_the_base():
    for entry in registry.entries():
        cls = _env_class(entry)
        assert issubclass(cls, MuscleEnv)
        assert cls.env_config is MuscleEnv.env_config and cls.config_of.__func__ is MuscleEnv.config_of.__func__


def test_a_walks_start_dependent_noise_is_recorded_as_its_value():
    """``reset_noise_scale=None`` means each start's own noise: the record holds the value, not None."""
    from musclebench.envs.walk import WalkEnv

    stride = WalkEnv.config_of(body="myolegs", start="stride")
    stand = WalkEnv.config_of(body="myolegs", start="stand")
    assert stride["reset_noise_scale"] == 0.0 and stand["reset_noise_scale"] == 0.01
    assert WalkEnv.config_of(body="myolegs", start="stand", reset_noise_scale=0.05)["reset_noise_scale"] == 0.05
