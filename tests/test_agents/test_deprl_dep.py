"""The DEP controller and its intervention schedule (agents/deprl/dep.py): self-organized
oscillation, the equations of upstream's loop, its state, and DEP alone on the real bodies.

The DEP check (``test_dep_self_organizes_an_oscillation_of_a_joint``): a one-joint arm driven by
an antagonistic muscle pair (torque ~ a_1 - a_2, lengths l_1,2 = L0 -/+ r theta, first-order
activation dynamics, a spring and damping), starting at rest up to a 0.05 rad perturbation, with
Table A.3's Ostrich-Run DEP parameters. After 1,000 steps of warm-up DEP's excitations are not
constant (standard deviation > 0.5) and change sign at least 50 times in 2,000 steps, yet are
temporally structured (lag-1 autocorrelation > 0.5, not noise); the two muscles are driven in
antiphase (correlation < -0.9), a coordination nobody programmed; and the joint swings by more
than 1 rad to both sides. Each row of the normalized controller matrix has norm kappa. The same
system with ``with_learning`` off stays at rest with zero excitations.
"""
from __future__ import annotations

import functools

import gymnasium as gym
import numpy as np
import pytest

import musclebench  # noqa: F401  registers the ids

import benchmark_scripts  # tests/benchmark_scripts.py
from agents.deprl import DEP, InterventionSchedule
from agents.registry import load_config
from deprl_helpers import runs_of


def ostrich_dep(n_env: int, **changes) -> DEP:
    c = load_config("deprl", "musclebench/OstrichRun-v0")
    params = dict(kappa=c.dep_kappa, tau=c.dep_tau, time_dist=c.dep_time_dist, buffer_size=c.dep_buffer_size,
                  bias_rate=c.dep_bias_rate, s4avg=c.dep_s4avg, sensor_delay=c.dep_sensor_delay,
                  regularization=c.dep_regularization, normalization=c.dep_normalization, q_norm=c.dep_q_norm,
                  with_learning=c.dep_with_learning)
    return DEP(n_env, 2, **{**params, **changes})


def joint(dep: DEP, steps: int, seed: int, dt: float = 0.02):
    """The module docstring's joint; returns excitations (steps, n_env, 2) and angles (steps, n_env)."""
    rng = np.random.default_rng(seed)
    n_env = dep.n_env
    theta, omega, activation = rng.normal(0, 0.05, n_env), np.zeros(n_env), np.zeros((n_env, 2))
    excitations, angles = [], []
    for _ in range(steps):
        lengths = np.stack([0.3 - 0.05 * theta, 0.3 + 0.05 * theta], axis=1)
        y = dep.step(lengths)
        activation += 0.3 * ((y + 1) / 2 - activation)
        omega += dt * (4.0 * (activation[:, 0] - activation[:, 1]) - omega - 2.0 * theta)
        theta += dt * omega
        excitations.append(y)
        angles.append(theta.copy())
    return np.array(excitations), np.array(angles)


# ---------------------------------------------------------------------------------------- DEP
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_dep_self_organizes_an_oscillation_of_a_joint(seed):
    dep = ostrich_dep(n_env=2)
    y, theta = joint(dep, 3000, seed)
    y, theta = y[1000:], theta[1000:]
    for e in range(2):
        first = y[:, e, 0]
        assert first.std() > 0.5
        assert np.count_nonzero(np.diff(np.sign(first))) >= 50
        centred = first - first.mean()
        assert np.dot(centred[:-1], centred[1:]) / np.dot(centred, centred) > 0.5
        assert np.corrcoef(y[:, e, 0], y[:, e, 1])[0, 1] < -0.9  # antagonists in antiphase
        assert theta[:, e].max() > 1.0 and theta[:, e].min() < -1.0
    # upstream's "independent": column k of C scaled by kappa / |row k|
    C = dep.correlation()
    np.testing.assert_allclose(dep.C_norm, C * (dep.kappa / np.linalg.norm(C, axis=2))[:, None, :], rtol=1e-9)
    rows = ostrich_dep(n_env=2, normalization="independent_rows")
    joint(rows, 3000, seed)
    np.testing.assert_allclose(np.linalg.norm(rows.C_norm, axis=2), rows.kappa, rtol=1e-9)

    still = ostrich_dep(n_env=2, with_learning=False)
    y, theta = joint(still, 1000, seed)
    assert np.all(y == 0.0) and np.abs(theta).max() < 0.2


