"""The DynSyn representation (package ``synergy``, Algorithm 1): partition, determinism, known structure,
the grouping file and its errors, the command line, and that it never loads torch."""
from __future__ import annotations

import json
import subprocess
import sys

import mujoco
import numpy as np
import pytest

from musclebench import registry
from synergy import Grouping, GroupingFileError, analysis, cli, default_path, load_default
from synergy.generate import generate
from synergy.grouping import MAX_FILE_BYTES, display_order, group_of_muscle, partition
from synergy.parameters import MODEL_DEFAULTS
from synergy.rollout import Simulation, rollout
from synergy.similarity import SIMILARITIES, distance_matrix, similarity_matrix

# Two independent hinges. Hinge 1 carries two flexors (tendon length grows with the angle, at
# different moment arms) and two extensors; hinge 2 one flexor and one extensor. Muscles that
# pull the same way on the same joint have identical normalized lengths, so with four groups
# the grouping must be {flexors 1}, {extensors 1}, {flexor 2}, {extensor 2}.
TOY_XML = """
<mujoco model="toy">
  <option timestep="0.002"/>
  <worldbody>
    <body name="link1" pos="0 0 1">
      <joint name="hinge1" type="hinge" axis="0 1 0" range="-1 1" limited="true" damping="0.1"/>
      <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02" mass="0.5"/>
    </body>
    <body name="link2" pos="1 0 1">
      <joint name="hinge2" type="hinge" axis="0 1 0" range="-1 1" limited="true" damping="0.1"/>
      <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02" mass="0.5"/>
    </body>
  </worldbody>
  <tendon>
    <fixed name="flexor1a"><joint joint="hinge1" coef="0.10"/></fixed>
    <fixed name="flexor1b"><joint joint="hinge1" coef="0.05"/></fixed>
    <fixed name="extensor1a"><joint joint="hinge1" coef="-0.10"/></fixed>
    <fixed name="extensor1b"><joint joint="hinge1" coef="-0.07"/></fixed>
    <fixed name="flexor2"><joint joint="hinge2" coef="0.10"/></fixed>
    <fixed name="extensor2"><joint joint="hinge2" coef="-0.10"/></fixed>
  </tendon>
  <actuator>
    <muscle name="m_flexor1a" tendon="flexor1a"/>
    <muscle name="m_flexor1b" tendon="flexor1b"/>
    <muscle name="m_extensor1a" tendon="extensor1a"/>
    <muscle name="m_extensor1b" tendon="extensor1b"/>
    <muscle name="m_flexor2" tendon="flexor2"/>
    <muscle name="m_extensor2" tendon="extensor2"/>
  </actuator>
</mujoco>
"""
TOY_EXPECTED = [[0, 1], [2, 3], [4], [5]]


def toy_provider(seed: int) -> Simulation:
    return Simulation.from_model(mujoco.MjModel.from_xml_string(TOY_XML), label="toy")


def toy(**kwargs) -> Grouping:
    kwargs = {"groups": 4, "steps": 2000, "amplitude": 5.0, "period": 10, "restarts": 5, **kwargs}
    return generate("toy", model_provider=toy_provider, **kwargs)


def test_toy_model_groups_by_joint_and_direction():
    rep = toy(seed=0)
    assert rep.groups == TOY_EXPECTED
    assert rep.muscles == ("m_flexor1a", "m_flexor1b", "m_extensor1a", "m_extensor1b", "m_flexor2", "m_extensor2")
    assert rep.params["randomized_dofs"] == 2 and rep.params["held_joints"] == []


def test_partition_and_canonical_order():
    rep = toy(groups=3, seed=2)
    flat = sorted(i for g in rep.groups for i in g)
    assert flat == list(range(6))
    assert all(g == sorted(g) for g in rep.groups)
    assert [g[0] for g in rep.groups] == sorted(g[0] for g in rep.groups)
    assert all(m in g for m, g in zip(rep.medoids, rep.groups))
    assert np.array_equal(rep.group_of_muscle[rep.medoids], np.arange(3))


