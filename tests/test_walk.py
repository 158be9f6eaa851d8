"""The walk task on MyoLegs: reward terms, termination, terrains, heading."""
from __future__ import annotations

import gymnasium
import mujoco
import numpy as np
import pytest

import musclebench  # noqa: F401  (registers the ids)
from musclebench.envs.walk import STANDING_CLEARANCE, WalkEnv
from musclebench.models import ground, terrain


@pytest.fixture(scope="module")
def flat():
    env = WalkEnv("myolegs")
    yield env
    env.close()


def _constructed_state(env: WalkEnv, seed: int = 0):
    """Reset, then put the body into a known posture and velocity."""
    env.reset(seed=seed)
    model, data = env.model, env.data
    data.qpos[model.joint("hip_flexion_l").qposadr[0]] = 0.3
    data.qpos[model.joint("hip_flexion_r").qposadr[0]] = -0.2
    data.qpos[model.joint("hip_adduction_l").qposadr[0]] = 0.1
    data.qpos[model.joint("hip_adduction_r").qposadr[0]] = -0.05
    data.qpos[model.joint("hip_rotation_l").qposadr[0]] = 0.02
    data.qpos[model.joint("hip_rotation_r").qposadr[0]] = 0.0
    data.qvel[:] = 0.0
    data.qvel[:3] = [0.25, -0.9, 0.0]  # root linear velocity, world frame: forward is -y
    data.act[:] = np.linspace(0.0, 1.0, env.n_muscles)
    mujoco.mj_forward(model, data)
    env._after_physics()


def test_reward_terms_match_hand_computed_values(flat):
    env = flat
    _constructed_state(env)
    env.step_count = 25  # phase 0.25
    env._terminated = False
    terms = env.evaluate_reward_terms()

    # COM velocity in the heading frame: forward = -y, lateral (left) = +x.
    data = env.data
    mujoco.mj_subtreeVel(env.model, data)
    com_velocity = data.subtree_linvel[env.model.body("Full Body").id]
    v_forward, v_lateral = -com_velocity[1], com_velocity[0]
    assert env._com_velocity == pytest.approx([v_forward, v_lateral])
    assert terms["velocity"] == pytest.approx(np.exp(-(1.2 - v_forward) ** 2) + np.exp(-(0.0 - v_lateral) ** 2))

    phi = 0.25
    reference = [0.8 * np.cos(2 * np.pi * phi + np.pi), 0.8 * np.cos(2 * np.pi * phi)]
    assert terms["cyclic_hip"] == pytest.approx(np.hypot(reference[0] - 0.3, reference[1] + 0.2))
    assert terms["joint_angle"] == pytest.approx(np.exp(-5 * np.mean([0.1, 0.05, 0.02, 0.0])))
    quat_error = data.xquat[env.model.body("Full Body").id] - env._root_quat0
    assert terms["reference_rotation"] == pytest.approx(np.exp(-np.linalg.norm(5 * quat_error)))
    assert terms["action_regularization"] == pytest.approx(np.linalg.norm(np.linspace(0, 1, 80)) / 80)
    assert terms["done"] == 0.0


def test_default_weights_follow_table_a2(flat):
    assert flat.reward_weights == {
        "velocity": 5.0,
        "cyclic_hip": 10.0,
        "reference_rotation": 10.0,
        "joint_angle": 5.0,
        "action_regularization": 1.0,
        "done": 100.0,
    }
    assert (flat.min_height, flat.max_rotation, flat.hip_period) == (0.8, 0.8, 100)
    assert flat.target_velocity.tolist() == [1.2, 0.0]


def test_reset_pose_stands_on_the_floor_facing_minus_y(flat):
    flat.reset(seed=0)
    model, data = flat.model, flat.data
    # The toes are ahead of the heels along the heading.
    heel, toes = data.xpos[model.body("calcn_l").id], data.xpos[model.body("toes_l").id]
    assert (toes - heel) @ np.array([0.0, -1.0, 0.0]) > 0.05
    # Left foot on the left (+x when facing -y).
    assert data.xpos[model.body("talus_l").id][0] > data.xpos[model.body("talus_r").id][0]
    assert flat._com_height > flat.min_height
    assert not flat._is_terminated()


