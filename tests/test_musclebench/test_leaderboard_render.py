"""Rendering the leaderboards (musclebench.leaderboard.render, .figures): ranking within a budget,
task metrics and the play phase, one stable colour per agent, variants, configurations and
unverified model files ranked apart."""
from __future__ import annotations

import copy
import os
import subprocess
import sys

import pytest

from leaderboard_helpers import board, make_entry, make_v2_entry, problems_of, recorded, write
from musclebench import leaderboard, registry


def test_render_ranks_entries_within_their_budget_with_figures(tmp_path):
    boards, docs = tmp_path / "leaderboards", tmp_path / "docs"
    boards.mkdir()
    entries = [recorded(make_entry(agent="sac")),
               recorded(make_entry(agent="dynsyn", final_returns=[30.0, 40.0], mean=35.0, std=5.0)),
               recorded(make_entry(agent="sar", steps=4000, final_returns=[1.0, 2.0], mean=1.5, std=0.5))]
    board(boards / "MyoLegsWalk.yaml", *entries)
    out = leaderboard.render(boards, docs)
    text = out.read_text()
    section = text.split("## MyoLegs-Walk (")[1].split("\n## ")[0]
    # The 4,000-step entry is ranked 1 in its own budget, above the 2,000-step table, although its
    # return is the lowest: budgets are never ranked against each other.
    groups = [(block.split(" steps per seed")[0], [row.split("|")[1:3] for row in block.splitlines()
                                                   if row.startswith("| ") and row[2].isdigit()])
              for block in section.split("### ")[1:]]
    assert [(b, [(r.strip(), a.strip()) for r, a in rows]) for b, rows in groups] == [
        ("4,000", [("1", "sar")]), ("2,000", [("1", "dynsyn"), ("2", "sac")])]
    rows = [line for line in section.splitlines() if line.startswith("| ") and line[2].isdigit()]
    assert "35.00 ± 5.00" in rows[1] and "2 (0, 1)" in rows[2]
    for entry in registry.entries():
        assert f"`{entry.id}`" in text
    assert "No results yet." in text
    figure = docs / "figures" / "leaderboards" / "MyoLegsWalk.png"
    assert figure.stat().st_size > 1000 and "figures/leaderboards/MyoLegsWalk.png" in text
    assert not (docs / "figures" / "leaderboards" / "MyoLegsWalkRough.png").exists()


def test_render_refuses_an_invalid_board(tmp_path):
    boards = tmp_path / "leaderboards"
    boards.mkdir()
    board(boards / "MyoLegsWalk.yaml", make_entry(std=float("nan")))
    with pytest.raises(leaderboard.ValidationError, match="std"):
        leaderboard.render(boards, tmp_path / "docs")
    assert not (tmp_path / "docs" / "leaderboards.md").exists()


# ------------------------------------------------------------------------------ schema version 2


def test_a_play_phase_entry_is_plotted_from_the_end_of_its_play_phase():
    series = leaderboard.entry_series(make_v2_entry())
    assert series["steps"] == [2000, 4000] and series["mean"] == [5.0, 12.0]
    assert leaderboard.entry_series(make_entry())["steps"] == [0, 2000]


def test_render_shows_task_metrics_and_the_play_phase(tmp_path):
    boards, docs = tmp_path / "leaderboards", tmp_path / "docs"
    boards.mkdir()
    board(boards / "MyoLegsWalk.yaml", recorded(make_v2_entry(agent="sar")))
    text = leaderboard.render(boards, docs).read_text()
    row = next(line for line in text.splitlines() if line.startswith("| 1 |"))
    assert "sar (play 2,000)" in row and "fall 0.25 ± 0.25" in row and "12.00 ± 2.00" in row


def test_render_writes_the_task_metrics_in_one_order_whatever_the_file_keeps(tmp_path):
    boards, docs = tmp_path / "leaderboards", tmp_path / "docs"
    boards.mkdir()
    metric = {"mean": 0.25, "std": 0.25, "per_seed": [0.0, 0.5]}
    shuffled = {"fall_rate": metric, "distance": metric, "forward_velocity": metric}
    board(boards / "MyoLegsWalk.yaml", make_v2_entry(task_metrics=shuffled))
    text = leaderboard.render(boards, docs).read_text()
    row = next(line for line in text.splitlines() if line.startswith("| 1 |"))
    assert "velocity m/s 0.25 ± 0.25; distance m 0.25 ± 0.25; fall 0.25 ± 0.25" in row


# --------------------------------------------------------------------------------------- colours


