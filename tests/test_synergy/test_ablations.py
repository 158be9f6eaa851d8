"""The representation ablations of the paper (Section 5, Figure 7) as DynSyn configurations.

``groups: random`` (a seeded random partition into the model's N_g groups, Figure 7b) and
``n_groups: K`` (Algorithm 1's grouping into K groups, Figure 7a, shipped, cached or generated
once), their checks, their training, their result entries with a variant label, and the board
that shows it. Generation here always uses a tiny budget (``generation_steps``, a few hundred
frames) in a temporary cache folder: never the minutes of a 5e5-frame rollout.
"""
from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
import yaml

import musclebench  # noqa: F401  registers the ids
from musclebench import leaderboard, registry
from synergy import Grouping, load_default, store
from synergy.generate import generate, generate_sweep
from synergy.grouping import partition, random_grouping, random_groups, size_matched_groups

from test_synergy import toy_provider

from agents import toy_task  # noqa: E402
from agents.dynsyn.agent import DynSynAgent, resolve_groups  # noqa: E402

LEGS = "musclebench/LegsWalk-v0"
MYOLEGS = "musclebench/MyoLegsWalk-v0"
TOY_CONFIG = dict(net_arch=[64, 64], gradient_steps=1, n_workers=0, buffer_size=20_000, learning_starts=100,
                  learning_rate_schedule="constant", torch_threads=1)


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """A per-user cache of its own: generated groupings land here, never in the user's."""
    folder = tmp_path / "cache"
    monkeypatch.setenv("MUSCLEBENCH_CACHE", str(folder))
    return folder


# ------------------------------------------------------------------------------ the random grouping
def test_random_grouping_is_a_partition_into_n_groups_non_empty_groups():
    for n_muscles, n_groups, seed in ((100, 40, 0), (80, 40, 3), (6, 3, 1), (5, 5, 2), (7, 1, 0)):
        groups = random_groups(n_muscles, n_groups, seed)
        assert len(groups) == n_groups and all(groups)
        assert partition(groups, n_muscles) == groups  # canonical: every index once, sorted
    grouping = random_grouping(100, 40, 0, env=LEGS, model="legs")
    assert isinstance(grouping, Grouping) and grouping.n_groups == 40 and grouping.n_muscles == 100
    assert grouping.params["kind"] == "random" and grouping.params["seed"] == 0


def test_random_grouping_is_reproducible_from_its_seed_and_differs_for_another():
    assert random_groups(100, 40, 7) == random_groups(100, 40, 7)
    assert random_groups(100, 40, 7) != random_groups(100, 40, 8)
    # the same seed in a fresh interpreter: a pure function of (n_muscles, n_groups, seed)
    code = "from synergy.grouping import random_groups; print(random_groups(100, 40, 7))"
    other = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True)
    assert other.stdout.strip() == str(random_groups(100, 40, 7))
    # not the dynamical grouping, and not equal-sized bins
    assert random_groups(100, 40, 0) != load_default(LEGS).groups
    assert len({len(g) for g in random_groups(100, 40, 0)}) > 1


@pytest.mark.parametrize("args, message", [
    ((10, 0, 0), "between 1 and n_muscles"), ((10, 11, 0), "between 1 and n_muscles"),
    ((10, 3, -1), "seed must be >= 0"), ((10, 3.0, 0), "must be an integer"), ((0, 1, 0), "at least 1"),
])
def test_random_grouping_refuses_bad_arguments(args, message):
    with pytest.raises((ValueError, TypeError), match=message):
        random_groups(*args)


# ------------------------------------------------------------------ the size-matched random grouping
def sizes(groups) -> list[int]:
    return sorted((len(g) for g in groups), reverse=True)


