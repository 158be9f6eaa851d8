"""harness.reference.rerun: seed 0 of an entry re-run to its first evaluation points."""
from __future__ import annotations

import copy
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from harness.reference import rerun as check
from musclebench import leaderboard

REPO_ROOT = Path(__file__).resolve().parents[2]
ENV = "musclebench/MyoHandReorient100-v0"


def _entry(per_seed_by_step, seeds=(0, 1, 2)):
    curve = [{"step": step, "mean": sum(v) / len(v), "std": 0.0, "per_seed": list(v)} for step, v in per_seed_by_step]
    return {"seeds": list(seeds), "curve": curve, "agent": "sac", "env": ENV, "steps": curve[-1]["step"],
            "protocol": {"eval_every": 100, "eval_episodes": 2, "n_envs": 2}}


def test_the_command_is_the_entrys_run_and_the_compared_points_end_at_the_last(tmp_path):
    entry = _entry([(0, [1.0, 2.0, 3.0]), (100, [4.0, 5.0, 6.0]), (200, [7.0, 8.0, 9.0])])
    argv, steps = check.rerun_command(entry, 2, tmp_path, {"total_timesteps": 1_000_000, "net_arch": [64, 64]})
    assert steps == [0, 100]
    options = dict(zip(argv[4::2], argv[5::2]))
    assert argv[1:4] == ["-m", "agents.evaluate", "sac"] and options["--steps"] == "200"  # the entry's budget
    assert options["--seed-list"] == "0" and options["--n-envs"] == "2" and options["--eval-every"] == "100"
    assert [argv[i + 1] for i, a in enumerate(argv) if a == "--set"] == ["total_timesteps=1000000",
                                                                        "net_arch=[64, 64]"]
    with pytest.raises(check.RequestError, match="--points must be 1..3"):
        check.rerun_command(entry, 4, tmp_path, {})
    # SAR's play phase no longer sets how far the check goes: the run is stopped at the point
    argv, steps = check.rerun_command(entry, 1, tmp_path, {"play_timesteps": 150, "total_timesteps": 150})
    assert dict(zip(argv[4::2], argv[5::2]))["--steps"] == "200" and steps == [0]


def _fake_run(tmp_path, points, then="sleep"):
    """A stand-in for the harness: writes seed 0's progress.json one point at a time (each
    replaced atomically, as the harness does), then sleeps, exits 3 or writes a result entry."""
    progress = tmp_path / "out" / "runs" / "sac" / "MyoHandReorient100" / "seed_0" / "progress.json"
    program = f"""
import json, os, sys, time, pathlib
path = pathlib.Path({str(progress)!r}); path.parent.mkdir(parents=True, exist_ok=True)
curve = []
for step, returns in {points!r}:
    curve.append({{"step": step, "returns": returns}})
    tmp = path.with_suffix(".tmp"); tmp.write_text(json.dumps({{"curve": curve, "agent_config_hash": "abc",
                                                               "hardware": {{"cpu": "test CPU"}},
                                                               "code": {{"git_commit": "c" * 40}}}}))
    os.replace(tmp, path); time.sleep(0.2)
if {then!r} == "sleep":
    time.sleep(600)
elif {then!r} == "fail":
    sys.exit(3)
"""
    return [sys.executable, "-c", program]


def test_the_rerun_is_stopped_once_the_last_compared_point_is_written(tmp_path):
    command = _fake_run(tmp_path, [(0, [1.0, 2.0]), (100, [3.0, 4.0]), (200, [5.0, 6.0])])
    started = time.monotonic()
    record, stopped = check.run_until(command, tmp_path, tmp_path / "out", 100, poll=0.05)
    assert stopped and time.monotonic() - started < 60  # not the fake's 600 s sleep
    assert record["seeds"] == [0] and record["agent_config_hash"] == "abc" and record["git_commit"] == "c" * 40
    assert [p["step"] for p in record["curve"]][:2] == [0, 100]
    assert record["curve"][1]["per_seed"] == [3.5]  # the mean of the episodes' returns, as an entry's
    entry = _entry([(0, [1.5, 9.0]), (100, [3.5, 9.0])])
    assert check.compare(entry, record, [0, 100]) == [(0, 1.5, 1.5), (100, 3.5, 3.5)]