def test_the_paper_agents_keep_their_colours_and_any_other_agent_gets_a_stable_one():
    assert {name: leaderboard.agent_color(name) for name in ("dynsyn", "sac", "sar", "deprl")} == {
        "dynsyn": "#d62728", "sac": "#1f77b4", "sar": "#2ca02c", "deprl": "#ff7f0e"}
    names = ["ppo", "td3", "my-agent", "x"]
    colours = {name: leaderboard.agent_color(name) for name in names}
    assert all(c in leaderboard.AGENT_PALETTE for c in colours.values())
    assert {name: leaderboard.agent_color(name) for name in reversed(names)} == colours  # not from the order
    code = f"from musclebench import leaderboard; print([leaderboard.agent_color(n) for n in {names!r}])"
    other = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                           env={**os.environ, "PYTHONHASHSEED": "123"})
    assert other.stdout.strip() == repr([colours[n] for n in names])  # nor from the process's str hash
    assert not set(leaderboard.AGENT_PALETTE) & set(leaderboard.AGENT_COLORS.values())


def test_figure_lines_take_their_agents_colours(tmp_path, monkeypatch):
    import matplotlib.axes

    drawn = []
    original = matplotlib.axes.Axes.plot
    monkeypatch.setattr(matplotlib.axes.Axes, "plot",
                        lambda self, *a, **k: drawn.append((k["label"], k["color"], k["linestyle"]))
                        or original(self, *a, **k))
    series = [dict(leaderboard.entry_series(make_entry(agent=agent)), label=label)
              for agent, label in (("newagent", "new"), ("sac", "sac 1"), ("sac", "sac 2"))]
    leaderboard.plot_learning_curves(series, tmp_path / "f.png", title="t")
    assert drawn == [("new", leaderboard.agent_color("newagent"), "-"), ("sac 1", "#1f77b4", "-"),
                     ("sac 2", "#1f77b4", "--")]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.png"]


# -------------------------------------------------------------------------------------- variants


def test_a_variant_is_not_a_duplicate_of_its_agent_and_has_its_own_row(tmp_path):
    plain = recorded(make_entry(agent="dynsyn"))
    variant = recorded(make_entry(agent="dynsyn", variant="dynsyn[groups=random]"))  # even with the same config hash
    assert leaderboard.entry_identity(plain) != leaderboard.entry_identity(variant)
    boards, docs = tmp_path / "boards", tmp_path / "docs"
    boards.mkdir()
    board(boards / "MyoLegsWalk.yaml", plain, variant)
    assert leaderboard.validate_paths([boards / "MyoLegsWalk.yaml"]) == []
    text = leaderboard.render(boards, docs).read_text()
    rows = [line for line in text.splitlines() if line.startswith(("| 1 |", "| 2 |"))]
    assert sorted(row.split(" | ")[1] for row in rows) == ["dynsyn", "dynsyn\\[groups=random\\]"]
    # the same variant twice is a duplicate
    twice = board(tmp_path / "twice.yaml", variant, copy.deepcopy(variant))
    assert "duplicate of" in problems_of(twice)


def test_variants_take_their_agents_colour_and_another_line_style(tmp_path, monkeypatch):
    import matplotlib.axes

    drawn = []
    original = matplotlib.axes.Axes.plot
    monkeypatch.setattr(matplotlib.axes.Axes, "plot",
                        lambda self, *a, **k: drawn.append((k["label"], k["color"], k["linestyle"]))
                        or original(self, *a, **k))
    entries = [make_entry(agent="dynsyn", variant="dynsyn[groups=random]"),  # first, but not the plain agent
               make_entry(agent="dynsyn"), make_entry(agent="dynsyn", variant="dynsyn[n_groups=20]"),
               make_entry(agent="deprl")]
    leaderboard.plot_learning_curves([leaderboard.entry_series(e) for e in entries], tmp_path / "f.png", title="t")
    red, orange = leaderboard.agent_color("dynsyn"), leaderboard.agent_color("deprl")
    assert drawn == [("dynsyn[groups=random]", red, "--"), ("dynsyn", red, "-"), ("dynsyn[n_groups=20]", red, ":"),
                     ("deprl", orange, "-")]


# ------------------------------------------------------------------------- the env configuration


