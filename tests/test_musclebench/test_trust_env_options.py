"""Env options refused at construction, naming the keyword and the env (docs/trust.md, "Env
options"): reward weights are finite numbers within a stated bound, render options a frame size
and a camera of the model, and ``reset(options=...)`` takes only what the env documents.

Before, ``position_weight=nan`` was accepted and every episode then ended at its first step as a
"simulation instability"; ``'abc'`` failed in ``float()`` naming neither; an unknown camera was
drawn from the free camera without a word; ``reset`` ignored any options of any type.
"""
from __future__ import annotations

import math

import gymnasium
import numpy as np
import pytest

import musclebench  # noqa: F401  registers the ids
from musclebench.envs.options import MAX_FRAME_SIZE
from musclebench.envs.rewards import MAX_WEIGHT, RewardTerm, weights_from_keywords

HAND = "musclebench/MyoHandReorient100-v0"  # the cheapest env to build; it has a position_weight
TERMS = (RewardTerm("position", -1.0, 1.0, "distance"), RewardTerm("bonus", 1.0, 10.0, "reached"))


@pytest.mark.parametrize("value, error, says", [
    (math.nan, ValueError, "finite"), (math.inf, ValueError, "finite"), (-math.inf, ValueError, "finite"),
    (1e300, ValueError, f"at most {MAX_WEIGHT:g}"), ("abc", TypeError, "must be a number, got 'abc'"),
    ("1.0", TypeError, "must be a number"), (True, TypeError, "(bool)"), (None, TypeError, "(NoneType)"),
    ([1.0], TypeError, "(list)"),
])
def test_a_reward_weight_that_is_not_a_finite_number_is_refused_naming_keyword_and_env(value, error, says):
    with pytest.raises(error) as info:
        weights_from_keywords(TERMS, {"position_weight": value}, "ReorientEnv")
    message = str(info.value)
    assert message.startswith("ReorientEnv(): position_weight ") and says in message and "\n" not in message


def test_finite_weights_within_the_bound_are_kept_as_floats():
    weights = weights_from_keywords(TERMS, {"position_weight": np.float32(2.5), "bonus_weight": -MAX_WEIGHT},
                                    "ReorientEnv")
    assert weights == {"position": 2.5, "bonus": -MAX_WEIGHT} and all(type(w) is float for w in weights.values())
    assert weights_from_keywords(TERMS, {"bonus_weight": 0}, "ReorientEnv") == {"position": 1.0, "bonus": 0.0}


@pytest.mark.parametrize("env_id", [HAND, "musclebench/ArmLocate-v0"])
def test_position_weight_nan_is_refused_by_gymnasium_make_naming_position_weight(env_id):
    with pytest.raises(ValueError, match=r"Env\(\): position_weight must be a finite number"):
        gymnasium.make(env_id, position_weight=float("nan"))


@pytest.mark.parametrize("options, error, says", [
    (dict(width=-5), ValueError, f"width must be between 1 and {MAX_FRAME_SIZE} pixels, got -5"),
    (dict(height=0), ValueError, "height must be between 1"),
    (dict(width=MAX_FRAME_SIZE + 1), ValueError, "width must be between 1"),
    (dict(width="x"), TypeError, "width must be a whole number of pixels, got 'x'"),
    (dict(height=48.0), TypeError, "height must be a whole number"),
    (dict(camera_name="nope"), ValueError, "camera_name 'nope' names no camera of the model (its cameras are ["),
    (dict(camera_name=3), TypeError, "camera_name must be the name of a camera"),
])
def test_render_options_are_checked_at_construction(options, error, says):
    with pytest.raises(error) as info:
        gymnasium.make(HAND, render_mode="rgb_array", **options)
    assert "ReorientEnv(): " in str(info.value) and says in str(info.value)


def test_valid_render_options_are_accepted():
    env = gymnasium.make(HAND, render_mode="rgb_array", width=np.int64(64), height=48, camera_name="side_view")
    env.close()


@pytest.mark.parametrize("options, error, says", [
    ({"noise": 0.5}, ValueError, "unknown option(s) ['noise']; it takes no reset options"),
    (5, TypeError, "options must be a dict or None, got 5"),
    ("seed=3", TypeError, "options must be a dict or None"),
])
def test_reset_takes_only_the_options_the_env_documents(options, error, says):
    env = gymnasium.make(HAND)
    try:
        with pytest.raises(error) as info:
            env.reset(seed=0, options=options)
        assert HAND in str(info.value) and says in str(info.value)
        env.reset(seed=0, options={})  # nothing asked: what vector envs pass
        env.reset(seed=0, options=None)
    finally:
        env.close()