def reference_dep(sensors: np.ndarray, p: dict) -> np.ndarray:
    """The module docstring of agents/deprl/dep.py written out with loops, one env: actions over time."""
    kappa, tau, td, reg = p["kappa"], p["tau"], p["time_dist"], 10.0 ** -p["regularization"]
    n = sensors.shape[1]
    lo, hi = np.full(n, np.inf), np.full(n, -np.inf)
    smoothed, actions, C_norm, bias = [], [], np.zeros((n, n)), np.zeros(n)
    for t, raw in enumerate(sensors):
        lo, hi = np.minimum(lo, raw), np.maximum(hi, raw)
        x = 2 * ((raw - lo) / (hi - lo + 0.1) - 0.5)
        smoothed.append(x.copy() if t == 0 else smoothed[-1] + (x - smoothed[-1]) / p["s4avg"])
        if t >= td + 2:
            C = np.zeros((n, n))
            for s in range(2, min(t - td, tau)):
                chi = smoothed[-s] - smoothed[-s - 1]
                v = smoothed[-s - td] - smoothed[-s - 1 - td]
                C += np.outer(-chi, v)
            if p["normalization"] == "independent":  # column k by kappa / |row k|
                C_norm = C * (kappa / (np.linalg.norm(C, axis=1) + reg))[None, :]
            elif p["normalization"] == "independent_rows":  # row j by kappa / |row j|
                C_norm = C * (kappa / (np.linalg.norm(C, axis=1) + reg))[:, None]
            elif p["normalization"] == "global":
                C_norm = C * kappa / (np.linalg.norm(C) + reg)
            else:
                C_norm = C
            bias = bias - (np.clip(p["bias_rate"] * actions[-1], -0.05, 0.05) + 0.001 * bias)
        delayed = smoothed[max(t - p["sensor_delay"] + 1, 0)]
        q = C_norm @ delayed
        q = {"l2": q / (np.linalg.norm(q) + reg), "max": q / (np.abs(q).max() + reg), "none": q}[p["q_norm"]]
        actions.append(np.clip(np.tanh(kappa * q + bias), -1, 1))
    return np.array(actions)


@pytest.mark.parametrize("params", [
    dict(kappa=1169.7, tau=40, time_dist=5, s4avg=2, sensor_delay=1, normalization="independent", q_norm="l2"),
    dict(kappa=3.0, tau=8, time_dist=0, s4avg=1, sensor_delay=3, normalization="global", q_norm="max"),
    dict(kappa=0.7, tau=5, time_dist=2, s4avg=3, sensor_delay=2, normalization="none", q_norm="none"),
    dict(kappa=2.0, tau=12, time_dist=1, s4avg=2, sensor_delay=1, normalization="independent_rows", q_norm="l2"),
])
def test_dep_computes_what_its_docstring_says(params):
    params = dict(params, buffer_size=60, bias_rate=0.01, regularization=32)
    rng = np.random.default_rng(0)
    steps, n_env, n = 120, 3, 4
    t = np.arange(steps)[:, None, None]
    sensors = 0.3 + 0.02 * np.sin(0.2 * t + rng.uniform(0, 6, (1, n_env, n))) + 0.002 * rng.normal(size=(steps, n_env, n))
    dep = DEP(n_env, n, with_learning=True, **params)
    ours = np.array([dep.step(s) for s in sensors])
    for e in range(n_env):
        np.testing.assert_allclose(ours[:, e], reference_dep(sensors[:, e], params), rtol=1e-9, atol=1e-9)
    assert np.abs(ours[-50:]).max() > 0.01  # the controller did act


# ---------------------------------------------------------------------------------------- upstream's equations
REAL = ("musclebench/MyoLegsWalk-v0", "musclebench/OstrichRun-v0")


def dep_params(env_id: str, **changes) -> dict:
    """The DEP keyword arguments of ``deprl``'s resolved config on ``env_id``."""
    c = load_config("deprl", env_id)
    params = dict(kappa=c.dep_kappa, tau=c.dep_tau, time_dist=c.dep_time_dist, buffer_size=c.dep_buffer_size,
                  bias_rate=c.dep_bias_rate, s4avg=c.dep_s4avg, sensor_delay=c.dep_sensor_delay,
                  regularization=c.dep_regularization, normalization=c.dep_normalization, q_norm=c.dep_q_norm,
                  with_learning=c.dep_with_learning)
    return {**params, **changes}