def test_same_seed_same_bytes_and_round_trip(tmp_path):
    a = toy(seed=3).save(tmp_path / "a.json")
    b = toy(seed=3).save(tmp_path / "b.json")
    assert a.read_bytes() == b.read_bytes()
    loaded = Grouping.load(a)
    assert loaded.groups == TOY_EXPECTED and loaded.muscles == toy(seed=3).muscles
    assert loaded.to_dict() == json.loads(a.read_text())


def test_rollout_prefix_property():
    """A shorter rollout with the same seed is the prefix of a longer one (convergence analysis)."""
    short, _, _ = rollout("toy", steps=300, seed=4, amplitude=5.0, period=10, model_provider=toy_provider)
    long, _, _ = rollout("toy", steps=700, seed=4, amplitude=5.0, period=10, model_provider=toy_provider)
    other, _, _ = rollout("toy", steps=300, seed=5, amplitude=5.0, period=10, model_provider=toy_provider)
    assert np.array_equal(short, long[:300])
    assert not np.array_equal(short, other)


def test_similarity_matches_the_per_segment_definition():
    rng = np.random.default_rng(0)
    lengths = rng.random((1050, 5)).astype(np.float32) + 1.0
    lengths[:, 4] = lengths[:, 0] * 2 + 3  # same shape as muscle 0: similarity 1
    got = similarity_matrix(lengths, segment_length=100, chunk_segments=3)
    used = lengths[:1000]
    x = (used - used.min(0)) / (used.max(0) - used.min(0))
    expected = np.zeros((5, 5))
    for k in range(10):
        seg = x[k * 100:(k + 1) * 100].astype(np.float64)
        norms = np.linalg.norm(seg, axis=0)
        expected += seg.T @ seg / np.outer(norms, norms)
    expected /= 10
    np.testing.assert_allclose(got, expected, atol=1e-5)
    assert got[0, 4] == pytest.approx(1.0, abs=1e-5)
    distance = distance_matrix(got)
    assert (distance >= 0).all() and (np.diag(distance) == 0).all()


@pytest.mark.parametrize("kind", ["cosine", "pearson"])
def test_similarity_does_not_depend_on_the_callers_blas_threads(kind):
    """The same bits under one BLAS thread and under two: a worker process that inherits another
    thread setting computes the serial analysis's matrix (on a CPU running OpenBLAS's Haswell
    kernel the unpinned products differed by 1.5e-7 between the two)."""
    from threadpoolctl import threadpool_limits

    lengths = np.random.default_rng(0).random((100 * 200, 80))
    with threadpool_limits(limits=2):
        two = similarity_matrix(lengths, kind=kind)
    with threadpool_limits(limits=1):
        one = similarity_matrix(lengths, kind=kind)
    assert np.array_equal(one, two)


def test_pearson_similarity_is_the_mean_segment_correlation():
    rng = np.random.default_rng(2)
    lengths = rng.random((1000, 4)).astype(np.float32)
    lengths[:, 3] = 5.0 - 2.0 * lengths[:, 1]  # antagonist of muscle 1: correlation -1
    got = similarity_matrix(lengths, segment_length=100, chunk_segments=4, kind="pearson")
    expected = np.mean([np.corrcoef(lengths[k * 100:(k + 1) * 100].T.astype(np.float64)) for k in range(10)], axis=0)
    np.testing.assert_allclose(got, expected, atol=1e-5)
    assert got[1, 3] == pytest.approx(-1.0, abs=1e-5)
    assert distance_matrix(got)[1, 3] == pytest.approx(2.0, abs=1e-5)


def test_pearson_separates_muscles_that_only_share_an_end_of_their_range():
    """Two independent muscles that each sit near the top of their range most of the time:
    the non-centred cosine calls them alike, the centred correlation does not."""
    rng = np.random.default_rng(3)
    frames = 2000
    dips = rng.random((frames, 2)) < 0.1  # short independent excursions away from the top
    lengths = np.where(dips, rng.random((frames, 2)), 1.0).astype(np.float32)
    lengths[0], lengths[1] = 0.0, 1.0  # both span [0, 1]
    cosine = similarity_matrix(lengths, segment_length=100)
    pearson = similarity_matrix(lengths, segment_length=100, kind="pearson")
    assert cosine[0, 1] > 0.8
    assert abs(pearson[0, 1]) < 0.2


