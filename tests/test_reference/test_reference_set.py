"""harness.reference.set: the set, its commands, resume states, the fixed commit."""
from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from harness.reference import checkout, runs
from harness.reference import set as ref
from musclebench import leaderboard

REPO_ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(autouse=True)
def ample_disk(monkeypatch):
    """The set's tests do not depend on the disk of the machine that runs them."""
    monkeypatch.setattr(ref, "free_bytes", lambda out: 10**15)


def test_the_set_is_the_papers_budgets_with_four_agents():
    table = {(r.env, r.agent): (r.steps, r.eval_every, r.eval_episodes) for r in runs.REFERENCE_SET}
    hand, myolegs, legs, arm = ("musclebench/MyoHandReorient100-v0", "musclebench/MyoLegsWalk-v0",
                                "musclebench/LegsWalk-v0", "musclebench/ArmLocate-v0")
    four = ("sac", "dynsyn", "sar", "deprl")
    assert table == {
        **{(legs, a): (3_000_000, 100_000, 5) for a in four},
        **{(myolegs, a): (3_000_000, 100_000, 5) for a in four},
        **{(arm, a): (3_000_000, 100_000, 10) for a in four},
        (hand, "deprl"): (1_000_000, 50_000, 10),
    }
    assert runs.SEEDS == (0, 1, 2)
    # in the set's order: Legs-Walk, MyoLegs-Walk, Arm-Locate, then DEP-RL on MyoHand
    assert list(dict.fromkeys(r.env for r in runs.REFERENCE_SET)) == [legs, myolegs, arm, hand]


def test_commands_go_through_agents_evaluate_at_the_paper_configuration(tmp_path):
    run = runs.select(["MyoLegsWalk/sar"])[0]
    argv = runs.command(run, tmp_path, "python", resume=True)
    assert argv[:4] == ["python", "-m", "agents.evaluate", "sar"]
    options = dict(zip(argv[4::2], argv[5::2]))
    assert options["--env"] == "musclebench/MyoLegsWalk-v0" and options["--steps"] == "3000000"
    assert options["--seed-list"] == "0,1,2" and options["--n-envs"] == "0"
    assert options["--eval-every"] == "100000" and options["--eval-episodes"] == "5"
    assert "--resume" in argv and "--set" not in argv  # the configs as they are, nothing overridden
    # the commands parse, and --n-envs 0 means the config's envs
    parsed = __import__("agents.evaluate", fromlist=["build_parser"]).build_parser().parse_args(argv[3:])
    assert parsed.n_envs == 0 and parsed.resume and parsed.steps == 3_000_000


def test_only_filters_and_refuses_what_matches_nothing():
    assert [r.name for r in runs.select(["*/sar"])] == ["LegsWalk/sar", "MyoLegsWalk/sar", "ArmLocate/sar"]
    assert [r.name for r in runs.select(["MyoHandReorient100/deprl", "LegsWalk/*"])] == [
        "LegsWalk/sac", "LegsWalk/dynsyn", "LegsWalk/sar", "LegsWalk/deprl", "MyoHandReorient100/deprl"]
    with pytest.raises(checkout.RequestError, match="matches no run"):
        runs.select(["MyoHandReorient100/sar"])
    with pytest.raises(checkout.RequestError, match="ENV/AGENT"):
        runs.select(["sac"])