def upstream_loop(lengths: np.ndarray, p: dict) -> np.ndarray:
    """DEP as the deprl package (0.3.2) defines it, written from its equations, for ONE env's raw
    muscle lengths (steps, n); returns the excitations (steps, n). Not this project's code: a
    history of (smoothed sensors, action) pairs, newest last, read backwards as upstream reads its
    buffer, and the normalization through the linear response R = C M^T.

    * input: upstream's wrapper scales each length by the extremes seen so far, starting from
      max 0 and min 100: x = 2 ((l - min) / (max - min + 0.1) - 0.5);
    * smoothing: xs = x at the first step, else xs += (x - xs) / s4avg when s4avg > 1, else x;
    * learning, when the history holds more than 2 + time_dist entries: C = sum over
      s = 2 .. min(t - time_dist, tau) - 1 of (M chi_s) v_s^T with chi_s = xs[-s] - xs[-s-1],
      v_s = xs[-s-time_dist] - xs[-s-1-time_dist], M = -I; factor_k = kappa / (|R_k| + reg);
      C_norm[j, k] = C[j, k] factor_k; the bias h -= clip(bias_rate y_prev, -0.05, 0.05) + 0.001 h
      with y_prev the action stored one entry back;
    * action: q = C_norm xs, q = q / (|q| + reg), y = clip(tanh(kappa q + h), -1, 1).
    """
    assert p["sensor_delay"] == 1 and p["q_norm"] == "l2" and p["normalization"] == "independent"
    kappa, tau, td, reg = p["kappa"], p["tau"], p["time_dist"], 10.0 ** -p["regularization"]
    steps, n = lengths.shape
    M = -np.eye(n)
    high, low = np.zeros(n), np.full(n, 100.0)
    C_norm, h = np.zeros((n, n)), np.zeros(n)
    history: list[list] = []  # [smoothed sensors, action], at most buffer_size entries
    xs = None
    out = np.zeros((steps, n))
    for t in range(steps):
        raw = lengths[t]
        if not np.isnan(raw).any():
            high, low = np.maximum(raw, high), np.minimum(raw, low)
        x = ((raw - low) / (high - low + 0.1) - 0.5) * 2.0
        xs = x.copy() if (t == 0 or p["s4avg"] <= 1) else xs + (x - xs) / p["s4avg"]
        history.append([xs.copy(), None])
        del history[:-p["buffer_size"]]
        if p["with_learning"] and len(history) > 2 + td:
            C = np.zeros((n, n))
            for s_ in range(2, min(t - td, tau)):
                chi = history[-s_][0] - history[-s_ - 1][0]
                v = history[-s_ - td][0] - history[-s_ - 1 - td][0]
                mu = M @ chi
                C += mu[:, None] * v[None, :]  # C_jk += mu_j v_k
            R = C @ M.T
            factor = kappa / (np.sqrt(np.sum(R ** 2, axis=1)) + reg)  # factor_k from row k of R
            C_norm = C * factor[None, :]  # C_norm_jk = C_jk factor_k
            y_prev = history[-2][1]
            h = h - (np.clip(y_prev * p["bias_rate"], -0.05, 0.05) + h * 0.001)
        q = C_norm @ xs
        q = q / (np.sqrt(np.sum(q ** 2)) + reg)
        y = np.clip(np.tanh(q * kappa + h), -1.0, 1.0)
        history[-1][1] = y
        out[t] = y
    return out


def recorded_lengths(env_id: str, steps: int, n_env: int = 2) -> np.ndarray:
    """Muscle-length frames (steps, n_env, n) of ``n_env`` real envs (seeds 0, 1...) driven in a
    closed loop by this project's DEP with the env's default parameters; episodes that end are
    reset and go on (the controller is not reset, as in training)."""
    envs = [gym.make(env_id) for _ in range(n_env)]
    try:
        block = envs[0].unwrapped.observation_layout.slices["muscle_length"]
        observations = [env.reset(seed=seed)[0] for seed, env in enumerate(envs)]
        dep = DEP(n_env, block.stop - block.start, **dep_params(env_id))
        frames = []
        for _ in range(steps):
            lengths = np.stack([o[block] for o in observations]).astype(np.float64)
            frames.append(lengths)
            excitation = dep.step(lengths)
            for e, env in enumerate(envs):
                observation, _, terminated, truncated, _ = env.step(excitation[e].astype(np.float32))
                observations[e] = env.reset()[0] if terminated or truncated else observation
        return np.array(frames)
    finally:
        for env in envs:
            env.close()


