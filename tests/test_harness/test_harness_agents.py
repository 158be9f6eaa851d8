"""The harness over the real agents of ``agents.registry``: their budget split, their ``--set``
checks before anything runs, and sac, dynsyn, sar and deprl end to end on a tiny budget.

``agents.registry`` is imported at the top: a registry that fails to import fails these tests,
it never skips them.
"""
from __future__ import annotations

import copy

import pytest
import torch
import yaml

from agents import registry
from harness_sources import ENV, SMALL, curves
from musclebench import leaderboard

from harness import cli as evaluate
from harness import RunSpec, run
from harness.sources import RegistrySource
from harness.spec import Layout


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

    result = RegistrySource().budget_overrides(agent, env, steps, dict(overrides))
    assert result == {**expected, **overrides}
    config = load_config(agent, env, result)
    assert getattr(config, "play_timesteps", 0) + config.total_timesteps == steps


def test_a_play_phase_longer_than_the_budget_is_refused_before_anything_runs(tmp_path, capsys):
    argv = ["sar", "--out", str(tmp_path / "out"), "--steps", "100", "--eval-every", "50",
            "--set", "play_timesteps=500", "--no-progress"]
    assert evaluate.main(argv) == 2
    assert "play_timesteps 500 does not fit the budget of 100 steps" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("device", ["gpu0", "tpu", "cuda:99"])
def test_a_device_torch_cannot_train_on_is_refused_before_anything_runs(tmp_path, capsys, device):
    argv = ["sac", "--out", str(tmp_path / "out"), "--steps", "100", "--eval-every", "50",
            "--set", f"device={device}", "--no-progress"]
    assert evaluate.main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "config key 'device'" in err[0] and repr(device) in err[0], err
    assert "nothing was run or written" in err[0] and "--resume" not in err[0]
    assert not (tmp_path / "out").exists()


def test_the_devices_of_this_machine_pass_the_check():
    from agents.common.agent import device_problem

    assert device_problem("cpu") is None and device_problem("auto") is None
    assert (device_problem("cuda") is None) is torch.cuda.is_available()
    assert registry.agent_class("sac").check_overrides(ENV, {"device": "cpu"}) is None


# Budgets small enough for a busy 2-core machine: learning_starts below the budget so that
# every agent takes gradient steps, a small replay buffer (allocating the configured 3e6
# transitions alone takes about a minute) and the envs in the test process.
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
    overrides = dict(evaluate._override(v) for v in SMALL[1::2])
    entries = []
    for name in ("first", "second"):
        report = run(RunSpec(agent="sac", env_ids=(ENV,), steps=80, seeds=(3,), eval_every=40, eval_episodes=2,
                             out=tmp_path / name, n_envs=2, config_overrides=overrides, progress_bar=False),
                     RegistrySource())
        assert report.ok, report.failures
        entries.append(report.entries[ENV])
    first, second = (curves(tmp_path / n, agent="sac", seeds=(3,))[3] for n in ("first", "second"))
    assert [p["step"] for p in first] == [0, 40, 80]
    assert first == second  # every episode's return and length, and the task metrics, bit for bit
    assert [p["per_seed"] for p in entries[0]["curve"]] == [p["per_seed"] for p in entries[1]["curve"]]
    # training moved the policy: the scores are not all the untrained policy's
    assert len({tuple(p["returns"]) for p in first}) > 1


class _StopsOnce(RegistrySource):
    """The reference agents, with seed 3's second ``learn`` call interrupted once (a session's end)."""

    def __init__(self):
        super().__init__()
        self.stopped = False

    def make(self, name, env_id, **kwargs):
        agent = super().make(name, env_id, **kwargs)
        learn, calls = agent.learn, [0]

        def learn_until_stopped(steps, **learn_kwargs):
            calls[0] += 1
            if calls[0] == 2 and not self.stopped:
                self.stopped = True
                raise KeyboardInterrupt("simulated end of a session")
            return learn(steps, **learn_kwargs)

        agent.learn = learn_until_stopped
        return agent


def test_a_real_agent_resumed_mid_run_gives_the_uninterrupted_curve(tmp_path):
    """Interrupted after its first evaluation chunk and resumed from the checkpoint there: the
    training envs' episodes in progress come back with it (checkpoint format 4), so the curve is
    the uninterrupted run's, point for point, and the entry says the resume was exact."""
    overrides = dict(evaluate._override(v) for v in SMALL[1::2])

    def spec(name, resume=False):
        return RunSpec(agent="sac", env_ids=(ENV,), steps=120, seeds=(3,), eval_every=40, eval_episodes=2,
                       out=tmp_path / name, n_envs=2, config_overrides=overrides, progress_bar=False, resume=resume)

    straight = run(spec("straight"), RegistrySource())
    source = _StopsOnce()
    with pytest.raises(KeyboardInterrupt):
        run(spec("stopped"), source)
    resumed = run(spec("stopped", resume=True), source)
    assert straight.ok and resumed.ok, (straight.failures, resumed.failures)
    assert curves(tmp_path / "stopped", agent="sac", seeds=(3,)) == curves(tmp_path / "straight", agent="sac", seeds=(3,))
    protocol = resumed.entries[ENV]["protocol"]
    assert protocol["resumed_at"] == [[40]] and protocol["resumed_exactly"] == [[True]]
    assert leaderboard.validate_entry(resumed.entries[ENV]) == []
