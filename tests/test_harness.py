"""The evaluation harness (``python -m agents.evaluate``): protocol, outputs, resume, errors, Ray.

Most tests drive the harness with :class:`LinearRandomSearch`, a small but real learner that
satisfies the agent contract (docs/agent_api.md) and resumes exactly, so that the harness's own
behaviour (chunks, checkpoints, resume, failures) is checked in seconds. The end-to-end tests
run the real ``sac``, ``dynsyn`` and ``sar`` agents from ``agents.registry`` on a tiny budget.
"""
from __future__ import annotations

import copy
import hashlib
import json
import os
import sys
from pathlib import Path

import gymnasium
import numpy as np
import pytest
import yaml

import musclebench  # noqa: F401  registers the ids
from musclebench import leaderboard

from harness import cli as evaluate
from harness import HarnessError, RunSpec, run
from harness.protocol import PROGRESS_FILE, Layout

ENV = "musclebench/MyoLegsWalk-v0"


# ----------------------------------------------------------------------- a contract agent


class LinearRandomSearch:
    """Basic random search (antithetic perturbations) on a linear policy of normalized observations.

    Honest about steps: ``learn(k)`` steps the environment exactly ``k`` times. Checkpoints hold
    weights, observation statistics, the step counter and the RNG state, so a resumed run
    reproduces an uninterrupted one bit for bit.
    """

    name = "linear"

    def __init__(self, env_id, *, seed=0, config_overrides=None, n_envs=None, log_dir=None, _state=None):
        self.env_id = env_id
        self.seed = int(seed)
        config = {"step_size": 0.05, "noise": 0.05, "rollout_steps": 40, "n_envs": int(n_envs or 1)}
        config.update(config_overrides or {})
        self.config = config
        self.config_hash = hashlib.sha256(json.dumps(config, sort_keys=True).encode()).hexdigest()[:12]
        self.env = gymnasium.make(env_id)
        obs_size = self.env.observation_space.shape[0]
        act_size = self.env.action_space.shape[0]
        self.rng = np.random.default_rng(seed)
        self.weights = np.zeros((act_size, obs_size))
        self.obs_sum = np.zeros(obs_size)
        self.obs_sq_sum = np.zeros(obs_size)
        self.obs_count = 0
        self._num_timesteps = 0
        if _state is not None:
            self.weights = _state["weights"]
            self.obs_sum, self.obs_sq_sum = _state["obs_sum"], _state["obs_sq_sum"]
            self.obs_count = int(_state["obs_count"])
            self._num_timesteps = int(_state["num_timesteps"])
            self.rng.bit_generator.state = json.loads(str(_state["rng"]))

    @property
    def num_timesteps(self):
        return self._num_timesteps

    def _normalize(self, observation):
        if self.obs_count < 2:
            return np.asarray(observation, dtype=np.float64)
        mean = self.obs_sum / self.obs_count
        std = np.sqrt(np.maximum(self.obs_sq_sum / self.obs_count - mean**2, 1e-8))
        return np.clip((observation - mean) / std, -10, 10)

    def _act(self, weights, observation):
        return np.clip(weights @ self._normalize(observation), -1, 1).astype(np.float32)

    def _rollout(self, weights, seed, target):
        observation, _ = self.env.reset(seed=seed)
        total = 0.0
        for _ in range(self.config["rollout_steps"]):
            if self._num_timesteps >= target:
                break
            observation, reward, terminated, truncated, _ = self.env.step(self._act(weights, observation))
            self._num_timesteps += 1
            self.obs_sum += observation
            self.obs_sq_sum += np.square(observation, dtype=np.float64)
            self.obs_count += 1
            total += reward
            if terminated or truncated:
                break
        return total

    def learn(self, steps, *, on_step=None):
        target = self._num_timesteps + int(steps)
        while self._num_timesteps < target:
            delta = self.rng.standard_normal(self.weights.shape)
            seed = int(self.rng.integers(2**31))
            noise = self.config["noise"]
            plus = self._rollout(self.weights + noise * delta, seed, target)
            minus = self._rollout(self.weights - noise * delta, seed, target)
            self.weights += self.config["step_size"] * (plus - minus) * delta / max(abs(plus) + abs(minus), 1e-8)

    def predict(self, observation, deterministic=True):
        return self._act(self.weights, np.asarray(observation))

    def save_checkpoint(self, directory):
        directory = Path(directory)
        directory.mkdir(parents=True, exist_ok=True)
        tmp = directory / "state.tmp.npz"
        np.savez(tmp, weights=self.weights, obs_sum=self.obs_sum, obs_sq_sum=self.obs_sq_sum,
                 obs_count=self.obs_count, num_timesteps=self._num_timesteps,
                 rng=json.dumps(self.rng.bit_generator.state), config=json.dumps(self.config), seed=self.seed,
                 env_id=self.env_id)
        os.replace(tmp, directory / "state.npz")
        return directory

    @classmethod
    def load_checkpoint(cls, directory):
        with np.load(Path(directory) / "state.npz") as data:
            state = {k: data[k] for k in data.files}
        config = json.loads(str(state["config"]))
        return cls(str(state["env_id"]), seed=int(state["seed"]), config_overrides=config, _state=state)

    def close(self):
        self.env.close()