def test_size_matched_grouping_has_exactly_the_given_sizes_with_random_members():
    legs = load_default(LEGS).groups
    assert sizes(legs)[:3] == [12, 12, 8]  # DynSyn's Legs grouping: two groups of 12, one of 8...
    for seed in (0, 1, 2):
        groups = size_matched_groups(sizes(legs), seed)
        assert partition(groups, 100) == groups and sizes(groups) == sizes(legs)
        assert groups != legs
    assert size_matched_groups(sizes(legs), 3) == size_matched_groups(sizes(legs)[::-1], 3)  # sizes as a multiset
    assert size_matched_groups(sizes(legs), 3) != size_matched_groups(sizes(legs), 4)
    # a pure function of (sizes, seed): the same in a fresh interpreter
    code = "from synergy.grouping import size_matched_groups; print(size_matched_groups([12, 12, 8] + [1] * 68, 7))"
    other = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True)
    assert other.stdout.strip() == str(size_matched_groups([12, 12, 8] + [1] * 68, 7))
    # unlike the count-matched draw, whose groups are 1 + Binomial(60, 1/40) in size
    assert max(sizes(random_groups(100, 40, 0))) < 12
    # random membership: muscles the DynSyn grouping puts together are mostly apart
    together = sum(len(g) * (len(g) - 1) for g in legs)
    kept = sum(len(set(a) & set(b)) * (len(set(a) & set(b)) - 1) for a in legs
               for b in size_matched_groups(sizes(legs), 0))
    assert kept < 0.5 * together


@pytest.mark.parametrize("args, message", [
    (([3, 0], 0), "sizes must be integers >= 1"), (([], 0), "sizes must be integers >= 1"),
    (([2.0, 1], 0), "sizes must be integers >= 1"), (([2, 1], -1), "seed must be >= 0"),
    (([2, 1], 1.5), "seed must be an integer"),
])
def test_size_matched_grouping_refuses_bad_arguments(args, message):
    with pytest.raises((ValueError, TypeError), match=message):
        size_matched_groups(*args)


def test_size_matched_groups_resolve_from_the_dynsyn_grouping_and_the_seed():
    legs = load_default(LEGS).groups
    assert resolve_groups("random_sized", LEGS, seed=5) == size_matched_groups(sizes(legs), 5)
    assert resolve_groups("random_sized", LEGS, groups_seed=2, seed=5) == size_matched_groups(sizes(legs), 2)
    k20 = store.grouping_for(LEGS, 20, say=None)[0].groups  # a shipped sweep file: Algorithm 1's 20 groups
    assert resolve_groups("random_sized", LEGS, n_groups=20, seed=0) == size_matched_groups(sizes(k20), 0)
    with pytest.raises(ValueError, match="random_sized takes its group sizes"):
        resolve_groups("random_sized", toy_task.ENV_ID, n_muscles=6)


# ------------------------------------------------------------------------ groupings for K groups
def test_one_rollout_clustered_for_several_k_is_each_generation_byte_for_byte():
    kwargs = dict(steps=1000, amplitude=5.0, period=10, restarts=3, seed=2, model_provider=toy_provider)
    sweep = generate_sweep("toy", [2, 4, 6], **kwargs)
    assert [g.n_groups for g in sweep] == [2, 4, 6]
    for grouping in sweep:
        assert grouping.to_text() == generate("toy", groups=grouping.n_groups, **kwargs).to_text()


def test_the_shipped_grouping_serves_its_own_count_without_generating(cache):
    grouping, origin = store.grouping_for(LEGS, 40, say=None)
    assert origin == "shipped" and grouping.groups == load_default(LEGS).groups
    assert not cache.exists()  # nothing generated, nothing cached


def test_shipped_sweep_files_are_algorithm_1_at_the_paper_budget():
    found = 0
    for k in range(1, 101):
        path = store.shipped_sweep_path("legs", k)
        if not path.is_file():
            continue
        found += 1
        grouping = Grouping.load(path)
        assert grouping.model == "legs" and grouping.n_groups == k and grouping.n_muscles == 100
        assert grouping.params["steps"] == 500_000 and grouping.params["seed"] == 0
        assert grouping.params["command"] == (f"python -m agents.dynsyn generate --env {LEGS} --groups {k} "
                                              "--steps 500000 --seed 0")
        assert store.grouping_for(LEGS, k, say=None) == (grouping, "shipped")
    assert found, "no shipped Legs sweep grouping (synergy/groupings/legs_k<K>.json)"


