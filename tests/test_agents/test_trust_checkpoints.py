"""Checkpoints and run folders under tampering (docs/trust.md).

Nothing of a checkpoint is unpickled as code; every file is checked against the manifest; a
corrupt latest checkpoint falls back to the previous kept one; a missing progress.json is an
error, never a silent restart; a second process on the same run is refused.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import torch as th

from agents import toy_task
from agents.common.checkpoint.format import CheckpointError, verify_checkpoint
from agents.registry import load_agent as load_checkpoint
from harness.spec import PROGRESS_FILE, HarnessError, Layout
from harness.runner import run
from agents.sac import SACAgent
from agents.sar import Synergies

REPO = Path(__file__).resolve().parents[2]
CONFIG = dict(net_arch=[16, 16], gradient_steps=1, n_workers=0, buffer_size=2_000, learning_starts=50,
              learning_rate_schedule="constant", torch_threads=1, checkpoint_keep=2)


@pytest.fixture(scope="module")
def two_checkpoints(tmp_path_factory):
    """A checkpoint root holding two kept checkpoints, at steps 100 and 200."""
    root = tmp_path_factory.mktemp("checkpoints")
    agent = SACAgent(toy_task.ENV_ID, seed=0, config_overrides=CONFIG, n_envs=2)
    try:
        agent.learn(100)
        agent.save_checkpoint(root)
        agent.learn(100)
        agent.save_checkpoint(root)
        weights = {k: v.clone() for k, v in agent.model.policy.state_dict().items()}
    finally:
        agent.close()
    assert sorted(p.name for p in root.glob("step_*")) == ["step_000000000100", "step_000000000200"]
    return root, weights


def copy_root(source: Path, dest: Path) -> Path:
    import shutil

    shutil.copytree(source, dest)
    return dest


def test_manifest_lists_every_file_with_its_sha256(two_checkpoints):
    root, _ = two_checkpoints
    step = root / "step_000000000200"
    manifest = verify_checkpoint(step)
    listed = set(manifest["files"])
    on_disk = {p.relative_to(step).as_posix() for p in step.rglob("*") if p.is_file() and p.name != "manifest.json"}
    assert listed == on_disk and "state.pt" in listed and any(n.startswith("replay_main/") for n in listed)
    assert all(len(f["sha256"]) == 64 for f in manifest["files"].values())


def test_intact_checkpoint_loads_with_its_weights(two_checkpoints, capsys):
    root, weights = two_checkpoints
    agent = load_checkpoint(root)
    try:
        assert agent.num_timesteps == 200
        for key, value in agent.model.policy.state_dict().items():
            assert th.equal(value, weights[key]), key
    finally:
        agent.close()
    assert "warning" not in capsys.readouterr().err


def flip_bytes(path: Path, count: int = 64) -> None:
    data = bytearray(path.read_bytes())
    start = len(data) // 2
    for i in range(start, start + count):
        data[i] ^= 0xFF
    path.write_bytes(bytes(data))


@pytest.mark.parametrize("damage", ["flipped state.pt", "truncated replay", "no manifest", "pointer garbage"])
def test_corrupt_latest_checkpoint_falls_back_to_the_previous_one(two_checkpoints, tmp_path, capsys, damage):
    root = copy_root(two_checkpoints[0], tmp_path / "checkpoints")
    latest = root / "step_000000000200"
    if damage == "flipped state.pt":
        flip_bytes(latest / "state.pt")
    elif damage == "truncated replay":
        # a chunk the second save wrote (rows 50-100 went into it), not one it hardlinked from the
        # first: a shared chunk is damaged in both (tests/test_agents/test_checkpoint_chunks.py)
        replay = latest / "replay_main" / "observations.00000.npy"
        saved = two_checkpoints[0] / "step_000000000200" / "replay_main" / replay.name
        assert not os.path.samefile(saved, two_checkpoints[0] / "step_000000000100" / "replay_main" / replay.name)
        replay.write_bytes(replay.read_bytes()[:-100])
    elif damage == "no manifest":
        (latest / "manifest.json").unlink()
    else:
        flip_bytes(latest / "state.pt")
        (root / "latest.json").write_text("{not json")
    agent = load_checkpoint(root)
    try:
        assert agent.num_timesteps == 100
    finally:
        agent.close()
    err = capsys.readouterr().err
    assert f"checkpoint {latest} is not usable" in err
    assert "resuming from the previous checkpoint" in err and "step_000000000100" in err


def test_no_usable_checkpoint_is_an_error_naming_each_problem(two_checkpoints, tmp_path):
    root = copy_root(two_checkpoints[0], tmp_path / "checkpoints")
    flip_bytes(root / "step_000000000200" / "state.pt")
    (root / "step_000000000100" / "state.pt").write_bytes(b"")
    with pytest.raises(CheckpointError) as info:
        load_checkpoint(root)
    message = str(info.value)
    assert "\n" not in message
    assert "step_000000000200/state.pt is corrupt: sha256" in message
    assert "step_000000000100/state.pt has 0 bytes" in message and "delete the run's folder" in message


class _RunsCode:
    """Unpickling this calls Path.touch on the marker: what a crafted state.pt would do."""

    def __init__(self, marker: Path):
        self.marker = marker

    def __reduce__(self):
        return (Path.touch, (self.marker,))


def test_a_pickled_code_checkpoint_does_not_run_code(two_checkpoints, tmp_path):
    root = copy_root(two_checkpoints[0], tmp_path / "checkpoints")
    marker = tmp_path / "code-ran"
    for step in root.glob("step_*"):
        # The attacker rewrites state.pt and, knowing the format, its manifest entry too.
        state = th.load(step / "state.pt", weights_only=True)
        state["extra"] = {"payload": _RunsCode(marker)}
        th.save(state, step / "state.pt")
        manifest = json.loads((step / "manifest.json").read_text())
        import hashlib

        data = (step / "state.pt").read_bytes()
        manifest["files"]["state.pt"] = {"size": len(data), "sha256": hashlib.sha256(data).hexdigest()}
        (step / "manifest.json").write_text(json.dumps(manifest))
        verify_checkpoint(step)  # the files match their manifest: only the content is hostile
    with pytest.raises(CheckpointError, match="objects other than tensors and plain data; refused without running"):
        load_checkpoint(root)
    assert not marker.exists()


def test_sar_synergies_are_stored_as_plain_data(tmp_path):
    rng = np.random.default_rng(0)
    activations = rng.uniform(0, 1, (400, 10))
    synergies = Synergies.fit(activations, 3, seed=0, threshold=2.0)
    path = tmp_path / "synergies.npz"
    synergies.save(path)
    with np.load(path, allow_pickle=False) as archive:  # readable without pickle at all
        assert "__plain__" in archive.files
    again = Synergies.load(path)
    np.testing.assert_array_equal(again.matrix, synergies.matrix)
    np.testing.assert_allclose(again.transform(activations), synergies.transform(activations), rtol=0, atol=0)
    # the checkpoint form goes through torch's weights-only loader
    from agents.common.checkpoint.format import decode, encode

    th.save(encode({"extra": synergies.to_state()}), tmp_path / "s.pt")
    state = decode(th.load(tmp_path / "s.pt", weights_only=True))
    rebuilt = Synergies.from_state(state["extra"])
    np.testing.assert_allclose(rebuilt.inverse(np.ones((2, 3))), synergies.inverse(np.ones((2, 3))))


# --------------------------------------------------------------------------- the harness


def test_missing_progress_beside_a_checkpoint_is_an_error_not_a_restart(tmp_path):
    from harness_sources import ENV, LinearSource, spec

    with pytest.raises(KeyboardInterrupt):
        run(spec(tmp_path, seeds=(0,)), LinearSource(crash_at=(0, 2)))
    seed_dir = Layout(tmp_path).seed_dir("linear", ENV, 0)
    (seed_dir / PROGRESS_FILE).unlink()
    report = run(spec(tmp_path, seeds=(0,), resume=True), LinearSource())
    assert not report.ok
    assert f"has a checkpoint but no {PROGRESS_FILE}" in report.failures[0].error
    assert not (seed_dir / PROGRESS_FILE).exists()  # nothing was trained again from step 0


HOLD_LOCK = """
import sys, time
from pathlib import Path
from harness.protocol import folder_lock
with folder_lock(Path(sys.argv[1]), "the run"):
    print("locked", flush=True)
    time.sleep(60)