class LinearSource:
    """An agent source holding the contract agent; ``crash_at``/``fail_seed`` inject faults."""

    def __init__(self, *, crash_at=None, fail_seed=None):
        self.crash_at = crash_at  # (seed, n): KeyboardInterrupt in the n-th learn call of seed
        self.fail_seed = fail_seed

    def names(self):
        return ("linear",)

    def _wrap(self, agent, seed):
        if self.crash_at is not None and self.crash_at[0] == seed:
            learn, calls = agent.learn, [0]

            def crashing_learn(steps, **kwargs):
                calls[0] += 1
                if calls[0] == self.crash_at[1]:
                    raise KeyboardInterrupt("simulated interruption")
                learn(steps, **kwargs)

            agent.learn = crashing_learn
        return agent

    def make(self, name, env_id, *, seed, config_overrides, n_envs, log_dir):
        if seed == self.fail_seed:
            raise RuntimeError(f"simulated failure of seed {seed}")
        return self._wrap(LinearRandomSearch(env_id, seed=seed, config_overrides=config_overrides, n_envs=n_envs), seed)

    def load(self, name, directory):
        agent = LinearRandomSearch.load_checkpoint(directory)
        return self._wrap(agent, agent.seed)


def spec(out, **kwargs):
    values = dict(agent="linear", env_ids=(ENV,), steps=100, seeds=(0, 1), eval_every=50, eval_episodes=1,
                  out=Path(out), n_envs=None, progress_bar=False)
    values.update(kwargs)
    return RunSpec(**values)


def curves(out, agent="linear", env=ENV, seeds=(0, 1)):
    layout = Layout(Path(out))
    return {s: json.loads((layout.seed_dir(agent, env, s) / PROGRESS_FILE).read_text())["curve"] for s in seeds}


@pytest.fixture(scope="module")
def reference_run(tmp_path_factory):
    """An uninterrupted 2-seed run of the contract agent: 100 steps, evaluations at 0, 50, 100."""
    out = tmp_path_factory.mktemp("reference")
    report = run(spec(out), LinearSource())
    assert report.ok, report.failures
    return out, report


# ---------------------------------------------------------------------------- protocol


