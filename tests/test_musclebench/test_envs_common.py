"""Behaviour every registered environment shares (the base class's contract), for every id."""
from __future__ import annotations

import subprocess
import sys

import gymnasium
import mujoco
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import musclebench
from musclebench import registry
from musclebench.envs.actions import normalize_action
from musclebench.envs.base import UnstableEpisodeError

ENTRIES = [
    pytest.param(entry, id=entry.name, marks=[pytest.mark.slow] if entry.slow else [])
    for entry in registry.entries()
]


@pytest.fixture(scope="module")
def envs():
    """One environment per id, built once per module (model compilation is the slow part)."""
    made: dict[str, gymnasium.Env] = {}

    def make(entry):
        if entry.id not in made:
            made[entry.id] = gymnasium.make(entry.id)
        return made[entry.id]

    yield make
    for env in made.values():
        env.close()


def _state(env):
    data = env.unwrapped.data
    return data.time, data.qpos.copy(), data.qvel.copy(), data.act.copy()


@pytest.mark.parametrize("entry", ENTRIES)
def test_check_env_passes(entry):
    env = gymnasium.make(entry.id).unwrapped
    check_env(env, skip_render_check=True)
    env.close()


@pytest.mark.parametrize("entry", ENTRIES)
def test_sizes_timing_and_handles(entry, envs):
    env = envs(entry)
    obs, info = env.reset(seed=0)
    base = env.unwrapped
    assert obs.shape == (entry.observation_size,) == env.observation_space.shape
    assert obs.dtype == np.float32
    assert env.action_space.shape == (entry.n_muscles,)
    assert env.action_space.low.min() == -1.0 and env.action_space.high.max() == 1.0
    assert base.dt == 0.01
    assert base.frame_skip * base.model.opt.timestep == pytest.approx(0.01)
    assert isinstance(base.model, mujoco.MjModel) and isinstance(base.data, mujoco.MjData)
    assert env.spec.max_episode_steps == entry.max_episode_steps
    layout = base.observation_layout
    assert layout.size == entry.observation_size
    covered = np.zeros(layout.size, dtype=int)
    for sl in layout.slices.values():
        covered[sl] += 1
    assert (covered == 1).all(), "observation blocks must tile the vector exactly once"
    assert set(layout.split(obs)) == set(layout.names)
    assert info["sim_unstable"] is False


@pytest.mark.parametrize("entry", ENTRIES)
def test_action_reaches_muscles_through_the_sigmoid(entry, envs):
    env = envs(entry)
    env.reset(seed=1)
    action = np.linspace(-1.0, 1.0, entry.n_muscles, dtype=np.float32)
    env.step(action)
    base = env.unwrapped
    expected = 1.0 / (1.0 + np.exp(-5.0 * (action.astype(np.float64) - 0.5)))
    np.testing.assert_allclose(base.data.ctrl[base.muscle_ids], expected, rtol=1e-6)
    np.testing.assert_allclose(normalize_action(np.array([-1.0, 0.0, 1.0])), [5.5277e-4, 0.075858, 0.92414], rtol=1e-3)


@pytest.mark.parametrize("entry", ENTRIES)
@pytest.mark.parametrize(
    "bad, problem",
    [
        (lambda n: np.zeros(n + 1, dtype=np.float32), "shape"),
        (lambda n: np.zeros((1, n), dtype=np.float32), "shape"),
        (lambda n: np.where(np.arange(n) == 3, np.nan, 0.0).astype(np.float32), "NaN"),
        (lambda n: np.where(np.arange(n) == 0, np.inf, 0.0), "inf"),
    ],
    ids=["too-long", "batched", "nan", "inf"],
)
def test_bad_action_raises_and_changes_nothing(entry, envs, bad, problem):
    env = envs(entry)
    env.reset(seed=2)
    env.step(np.zeros(entry.n_muscles, dtype=np.float32))
    before = _state(env)
    with pytest.raises(ValueError, match=problem) as raised:
        env.unwrapped.step(bad(entry.n_muscles))
    assert entry.id in str(raised.value)
    after = _state(env)
    assert before[0] == after[0]
    for a, b in zip(before[1:], after[1:]):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("entry", ENTRIES)
def test_same_seed_same_actions_same_observations(entry):
    def rollout():
        env = gymnasium.make(entry.id)
        actions = np.random.default_rng(7).uniform(-1, 1, size=(15, entry.n_muscles)).astype(np.float32)
        observations = [np.append(env.reset(seed=11)[0], 0.0)]
        for action in actions:
            obs, reward, terminated, truncated, info = env.step(action)
            observations.append(np.append(obs, reward))
            if terminated or truncated:
                break
        env.close()
        return np.stack(observations)

    first, second = rollout(), rollout()
    np.testing.assert_array_equal(first, second)
    # A sampler worker compiles a model once and gives the other envs copies (models.reuse_compiled):
    # an env on a copied model steps exactly like one on a freshly compiled model.
    from musclebench.models import reuse_compiled

    with reuse_compiled():
        gymnasium.make(entry.id).close()  # compiles
        copied = rollout()  # a deep copy of that compiled model
    np.testing.assert_array_equal(first, copied)


