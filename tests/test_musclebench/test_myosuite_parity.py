"""MyoLegs-Walk side by side with MyoSuite 3.0.0's ``myoLegWalk-v0``, on identical states.

Needs MyoSuite 3.0.0. MyoSuite declares gymnasium < 1.3 while musclebench pins 1.4.0, so pip
cannot resolve the two together; its walk environment runs on 1.4.0 and imports only two
packages musclebench lacks: ``pip install musclebench[myosuite]`` (those two) and then
``pip install --no-deps myosuite==3.0.0``. Skipped where MyoSuite is absent.

The states are MyoSuite's: its reset (keyframe 2) and a rollout of seeded random actions from
it. Each state is written into musclebench's env in musclebench's root frame
(``musclebench.envs.walk_keyframes.to_musclebench_frame``) and everything the two envs compute
from it is compared. What may differ is exactly the documented departures
(``docs/decisions.md``, "MyoLegs-Walk"); the test asserts that they do differ, so that the
list stays the list of differences:

- ``root frame``: MyoSuite's root carries a -90 degree yaw that musclebench's root has built
  into its legs; the root quaternion of the qpos block (and the root's angular velocity, in
  the root's frame) differ by that rotation and agree once it is undone.
- ``COM velocity``: MyoSuite observes and rewards the negated mass-weighted ``cvel`` in world
  (x, y), which is not the COM's velocity; musclebench the true COM velocity in the heading
  frame (forward, lateral).
- ``torso model``: MyoSuite 3.0.0 wraps myo-sim's legs in a rigid torso body of its own; the
  myo-sim model musclebench builds has myo-sim's torso. The torso orientation and the COM
  height (hence the COM velocity too) differ; the leg bodies do not.
- ``heading``: the turn that ends the episode is measured from the reset heading in
  musclebench, from world x in MyoSuite; the keyframe's yaw is -89.954 degrees, so they differ
  by at most 8e-4.
- ``reset couplings``: MyoSuite's keyframe carries its standing keyframe's values for the
  joints the knee equalities drive; musclebench's reset sets them from the knee angle, so the
  tibia, talus and patella start where MyoSuite's solver pulls them over the first steps.
- Not visible on a given state, asserted on the models: the action map (MyoSuite 3.0.0's walk
  takes activations in [0, 1], musclebench actions in [-1, 1] through the sigmoid of the
  paper) and the physics step (0.001 s x 10 against myo-sim's 0.002 s x 5).
"""
from __future__ import annotations

import warnings

import mujoco
import numpy as np
import pytest

myosuite = pytest.importorskip("myosuite", reason="MyoSuite is not installed (pip install musclebench[myosuite] && pip install --no-deps myosuite==3.0.0)")
if getattr(myosuite, "__version__", None) != "3.0.0":
    pytest.skip(f"the side-by-side test is written against MyoSuite 3.0.0, not {myosuite.__version__}",
                allow_module_level=True)

import gymnasium  # noqa: E402

import musclebench  # noqa: E402,F401  (registers the ids)
from musclebench.envs import walk_keyframes  # noqa: E402
from musclebench.envs.walk_bodies import satisfy_joint_couplings  # noqa: E402

LEG_BODIES = ("pelvis", "femur_r", "tibia_r", "patella_r", "talus_r", "calcn_r", "toes_r",
              "femur_l", "tibia_l", "patella_l", "talus_l", "calcn_l", "toes_l")
ROLLOUT_STEPS = 40
# The blocks of the 403 observation, in both envs' order (MyoSuite's keys, musclebench's blocks).
BLOCKS = (
    ("qpos_without_xy", "qpos", 33), ("qvel", "qvel", 34), ("com_vel", "com_velocity", 2),
    ("torso_angle", "torso_orientation", 4), ("feet_heights", "feet_heights", 2), ("height", "com_height", 1),
    ("feet_rel_positions", "feet_relative_positions", 6), ("phase_var", "phase", 1),
    ("muscle_length", "muscle_length", 80), ("muscle_velocity", "muscle_velocity", 80),
    ("muscle_force", "muscle_force", 80), ("act", "muscle_activation", 80),
)
DEPARTING_BLOCKS = {"qpos": "root frame", "qvel": "root frame", "com_velocity": "COM velocity",
                    "torso_orientation": "torso model", "com_height": "torso model"}