def test_result_entry_follows_the_protocol_and_validates(reference_run):
    out, report = reference_run
    layout = Layout(out)
    result = layout.result("linear", ENV)
    assert leaderboard.validate_paths([result]) == []
    entry = yaml.safe_load(result.read_text())
    assert entry == report.entries[ENV]
    assert entry["agent"] == "linear" and entry["env"] == ENV and entry["steps"] == 100
    assert entry["seeds"] == [0, 1]
    assert [p["step"] for p in entry["curve"]] == [0, 50, 100]
    assert entry["protocol"]["eval_seeds"] == [10_000]
    # per-seed finals are the last evaluation of each seed's curve; mean/std across seeds
    per_seed = curves(out)
    finals = [float(np.mean(per_seed[s][-1]["returns"])) for s in (0, 1)]
    assert entry["final_returns"] == pytest.approx(finals)
    assert entry["mean"] == pytest.approx(np.mean(finals)) and entry["std"] == pytest.approx(np.std(finals))
    assert entry["steps_per_second"] > 0 and entry["wall_seconds"] > 0
    assert entry["assets"]["myolegs"]["source"] == "myo-sim"
    assert len(entry["assets"]["env_model_sha256"]) == 64
    # The env's configuration (every constructor option, the episode length) and its hash beside the
    # model's: the default here, as gymnasium.make(ENV) builds it.
    from musclebench.envs.base import config_sha256, default_task_config, task_config

    assert entry["env_config"] == task_config(gymnasium.make(ENV)) == default_task_config(ENV)
    assert entry["assets"]["env_config_sha256"] == config_sha256(entry["env_config"])
    assert leaderboard.env_config_status(entry) == ("default", None)
    # The harness passes the run budget as the training length (learning-rate schedule, buffer cap).
    assert entry["agent_config_hash"] == LinearRandomSearch(ENV, seed=0, config_overrides={"total_timesteps": 100}).config_hash
    csv_lines = layout.curve_csv("linear", ENV).read_text().splitlines()
    assert csv_lines[0] == "step,mean,std,seed_0,seed_1" and len(csv_lines) == 4
    assert layout.figure(ENV).stat().st_size > 1000
    assert (layout.seed_dir("linear", ENV, 0) / "checkpoint" / "state.npz").is_file()


def test_entry_keeps_each_seeds_score_and_the_walk_metrics(reference_run):
    """Schema 2: every curve point holds the seeds' scores; the task metrics are the evaluation's."""
    out, report = reference_run
    entry = report.entries[ENV]
    assert entry["schema_version"] == 3
    per_seed = curves(out)
    for i, point in enumerate(entry["curve"]):
        assert point["per_seed"] == [float(np.mean(per_seed[s][i]["returns"])) for s in (0, 1)]
        assert point["metrics"] == {name: [per_seed[s][i]["metrics"][name] for s in (0, 1)]
                                    for name in ("forward_velocity", "distance", "fall_rate")}
    assert entry["curve"][-1]["per_seed"] == entry["final_returns"]
    assert set(entry["task_metrics"]) == {"forward_velocity", "distance", "fall_rate"}
    falls = entry["task_metrics"]["fall_rate"]
    assert falls["per_seed"] == entry["curve"][-1]["metrics"]["fall_rate"]
    assert falls["mean"] == pytest.approx(np.mean(falls["per_seed"]))
    assert "play_steps" not in entry["protocol"]  # no play phase for this agent


def test_task_metrics_are_those_of_the_recorded_episodes(reference_run):
    """Re-running seed 1's final policy reproduces its recorded metrics from the env's info."""
    out, _ = reference_run
    agent = LinearRandomSearch.load_checkpoint(Layout(out).seed_dir("linear", ENV, 1) / "checkpoint")
    from harness.protocol import evaluate_episodes

    env = gymnasium.make(ENV)
    observation, info = env.reset(seed=10_000)
    start, velocities = info["com_forward_position"], []
    while True:
        observation, _, terminated, truncated, info = env.step(agent.predict(observation))
        velocities.append(info["forward_velocity"])
        if terminated or truncated:
            break
    env.close()
    _, _, episodes = evaluate_episodes(agent, ENV, [10_000])
    assert episodes[0] == {"forward_velocity": pytest.approx(np.mean(velocities)),
                           "distance": pytest.approx(info["com_forward_position"] - start),
                           "fall_rate": float(terminated and info["fallen"])}
    assert curves(out)[1][-1]["metrics"] == pytest.approx(episodes[0])


