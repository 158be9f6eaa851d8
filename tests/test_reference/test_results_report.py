"""harness.reference.report on tiny fake harness out folders."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from harness.reference import best_seed, report
from harness.reference.figures import metric_series
from leaderboard_helpers import reference_entry as fake_entry
from musclebench import leaderboard, registry

REPO_ROOT = Path(__file__).resolve().parents[2]
ENV = "musclebench/MyoHandReorient100-v0"
STEPS = [0, 100, 200, 300, 400]


@pytest.fixture
def outs(tmp_path):
    # two out folders, as two sessions' worth of runs might be kept
    first, second = tmp_path / "a", tmp_path / "b"
    sac = fake_entry("sac", [(0, 1, 2), (3, 4, 5), (5, 6, 7), (8, 9, 10), (10, 11, 12)], STEPS)
    dynsyn = fake_entry("dynsyn", [(0, 1, 2), (9, 12, 15), (12, 13, 14), (14, 15, 16), (15, 16, 17)], STEPS)
    sar = fake_entry("sar", [(0, 1, 2), (1, 2, 3), (1, 1, 1), (2, 3, 4), (4, 5, 6)], STEPS, play_steps=200)
    leaderboard.write_yaml_atomic(first / "results" / f"sac__MyoHandReorient100.yaml", sac)
    leaderboard.write_yaml_atomic(first / "results" / f"sar__MyoHandReorient100.yaml", sar)
    leaderboard.write_yaml_atomic(second / "results" / f"dynsyn__MyoHandReorient100.yaml", dynsyn)
    return tmp_path, (first, second), {"sac": sac, "dynsyn": dynsyn, "sar": sar}


def test_tables_and_figure_from_the_result_files(outs):
    tmp, folders, entries = outs
    md, figures = (tmp / "docs" / "results_tables").with_suffix(".md"), tmp / "docs" / "figures" / "results"
    assert report.main([*map(str, folders), "--markdown", str(md), "--figures", str(figures)]) == 0
    assert (figures / "MyoHandReorient100.png").stat().st_size > 1000
    rows = {r["agent"]: r for r in json.loads(md.with_suffix(".json").read_text())["envs"][ENV]}
    assert list(rows) == ["dynsyn", "sac", "sar"]
    sac_final = entries["sac"]["mean"]
    for agent, entry in entries.items():
        row = rows[agent]
        assert row["final_mean"] == entry["mean"] and row["final_per_seed"] == entry["final_returns"]
        assert row["task_metrics"] == entry["task_metrics"]
        plotted = [p for p in entry["curve"] if p["step"] >= entry["protocol"].get("play_steps", 0)]
        steps, means = [p["step"] for p in plotted], [p["mean"] for p in plotted]
        assert row["curve_start"] == steps[0]
        assert row["auc"] == pytest.approx(np.trapezoid(means, steps) / (steps[-1] - steps[0]))
        reached = [s for s, m in zip(steps, means) if m >= sac_final]
        assert row["steps_to_sac_final"] == (reached[0] if reached else None)
    assert rows["sar"]["curve_start"] == 200 and rows["sar"]["steps_to_sac_final"] is None
    assert rows["dynsyn"]["steps_to_sac_final"] == 100 and rows["sac"]["steps_to_sac_final"] == 400
    text = md.read_text()
    line = next(l for l in text.splitlines() if l.startswith("| dynsyn"))
    assert f"{entries['dynsyn']['mean']:.2f} ± {entries['dynsyn']['std']:.2f}" in line and "| 100 |" in line
    assert "| sar (play 200) |" in text and "not reached" in text
    assert "figures/results/MyoHandReorient100.png" in text


def test_the_task_metrics_over_training_are_a_figure_of_their_own(outs):
    tmp, folders, entries = outs
    md, figures = tmp / "tables.md", tmp / "figures"
    assert report.main([*map(str, folders), "--markdown", str(md), "--figures", str(figures)]) == 0
    assert not (figures / "MyoHandReorient100_task_metrics.png").exists()  # no entry records any
    assert "task metrics over training" not in md.read_text()
    for agent in ("sac", "sar"):  # per-seed success and drop at every point
        for k, point in enumerate(entries[agent]["curve"]):
            point["metrics"] = {"success_rate": [0.1 * k, 0.2 * k, 0.3 * k], "drop_rate": [1.0, 0.5, 0.0]}
        folder = folders[0]
        leaderboard.write_yaml_atomic(folder / "results" / f"{agent}__MyoHandReorient100.yaml", entries[agent])
    series = metric_series(entries["sar"], "success_rate")
    assert series["steps"] == [200, 300, 400]  # from the end of SAR's play phase, as its return
    assert series["mean"] == pytest.approx([0.4, 0.6, 0.8]) and series["std"] == pytest.approx(
        [float(np.std([0.2, 0.4, 0.6])), float(np.std([0.3, 0.6, 0.9])), float(np.std([0.4, 0.8, 1.2]))])
    assert metric_series(entries["dynsyn"], "success_rate") is None
    assert report.main([*map(str, folders), "--markdown", str(md), "--figures", str(figures)]) == 0
    assert (figures / "MyoHandReorient100_task_metrics.png").stat().st_size > 1000
    assert "![MyoHand-Reorient100: task metrics over training, mean ± SD over seeds]" \
           "(figures/MyoHandReorient100_task_metrics.png)" in md.read_text()


def test_the_choice_names_the_best_agent_its_margin_and_dynsyn_against_the_claim(outs):
    tmp, folders, entries = outs
    md = (tmp / "docs" / "tables").with_suffix(".md")
    assert report.main([*map(str, folders), "--markdown", str(md), "--figures", str(tmp / "f"), "--set-plan"]) == 0
    tables = json.loads(md.with_suffix(".json").read_text())
    [row] = tables["choice"]
    assert row["task"] == "MyoHand-Reorient100" and row["agents"] == ["dynsyn", "sac", "sar"]
    assert row["to_come"] == ["deprl"]  # the set's plan for this env
    assert row["best"]["agent"] == "dynsyn" and row["runner_up"]["agent"] == "sac"
    assert row["apart"] is True  # dynsyn's seeds 15, 16, 17 against sac's 10, 11, 12
    assert row["best_wall_hours_per_seed"] == pytest.approx(10.0 / 3 / 3600)
    aucs = {r["agent"]: r["auc"] for r in tables["envs"][ENV]}
    assert row["dynsyn"] == {"final_rank": 1, "auc_rank": 1 + sum(a > aucs["dynsyn"] for a in aucs.values()), "of": 3,
                             "steps_to_sac_final": 100, "sac_steps_to_sac_final": 400}
    text = md.read_text()
    assert text.index("## Which agent, for which task") < text.index("## MyoHand-Reorient100")
    line = next(l for l in text.splitlines() if l.startswith("| MyoHand-Reorient100 | 400 |"))
    assert f"dynsyn: {entries['dynsyn']['mean']:.2f} ± {entries['dynsyn']['std']:.2f}" in line
    assert "(deprl to come)" in line and "| yes |" in line and "success 0.40 ± 0.16" in line and "| 0.00 h |" in line
    claim = next(l for l in text.splitlines() if l.startswith("| MyoHand-Reorient100 | dynsyn, sac, sar |"))
    assert "| 1 of 3 |" in claim and claim.endswith("| 100 | 400 |")
    # without the plan nothing is to come; the runner-up's seeds overlapping the best's: "no"
    sac = entries["sac"]
    overlap = fake_entry("sac", [(0, 1, 2), (3, 4, 5), (5, 6, 7), (8, 9, 10), (10, 11, 16)], STEPS)
    leaderboard.write_yaml_atomic(folders[0] / "results" / "sac__MyoHandReorient100.yaml", overlap)
    assert report.main([*map(str, folders), "--markdown", str(md), "--figures", str(tmp / "f")]) == 0
    [row] = json.loads(md.with_suffix(".json").read_text())["choice"]
    assert row["to_come"] == [] and row["apart"] is False and sac["mean"] != overlap["mean"]


def test_the_choice_of_one_agent_has_no_runner_up_and_no_claim(tmp_path):
    out = tmp_path / "out"
    leaderboard.write_yaml_atomic(out / "results" / "sac__MyoHandReorient100.yaml",
                                  fake_entry("sac", [(0, 1, 2), (3, 4, 5)], STEPS[:2]))
    md = (tmp_path / "one_agent_tables").with_suffix(".md")
    assert report.main([str(out), "--markdown", str(md), "--figures", str(tmp_path / "f")]) == 0
    [row] = json.loads(md.with_suffix(".json").read_text())["choice"]
    assert row["runner_up"] is None and row["apart"] is None and row["dynsyn"] is None
    assert "no env has DynSyn beside another agent yet" in md.read_text()


def test_a_folder_without_results_is_refused(tmp_path, capsys):
    assert report.main([str(tmp_path), "--markdown", str((tmp_path / "r").with_suffix(".md")), "--figures", str(tmp_path)]) == 2
    assert "holds no result entries" in capsys.readouterr().err


def test_the_same_agent_twice_is_refused(outs, capsys):
    tmp, (first, second), entries = outs
    leaderboard.write_yaml_atomic(second / "results" / "sac__MyoHandReorient100.yaml", entries["sac"])
    assert report.main([str(first), str(second), "--markdown", str((tmp / "r").with_suffix(".md")), "--figures", str(tmp)]) == 2
    assert "two results of sac" in capsys.readouterr().err


# ------------------------------------------------------------------ docs/results.md and its sources
REFERENCE = REPO_ROOT / "docs" / "results" / "reference"
# The walks' results of the earlier revision, when they started standing still: off the boards,
# kept with their own tables (docs/results/standing_start/README.md), quoted by docs/results.md.
STANDING_START = REPO_ROOT / "docs" / "results" / "standing_start"
# Each folder of kept result files and the tables results_report writes from it.
KEPT = {REFERENCE: REPO_ROOT / "docs" / "results" / "tables.json", STANDING_START: STANDING_START / "tables.json"}


@pytest.mark.parametrize("folder", list(KEPT), ids=lambda f: f.name)
def test_the_reference_tables_regenerate_from_the_harness_files(tmp_path, folder):
    """docs/results/tables.{md,json} (and the standing-start folder's own) are what results_report
    writes from the kept result files."""
    markdown, figures = tmp_path / "tables.md", tmp_path / "figures"
    plan = ["--set-plan"] if folder == REFERENCE else []  # as harness.reference.publish writes them
    assert report.main([str(folder), "--markdown", str(markdown), "--figures", str(figures), *plan]) == 0
    committed = json.loads(KEPT[folder].read_text())
    regenerated = json.loads((tmp_path / "tables.json").read_text())
    assert committed["choice"] == regenerated["choice"]
    committed, regenerated = committed["envs"], regenerated["envs"]
    assert sorted(committed) == sorted(regenerated)
    for env_id, rows in committed.items():
        assert [{k: v for k, v in r.items() if k != "source"} for r in rows] == \
               [{k: v for k, v in r.items() if k != "source"} for r in regenerated[env_id]]
        assert all(r["source"].startswith(f"docs/results/{folder.name}/results/") for r in rows)
    for path in sorted((folder / "results").glob("*.yaml")):  # each kept entry is a valid board entry
        assert leaderboard.validate_paths([path]) == []


def test_the_standing_start_walks_left_the_boards_and_the_others_stayed():
    kept = {folder: [leaderboard.load_yaml(p) for p in sorted((folder / "results").glob("*.yaml"))] for folder in KEPT}
    assert {registry.get(e["env"]).name for e in kept[STANDING_START]} == {"LegsWalk", "MyoLegsWalk"}
    for entry in kept[REFERENCE]:  # a walk kept there is of this revision: recorded configuration, stride start
        if "Walk" in entry["env"]:
            assert entry["schema_version"] >= leaderboard.ENV_CONFIG_VERSION
            assert entry["env_config"]["start"] == "stride" and leaderboard.env_config_status(entry)[0] == "default"
    for entry in kept[STANDING_START]:  # the earlier revision's: before the env configuration was recorded
        assert entry["schema_version"] < leaderboard.ENV_CONFIG_VERSION
        board = leaderboard.load_yaml(leaderboard.board_path(entry["env"], REPO_ROOT / "leaderboards"))
        assert not any(leaderboard.entry_identity(b) == leaderboard.entry_identity(entry) for b in board["entries"])
    for entry in kept[REFERENCE]:  # the others are still on their boards
        board = leaderboard.load_yaml(leaderboard.board_path(entry["env"], REPO_ROOT / "leaderboards"))
        assert any(b == entry for b in board["entries"])


def _quotable(committed: dict) -> set[str]:
    """Every number the page may quote, as the page writes it: the tables' values and the
    (mean, SD) of every point of the kept curve CSVs."""
    values = set()
    for rows in committed.values():
        for r in rows:
            values.add(f"{r['final_mean']:.2f} ± {r['final_std']:.2f}")
            values.add(f"{r['auc']:.2f}")
            for metric in (r.get("task_metrics") or {}).values():
                values.add(f"{metric['mean']:.2f} ± {metric['std']:.2f}")
            if r.get("steps_to_sac_final") is not None:
                values.add(f"{r['steps_to_sac_final']:,}")
            values.add(f"{r['steps']:,}")
    for csv_path in sorted(p for folder in KEPT for p in (folder / "curves").glob("*.csv")):
        for line in csv_path.read_text().splitlines()[1:]:
            step, mean, std = line.split(",")[:3]
            values.add(f"{float(mean):.2f} ± {float(std):.2f}")
    for record in _breakdowns():  # as harness.reference.breakdown writes its Markdown
        values.add(f"{record['mean_return']:.2f} ± {record['std_return']:.2f}")
        values.add(f"{record['mean_length']:.1f}")
        steps = sum(e["length"] for e in record["episodes"])
        values.add(f"{sum(e['return'] for e in record['episodes']) / steps:.3f}")
        for row in record["terms"].values():
            values.add(f"{row['per_episode_mean']:.2f} ± {row['per_episode_std']:.2f}")
            values.add(f"{row['per_step']:.3f}")
            values.add(f"{abs(row['per_step']):.3f}")  # a loss quoted as "loses 7.231"
            values.add(f"{100 * row['share']:.1f} %")
    return values


def _breakdowns() -> list[dict]:
    return [json.loads(p.read_text()) for folder in KEPT for p in sorted((folder / "reward_breakdown").glob("*.json"))]


def test_every_reward_breakdown_reproduces_its_entry_and_adds_up():
    """The kept breakdowns: one per kept result, each of its entry's best seed, whose episodes
    gave that seed's final return, with terms that add up to every episode's return."""
    from musclebench import leaderboard

    for folder in KEPT:
        records = [json.loads(p.read_text()) for p in sorted((folder / "reward_breakdown").glob("*.json"))]
        assert {(r["agent"], r["env"]) for r in records} == {
            (e["agent"], e["env"]) for e in map(leaderboard.load_yaml, sorted((folder / "results").glob("*.yaml")))}
    for record, folder in [(json.loads(p.read_text()), folder) for folder in KEPT
                           for p in sorted((folder / "reward_breakdown").glob("*.json"))]:
        entry = leaderboard.load_yaml(folder / "results" / record["entry"])
        assert record["matches_entry"] and record["entry_commit"] == entry["git_commit"]
        assert record["mean_return"] == pytest.approx(entry["final_returns"][entry["seeds"].index(record["seed"])])
        assert record["seed"] == entry["seeds"][int(np.argmax(entry["final_returns"]))]
        assert not record["code_dirty"]
        for episode in record["episodes"]:
            assert sum(episode["terms"].values()) == pytest.approx(episode["return"], rel=1e-9, abs=1e-9)


def test_every_number_on_the_results_page_is_quoted_from_the_harness_files():
    import re

    committed: dict[str, list] = {}  # an env of both folders (the walks) keeps the rows of both
    for path in KEPT.values():
        for env, rows in json.loads(path.read_text())["envs"].items():
            committed.setdefault(env, []).extend(rows)
    page = (REPO_ROOT / "docs" / "results.md").read_text()
    tables = "\n".join(path.with_suffix(".md").read_text() for path in KEPT.values())
    agents = {r["agent"] for rows in committed.values() for r in rows}
    for line in page.splitlines():  # the page's table rows are the generated ones, verbatim
        if line.startswith("| ") and line.split("|")[1].strip() in agents:
            assert line in tables.splitlines(), f"docs/results.md row not in tables.md: {line}"
    # the choice block at the top is the tables' choice section, as harness.reference.publish writes it
    from harness.reference.publish import CHOICE_BEGIN, CHOICE_END, choice_section

    block = page[page.index(CHOICE_BEGIN) + len(CHOICE_BEGIN):page.index(CHOICE_END)].strip()
    assert block == choice_section((REPO_ROOT / "docs" / "results" / "tables.md").read_text()), \
        "docs/results.md's choice block is not docs/results/tables.md's: run harness.reference.publish, or write_choice"
    quotable = _quotable(committed)
    pairs = re.findall(r"-?\d[\d,]*\.\d+ ± \d+\.\d+", page)  # a velocity or distance may be negative
    assert pairs, "the page quotes no result"
    for pair in pairs:
        assert pair in quotable, f"docs/results.md quotes {pair!r}, which no harness file says"
    prose = "\n".join(line for line in page.splitlines() if not line.startswith("|"))
    for number in re.findall(r"(?<![\w.])\d{1,3}(?:,\d{3})+(?![\w])", prose):  # step counts in the prose
        assert number in quotable, f"docs/results.md quotes {number!r} steps, which no harness file says"
    for number in re.findall(r"(?<![\d.])-?\d+\.\d{3}(?![\d])|(?<![\d.])-?\d+\.\d %", prose):  # breakdowns
        assert number in quotable, f"docs/results.md quotes {number!r}, which no reward breakdown says"


# ------------------------------------------------------------------ harness.reference.best_seed
def test_the_video_is_of_the_seed_with_the_highest_final_return():
    assert best_seed.best_seed({"seeds": [0, 1, 2], "final_returns": [719.6, 752.96, 665.99]}) == (1, 752.96)
    assert best_seed.best_seed({"seeds": [4, 7], "final_returns": [3.0, 3.0]}) == (4, 3.0)  # ties: the first


def test_record_best_seed_refuses_an_unfinished_run_in_one_line(tmp_path, capsys):
    assert best_seed.main([str(tmp_path), "dynsyn", ENV]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "no result" in err and "dynsyn__MyoHandReorient100.yaml" in err
    assert best_seed.main([str(tmp_path), "sac", "musclebench/Nope-v0"]) == 2
    assert "unknown musclebench environment" in capsys.readouterr().err


def _breakdown_of(entry, seed_index=-1, **changes):
    """A reward breakdown record as harness.reference.breakdown writes it, of one seed."""
    seed, final = entry["seeds"][seed_index], entry["final_returns"][seed_index]
    episodes = [{"eval_seed": 10_000 + i, "return": final, "length": 10,
                 "terms": {"position": -0.5, "bonus": final + 0.5}} for i in range(2)]
    record = {"env": entry["env"], "agent": entry["agent"], "seed": seed, "entry_commit": entry["git_commit"],
              "episodes": episodes, "mean_return": final, "std_return": 0.0, "mean_length": 10.0,
              "matches_entry": True,
              "terms": {"position": {"per_step": -0.05}, "bonus": {"per_step": (final + 0.5) / 10}}}
    return {**record, **changes}


def test_a_reward_breakdown_beside_a_result_becomes_its_table_and_a_wrong_one_is_refused(outs, capsys):
    tmp, (first, second), entries = outs
    folder = first / "reward_breakdown"
    folder.mkdir()
    (folder / "sac__MyoHandReorient100.json").write_text(json.dumps(_breakdown_of(entries["sac"])))
    md = tmp / "tables.md"
    assert report.main([str(first), str(second), "--markdown", str(md), "--figures", str(tmp / "fig")]) == 0
    final = entries["sac"]["final_returns"][-1]
    assert f"| sac | {entries['sac']['seeds'][-1]} | 10.0 | -0.050 | {(final + 0.5) / 10:.3f} | {final / 10:.3f} |" \
        in md.read_text().splitlines()
    rows = {r["agent"]: r for r in json.loads(md.with_suffix(".json").read_text())["envs"][ENV]}
    assert rows["sac"]["breakdown"]["per_step"] == {"position": -0.05, "bonus": (final + 0.5) / 10}
    assert "breakdown" not in rows["dynsyn"]
    assert (tmp / "fig" / "MyoHandReorient100_reward_per_step.png").stat().st_size > 1000
    assert "(fig/MyoHandReorient100_reward_per_step.png)" in md.read_text()
    for wrong, said in ((_breakdown_of(entries["sac"], mean_return=final + 1.0), "does not give seed"),
                        (_breakdown_of(entries["sac"], entry_commit="b" * 40), "is not of the result's entry"),
                        (_breakdown_of(entries["sac"], agent="deprl"), "explains no result given")):
        (folder / "sac__MyoHandReorient100.json").write_text(json.dumps(wrong))
        assert report.main([str(first), str(second), "--markdown", str(md), "--figures", str(tmp / "fig")]) == 2
        assert said in capsys.readouterr().err
    (folder / "sac__MyoHandReorient100.json").write_text("{not json")
    assert report.main([str(first), "--markdown", str(md), "--figures", str(tmp / "fig")]) == 2
    assert "is not a reward breakdown" in capsys.readouterr().err