@pytest.mark.parametrize("entry", ENTRIES)
def test_unstable_simulation_ends_episode_with_finite_observation(entry, envs):
    env = envs(entry)
    env.reset(seed=3)
    data = env.unwrapped.data
    _, _, _, _, stable_info = env.step(np.zeros(entry.n_muscles, dtype=np.float32))
    assert stable_info["sim_unstable"] is False
    data.qvel[:] = 1e12  # no integrator survives this
    obs, reward, terminated, truncated, info = env.step(np.zeros(entry.n_muscles, dtype=np.float32))
    assert info["sim_unstable"] is True
    assert terminated is True
    assert np.isfinite(obs).all() and np.isfinite(reward)
    # The unstable step's info has the task's keys too, all finite.
    assert set(info) == set(stable_info)
    assert all(np.isfinite(v) for v in info.values() if isinstance(v, float))


@pytest.mark.parametrize("entry", ENTRIES)
def test_stepping_after_an_unstable_end_without_reset_is_refused(entry, envs):
    env = envs(entry)
    base = env.unwrapped
    env.reset(seed=3)
    base.data.qvel[:] = 1e12
    *_, info = env.step(np.zeros(entry.n_muscles, dtype=np.float32))
    assert info["sim_unstable"] is True
    state = _state(env)
    with pytest.raises(UnstableEpisodeError, match=r"step\(\) after the episode ended on an unstable simulation.*call reset\(\)"):
        base.step(np.zeros(entry.n_muscles, dtype=np.float32))
    for before, after in zip(state, _state(env)):
        np.testing.assert_array_equal(before, after)  # the refused step touched nothing
    env.reset(seed=3)  # reset clears the flag
    *_, info = env.step(np.zeros(entry.n_muscles, dtype=np.float32))
    assert info["sim_unstable"] is False


@pytest.mark.parametrize("entry", ENTRIES)
def test_reward_is_the_sum_of_its_reported_terms(entry, envs):
    env = envs(entry)
    env.reset(seed=4)
    base = env.unwrapped
    obs, reward, *_, info = env.step(env.action_space.sample())
    contributions = [info[f"reward_{term.name}"] for term in base.reward_terms]
    assert reward == pytest.approx(sum(contributions), rel=1e-9, abs=1e-9)
    for term in base.reward_terms:
        expected = term.sign * base.reward_weights[term.name] * info[term.name]
        assert info[f"reward_{term.name}"] == pytest.approx(expected, rel=1e-9, abs=1e-12)


def test_registry_lists_each_id_once_and_registers_it():
    ids = registry.ids()
    assert len(ids) == len(set(ids))
    for entry in registry.entries():
        for env_id in entry.all_ids:
            assert env_id in gymnasium.registry
        assert registry.get(entry.id) is entry
        assert registry.get(entry.name) is entry


def test_unknown_environment_id_names_the_known_ones():
    with pytest.raises(registry.UnknownEnvironmentError, match="MyoLegsWalk-v0"):
        registry.get("musclebench/NoSuchTask-v0")
    with pytest.raises(gymnasium.error.Error):
        gymnasium.make("musclebench/NoSuchTask-v0")