def test_a_generated_grouping_is_cached_by_model_k_and_parameters(cache, shared_assets):
    said = []
    first, origin = store.grouping_for(MYOLEGS, 7, steps=200, say=said.append)
    assert origin == "generated" and first.n_groups == 7 and first.params["steps"] == 200
    assert said and "generating" in said[0] and "200 frames" in said[0]  # the user is told why it waits
    path = store.cache_path(store.generation_parameters("myolegs", 7, 200))
    assert path.is_file() and path.parent == cache / "groupings" and path.name.startswith("myolegs_k7_")
    again, origin = store.grouping_for(MYOLEGS, 7, steps=200, say=said.append)
    assert origin == "cache" and again == first
    # another K or another budget is another file
    assert store.cache_path(store.generation_parameters("myolegs", 8, 200)) != path
    assert store.cache_path(store.generation_parameters("myolegs", 7, 300)) != path
    # a damaged cache file is made again, not trusted
    path.write_text("{not json")
    remade, origin = store.grouping_for(MYOLEGS, 7, steps=200, say=None)
    assert origin == "generated" and remade == first
    with pytest.raises(ValueError, match="between 1 and the number of muscles"):
        store.grouping_for(MYOLEGS, 81, steps=200, say=None)


# ------------------------------------------------------------------------------- the config keys
def test_the_representation_keys_are_checked_when_the_config_is_loaded():
    config = DynSynAgent.load_config(LEGS, {"groups": "random"})
    assert (config.groups, config.n_groups, config.groups_seed) == ("random", None, None)
    default = DynSynAgent.load_config(LEGS)
    assert (default.groups, default.n_groups, default.groups_seed, default.generation_steps) == (None,) * 4
    bad = [
        ({"n_groups": 0}, "'n_groups' must be at least 1"),
        ({"n_groups": 101}, "'n_groups' must be between 1 and the number of muscles (100)"),
        ({"n_groups": "20"}, "'n_groups' must be int | None"),
        ({"groups_seed": 3}, "'groups_seed' applies to groups: random or random_sized only"),
        ({"groups": "random_sized", "groups_seed": -1}, "'groups_seed' must be >= 0"),
        ({"groups": "random_sized", "generation_steps": 500}, "'generation_steps' applies to a generated grouping"),
        ({"groups": "random", "groups_seed": -1}, "'groups_seed' must be >= 0"),
        ({"groups": [[0]], "n_groups": 3}, "a groups list or file has its own number of groups"),
        ({"groups": "random", "generation_steps": 500}, "'generation_steps' applies to a generated grouping"),
        ({"n_groups": 20, "generation_steps": 10}, "at least 100 frames"),
    ]
    for overrides, message in bad:
        with pytest.raises((TypeError, ValueError)) as error:
            DynSynAgent.load_config(LEGS, overrides)
        assert message in str(error.value) and "\n" not in str(error.value), overrides
        assert message in DynSynAgent.check_overrides(LEGS, overrides)  # the harness's --set check, one line


def test_variant_labels_name_the_representation_keys_a_run_changes():
    assert DynSynAgent.variant(LEGS) is None
    assert DynSynAgent.variant(LEGS, {"learning_rate": 1e-4, "n_envs": 4}) is None  # not a representation key
    assert DynSynAgent.variant(LEGS, {"groups": "random"}) == "dynsyn[groups=random]"
    assert DynSynAgent.variant(LEGS, {"groups": "random_sized"}) == "dynsyn[groups=random_sized]"
    assert (DynSynAgent.variant(LEGS, {"groups": "random_sized", "groups_seed": 0})
            == "dynsyn[groups=random_sized,groups_seed=0]")
    assert DynSynAgent.variant(LEGS, {"n_groups": 20}) == "dynsyn[n_groups=20]"
    assert (DynSynAgent.variant(LEGS, {"groups_seed": 3, "groups": "random", "n_groups": 20})
            == "dynsyn[groups=random,n_groups=20,groups_seed=3]")
    assert DynSynAgent.variant(LEGS, {"groups": "/some where/My file.json"}) == "dynsyn[groups=file:My_file.json]"
    assert DynSynAgent.variant(LEGS, {"groups": [[i] for i in range(100)]}).startswith("dynsyn[groups=list:")
    from agents.sac import SACAgent

    assert SACAgent.variant(LEGS, {"learning_rate": 1e-4}) is None


