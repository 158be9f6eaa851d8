"""The walk task on MyoLegs and Legs: reward terms, termination, terrains, heading, starts."""
from __future__ import annotations

import gymnasium
import mujoco
import numpy as np
import pytest

import benchmark_scripts  # tests/benchmark_scripts.py
import musclebench  # noqa: F401  (registers the ids)
from musclebench.envs import walk_keyframes
from musclebench.envs.walk import STARTS, WalkEnv
from musclebench.envs.walk_bodies import STANDING_CLEARANCE
from musclebench.models import ground, terrain


@pytest.fixture(scope="module")
def flat():
    env = WalkEnv("myolegs")
    yield env
    env.close()


@pytest.fixture(scope="module")
def standing():
    """The standing start (``start="stand"``), for the tests of standing behaviour."""
    env = WalkEnv("myolegs", start="stand")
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


def test_reset_pose_stands_on_the_floor_facing_minus_y(standing):
    flat = standing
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


def test_turning_away_terminates(standing):
    flat = standing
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
    """The standing start: the body used to be raised by the highest cell within 0.4 m (Hilly: 5 cm of air)."""
    env = WalkEnv("myolegs", terrain_name, start="stand")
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


def _assert_couplings_at_reset(env_id: str, start: str) -> None:
    """Positions and velocities: the driven knee joints follow their driver at reset."""
    env = gymnasium.make(env_id, start=start)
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
    assert np.abs(data.efc_vel[joint_rows]).max() < 1e-9
    env.close()


@pytest.mark.parametrize("env_id", ["musclebench/MyoLegsWalk-v0", "musclebench/LegsWalk-v0"])
def test_reset_pose_satisfies_the_knee_couplings(env_id):
    _assert_couplings_at_reset(env_id, "stride")  # the default start


@pytest.mark.parametrize("start", [s for s in STARTS if s != "stride"])
@pytest.mark.parametrize("env_id", ["musclebench/MyoLegsWalk-v0", "musclebench/LegsWalk-v0"])
def test_every_start_satisfies_the_knee_couplings(env_id, start):
    _assert_couplings_at_reset(env_id, start)


# ---------------------------------------------------------------------------- starts
MYOLEGS_WALKS = ["musclebench/MyoLegsWalk-v0", "musclebench/MyoLegsWalkHilly-v0", "musclebench/MyoLegsWalkRough-v0"]
LEGS_WALKS = ["musclebench/LegsWalk-v0", "musclebench/LegsWalkFast-v0", "musclebench/LegsWalkDiagnal-v0"]


def _driven_joints(model) -> set[int]:
    return {int(model.eq_obj1id[e]) for e in range(model.neq) if model.eq_type[e] == mujoco.mjtEq.mjEQ_JOINT}


def _com_speed(env) -> float:
    mujoco.mj_subtreeVel(env.model, env.data)
    return float(np.linalg.norm(env.data.subtree_linvel[env._root_id]))


def _qvel_of(env, joint: str) -> float:
    return float(env.data.qvel[env.model.jnt_dofadr[env.model.joint(joint).id]])


def _qpos_of(env, joint: str) -> float:
    return float(env.data.qpos[env.model.jnt_qposadr[env.model.joint(joint).id]])


