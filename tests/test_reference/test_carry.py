"""Finished seeds carried to another machine through the repository (``harness.reference.carry``):
a save writes each finished seed's record and exported policy once, a restore lays them out in a
new out folder, and a resumed run there keeps them as they are, trains only the missing seed and
plays the carried policy to the seed's recorded final returns."""
from __future__ import annotations

import json

import pytest

from harness import RunSpec, run
from harness.machine import code_identity
from harness.protocol import evaluate_policy
from harness.reference import carry
from harness.reference.checkout import RequestError
from harness.reference.runs import STATE_FILE, Run
from harness.sources import AgentSource, RegistrySource
from harness_sources import ENV
from musclebench import leaderboard

RUN = Run(ENV, "sac", 80, 40, 2)  # a reference run of seconds: the set's table is patched to it
OVERRIDES = {"learning_starts": 20, "batch_size": 32, "buffer_size": 1000, "n_workers": 0}


def spec(out, seeds, resume=False):
    return RunSpec(agent="sac", env_ids=(ENV,), steps=RUN.steps, seeds=seeds, eval_every=RUN.eval_every,
                   eval_episodes=RUN.eval_episodes, out=out, n_envs=2, config_overrides=OVERRIDES,
                   progress_bar=False, resume=resume)


def seed_file(out, seed):
    return out / "runs" / "sac" / "MyoLegsWalk" / f"seed_{seed}" / "progress.json"


@pytest.fixture
def two_seeds(tmp_path, monkeypatch, shared_assets):
    """An out folder of the (patched) set whose run has finished seeds 0 and 1 of its three."""
    commit = code_identity()["git_commit"]
    if commit == "unknown":
        pytest.skip("not a git checkout: the carried seeds name the commit that trained them")
    monkeypatch.setattr(carry, "REFERENCE_SET", (RUN,))
    out = tmp_path / "first-machine"
    report = run(spec(out, (0, 1)), RegistrySource())
    assert report.ok, report.failures
    for seed in (0, 1):  # as a set's worktree has them: committed code
        record = json.loads(seed_file(out, seed).read_text())
        record["code"]["git_dirty"] = False
        seed_file(out, seed).write_text(json.dumps(record))
    # as the set's run of seeds 0, 1, 2 stopped during seed 2 leaves it: no entry yet
    run_json = out / "runs" / "sac" / "MyoLegsWalk" / "run.json"
    run_json.write_text(json.dumps({**json.loads(run_json.read_text()), "seeds": [0, 1, 2]}))
    for written in report.result_paths:
        written.unlink()
    (out / STATE_FILE).write_text(json.dumps({"commit": commit, "seeds": [0, 1, 2]}))
    return out, commit, report.entries[ENV]


def test_carried_seeds_resume_on_a_new_machine_as_finished(tmp_path, two_seeds, capsys):
    out, commit, first_entry = two_seeds
    repo = tmp_path / "repo"
    written = carry.save(out, repo)
    carried = repo / commit[:12]
    assert [p.name for p in written] == ["seed_0", "seed_1"]
    for seed in (0, 1):
        folder = carried / "seeds" / "sac" / "MyoLegsWalk" / f"seed_{seed}"
        assert (folder / "progress.json").read_bytes() == seed_file(out, seed).read_bytes()
        [step] = list((folder / "checkpoint").glob("step_*"))
        assert set(p.name for p in step.iterdir()) == {"manifest.json", "state.pt"}  # the policy, no replay
    assert (carried / STATE_FILE).read_bytes() == (out / STATE_FILE).read_bytes()
    assert carry.save(out, repo) == []  # again: nothing new, nothing rewritten
    assert "nothing new to carry" in capsys.readouterr().out

    fresh = tmp_path / "second-machine"
    assert [p.name for p in carry.restore(carried, fresh)] == ["seed_0", "seed_1"]
    assert carry.restore(carried, fresh) == []  # safe to repeat
    report = run(spec(fresh, (0, 1, 2), resume=True), RegistrySource())
    assert report.ok, report.failures
    entry = report.entries[ENV]
    for seed in (0, 1):  # kept as carried: not trained again
        assert seed_file(fresh, seed).read_bytes() == (carried / "seeds" / "sac" / "MyoLegsWalk" / f"seed_{seed}"
                                                       / "progress.json").read_bytes()
        assert entry["final_returns"][seed] == first_entry["final_returns"][seed]
    assert json.loads(seed_file(fresh, 2).read_text())["curve"][-1]["step"] == RUN.steps
    assert entry["seeds"] == [0, 1, 2] and leaderboard.validate_paths(report.result_paths) == []
    # the carried policy plays seed 0's recorded final evaluation, episode for episode
    record = json.loads(seed_file(fresh, 0).read_text())
    played = RegistrySource().load_policy("sac", seed_file(fresh, 0).parent / "checkpoint")
    try:
        returns, lengths = evaluate_policy(played, ENV, spec(fresh, (0,)).eval_seeds)
    finally:
        played.close()
    assert returns == record["curve"][-1]["returns"] and lengths == record["curve"][-1]["lengths"]


