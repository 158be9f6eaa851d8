"""MS-Human-700 tasks: Legs-Walk (and Fast, Diagnal), Arm-Locate, FullBody-Gait, the gait reference."""
from __future__ import annotations

import math
from pathlib import Path

import gymnasium
import mujoco
import numpy as np
import pytest

import musclebench  # noqa: F401  (registers the ids)
from musclebench.envs.gait import GaitEnv, GaitReference
from musclebench.envs.locate import LocateEnv, tilt_angles, tilt_quaternion, yaw_angle
from musclebench.envs.walk import WalkEnv

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def legs():
    env = gymnasium.make("musclebench/LegsWalk-v0")
    yield env.unwrapped
    env.close()


@pytest.fixture(scope="module")
def arm():
    env = gymnasium.make("musclebench/ArmLocate-v0")
    yield env.unwrapped
    env.close()


def _refresh(env) -> None:
    """Recompute everything derived from a hand-set state, as a step would."""
    mujoco.mj_forward(env.model, env.data)
    env._after_physics()


def _terms(env) -> dict[str, float]:
    return env.evaluate_reward_terms()


# ------------------------------------------------------------------ Legs-Walk
def test_legs_observation_layout_is_table_a1(legs):
    obs, _ = legs.reset(seed=0)
    assert obs.shape == (488,)
    sizes = {name: sl.stop - sl.start for name, sl in legs.observation_layout.slices.items()}
    assert sizes["qpos"] == 36 and sizes["qvel"] == 36  # all coordinates, root included
    assert sum(sizes[n] for n in ("com_velocity", "torso_orientation", "feet_heights", "com_height",
                                  "feet_relative_positions", "phase")) == 16
    assert legs.n_muscles == 100 and legs.frame_skip == 5
    # The observed qpos is the full state, root translation first.
    np.testing.assert_array_equal(obs[:36], legs.data.qpos.astype(np.float32))


def test_legs_forward_is_plus_x_and_lateral_is_plus_y(legs):
    legs.reset(seed=0)
    data, model = legs.data, legs.model
    # The body faces +x: its toes are ahead of its heels.
    assert data.xpos[model.body("toes_r").id, 0] > data.xpos[model.body("calcn_r").id, 0] + 0.1
    tx = model.jnt_dofadr[model.joint("pelvis_tx").id]
    tz = model.jnt_dofadr[model.joint("pelvis_tz").id]
    data.qvel[:] = 0.0
    data.qvel[tx] = 1.0
    _refresh(legs)
    np.testing.assert_allclose(legs._com_velocity, [1.0, 0.0], atol=1e-9)
    data.qvel[:] = 0.0
    data.qvel[tz] = 1.0  # pelvis_tz slides along world -y, the body's right
    _refresh(legs)
    np.testing.assert_allclose(legs._com_velocity, [0.0, -1.0], atol=1e-9)


def test_legs_reward_terms_match_hand_computation(legs):
    legs.reset(seed=0)
    data, model = legs.data, legs.model
    data.qvel[:] = 0.0
    data.qvel[model.jnt_dofadr[model.joint("pelvis_tx").id]] = 0.7
    hip_l = model.jnt_qposadr[model.joint("hip_flexion_l").id]
    hip_r = model.jnt_qposadr[model.joint("hip_flexion_r").id]
    data.qpos[hip_l], data.qpos[hip_r] = 0.3, -0.2
    regularized = [model.jnt_qposadr[model.joint(j).id] for j in
                   ("hip_adduction_l", "hip_adduction_r", "hip_rotation_l", "hip_rotation_r")]
    data.qpos[regularized] = [0.1, -0.2, 0.05, 0.0]
    legs.step_count = 25  # phase 0.25
    _refresh(legs)
    legs._terminated = False
    terms = _terms(legs)
    assert terms["velocity"] == pytest.approx(math.exp(-(1.2 - 0.7) ** 2) + 1.0, rel=1e-9)
    hip_reference = 0.8 * np.array([math.cos(0.5 * math.pi + math.pi), math.cos(0.5 * math.pi)])
    assert terms["cyclic_hip"] == pytest.approx(np.linalg.norm(hip_reference - [0.3, -0.2]), rel=1e-9)
    assert terms["joint_angle"] == pytest.approx(math.exp(-5.0 * 0.35 / 4), rel=1e-9)
    assert terms["done"] == 0.0
    # Legs-Walk has no action regularization (paper, Appendix B).
    assert legs.reward_weights["action_regularization"] == 0.0