def test_states_new_started_done(tmp_path):
    run = runs.select(["MyoHandReorient100/deprl"])[0]
    assert runs.status(tmp_path, run) == "new"
    (tmp_path / "runs" / "deprl" / "MyoHandReorient100" / "seed_0").mkdir(parents=True)
    assert runs.status(tmp_path, run) == "started"
    (tmp_path / "runs" / "deprl" / "MyoHandReorient100" / "seed_0" / "progress.json").write_text(
        json.dumps({"curve": [{"step": 50_000, "returns": [1.0, 3.0]}]}))
    assert runs.seed_progress(tmp_path, run)[0] == "seed 0: step 50,000 of 1,000,000 (5 %), return 2.00"
    assert runs.hours_left(tmp_path, run) is None  # no seed has trained: no pace to go by
    (tmp_path / "runs" / "deprl" / "MyoHandReorient100" / "seed_0" / "progress.json").write_text(json.dumps(
        {"curve": [{"step": 0, "returns": [0.0]}, {"step": 50_000, "returns": [1.0, 3.0]}],
         "wall_seconds": 180.0, "trained_steps": 50_000}))
    # 2.95e6 steps left of three seeds at the recorded 180 s per 5e4 steps
    hours, basis = runs.hours_left(tmp_path, run)
    assert hours == pytest.approx(2_950_000 * 180 / 50_000 / 3600) and basis == "at the recorded pace"
    assert runs.progress_line(tmp_path, run).endswith("seed 2: not started; about 3.0 h left at the recorded pace")
    # watched since 5e4 steps less, 60 s ago: this session's pace, 5e4 steps a minute
    import time

    hours, basis = runs.hours_left(tmp_path, run, since=(time.monotonic() - 60.0, 0))
    assert hours == pytest.approx(2_950_000 / 50_000 / 60, rel=0.01) and basis == "at this session's pace"
    # no step since the watch began: the recorded pace again
    assert runs.hours_left(tmp_path, run, since=(time.monotonic() - 60.0, 50_000))[1] == "at the recorded pace"
    result = tmp_path / "results" / "deprl__MyoHandReorient100.yaml"
    leaderboard.write_yaml_atomic(result, {"steps": 20_000, "seeds": [0, 1, 2]})
    assert runs.status(tmp_path, run) == "started"  # another budget's result is not this run's
    leaderboard.write_yaml_atomic(result, {"steps": 1_000_000, "seeds": [0, 1, 2]})
    assert runs.status(tmp_path, run) == "done"


def test_the_selection_line_counts_finished_seeds_and_the_folders_pace(tmp_path):
    chosen = runs.select(["MyoHandReorient100/deprl", "ArmLocate/sac"])
    assert runs.selection_line(tmp_path, chosen) == "the selection: 0 of 6 seeds finished, 12,000,000 steps to go"

    def record(agent, env, seed, step, wall, trained):
        folder = tmp_path / "runs" / agent / env / f"seed_{seed}"
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "progress.json").write_text(json.dumps(
            {"curve": [{"step": step, "returns": [1.0]}], "wall_seconds": wall, "trained_steps": trained}))

    record("deprl", "MyoHandReorient100", 0, 1_000_000, 1_000.0, 1_000_000)  # finished
    record("deprl", "MyoHandReorient100", 1, 500_000, 1_000.0, 500_000)
    record("sac", "LegsWalk", 0, 3_000_000, 1_000.0, 500_000)  # outside the selection: its pace still counts
    # 3,000 s over 2e6 trained steps: 150 s per 1e5; 1.5e6 + 3e6 * 3 steps left
    line = runs.selection_line(tmp_path, chosen)
    assert line.startswith("the selection: 1 of 6 seeds finished, 10,500,000 steps to go, about ")
    assert f"about {10_500_000 * 3_000 / 2_000_000 / 3600:.1f} h" in line and "(150 s per 1e5 steps)" in line


def test_an_out_folder_stays_with_its_commit(tmp_path):
    runs.write_state(tmp_path, "a" * 40)
    runs.check_state(tmp_path, "a" * 40, resume=True)
    with pytest.raises(checkout.RequestError, match="pass --resume"):
        runs.check_state(tmp_path, "a" * 40, resume=False)
    with pytest.raises(checkout.RequestError, match="was started at commit a{40}, this tree is at b{40}"):
        runs.check_state(tmp_path, "b" * 40, resume=True)