def test_pearson_keeps_the_toy_structure_and_records_itself():
    rep = toy(seed=0, similarity="pearson")
    assert rep.groups == TOY_EXPECTED
    assert "Pearson" in rep.params["similarity"]
    assert toy(seed=0).params["similarity"].startswith("mean over segments of the non-centred cosine")
    with pytest.raises(ValueError, match="unknown similarity 'spearman'"):
        toy(similarity="spearman")
    with pytest.raises(ValueError, match="unknown similarity"):
        similarity_matrix(np.zeros((200, 2), dtype=np.float32), kind="cos")


def test_centred_still_segment_contributes_zero():
    lengths = np.random.default_rng(4).random((300, 2)).astype(np.float32)
    lengths[100:200, 1] = 0.7  # muscle 1 does not move in the second segment
    pearson = similarity_matrix(lengths, segment_length=100, kind="pearson")
    first = np.corrcoef(lengths[:100].T)[0, 1]
    third = np.corrcoef(lengths[200:].T)[0, 1]
    assert pearson[0, 1] == pytest.approx((first + third) / 3, abs=1e-5)


def test_constant_muscle_is_far_from_everything():
    lengths = np.random.default_rng(1).random((200, 3)).astype(np.float32)
    lengths[:, 2] = 0.5
    similarity = similarity_matrix(lengths, segment_length=100)
    assert np.all(similarity[2] == 0)


def test_bad_input_errors():
    with pytest.raises(KeyError, match="unknown musclebench environment"):
        generate("musclebench/NoSuchEnv-v0", steps=200)
    with pytest.raises(ValueError, match="between 1 and the number of muscles \\(6\\)"):
        toy(groups=7)
    with pytest.raises(ValueError, match="at least 1"):
        toy(groups=0)
    with pytest.raises(ValueError, match="fewer than one segment of 100 frames"):
        toy(steps=99)
    with pytest.raises(TypeError, match="integer"):
        toy(groups=2.5)
    with pytest.raises(ValueError, match="restarts"):
        toy(restarts=0)
    with pytest.raises(ValueError, match="fewer than one segment"):
        similarity_matrix(np.zeros((50, 3), dtype=np.float32))


def test_load_rejects_a_broken_partition(tmp_path):
    data = toy(seed=0).to_dict()
    data["groups"] = [[0, 1], [2, 3], [4]]  # muscle 5 missing
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    with pytest.raises(GroupingFileError, match="partition"):
        Grouping.load(path)


def _bad_files():
    good = toy(seed=0).to_dict()
    yield "not JSON", "{not json", "invalid JSON"
    yield "not an object", "[1, 2, 3]", "not a DynSyn grouping"
    yield "missing keys", json.dumps({k: v for k, v in good.items() if k != "groups"}), "missing keys \\['groups'\\]"
    yield "repeated muscle", json.dumps({**good, "groups": [[0, 1], [1, 2, 3], [4], [5]]}), "partition"
    yield "unsorted groups", json.dumps({**good, "groups": [[2, 3], [0, 1], [4], [5]]}), "sorted by their first index"
    yield "float index", json.dumps({**good, "groups": [[0, 1.0], [2, 3], [4], [5]]}), "muscle indices must be integers, got 1.0"
    yield "medoid outside", json.dumps({**good, "medoids": [2, 2, 4, 5]}), "medoid"
    yield "wrong count", json.dumps({**good, "n_muscles": 7}), "n_muscles is 7 but the file lists 6"
    yield "future format", json.dumps({**good, "format_version": 2}), "format_version 2"
    yield "names", json.dumps({**good, "muscles": [1, 2, 3, 4, 5, 6]}), "list of muscle names"


@pytest.mark.parametrize("case", list(_bad_files()), ids=lambda case: case[0])
def test_a_bad_grouping_file_gets_one_clear_line(tmp_path, case):
    _, text, expected = case
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(GroupingFileError, match=expected) as raised:
        Grouping.load(path)
    message = str(raised.value)
    assert "\n" not in message and message.startswith(str(path)), message
    assert isinstance(raised.value, ValueError)