@pytest.mark.parametrize("env_id", MYOLEGS_WALKS)
def test_myolegs_walks_start_from_myosuite_walk_keyframe(env_id):
    """MyoSuite's reset_type="init": keyframe 2, the right leg in mid-swing at 1.5 m/s."""
    env = gymnasium.make(env_id)
    base = env.unwrapped
    assert base.start == "stride"
    key_qpos = np.array(walk_keyframes.KEY_QPOS[2])
    key_qvel = np.array(walk_keyframes.KEY_QVEL[2])
    for seed in (0, 1):
        env.reset(seed=seed)
        model, data = base.model, base.data
        # The joints the keyframe sets (the driven knee joints follow their equality instead).
        hinges = [j for j in range(model.njnt) if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE]
        free = [j for j in hinges if j not in _driven_joints(model)]
        addresses = [model.jnt_qposadr[j] for j in free]
        near = np.abs(data.qpos[addresses] - key_qpos[addresses]) < 0.05
        assert near.mean() >= 0.9 and len(free) >= 14
        np.testing.assert_allclose(data.qpos[addresses], key_qpos[addresses], atol=1e-12)  # no noise
        dofs = [model.jnt_dofadr[j] for j in free]
        np.testing.assert_allclose(data.qvel[dofs], key_qvel[dofs], atol=1e-12)
        assert _com_speed(base) >= 1.0
        assert _qvel_of(base, "hip_flexion_r") == pytest.approx(4.9066)
        assert data.qvel[1] == pytest.approx(-1.5)  # forward is world -y
        # The root: MyoSuite's quaternion composed with +90 degrees about z (nearly the identity).
        expected = np.zeros(4)
        mujoco.mju_mulQuat(expected, key_qpos[3:7] / np.linalg.norm(key_qpos[3:7]), walk_keyframes.root_yaw_quaternion())
        np.testing.assert_allclose(data.qpos[3:7], expected, atol=1e-12)
        assert base._phase() == 0.0
        if base.terrain == "flat":
            assert data.qpos[2] == 1.0  # the keyframe's root height, as upstream
        else:
            feet, rest = _feet_clearance(base)
            assert min(feet, rest) == pytest.approx(STANDING_CLEARANCE, abs=3e-4)
        assert not base._is_terminated()
    env.close()


@pytest.mark.parametrize("env_id", LEGS_WALKS)
def test_legs_walks_start_in_a_stride_of_the_gait_cycle(env_id):
    from musclebench.envs.gait import GaitReference

    env = gymnasium.make(env_id)
    base = env.unwrapped
    reference = GaitReference.from_file()
    frame = base.stride_frame
    env.reset(seed=0)
    model, data = base.model, base.data
    assert _com_speed(base) >= 0.5
    assert _qpos_of(base, "hip_flexion_r") - _qpos_of(base, "hip_flexion_l") >= 0.15
    # The pose and velocities of the gait frame (the first 36 of the full body's coordinates).
    hinges = [j for j in range(model.njnt) if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE and j not in _driven_joints(model)]
    addresses = [model.jnt_qposadr[j] for j in hinges]
    np.testing.assert_allclose(data.qpos[addresses], reference.qpos[frame, addresses], atol=1e-12)
    np.testing.assert_allclose(data.qvel[addresses], reference.qvel[frame, addresses], atol=1e-12)
    # The default frame is the one whose hips are furthest apart, right forward: the hip
    # reference's pose at phase 0, where the phase counter starts.
    right, left = (model.jnt_qposadr[model.joint(j).id] for j in ("hip_flexion_r", "hip_flexion_l"))
    assert frame == int(np.argmax(reference.qpos[:, right] - reference.qpos[:, left]))
    assert base._phase() == 0.0
    # At the origin, lowest point 2 mm above the floor.
    assert data.qpos[0] == 0.0 and data.qpos[2] == 0.0
    feet, rest = _feet_clearance(base)
    assert min(feet, rest) == pytest.approx(STANDING_CLEARANCE, abs=1e-4)
    assert not base._is_terminated()
    # Deterministic, as MyoSuite's keyframe start.
    first = data.qpos.copy()
    env.reset(seed=1)
    np.testing.assert_array_equal(data.qpos, first)
    env.close()


@pytest.mark.parametrize("env_id", MYOLEGS_WALKS + LEGS_WALKS)
def test_the_standing_start_is_one_option_away(env_id):
    env = gymnasium.make(env_id, start="stand")
    base = env.unwrapped
    env.reset(seed=3)
    assert not base.data.qvel.any()  # standing still
    joints = base._non_root_qpos(base.model)
    # The standing pose with U(+-0.01) rad on the joint angles, as the first version.
    assert np.abs(base.data.qpos[joints] - base._standing_qpos[joints]).max() <= 0.01
    assert np.abs(base.data.qpos[joints] - base._standing_qpos[joints]).max() > 0.0
    assert not base._is_terminated()
    env.close()