def test_make_with_module_prefix_needs_no_prior_import():
    code = (
        "import gymnasium, sys\n"
        "assert 'musclebench' not in sys.modules\n"
        "env = gymnasium.make('musclebench:musclebench/MyoLegsWalk-v0')\n"
        "obs, _ = env.reset(seed=0)\n"
        "print(obs.shape[0])\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "403"


def test_version_is_exposed():
    assert isinstance(musclebench.__version__, str) and musclebench.__version__


def test_huge_but_finite_action_is_accepted():
    env = gymnasium.make("musclebench/MyoLegsWalk-v0").unwrapped
    env.reset(seed=0)
    action = np.full(env.n_muscles, 1e308)  # finite, but its sum overflows to inf
    env.step(action)  # the sigmoid saturates: every excitation is 1
    np.testing.assert_allclose(env.data.ctrl, 1.0)
    env.close()


def test_actions_near_the_float64_maximum_raise_no_numpy_warning():
    env = gymnasium.make("musclebench/MyoLegsWalk-v0").unwrapped
    env.reset(seed=0)
    biggest = np.finfo(np.float64).max
    action = np.where(np.arange(env.n_muscles) % 2 == 0, biggest, -biggest)
    with np.errstate(all="raise"):  # an overflow anywhere in the env's own arithmetic raises
        env.validate_action(action)
        excitation = normalize_action(action)
    np.testing.assert_array_equal(excitation, np.where(action > 0, 1.0, 0.0))
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        env.step(action)
    np.testing.assert_array_equal(env.data.ctrl, np.where(action > 0, 1.0, 0.0))
    env.close()


@pytest.mark.parametrize("dtype", [np.float16, np.float32, np.int8])
def test_low_precision_actions_are_normalized_in_float64(dtype):
    values = np.linspace(-1.0, 1.0, 2001).astype(dtype) if dtype != np.int8 else np.array([-3, -1, 0, 1, 2], dtype)
    exact = 1.0 / (1.0 + np.exp(-5.0 * (values.astype(np.float64) - 0.5)))
    np.testing.assert_allclose(normalize_action(values), exact, rtol=1e-15, atol=1e-17)


def test_observation_layout_prints_as_its_table(envs):
    entry = registry.get("musclebench/ArmLocate-v0")
    layout = envs(entry).unwrapped.observation_layout
    text = repr(layout)
    assert " object at 0x" not in text
    lines = text.splitlines()
    assert lines[0] == f"ObservationLayout({layout.size} values, {len(layout.blocks)} blocks)"
    assert len(lines) == 2 + len(layout.blocks)
    for line, (name, size, indices, description) in zip(lines[2:], layout.table()):
        assert line.split()[:3] == [name, str(size), indices] and line.rstrip().endswith(description)


def test_reuse_compiled_compiles_once_per_arguments_and_hands_out_copies():
    from musclebench.models import compiled, reuse_compiled

    calls = []

    @compiled
    def build(size: int = 1):
        calls.append(size)
        return mujoco.MjModel.from_xml_string(f"<mujoco><worldbody><geom size='{size}'/></worldbody></mujoco>")

    with reuse_compiled():
        a, b, c = build(), build(), build(size=2)
        with reuse_compiled():  # nested blocks share the outer one's models
            d = build()
    assert calls == [1, 2]
    assert a is not b and a is not d and b.geom_size[0, 0] == 1 and c.geom_size[0, 0] == 2
    a.geom_size[0, 0] = 5  # each caller owns its copy
    assert b.geom_size[0, 0] == 1
    build(), build()  # outside the block every call compiles
    assert calls == [1, 2, 1, 1]
    with reuse_compiled():
        e, f, g = build(shared=True), build(shared=True), build()
    assert e is f and g is not e and calls == [1, 2, 1, 1, 1]  # one compile: shared and copied alike
    assert build(shared=True) is not e and calls[-1] == 1 and len(calls) == 6  # outside: compiles afresh


# The envs that declare their model constant (musclebench.models, "shared"): the flat walks, the
# full-body gait, the arm, the ostrich. Every other env keeps a model of its own in a sampler worker.
SHARING = {"MyoLegsWalk", "LegsWalk", "LegsWalkFast", "LegsWalkDiagnal", "FullBodyGait", "ArmLocate", "OstrichRun"}


def _model_digest(model) -> str:
    import hashlib

    buffer = np.zeros(mujoco.mj_sizeModel(model), dtype=np.uint8)
    mujoco.mj_saveModel(model, None, buffer)
    return hashlib.sha256(buffer.tobytes()).hexdigest()


@pytest.mark.parametrize("entry", ENTRIES)
def test_a_shared_model_is_never_written_and_steps_as_an_own_one(entry):
    """In a sampler worker (reuse_compiled) the envs that share one model leave it byte for byte
    as compiled through resets and steps, and two of them stepped in turn give the observations
    of an env alone; the others get models of their own."""
    from musclebench.models import reuse_compiled

    actions = np.random.default_rng(3).uniform(-1, 1, size=(12, entry.n_muscles)).astype(np.float32)

    def rollout(env, seed):
        rows = [env.reset(seed=seed)[0]]
        for action in actions:
            obs, reward, terminated, truncated, _ = env.step(action)
            rows.append(np.append(obs, reward))
            if terminated or truncated:
                rows.append(env.reset(seed=seed + 1)[0])
        return rows

    alone = gymnasium.make(entry.id)
    expected = rollout(alone, 5)
    alone.close()
    with reuse_compiled():
        first, second = gymnasium.make(entry.id), gymnasium.make(entry.id)
    try:
        model_a, model_b = first.unwrapped.model, second.unwrapped.model
        shares = model_a is model_b
        assert shares == (entry.name in SHARING), f"{entry.name}: shares its model: {shares}"
        if not shares:
            return
        before = _model_digest(model_a)
        second.reset(seed=9)
        rows = [first.reset(seed=5)[0]]
        for action in actions:  # in turn, as a worker steps its envs
            obs, reward, terminated, truncated, _ = first.step(action)
            second.step(-action)
            rows.append(np.append(obs, reward))
            if terminated or truncated:
                rows.append(first.reset(seed=6)[0])
        assert _model_digest(model_a) == before
    finally:
        first.close()
        second.close()
    assert len(rows) == len(expected)
    for got, want in zip(rows, expected):
        np.testing.assert_array_equal(got, want)
