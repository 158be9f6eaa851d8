"""harness.reference.publish: a finished result into a (temporary) repository, all or nothing."""
from __future__ import annotations

import json

import pytest

from harness.reference import publish
from leaderboard_helpers import reference_entry
from musclebench import leaderboard

ENV = "musclebench/MyoLegsWalk-v0"
STEPS = [0, 100, 200]


def finished_run(out, agent="sac", scores=((0, 1, 2), (3, 4, 5), (6, 7, 8))):
    """OUT/results and OUT/curves as the harness leaves them after a run."""
    entry = reference_entry(agent, list(scores), STEPS, env=ENV)
    leaderboard.write_yaml_atomic(out / "results" / f"{agent}__MyoLegsWalk.yaml", entry)
    curve = out / "curves" / f"{agent}__MyoLegsWalk.csv"
    curve.parent.mkdir(parents=True, exist_ok=True)
    curve.write_text("step,mean,std,seed_0,seed_1,seed_2\n" +
                     "".join(f"{p['step']},{p['mean']!r},{p['std']!r},{','.join(map(repr, p['per_seed']))}\n"
                             for p in entry["curve"]))
    return entry


@pytest.fixture
def repo(tmp_path):
    root = tmp_path / "repo"
    (root / "leaderboards").mkdir(parents=True)
    (root / "docs").mkdir()
    return root


def board_entries(root):
    path = leaderboard.board_path(ENV, root / "leaderboards")
    return leaderboard.load_yaml(path)["entries"] if path.is_file() else []


def test_publishes_board_files_tables_and_is_safe_to_repeat(tmp_path, repo, capsys):
    out = tmp_path / "out"
    entry = finished_run(out)
    argv = [str(out), "sac", ENV, "--root", str(repo), "--no-rollouts"]
    assert publish.main(argv) == 0
    kept = repo / "docs" / "results" / "reference"
    for sub, name in (("results", "sac__MyoLegsWalk.yaml"), ("curves", "sac__MyoLegsWalk.csv")):
        assert (kept / sub / name).read_bytes() == (out / sub / name).read_bytes()
    [on_board] = board_entries(repo)
    assert leaderboard.entry_identity(on_board) == leaderboard.entry_identity(entry)
    assert on_board["mean"] == entry["mean"]
    assert "sac" in (repo / "docs" / "leaderboards.md").read_text()
    tables = json.loads((repo / "docs" / "results" / "tables.json").read_text())
    [row] = tables["envs"][ENV]
    [chosen] = tables["choice"]  # the set's plan names the agents still to come
    assert chosen["best"]["agent"] == "sac" and chosen["to_come"] == ["dynsyn", "sar", "deprl"]
    assert row["agent"] == "sac" and row["final_per_seed"] == entry["final_returns"]
    assert row["source"] == "docs/results/reference/results/sac__MyoLegsWalk.yaml"  # no machine path
    assert (repo / "docs" / "figures" / "results" / "MyoLegsWalk.png").is_file()
    printed = capsys.readouterr().out
    assert "harness.reference.rerun" in printed and "a" * 12 in printed  # the re-run check, at the entry's commit
    assert "git rm" not in printed
    # again: nothing is submitted twice, nothing refused; seeds carried from another machine
    # (harness.reference.carry) are in the entry now, and their folder is named for removal
    carried = repo / "docs" / "results" / "carried" / ("a" * 12) / "seeds" / "sac" / "MyoLegsWalk"
    carried.mkdir(parents=True)
    (carried.parent / "MyoHandReorient100").mkdir()
    assert publish.main(argv) == 0
    assert len(board_entries(repo)) == 1
    printed = capsys.readouterr().out
    assert "already holds this entry" in printed
    [removal] = [line for line in printed.splitlines() if "git rm -r" in line]
    assert removal.endswith("seeds/sac/MyoLegsWalk")