def test_dry_run_prints_what_is_left(tmp_path, capsys):
    assert ref.main(["--out", str(tmp_path / "out"), "--dry-run", "--only", "*/dynsyn"]) == 0
    out = capsys.readouterr().out
    assert out.count("-m agents.evaluate dynsyn") == 3 and "# LegsWalk/dynsyn: new" in out
    assert not (tmp_path / "out").exists()


@pytest.mark.skipif(shutil.which("git") is None, reason="needs git")
def test_a_worktree_runs_its_own_code_and_records_its_own_head(tmp_path):
    """The entry's git_commit is the worktree's HEAD: the children import the worktree's code."""
    try:
        head = checkout.git(REPO_ROOT, "rev-parse", "HEAD")
    except (OSError, subprocess.SubprocessError):
        pytest.skip("not a git checkout")
    tree = tmp_path / "tree"
    subprocess.run(["git", "-C", str(REPO_ROOT), "worktree", "add", "--detach", "-q", str(tree), head], check=True,
                   capture_output=True, timeout=120)
    try:
        roots = checkout.imported_roots(tree, sys.executable)
        assert all(Path(p).resolve().is_relative_to(tree.resolve()) for p in roots.values()), roots
        code = "from harness.results import git_state; print(git_state()[0])"
        recorded = subprocess.run([sys.executable, "-c", code], cwd=tree, env=checkout.child_env(tree),
                                  capture_output=True, text=True, timeout=300, check=True).stdout.strip()
        assert recorded == checkout.git(tree, "rev-parse", "HEAD") == head
        assert checkout.source_commit(tree) == head
    finally:
        subprocess.run(["git", "-C", str(REPO_ROOT), "worktree", "remove", "--force", str(tree)], capture_output=True,
                       timeout=120)


# A stand-in for one agents.evaluate run: says it is ready, then waits; its KeyboardInterrupt is
# the harness's interruption (exit 130), any other end is an error the test can see.
_CHILD = """
import pathlib, sys, time
mark = pathlib.Path(sys.argv[1])
mark.write_text("ready")
try:
    time.sleep(120)
    sys.exit(3)
except KeyboardInterrupt:
    mark.write_text("interrupted")
    sys.exit(130)
"""

# The set as ``nohup ... &`` starts it: SIGINT inherited ignored. It imports this checkout's
# code through PYTHONPATH (checkout.child_env), as the set's own runs do.
_DRIVER = """
import signal, sys
signal.signal(signal.SIGINT, signal.SIG_IGN)
import os, pathlib
from harness.reference.set import run_child
sys.exit(run_child([sys.executable, "-c", sys.argv[1], sys.argv[2]], pathlib.Path.cwd(), dict(os.environ)))
"""


@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM"])
def test_a_stop_of_a_background_set_reaches_its_run(tmp_path, sig):
    """``kill -INT`` / ``kill`` of a set started with ``nohup ... &`` interrupts the running seed (exit 130)."""
    import signal
    import time

    mark = tmp_path / "mark"
    driver = subprocess.Popen([sys.executable, "-c", _DRIVER, _CHILD, str(mark)], cwd=REPO_ROOT,
                              env=checkout.child_env(REPO_ROOT))
    try:
        deadline = time.monotonic() + 60
        while not (mark.exists() and mark.read_text() == "ready"):
            assert time.monotonic() < deadline and driver.poll() is None, "the stand-in run never started"
            time.sleep(0.05)
        driver.send_signal(getattr(signal, sig))
        assert driver.wait(timeout=60) == 130
        assert mark.read_text() == "interrupted"  # the run itself saw the stop, not only the script
    finally:
        if driver.poll() is None:
            driver.kill()