def test_random_groups_resolve_from_the_groups_seed_or_the_training_seed():
    n = registry.get(LEGS).n_muscles
    assert resolve_groups("random", LEGS, seed=5) == random_groups(n, 40, 5)  # N_g of the shipped grouping
    assert resolve_groups("random", LEGS, groups_seed=2, seed=5) == random_groups(n, 40, 2)
    assert resolve_groups("random", LEGS, n_groups=20, seed=0) == random_groups(n, 20, 0)
    with pytest.raises(ValueError, match="needs n_groups"):
        resolve_groups("random", toy_task.ENV_ID, n_muscles=6)


# ------------------------------------------------------------------------------- training
def test_dynsyn_with_random_groups_trains_and_its_checkpoint_keeps_the_partition(tmp_path):
    config = {**TOY_CONFIG, "groups": "random", "n_groups": 3, "weight_start": 0, "weight_rate": 1e-4}
    agent = DynSynAgent(toy_task.ENV_ID, seed=4, config_overrides=config, n_envs=2)
    try:
        assert agent.groups == random_groups(6, 3, 4)  # groups_seed null: the training seed
        agent.learn(300)
        assert agent.num_timesteps >= 300
        action = agent.predict(np.zeros(10, dtype=np.float32))
        assert action.shape == (6,) and np.isfinite(action).all()
        path = agent.save_checkpoint(tmp_path / "ckpt")
    finally:
        agent.close()
    loaded = DynSynAgent.load_checkpoint(path)
    try:
        assert loaded.groups == random_groups(6, 3, 4) and loaded.config.groups == "random"
    finally:
        loaded.close()
    fixed = DynSynAgent(toy_task.ENV_ID, seed=9, config_overrides={**config, "groups_seed": 4}, n_envs=2)
    try:
        assert fixed.groups == random_groups(6, 3, 4)  # groups_seed fixes one partition across training seeds
    finally:
        fixed.close()


def test_dynsyn_with_n_groups_trains_on_a_generated_grouping(cache, shared_assets):
    config = {**TOY_CONFIG, "n_groups": 10, "generation_steps": 200, "learning_starts": 50, "batch_size": 32,
              "buffer_size": 1000}
    agent = DynSynAgent(MYOLEGS, seed=0, config_overrides=config, n_envs=1)
    try:
        expected, origin = store.grouping_for(MYOLEGS, 10, steps=200, say=None)
        assert origin == "cache"  # the agent generated it once, into the cache
        assert agent.groups == expected.groups and len(agent.groups) == 10
        agent.learn(200)
        assert agent.num_timesteps >= 200
    finally:
        agent.close()