def test_reward_term_sums_add_up_to_each_episode_return(reference_run):
    """The per-term sums of an evaluation are the env's terms, and they add up to the return."""
    out, _ = reference_run
    agent = LinearRandomSearch.load_checkpoint(Layout(out).seed_dir("linear", ENV, 1) / "checkpoint")
    from harness.protocol import evaluate_episodes, evaluate_policy

    terms: list[dict[str, float]] = []
    returns, lengths, _ = evaluate_episodes(agent, ENV, [10_000, 10_001], reward_terms=terms)
    assert (returns, lengths) == evaluate_policy(agent, ENV, [10_000, 10_001])  # the harness's numbers, unchanged
    env = gymnasium.make(ENV)
    names = [term.name for term in env.unwrapped.reward_terms]
    env.close()
    assert [list(t) for t in terms] == [names, names]
    for episode, total in zip(terms, returns):
        assert sum(episode.values()) == pytest.approx(total, rel=1e-9, abs=1e-9)
        assert sum(value != 0.0 for value in episode.values()) >= 2


@pytest.mark.parametrize(
    ("agent", "env", "steps", "overrides", "expected"),
    [
        ("sac", "musclebench/MyoHandReorient100-v0", 1_000_000, {}, {"total_timesteps": 1_000_000}),
        # Table A.3: 1.5e6 + 1.5e6, so half of any budget is the play phase
        ("sar", "musclebench/MyoHandReorient100-v0", 1_000_000, {},
         {"play_timesteps": 500_000, "total_timesteps": 500_000}),
        ("sar", "musclebench/MyoLegsWalk-v0", 1_000_000, {}, {"play_timesteps": 500_000, "total_timesteps": 500_000}),
        ("sar", "musclebench/OstrichRun-v0", 1_000_000, {}, {"play_timesteps": 400_000, "total_timesteps": 600_000}),
        ("sar", "musclebench/LegsWalkFast-v0", 3_000_000, {}, {"play_timesteps": 0, "total_timesteps": 3_000_000}),
        ("sar", "musclebench/MyoLegsWalk-v0", 1000, {"play_timesteps": 100},
         {"play_timesteps": 100, "total_timesteps": 900}),
    ],
)
def test_the_budget_is_the_whole_run_and_sar_plays_its_share(agent, env, steps, overrides, expected):
    from agents.registry import load_config
    from harness.protocol import budget_overrides

    result = budget_overrides(agent, env, steps, overrides)
    assert result == {**expected, **overrides}
    config = load_config(agent, env, result)
    assert getattr(config, "play_timesteps", 0) + config.total_timesteps == steps


def test_a_play_phase_longer_than_the_budget_is_refused_before_anything_runs(tmp_path, capsys):
    argv = ["sar", "--out", str(tmp_path / "out"), "--steps", "100", "--eval-every", "50",
            "--set", "play_timesteps=500", "--no-progress"]
    assert evaluate.main(argv) == 2
    assert "play_timesteps 500 does not fit the budget of 100 steps" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_evaluation_is_the_deterministic_policy_on_fixed_seeds(reference_run):
    """Re-evaluating the saved final policy on seed 10_000 gives the recorded final return."""
    out, _ = reference_run
    agent = LinearRandomSearch.load_checkpoint(Layout(out).seed_dir("linear", ENV, 1) / "checkpoint")
    from harness import evaluate_policy

    returns, lengths = evaluate_policy(agent, ENV, [10_000])
    assert returns == curves(out)[1][-1]["returns"]
    assert lengths[0] >= 1


