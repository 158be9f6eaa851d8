"""The board files (musclebench.leaderboard.boards, .paths, .cli): submitting, the command line, and
the shipped boards of the source tree."""
from __future__ import annotations

import subprocess
import sys

import pytest
import yaml

from leaderboard_helpers import REPO_ROOT, board, make_entry, recorded, write
from musclebench import leaderboard, registry


def test_submit_merges_into_the_right_board_and_refuses_duplicates(tmp_path, capsys):
    boards = tmp_path / "leaderboards"
    leaderboard.init_boards(boards)
    assert sorted(p.name for p in boards.glob("*.yaml")) == sorted(f"{e.name}.yaml" for e in registry.entries())
    result = write(tmp_path / "result.yaml", make_entry(env="MyoLegsWalkRough"))
    assert leaderboard.main(["--boards", str(boards), "submit", str(result)]) == 0
    data = yaml.safe_load((boards / "MyoLegsWalkRough.yaml").read_text())
    assert data["env"] == "musclebench/MyoLegsWalkRough-v0"
    assert [e["env"] for e in data["entries"]] == ["musclebench/MyoLegsWalkRough-v0"]
    assert yaml.safe_load((boards / "MyoLegsWalk.yaml").read_text())["entries"] == []
    before = (boards / "MyoLegsWalkRough.yaml").read_bytes()
    assert leaderboard.main(["--boards", str(boards), "submit", str(result)]) == 1
    assert "already on the board" in capsys.readouterr().err
    assert (boards / "MyoLegsWalkRough.yaml").read_bytes() == before
    bad = write(tmp_path / "bad.yaml", make_entry(mean=float("nan")))
    assert leaderboard.main(["--boards", str(boards), "submit", str(bad)]) == 1
    assert (boards / "MyoLegsWalkRough.yaml").read_bytes() == before
    assert not list(boards.glob(".*tmp"))  # atomic writes leave no temporary files


# ------------------------------------------------------------------------------ the command line


def test_leaderboard_needs_neither_torch_nor_sb3(tmp_path):
    path = write(tmp_path / "r.yaml", make_entry())
    code = ("import sys; sys.modules['torch'] = None; sys.modules['stable_baselines3'] = None; "
            "sys.modules['agents'] = None\n"
            "from musclebench import leaderboard\n"
            f"sys.exit(leaderboard.main(['validate', {str(path)!r}]))")
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, timeout=120).returncode == 0


def test_the_command_line_runs_as_a_module(tmp_path):
    path = tmp_path / "r.yaml"
    path.write_text(leaderboard.dump_yaml(make_entry()))
    run = subprocess.run([sys.executable, "-m", "musclebench.leaderboard", "validate", str(path)],
                         capture_output=True, text=True, timeout=120)
    assert (run.returncode, run.stdout) == (0, "1 file(s) valid\n")


# ---------------------------------------------------------------------------- the shipped boards


def test_shipped_boards_cover_the_registry_and_validate():
    boards = REPO_ROOT / "leaderboards"
    paths = sorted(boards.glob("*.yaml"))
    missing = {e.name for e in registry.entries()} - {p.stem for p in paths}
    assert not missing, f"no board for {sorted(missing)}: run python -m musclebench.leaderboard init"
    assert [str(p) for p in leaderboard.validate_paths(paths)] == []


def test_shipped_boards_hold_no_smoke_runs():
    for path in sorted((REPO_ROOT / "leaderboards").glob("*.yaml")):
        for index, entry in enumerate(leaderboard.load_yaml(path)["entries"] or [], 1):
            assert entry["steps"] >= leaderboard.MIN_BOARD_STEPS, (
                f"{path.name} entry {index} ({entry['agent']}, {entry['steps']} steps) is a smoke run: "
                "keep it in a board of your own (--boards)")


# ------------------------------------------------------------- smoke runs and the shipped boards


@pytest.fixture
def shipped(tmp_path, monkeypatch):
    """A copy of the shipped boards folder standing in for it (leaderboards/ of a source tree)."""
    from musclebench.leaderboard import paths

    root = tmp_path / "source-tree"
    (root / "leaderboards").mkdir(parents=True)
    leaderboard.init_boards(root / "leaderboards")
    monkeypatch.setattr(paths, "REPO_ROOT", root)
    return root / "leaderboards"


def test_the_shipped_boards_are_those_of_the_source_tree():
    assert leaderboard.is_shipped_boards_dir(REPO_ROOT / "leaderboards")
    assert leaderboard.is_shipped_boards_dir(REPO_ROOT / "docs" / ".." / "leaderboards")
    assert not leaderboard.is_shipped_boards_dir(REPO_ROOT / "docs")


def test_a_400_step_entry_is_refused_by_the_shipped_boards_and_taken_by_a_boards_folder_of_ones_own(
        shipped, tmp_path, capsys):
    smoke = write(tmp_path / "smoke.yaml", recorded(make_entry(steps=400, curve=[{"step": 400, "mean": 12.0, "std": 2.0}])))
    before = {p: p.read_bytes() for p in shipped.glob("*.yaml")}
    assert leaderboard.main(["--boards", str(shipped), "submit", str(smoke)]) == 1
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "400 steps per seed is under the 100,000" in err and "--boards DIR" in err
    assert {p: p.read_bytes() for p in shipped.glob("*.yaml")} == before  # nothing written
    with pytest.raises(leaderboard.ValidationError, match="under the 100,000"):
        leaderboard.submit(smoke, shipped)
    # a folder of the user's own takes it, --boards before or after the command
    mine = tmp_path / "my-boards"
    assert leaderboard.main(["--boards", str(mine), "submit", str(smoke)]) == 0
    assert leaderboard.main(["validate", "--boards", str(mine)]) == 0
    other = tmp_path / "other-boards"
    assert leaderboard.main(["submit", str(smoke), "--boards", str(other)]) == 0
    assert len(leaderboard.load_yaml(other / "MyoLegsWalk.yaml")["entries"]) == 1
    # validate refuses the same entry put on a shipped board by hand, and takes it as a result file
    capsys.readouterr()
    board(shipped / "MyoLegsWalk.yaml", leaderboard.load_yaml(smoke))
    assert leaderboard.main(["--boards", str(shipped), "validate"]) == 1
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 2 and "MyoLegsWalk.yaml: entry 1" in lines[0] and "--boards DIR" in lines[0]
    assert leaderboard.validate_paths([smoke]) == []
    # at the threshold it is a result
    enough = write(tmp_path / "enough.yaml", recorded(make_entry(
        steps=leaderboard.MIN_BOARD_STEPS, curve=[{"step": leaderboard.MIN_BOARD_STEPS, "mean": 12.0, "std": 2.0}])))
    board(shipped / "MyoLegsWalk.yaml")
    assert leaderboard.main(["--boards", str(shipped), "submit", str(enough)]) == 0
