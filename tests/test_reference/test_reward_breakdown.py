"""harness.reference.breakdown: what a finished result's return is made of, term by term."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import gymnasium
import pytest

from harness.reference import breakdown

REPO_ROOT = Path(__file__).resolve().parents[2]
ENV = "musclebench/MyoHandReorient100-v0"


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """A tiny SAC run through the harness: two seeds, their final checkpoints and the entry."""
    out = tmp_path_factory.mktemp("out")
    subprocess.run([sys.executable, "-m", "agents.evaluate", "sac", "--env", ENV, "--steps", "200",
                    "--seed-list", "0,1", "--eval-every", "200", "--eval-episodes", "3", "--n-envs", "2",
                    "--out", str(out), "--no-progress", "--set", "gradient_steps=1", "--set", "batch_size=32",
                    "--set", "net_arch=[16, 16]"],
                   cwd=REPO_ROOT, check=True, capture_output=True, timeout=900)
    from musclebench import leaderboard

    return out, leaderboard.load_yaml(out / "results" / "sac__MyoHandReorient100.yaml")


def test_the_terms_add_up_to_the_entrys_final_return_of_the_best_seed(finished, tmp_path, capsys):
    out, entry = finished
    assert breakdown.main([str(out), "sac", ENV, "--to", str(tmp_path)]) == 0
    record = json.loads((tmp_path / "sac__MyoHandReorient100.json").read_text())
    assert (out / "reward_breakdown" / "sac__MyoHandReorient100.md").read_text() == \
        (tmp_path / "sac__MyoHandReorient100.md").read_text()
    best = max(range(2), key=lambda i: entry["final_returns"][i])
    assert record["seed"] == entry["seeds"][best] and record["matches_entry"]
    assert record["mean_return"] == pytest.approx(entry["final_returns"][best], rel=1e-9)
    assert [e["eval_seed"] for e in record["episodes"]] == entry["protocol"]["eval_seeds"]
    env = gymnasium.make(ENV)
    weights = {name: weight for name, weight, _ in env.unwrapped.reward_table()}
    env.close()
    assert list(record["terms"]) == list(weights)
    for episode in record["episodes"]:
        assert sum(episode["terms"].values()) == pytest.approx(episode["return"], rel=1e-9, abs=1e-9)
    steps = sum(e["length"] for e in record["episodes"])
    for name, row in record["terms"].items():
        assert row["weight"] == weights[name]
        assert row["per_step"] == pytest.approx(sum(e["terms"][name] for e in record["episodes"]) / steps)
    assert sum(row["share"] for row in record["terms"].values()) == pytest.approx(1.0)
    page = capsys.readouterr().out
    assert "(same: yes)" in page and f"| {next(iter(weights))} |" in page


def test_another_seed_and_the_refusals(finished, tmp_path, capsys):
    out, entry = finished
    assert breakdown.main([str(out), "sac", ENV, "--seed", "1"]) == 0
    assert json.loads((out / "reward_breakdown" / "sac__MyoHandReorient100.json").read_text())["seed"] == 1
    assert breakdown.main([str(out), "sac", ENV, "--seed", "7"]) == 2
    assert "seed 7 is not in sac__MyoHandReorient100.yaml" in capsys.readouterr().err
    assert breakdown.main([str(out), "dynsyn", ENV]) == 2
    assert "the run has not finished" in capsys.readouterr().err


def test_episodes_that_miss_the_entrys_final_return_fail(finished, monkeypatch, capsys):
    """An entry whose recorded final return the played episodes do not give (the env's code
    changed since, or another checkpoint): written, but exit 1 and said."""
    out, _ = finished
    read = breakdown.record_best_seed.finished_result

    def altered(*args):
        env_id, result, entry = read(*args)
        return env_id, result, {**entry, "final_returns": [r + 1.0 for r in entry["final_returns"]]}

    monkeypatch.setattr(breakdown.record_best_seed, "finished_result", altered)
    assert breakdown.main([str(out), "sac", ENV]) == 1
    captured = capsys.readouterr()
    assert "(same: NO" in captured.out and "is not the entry's final return" in captured.err