def test_resume_after_interruption_reproduces_the_uninterrupted_run(reference_run, tmp_path):
    reference, _ = reference_run
    with pytest.raises(KeyboardInterrupt):
        run(spec(tmp_path), LinearSource(crash_at=(0, 2)))  # dies in seed 0's second chunk
    interrupted = json.loads((Layout(tmp_path).seed_dir("linear", ENV, 0) / PROGRESS_FILE).read_text())
    assert [p["step"] for p in interrupted["curve"]] == [0, 50]
    assert not Layout(tmp_path).result("linear", ENV).exists()

    # Without --resume the occupied folder is refused; with it the run continues.
    with pytest.raises(HarnessError, match="--resume"):
        run(spec(tmp_path), LinearSource())
    report = run(spec(tmp_path, resume=True), LinearSource())
    assert report.ok
    assert curves(tmp_path) == curves(reference)
    assert report.entries[ENV]["final_returns"] == yaml.safe_load(
        Layout(reference).result("linear", ENV).read_text())["final_returns"]
    # The entry says where a seed continued from a checkpoint (seed 0 at 50; seed 1 never
    # stopped); the uninterrupted run's entry says nothing of resumes.
    assert report.entries[ENV]["protocol"]["resumed_at"] == [[50], []]
    assert "resumed_at" not in yaml.safe_load(Layout(reference).result("linear", ENV).read_text())["protocol"]
    assert leaderboard.validate_entry(report.entries[ENV]) == []


def test_resume_with_other_settings_is_refused(reference_run):
    out, _ = reference_run
    with pytest.raises(HarnessError, match="eval_episodes"):
        run(spec(out, resume=True, eval_episodes=3), LinearSource())


def test_out_folder_holds_several_agents_in_one_figure(reference_run, tmp_path):
    import shutil

    out, _ = reference_run
    shutil.copytree(out, tmp_path / "out")
    # a second agent's result beside the first: same env, so the figure has two lines
    entry = yaml.safe_load((tmp_path / "out" / "results" / "linear__MyoLegsWalk.yaml").read_text())
    leaderboard.write_yaml_atomic(tmp_path / "out" / "results" / "other__MyoLegsWalk.yaml", dict(entry, agent="other"))
    import matplotlib.pyplot as plt
    from harness.results import plot_out_folder

    calls = []
    original = plt.Axes.plot
    plt.Axes.plot = lambda self, *a, **k: calls.append(k.get("label")) or original(self, *a, **k)
    try:
        plot_out_folder(tmp_path / "out", ENV)
    finally:
        plt.Axes.plot = original
    assert sorted(calls) == ["linear (2 seeds)", "other (2 seeds)"]


def test_video_of_the_final_policy_or_a_clear_skip(reference_run, tmp_path, capsys):
    import shutil

    from harness.runner import record_video

    out, _ = reference_run
    shutil.copytree(out, tmp_path / "out")
    path = record_video(spec(tmp_path / "out", video=True), ENV, LinearSource(), max_steps=20)
    if path is None:  # no offscreen GL here: the message must say what to set
        err = capsys.readouterr().err
        assert "video skipped" in err and "MUJOCO_GL=egl" in err and "MUJOCO_GL=osmesa" in err
    else:
        assert path.suffix in (".mp4", ".gif") and path.stat().st_size > 1000
        import imageio.v3 as iio

        frames = iio.imread(path, index=None)
        assert frames.shape[0] >= 2 and frames.shape[1:3] == (240, 320)


# ------------------------------------------------------------------------------- errors


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["nosuchagent"], "unknown agent 'nosuchagent'; known agents: linear"),
        (["linear", "--env", "musclebench/NoSuchEnv-v0"], "unknown musclebench environment"),
        (["linear", "--steps", "500", "--eval-every", "1000"], "smaller than one evaluation interval"),
        (["linear", "--seed-list", "1,1"], "a seed is listed twice"),
    ],
)
def test_bad_requests_exit_non_zero_and_write_nothing(tmp_path, capsys, argv, message):
    out = tmp_path / "out"
    assert evaluate.main([*argv, "--out", str(out), "--no-progress"], source=LinearSource()) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_the_summary_of_a_smoke_run_points_its_submit_at_a_boards_folder_of_ones_own(tmp_path, capsys):
    code = evaluate.main(["linear", "--out", str(tmp_path), "--steps", "50", "--eval-every", "50",
                          "--seed-list", "0", "--eval-episodes", "1", "--no-progress"], source=LinearSource())
    assert code == 0
    line = next(line for line in capsys.readouterr().out.splitlines() if "result entry" in line)
    assert "50 steps per seed: the shipped boards take 100,000 or more" in line
    assert "python -m musclebench.leaderboard --boards DIR submit FILE" in line
    # and the entry it names is refused by the shipped boards, in one line naming --boards
    problem = leaderboard.short_run_problem(report_entry := leaderboard.load_yaml(Layout(tmp_path).result("linear", ENV)),
                                            "leaderboards/MyoLegsWalk.yaml", "entry 1")
    assert report_entry["steps"] == 50 and "--boards DIR" in str(problem) and "\n" not in str(problem)
    assert "--boards" not in evaluate.submit_hint(leaderboard.MIN_BOARD_STEPS)