@functools.lru_cache(maxsize=None)
def frames_of(env_id: str) -> np.ndarray:
    return recorded_lengths(env_id, 300)


@pytest.mark.parametrize("env_id", REAL)
def test_default_normalization_reproduces_upstream_on_recorded_frames(env_id, shared_assets):
    """Fed the same 300 recorded frames of a real body, the controller with the env's default
    parameters computes upstream's excitations; the row reading of "Independent" does not."""
    lengths = frames_of(env_id)
    steps, n_env, n = lengths.shape
    params = dep_params(env_id)
    assert params["normalization"] == "independent"
    dep = DEP(n_env, n, **params)
    ours = np.array([dep.step(f) for f in lengths])
    for e in range(n_env):
        expected = upstream_loop(lengths[:, e], params)
        np.testing.assert_allclose(ours[:, e], expected, rtol=0, atol=1e-7, err_msg=f"{env_id} env {e}")
    learning = slice(params["time_dist"] + 3, None)  # from the first step with a learned C
    assert ours[learning].std() > 0.1  # the frames exercise the controller
    rows = DEP(n_env, n, **{**params, "normalization": "independent_rows"})
    by_rows = np.array([rows.step(f) for f in lengths])
    differs = np.abs(by_rows[learning] - ours[learning]) > 1e-3
    print(f"{env_id}: the row normalization differs from upstream's on {differs.mean():.1%} of excitations")
    assert differs.mean() > 0.02, f"row normalization differs on only {differs.mean():.1%} of excitations"


def test_dep_state_is_plain_arrays_and_restores_exactly():
    rng = np.random.default_rng(1)
    params = dict(kappa=5.0, tau=10, time_dist=3, buffer_size=20, bias_rate=0.01, s4avg=2, sensor_delay=2,
                  regularization=32)
    a, b = DEP(2, 3, **params), DEP(2, 3, **params)
    for _ in range(30):
        a.step(rng.uniform(0.2, 0.3, (2, 3)))
    state = a.state()
    assert all(isinstance(v, (int, np.ndarray)) for v in state.values())
    b.load_state(state)
    np.testing.assert_array_equal(a.C_norm, b.C_norm)
    for _ in range(20):
        s = rng.uniform(0.2, 0.3, (2, 3))
        np.testing.assert_array_equal(a.step(s), b.step(s))
    with pytest.raises(ValueError, match="buffer_size"):
        DEP(2, 3, **{**params, "buffer_size": 12})
    with pytest.raises(ValueError, match="normalization"):
        DEP(2, 3, **params, normalization="rows")


# ---------------------------------------------------------------------------------------- the intervention schedule
def test_schedule_follows_probability_and_length():
    p, length, n_env, steps = 0.02, 5, 50, 4000
    schedule = InterventionSchedule(n_env, p, length, dep_free_every=0, seed=3)
    schedule.new_episodes(np.ones(n_env, bool))
    masks = np.array([schedule.step() for _ in range(steps)])
    # each cycle: a geometric number of policy steps (mean (1 - p) / p), then `length` DEP steps
    expected = p * length / (p * length + 1 - p)
    starts = masks.size / (length + (1 - p) / p)
    assert abs(masks.mean() - expected) < 4 * expected / np.sqrt(starts)
    for e in range(n_env):  # back-to-back interventions merge into runs of whole multiples
        assert all(r % length == 0 for r in runs_of(masks[:, e]))
    assert not InterventionSchedule(n_env, 0.0, length, 0, seed=3).step().any()
    always = InterventionSchedule(n_env, 1.0, length, 0, seed=3)
    assert all(always.step().all() for _ in range(50))
    assert InterventionSchedule(n_env, 0.0, length, 0, seed=3).step(force=True).all()


def test_schedule_starts_nothing_in_dep_free_episodes():
    schedule = InterventionSchedule(4, 1.0, 3, dep_free_every=3, seed=0)
    schedule.new_episodes(np.ones(4, bool))  # episode 0 of every env: DEP-free
    assert not any(schedule.step().any() for _ in range(10))
    schedule.new_episodes(np.array([True, True, False, False]))  # envs 0, 1 in episode 1
    assert schedule.step().tolist() == [True, True, False, False]
    schedule.remaining[:2] = 2  # envs 0 and 1 are intervening
    schedule.new_episodes(np.array([True, False, False, False]))  # env 0 reaches episode 2, then 3
    schedule.new_episodes(np.array([True, False, False, False]))
    assert schedule.step().tolist() == [True, True, False, False]  # a running intervention finishes
    assert schedule.step().tolist() == [True, True, False, False]
    assert schedule.step().tolist() == [False, True, False, False]


