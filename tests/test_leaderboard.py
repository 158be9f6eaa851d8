"""Leaderboard schema, validation, submission and rendering (musclebench.leaderboard)."""
from __future__ import annotations

import copy
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from leaderboard_helpers import ENV, make_entry
from musclebench import leaderboard, registry

REPO_ROOT = Path(__file__).resolve().parents[1]


def write(path: Path, data) -> Path:
    path.write_text(data if isinstance(data, str) else yaml.safe_dump(data, sort_keys=False))
    return path


def board(path: Path, *entries) -> Path:
    return write(path, {"env": ENV, "entries": list(entries)})


def problems_of(path: Path) -> str:
    return "\n".join(str(p) for p in leaderboard.validate_paths([path]))


def recorded(entry, **config_changes):
    """``entry`` as schema version 3 writes it: with its env's configuration (the default, with
    ``config_changes``) and that configuration's hash beside the model's."""
    from musclebench.envs.base import config_sha256, default_task_config

    config = {**default_task_config(entry["env"]), **config_changes}
    curve = [dict(point) for point in entry["curve"]]
    for point in curve:  # each seed's score, as version 2 has them (two seeds)
        point.setdefault("per_seed", [point["mean"] - point["std"], point["mean"] + point["std"]])
    curve[-1].update(mean=entry["mean"], std=entry["std"], per_seed=list(entry["final_returns"]))
    return {**entry, "schema_version": 3, "curve": curve, "env_config": config,
            "assets": {**entry["assets"], "env_config_sha256": config_sha256(config)}}


# ---------------------------------------------------------------------------- validation


def test_valid_board_and_result_pass(tmp_path, capsys):
    first = board(tmp_path / "MyoLegsWalk.yaml", make_entry(), make_entry(agent="dynsyn"))
    single = write(tmp_path / "result.yaml", make_entry(seeds=[5, 6]))
    assert leaderboard.validate_paths([first, single]) == []
    assert leaderboard.main(["validate", str(first), str(single)]) == 0
    assert "2 file(s) valid" in capsys.readouterr().out


def test_not_yaml_is_rejected_naming_the_file(tmp_path, capsys):
    path = write(tmp_path / "broken.yaml", "entries: [unclosed\n  - : :")
    assert leaderboard.main(["validate", str(path)]) == 1
    err = capsys.readouterr().err
    assert str(path) in err and "not valid YAML" in err


def test_python_object_tag_is_rejected_and_never_constructed(tmp_path):
    marker = tmp_path / "executed"
    path = write(tmp_path / "evil.yaml",
                 f"!!python/object/apply:os.system ['touch {marker}']\n")
    text = problems_of(path)
    assert "!!python/object" in text and str(path) in text
    assert not marker.exists()
    # also inside an otherwise valid entry
    entry_text = yaml.safe_dump(make_entry()).replace("agent: sac", "agent: !!python/object:builtins.object {}")
    assert "refused" in problems_of(write(tmp_path / "evil2.yaml", entry_text))


@pytest.mark.parametrize(
    ("changes", "field", "message"),
    [
        ({"env": "musclebench/NoSuchEnv-v0"}, "env", "unknown musclebench environment"),
        ({"mean": float("nan")}, "mean", "finite"),
        ({"std": float("inf")}, "std", "finite"),
        ({"final_returns": [10.0, float("-inf")]}, "final_returns[1]", "finite"),
        ({"curve": [{"step": 0, "mean": float("nan"), "std": 0.0}]}, "curve[0].mean", "finite"),
        ({"seeds": [], "final_returns": []}, "seeds", "at least one seed"),
        ({"seeds": [1, 1]}, "seeds", "repeats"),
        ({"steps": "2000"}, "steps", "must be int"),
        ({"steps": True}, "steps", "must be int"),
        ({"mean": 99.0}, "mean", "mean of final_returns"),
        ({"final_returns": [1.0]}, "final_returns", "1 values for 2 seeds"),
        ({"curve": [{"step": 5, "mean": 1.0, "std": 0.0}, {"step": 5, "mean": 1.0, "std": 0.0}]}, "curve[1].step", "increase"),
        ({"date": "yesterday"}, "date", "ISO 8601"),
        ({"protocol": {"eval_every": 0, "eval_episodes": 2, "eval_seeds": [1]}}, "protocol.eval_every", "positive"),
        ({"colour": "red"}, "colour", "unknown field"),
    ],
)
def test_malformed_entries_name_file_entry_and_field(tmp_path, changes, field, message):
    path = board(tmp_path / "MyoLegsWalk.yaml", make_entry(agent="good"), make_entry(**changes))
    problems = leaderboard.validate_paths([path])
    assert problems, changes
    text = "\n".join(map(str, problems))
    assert f"field {field!r}" in text and message in text
    assert all(p.path == str(path) for p in problems)
    # entries are numbered from 1 in file order: the bad one is the second
    assert any(p.entry and p.entry.startswith("entry 2 ") for p in problems)
    assert not any(p.entry and p.entry.startswith("entry 1 ") for p in problems)