def test_out_folder_collision_exits_non_zero_and_overwrites_nothing(reference_run, capsys):
    out, _ = reference_run
    before = {p: p.read_bytes() for p in Path(out).rglob("*") if p.is_file()}
    code = evaluate.main(["linear", "--out", str(out), "--steps", "100", "--eval-every", "50",
                          "--seeds", "2", "--eval-episodes", "1", "--no-progress"], source=LinearSource())
    assert code == 2
    assert "already holds results of linear" in capsys.readouterr().err
    assert {p: p.read_bytes() for p in Path(out).rglob("*") if p.is_file()} == before


def test_a_failed_seed_is_reported_and_the_others_kept(tmp_path, capsys):
    code = evaluate.main(["linear", "--out", str(tmp_path), "--steps", "50", "--eval-every", "50",
                          "--seed-list", "0,3", "--eval-episodes", "1", "--no-progress"],
                         source=LinearSource(fail_seed=3))
    assert code == 1
    err = capsys.readouterr().err
    assert "seed 3 on musclebench/MyoLegsWalk-v0 failed: RuntimeError: simulated failure of seed 3" in err
    assert curves(tmp_path, seeds=(0,))[0][-1]["step"] == 50  # seed 0 finished and is kept
    assert not Layout(tmp_path).result("linear", ENV).exists()  # no entry with a missing seed


# ---------------------------------------------------------------------------------- Ray


def test_ray_backend_runs_a_task_per_seed_and_reports_failures(reference_run, tmp_path):
    ray = pytest.importorskip("ray", reason="--backend ray needs ray installed (pip install 'musclebench[ray]')")
    # Ray workers import this test module's classes by value, not from a module path they lack.
    ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])
    reference, _ = reference_run
    report = run(spec(tmp_path, backend="ray", seeds=(0, 1, 7)), LinearSource(fail_seed=7))
    assert [(f.env_id, f.seed) for f in report.failures] == [(ENV, 7)]
    assert "simulated failure of seed 7" in report.failures[0].error
    # the other tasks finished; their curves equal the local backend's
    assert curves(tmp_path) == curves(reference)
    assert not Layout(tmp_path).result("linear", ENV).exists()


# ----------------------------------------------------------------------- the real agents


def _real_agents():
    try:
        from agents import registry
    except ImportError as exc:
        pytest.skip(f"agents.registry is not importable yet: {exc}")
    return registry


# Budgets small enough for a busy 2-core machine: learning_starts below the budget so that
# every agent takes gradient steps, a small replay buffer (allocating the configured 3e6
# transitions alone takes about a minute) and the envs in the test process.
SMALL = ["--set", "learning_starts=20", "--set", "batch_size=32", "--set", "buffer_size=1000",
         "--set", "n_workers=0"]
TINY = {
    "sac": SMALL,
    "dynsyn": SMALL,
    # The budget's first half is SAR's play phase (Table A.3), so the synergies are fitted in the
    # run: from a few rollouts instead of the tutorial's 2,000.
    "sar": [*SMALL, "--set", "preview_episodes=3", "--set", "collection_episodes=6", "--set", "return_percentile=0"],
    # DEP drives the first 20 steps (its prefill, which is 2e5 on the walks), SAC's updates follow.
    "deprl": [*SMALL, "--set", "dep_warmup_steps=20"],
}