def test_falling_terminates_with_the_done_penalty(flat):
    flat.reset(seed=0)
    flat.data.qpos[2] = 0.5  # drop the root below the minimum COM height
    mujoco.mj_forward(flat.model, flat.data)
    _, reward, terminated, _, info = flat.step(np.zeros(80, dtype=np.float32))
    assert terminated
    assert info["done"] == 1.0 and info["reward_done"] == -100.0


def test_turning_away_terminates(flat):
    flat.reset(seed=0)
    quat = np.zeros(4)
    mujoco.mju_axisAngle2Quat(quat, [0.0, 0.0, 1.0], np.deg2rad(60))  # sin(60°) = 0.87 > 0.8
    flat.data.qpos[3:7] = quat
    mujoco.mj_forward(flat.model, flat.data)
    assert flat._heading_deviation() == pytest.approx(np.sin(np.deg2rad(60)), abs=1e-6)
    assert flat._is_terminated()
    mujoco.mju_axisAngle2Quat(quat, [0.0, 0.0, 1.0], np.deg2rad(40))
    flat.data.qpos[3:7] = quat
    mujoco.mj_forward(flat.model, flat.data)
    assert not flat._is_terminated()


def test_phase_advances_per_step_and_wraps(flat):
    flat.reset(seed=0)
    slice_ = flat.observation_layout.slices["phase"]
    phases = []
    for _ in range(3):
        obs, *_ = flat.step(np.zeros(80, dtype=np.float32))
        phases.append(obs[slice_][0])
    assert phases == pytest.approx([0.01, 0.02, 0.03])
    flat.step_count = 199
    assert flat._phase() == pytest.approx(0.99)
    flat.step_count = 200
    assert flat._phase() == 0.0


def test_velocity_kernel_option_follows_the_paper_formula():
    env = WalkEnv("myolegs", velocity_kernel="sqrt")
    _constructed_state(env)
    terms = env.evaluate_reward_terms()
    error = env.target_velocity - env._com_velocity
    assert terms["velocity"] == pytest.approx(np.exp(-np.sqrt(np.abs(error))).sum())
    with pytest.raises(ValueError, match="velocity_kernel"):
        WalkEnv("myolegs", velocity_kernel="cubic")


def test_bad_construction_arguments_are_named():
    with pytest.raises(ValueError, match="walking body"):
        WalkEnv("quadruped")
    with pytest.raises(ValueError, match="terrain"):
        WalkEnv("myolegs", terrain="icy")


def _heights(env_id: str, seed: int) -> np.ndarray:
    env = gymnasium.make(env_id)
    env.reset(seed=seed)
    model = env.unwrapped.model
    hfield = model.hfield(terrain.HFIELD_NAME)
    start = model.hfield_adr[hfield.id]
    data = model.hfield_data[start : start + model.hfield_nrow[hfield.id] * model.hfield_ncol[hfield.id]].copy()
    env.close()
    return data


def test_terrains_differ_and_are_reproducible_from_their_seed():
    rough_a, rough_a_again, rough_b = (_heights("musclebench/MyoLegsWalkRough-v0", s) for s in (1, 1, 2))
    hilly_a, hilly_b = (_heights("musclebench/MyoLegsWalkHilly-v0", s) for s in (1, 2))
    np.testing.assert_array_equal(rough_a, rough_a_again)
    assert not np.array_equal(rough_a, rough_b)
    np.testing.assert_array_equal(hilly_a, hilly_b)  # the hilly profile is fixed
    assert not np.allclose(rough_a, hilly_a)
    assert rough_a.min() == pytest.approx(-0.02) and rough_a.max() == pytest.approx(0.06)
    assert hilly_a.min() == pytest.approx(0.0) and hilly_a.max() == pytest.approx(0.63)