def test_a_rerun_that_ends_before_the_point_is_a_request_error(tmp_path):
    command = _fake_run(tmp_path, [(0, [1.0])], then="fail")
    with pytest.raises(check.RequestError, match=r"the re-run failed \(exit 3\)"):
        check.run_until(command, tmp_path, tmp_path / "out", 100, poll=0.05)
    command = _fake_run(tmp_path, [(0, [1.0])], then="exit")
    with pytest.raises(check.RequestError, match="without a result entry"):
        check.run_until(command, tmp_path, tmp_path / "out", 100, poll=0.05)


def test_a_seed_0_resumed_before_the_compared_points_is_refused_before_anything_runs(tmp_path, capsys):
    entry = _entry([(0, [1.0, 2.0]), (100, [3.0, 4.0]), (200, [5.0, 6.0])], seeds=(1, 0))
    assert check.resume_problem(entry) is None  # an entry that records no resume
    entry["protocol"]["resumed_at"] = [[0], [100, 200]]  # seed 1 at 0; seed 0 at 100 and 200
    assert check.resume_problem(entry, points=2) is None  # seed 0's points to 100 are the uninterrupted run's
    message = check.resume_problem(entry, points=3)
    assert "seed 0 of sac on" in message and "checkpoint at step 100, before step 200" in message
    assert "--train-again MyoHandReorient100/sac/0" in message  # the fix, as a command of the set
    entry["agent_config"] = {"play_timesteps": 150}  # SAR's re-run is stopped at the point too
    assert check.resume_problem(entry, points=2) is None
    # a resume that put back the episodes in progress (checkpoint format 4) is the uninterrupted run
    entry["protocol"]["resumed_exactly"] = [[True], [True, False]]
    assert check.resume_problem(entry, points=3) is None  # seed 0's resume at 100 continued its episodes
    entry["protocol"]["resumed_exactly"] = [[True], [False, True]]
    assert "checkpoint at step 100, before step 200" in check.resume_problem(entry, points=3)
    # the script refuses such an entry at once (exit 2), before it looks for a worktree or runs anything
    full = leaderboard_entry_resumed_at(tmp_path, [[50_000], [0], [0]])
    assert check.main([str(full), "--code", str(tmp_path / "no-such-tree")]) == 2
    error = capsys.readouterr().err
    assert "checkpoint at step 50,000, before step 100,000" in error and "no-such-tree" not in error


def test_an_entry_of_another_cpu_model_is_refused_before_anything_runs_unless_asked(tmp_path, capsys):
    from harness.machine import cpu_model

    entry = {"hardware": {"cpu": "Intel(R) Xeon(R) Processor"}}
    assert check.cpu_problem(entry, here="Intel(R) Xeon(R) Processor") is None
    assert check.cpu_problem({}, here="AMD EPYC") is None  # an entry that names no CPU
    problem = check.cpu_problem(entry, here="AMD EPYC")
    assert problem.startswith("the entry's seeds trained on Intel(R) Xeon(R) Processor, this machine is AMD EPYC: ")
    assert "--other-cpu" in problem and "\n" not in problem
    several = {"hardware": {"cpu": "AMD EPYC", "cpus": ["AMD EPYC", "Intel(R) Xeon(R) Processor"]}}
    assert "AMD EPYC and Intel(R) Xeon(R) Processor" in check.cpu_problem(several, here="AMD EPYC")
    # the script refuses at once (exit 2), before it looks for a worktree; --other-cpu goes on to it
    path = leaderboard_entry_resumed_at(tmp_path, [[], [], []])
    forged = leaderboard.load_yaml(path)
    forged["hardware"] = {"cpu": f"not {cpu_model()}"}
    leaderboard.write_yaml_atomic(path, forged)
    assert check.main([str(path), "--code", str(tmp_path / "no-such-tree")]) == 2
    error = capsys.readouterr().err
    assert f"this machine is {cpu_model()}" in error and "no-such-tree" not in error
    assert check.main([str(path), "--code", str(tmp_path / "no-such-tree"), "--other-cpu"]) == 2
    assert "no-such-tree" in capsys.readouterr().err


def leaderboard_entry_resumed_at(tmp_path, resumed_at):
    """A valid schema-2 entry file whose seeds 0, 1, 2 continued from checkpoints at ``resumed_at``."""
    from leaderboard_helpers import reference_entry

    entry = reference_entry("sac", [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]], [0, 100_000])
    entry["protocol"]["resumed_at"] = resumed_at
    path = tmp_path / "sac__MyoLegsWalk.yaml"
    leaderboard.write_yaml_atomic(path, entry)
    assert leaderboard.validate_entry(entry) == []
    return path


