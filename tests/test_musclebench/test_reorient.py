"""MyoHand-Reorient100: object set, reset distribution, reward terms, termination, markers."""
from __future__ import annotations

import gymnasium
import mujoco
import numpy as np
import pytest

import musclebench  # noqa: F401  (registers the ids)
from musclebench.envs.reorient import ReorientEnv
from musclebench.models import myohand

ENV_ID = "musclebench/MyoHandReorient100-v0"


@pytest.fixture(scope="module")
def env():
    made = gymnasium.make(ENV_ID)
    yield made
    made.close()


def _evaluate(base: ReorientEnv) -> dict[str, float]:
    """Reward terms of the current (constructed) state, without stepping the physics."""
    mujoco.mj_forward(base.model, base.data)
    base._after_physics()
    base._terminated = base._is_terminated()
    return base.evaluate_reward_terms()


def _construct(base: ReorientEnv, offset: np.ndarray, angle: float, activation: float = 0.0) -> None:
    """Object shifted by ``offset`` from eps_ball, target axis ``angle`` rad away from the object's."""
    scene = base.scene
    base.data.qpos[scene.object_qpos : scene.object_qpos + 6] = 0.0
    mujoco.mj_kinematics(base.model, base.data)
    start = base.data.xpos[scene.object_body].copy()
    base.model.site_pos[scene.eps_ball_site] = start
    base.data.qpos[scene.object_qpos : scene.object_qpos + 3] = offset
    turn = np.zeros(4)
    mujoco.mju_axisAngle2Quat(turn, np.array([1.0, 0.0, 0.0]), angle)
    quat = np.zeros(4)
    mujoco.mju_mulQuat(quat, scene.object_start_quat, turn)
    base.data.mocap_quat[scene.target_mocap] = quat
    base.data.act[:] = activation


def test_object_set_has_100_distinct_geometries_in_4_types():
    table = myohand.OBJECT_SIZES
    assert len(table) == 100
    types = [shape for shape, _ in table]
    assert {t: types.count(t) for t in set(types)} == {"capsule": 25, "ellipsoid": 25, "cylinder": 25, "box": 25}
    assert len({(shape, tuple(np.round(size, 9))) for shape, size in table}) == 100
    for shape, size in table:
        for value, (low, high) in zip(size, myohand.SIZE_RANGES[shape]):
            assert low - 1e-12 <= value <= high + 1e-12


@pytest.mark.parametrize("index", [0, 30, 62, 99], ids=["capsule", "ellipsoid", "cylinder", "box"])
def test_rewritten_bounds_and_inertia_match_what_mujoco_compiles(index):
    shape, size = myohand.OBJECT_SIZES[index]
    spec = mujoco.MjSpec()
    body = spec.worldbody.add_body(name="b")
    body.add_joint(type=mujoco.mjtJoint.mjJNT_FREE)
    body.add_geom(type=myohand._MJ_GEOM[shape], size=size, mass=myohand.OBJECT_MASS)
    compiled = spec.compile()
    rbound, half = myohand._bounds(shape, size)
    assert rbound == pytest.approx(compiled.geom_rbound[0], rel=1e-9)
    np.testing.assert_allclose(half, compiled.geom_aabb[0, 3:], rtol=1e-9)
    # MuJoCo's compiled inertia of the primitive is the reference for the solid formulas.
    np.testing.assert_allclose(myohand.solid_inertia(shape, size), compiled.body_inertia[1], rtol=1e-6)


def test_model_sizes_and_object_joints(env):
    base = env.unwrapped
    model = base.model
    assert (model.nq, model.nv, model.nu, model.na) == (29, 29, 39, 39)
    names = [model.joint(j).name for j in range(model.njnt - 6, model.njnt)]
    assert names == ["OBJTx", "OBJTy", "OBJTz", "OBJRx", "OBJRy", "OBJRz"]
    assert base.scene.object_qpos == 23 and base.frame_skip == 5


def test_target_marker_is_translucent_and_collides_with_nothing(env):
    base = env.unwrapped
    model = base.model
    geoms = np.flatnonzero(model.geom_bodyid == base.scene.target_body)
    assert geoms.size >= 1
    for g in geoms:
        assert model.geom_contype[g] == 0 and model.geom_conaffinity[g] == 0
        assert model.geom_rgba[g, 3] < 1.0
    assert model.body_mocapid[base.scene.target_body] >= 0
    obj = base.scene.object_geom
    assert model.geom_contype[obj] == 1 and model.geom_conaffinity[obj] == 1


def test_reset_draws_vary_with_the_seed_and_are_reproducible(env):
    base = env.unwrapped
    draws = []
    for seed in range(12):
        obs, info = env.reset(seed=seed)
        draws.append((info["object_index"], base.data.mocap_quat[base.scene.target_mocap].copy(), obs))
    assert len({index for index, _, _ in draws}) > 6
    assert len({tuple(np.round(q, 6)) for _, q, _ in draws}) == 12
    for seed in (3, 7):
        obs, info = env.reset(seed=seed)
        assert info["object_index"] == draws[seed][0]
        np.testing.assert_array_equal(base.data.mocap_quat[base.scene.target_mocap], draws[seed][1])
        np.testing.assert_array_equal(obs, draws[seed][2])