# Reward terms: MyoSuite's key -> musclebench's term. The first four are the same formula on the same state.
SAME_TERMS = {"cyclic_hip": "cyclic_hip", "ref_rot": "reference_rotation", "joint_angle_rew": "joint_angle",
              "act_mag": "action_regularization"}
DEPARTING_TERMS = {"vel_reward": ("velocity", "COM velocity")}
FLOAT_TOLERANCE = 1e-6  # MyoSuite builds the hip reference in float32; musclebench's observation is float32


@pytest.fixture(scope="module")
def myosuite_env():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        myosuite.register_all_envs()
        env = gymnasium.make("myoLegWalk-v0").unwrapped
    yield env
    env.close()


@pytest.fixture(scope="module")
def env():
    env = gymnasium.make("musclebench/MyoLegsWalk-v0").unwrapped
    yield env
    env.close()


def _transplant(source, target) -> None:
    """Write MyoSuite's state (qpos, qvel, act, step counter) into musclebench's env."""
    qpos, qvel = source.data.qpos.copy(), source.data.qvel.copy()
    walk_keyframes.to_musclebench_frame(qpos, qvel)
    target.data.qpos[:] = qpos
    target.data.qvel[:] = qvel
    target.data.act[:] = source.data.act
    target.step_count = source.steps
    mujoco.mj_forward(target.model, target.data)
    target._after_physics()
    target._write_observation()


def _myosuite_observation(source) -> dict[str, np.ndarray]:
    obs = source._get_obs_dict(source._accessor)
    return {key: np.asarray(obs[key], dtype=float).ravel() for key, _, _ in BLOCKS}


def _leg_gap(model_a, data_a, model_b, data_b) -> dict[str, float]:
    return {name: float(np.linalg.norm(data_a.xpos[model_a.body(name).id] - data_b.xpos[model_b.body(name).id]))
            for name in LEG_BODIES}


def test_the_keyframes_are_myosuites(myosuite_env):
    model = myosuite_env.model
    assert tuple(model.joint(j).name for j in range(model.njnt)) == walk_keyframes.JOINT_NAMES
    for key in (walk_keyframes.DEFAULT_KEY, walk_keyframes.MIRROR_KEY):
        stored = np.array(walk_keyframes.KEY_QPOS[key])
        np.testing.assert_array_equal(np.delete(model.key_qpos[key], [3, 4, 5, 6]), np.delete(stored, [3, 4, 5, 6]))
        # MuJoCo's compiler normalizes the keyframe's quaternion; so does myolegs_keyframe.
        np.testing.assert_allclose(model.key_qpos[key][3:7], stored[3:7] / np.linalg.norm(stored[3:7]), atol=1e-15)
        np.testing.assert_array_equal(model.key_qvel[key], walk_keyframes.KEY_QVEL[key])
    assert myosuite_env.reset_type == "init"  # upstream's default start is key 2


def test_the_reset_puts_every_leg_body_where_myosuite_has_it(myosuite_env, env):
    myosuite_env.reset(seed=0)
    env.reset(seed=0)
    ms_model, ms_data = myosuite_env.model, myosuite_env.data
    np.testing.assert_array_equal(ms_data.qpos, ms_model.key_qpos[2])
    # MyoSuite's reset with its knee couplings satisfied as musclebench's reset does: within 1 mm.
    coupled = mujoco.MjData(ms_model)
    coupled.qpos[:] = ms_data.qpos
    satisfy_joint_couplings(ms_model, coupled.qpos)
    mujoco.mj_forward(ms_model, coupled)
    gap = _leg_gap(env.model, env.data, ms_model, coupled)
    assert max(gap.values()) < 1e-9, gap  # the issue asks 1 mm; the same legs agree to float precision
    # Departure "reset couplings": against MyoSuite's raw keyframe the bodies the driven joints
    # move are off (the right patella by centimetres), the others within 1 mm.
    raw = _leg_gap(env.model, env.data, ms_model, ms_data)
    assert raw["patella_r"] > 0.02
    assert all(raw[name] < 1e-3 for name in ("pelvis", "femur_r", "femur_l"))
    # The start's velocities are the keyframe's (MyoSuite: 1.5 m/s forward, right hip 4.9 rad/s).
    free = [ms_model.jnt_dofadr[j] for j in range(1, ms_model.njnt)
            if j not in {int(ms_model.eq_obj1id[e]) for e in range(ms_model.neq)}]
    np.testing.assert_array_equal(env.data.qvel[free], ms_data.qvel[free])
    np.testing.assert_array_equal(env.data.qvel[:3], ms_data.qvel[:3])