def test_loading_is_bounded(tmp_path):
    path = tmp_path / "huge.json"
    path.write_bytes(b" " * (MAX_FILE_BYTES + 1))
    with pytest.raises(GroupingFileError, match=f"larger than {MAX_FILE_BYTES} bytes"):
        Grouping.load(path)
    with pytest.raises(FileNotFoundError):
        Grouping.load(tmp_path / "missing.json")


def test_partition_and_group_of_muscle_are_one_definition():
    assert partition([[3, 0], [5, 1, 4], [2]], 6) == [[0, 3], [1, 4, 5], [2]]
    assert group_of_muscle([[0, 3], [1, 4, 5], [2]], 6).tolist() == [0, 1, 2, 0, 1, 1]
    with pytest.raises(ValueError, match="partition of the 6 muscle indices.*missing \\[5\\]"):
        partition([[0, 1], [2, 3, 4]], 6)
    with pytest.raises(ValueError, match="^legs: groups must not be empty"):
        partition([[0, 1], []], 2, label="legs")
    rep = toy(seed=0)
    assert np.array_equal(rep.same_group(), analysis.same_group_matrix(rep.groups, 6))
    assert rep.same_group()[0, 1] == 1 and rep.same_group()[0, 2] == 0


def test_shipped_files_are_what_saving_their_grouping_writes(tmp_path):
    for model in sorted({entry.model for entry in registry.entries()}):
        path = default_path(model)
        if path.is_file():
            grouping = Grouping.load(path)
            assert grouping.save(tmp_path / f"{model}.json").read_bytes() == path.read_bytes(), model