def test_bad_start_options_are_named():
    with pytest.raises(ValueError, match=r"WalkEnv\(body='myolegs'\): start='running' is not one of"):
        WalkEnv("myolegs", start="running")
    with pytest.raises(ValueError, match="reset_noise_scale"):
        WalkEnv("legs", reset_noise_scale=-0.1)
    with pytest.raises(ValueError, match="stride_frame"):
        WalkEnv("myolegs", stride_frame=3)
    with pytest.raises(ValueError, match="stride_frame must be a frame"):
        WalkEnv("legs", stride_frame=500)


def test_myolegs_random_start_is_myosuites():
    """Key 2 or its mirror key 3, N(0, 0.02) on all but the root height and rotation."""
    env = WalkEnv("myolegs", start="random")
    model, data = env.model, env.data
    free = [model.jnt_qposadr[j] for j in range(model.njnt)
            if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE and j not in _driven_joints(model)]
    keys, deviations = set(), []
    for seed in range(12):
        env.reset(seed=seed)
        right_hip_velocity = _qvel_of(env, "hip_flexion_r")
        key = 2 if right_hip_velocity == pytest.approx(4.9066) else 3
        assert key == 2 or right_hip_velocity == pytest.approx(-0.576)
        keys.add(key)
        key_qpos = np.array(walk_keyframes.KEY_QPOS[key])
        assert data.qpos[2] == 1.0
        assert data.qpos[3:7] == pytest.approx(env._keyframes[key][0][3:7], abs=1e-15)
        deviations.append(data.qpos[free] - key_qpos[free])
    assert keys == {2, 3}
    deviations = np.concatenate(deviations)
    assert 0.015 < deviations.std() < 0.025 and abs(deviations.mean()) < 0.006
    env.close()


def test_legs_random_start_draws_a_frame_and_starts_the_phase_with_it():
    from musclebench.envs.gait import GaitReference

    reference = GaitReference.from_file()
    env = WalkEnv("legs", start="random", action_regularization_weight=0.0)
    model, data = env.model, env.data
    right = model.jnt_qposadr[model.joint("hip_flexion_r").id]
    phases = set()
    for seed in range(6):
        env.reset(seed=seed)
        frame = int(np.argmin(np.abs(reference.qpos[:, right] - data.qpos[right]) + np.abs(reference.qvel[:, right] - data.qvel[right])))
        assert data.qpos[right] == reference.qpos[frame, right]
        expected = ((frame - env.stride_frame) % reference.n_frames) / reference.n_frames
        assert env._phase() == pytest.approx(expected)
        phases.add(round(env._phase(), 6))
        env.step(np.zeros(100, dtype=np.float32))
        assert env._phase() == pytest.approx((expected + 0.01) % 1.0)
    assert len(phases) >= 4
    env.close()


def test_standing_pays_more_than_a_replayed_human_gait():
    """benchmarks/standing_optimum.py: the walk reward's standing optimum (docs/decisions.md)."""
    script = benchmark_scripts.load("standing_optimum")
    from musclebench.envs.gait import GaitReference

    env = gymnasium.make("musclebench/LegsWalk-v0").unwrapped
    reference = GaitReference.from_file()
    standing = script.standing_held(env, 100)
    replays = [script.gait_replay(env, reference, frame, 100) for frame in range(0, reference.n_frames, 29)]
    stride = script.start_reward("musclebench/LegsWalk-v0", "stride")
    env.close()
    assert standing > max(replays) > 0.0
    assert stride > script.start_reward("musclebench/LegsWalk-v0", "stand")  # the stride's hips meet phase 0