@pytest.mark.parametrize(("exit_status", "expected", "runs_started"), [
    (-9, 130, 1),   # a run killed by a signal (SIGKILL: the out-of-memory killer) stops the set
    (130, 130, 1),  # an interrupted run stops it too
    (1, 1, 2),      # a failed seed does not: the next run starts, the set exits 1 at the end
])
def test_the_set_stops_when_its_run_was_killed_and_goes_on_after_a_failed_seed(
        tmp_path, monkeypatch, capsys, exit_status, expected, runs_started):
    started = []

    def stand_in(argv, cwd, env):
        started.append(argv[argv.index("-m") + 2])  # the agent of the run
        return exit_status

    monkeypatch.setattr(ref, "run_child", stand_in)
    monkeypatch.setattr(ref, "source_commit", lambda root, allow_dirty=False: "c" * 40)
    monkeypatch.setattr(ref, "imported_roots", lambda root, python: {"agents": str(ref.ROOT / "agents")})
    code = ref.main(["--out", str(tmp_path / "out"), "--only", "MyoLegsWalk/sac", "--only", "MyoLegsWalk/sar",
                     "--progress-every", "3600"])
    assert code == expected
    assert started == ["sac", "sar"][:runs_started]
    printed = capsys.readouterr()
    if exit_status == -9:
        assert "killed by signal 9 (SIGKILL)" in printed.out and "--resume" in printed.out
    if exit_status == 1:
        assert "2 run(s) failed" in printed.err


def _seed_folder(out, agent, env, seed):
    folder = out / "runs" / agent / env / f"seed_{seed}"
    (folder / "checkpoint").mkdir(parents=True)
    (folder / "progress.json").write_text(json.dumps({"curve": [{"step": 0, "returns": [1.0]}]}))
    return folder


def test_train_again_sets_a_seed_and_the_result_aside_and_trains_it_from_step_0(tmp_path, monkeypatch, capsys):
    out = tmp_path / "out"
    runs.write_state(out, "c" * 40)
    seeds = {k: _seed_folder(out, "sar", "MyoLegsWalk", k) for k in runs.SEEDS}
    result = out / "results" / "sar__MyoLegsWalk.yaml"
    leaderboard.write_yaml_atomic(result, {"steps": 3_000_000, "seeds": [0, 1, 2]})
    curve = out / "curves" / "sar__MyoLegsWalk.csv"
    curve.parent.mkdir(parents=True)
    curve.write_text("step,mean\n")
    started = []

    def stand_in(argv, cwd, env):
        started.append(argv)
        return 0

    monkeypatch.setattr(ref, "run_child", stand_in)
    monkeypatch.setattr(ref, "check_entry", lambda out, run, commit: None)
    monkeypatch.setattr(ref, "source_commit", lambda root, allow_dirty=False: "c" * 40)
    monkeypatch.setattr(ref, "imported_roots", lambda root, python: {"agents": str(ref.ROOT / "agents")})
    argv = ["--out", str(out), "--only", "MyoLegsWalk/sar", "--progress-every", "3600"]
    again = ["--train-again", "MyoLegsWalk/sar/0"]
    assert ref.main([*argv, "--resume", *again, *again]) == 0  # named twice: set aside once
    # seed 0, the result and the curve moved, whole, into one set-aside folder; seeds 1 and 2 kept
    [aside] = (out / "set-aside").iterdir()
    assert sorted(p.name for p in aside.iterdir()) == ["sar__MyoLegsWalk.csv", "sar__MyoLegsWalk.yaml",
                                                       "sar__MyoLegsWalk__seed_0"]
    assert (aside / "sar__MyoLegsWalk__seed_0" / "progress.json").is_file()
    assert not seeds[0].exists() and seeds[1].is_dir() and seeds[2].is_dir()
    assert not result.exists() and not curve.exists()
    [run] = started  # the run resumed: seeds 1 and 2 continue, seed 0 starts anew
    assert "--resume" in run and run[run.index("-m") + 2] == "sar"
    assert "set aside to" in capsys.readouterr().out