def test_identical_states_give_the_same_terms_but_for_the_documented_departures(myosuite_env, env):
    myosuite_env.reset(seed=0)
    actions = np.random.default_rng(0).uniform(0.0, 1.0, (ROLLOUT_STEPS, 80)).astype(np.float32)
    differing_blocks: set[str] = set()
    differing_terms: set[str] = set()
    heading_gaps = []
    for step in range(ROLLOUT_STEPS + 1):
        if step:
            myosuite_env.step(actions[step - 1])
        _transplant(myosuite_env, env)
        ms_obs = _myosuite_observation(myosuite_env)
        ms_terms = myosuite_env.get_reward_dict(myosuite_env._get_obs_dict(myosuite_env._accessor))
        terms = env.evaluate_reward_terms()
        for ms_key, key in SAME_TERMS.items():
            assert terms[key] == pytest.approx(ms_terms[ms_key], rel=FLOAT_TOLERANCE, abs=FLOAT_TOLERANCE), (step, key)
        for ms_key, (key, _) in DEPARTING_TERMS.items():
            if abs(terms[key] - ms_terms[ms_key]) > 1e-3:
                differing_terms.add(key)
        # The observation, block by block.
        layout = env.observation_layout.slices
        ours = env._observation.astype(float)
        for ms_key, key, size in BLOCKS:
            mine, theirs = ours[layout[key]], ms_obs[ms_key]
            assert mine.size == theirs.size == size
            if not np.allclose(mine, theirs, rtol=1e-5, atol=FLOAT_TOLERANCE):
                differing_blocks.add(key)
        # Root frame: undone, the qpos and qvel blocks agree.
        qpos, qvel = env.data.qpos.copy(), env.data.qvel.copy()
        walk_keyframes.to_myosuite_frame(qpos, qvel)
        np.testing.assert_allclose(qpos, myosuite_env.data.qpos, atol=1e-12)
        np.testing.assert_allclose(qvel, myosuite_env.data.qvel, atol=1e-12)
        # The leg bodies of the identical state coincide.
        gap = _leg_gap(env.model, env.data, myosuite_env.model, myosuite_env.data)
        assert max(gap.values()) < 1e-9, (step, gap)  # the same legs: float precision
        # Heading: MyoSuite's |(R e_x)_x| against musclebench's deviation from the reset heading.
        quat = myosuite_env.data.qpos[3:7]
        ms_heading = abs(1.0 - 2.0 * (quat[2] ** 2 + quat[3] ** 2))
        heading_gaps.append(abs(ms_heading - env._heading_deviation()))
        if myosuite_env._get_done():
            break
    assert step >= 10, "the rollout should run a while before MyoSuite's episode ends"
    assert differing_blocks == set(DEPARTING_BLOCKS), differing_blocks
    assert differing_terms == {key for key, _ in DEPARTING_TERMS.values()}
    assert max(heading_gaps) < 1e-3


def test_the_model_level_departures(myosuite_env, env):
    # Action map: MyoSuite 3.0.0's walk takes activations in [0, 1]; musclebench [-1, 1] and the sigmoid.
    np.testing.assert_array_equal(myosuite_env.action_space.low, 0.0)
    np.testing.assert_array_equal(env.action_space.low, -1.0)
    # Physics step: both 0.01 s per control step, in different substeps.
    assert (myosuite_env.model.opt.timestep, myosuite_env.frame_skip) == (0.001, 10)
    assert env.model.opt.timestep * env.frame_skip == pytest.approx(0.01)
    assert myosuite_env.dt == pytest.approx(env.dt)
    # Torso model: MyoSuite's rigid torso is one body; myo-sim's has its own chain of bodies.
    assert myosuite_env.model.nbody != env.model.nbody
    # The muscles are the same (same lengths at the same state, above).
    assert myosuite_env.model.nu == env.model.nu == 80