def test_reset_state_shape_and_target_distribution(env):
    base = env.unwrapped
    scene, model = base.scene, base.model
    counts = {shape: 0 for shape in myohand.SHAPE_TYPES}
    eulers = []
    for seed in range(60):
        obs, info = env.reset(seed=100 + seed)
        counts[info["object_type"]] += 1
        shape, size = myohand.OBJECT_SIZES[info["object_index"]]
        assert info["object_type"] == shape and info["object_size"] == pytest.approx(tuple(size))
        assert model.geom_type[scene.object_geom] == model.geom_type[scene.target_geom] == myohand._MJ_GEOM[shape]
        np.testing.assert_allclose(model.geom_size[scene.object_geom], size)
        assert model.body_mass[scene.object_body] == pytest.approx(1.2)
        assert base.data.qpos[base._pro_sup_qpos] == pytest.approx(-1.5)
        np.testing.assert_array_equal(np.delete(base.data.qpos[:23], base._pro_sup_qpos), 0.0)
        assert not base.data.qvel.any()
        # The object starts at the position target, out of (deep) contact with the hand.
        assert info["position_error"] == pytest.approx(0.0, abs=1e-9)
        penetration = [-base.data.contact.dist[i] for i in range(base.data.ncon)
                       if scene.object_geom in (base.data.contact.geom1[i], base.data.contact.geom2[i])]
        assert max(penetration, default=0.0) < 1e-3
        quat = base.data.mocap_quat[scene.target_mocap]
        mat = np.zeros(9)
        mujoco.mju_quat2Mat(mat, quat)
        mat = mat.reshape(3, 3)
        # Intrinsic xyz with a zero third angle: R = Rx(a) Ry(b), so R[0, 1] = 0, R[0, 2] = sin b.
        assert mat[0, 1] == pytest.approx(0.0, abs=1e-9)
        eulers.append((np.arctan2(-mat[1, 2], mat[2, 2]), np.arcsin(mat[0, 2])))
        axis = obs[base.observation_layout.slices["target_axis"]]
        np.testing.assert_allclose(axis, mat[:, 2], atol=1e-6)
    assert all(count > 0 for count in counts.values())
    eulers = np.array(eulers)
    assert (-1.0 <= eulers[:, 0]).all() and (eulers[:, 0] <= 1.0).all()
    assert (-0.8 <= eulers[:, 1]).all() and (eulers[:, 1] <= 1.2 + 1e-9).all()
    assert eulers[:, 1].max() > 0.8  # the asymmetric pitch range is really used


def test_object_rests_on_the_palm_with_zero_action(env):
    base = env.unwrapped
    zero = np.zeros(39, dtype=np.float32)
    held = 0
    for seed in range(30):
        env.reset(seed=500 + seed)
        for _ in range(10):
            _, _, terminated, _, info = env.step(zero)
            if terminated:
                break
        held += (not terminated) and info["position_error"] < 0.075
        if not terminated:
            ncon = base.data.ncon
            geom = base.scene.object_geom
            touching = [i for i in range(ncon) if geom in (base.data.contact.geom1[i], base.data.contact.geom2[i])]
            assert touching, "the object should lie on the hand, not float"
    assert held >= 27


def test_observation_blocks_hold_the_object_state(env):
    base = env.unwrapped
    obs, _ = env.reset(seed=9)
    obs, *_ = env.step(np.zeros(39, dtype=np.float32))
    parts = base.observation_layout.split(obs)
    data, scene = base.data, base.scene
    assert obs.shape == (200,)
    np.testing.assert_allclose(parts["object_position"], data.xpos[scene.object_body], rtol=1e-6)
    np.testing.assert_allclose(parts["object_velocity"], data.qvel[-6:] * 0.01, rtol=1e-5, atol=1e-9)
    assert np.linalg.norm(parts["object_axis"]) == pytest.approx(1.0, abs=1e-6)
    assert np.linalg.norm(parts["target_axis"]) == pytest.approx(1.0, abs=1e-6)
    np.testing.assert_allclose(parts["object_axis"], data.xmat[scene.object_body].reshape(3, 3)[:, 2], atol=1e-6)
    np.testing.assert_allclose(parts["position_error"], data.xpos[scene.object_body] - data.site_xpos[scene.eps_ball_site], atol=1e-6)
    np.testing.assert_allclose(parts["axis_error"], parts["object_axis"] - parts["target_axis"], atol=1e-6)
    np.testing.assert_allclose(parts["hand_qpos"], data.qpos[:23], rtol=1e-6)