def test_hilly_profile_layout():
    grid = terrain.hilly_profile()
    # Plateau behind the start (large y = last rows), a trough ahead along -y.
    assert np.allclose(grid[-29:], 0.63)
    cell = 14.0 / 99
    start_row = int(round(7.0 / cell))
    assert grid[start_row].mean() < 0.1
    assert grid[: start_row].min() < grid[start_row].mean() + 1e-9


def test_terrain_start_lifts_the_body_above_the_ground():
    env = gymnasium.make("musclebench/MyoLegsWalkHilly-v0")
    env.reset(seed=0)
    base = env.unwrapped
    assert not base._is_terminated()
    for _ in range(5):
        _, _, terminated, _, info = env.step(np.zeros(80, dtype=np.float32))
        assert not info["sim_unstable"]
    env.close()


def _feet_clearance(env) -> tuple[float, float]:
    """(lowest distance of a foot to the ground, lowest distance of anything else), in metres."""
    model, data = env.model, env.data
    ground_ids = ground.ground_geoms(model)
    feet = set()
    for b in range(model.nbody):  # the talus bodies and everything below them (calcaneus, toes)
        a = b
        while a > 0 and model.body(a).name not in env.body.feet_bodies:
            a = model.body_parentid[a]
        if a > 0:
            feet.add(b)
    saved = model.geom_margin.copy()
    model.geom_margin[sorted(ground_ids)] = 0.3
    mujoco.mj_forward(model, data)
    lowest = {True: np.inf, False: np.inf}
    for i in range(data.ncon):
        g1, g2 = int(data.contact.geom1[i]), int(data.contact.geom2[i])
        if (g1 in ground_ids) == (g2 in ground_ids):
            continue
        other = g2 if g1 in ground_ids else g1
        is_foot = int(model.geom_bodyid[other]) in feet
        lowest[is_foot] = min(lowest[is_foot], float(data.contact.dist[i]))
    model.geom_margin[:] = saved
    mujoco.mj_forward(model, data)
    return lowest[True], lowest[False]


@pytest.mark.parametrize("terrain_name", terrain.TERRAINS)
def test_feet_stand_on_the_ground_at_reset_on_every_terrain(terrain_name):
    """Issue 14: the body used to be raised by the highest cell within 0.4 m (Hilly: 5 cm of air)."""
    env = WalkEnv("myolegs", terrain_name)
    for seed in range(4):
        env.reset(seed=seed)
        feet, rest = _feet_clearance(env)
        assert feet < rest  # the feet are the lowest part of the body
        if terrain_name == "flat":  # standing pose 2 mm up, then the U(±0.01) rad joint noise
            assert -0.003 < feet < 0.004
        else:  # on the terrain under the feet, 2 mm above it
            assert feet == pytest.approx(STANDING_CLEARANCE, abs=3e-4)
    # ... and they touch down at once, not after a fall.
    for _ in range(3):
        env.step(np.zeros(env.n_muscles, dtype=np.float32))
    assert _feet_clearance(env)[0] <= 0.0
    env.close()


@pytest.mark.parametrize("env_id", ["musclebench/MyoLegsWalk-v0", "musclebench/LegsWalk-v0"])
def test_reset_pose_satisfies_the_knee_couplings(env_id):
    env = gymnasium.make(env_id)
    env.reset(seed=5)
    model, data = env.unwrapped.model, env.unwrapped.data
    mujoco.mj_forward(model, data)
    joint_rows = [
        i for i in range(data.nefc)
        if data.efc_type[i] == mujoco.mjtConstraint.mjCNSTR_EQUALITY
        and model.eq_type[data.efc_id[i]] == mujoco.mjtEq.mjEQ_JOINT
    ]
    assert joint_rows, "the model has joint couplings"
    assert np.abs(data.efc_pos[joint_rows]).max() < 1e-9
    env.close()
