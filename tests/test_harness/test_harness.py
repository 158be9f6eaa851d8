"""The evaluation harness (``python -m agents.evaluate``): protocol, outputs, errors, Ray.

The tests drive the harness with the contract agent of ``tests/harness_sources.py``
(:class:`LinearRandomSearch`), so that the harness's own behaviour (chunks, checkpoints, resume,
failures) is checked in seconds; ``test_harness_resume.py`` checks the resume the same way, and
``tests/test_harness/test_harness_agents.py`` runs the real agents. The ``reference_run`` fixture
is in this folder's ``conftest.py``.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import gymnasium
import numpy as np
import pytest
import yaml

import harness_sources
from harness_sources import ENV, LinearRandomSearch, LinearSource, curves, spec
from musclebench import leaderboard

from harness import cli as evaluate
from harness import run
from harness.spec import RUN_FILE, HarnessError, Layout, first_line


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


def test_evaluation_is_the_deterministic_policy_on_fixed_seeds(reference_run):
    """Re-evaluating the saved final policy on seed 10_000 gives the recorded final return."""
    out, _ = reference_run
    agent = LinearRandomSearch.load_checkpoint(Layout(out).seed_dir("linear", ENV, 1) / "checkpoint")
    from harness import evaluate_policy

    returns, lengths = evaluate_policy(agent, ENV, [10_000])
    assert returns == curves(out)[1][-1]["returns"]
    assert lengths[0] >= 1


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
        plot_out_folder(tmp_path / "out", ENV, LinearSource())
    finally:
        plt.Axes.plot = original
    assert sorted(calls) == ["linear (2 seeds)", "other (2 seeds)"]


def test_video_of_the_final_policy_or_a_clear_skip(reference_run, tmp_path, capsys):
    import shutil

    from harness.runner import record_video

    out, _ = reference_run
    shutil.copytree(out, tmp_path / "out")
    path = record_video(spec(tmp_path / "out"), ENV, LinearSource(), max_steps=20)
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
    ray.cloudpickle.register_pickle_by_value(harness_sources)
    reference, _ = reference_run
    report = run(spec(tmp_path, backend="ray", seeds=(0, 1, 7)), LinearSource(fail_seed=7))
    assert [(f.env_id, f.seed) for f in report.failures] == [(ENV, 7)]
    assert "simulated failure of seed 7" in report.failures[0].error
    # the other tasks finished; their curves equal the local backend's
    assert curves(tmp_path) == curves(reference)
    assert not Layout(tmp_path).result("linear", ENV).exists()


# ------------------------------------------------------------------- the agent source


class _CountingSource(LinearSource):
    """LinearSource naming a variant and a paper budget, counting how often the harness asks."""

    def __init__(self):
        super().__init__()
        self.asked: dict[str, int] = {}

    def _ask(self, call):
        self.asked[call] = self.asked.get(call, 0) + 1

    def budget_overrides(self, name, env_id, steps, overrides):
        self._ask("budget_overrides")
        return super().budget_overrides(name, env_id, steps, overrides)

    def variant(self, name, env_id, overrides):
        self._ask("variant")
        return "linear[noise=0.1]" if overrides.get("noise") == 0.1 else None

    def paper_budget(self, name, env_id):
        self._ask("paper_budget")
        return 1_000

    def config(self, name, env_id, overrides, n_envs):
        self._ask("config")
        return super().config(name, env_id, overrides, n_envs)


def test_a_source_gets_the_documented_defaults_and_must_name_make_and_load():
    from harness.sources import AgentSource

    source = LinearSource()
    assert source.budget_overrides("linear", ENV, 100, {"noise": 0.1}) == {"total_timesteps": 100, "noise": 0.1}
    assert source.paper_budget("linear", ENV) is None and source.variant("linear", ENV, {}) is None
    assert source.check_overrides("linear", ENV, {"anything": 1}) is None
    assert source.runtime_facts() == {} and source.training_mode("linear", object()) == {}

    class Incomplete(AgentSource):
        def names(self):
            return ("x",)

    with pytest.raises(TypeError, match="load"):
        Incomplete()


def test_a_source_that_is_no_agent_source_is_refused_before_anything_runs(tmp_path):
    class DuckTyped:  # the calls of a source, without the base class and its defaults
        names, make, load = LinearSource.names, LinearSource.make, LinearSource.load

    with pytest.raises(TypeError, match="must subclass harness.sources.AgentSource"):
        run(spec(tmp_path / "out"), DuckTyped())
    assert not (tmp_path / "out").exists()


def test_the_config_is_resolved_once_per_env_and_recorded_in_run_json(tmp_path):
    source = _CountingSource()
    report = run(spec(tmp_path, seeds=(0, 1, 2), config_overrides={"noise": 0.1}), source)
    assert report.ok, report.failures
    # once for the run, not once per seed or again for the entry; the paper budget once more for
    # the figure's title, which names the longest run of any agent in the folder
    assert source.asked == {"budget_overrides": 1, "variant": 1, "paper_budget": 2, "config": 1}
    entry = report.entries[ENV]
    assert entry["variant"] == "linear[noise=0.1]"
    assert entry["agent_config"] == {"step_size": 0.05, "noise": 0.1, "rollout_steps": 40, "n_envs": 1,
                                     "total_timesteps": 100}
    assert report.resolved[ENV].paper_budget == 1_000
    manifest = json.loads((Layout(tmp_path).run_dir("linear", ENV) / RUN_FILE).read_text())
    assert manifest["resolved"] == {"overrides": {"total_timesteps": 100, "noise": 0.1},
                                    "variant": "linear[noise=0.1]", "paper_budget": 1_000,
                                    "config": entry["agent_config"], "config_hash": entry["agent_config_hash"]}
    assert manifest["config_overrides"] == {"noise": 0.1}  # the settings --resume compares, as before


def test_a_run_json_without_the_resolved_record_still_resumes(reference_run, tmp_path):
    """A run folder written before run.json held the resolved config: --resume reads it as it was."""
    import shutil

    out, _ = reference_run
    shutil.copytree(out, tmp_path / "out")
    manifest = Layout(tmp_path / "out").run_dir("linear", ENV) / RUN_FILE
    older = json.loads(manifest.read_text())
    older.pop("resolved")
    manifest.write_text(json.dumps(older))
    report = run(spec(tmp_path / "out", resume=True), LinearSource())
    assert report.ok and report.entries[ENV]["final_returns"] == yaml.safe_load(
        Layout(out).result("linear", ENV).read_text())["final_returns"]


def test_a_set_the_source_refuses_is_one_line_before_anything_runs(tmp_path, capsys):
    class Refusing(LinearSource):
        def check_overrides(self, name, env_id, overrides):
            return f"unknown config keys for agent {name!r}: {sorted(overrides)}"

    out = tmp_path / "out"
    assert evaluate.main(["linear", "--out", str(out), "--set", "nope=1", "--no-progress"], source=Refusing()) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["error: --set: unknown config keys for agent 'linear': ['nope']; nothing was run or written"]
    assert not out.exists()


def test_a_seed_whose_agent_has_another_config_than_the_source_reported_fails_in_one_line(tmp_path):
    class Misreporting(LinearSource):
        def config(self, name, env_id, overrides, n_envs):
            config, _ = super().config(name, env_id, overrides, n_envs)
            return config, "0" * 12

    report = run(spec(tmp_path / "out", seeds=(0,)), Misreporting())
    assert not report.ok
    (failure,) = report.failures
    assert "config hash" in str(failure) and "0" * 12 in str(failure) and "\n" not in str(failure).strip()


def test_a_source_without_a_config_answer_records_none_and_runs(tmp_path):
    class Silent(LinearSource):
        def config(self, name, env_id, overrides, n_envs):
            return None

    report = run(spec(tmp_path / "out", seeds=(0,)), Silent())
    assert report.ok and report.resolved[ENV].config is None and report.resolved[ENV].config_hash is None



def test_a_gif_over_its_budget_drops_every_other_frame_until_it_fits(tmp_path, monkeypatch):
    """Frames whose every pixel changes (a camera that follows a walker) do not compress: the clip
    keeps its length in time with fewer frames, under GIF_BUDGET."""
    import imageio.v3 as iio
    import numpy as np
    from PIL import Image

    from harness import runner
    from harness.spec import Layout

    monkeypatch.setattr(iio, "imwrite", lambda *a, **k: (_ for _ in ()).throw(RuntimeError("no mp4 plugin")))
    frames = np.random.default_rng(0).integers(0, 256, size=(40, 120, 160, 3), dtype=np.uint8)
    monkeypatch.setattr(runner, "GIF_BUDGET", 300_000)
    gif = runner._write_frames(Layout(tmp_path), "sac", "musclebench/MyoLegsWalk-v0", list(frames), fps=50)
    assert gif.suffix == ".gif" and gif.stat().st_size <= 300_000
    with Image.open(gif) as clip:
        kept = clip.n_frames
        assert kept < 40 and kept * clip.info["duration"] == pytest.approx(40 * 20, rel=0.05)


def test_a_config_refusal_without_a_message_is_still_one_line_naming_its_type(tmp_path):
    """A config builder that raises a bare ValueError() gets its one-line --set error (it used
    to fail on the empty message's missing first line) and nothing is written."""

    class _BareRefusal(LinearSource):
        def config(self, agent, env_id, overrides, n_envs):
            raise ValueError()

    with pytest.raises(HarnessError, match=r"^--set: ValueError; nothing was run or written$"):
        run(spec(tmp_path / "out"), _BareRefusal())
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").rglob(RUN_FILE))
    assert first_line("\n  first \nsecond") == "first" and first_line("", "fallback") == "fallback"
