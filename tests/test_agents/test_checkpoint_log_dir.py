"""A loaded checkpoint logs where its run now is: a copied run never writes into the original.

The manifest keeps the agent's ``log_dir`` as it was (an absolute path of the machine that
trained it) and, where the logs lie beside the checkpoints, the same folder relative to the
checkpoint root (``agents.common.checkpoint.sb3.LOG_DIR_FROM_ROOT``). A run folder copied to
another place or machine and trained on writes its TensorBoard files, its own periodic
checkpoints and SAR's synergies into the copy; a policy loaded to play writes nothing.
"""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from agents import toy_task
from agents.common.checkpoint import sb3 as sb3_checkpoint
from agents.common.checkpoint.format import CheckpointError
from agents.registry import load_agent
from agents.sac import SACAgent
from agents.sar import SARAgent

CONFIG = dict(net_arch=[16, 16], gradient_steps=1, n_workers=0, buffer_size=2000, learning_starts=32,
              torch_threads=1)


def _saved(log_dir: Path, root: Path, steps: int = 32) -> Path:
    """The step directory of a toy SAC with ``log_dir`` trained ``steps`` steps and saved into ``root``."""
    agent = SACAgent(toy_task.ENV_ID, seed=0, config_overrides=CONFIG, n_envs=2, log_dir=log_dir)
    try:
        agent.learn(steps)
        return agent.save_checkpoint(root)
    finally:
        agent.close()


def _files(folder: Path) -> set[str]:
    return {p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file()}


@pytest.mark.parametrize("layout, logs", [("agent", "."), ("harness", "logs")],
                         ids=["log_dir/checkpoints", "checkpoints-beside-logs"])
def test_a_copied_run_trained_on_logs_into_the_copy(tmp_path, layout, logs):
    run = tmp_path / "run"
    log_dir = run / logs
    step_dir = _saved(log_dir, run / "checkpoints", steps=64)
    manifest = json.loads((step_dir / "manifest.json").read_text())
    assert manifest["log_dir"] == str(log_dir)
    assert manifest[sb3_checkpoint.LOG_DIR_FROM_ROOT] == ("../logs" if logs == "logs" else "..")

    copy = tmp_path / "elsewhere" / "run"
    shutil.copytree(run, copy)
    before = _files(run)
    resumed = load_agent(copy / "checkpoints")
    try:
        assert resumed.log_dir == copy / logs
        resumed.learn(64)
        resumed.save_checkpoint(copy / "checkpoints")
    finally:
        resumed.close()
    assert _files(run) == before  # the original run is untouched
    new = _files(copy) - before
    tensorboard = "tensorboard/" if logs == "." else f"{logs}/tensorboard/"
    assert any(name.startswith(tensorboard) for name in new), new
    assert any(name.startswith("checkpoints/step_") for name in new), new


def test_a_log_folder_away_from_the_checkpoints_stays_where_it_was(tmp_path):
    step_dir = _saved(tmp_path / "logs", tmp_path / "saved" / "here")
    manifest = json.loads((step_dir / "manifest.json").read_text())
    assert manifest[sb3_checkpoint.LOG_DIR_FROM_ROOT] is None
    resumed = load_agent(step_dir)
    try:
        assert resumed.log_dir == tmp_path / "logs"
    finally:
        resumed.close()


def test_a_policy_played_from_a_copy_writes_nothing(tmp_path):
    """SAR past its play phase rebuilds its synergy wrapper on load, which keeps the synergies
    beside the logs of a run that trains: a policy loaded to play keeps none, anywhere."""
    config = {**CONFIG, "play_timesteps": 200, "synergy_dim": 2, "preview_episodes": 2, "collection_episodes": 4}
    agent = SARAgent(toy_task.ENV_ID, seed=0, config_overrides=config, n_envs=2, log_dir=tmp_path / "run")
    try:
        agent.learn(260)
        assert agent.phase == "train"
        agent.save_checkpoint(tmp_path / "run" / "checkpoints")
    finally:
        agent.close()
    copy = tmp_path / "copy"
    shutil.copytree(tmp_path / "run", copy)
    (tmp_path / "run" / "sar_synergies.npz").unlink()
    (copy / "sar_synergies.npz").unlink()
    before_run, before_copy = _files(tmp_path / "run"), _files(copy)
    player = load_agent(copy / "checkpoints", policy_only=True)
    try:
        assert player.log_dir is None and player.phase == "train"
    finally:
        player.close()
    assert _files(tmp_path / "run") == before_run and _files(copy) == before_copy


@pytest.mark.parametrize("relative", ["../../outside", "/etc", "logs", "../a/../../b", 7, "../a\x00b", "../" + "a" * 300])
def test_a_log_folder_that_climbs_out_of_the_run_is_refused(tmp_path, relative):
    step_dir = _saved(tmp_path / "run", tmp_path / "run" / "checkpoints")
    path = step_dir / "manifest.json"
    manifest = json.loads(path.read_text())
    manifest[sb3_checkpoint.LOG_DIR_FROM_ROOT] = relative
    path.write_text(json.dumps(manifest))
    with pytest.raises(CheckpointError, match=sb3_checkpoint.LOG_DIR_FROM_ROOT):
        load_agent(step_dir)