# ---------------------------------------------------------------------------------------- DEP alone on the real bodies
# The bodies' fall checks off: an episode runs to its time limit, so that a body DEP does not move
# comes to rest instead of falling and being reset (which moves the joints by itself).
NO_FALLS = {"musclebench/MyoLegsWalk-v0": dict(min_height=-np.inf, min_height_above_feet=-np.inf, max_rotation=np.inf),
            "musclebench/OstrichRun-v0": dict(min_head_height=-np.inf, min_pelvis_height=-np.inf,
                                              torso_angle_range=(-np.inf, np.inf))}


def dep_rollout(env_id: str, steps: int, **changes) -> dict[str, np.ndarray]:
    """DEP alone (the env's default parameters, with ``changes``) drives one real env, its fall
    checks off, for ``steps`` steps (an episode that ends is reset, the controller goes on).
    Per quarter of the rollout: ``joint_rms``, the RMS of the hinge joints' velocities (rad/s), and
    ``length_sd``, the median over muscles of the muscle length's SD (m); ``excitations`` (steps, n)."""
    import mujoco

    env = gym.make(env_id, **NO_FALLS[env_id])
    try:
        model, data = env.unwrapped.model, env.unwrapped.data
        hinges = [j for j in range(model.njnt) if int(model.jnt_type[j]) == int(mujoco.mjtJoint.mjJNT_HINGE)]
        dofs = np.array([model.jnt_dofadr[j] for j in hinges], dtype=np.int64)
        block = env.unwrapped.observation_layout.slices["muscle_length"]
        dep = DEP(1, block.stop - block.start, **dep_params(env_id, **changes))
        observation, _ = env.reset(seed=0)
        velocities, lengths, excitations = [], [], []
        for _ in range(steps):
            excitation = dep.step(observation[block][None])[0]
            observation, _, terminated, truncated, _ = env.step(excitation.astype(np.float32))
            velocities.append(data.qvel[dofs].copy())
            lengths.append(observation[block].copy())
            excitations.append(excitation)
            if terminated or truncated:
                observation, _ = env.reset()
    finally:
        env.close()
    return {"joint_rms": np.array([np.sqrt((q ** 2).mean()) for q in np.array_split(np.array(velocities), 4)]),
            "length_sd": np.array([np.median(q.std(axis=0)) for q in np.array_split(np.array(lengths), 4)]),
            "excitations": np.array(excitations)}


@pytest.mark.parametrize("env_id", REAL)
def test_dep_alone_keeps_the_joints_of_a_real_body_moving(env_id, shared_assets):
    """DEP-only rollouts of 1,000 steps with the default parameters, falls not ending episodes:
    in every quarter the hinge joints move (RMS velocity above 1 rad/s) and the muscles change
    length (median SD above 5 mm), at least ten times more than the body moves by itself, under
    DEP without learning (C = 0: one constant excitation), once it has come to rest; and the
    excitations vary and oscillate smoothly (mean lag-1 autocorrelation >= 0.6) to the end."""
    moving = dep_rollout(env_id, 1000)
    still = dep_rollout(env_id, 1000, with_learning=False)
    print(f"{env_id}: hinge velocity RMS per quarter {np.round(moving['joint_rms'], 3)} rad/s, without "
          f"learning {np.round(still['joint_rms'], 3)}; muscle length SD {np.round(1e3 * moving['length_sd'], 1)} mm, "
          f"without learning {np.round(1e3 * still['length_sd'], 2)}")
    assert np.all(still["excitations"] == still["excitations"][0])
    assert moving["joint_rms"].min() > max(1.0, 10 * still["joint_rms"][-1])
    assert moving["length_sd"].min() > max(0.005, 10 * still["length_sd"][-1])
    late = moving["excitations"][500:]
    assert late.std(axis=0).mean() >= 0.05
    assert benchmark_scripts.load("deprl_prefill").action_stats(late[:, None, :])["lag1"] >= 0.6
