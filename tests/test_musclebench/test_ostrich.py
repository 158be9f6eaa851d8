"""Ostrich-Run: the dm_control environment, the Gymnasium env, and their agreement.

Bad input, determinism, instability and check_env for ``musclebench/OstrichRun-v0`` are in
tests/test_musclebench/test_envs_common.py (``-k Ostrich``).
"""
from __future__ import annotations

import dm_env
import gymnasium
import mujoco
import numpy as np
import pytest

import musclebench  # noqa: F401  (registers the ids)
from musclebench.envs import ostrich
from musclebench.envs.actions import normalize_action
from musclebench.envs.ostrich_physics import OstrichPhysics

ENV_ID = "musclebench/OstrichRun-v0"
N_MUSCLES = 120
OBS_SIZE = 596
OBS_ORDER = (
    "head_height", "pelvis_height", "feet_heights", "qpos", "qvel",
    "muscle_activation", "muscle_force", "muscle_length", "muscle_velocity", "horizontal_velocity",
)


@pytest.fixture(scope="module")
def gym_env():
    env = gymnasium.make(ENV_ID)
    yield env
    env.close()


@pytest.fixture(scope="module")
def dm_environment():
    return ostrich.load(random=0)


def _flat(observation) -> np.ndarray:
    return np.concatenate([observation[name] for name in OBS_ORDER])


def _set_state(data: mujoco.MjData, model: mujoco.MjModel, qpos, qvel=None, act=None) -> None:
    data.qpos[:] = qpos
    data.qvel[:] = 0.0 if qvel is None else qvel
    data.act[:] = 0.0 if act is None else act
    mujoco.mj_forward(model, data)


def _neck_down_qpos(model: mujoco.MjModel) -> np.ndarray:
    """Every pitch joint of the neck (vertebrae and head) at its upper limit: head at ~0.98 m."""
    qpos = np.zeros(model.nq)
    for j in range(model.njnt):
        name = model.joint(j).name
        if (name.startswith("v") or name.startswith("head")) and name.endswith("_y"):
            qpos[model.jnt_qposadr[j]] = model.jnt_range[j, 1]
    return qpos


def _rest_on_floor(model: mujoco.MjModel, qpos: np.ndarray, clearance: float = 0.002) -> np.ndarray:
    """``qpos`` with the root height set so the lowest geom is ``clearance`` above the floor.

    A state that starts inside the floor would be thrown upwards by the contacts within one step.
    """
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    data.qpos[2] -= 1.0
    mujoco.mj_forward(model, data)
    floor = model.geom("floor").id
    distances = [data.contact.dist[i] for i in range(data.ncon) if floor in (data.contact.geom1[i], data.contact.geom2[i])]
    out = qpos.copy()
    out[2] = qpos[2] - 1.0 - min(distances) + clearance
    return out


# ---------------------------------------------------------------------- dm_control environment
def test_dm_control_observation_spec_and_timing(dm_environment):
    spec = dm_environment.observation_spec()
    assert tuple(spec) == OBS_ORDER
    sizes = {name: s.shape[0] for name, s in spec.items()}
    assert sizes["qpos"] == 55 and sizes["qvel"] == 56 and sizes["muscle_force"] == N_MUSCLES
    assert sum(sizes.values()) == OBS_SIZE
    assert all(s.dtype == np.float32 for s in spec.values())
    action_spec = dm_environment.action_spec()
    assert action_spec.shape == (N_MUSCLES,)
    assert action_spec.minimum.min() == -1.0 and action_spec.maximum.max() == 1.0
    assert dm_environment.control_timestep() == pytest.approx(0.01)
    assert dm_environment.physics.timestep() == pytest.approx(0.0025)


def test_dm_control_rollout_time_steps(dm_environment):
    first = dm_environment.reset()
    assert first.step_type == dm_env.StepType.FIRST and first.reward is None and first.discount is None
    spec = dm_environment.observation_spec()
    rng = np.random.default_rng(0)
    for i in range(5):
        ts = dm_environment.step(rng.uniform(-1, 1, N_MUSCLES))
        assert ts.step_type == dm_env.StepType.MID
        assert isinstance(ts.reward, float) and np.isfinite(ts.reward)
        assert ts.discount == 1.0
        for name, array_spec in spec.items():
            array_spec.validate(ts.observation[name])
        assert sum(v.size for v in ts.observation.values()) == OBS_SIZE
        # 4 substeps of 0.0025 s per control step
        assert dm_environment.physics.data.time == pytest.approx(0.01 * (i + 1))
    # Observations are copies: a later step must not rewrite an earlier TimeStep.
    kept = ts.observation["qvel"].copy()
    dm_environment.step(np.zeros(N_MUSCLES))
    np.testing.assert_array_equal(ts.observation["qvel"], kept)


def test_dm_control_episode_lasts_1000_steps():
    env = ostrich.load(
        random=1, min_head_height=-np.inf, min_pelvis_height=-np.inf, torso_angle_range=(-np.inf, np.inf)
    )
    env.reset()
    steps, ts = 0, None
    while ts is None or not ts.last():
        ts = env.step(np.zeros(N_MUSCLES))
        steps += 1
    assert steps == 1000 and ts.discount == 1.0  # a time limit is not terminal