@pytest.mark.parametrize("agent", ["sac", "dynsyn", "sar", "deprl"])
def test_real_agent_end_to_end(agent, tmp_path):
    registry = _real_agents()
    assert agent in registry.AGENTS, f"agent {agent!r} is not in agents.registry.AGENTS"
    out = tmp_path / "out"
    argv = [agent, "--out", str(out), "--steps", "80", "--eval-every", "40", "--seeds", "1", "--n-envs", "2",
            "--eval-episodes", "1", "--no-progress", "--set", "checkpoint_interval=16", *TINY[agent]]
    assert evaluate.main(argv) == 0
    # only the harness's own checkpoints, after each evaluation chunk: never a second copy of the run
    seed_dir = Layout(out).seed_dir(agent, ENV, 0)
    assert (seed_dir / "checkpoint").is_dir() and not (seed_dir / "logs" / "checkpoints").exists()
    # a finished seed keeps one checkpoint (three evaluation chunks were saved, checkpoint_keep is 2)
    assert [p.name for p in (seed_dir / "checkpoint").glob("step_*")] == ["step_000000000080"]
    result = Layout(out).result(agent, ENV)
    assert leaderboard.validate_paths([result]) == []
    entry = yaml.safe_load(result.read_text())
    assert [p["step"] for p in entry["curve"]] == [0, 40, 80]
    assert entry["agent_config"]["n_envs"] == 2
    # the training mode in use and the CPU capability behind precision=auto are recorded
    from agents.common.precision import cpu_info, resolve_precision

    assert entry["protocol"]["precision"] == resolve_precision(entry["agent_config"]["precision"])
    assert entry["protocol"]["overlap"] is entry["agent_config"]["overlap"]
    assert entry["protocol"]["sampler_workers"] == 0  # SMALL: n_workers=0, the envs in this process
    assert entry["hardware"]["cpu_bf16_native"] is cpu_info()["bf16_native"]
    assert entry["schema_version"] == 3 and entry["curve"][-1]["per_seed"] == entry["final_returns"]
    assert set(entry["task_metrics"]) == {"forward_velocity", "distance", "fall_rate"}
    if agent == "sar":  # half of the 80 steps played, the curve's second half is the training phase
        assert entry["protocol"]["play_steps"] == 40
        assert entry["agent_config"]["play_timesteps"] == 40 and entry["agent_config"]["total_timesteps"] == 40
        assert leaderboard.entry_series(entry)["steps"] == [40, 80]
    else:
        assert "play_steps" not in entry["protocol"]
    # resume of a finished run rewrites the same entry without training again
    before = copy.deepcopy(entry)
    assert evaluate.main([*argv, "--resume"]) == 0
    after = yaml.safe_load(result.read_text())
    assert after["final_returns"] == before["final_returns"] and after["curve"] == before["curve"]


def test_the_harness_is_deterministic_for_a_real_agent(tmp_path):
    """Same commit, config, seed and machine: two runs of SAC give the same curve, point for point."""
    registry = _real_agents()
    if "sac" not in registry.AGENTS:
        pytest.skip("agent 'sac' is not in agents.registry.AGENTS yet")
    overrides = dict(evaluate._override(v) for v in SMALL[1::2])
    entries = []
    for name in ("first", "second"):
        report = run(RunSpec(agent="sac", env_ids=(ENV,), steps=80, seeds=(3,), eval_every=40, eval_episodes=2,
                             out=tmp_path / name, n_envs=2, config_overrides=overrides, progress_bar=False))
        assert report.ok, report.failures
        entries.append(report.entries[ENV])
    first, second = (curves(tmp_path / n, agent="sac", seeds=(3,))[3] for n in ("first", "second"))
    assert [p["step"] for p in first] == [0, 40, 80]
    assert first == second  # every episode's return and length, and the task metrics, bit for bit
    assert [p["per_seed"] for p in entries[0]["curve"]] == [p["per_seed"] for p in entries[1]["curve"]]
    # training moved the policy: the scores are not all the untrained policy's
    assert len({tuple(p["returns"]) for p in first}) > 1