def test_import_synergy_never_loads_torch():
    """The representation is torch-free: importing every module loads no learner and no harness."""
    modules = ["synergy", "synergy.grouping", "synergy.parameters", "synergy.rollout", "synergy.similarity",
               "synergy.clustering", "synergy.generate", "synergy.analysis", "synergy.figures", "synergy.cli"]
    code = (
        "import importlib, json, sys\n"
        f"for name in {modules!r}:\n"
        "    importlib.import_module(name)\n"
        "print(json.dumps(sorted(m for m in sys.modules if m.split('.')[0] in "
        "('torch', 'stable_baselines3', 'agents', 'harness'))))\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert json.loads(result.stdout.strip().splitlines()[-1]) == []


def test_symmetry_counts():
    names = ("a_r", "b_r", "a_l", "b_l", "c_r")
    assert analysis.symmetry([[0, 1], [2, 3], [4]], names) == {
        "groups": 3, "groups_with_both_legs": 0, "one_leg_groups": 3, "one_leg_groups_with_mirror": 2}
    assert analysis.symmetry([[0, 2], [1, 3], [4]], names)["groups_with_both_legs"] == 2
    order = display_order(names)
    assert [names[i] for i in order] == ["a_l", "b_l", "a_r", "b_r", "c_r"]


def test_defaults_table_covers_every_registered_model():
    models = {entry.model for entry in registry.entries()}
    assert models <= set(MODEL_DEFAULTS)
    assert MODEL_DEFAULTS["fullbody"].groups == 100
    assert MODEL_DEFAULTS["myohand"].amplitude == 100.0


def test_myolegs_short_generation_is_a_partition_and_holds_the_root(shared_assets):
    rep = generate("musclebench/MyoLegsWalkHilly-v0", steps=300, seed=0, restarts=2)
    assert rep.env == "musclebench/MyoLegsWalk-v0" and rep.model == "myolegs"  # the standard task's model
    assert sorted(i for g in rep.groups for i in g) == list(range(80)) and rep.n_groups == 40
    assert rep.params["held_joints"] == ["root"] and rep.params["randomized_dofs"] == 28
    assert "--steps 300" in rep.params["command"]


def test_shipped_groupings_load_and_match_the_registry():
    for model in sorted({entry.model for entry in registry.entries()}):
        entry = next(e for e in registry.entries() if e.model == model and e.standard is None)
        if not default_path(model).is_file():
            continue
        rep = load_default(entry.id)
        assert rep.model == model and len(rep.muscles) == entry.n_muscles
        assert rep.n_groups == rep.params["groups"]
        assert rep.params["command"].startswith("python -m agents.dynsyn generate")


def test_command_line_writes_the_file(tmp_path, shared_assets):
    out = tmp_path / "g.json"
    result = subprocess.run(
        [sys.executable, "-m", "agents.dynsyn", "generate", "--env", "musclebench/MyoLegsWalk-v0", "--steps", "200",
         "--groups", "10", "--restarts", "2", "--quiet", "--out", str(out)],
        capture_output=True, text=True, check=False,
    )
    assert result.returncode == 0, result.stderr
    rep = Grouping.load(out)
    assert rep.n_groups == 10 and rep.params["steps"] == 200
    bad = subprocess.run(  # the package's own entry point: the same command line
        [sys.executable, "-m", "synergy", "generate", "--env", "musclebench/MyoLegsWalk-v0", "--steps", "200",
         "--groups", "81", "--quiet", "--out", str(tmp_path / "h.json")],
        capture_output=True, text=True, check=False,
    )
    assert bad.returncode == 2 and "number of muscles (80)" in bad.stderr


@pytest.mark.parametrize("similarity", ["cosine", "pearson"])
def test_analyze_writes_figures_and_a_consistent_summary(tmp_path, shared_assets, similarity):
    out = tmp_path / similarity
    summary = analysis.analyze(
        "musclebench/MyoLegsWalk-v0", out, max_steps=300, seeds=2, workers=1, k_max=5,
        criterion_restarts=1, restarts=2, similarity=similarity, progress=False,
    )
    for name in ("grouping_matrix", "grouping_matrix_sizes", "convergence", "cluster_count", "tsne"):
        assert (out / f"{name}.png").stat().st_size > 1000, name
    assert json.loads((out / "summary.json").read_text()) == json.loads(json.dumps(summary))
    assert summary["sample_sizes"] == [100, 200, 300] and summary["frobenius_to_largest"][-1] == 0.0
    assert summary["similarity"] == similarity and summary["n_muscles"] == 80
    assert summary["criterion_k"] == [2, 3, 4, 5] and len(summary["criterion_max_mean"]) == 4
    assert all(hi >= lo for hi, lo in zip(summary["criterion_max_mean"], summary["criterion_min_mean"]))
    assert len(summary["groups_with_both_legs_per_seed"]) == 2
    assert sorted(i for g in summary["groups_seed0"] for i in g) == list(range(80)) and len(summary["muscles"]) == 80
    assert ("--similarity pearson" in summary["command"]) == (similarity == "pearson")


def test_analyze_in_parallel_gives_the_serial_result(tmp_path, shared_assets):
    kwargs = {"max_steps": 200, "seeds": 2, "k_max": 3, "criterion_restarts": 1, "restarts": 2, "progress": False}
    serial = analysis.analyze("musclebench/MyoLegsWalk-v0", tmp_path / "serial", workers=1, **kwargs)
    parallel = analysis.analyze("musclebench/MyoLegsWalk-v0", tmp_path / "parallel", workers=2, **kwargs)
    for key in ("frobenius_to_largest", "criterion_max_mean", "criterion_min_mean", "groups_with_both_legs_per_seed"):
        assert serial[key] == parallel[key], key
    with pytest.raises(ValueError, match="seeds must be at least 1"):
        analysis.analyze("musclebench/MyoLegsWalk-v0", tmp_path / "bad", max_steps=200, seeds=0)
    with pytest.raises(ValueError, match="at least 100 frames"):
        analysis.analyze("musclebench/MyoLegsWalk-v0", tmp_path / "bad", max_steps=50, seeds=1)


def test_command_line_offers_every_similarity():
    assert cli.SIMILARITY_CHOICES == tuple(SIMILARITIES)
    args = cli.parser().parse_args(["generate", "--env", "x", "--out", "y", "--similarity", "pearson"])
    assert args.similarity == "pearson"