def test_legs_variants_differ_only_by_targets():
    fast = gymnasium.make("musclebench/LegsWalkFast-v0").unwrapped
    diagonal = gymnasium.make("musclebench/LegsWalkDiagonal-v0").unwrapped  # alias of Diagnal
    assert isinstance(fast, WalkEnv) and isinstance(diagonal, WalkEnv)
    np.testing.assert_array_equal(fast.target_velocity, [3.0, 0.0])
    np.testing.assert_array_equal(diagonal.target_velocity, [1.2, 1.2])
    diagonal.reset(seed=0)
    data = diagonal.data
    data.qvel[:] = 0.0
    data.qvel[diagonal.model.jnt_dofadr[diagonal.model.joint("pelvis_tz").id]] = -1.2  # +y
    data.qvel[diagonal.model.jnt_dofadr[diagonal.model.joint("pelvis_tx").id]] = 1.2
    _refresh(diagonal)
    diagonal._terminated = False
    assert _terms(diagonal)["velocity"] == pytest.approx(2.0, abs=1e-9)
    fast.close()
    diagonal.close()


def test_legs_initial_push_moves_the_root_forward():
    env = WalkEnv(body="legs", start="stand", initial_forward_velocity=1.5, action_regularization_weight=0.0)
    env.reset(seed=0)
    model, data = env.model, env.data
    root_dofs = {model.joint(j).name: model.jnt_dofadr[model.joint(j).id] for j in ("pelvis_tx", "pelvis_ty", "pelvis_tz")}
    assert data.qvel[root_dofs["pelvis_tx"]] == pytest.approx(1.5)
    assert data.qvel[root_dofs["pelvis_ty"]] == 0.0 and data.qvel[root_dofs["pelvis_tz"]] == 0.0
    env.close()


def test_legs_falls_and_terminates_without_muscle_drive(legs):
    legs.reset(seed=5)
    for _ in range(1000):
        _, reward, terminated, _, info = legs.step(np.full(100, -1.0, dtype=np.float32))
        if terminated:
            break
    assert terminated and not info["sim_unstable"]
    assert info["com_height"] < 0.8 or abs(legs._heading_deviation()) > 0.8
    assert info["reward_done"] == -100.0


def test_legs_torso_angle_is_the_sternum_rigid_with_the_pelvis(legs):
    """The documented reading of the paper's "torso angle" on a model whose torso has no joints."""
    model = legs.model
    body = model.body("sternum").id
    assert legs._torso_id == body
    while body != model.body("pelvis").id:  # no joint anywhere between the sternum and the pelvis
        assert not any(model.jnt_bodyid[j] == body for j in range(model.njnt)), model.body(body).name
        body = model.body_parentid[body]
    assert "sternum" in (REPO / "docs" / "envs" / "LegsWalk.md").read_text()
    assert "sternum" in (REPO / "docs" / "decisions.md").read_text()


# ------------------------------------------------------------------ Arm-Locate
def test_arm_observation_layout(arm):
    obs, _ = arm.reset(seed=0)
    assert obs.shape == (442,) and arm.n_muscles == 81 and arm.model.nq == 48
    split = arm.observation_layout.split(obs)
    np.testing.assert_allclose(split["position_error"], split["target_position"] - split["object_position"], atol=1e-6)
    np.testing.assert_allclose(split["palm_to_object"], split["object_position"] - split["palm_position"], atol=1e-6)
    assert split["time"][0] == 0.0


def test_arm_targets_are_drawn_within_the_table_a2_bounds(arm):
    offsets, tilts = [], []
    for seed in range(20):
        arm.reset(seed=seed)
        start = arm.data.xpos[arm._object_id].copy()  # nothing has moved yet
        offsets.append(arm._target_position - start)
        tilts.append(arm._target_tilt - tilt_angles(arm.data.xmat[arm._object_id]))
    offsets, tilts = np.array(offsets), np.array(tilts)
    assert (offsets >= [-0.1, -0.2, 0.1]).all() and (offsets <= [0.1, 0.2, 0.3]).all()
    assert (np.abs(tilts) <= 0.4).all()
    assert np.ptp(offsets, axis=0).min() > 0.05 and np.ptp(tilts, axis=0).min() > 0.2  # really random
    # The marker shows the sampled pose and collides with nothing.
    mocap = arm._target_mocap
    np.testing.assert_allclose(arm.data.mocap_pos[mocap], arm._target_position)
    yaw = yaw_angle(arm.data.xmat[arm._object_id])
    np.testing.assert_allclose(arm.data.mocap_quat[mocap], tilt_quaternion(*arm._target_tilt, yaw=yaw))
    target_geoms = [g for g in range(arm.model.ngeom) if arm.model.geom_bodyid[g] == arm.model.body("target").id]
    assert target_geoms and all(arm.model.geom_contype[g] == 0 and arm.model.geom_conaffinity[g] == 0 for g in target_geoms)


