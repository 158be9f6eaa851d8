"""``--env-set``: the env's constructor options reach the training envs and the evaluation env, and the entry records them."""
from __future__ import annotations

import yaml

from harness import cli as evaluate

ENV = "musclebench/MyoHandReorient100-v0"
TINY = ["--env", ENV, "--steps", "100", "--eval-every", "100", "--seeds", "1", "--eval-episodes", "1",
        "--n-envs", "1", "--no-progress"]


def test_an_env_option_trains_evaluates_and_is_recorded(tmp_path, monkeypatch):
    import agents.common.agent as agent_module

    built = []
    original = agent_module.make_env
    monkeypatch.setattr(agent_module, "make_env",
                        lambda env_id, wrappers=(), env_options=None: built.append(dict(env_options or {}))
                        or original(env_id, wrappers, env_options))
    out = tmp_path / "out"
    argv = ["sac", *TINY, "--set", "n_workers=0", "--env-set", "bonus_weight=2.5", "--out", str(out)]
    assert evaluate.main(argv) == 0
    assert built and all(options == {"bonus_weight": 2.5} for options in built), built
    entry = yaml.safe_load((out / "results" / "sac__MyoHandReorient100.yaml").read_text())
    assert entry["env_config"]["bonus_weight"] == 2.5  # recorded from the evaluation env
    assert entry["agent_config"]["env_options"] == {"bonus_weight": 2.5}
    assert entry.get("variant") in (None, ""), "an env option is not an agent variant"


def test_an_option_the_env_does_not_take_is_refused_before_anything_runs(tmp_path, capsys):
    out = tmp_path / "out"
    assert evaluate.main(["sac", *TINY, "--env-set", "bonus_wieght=2", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "--env-set on musclebench/MyoHandReorient100-v0" in err and "bonus_wieght" in err
    assert "nothing was run or written" in err and not out.exists()
    assert evaluate.main(["sac", *TINY, "--env-set", "bonus_weight=nan", "--out", str(out)]) == 2
    assert not out.exists()


def test_env_options_keep_a_config_hash_only_when_set():
    from agents.common.config import config_hash
    from agents.registry import load_config

    plain = load_config("sac", ENV)
    assert "env_options" not in plain.as_dict() and plain.env_options == {}
    optioned = load_config("sac", ENV, {"env_options": {"bonus_weight": 2.5}})
    assert config_hash(optioned) != config_hash(plain)
    assert type(plain).from_mapping(plain.as_dict(), agent="sac") == plain