# ------------------------------------------------------------------- the harness and the board
def test_a_variant_runs_through_the_harness_and_the_board_names_it(tmp_path, shared_assets):
    from harness import cli as evaluate
    from harness.spec import Layout

    from agents.registry import load_agent

    out = tmp_path / "out"
    argv = ["dynsyn", "--env", MYOLEGS, "--out", str(out), "--steps", "60", "--eval-every", "60", "--seeds", "1",
            "--n-envs", "2", "--eval-episodes", "1", "--no-progress", "--set", "learning_starts=20",
            "--set", "batch_size=32", "--set", "buffer_size=1000", "--set", "n_workers=0",
            "--set", "groups=random"]
    assert evaluate.main(argv) == 0
    result = Layout(out).result("dynsyn", MYOLEGS)
    assert leaderboard.validate_paths([result]) == []
    entry = yaml.safe_load(result.read_text())
    assert entry["agent"] == "dynsyn" and entry["variant"] == "dynsyn[groups=random]"
    assert entry["agent_config"]["groups"] == "random" and entry["agent_config"]["groups_seed"] is None
    # reproducible from the entry: groups_seed null -> the seed's own partition into the shipped N_g
    n_groups = load_default(MYOLEGS).n_groups
    agent = load_agent(Layout(out).seed_dir("dynsyn", MYOLEGS, entry["seeds"][0]) / "checkpoint")
    try:
        assert agent.groups == random_groups(registry.get(MYOLEGS).n_muscles, n_groups, entry["seeds"][0])
    finally:
        agent.close()
    # a bad value is refused before anything runs, in one line
    bad = tmp_path / "bad"
    assert evaluate.main([*argv[:3], "--out", str(bad), "--no-progress", "--set", "n_groups=81"]) == 2
    assert not bad.exists()

    # the board: the variant's own row and legend entry, apart from the plain agent
    plain = dict(entry, agent_config_hash="0" * 12)
    plain.pop("variant")
    boards, docs = tmp_path / "boards", tmp_path / "docs"
    boards.mkdir()
    (boards / "MyoLegsWalk.yaml").write_text(leaderboard.dump_yaml({"env": MYOLEGS, "entries": [entry, plain]}))
    drawn = []
    import matplotlib.axes

    original = matplotlib.axes.Axes.plot

    def spy(self, *args, **kwargs):
        drawn.append((kwargs["label"], kwargs["color"], kwargs["linestyle"]))
        return original(self, *args, **kwargs)

    matplotlib.axes.Axes.plot = spy
    try:
        text = leaderboard.render(boards, docs).read_text()
    finally:
        matplotlib.axes.Axes.plot = original
    rows = [line for line in text.splitlines() if line.startswith("| 1 |") or line.startswith("| 2 |")]
    assert len(rows) == 2
    assert any("| dynsyn\\[groups=random\\] |" in row for row in rows)
    assert any("| dynsyn |" in row for row in rows)
    labels = {label: (color, style) for label, color, style in drawn}
    variant = next(v for k, v in labels.items() if k.startswith("dynsyn[groups=random]"))
    own = next(v for k, v in labels.items() if k.startswith("dynsyn ("))
    assert variant[0] == own[0] == leaderboard.agent_color("dynsyn")  # the agent's colour
    assert own[1] == "-" and variant[1] != "-"  # the plain agent solid, the variant another style


@pytest.mark.slow
def test_both_random_groupings_run_through_the_harness_each_with_its_own_label(tmp_path, shared_assets):
    """groups=random and groups=random_sized: each a harness run with its own variant label,
    the size-matched partition rebuilt from its entry, and one board with a row for each."""
    from harness import cli as evaluate
    from harness.spec import Layout

    from agents.registry import load_agent

    entries = {}
    for kind in ("random", "random_sized"):
        out = tmp_path / kind
        argv = ["dynsyn", "--env", MYOLEGS, "--out", str(out), "--steps", "60", "--eval-every", "60", "--seeds", "1",
                "--n-envs", "2", "--eval-episodes", "1", "--no-progress", "--set", "learning_starts=20",
                "--set", "batch_size=32", "--set", "buffer_size=1000", "--set", "n_workers=0",
                "--set", f"groups={kind}"]
        assert evaluate.main(argv) == 0
        result = Layout(out).result("dynsyn", MYOLEGS)
        assert leaderboard.validate_paths([result]) == []
        entries[kind] = entry = yaml.safe_load(result.read_text())
        assert entry["variant"] == f"dynsyn[groups={kind}]" and entry["agent_config"]["groups"] == kind
        seed = entry["seeds"][0]
        agent = load_agent(Layout(out).seed_dir("dynsyn", MYOLEGS, seed) / "checkpoint")
        try:
            if kind == "random_sized":  # rebuilt from the entry: the shipped grouping's sizes, the seed
                expected = size_matched_groups(sizes(load_default(MYOLEGS).groups), seed)
            else:
                expected = random_groups(registry.get(MYOLEGS).n_muscles, load_default(MYOLEGS).n_groups, seed)
            assert agent.groups == expected
        finally:
            agent.close()
    boards, docs = tmp_path / "boards", tmp_path / "docs"
    boards.mkdir()
    (boards / "MyoLegsWalk.yaml").write_text(
        leaderboard.dump_yaml({"env": MYOLEGS, "entries": [entries["random"], entries["random_sized"]]}))
    text = leaderboard.render(boards, docs).read_text()
    rows = [line for line in text.splitlines() if line.startswith("| 1 |") or line.startswith("| 2 |")]
    assert len(rows) == 2
    assert any("| dynsyn\\[groups=random\\] |" in row for row in rows)
    assert any("| dynsyn\\[groups=random\\_sized\\] |" in row for row in rows), rows  # markdown-escaped