@pytest.mark.parametrize("discount", [0.0, 1.0])
def test_dm_control_fall_ends_episode_with_the_chosen_discount(discount):
    env = ostrich.load(random=2, termination_discount=discount)
    env.reset()
    physics = env.physics
    qpos = np.zeros(physics.model.nq)
    qpos[2] = -0.8  # pelvis at ~0.34 m
    with physics.reset_context():
        physics.data.qpos[:] = qpos
        physics.data.qvel[:] = 0.0
    ts = env.step(np.zeros(N_MUSCLES))
    assert ts.last() and ts.discount == discount
    assert env.task.termination_reason(physics) == "pelvis_height"


def test_dm_control_actions_go_through_the_sigmoid_unless_asked_not_to():
    action = np.linspace(-1.0, 1.0, N_MUSCLES)
    env = ostrich.load(random=3)
    env.reset()
    env.step(action)
    np.testing.assert_allclose(env.physics.data.ctrl, normalize_action(action), rtol=1e-12)
    raw = ostrich.load(random=3, normalize_actions=False)
    raw.reset()
    raw.step(action)
    np.testing.assert_array_equal(raw.physics.data.ctrl, action)


@pytest.mark.parametrize(
    "action, problem",
    [(np.zeros(N_MUSCLES + 1), "shape"), (np.full(N_MUSCLES, np.nan), "NaN")],
    ids=["shape", "nan"],
)
def test_dm_control_bad_action_raises_before_stepping(dm_environment, action, problem):
    dm_environment.reset()
    time_before = dm_environment.physics.data.time
    with pytest.raises(ValueError, match=problem):
        dm_environment.step(action)
    assert dm_environment.physics.data.time == time_before


def test_dm_control_diverging_physics_raises_physics_error(dm_environment):
    from dm_control.rl import control

    dm_environment.reset()
    dm_environment.physics.data.qvel[:] = 1e12
    with pytest.raises(control.PhysicsError, match="BADQVEL"):
        dm_environment.step(np.zeros(N_MUSCLES))
    dm_environment.reset()  # the fixture is shared: leave it usable


def test_task_rejects_bad_arguments():
    with pytest.raises(ValueError, match="torso_angle_range"):
        ostrich.OstrichRun(torso_angle_range=(0.8, -0.8))
    with pytest.raises(ValueError, match="reset_range_scale"):
        ostrich.OstrichRun(reset_range_scale=2.0)
    with pytest.raises(ValueError, match="termination_discount"):
        ostrich.OstrichRun(termination_discount=-1.0)


# ---------------------------------------------------------------------- Gymnasium env
def test_gym_env_shares_its_data_with_the_physics(gym_env):
    base = gym_env.unwrapped
    assert isinstance(base.physics, OstrichPhysics)
    assert base.physics.data.ptr is base.data
    assert base.physics.model.ptr is base.model


def _com_x(model, data, qpos) -> float:
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    return float(data.subtree_com[model.body("ostrich").id, 0])


def test_gym_reward_is_the_centre_of_mass_x_velocity():
    env = gymnasium.make(ENV_ID, velocity_weight=2.5)
    base = env.unwrapped
    model = base.model
    rng = np.random.default_rng(5)
    qpos = np.zeros(model.nq)
    qpos[6:] = rng.uniform(model.jnt_range[6:, 0], model.jnt_range[6:, 1]) * 0.5
    qvel = rng.normal(0.0, 1.0, model.nv)
    env.reset(seed=0)
    _set_state(base.data, model, qpos, qvel)
    velocity = base.evaluate_reward_terms()["velocity"]

    # Independent value: central difference of the COM position along qvel (all joints are
    # hinges or slides, so q + h qvel is exactly the integrated position).
    scratch = mujoco.MjData(model)
    h = 1e-6
    expected = (_com_x(model, scratch, qpos + h * qvel) - _com_x(model, scratch, qpos - h * qvel)) / (2 * h)
    assert abs(expected) > 0.05  # a state that actually moves the COM
    assert velocity == pytest.approx(expected, rel=1e-5, abs=1e-7)

    # Through step(): reward = w_v * v_x, and v_x is the COM x velocity MuJoCo computed.
    _, reward, terminated, _, info = env.step(np.zeros(N_MUSCLES, dtype=np.float32))
    assert info["velocity"] == base.data.subtree_linvel[model.body("ostrich").id, 0]
    assert reward == pytest.approx(2.5 * info["velocity"], rel=1e-12)
    assert info["reward_velocity"] == reward
    env.close()