def test_what_cannot_be_carried_is_refused_in_one_line(tmp_path, two_seeds):
    out, commit, _ = two_seeds
    repo = tmp_path / "repo"
    carry.save(out, repo)
    changed = json.loads(seed_file(out, 0).read_text())
    changed["wall_seconds"] += 1.0  # the same seed, another record: never replaced silently
    seed_file(out, 0).write_text(json.dumps(changed))
    with pytest.raises(RequestError, match="already holds a different file"):
        carry.save(out, repo)
    changed["code"]["git_commit"] = "0" * 40
    seed_file(out, 0).write_text(json.dumps(changed))
    with pytest.raises(RequestError, match="seed 0 of MyoLegsWalk/sac .* was trained by commit 0000"):
        carry.save(out, tmp_path / "other-repo")
    with pytest.raises(RequestError, match="not the out folder of a reference set"):
        carry.save(tmp_path / "nowhere", repo)

    class NoExport(AgentSource):
        def names(self):
            return ("sac",)

        def make(self, *args, **kwargs):
            raise AssertionError

        def load(self, *args, **kwargs):
            raise AssertionError

    changed["code"]["git_commit"] = commit
    seed_file(out, 0).write_text(json.dumps(changed))
    with pytest.raises(RequestError, match="could not be exported.*cannot export the policy"):
        carry.save(out, tmp_path / "third-repo", source=NoExport())
    assert not list((tmp_path / "third-repo").rglob("seed_*"))  # nothing half-written is left as a seed
    # a restore into an out folder of another commit, or over another record of a seed
    other = tmp_path / "other-out"
    other.mkdir()
    (other / STATE_FILE).write_text(json.dumps({"commit": "1" * 40}))
    with pytest.raises(RequestError, match="restore them into a new --out"):
        carry.restore(repo / commit[:12], other)
    assert carry.main(["restore", str(repo / commit[:12]), "--out", str(out)]) == 2  # seed 0 differs there


@pytest.mark.parametrize("case, match", [
    ("unknown run", "not a run of the reference set"),
    ("before the budget", "ends at step 1500000, before the run's budget 3000000"),
    ("no policy", "holds no checkpoint/"),
    ("unreadable", "does not read as JSON"),
    ("other code", "was trained by commit 1111"),
])
def test_a_carried_seed_that_cannot_be_laid_out_is_refused_before_anything_is_copied(tmp_path, case, match):
    commit = "a" * 40
    carried = tmp_path / "carried" / commit[:12]
    seed = carried / "seeds" / ("nosuchagent" if case == "unknown run" else "deprl") / "LegsWalk" / "seed_0"
    (seed / "checkpoint").mkdir(parents=True)
    (carried / STATE_FILE).write_text(json.dumps({"commit": commit}))
    step = 1_500_000 if case == "before the budget" else 3_000_000
    record = {"curve": [{"step": step, "returns": [1.0]}],
              "code": {"git_commit": "1" * 40 if case == "other code" else commit, "git_dirty": False}}
    (seed / "progress.json").write_text("{" if case == "unreadable" else json.dumps(record))
    if case == "no policy":
        (seed / "checkpoint").rmdir()
    out = tmp_path / "out"
    with pytest.raises(RequestError, match=match):
        carry.restore(carried, out)
    assert not out.exists()