def test_arm_marker_matches_the_bottle_at_equal_pose(arm):
    arm.reset(seed=0)
    arm.set_target(arm.data.xpos[arm._object_id].copy(), tilt_angles(arm.data.xmat[arm._object_id]))
    mujoco.mj_kinematics(arm.model, arm.data)
    target = arm.model.body("target").id
    np.testing.assert_allclose(arm.data.xpos[target], arm.data.xpos[arm._object_id], atol=1e-12)
    np.testing.assert_allclose(arm.data.xquat[target], arm.data.xquat[arm._object_id], atol=1e-9)


def test_arm_reward_terms_match_hand_computation(arm):
    arm.reset(seed=0)
    data = arm.data
    start = data.xpos[arm._object_id].copy()
    tilt = np.array(tilt_angles(data.xmat[arm._object_id]))
    # Tilt error (0.3, -0.4 + 2π): the full turn is no error, leaving norm 0.5.
    arm.set_target(start + [0.03, 0.0, 0.04], tilt + [0.3, -0.4 + 2.0 * math.pi])
    data.act[:] = 0.2
    _refresh(arm)
    arm._terminated = False
    terms = _terms(arm)
    position = math.exp(-10.0 * math.sqrt(0.05))
    orientation = math.exp(-2.0 * 0.5)
    palm = data.site_xpos[arm._palm_id]
    assert terms["position_orientation"] == pytest.approx(position * orientation, rel=1e-9)
    assert terms["reach"] == pytest.approx(math.exp(-10.0 * np.linalg.norm(palm - start)), rel=1e-9)
    assert terms["action_regularization"] == pytest.approx(math.sqrt(81 * 0.04) / 81, rel=1e-9)
    assert arm.reward_weights == {"position_orientation": 250.0, "reach": 10.0, "action_regularization": 1.0, "done": 0.0}
    info = arm._step_info()
    assert info["position"] == pytest.approx(position) and info["orientation"] == pytest.approx(orientation)


def _rotate_bottle(arm, rotation: np.ndarray) -> None:
    """Turn the bottle by the world rotation ``rotation`` (3 x 3) about its own origin, through its hinges."""
    from scipy.spatial.transform import Rotation

    model, data = arm.model, arm.data
    turned = rotation @ data.xmat[arm._object_id].reshape(3, 3)
    # The hinges objRx, objRy, objRz are nested about the bottle's own axes: intrinsic x-y-z.
    hinges = Rotation.from_matrix(turned).as_euler("XYZ")
    for name, angle in zip(("objRx", "objRy", "objRz"), hinges):
        data.qpos[model.jnt_qposadr[model.joint(name).id]] = angle
    _refresh(arm)
    np.testing.assert_allclose(data.xmat[arm._object_id].reshape(3, 3), turned, atol=1e-9)


def _axis_rotation(axis, angle: float) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    return Rotation.from_rotvec(angle * np.asarray(axis, dtype=float) / np.linalg.norm(axis)).as_matrix()


def _orientation_readout(arm) -> tuple[float, np.ndarray, np.ndarray, float]:
    arm._write_observation()
    obs = arm.observation_layout.split(arm._observation.copy())
    return arm._orientation_factor, obs["orientation_error"].copy(), obs["object_orientation"].copy(), _terms(arm)["position_orientation"]