@pytest.mark.parametrize(
    "offset, angle, activation, expected",
    [
        # d = 0.05, c = cos(0.2) = 0.980: both bonus thresholds met.
        ((0.03, 0.0, 0.04), 0.2, 0.0, dict(position=0.05, orientation=np.cos(0.2), drop=0.0, bonus=6.0)),
        # c = cos(0.35) = 0.939: only the 0.9 threshold.
        ((0.0, 0.02, 0.0), 0.35, 0.5, dict(position=0.02, orientation=np.cos(0.35), drop=0.0, bonus=1.0)),
        # c = cos(0.5) = 0.878: no bonus.
        ((0.0, 0.0, -0.01), 0.5, 0.2, dict(position=0.01, orientation=np.cos(0.5), drop=0.0, bonus=0.0)),
        # Aligned but dropped (d = 0.08 > 0.075): drop, no bonus.
        ((0.0, -0.08, 0.0), 0.0, 1.0, dict(position=0.08, orientation=1.0, drop=1.0, bonus=0.0)),
        # Opposite axis.
        ((0.0, 0.0, 0.0), np.pi, 0.0, dict(position=0.0, orientation=-1.0, drop=0.0, bonus=0.0)),
    ],
)
def test_reward_terms_in_constructed_states(offset, angle, activation, expected):
    base = ReorientEnv()
    base.reset(seed=0)
    _construct(base, np.array(offset), angle, activation)
    terms = _evaluate(base)
    for name, value in expected.items():
        assert terms[name] == pytest.approx(value, abs=1e-9), name
    assert terms["action_regularization"] == pytest.approx(activation * np.sqrt(39) / 39, rel=1e-12)
    assert base._terminated is bool(expected["drop"])
    info = base._step_info()
    assert info["position_error"] == pytest.approx(expected["position"], abs=1e-9)
    assert info["is_success"] is (expected["bonus"] > 0)
    weighted = {name: signed_weight for name, signed_weight, _ in base.reward_table()}
    assert weighted == {"position": -1.0, "orientation": 1.0, "drop": -5.0, "action_regularization": -5.0, "bonus": 10.0}


def test_reward_weights_are_constructor_arguments():
    base = ReorientEnv(bonus_weight=2.0, drop_weight=1.0, drop_threshold=0.1)
    assert base.reward_weights["bonus"] == 2.0 and base.reward_weights["drop"] == 1.0
    base.reset(seed=0)
    _construct(base, np.array([0.0, 0.08, 0.0]), 0.0)
    terms = _evaluate(base)
    # With the threshold at 0.1, d = 0.08 is neither a drop nor near enough for the bonus.
    assert terms["drop"] == 0.0 and terms["bonus"] == 0.0 and not base._terminated


def test_drop_terminates_the_episode(env):
    base = env.unwrapped
    env.reset(seed=5)
    base.data.qpos[base.scene.object_qpos + 1] += 0.2  # carry the object 20 cm off the palm
    _, reward, terminated, truncated, info = env.step(np.zeros(39, dtype=np.float32))
    assert terminated and not truncated
    assert info["drop"] == 1.0 and info["reward_drop"] == -5.0
    assert info["position_error"] > 0.075 and info["is_success"] is False


def test_markers_follow_the_object_axis(env):
    base = env.unwrapped
    env.reset(seed=1)
    scene = base.scene
    for index in (0, 40, 60, 90):
        base.set_object(index)
        shape, size = myohand.OBJECT_SIZES[index]
        end = myohand.axis_half_extent(shape, size)
        np.testing.assert_allclose(base.model.site_pos[scene.object_top_site], [0, 0, end])
        np.testing.assert_allclose(base.model.site_pos[scene.target_bottom_site], [0, 0, -end])
        assert base.data.qpos[base._pro_sup_qpos] == pytest.approx(-1.5)
        assert base._step_info()["object_type"] == shape


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"drop_threshold": 0.0}, "drop_threshold"),
        ({"bonus_cosine_thresholds": (0.95, 0.9)}, "bonus_cosine_thresholds"),
        ({"target_euler_low": (1.0, 0.0, 0.0), "target_euler_high": (0.0, 0.0, 0.0)}, "target_euler"),
        ({"muscle_force_scale": -1.0}, "muscle_force_scale"),
    ],
)
def test_bad_arguments_raise(kwargs, message):
    with pytest.raises(ValueError, match=message):
        ReorientEnv(**kwargs)


def test_object_index_out_of_range_raises(env):
    base = env.unwrapped
    with pytest.raises(ValueError, match="object index"):
        myohand.apply_object_shape(base.scene, base.data, 100)


def test_random_actions_do_not_blow_up_the_object_hinges():
    # The object's three hinges are Euler angles; without the hinge armature
    # (myohand.HINGE_ARMATURE) these rollouts hit the gimbal lock and MuJoCo's QACC warning.
    base = ReorientEnv()
    rng = np.random.default_rng(0)
    for episode in range(6):
        base.reset(seed=episode)
        for _ in range(50):
            _, _, terminated, _, info = base.step(rng.uniform(-1, 1, 39).astype(np.float32))
            assert info["sim_unstable"] is False, f"episode {episode}"
            if terminated:
                break