@pytest.mark.parametrize(
    "condition",
    ["head_height", "pelvis_height", "torso_angle+", "torso_angle-"],
)
def test_each_fall_condition_terminates(gym_env, condition):
    base = gym_env.unwrapped
    model = base.model
    if condition == "head_height":
        qpos = _neck_down_qpos(model)
        for hip in ("r_hip_y", "l_hip_y"):  # legs half swung, body lowered onto the floor
            qpos[model.jnt_qposadr[model.joint(hip).id]] = -0.7
        qpos = _rest_on_floor(model, qpos)  # head ~0.68 m, pelvis ~0.84 m, torso level
    elif condition == "pelvis_height":
        qpos = np.zeros(model.nq)
        for hip in ("r_hip_y", "l_hip_y"):  # legs swung up, body lowered onto the floor
            qpos[model.jnt_qposadr[model.joint(hip).id]] = -1.5
        qpos = _rest_on_floor(model, qpos)  # pelvis ~0.32 m, head ~1.47 m
    else:
        qpos = np.zeros(model.nq)
        qpos[2] = 1.0  # lifted well clear, so only the angle can fail
        qpos[4] = 0.85 if condition.endswith("+") else -0.85
    gym_env.reset(seed=0)
    _set_state(base.data, model, qpos)
    # Only the intended condition holds in the constructed state.
    physics = base.physics
    head_low = physics.head_height() < 0.9
    pelvis_low = physics.pelvis_height() < 0.6
    tilted = abs(physics.torso_angle()) > 0.8
    assert [head_low, pelvis_low, tilted] == [condition == "head_height", condition == "pelvis_height", condition.startswith("torso")]
    _, _, terminated, truncated, info = gym_env.step(np.zeros(N_MUSCLES, dtype=np.float32))
    assert terminated and not truncated
    assert info["termination"] == condition.rstrip("+-")


def test_healthy_states_do_not_terminate(gym_env):
    base = gym_env.unwrapped
    qpos = np.zeros(base.model.nq)
    qpos[4] = 0.75  # inside (-0.8, 0.8)
    gym_env.reset(seed=0)
    _set_state(base.data, base.model, qpos)
    _, _, terminated, _, info = gym_env.step(np.zeros(N_MUSCLES, dtype=np.float32))
    assert not terminated and info["termination"] is None


def test_reset_perturbs_joints_within_a_fifth_of_their_range(gym_env):
    base = gym_env.unwrapped
    low, high = base.model.jnt_range[6:, 0], base.model.jnt_range[6:, 1]
    poses = []
    for seed in range(20):
        gym_env.reset(seed=seed)
        data = base.data
        assert np.all(data.qpos[:6] == 0.0) and np.all(data.qvel == 0.0) and np.all(data.act == 0.0)
        assert np.all(data.qpos[6:] >= low / 5) and np.all(data.qpos[6:] <= high / 5)
        assert base.task.termination_reason(base.physics) is None
        poses.append(data.qpos[6:].copy())
    poses = np.array(poses)
    span = (high - low) / 5
    # 20 uniform draws cover most of each interval, and every joint moves between seeds.
    assert np.all(poses.max(0) - poses.min(0) > 0.5 * span)
    gym_env.reset(seed=3)
    first = base.data.qpos.copy()
    gym_env.reset(seed=3)
    np.testing.assert_array_equal(base.data.qpos, first)


# ---------------------------------------------------------------------- both paths agree
def test_same_state_gives_the_same_observation(gym_env, dm_environment):
    base = gym_env.unwrapped
    model = base.model
    rng = np.random.default_rng(8)
    qpos = np.zeros(model.nq)
    qpos[:3] = [0.3, -0.1, 0.05]
    qpos[6:] = rng.uniform(model.jnt_range[6:, 0], model.jnt_range[6:, 1]) * 0.3
    qvel = rng.normal(0, 2.0, model.nv)
    act = rng.uniform(0, 1, model.na)

    gym_env.reset(seed=0)
    _set_state(base.data, model, qpos, qvel, act)
    base._write_observation()
    gym_obs = base._observation.copy()

    dm_environment.reset()
    physics = dm_environment.physics
    with physics.reset_context():
        physics.data.qpos[:] = qpos
        physics.data.qvel[:] = qvel
        physics.data.act[:] = act
    dm_obs = _flat(dm_environment.task.get_observation(physics))
    np.testing.assert_array_equal(gym_obs, dm_obs)
    assert gym_obs[base.observation_layout.slices["horizontal_velocity"]][0] == np.float32(physics.horizontal_velocity())


def test_same_actions_give_the_same_trajectory(gym_env, dm_environment):
    """Reset both to the Gymnasium reset state, apply the same actions: identical obs, reward, end."""
    gym_obs, _ = gym_env.reset(seed=21)
    base = gym_env.unwrapped
    dm_environment.reset()
    physics = dm_environment.physics
    with physics.reset_context():
        physics.data.qpos[:] = base.data.qpos
        physics.data.qvel[:] = base.data.qvel
    np.testing.assert_array_equal(gym_obs, _flat(dm_environment.task.get_observation(physics)))

    actions = np.random.default_rng(4).uniform(-1, 1, (30, N_MUSCLES)).astype(np.float32)
    for action in actions:
        gym_obs, reward, terminated, _, _ = gym_env.step(action)
        ts = dm_environment.step(action)
        np.testing.assert_array_equal(gym_obs, _flat(ts.observation))
        assert ts.reward == reward
        assert ts.last() == terminated
        if terminated:
            break