@pytest.mark.parametrize("seed", [0, 1])
def test_arm_orientation_ignores_rotation_about_the_world_vertical(arm, seed):
    """Paper, Appendix B: the orientation leaves out "the rotation of the bottle around the vertical axis"."""
    arm.reset(seed=seed)
    _refresh(arm)
    arm._terminated = False
    factor, error, tilt, term = _orientation_readout(arm)
    assert 0.0 < factor < 1.0 and np.abs(error).max() > 0.01  # a non-trivial target
    for angle in (0.4, -1.0, 2.5):
        arm.reset(seed=seed)
        _rotate_bottle(arm, _axis_rotation([0, 0, 1], angle))
        turned = _orientation_readout(arm)
        assert turned[0] == pytest.approx(factor, abs=1e-9)
        np.testing.assert_allclose(turned[1], error, atol=1e-7)  # float32 observation
        np.testing.assert_allclose(turned[2], tilt, atol=1e-7)
        assert turned[3] == pytest.approx(term, abs=1e-9)


@pytest.mark.parametrize("axis", [[1, 0, 0], [0, 1, 0], "long axis"])
def test_arm_orientation_sees_every_tilt(arm, axis):
    """A rotation about any horizontal axis, including the lying bottle's own long axis, changes R_o and the error."""
    arm.reset(seed=0)
    _refresh(arm)
    factor, error, tilt, _ = _orientation_readout(arm)
    if axis == "long axis":
        axis = arm.data.xmat[arm._object_id].reshape(3, 3)[:, 2].copy()  # the bottle's local z
        assert abs(axis[2]) < 0.01  # it lies on its side: the long axis is horizontal
    _rotate_bottle(arm, _axis_rotation(axis, 0.3))
    tilted = _orientation_readout(arm)
    assert abs(tilted[0] - factor) > 1e-3
    assert np.linalg.norm(tilted[1] - error) == pytest.approx(0.3, abs=0.05)  # the tilt shows in full
    assert np.linalg.norm(tilted[2] - tilt) == pytest.approx(0.3, abs=0.05)


def test_arm_target_offsets_are_drawn_on_the_two_tilt_axes(arm):
    """The target differs from the start by tilts only: same yaw, and both tilt angles vary."""
    offsets = []
    for seed in range(20):
        arm.reset(seed=seed)
        target = np.empty(9)
        mujoco.mju_quat2Mat(target, arm.data.mocap_quat[arm._target_mocap])
        start = arm.data.xmat[arm._object_id]
        assert yaw_angle(target) == pytest.approx(yaw_angle(start), abs=1e-9)
        np.testing.assert_allclose(tilt_angles(target), arm._target_tilt, atol=1e-9)
        offsets.append(np.subtract(tilt_angles(target), tilt_angles(start)))
    offsets = np.array(offsets)
    assert (np.abs(offsets) <= 0.4 + 1e-9).all() and np.ptp(offsets, axis=0).min() > 0.4


def test_tilt_angles_invert_tilt_quaternion():
    rng = np.random.default_rng(0)
    for alpha, beta, yaw in rng.uniform([-np.pi, -1.5, -np.pi], [np.pi, 1.5, np.pi], (50, 3)):
        matrix = np.empty(9)
        mujoco.mju_quat2Mat(matrix, tilt_quaternion(alpha, beta, yaw=yaw))
        np.testing.assert_allclose(tilt_angles(matrix), (alpha, beta), atol=1e-9)
        assert yaw_angle(matrix) == pytest.approx(yaw, abs=1e-9)


def test_arm_terminates_when_the_bottle_falls_off(arm):
    arm.reset(seed=0)
    assert not arm._is_terminated()
    data = arm.data
    data.qpos[arm.model.jnt_qposadr[arm.model.joint("objTz").id]] = -0.3  # 0.64 m: below the table top
    _refresh(arm)
    assert arm._is_terminated()


def _place_bottle(arm, offset, tilt_offset) -> None:
    """The target at ``offset`` (m) and ``tilt_offset`` (rad, on alpha and beta) from the bottle as it is."""
    arm.set_target(arm.data.xpos[arm._object_id] + np.asarray(offset, dtype=float),
                   np.add(tilt_angles(arm.data.xmat[arm._object_id]), tilt_offset))
    _refresh(arm)