def test_only_default_configurations_rank_together_and_the_others_are_labelled(tmp_path):
    boards, docs = tmp_path / "boards", tmp_path / "docs"
    boards.mkdir()
    default_sac = recorded(make_entry(agent="sac"))
    default_dynsyn = recorded(make_entry(agent="dynsyn", final_returns=[1.0, 3.0], mean=2.0, std=1.0))
    heavier = recorded(make_entry(agent="sac", final_returns=[99.0, 101.0], mean=100.0, std=1.0),
                       velocity_weight=2.0)  # the best return, on another weight
    unrecorded = make_entry(agent="sar", final_returns=[50.0, 50.0], mean=50.0, std=0.0)
    assert leaderboard.env_config_status(default_sac) == ("default", None)
    assert leaderboard.env_config_status(heavier) == ("variant", "velocity_weight=2.0")
    assert leaderboard.env_config_status(unrecorded) == ("not recorded", None)
    assert leaderboard.board_label(heavier) == "sac {env: velocity_weight=2.0}"
    assert leaderboard.entry_identity(heavier) != leaderboard.entry_identity(
        recorded(make_entry(agent="sac", final_returns=[99.0, 101.0], mean=100.0, std=1.0)))
    board(boards / "MyoLegsWalk.yaml", unrecorded, heavier, default_dynsyn, default_sac)
    assert problems_of(boards / "MyoLegsWalk.yaml") == ""
    text = leaderboard.render(boards, docs).read_text()
    section = text.split("## MyoLegs-Walk (")[1].split("\n## ")[0]
    tables = [block for block in section.split("Env configuration: ")[1:]]
    assert [t.split("\n")[0][:20] for t in tables] == ["the default.", "not the default; it ", "not recorded (entrie"]
    ranked = [[tuple(c.strip() for c in row.split("|")[1:3]) for row in t.splitlines() if row.startswith("| ")
               and row[2].isdigit()] for t in tables]
    assert ranked == [[("1", "sac"), ("2", "dynsyn")], [("1", "sac {env: velocity\\_weight=2.0}")],
                      [("1", "sar {env: not recorded}")]]
    # a default that changes in place turns the entries run before it into a variant
    old_default = recorded(make_entry(agent="sac"), start="stand") if "start" not in \
        default_sac["env_config"] else recorded(make_entry(agent="sac"), start="an-earlier-start")
    assert leaderboard.env_config_status(old_default)[0] == "variant"
    missing = {**default_sac, "env_config": {k: v for k, v in default_sac["env_config"].items() if k != "hip_period"}}
    assert leaderboard.env_config_status(missing) == ("variant", "hip_period=?")


LEGS = "musclebench/LegsWalk-v0"


def legs_entry(agent: str, mean: float, verified) -> dict:
    """A Legs-Walk entry on the default configuration whose ms_human_700 record says ``verified``
    (``None``: an entry that did not record it)."""
    folder = {"source": "musclebench.assets", "files": 237, "tree_sha256": "a" * 64}
    if verified is not None:
        folder["verified"] = verified
    entry = make_entry(agent=agent, env=LEGS, final_returns=[mean - 1.0, mean + 1.0], mean=mean, std=1.0,
                       assets={"model": "legs", "mujoco_version": "4.0.1", "ms_human_700": folder,
                               "motion": {"source": "musclebench.assets", "files": 1, "tree_sha256": "c" * 64,
                                          "verified": True},
                               "env_model_sha256": "b" * 64})
    return recorded(entry)


def test_entries_on_unverified_model_files_are_marked_and_ranked_apart(tmp_path):
    boards, docs = tmp_path / "boards", tmp_path / "docs"
    boards.mkdir()
    verified = legs_entry("sac", 12.0, True)
    changed = legs_entry("dynsyn", 100.0, False)  # the best return, on a changed local copy
    unrecorded = legs_entry("sar", 50.0, None)
    assert leaderboard.unverified_assets(verified) == ()
    assert leaderboard.unverified_assets(changed) == leaderboard.unverified_assets(unrecorded) == ("ms_human_700",)
    assert leaderboard.unverified_assets(make_entry()) == ()  # a myo-sim model has no downloaded folder
    write(boards / "LegsWalk.yaml", {"env": LEGS, "entries": [changed, unrecorded, verified]})
    assert problems_of(boards / "LegsWalk.yaml") == ""
    text = leaderboard.render(boards, docs).read_text()
    section = text.split("## Legs-Walk (")[1].split("\n## ")[0]
    tables = section.split("Env configuration: ")[1:]
    assert len(tables) == 2 and all(t.startswith("the default.") for t in tables)
    ranked = [[tuple(c.strip() for c in row.split("|")[1:3]) for row in t.splitlines() if row.startswith("| ")
               and row[2].isdigit()] for t in tables]
    mark = leaderboard.UNVERIFIED_MARK
    assert ranked == [[("1", "sac")], [("1", f"dynsyn {mark}"), ("2", f"sar {mark}")]]
    assert "Model files: not verified" not in tables[0] and "Model files: not verified" in tables[1]
    footnote = [line for line in tables[1].splitlines() if line.startswith(mark)]
    assert footnote == [f"{mark} Model folders not recorded as verified (`assets.<folder>.verified`): "
                        "1. ms\\_human\\_700; 2. ms\\_human\\_700."]


def test_a_legs_entry_that_records_no_ms_human_700_folder_counts_as_unverified():
    entry = legs_entry("sac", 12.0, True)
    assert leaderboard.unverified_assets(entry) == ()
    del entry["assets"]["ms_human_700"]
    assert leaderboard.unverified_assets(entry) == ("ms_human_700",)
    entry["assets"]["ms_human_700"] = {"source": "a local copy", "verified": "yes"}  # not the boolean true
    assert leaderboard.unverified_assets(entry) == ("ms_human_700",)