@pytest.mark.parametrize("field", [f.name for f in leaderboard.FIELDS if f.required])
def test_every_required_field_is_required(tmp_path, field):
    entry = make_entry()
    del entry[field]
    text = problems_of(write(tmp_path / "r.yaml", entry))
    assert f"field {field!r}: missing (required)" in text


def test_nan_written_as_yaml_is_caught(tmp_path):
    text = yaml.safe_dump(make_entry()).replace("mean: 12.0", "mean: .nan")
    assert "field 'mean': must be a finite number" in problems_of(write(tmp_path / "r.yaml", text))


def test_duplicates_are_found_within_and_across_files(tmp_path, capsys):
    path = board(tmp_path / "MyoLegsWalk.yaml", make_entry(), make_entry(date="2027-01-01T00:00:00"))
    assert "duplicate of" in problems_of(path)
    # different seeds order is the same identity; a different commit is not
    assert leaderboard.entry_identity(make_entry(seeds=[1, 0], final_returns=[14.0, 10.0])) == \
        leaderboard.entry_identity(make_entry())
    assert leaderboard.entry_identity(make_entry(git_commit="a" * 40)) != leaderboard.entry_identity(make_entry())
    other = board(tmp_path / "other.yaml", make_entry())
    single = write(tmp_path / "single.yaml", make_entry())
    assert leaderboard.main(["validate", str(other), str(single)]) == 1
    assert "duplicate of" in capsys.readouterr().err


def test_entry_env_must_match_the_board(tmp_path):
    path = write(tmp_path / "b.yaml", {"env": "musclebench/MyoLegsWalkRough-v0", "entries": [make_entry()]})
    assert "but the board is for" in problems_of(path)


# ----------------------------------------------------------------------- submit, render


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


# ------------------------------------------------------------------------- the shipped boards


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


def test_leaderboard_needs_neither_torch_nor_sb3(tmp_path):
    path = write(tmp_path / "r.yaml", make_entry())
    code = ("import sys; sys.modules['torch'] = None; sys.modules['stable_baselines3'] = None; "
            "sys.modules['agents'] = None\n"
            "from musclebench import leaderboard\n"
            f"sys.exit(leaderboard.main(['validate', {str(path)!r}]))")
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, timeout=120).returncode == 0


def test_dump_round_trips_numpy_scalars(tmp_path):
    import numpy as np

    entry = make_entry(mean=np.float64(12.0), steps=np.int64(2000))
    path = leaderboard.write_yaml_atomic(tmp_path / "r.yaml", entry)
    loaded = leaderboard.load_yaml(path)
    assert loaded == make_entry() and leaderboard.validate_paths([path]) == []
    assert copy.deepcopy(loaded)["steps"] == 2000


# --------------------------------------------------------------------- schema version 2


def make_v2_entry(**changes):
    """A version-2 entry: per-seed scores at every point, task metrics, a play phase."""
    entry = make_entry(
        schema_version=2,
        steps=4000,
        curve=[{"step": 0, "mean": 3.0, "std": 1.0, "per_seed": [2.0, 4.0]},
               {"step": 2000, "mean": 5.0, "std": 0.0, "per_seed": [5.0, 5.0],
                "metrics": {"fall_rate": [1.0, 0.5]}},
               {"step": 4000, "mean": 12.0, "std": 2.0, "per_seed": [10.0, 14.0],
                "metrics": {"fall_rate": [0.0, 0.5]}}],
        task_metrics={"fall_rate": {"mean": 0.25, "std": 0.25, "per_seed": [0.0, 0.5]}},
        protocol={"eval_every": 2000, "eval_episodes": 2, "eval_seeds": [10000, 10001], "n_envs": 4,
                  "deterministic": True, "backend": "local", "play_steps": 2000})
    entry.update(changes)
    return entry