def test_arm_success_is_the_bottle_within_both_thresholds_of_the_target(arm):
    arm.reset(seed=0)
    assert arm.success_position == 0.025 and arm.success_tilt == 0.262
    cases = [  # (position offset, tilt offset, success)
        ((0.0, 0.0, 0.02), (0.0, 0.0), True),
        ((0.0, 0.015, 0.015), (0.15, -0.15), True),  # 0.0212 m, 0.212 rad
        ((0.0, 0.0, 0.03), (0.0, 0.0), False),  # too far
        ((0.0, 0.0, 0.01), (0.2, 0.2), False),  # 0.283 rad: tilted too much
    ]
    for offset, tilt, success in cases:
        arm.reset(seed=0)
        _place_bottle(arm, offset, tilt)
        info = arm._step_info()
        assert info["position_distance"] == pytest.approx(np.linalg.norm(offset), abs=1e-9)
        assert info["orientation_distance"] == pytest.approx(np.linalg.norm(tilt), abs=1e-9)
        assert info["is_success"] is success and info["drop"] == 0.0, (offset, tilt)


def test_arm_a_bottle_off_the_table_is_a_drop_and_never_a_success(arm):
    arm.reset(seed=0)
    arm.data.qpos[arm.model.jnt_qposadr[arm.model.joint("objTz").id]] = -0.3  # 0.64 m: below the table top
    _refresh(arm)
    _place_bottle(arm, (0.0, 0.0, 0.0), (0.0, 0.0))  # even with the target moved onto it
    info = arm._step_info()
    assert info["drop"] == 1.0 and info["is_success"] is False and arm._is_terminated()


def test_arm_success_thresholds_are_options_and_bad_ones_are_refused():
    env = LocateEnv(success_position=0.05, success_tilt=0.5)
    try:
        env.reset(seed=0)
        _place_bottle(env, (0.0, 0.0, 0.04), (0.3, 0.0))
        assert env._step_info()["is_success"] is True
    finally:
        env.close()
    for name, value in (("success_position", 0.0), ("success_tilt", float("nan")), ("success_position", "1")):
        with pytest.raises(ValueError, match=f"{name} must be a positive finite threshold"):
            LocateEnv(**{name: value})


def test_arm_rejects_inverted_target_bounds():
    with pytest.raises(ValueError, match="target_position_low must not exceed"):
        LocateEnv(target_position_low=(0.1, 0.0, 0.0), target_position_high=(0.0, 0.0, 0.0))


# ------------------------------------------------------------------ gait reference (no model)
def _straight_cycle(n=10, step=0.1, nq=4):
    """A cycle moving forward along dof 2 by ``step`` per frame; dof 3 oscillates."""
    qpos = np.zeros((n, nq))
    qpos[:, 2] = step * np.arange(n)
    qpos[:, 3] = np.sin(2 * np.pi * np.arange(n) / n)
    return GaitReference(qpos, framerate=10.0, velocity=1.0, period=n / 10.0)


def test_reference_phase_wraps_and_accumulates_the_forward_offset():
    ref = _straight_cycle()
    assert ref.period == 1.0
    np.testing.assert_allclose(ref.cycle_offset, [0.0, 0.0, 1.0, 0.0])  # 0.9 + one more frame
    assert ref.frame(0.0) == (0, 0) and ref.frame(0.94) == (0, 9) and ref.frame(1.0) == (1, 0)
    assert ref.frame(2.34) == (2, 3)
    q = ref.qpos_at(2.3)
    assert q[2] == pytest.approx(2.3) and q[3] == pytest.approx(math.sin(2 * math.pi * 0.3))
    # Continuous across the boundary: one frame forward, not back to the start.
    assert ref.qpos_at(1.0)[2] - ref.qpos_at(0.9)[2] == pytest.approx(0.1)
    # The velocity at the boundary is the walking speed, not the jump back.
    np.testing.assert_allclose(ref.qvel_at(0.9)[2], 1.0)
    np.testing.assert_allclose(ref.qvel_at(1.0)[2], 1.0)
    out = np.empty(4)
    assert ref.qpos_at(0.5, out=out) is out


def test_reference_rejects_bad_input(tmp_path):
    with pytest.raises(ValueError, match="period"):
        GaitReference(np.zeros((10, 3)), framerate=10.0, velocity=1.0, period=1.5)
    with pytest.raises(ValueError, match="non-negative"):
        _straight_cycle().frame(-0.1)
    with pytest.raises(ValueError, match="NaN"):
        GaitReference(np.full((10, 3), np.nan), framerate=10.0, velocity=1.0)
    path = tmp_path / "gait.npz"
    np.savez(path, qpos_traj=np.zeros((10, 3)), framerate=np.array(10.0))
    with pytest.raises(ValueError, match="lacks the arrays"):
        GaitReference.from_file(path)


