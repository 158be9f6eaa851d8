"""Task metrics of the walk env's info (distance, fall) and of the harness's episodes."""
from __future__ import annotations

import mujoco
import numpy as np
import pytest

import musclebench  # noqa: F401  (registers the ids)
from musclebench.envs.walk import WalkEnv

from harness.metrics import EpisodeMetrics, mean_over_episodes


@pytest.fixture(scope="module")
def flat():
    env = WalkEnv("myolegs")
    yield env
    env.close()


def test_walk_info_reports_the_forward_com_position_and_a_fall(flat):
    _, info = flat.reset(seed=0)
    root = flat.model.body(flat.body.root_body).id
    assert info["com_forward_position"] == pytest.approx(float(flat._forward @ flat.data.subtree_com[root]))
    assert info["fallen"] is False
    flat.data.qpos[flat.body.root_height_qpos] -= 0.01  # not yet a fall
    mujoco.mj_forward(flat.model, flat.data)
    _, _, terminated, _, info = flat.step(np.zeros(flat.n_muscles, dtype=np.float32))
    assert not terminated and info["fallen"] is False
    flat.data.qpos[2] = 0.5  # the root below the minimum COM height: a fall
    mujoco.mj_forward(flat.model, flat.data)
    _, _, terminated, _, info = flat.step(np.zeros(flat.n_muscles, dtype=np.float32))
    assert terminated and info["fallen"] is True


def test_moving_the_body_forward_moves_the_forward_position(flat):
    _, start = flat.reset(seed=0)
    flat.data.qpos[:3] += 0.3 * flat._forward  # the whole body 0.3 m along the heading
    mujoco.mj_forward(flat.model, flat.data)
    _, _, _, _, info = flat.step(np.zeros(flat.n_muscles, dtype=np.float32))
    assert info["com_forward_position"] - start["com_forward_position"] == pytest.approx(0.3, abs=0.05)


def test_turning_away_is_not_a_fall(flat):
    flat.reset(seed=0)
    quat = np.zeros(4)
    mujoco.mju_axisAngle2Quat(quat, [0.0, 0.0, 1.0], np.deg2rad(60))
    flat.data.qpos[3:7] = quat
    mujoco.mj_forward(flat.model, flat.data)
    _, _, terminated, _, info = flat.step(np.zeros(flat.n_muscles, dtype=np.float32))
    assert terminated and info["fallen"] is False


def test_episode_metrics_from_infos():
    walk = EpisodeMetrics({"com_forward_position": 1.0, "forward_velocity": 9.0})
    walk.step({"forward_velocity": 1.0, "com_forward_position": 1.5, "fallen": False}, False)
    walk.step({"forward_velocity": 2.0, "com_forward_position": 3.0, "fallen": True}, True)
    assert walk.result() == {"forward_velocity": 1.5, "distance": 2.0, "fall_rate": 1.0}
    hand = EpisodeMetrics({"is_success": False, "drop": 0.0})
    hand.step({"is_success": True, "drop": 0.0}, False)
    assert hand.result() == {"success_rate": 1.0, "drop_rate": 0.0}
    dropped = EpisodeMetrics({})
    dropped.step({"is_success": False, "drop": 1.0}, True)
    assert dropped.result() == {"success_rate": 0.0, "drop_rate": 1.0}
    assert mean_over_episodes([hand.result(), dropped.result()]) == {"success_rate": 0.5, "drop_rate": 0.5}
    assert mean_over_episodes([]) == {}


def test_locate_metrics_are_the_last_step_errors_success_and_drop():
    arm = EpisodeMetrics({"position_distance": 0.3, "orientation_distance": 0.2, "is_success": False, "drop": 0.0})
    arm.step({"position_distance": 0.02, "orientation_distance": 0.1, "is_success": True, "drop": 0.0}, False)
    assert arm.result() == {"success_rate": 1.0, "drop_rate": 0.0, "position_error": 0.02, "orientation_error": 0.1}
    arm.step({"position_distance": 0.4, "orientation_distance": 0.5, "is_success": False, "drop": 1.0}, True)
    assert arm.result() == {"success_rate": 0.0, "drop_rate": 1.0, "position_error": 0.4, "orientation_error": 0.5}


def test_locate_info_has_the_keys_of_its_metrics():
    import gymnasium

    env = gymnasium.make("musclebench/ArmLocate-v0")
    try:
        _, info = env.reset(seed=0)
        episode = EpisodeMetrics(info)
        for _ in range(5):
            _, _, terminated, _, info = env.step(np.zeros(env.action_space.shape, dtype=np.float32))
            episode.step(info, terminated)
        result = episode.result()
        assert set(result) == {"success_rate", "drop_rate", "position_error", "orientation_error"}
        assert result["position_error"] == info["position_distance"] > 0.1  # the target is 0.1-0.3 m above
        assert result["orientation_error"] == info["orientation_distance"]
        assert result["success_rate"] == 0.0 and result["drop_rate"] == 0.0
    finally:
        env.close()


def test_reorient_info_has_the_keys_of_its_metrics():
    import gymnasium

    env = gymnasium.make("musclebench/MyoHandReorient100-v0")
    try:
        _, info = env.reset(seed=0)
        episode = EpisodeMetrics(info)
        terminated = truncated = False
        while not (terminated or truncated):
            _, _, terminated, truncated, info = env.step(env.action_space.sample() * 0)
            episode.step(info, terminated)
        result = episode.result()
        assert set(result) == {"success_rate", "drop_rate"}
        assert result["drop_rate"] == float(terminated and info["position_error"] > env.unwrapped.drop_threshold)
        assert result["success_rate"] == float(info["is_success"])
    finally:
        env.close()