def test_version_2_entry_with_per_seed_curve_validates_and_version_1_still_reads(tmp_path):
    assert leaderboard.SCHEMA_VERSION == 3
    path = board(tmp_path / "MyoLegsWalk.yaml", make_entry(), make_v2_entry(), recorded(make_v2_entry()))
    assert problems_of(path) == ""


def _with_point(index, **point_changes):
    entry = make_v2_entry()
    entry["curve"][index] = dict(entry["curve"][index], **point_changes)
    return entry


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        (_with_point(0, per_seed=[2.0, 5.0]), "curve[0]': mean 3.0 and std 1.0 are not the mean and SD"),
        (_with_point(1, per_seed=[5.0]), "curve[1].per_seed': has 1 values for 2 seeds"),
        ({**make_v2_entry(), "curve": [{"step": 0, "mean": 12.0, "std": 2.0}]},
         "curve[0].per_seed': missing (required in schema version 2"),
        (_with_point(2, per_seed=[14.0, 10.0]), "final_returns': differ from the last curve point's per_seed"),
        (_with_point(2, metrics={"fall_rate": [0.0]}), "curve[2].metrics.fall_rate': has 1 values for 2 seeds"),
        (_with_point(2, metrics={"Fall Rate!": [0.0, 0.5]}), "metric name"),
        (make_v2_entry(task_metrics={"fall_rate": {"mean": 0.3, "std": 0.25, "per_seed": [0.0, 0.5]}}),
         "task_metrics.fall_rate': mean 0.3 and std 0.25 are not the mean and SD"),
        (make_v2_entry(task_metrics={"fall_rate": 0.25}), "must be a mapping of mean, std, per_seed"),
        (make_entry(task_metrics={}), "task_metrics': is a schema-version-2 field"),
        (make_entry(curve=[{"step": 2000, "mean": 12.0, "std": 2.0, "per_seed": [10.0, 14.0]}]),
         "per_seed and metrics are schema-version-2 fields"),
        (make_v2_entry(schema_version=4), "schema_version': must be one of [1, 2, 3]"),
        (make_v2_entry(protocol={**make_v2_entry()["protocol"], "play_steps": 5000}),
         "protocol.play_steps': must be an integer from 0 to steps (4000)"),
        (make_v2_entry(protocol={**make_v2_entry()["protocol"], "resumed_at": [[2000]]}),
         "protocol.resumed_at': must be one list of steps per seed (2)"),
        (make_v2_entry(protocol={**make_v2_entry()["protocol"], "resumed_at": [[3000, 2000], []]}),
         "protocol.resumed_at': must hold ascending integer steps from 0 to steps (4000)"),
        (make_v2_entry(protocol={**make_v2_entry()["protocol"], "resumed_at": [[9000], []]}),
         "protocol.resumed_at': must hold ascending integer steps"),
    ],
)
def test_version_2_problems_name_the_field(tmp_path, entry, message):
    path = board(tmp_path / "MyoLegsWalk.yaml", entry)
    found = problems_of(path)
    assert message in found, found
    assert len(found.splitlines()) == 1


def test_resume_steps_of_each_seed_are_a_valid_field():
    entry = make_v2_entry(protocol={**make_v2_entry()["protocol"], "resumed_at": [[2000, 2000], []]})
    assert leaderboard.validate_entry(entry) == []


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


# ------------------------------------------------------------------------------- colours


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


def test_the_command_line_runs_as_a_module(tmp_path):
    path = tmp_path / "r.yaml"
    path.write_text(leaderboard.dump_yaml(make_entry()))
    run = subprocess.run([sys.executable, "-m", "musclebench.leaderboard", "validate", str(path)],
                         capture_output=True, text=True, timeout=120)
    assert (run.returncode, run.stdout) == (0, "1 file(s) valid\n")


# ------------------------------------------------------------------------------- variants


