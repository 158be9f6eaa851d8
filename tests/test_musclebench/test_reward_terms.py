"""Reward terms as data: weights from the terms, values written by name, every term checked each step."""
from __future__ import annotations

import importlib

import mujoco
import numpy as np
import pytest

from musclebench import registry
from musclebench.envs.base import MuscleEnv
from musclebench.envs.locate import LocateEnv
from musclebench.envs.observation import ObservationBlock
from musclebench.envs.rewards import RewardSum, RewardTerm, action_regularization_term, done_term

_ONE_MUSCLE = """
<mujoco>
  <option timestep="0.002"/>
  <worldbody>
    <body>
      <joint name="hinge" type="hinge" range="-1 1" limited="true"/>
      <geom size="0.05" mass="1"/>
    </body>
  </worldbody>
  <actuator><muscle name="m" joint="hinge" lengthrange="-1 1"/></actuator>
</mujoco>
"""


class _Toy(MuscleEnv):
    """One hinge, one muscle; ``mode`` chooses how the task writes its terms."""

    reward_terms = (
        RewardTerm("speed", +1.0, 2.0, "joint speed"),
        RewardTerm("angle", -1.0, 0.5, "joint angle"),
        action_regularization_term(3.0),
        done_term(7.0),
    )

    def __init__(self, mode: str = "good", **options):
        self.mode = mode
        super().__init__(mujoco.MjModel.from_xml_string(_ONE_MUSCLE), **options)

    def _observation_blocks(self):
        return [self.qpos_block(), ObservationBlock("one", 1, lambda out: out.fill(1.0))]

    def _write_reward_terms(self, write):
        speed, angle = float(self.data.qvel[0]), float(self.data.qpos[0])
        if self.mode == "good":
            write(speed=speed, angle=angle)
        elif self.mode == "missing":
            write(speed=speed)
        elif self.mode == "unknown":
            write(speed=speed, angle=angle, height=1.0)
        elif self.mode == "twice":
            write(speed=speed, angle=angle)
            write(speed=speed, angle=angle)
        # "never": writes nothing

    def _is_terminated(self):
        return bool(self.data.qpos[0] > 0.5)

    def _reset_state(self):
        self.data.qpos[0] = 0.1
        self.data.qvel[0] = 0.3


def test_weights_default_to_the_terms_and_are_keyword_arguments():
    assert _Toy().reward_weights == {"speed": 2.0, "angle": 0.5, "action_regularization": 3.0, "done": 7.0}
    assert _Toy(angle_weight=4).reward_weights["angle"] == 4.0
    assert _Toy.weight_keywords() == {"speed_weight": 2.0, "angle_weight": 0.5, "action_regularization_weight": 3.0, "done_weight": 7.0}
    assert _Toy.parameters() == {"mode": "good", **_Toy.weight_keywords()}


def test_unknown_keyword_names_the_weights_there_are():
    with pytest.raises(TypeError, match=r"\['spead_weight'\].*speed_weight.*render_mode"):
        _Toy(spead_weight=1.0)


def test_terms_are_written_by_name_and_the_common_ones_by_the_base():
    env = _Toy()
    env.reset(seed=0)
    _, reward, terminated, _, info = env.step(np.zeros(1, dtype=np.float32))
    data = env.data
    expected = {
        "speed": float(data.qvel[0]),
        "angle": float(data.qpos[0]),
        "action_regularization": float(np.linalg.norm(data.act)),
        "done": float(terminated),
    }
    assert {name: info[name] for name in expected} == expected
    signed = {"speed": 2.0, "angle": -0.5, "action_regularization": -3.0, "done": -7.0}
    for name, value in expected.items():
        assert info[f"reward_{name}"] == signed[name] * value
    assert reward == pytest.approx(sum(signed[n] * v for n, v in expected.items()), rel=1e-12)
    assert env.evaluate_reward_terms() == {name: info[name] for name in expected}


@pytest.mark.parametrize(
    "mode, error, message",
    [
        ("missing", TypeError, r"missing 1 required keyword-only argument: 'angle'.*\['speed', 'angle'\]"),
        ("unknown", TypeError, r"unexpected keyword argument 'height'"),
        ("twice", RuntimeError, r"called write\(\) 2 times"),
        ("never", RuntimeError, r"called write\(\) 0 times"),
    ],
)
def test_a_term_missing_unknown_or_written_twice_is_an_error_naming_it(mode, error, message):
    env = _Toy(mode)
    env.reset(seed=0)
    with pytest.raises(error, match=message):
        env.step(np.zeros(1, dtype=np.float32))


def test_reward_sum_rejects_weights_that_do_not_match_the_terms():
    terms = (RewardTerm("a", 1.0, 1.0, ""),)
    with pytest.raises(ValueError, match="do not match"):
        RewardSum(terms, {"b": 1.0}, "Owner")
    with pytest.raises(ValueError, match="identifier"):
        RewardTerm("not a name", 1.0, 1.0, "")


def test_every_registered_env_declares_its_weights_once():
    """Weights a user passes are the terms' keywords; only Arm-Locate's product term differs."""
    for entry in registry.entries():
        module, name = entry.entry_point.split(":")
        env_class = getattr(importlib.import_module(module), name)
        keywords = env_class.weight_keywords()
        for term in env_class.reward_terms:
            if env_class is LocateEnv and term.name == "position_orientation":
                assert term.keyword not in keywords
                continue
            assert keywords[term.keyword] == term.default_weight
        assert {k for k in entry.kwargs if k.endswith("_weight")} <= set(keywords), entry.id


def test_locate_product_weight_comes_from_its_two_factors():
    assert LocateEnv.reward_terms[0].default_weight == 50.0 * 5.0
    params = LocateEnv.parameters()
    assert params["position_weight"] == 50.0 and params["orientation_weight"] == 5.0
    assert "position_orientation_weight" not in params
    with pytest.raises(TypeError, match="position_weight \\* orientation_weight"):
        LocateEnv(position_orientation_weight=1.0)
