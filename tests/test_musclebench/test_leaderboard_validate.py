"""Leaderboard validation (musclebench.leaderboard.validate, .schema, .yamlio): every problem of a
board or a result entry named by file, entry and field in one line; schema versions 1 to 3, variants,
the recorded env configuration."""
from __future__ import annotations

import copy

import pytest
import yaml

from leaderboard_helpers import board, make_entry, make_v2_entry, problems_of, recorded, write
from musclebench import leaderboard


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


def test_dump_round_trips_numpy_scalars(tmp_path):
    import numpy as np

    entry = make_entry(mean=np.float64(12.0), steps=np.int64(2000))
    path = leaderboard.write_yaml_atomic(tmp_path / "r.yaml", entry)
    loaded = leaderboard.load_yaml(path)
    assert loaded == make_entry() and leaderboard.validate_paths([path]) == []
    assert copy.deepcopy(loaded)["steps"] == 2000


# ------------------------------------------------------------------------------ schema version 2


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
        (make_v2_entry(protocol={**make_v2_entry()["protocol"], "resumed_at": [[2000], []],
                                 "resumed_exactly": [[True, True], []]}),
         "protocol.resumed_exactly': must be one list of true/false per seed, as long as its resumed_at"),
        (make_v2_entry(protocol={**make_v2_entry()["protocol"], "resumed_at": [[2000], []],
                                 "resumed_exactly": [["yes"], []]}),
         "protocol.resumed_exactly': must be one list of true/false per seed"),
        (make_v2_entry(protocol={**make_v2_entry()["protocol"], "resumed_exactly": [[], []]}),
         "protocol.resumed_exactly': needs protocol.resumed_at beside it"),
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
    entry["protocol"]["resumed_exactly"] = [[True, False], []]  # whether each resume continued its episodes
    assert leaderboard.validate_entry(entry) == []


# -------------------------------------------------------------------------------------- variants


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


# ------------------------------------------------------------------------- the env configuration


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