def test_a_variant_entry_validates_and_an_entry_without_one_still_does(tmp_path):
    for variant in ("dynsyn[groups=random]", "dynsyn[n_groups=20]", "dynsyn[groups=random,groups_seed=0]",
                    "dynsyn[groups=file:legs_pearson.json]", "dynsyn[groups=list:0123456789]"):
        path = write(tmp_path / "v.yaml", make_entry(agent="dynsyn", variant=variant))
        assert leaderboard.validate_paths([path]) == [], variant
    assert leaderboard.validate_paths([write(tmp_path / "plain.yaml", make_entry(agent="dynsyn"))]) == []
    assert leaderboard.entry_label(make_entry(agent="dynsyn", variant="dynsyn[n_groups=20]")) == "dynsyn[n_groups=20]"
    assert leaderboard.entry_label(make_entry(agent="dynsyn")) == "dynsyn"


@pytest.mark.parametrize("variant, message", [
    ("dynsyn[" + "n_groups=20," * 40 + "x=1]", "characters long (at most 160)"),
    ("x" * 5000, "characters long (at most 1,000)"),
    ("dynsyn[groups=random]\n| 1 | fake |", "control character"),
    ("sac[groups=random]", "must be dynsyn[key=value,...]"),
    ("dynsyn", "must be dynsyn[key=value,...]"),
    ("dynsyn[]", "must be dynsyn[key=value,...]"),
    ("dynsyn[groups=<script>alert(1)</script>]", "must be dynsyn[key=value,...]"),
    ("dynsyn[groups=a b]", "must be dynsyn[key=value,...]"),
    ("dynsyn[groups=random]]", "must be dynsyn[key=value,...]"),
    ("dynsyn[a=`rm -rf`]", "must be dynsyn[key=value,...]"),
])
def test_a_hostile_or_oversized_variant_is_refused_in_one_line(tmp_path, capsys, variant, message):
    path = write(tmp_path / "bad.yaml", make_entry(agent="dynsyn", variant=variant))
    problems = leaderboard.validate_paths([path])
    assert len(problems) == 1 and problems[0].field == "variant" and message in problems[0].message
    assert leaderboard.main(["validate", str(path)]) == 1
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 2 and "field 'variant'" in err[0] and str(path) in err[0]  # one line, then the count
    with pytest.raises(leaderboard.ValidationError):
        leaderboard.submit(path, tmp_path / "boards")
    assert not (tmp_path / "boards").exists() or not list((tmp_path / "boards").glob("*.yaml"))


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


# ------------------------------------------------------------------ the env configuration


def test_a_recorded_configuration_validates_and_a_tampered_hash_is_refused_in_one_line(tmp_path, capsys):
    good = recorded(make_v2_entry())
    assert leaderboard.validate_entry(good) == []
    tampered = copy.deepcopy(good)
    tampered["env_config"]["velocity_weight"] = 50.0  # the weight changed, its hash not
    path = write(tmp_path / "r.yaml", tampered)
    problems = leaderboard.validate_paths([path])
    assert len(problems) == 1 and problems[0].field == "assets.env_config_sha256"
    assert "env_config hashes to" in problems[0].message
    assert leaderboard.main(["validate", str(path)]) == 1
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 2 and "field 'assets.env_config_sha256'" in err[0]  # one line, then the count
    forged = copy.deepcopy(good)
    forged["assets"]["env_config_sha256"] = "0" * 64
    assert "env_config hashes to" in problems_of(write(tmp_path / "f.yaml", forged))
    with pytest.raises(leaderboard.ValidationError, match="env_config_sha256"):
        leaderboard.submit(path, tmp_path / "boards")


@pytest.mark.parametrize(("entry", "message"), [
    ({**recorded(make_v2_entry()), "env_config": None}, "env_config': must be dict"),
    ({k: v for k, v in recorded(make_v2_entry()).items() if k != "env_config"},
     "env_config': missing (required in schema version 3"),
    ({**make_v2_entry(), "env_config": {"velocity_weight": 5.0}}, "env_config': is a schema-version-3 field"),
    (recorded(make_v2_entry(), **{"bad key": 1.0}), "option name"),
    ({**recorded(make_v2_entry()), "assets": {"model": "myolegs"}}, "must be the 64 lowercase hex characters"),
])
def test_configuration_problems_name_the_field_in_one_line(tmp_path, entry, message):
    found = problems_of(board(tmp_path / "MyoLegsWalk.yaml", entry))
    assert message in found and len(found.splitlines()) == 1, found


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


# ------------------------------------------------------------------ smoke runs and the shipped boards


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