def test_compare_reads_seed_0_wherever_it_is_in_the_entry():
    entry = _entry([(0, [1.0, 2.0]), (100, [3.0, 4.0])], seeds=(5, 0))
    rerun = _entry([(0, [2.0]), (100, [4.5])], seeds=(0,))
    assert check.compare(entry, rerun, [0, 100]) == [(0, 2.0, 2.0), (100, 4.0, 4.5)]


def test_a_checkout_at_another_commit_is_refused_with_the_fix():
    with pytest.raises(check.RequestError) as info:
        check.check_code(REPO_ROOT, "0" * 40)
    message = str(info.value)
    assert "\n" not in message and "git worktree add --detach DIR 000000000000" in message


def _repo_with_history(root: Path) -> dict[str, str]:
    """A git repository whose main line has commits first -> second, and a side commit on first."""
    def git(*args):
        return subprocess.run(["git", "-C", str(root), "-c", "user.name=t", "-c", "user.email=t@t", *args],
                              capture_output=True, text=True, check=True, timeout=60).stdout.strip()

    root.mkdir()
    git("init", "-q")
    commits = {}
    for name in ("first", "second"):
        (root / "f.txt").write_text(name)
        git("add", "f.txt")
        git("commit", "-q", "-m", name)
        commits[name] = git("rev-parse", "HEAD")
    git("checkout", "-q", "-b", "side", commits["first"])
    (root / "f.txt").write_text("side")
    git("commit", "-q", "-am", "side")
    commits["side"] = git("rev-parse", "HEAD")
    git("checkout", "-q", "-")
    return commits


def test_a_later_commit_is_taken_only_with_later_commit_and_only_if_it_descends(tmp_path):
    repo = tmp_path / "repo"
    commits = _repo_with_history(repo)  # checked out at second
    assert check.check_code(repo, commits["second"]) == commits["second"]
    with pytest.raises(check.RequestError, match="--later-commit"):
        check.check_code(repo, commits["first"])  # the entry's commit is older: refused by default
    assert check.check_code(repo, commits["first"], later=True) == commits["second"]
    with pytest.raises(check.RequestError) as info:
        check.check_code(repo, commits["side"], later=True)  # not an ancestor of the checkout
    assert "does not descend from the entry's commit" in str(info.value) and "\n" not in str(info.value)
    (repo / "f.txt").write_text("edited")
    with pytest.raises(check.RequestError, match="uncommitted changes"):
        check.check_code(repo, commits["first"], later=True)


@pytest.mark.slow
def test_a_real_entry_is_reproduced_and_an_altered_one_is_not(tmp_path):
    """A tiny SAC run from a worktree of HEAD, then the check against it: identical; then against
    a copy with seed 0's second score changed: exit 1."""
    try:
        head = subprocess.run(["git", "-C", str(REPO_ROOT), "rev-parse", "HEAD"], capture_output=True, text=True,
                              check=True, timeout=60).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        pytest.skip("not a git checkout")
    tree, out = tmp_path / "tree", tmp_path / "out"
    subprocess.run(["git", "-C", str(REPO_ROOT), "worktree", "add", "--detach", "-q", str(tree), head], check=True,
                   capture_output=True, timeout=120)
    try:
        subprocess.run([sys.executable, "-m", "agents.evaluate", "sac", "--env", ENV, "--steps", "300",
                        "--seed-list", "0,1", "--eval-every", "150", "--eval-episodes", "1", "--n-envs", "2",
                        "--out", str(out), "--no-progress", "--set", "gradient_steps=1", "--set", "batch_size=32"],
                       cwd=tree, env=check.child_env(tree), check=True, capture_output=True, timeout=900)
        result = out / "results" / "sac__MyoHandReorient100.yaml"
        report = tmp_path / "report.txt"
        assert check.main([str(result), "--code", str(tree), "--points", "2", "--report", str(report)]) == 0
        text = report.read_text()
        assert "| 150 |" in text and "| no |" not in text and "every compared point is identical." in text
        altered = copy.deepcopy(leaderboard.load_yaml(result))
        point = altered["curve"][1]  # step 150, not the final point
        point["per_seed"][0] += 1.0
        point["mean"], point["std"] = float(np.mean(point["per_seed"])), float(np.std(point["per_seed"]))
        forged = tmp_path / "forged.yaml"
        leaderboard.write_yaml_atomic(forged, altered)
        assert check.main([str(forged), "--code", str(tree), "--points", "2"]) == 1
    finally:
        subprocess.run(["git", "-C", str(REPO_ROOT), "worktree", "remove", "--force", str(tree)], capture_output=True,
                       timeout=120)