@pytest.mark.parametrize(("extra", "message"), [
    (["--train-again", "MyoLegsWalk/sar/0"], "pass --resume too"),
    (["--resume", "--train-again", "MyoLegsWalk/sar/7"], "ENV/AGENT/SEED with a seed of [0, 1, 2]"),
    (["--resume", "--train-again", "MyoHandReorient100/sar/0"], "names no run of the set"),
    (["--resume", "--train-again", "LegsWalk/sac/0"], "which --only leaves out"),
    (["--resume", "--train-again", "MyoLegsWalk/sar/1"], "does not exist; nothing to train again"),
    (["--resume", "--train-again", "MyoLegsWalk/sar/0"], "is held by another process"),
])
def test_train_again_refuses_what_it_cannot_do_and_moves_nothing(tmp_path, monkeypatch, capsys, extra, message):
    out = tmp_path / "out"
    runs.write_state(out, "c" * 40)
    seed_0 = _seed_folder(out, "sar", "MyoLegsWalk", 0)
    monkeypatch.setattr(ref, "run_child", lambda argv, cwd, env: pytest.fail("nothing may run"))
    monkeypatch.setattr(ref, "source_commit", lambda root, allow_dirty=False: "c" * 40)
    argv = ["--out", str(out), "--only", "MyoLegsWalk/sar", *extra]
    if message == "is held by another process":
        from musclebench import fileio

        # a run in progress holds the seed's lock (flock: a second open of the file conflicts,
        # also within one process)
        with fileio.exclusive_lock(seed_0 / ".lock"):
            code = ref.main(argv)
    else:
        code = ref.main(argv)
    assert code == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and message in err and err.count("\n") == 1, err
    assert seed_0.is_dir() and not (out / "set-aside").exists()


def test_a_run_whose_replay_buffers_would_fill_the_disk_is_not_started(tmp_path, monkeypatch, capsys):
    run = next(r for r in runs.REFERENCE_SET if r.env == "musclebench/LegsWalk-v0" and r.agent == "sac")
    # 3e6 steps x (488 observations + 100 actions) float32 and flags, with the margin: 6.6-7 GiB a seed
    assert 6.6 * 2**30 < runs.replay_bytes(run) < 7.0 * 2**30
    out = tmp_path / "out"
    assert runs.disk_needed(out, run) == 3 * runs.replay_bytes(run)  # nothing written yet
    finished, running = _seed_folder(out, "sac", "LegsWalk", 0), _seed_folder(out, "sac", "LegsWalk", 1)
    (finished / "progress.json").write_text(json.dumps({"curve": [{"step": run.steps, "returns": [1.0]}]}))
    (running / "checkpoint" / "chunk").write_bytes(b"x" * 1000)
    (running / "checkpoint" / "link").hardlink_to(running / "checkpoint" / "chunk")  # counted once
    assert runs.disk_needed(out, run) == 2 * runs.replay_bytes(run) - 1000
    # a progress record that does not read as one (a point without its step) counts as not started
    (finished / "progress.json").write_text(json.dumps({"curve": [{"returns": [1.0]}]}))
    assert runs.disk_needed(out, run) == 3 * runs.replay_bytes(run) - 1000
    assert runs.totals(out, run)[0] == 0
    assert "seed 0: its progress.json does not read as a curve" in runs.progress_line(out, run)
    (finished / "progress.json").write_text(json.dumps({"curve": [{"step": run.steps, "returns": [1.0]}]}))
    monkeypatch.setattr(ref, "free_bytes", lambda out: runs.replay_bytes(run))
    monkeypatch.setattr(ref, "run_child", lambda argv, cwd, env: pytest.fail("nothing may run"))
    monkeypatch.setattr(ref, "source_commit", lambda root, allow_dirty=False: "c" * 40)
    monkeypatch.setattr(ref, "imported_roots", lambda root, python: {"agents": str(ref.ROOT / "agents")})
    assert ref.main(["--out", str(out), "--only", "LegsWalk/sac", "--resume"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "GiB of replay buffers" in err and "--drop-replay" in err