def test_reference_from_the_gait_file(shared_assets):
    ref = GaitReference.from_file()
    with np.load(shared_assets / "motion" / "walking_gait.npz", allow_pickle=False) as archive:
        velocity, qpos = float(archive["velocity"]), archive["qpos_traj"]
    assert ref.velocity == velocity and ref.n_frames == 117 and ref.period == pytest.approx(1.17)
    np.testing.assert_array_equal(ref.qpos, qpos)
    # Forward (qpos[2]) and lateral (qpos[0]) accumulate; height and joint angles repeat.
    assert ref.cycle_offset[2] == pytest.approx(1.205, abs=0.002)
    assert np.count_nonzero(ref.cycle_offset) == 2 and ref.cycle_offset[1] == 0.0
    assert ref.qpos_at(1.17 + 0.05)[2] == pytest.approx(qpos[5, 2] + ref.cycle_offset[2])
    # Frames 116 -> 117 continue at the walking pace (the cycle closes): no joint jumps by
    # more than its largest frame-to-frame step inside the cycle.
    step = ref.qpos_at(1.17) - ref.qpos_at(1.16)
    assert abs(step[2] - 0.0108) < 0.002
    assert (np.abs(step) <= np.abs(np.diff(qpos, axis=0)).max(axis=0) + 1e-6).all()


# ------------------------------------------------------------------ FullBody-Gait (slow: 700 muscles)
@pytest.fixture(scope="module")
def fullbody():
    env = gymnasium.make("musclebench/FullBodyGait-v0")
    yield env.unwrapped
    env.close()


@pytest.mark.slow
def test_fullbody_reset_starts_on_the_reference(fullbody):
    frames = set()
    for seed in range(4):
        obs, info = fullbody.reset(seed=seed)
        data, ref = fullbody.data, fullbody.reference
        frame = info["reference_frame"]
        frames.add(frame)
        assert info["reference_cycle"] == 0 and data.time == pytest.approx(frame / 100.0)
        expected = ref.qpos[frame].copy()
        lift = data.qpos[1] - expected[1]
        assert 0.0 <= lift < 0.03  # raised out of the floor only
        expected[1] = data.qpos[1]
        np.testing.assert_allclose(data.qpos, expected, atol=1e-12)
        np.testing.assert_allclose(data.qvel, ref.qvel[frame], atol=1e-12)
        assert obs.shape == (2971,) and obs[0] == pytest.approx(data.time)
    assert len(frames) > 1
    np.testing.assert_array_equal(fullbody.target_velocity, [ref.velocity, 0.0])


@pytest.mark.slow
def test_fullbody_reward_terms_and_termination(fullbody):
    fullbody.reset(seed=0)
    data = fullbody.data
    data.qpos[10 + np.arange(3)] += [0.03, 0.0, -0.04]  # joint errors of norm 0.05 ...
    lift = data.qpos[1] - fullbody._reference_qpos[1]
    data.qvel[:] = 0.0
    data.qvel[2] = 0.6  # ... and the body sliding forward at 0.6 m/s
    _refresh(fullbody)
    fullbody._terminated = False
    terms = _terms(fullbody)
    assert terms["position"] == pytest.approx(math.hypot(0.05, lift), rel=1e-9)
    assert terms["velocity"] == pytest.approx(math.exp(-(0.6 - fullbody.reference.velocity) ** 2) + 1.0, rel=1e-9)
    assert terms["alive"] == 1.0 and terms["done"] == 0.0
    assert fullbody.reward_weights == {"velocity": 0.005, "position": 1.0, "alive": 1.0, "done": 10.0}
    assert not fullbody._is_terminated()
    data.qpos[1] -= 0.45  # pelvis at about 0.48 m, sternum far below 1 m
    _refresh(fullbody)
    assert fullbody._is_terminated()


@pytest.mark.slow
def test_fullbody_richer_observation_carries_the_reference():
    env = GaitEnv(include_reference=True)
    obs, _ = env.reset(seed=1)
    assert obs.shape == (2971 + 85,)
    np.testing.assert_allclose(obs[-85:], env.reference.qpos_at(env.data.time), atol=1e-6)
    obs, *_ = env.step(np.zeros(700, dtype=np.float32))
    np.testing.assert_allclose(obs[-85:], env.reference.qpos_at(env.data.time), atol=1e-6)
    env.close()
