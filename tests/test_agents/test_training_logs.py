"""The learner's scalars reach TensorBoard: one event file per model, written every LOG_EVERY steps.

SB3 writes its logger only every ``log_interval`` episodes, and the agents passed none, while
its ``tensorboard_log`` opened a new, empty event file at every ``learn()`` call: a harness run
left 30 files of 88 bytes per seed and no training curve. ``agents.common.callbacks.LogScalars``
writes the logger on the agent's own step axis (SAR's training phase continues its play
phase's), and the model keeps one logger for its life.
"""
from __future__ import annotations

import tempfile
from pathlib import Path

import pytest

pytest.importorskip("tensorboard")
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator  # noqa: E402

from agents import toy_task  # noqa: E402
from agents.common import agent as agent_module  # noqa: E402
from agents.sac import SACAgent  # noqa: E402
from agents.sar import SARAgent  # noqa: E402

CONFIG = dict(net_arch=[16, 16], gradient_steps=1, n_workers=0, buffer_size=2000, learning_starts=32,
              torch_threads=1)
EVERY = 100


def _scalars(folder: Path) -> dict[str, list[int]]:
    """Tag -> the steps it was written at, over the event files in ``folder``."""
    accumulator = EventAccumulator(str(folder), size_guidance={"scalars": 0})
    accumulator.Reload()
    return {tag: [event.step for event in accumulator.Scalars(tag)] for tag in accumulator.Tags()["scalars"]}


def test_a_run_in_chunks_writes_one_event_file_with_the_learners_scalars(tmp_path, monkeypatch):
    monkeypatch.setattr(agent_module, "LOG_EVERY", EVERY, raising=False)
    agent = SACAgent(toy_task.ENV_ID, seed=0, config_overrides=CONFIG, n_envs=2, log_dir=tmp_path)
    try:
        for _ in range(3):  # the harness trains between evaluations in chunks like these
            agent.learn(200)
    finally:
        agent.close()
    folder = tmp_path / "tensorboard" / "train"
    files = sorted(folder.glob("events.out.tfevents.*"))
    assert len(files) == 1, files
    scalars = _scalars(folder)
    for tag in ("train/actor_loss", "train/critic_loss", "train/ent_coef", "rollout/ep_rew_mean",
                "rollout/ep_len_mean", "time/fps"):
        assert tag in scalars, sorted(scalars)
    assert scalars["train/actor_loss"] == list(range(EVERY, 601, EVERY))
    assert [p for p in tmp_path.rglob("*") if p.is_file() and p.parent != folder] == []


def test_sars_training_phase_continues_its_play_phases_step_axis(tmp_path, monkeypatch):
    monkeypatch.setattr(agent_module, "LOG_EVERY", EVERY, raising=False)
    config = {**CONFIG, "play_timesteps": 300, "synergy_dim": 2, "preview_episodes": 2, "collection_episodes": 4}
    agent = SARAgent(toy_task.ENV_ID, seed=0, config_overrides=config, n_envs=2, log_dir=tmp_path)
    try:
        agent.learn(600)
        assert agent.phase == "train"
    finally:
        agent.close()
    play = _scalars(tmp_path / "tensorboard" / "play")["train/critic_loss"]
    train = _scalars(tmp_path / "tensorboard" / "train")["train/critic_loss"]
    assert play == [100, 200, 300]
    assert train == [400, 500, 600]


def test_an_agent_without_a_log_folder_writes_no_files(tmp_path, monkeypatch):
    """SB3's own logger, made at every learn() call, leaves an empty SB3-<date> folder in the
    temporary directory each time when it has nowhere to write."""
    monkeypatch.setattr(agent_module, "LOG_EVERY", EVERY, raising=False)
    monkeypatch.chdir(tmp_path)
    temporary = Path(tempfile.gettempdir())
    before = set(temporary.glob("SB3-*"))
    agent = SACAgent(toy_task.ENV_ID, seed=0, config_overrides=CONFIG, n_envs=2)
    try:
        agent.learn(100)
        agent.learn(100)
    finally:
        agent.close()
    assert list(tmp_path.iterdir()) == []
    assert set(temporary.glob("SB3-*")) - before == set()