def test_a_different_kept_result_is_refused_before_anything_is_written(tmp_path, repo, capsys):
    out = tmp_path / "out"
    finished_run(out)
    kept = repo / "docs" / "results" / "reference" / "results" / "sac__MyoLegsWalk.yaml"
    kept.parent.mkdir(parents=True)
    kept.write_text("an older result\n")
    assert publish.main([str(out), "sac", ENV, "--root", str(repo), "--no-rollouts"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "already holds a different result" in err
    assert kept.read_text() == "an older result\n"
    assert board_entries(repo) == [] and not (repo / "docs" / "results" / "tables.md").exists()


def test_an_entry_of_the_same_identity_with_other_scores_is_refused(tmp_path, repo, capsys):
    first, second = tmp_path / "first", tmp_path / "second"
    finished_run(first)
    assert publish.main([str(first), "sac", ENV, "--root", str(repo), "--no-rollouts"]) == 0
    # the same agent, config, budget, seeds and commit, other scores: a second run that is not this one
    finished_run(second, scores=((0, 1, 2), (3, 4, 5), (9, 9, 9)))
    (repo / "docs" / "results" / "reference").rename(tmp_path / "moved")  # only the board stands in its way
    capsys.readouterr()
    assert publish.main([str(second), "sac", ENV, "--root", str(repo), "--no-rollouts"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "identity but other scores" in err
    assert len(board_entries(repo)) == 1 and not (repo / "docs" / "results" / "reference").exists()


@pytest.mark.parametrize("case", ["unfinished", "no curve", "unknown env", "invalid", "another agent"])
def test_bad_requests_get_one_line(tmp_path, repo, capsys, case):
    out = tmp_path / "out"
    finished_run(out)
    agent, env = "sac", ENV
    if case == "unfinished":
        agent = "dynsyn"
    elif case == "no curve":
        (out / "curves" / "sac__MyoLegsWalk.csv").unlink()
    elif case == "unknown env":
        env = "musclebench/NoSuchTask-v0"
    elif case == "invalid":
        path = out / "results" / "sac__MyoLegsWalk.yaml"
        data = leaderboard.load_yaml(path)
        data["mean"] = "high"
        leaderboard.write_yaml_atomic(path, data)
    elif case == "another agent":
        path = out / "results" / "sac__MyoLegsWalk.yaml"
        leaderboard.write_yaml_atomic(path, dict(leaderboard.load_yaml(path), agent="dynsyn"))
    assert publish.main([str(out), agent, env, "--root", str(repo), "--no-rollouts"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1, err
    assert board_entries(repo) == [] and not (repo / "docs" / "results").exists()


def test_an_entry_whose_seed_0_resumed_before_its_checked_points_is_refused(tmp_path, repo, capsys):
    """No re-run reproduces seed 0's points after a resume: publishing it would promise a check
    that must fail. The refusal names the fix; --allow-resumed publishes it all the same."""
    out = tmp_path / "out"
    entry = finished_run(out)
    path = out / "results" / "sac__MyoLegsWalk.yaml"
    leaderboard.write_yaml_atomic(path, dict(entry, protocol={**entry["protocol"], "resumed_at": [[50], [], []]}))
    argv = [str(out), "sac", ENV, "--root", str(repo), "--no-rollouts"]
    assert publish.main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "checkpoint at step 50, before step 100" in err and "--allow-resumed" in err
    assert board_entries(repo) == [] and not (repo / "docs" / "results").exists()
    other = tmp_path / "other"
    (other / "leaderboards").mkdir(parents=True)
    (other / "docs").mkdir()
    assert publish.main([str(out), "sac", ENV, "--root", str(other), "--no-rollouts", "--allow-resumed"]) == 0
    assert len(board_entries(other)) == 1
    # a resume after the checked points (seed 0 at 100, the other seeds anywhere) is no obstacle
    leaderboard.write_yaml_atomic(path, dict(entry, protocol={**entry["protocol"], "resumed_at": [[100], [0], [50]]}))
    assert publish.main(argv) == 0
    assert len(board_entries(repo)) == 1


def test_drop_replay_deletes_every_seeds_replay_last_and_keeps_the_policies(tmp_path, repo, capsys):
    """Step 9: with --drop-replay, after everything else succeeded, each seed's checkpoint keeps
    ``state.pt`` (what the video and the breakdown play) and loses its replay buffer."""
    import shutil

    from agents import toy_task
    from agents.sac import SACAgent
    from harness.spec import CHECKPOINT_DIR, Layout

    out = tmp_path / "out"
    entry = finished_run(out)
    source = tmp_path / "toy"
    agent = SACAgent(toy_task.ENV_ID, seed=0, n_envs=2, config_overrides=dict(
        net_arch=[8], n_workers=0, buffer_size=500, learning_starts=20, torch_threads=1))
    try:
        agent.learn(60)
        agent.save_checkpoint(source)
    finally:
        agent.close()
    roots = [Layout(out).seed_dir("sac", ENV, seed) / CHECKPOINT_DIR for seed in entry["seeds"]]
    for root in roots:
        shutil.copytree(source, root)
    assert publish.main([str(out), "sac", ENV, "--root", str(repo), "--no-rollouts", "--drop-replay"]) == 0
    assert "GiB freed" in capsys.readouterr().out
    for root in roots:
        [step_dir] = list(root.glob("step_*"))
        assert (step_dir / "state.pt").is_file() and not list(step_dir.glob("replay_*"))
    assert len(board_entries(repo)) == 1


def publish_beside_a_page(tmp_path, repo, page_text: str):
    """A finished SAC run published into ``repo``, whose docs/results.md holds ``page_text``; the
    page after publishing, and the run's argv for a second call."""
    out = tmp_path / "out"
    finished_run(out)
    page = repo / "docs" / "results.md"
    page.write_text(page_text)
    argv = [str(out), "sac", ENV, "--root", str(repo), "--no-rollouts"]
    assert publish.main(argv) == 0
    return page, argv


def test_the_results_page_choice_block_is_written_from_the_tables_and_nothing_else(tmp_path, repo):
    page, argv = publish_beside_a_page(
        tmp_path, repo, "# Results\n\nintro\n\n<!-- choice:begin -->\nstale\n<!-- choice:end -->\n\n## Later\n\nkept\n")
    text = page.read_text()
    assert "stale" not in text and text.startswith("# Results\n\nintro\n\n<!-- choice:begin -->\nThe highest final return")
    assert text.endswith("<!-- choice:end -->\n\n## Later\n\nkept\n")
    block = text[text.index("<!-- choice:begin -->"):text.index("<!-- choice:end -->")]
    tables = (repo / "docs" / "results" / "tables.md").read_text()
    rows = [line for line in block.splitlines() if line.startswith("| ")]
    assert rows and all(line in tables.splitlines() for line in rows)
    assert "## MyoLegs-Walk (" not in block  # the envs' own tables stay out
    assert "| MyoLegs-Walk | 200 | sac (dynsyn, sar, deprl to come) |" in block
    before = page.read_text()
    assert publish.main(argv) == 0
    assert page.read_text() == before  # again: the same page


def test_a_results_page_without_the_choice_markers_is_left_alone(tmp_path, repo):
    page, _ = publish_beside_a_page(tmp_path, repo, "# Results\n\nno markers here\n")
    assert page.read_text() == "# Results\n\nno markers here\n"