"""


def test_a_second_process_on_the_same_run_is_refused(tmp_path):
    from harness_sources import ENV, LinearSource, spec

    run_dir = Layout(tmp_path).run_dir("linear", ENV)
    holder = subprocess.Popen([sys.executable, "-c", HOLD_LOCK, str(run_dir)], stdout=subprocess.PIPE, text=True,
                              cwd=REPO, env={**os.environ, "PYTHONPATH": str(REPO)})
    try:
        assert holder.stdout.readline().strip() == "locked"
        started = time.perf_counter()
        with pytest.raises(HarnessError) as info:
            run(spec(tmp_path, resume=True), LinearSource())
        assert time.perf_counter() - started < 10
        message = str(info.value)
        assert "\n" not in message and "in use by another process" in message and f"pid {holder.pid}" in message
        assert not (run_dir / "seed_0").exists()  # nothing was trained beside the first process
    finally:
        holder.kill()
        holder.wait()
    # the kernel released the lock with the process: the run can go on now
    assert run(spec(tmp_path, resume=True), LinearSource()).ok


def test_an_agent_class_loads_only_its_own_checkpoints(tmp_path):
    """``SACAgent.load_checkpoint`` on a DynSyn checkpoint refuses, naming both; the registry loads any."""
    from agents.common.checkpoint.format import WrongAgentError
    from agents.dynsyn.agent import DynSynAgent
    from agents.sac import SACAgent

    agent = DynSynAgent(toy_task.ENV_ID, seed=0, n_envs=2, config_overrides=dict(
        CONFIG, groups=[[0, 1], [2, 3], [4, 5]]))
    try:
        agent.learn(200)
        agent.save_checkpoint(tmp_path / "ckpt")
    finally:
        agent.close()
    with pytest.raises(WrongAgentError, match="holds a 'dynsyn' agent, not 'sac'"):
        SACAgent.load_checkpoint(tmp_path / "ckpt")
    restored = load_checkpoint(tmp_path / "ckpt")
    try:
        assert type(restored) is DynSynAgent and restored.num_timesteps == 200
    finally:
        restored.close()


def _trained(name: str, root: Path):
    """A checkpoint of ``name`` on the toy task, 4 envs, taken after 300 steps (SAR: in its
    training phase, on the synergies of a 200-step play phase; DynSyn: with its weights open)."""
    from agents.registry import make_agent

    extra = {"sac": {}, "dynsyn": {"groups": toy_task.GROUPS, "weight_start": 0, "weight_rate": 1e-3},
             "sar": {"play_timesteps": 200, "synergy_dim": 3, "preview_episodes": 10, "collection_episodes": 30},
             "deprl": {"intervention_proba": 0.5, "test_episode_every": 0,
                       "dep_sensors": list(range(4, 10))}}[name]  # the toy task observes no muscle lengths
    agent = make_agent(name, toy_task.ENV_ID, seed=2, n_envs=4, config_overrides={**CONFIG, **extra})
    try:
        agent.learn(300)
        agent.save_checkpoint(root)
    finally:
        agent.close()
    return root


@pytest.mark.parametrize("name", ["sac", "dynsyn", "sar", "deprl"])
def test_a_policy_only_load_plays_the_same_policy_without_the_replay(name, tmp_path):
    """``policy_only``: the full load's actions, from ``state.pt`` alone, with one env and no
    replay (what a video or a reward breakdown beside a training run needs); it cannot train."""
    root = _trained(name, tmp_path / "ckpt")
    step = next(root.glob("step_*"))
    full = load_checkpoint(root)
    observations = np.random.default_rng(0).normal(size=(8, *full.vec_env.observation_space.shape)).astype(np.float32)
    try:
        expected = [full.predict(o) for o in observations]
        full_replay = full.model.replay_buffer.buffer_size
    finally:
        full.close()
    for chunk in (step / "replay_main").glob("*.npy"):  # not read, so not checked either
        flip_bytes(chunk, count=8)
    played = load_checkpoint(root, policy_only=True)
    try:
        assert played.policy_only and played.num_timesteps == 300
        assert played.vec_env.num_envs == 1 and played.model.replay_buffer.buffer_size == 1 < full_replay
        for observation, action in zip(observations, expected):
            np.testing.assert_array_equal(played.predict(observation), action)
        with pytest.raises(RuntimeError, match="policy_only=True.*cannot learn"):
            played.learn(10)
        with pytest.raises(RuntimeError, match="cannot save a checkpoint"):
            played.save_checkpoint(tmp_path / "again")
    finally:
        played.close()
    with pytest.raises(CheckpointError, match="corrupt"):  # the full load checks every file
        load_checkpoint(root)


def test_a_policy_only_load_still_checks_the_state_it_reads(two_checkpoints, tmp_path, capsys):
    root = copy_root(two_checkpoints[0], tmp_path / "checkpoints")
    flip_bytes(root / "step_000000000200" / "state.pt")
    agent = load_checkpoint(root, policy_only=True)
    try:
        assert agent.num_timesteps == 100  # the damaged latest refused, the previous one played
    finally:
        agent.close()
    assert "state.pt is corrupt" in capsys.readouterr().err


# ------------------------------------------------------- refused checkpoints, interrupted saves


def _resign(step: Path, state: dict) -> None:
    """Write ``state`` as ``step/state.pt`` and its manifest entry to match: the files verify."""
    import hashlib

    th.save(state, step / "state.pt")
    data = (step / "state.pt").read_bytes()
    manifest = json.loads((step / "manifest.json").read_text())
    manifest["files"]["state.pt"] = {"size": len(data), "sha256": hashlib.sha256(data).hexdigest()}
    (step / "manifest.json").write_text(json.dumps(manifest))
    verify_checkpoint(step)


def _first_array(value):
    """The first stored numpy array (``{__ndarray__, dtype, shape}``) inside a raw state."""
    if isinstance(value, dict):
        if "__ndarray__" in value:
            return value
        values = value.values()
    elif isinstance(value, (list, tuple)):
        values = value
    else:
        return None
    for item in values:
        found = _first_array(item)
        if found is not None:
            return found
    return None


def test_a_refused_checkpoint_is_moved_aside_and_written_anew_when_the_run_reaches_its_step(
        two_checkpoints, tmp_path, capsys):
    root = copy_root(two_checkpoints[0], tmp_path / "checkpoints")
    flip_bytes(root / "step_000000000200" / "state.pt")
    agent = load_checkpoint(root)  # falls back to step 100
    try:
        assert agent.num_timesteps == 100
        agent.learn(100)
        again = agent.save_checkpoint(root)
    finally:
        agent.close()
    err = capsys.readouterr().err
    assert "moved aside to refused-step_000000000200" in err
    assert again.name == "step_000000000200" and (root / "refused-step_000000000200" / "state.pt").is_file()
    verify_checkpoint(again)
    # the next resume takes the new step 200 at once: the damage is not met again
    resumed = load_checkpoint(root)
    try:
        assert resumed.num_timesteps == 200
    finally:
        resumed.close()
    assert "not usable" not in capsys.readouterr().err


def test_a_resumed_run_keeps_the_checkpoint_it_loaded_when_it_saves_that_step_again(two_checkpoints, tmp_path, capsys):
    root = copy_root(two_checkpoints[0], tmp_path / "checkpoints")
    agent = load_checkpoint(root)
    try:
        before = (root / "step_000000000200" / "state.pt").stat().st_ino
        assert agent.save_checkpoint(root).name == "step_000000000200"  # the harness does this
    finally:
        agent.close()
    assert (root / "step_000000000200" / "state.pt").stat().st_ino == before
    assert not list(root.glob("refused-*")) and "moved aside" not in capsys.readouterr().err


@pytest.mark.parametrize("damage", ["shape", "dtype", "dtype missing", "extra missing", "models missing"])
def test_every_decode_error_of_a_re_signed_state_falls_back_in_one_line(two_checkpoints, tmp_path, capsys, damage):
    root = copy_root(two_checkpoints[0], tmp_path / "checkpoints")
    latest = root / "step_000000000200"
    state = th.load(latest / "state.pt", weights_only=True)
    array = _first_array(state)
    if damage == "shape":
        array["shape"] = [999_999_999]
    elif damage == "dtype":
        array["dtype"] = "zz9"
    elif damage == "dtype missing":
        del array["dtype"]
    elif damage == "extra missing":
        del state["extra"]
    else:
        state["models"] = {}
    _resign(latest, state)
    agent = load_checkpoint(root)
    try:
        assert agent.num_timesteps == 100
    finally:
        agent.close()
    warnings = [line for line in capsys.readouterr().err.splitlines() if str(latest) in line]
    assert len(warnings) == 1 and "is not usable" in warnings[0]


def _failing_write(error: int):
    def write(tmp: Path, linker) -> None:
        (tmp / "state.pt").write_bytes(b"partial")
        raise OSError(error, os.strerror(error))
    return write


@pytest.mark.parametrize("error, says", [(28, "the disk is full"), (30, "read-only file system")])
def test_a_full_disk_or_read_only_folder_is_one_line_and_the_previous_checkpoint_stays(
        two_checkpoints, tmp_path, error, says):
    from agents.common.checkpoint.store import write_step_directory

    root = copy_root(two_checkpoints[0], tmp_path / "checkpoints")
    pointer = (root / "latest.json").read_text()
    with pytest.raises(CheckpointError) as info:
        write_step_directory(root, 300, _failing_write(error), {}, keep=2)
    message = str(info.value)
    assert "\n" not in message and says in message and str(root) in message and "--resume" in message
    if error == 28:
        assert "MiB free" in message
    assert (root / "latest.json").read_text() == pointer and not list(root.glob(".tmp-*"))
    assert not (root / "step_000000000300").exists()


def test_a_full_disk_while_torch_writes_the_state_names_the_disk(two_checkpoints, tmp_path, monkeypatch):
    """torch.save into a full disk used to end in "unexpected pos" without a word of the disk."""
    import builtins

    from agents.common.checkpoint import sb3 as checkpoint_sb3

    class _Full:
        def __init__(self, *args, **kwargs):
            self.file = builtins.open(*args, **kwargs)

        def write(self, data):
            raise OSError(28, "No space left on device")

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.file.close()

    root = copy_root(two_checkpoints[0], tmp_path / "checkpoints")
    agent = load_checkpoint(root)
    try:
        agent.learn(20)
        monkeypatch.setattr(checkpoint_sb3, "open", _Full, raising=False)
        with pytest.raises(CheckpointError, match="the disk is full"):
            agent.save_checkpoint(root)
    finally:
        agent.close()
    assert not list(root.glob(".tmp-*")) and json.loads((root / "latest.json").read_text())["num_timesteps"] == 200


def test_a_seed_whose_first_save_was_interrupted_resumes_as_a_fresh_seed(tmp_path):
    """Killed during its first checkpoint: only a ``.tmp-*`` folder, no progress.json yet."""
    from harness_sources import ENV, SMALL

    from harness import cli as evaluate

    out = tmp_path / "out"
    checkpoint = Layout(out).seed_dir("sac", ENV, 0) / "checkpoint"
    leftover = checkpoint / ".tmp-step_000000000000-4242"
    leftover.mkdir(parents=True)
    (leftover / "state.pt").write_bytes(b"PK\x03\x04 half a file")
    argv = ["sac", "--out", str(out), "--steps", "40", "--eval-every", "40", "--seeds", "1", "--n-envs", "2",
            "--eval-episodes", "1", "--no-progress", "--resume", *SMALL]
    assert evaluate.main(argv) == 0
    progress = json.loads((checkpoint.parent / PROGRESS_FILE).read_text())
    assert [p["step"] for p in progress["curve"]] == [0, 40] and "resumed_at" not in progress
    assert not leftover.exists()


def test_a_seed_killed_between_its_first_checkpoint_and_progress_resumes_from_step_0(tmp_path, monkeypatch):
    """The step-0 checkpoint is complete, progress.json never came: nothing was trained, so
    --resume goes on from that checkpoint, and the curve is the uninterrupted run's."""
    from harness_sources import ENV, LinearSource, curves, killed_at_first_progress, spec

    with killed_at_first_progress(monkeypatch), pytest.raises(KeyboardInterrupt):
        run(spec(tmp_path / "killed", seeds=(0,)), LinearSource())
    seed_dir = Layout(tmp_path / "killed").seed_dir("linear", ENV, 0)
    assert (seed_dir / "checkpoint").is_dir() and not (seed_dir / PROGRESS_FILE).exists()
    assert run(spec(tmp_path / "killed", seeds=(0,), resume=True), LinearSource()).ok
    assert run(spec(tmp_path / "whole", seeds=(0,)), LinearSource()).ok
    resumed, whole = curves(tmp_path / "killed", seeds=(0,)), curves(tmp_path / "whole", seeds=(0,))
    assert [p["step"] for p in resumed[0]] == [0, 50, 100] and resumed == whole
    progress = json.loads((seed_dir / PROGRESS_FILE).read_text())
    assert progress["resumed_at"] == [0] and progress["resumed_exactly"] == [True]  # nothing had run yet
