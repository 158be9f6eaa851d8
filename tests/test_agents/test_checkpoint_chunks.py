"""Replay buffers saved as chunk files; unchanged chunks hardlinked from the previous checkpoint.

docs/agents.md ("Checkpoints"), docs/trust.md. A save writes the chunks whose rows ``add``
wrote since the previous save (a ring buffer that wraps included) and links the others; every
step directory verifies on its own, survives the deletion of the one it linked from, and loads
bit-exactly; checkpoints of format 2 (whole-file arrays) still load.
"""
from __future__ import annotations

import errno
import hashlib
import json
import os
import shutil
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch as th

from agents import toy_task
from agents.common import replay as replay_module
from agents.common.checkpoint import store as checkpoint_store
from agents.common.checkpoint.format import FORMAT_VERSION, CheckpointError, verify_checkpoint
from agents.common.checkpoint.store import prune_checkpoints
from agents.common.replay import CompactReplayBuffer, ReplayFormatError
from agents.deprl import NStepCompactReplayBuffer
from agents.registry import load_agent
from agents.sac import SACAgent

CONFIG = dict(net_arch=[16, 16], gradient_steps=1, n_workers=0, buffer_size=2_000, learning_starts=50,
              learning_rate_schedule="constant", torch_threads=1, checkpoint_keep=2)
N_ENVS = 2
ROWS = 10  # rows per chunk in the agent tests: 10 rows x 2 envs x 10 float32
ROW_ARRAYS = ("observations", "actions", "rewards", "dones", "timeouts", "final_slot")
FINAL_ARRAYS = ("final_observations", "final_owner")


def shares_inode(a: Path, b: Path) -> bool:
    return b.is_file() and os.path.samefile(a, b)


def fill(buffer: CompactReplayBuffer, start: int, count: int, rng: np.random.Generator) -> None:
    """``count`` transitions of random data; every 3rd step of env 0 and 5th of env 1 truncated."""
    n, obs_dim = buffer.n_envs, buffer.obs_shape[0]
    for t in range(start, start + count):
        truncated = [(t + e) % (3 + 2 * e) == 0 for e in range(n)]
        terminated = [(t + e) % 7 == 0 and not truncated[e] for e in range(n)]
        buffer.add(rng.standard_normal((n, obs_dim)).astype(np.float32),
                   rng.standard_normal((n, obs_dim)).astype(np.float32),
                   rng.uniform(-1, 1, (n, buffer.action_dim)).astype(np.float32),
                   rng.standard_normal(n).astype(np.float32),
                   np.array([a or b for a, b in zip(truncated, terminated)]),
                   [{"TimeLimit.truncated": x} for x in truncated])


def make_buffer(cls=CompactReplayBuffer, size: int = 20, n_envs: int = 2, rows: int = 4, **kwargs):
    obs_space = gym.spaces.Box(-np.inf, np.inf, (3,), np.float32)
    act_space = gym.spaces.Box(-1, 1, (2,), np.float32)
    buffer = cls(size * n_envs, obs_space, act_space, device="cpu", n_envs=n_envs, min_episode_steps=3,
                 chunk_bytes=rows * n_envs * 3 * 4, **kwargs)
    assert (buffer.buffer_size, buffer.chunk_rows) == (size, rows)
    return buffer


def assert_same_buffer(a: CompactReplayBuffer, b: CompactReplayBuffer) -> None:
    assert (a.pos, a.full) == (b.pos, b.full)
    for name in CompactReplayBuffer._ARRAYS:
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype and x.tobytes() == y.tobytes(), name


class Linker:
    """``link`` for :meth:`CompactReplayBuffer.save`: hardlinks and records what it linked."""

    def __init__(self):
        self.linked: list[str] = []

    def __call__(self, source: Path, dest: Path) -> bool:
        os.link(source, dest)
        self.linked.append(dest.name)
        return True


# ----------------------------------------------------------------------------- the buffer alone


@pytest.mark.parametrize("cls", [CompactReplayBuffer, NStepCompactReplayBuffer])
def test_save_load_round_trip_is_bit_exact(tmp_path, cls):
    rng = np.random.default_rng(0)
    kwargs = {"n_steps": 3, "gamma": 0.9} if cls is NStepCompactReplayBuffer else {}
    buffer = make_buffer(cls, **kwargs)
    for step, count in enumerate((7, 9, 30)):  # partly filled, then full, then wrapped twice
        fill(buffer, 100 * step, count, rng)
        buffer.save(tmp_path / f"s{step}")
        copy = make_buffer(cls, **kwargs)
        copy.load(tmp_path / f"s{step}")
        assert_same_buffer(copy, buffer)
        np.random.seed(step)
        ours = buffer.sample(32)
        np.random.seed(step)
        theirs = copy.sample(32)
        for x, y in zip(ours, theirs, strict=True):
            assert (x is None and y is None) or th.equal(x, y)


def test_a_second_save_links_the_chunks_add_did_not_write(tmp_path):
    buffer = make_buffer(size=20, rows=4)
    rng = np.random.default_rng(1)
    fill(buffer, 0, 9, rng)  # rows 0-8 and the next observation in row 9: chunks 0-2
    buffer.save(tmp_path / "a")
    fill(buffer, 9, 4, rng)  # rows 9-12, observation row 13: chunks 2 and 3
    linker = Linker()
    buffer.save(tmp_path / "b", previous=tmp_path / "a", link=linker)
    for name in ROW_ARRAYS:
        assert shares_inode(tmp_path / "b" / f"{name}.00000.npy", tmp_path / "a" / f"{name}.00000.npy")
        assert shares_inode(tmp_path / "b" / f"{name}.00001.npy", tmp_path / "a" / f"{name}.00001.npy")
        for k in (2, 3):  # chunk 2 held rows 8-9 and now 8-11; chunk 3 is new
            assert not shares_inode(tmp_path / "b" / f"{name}.{k:05d}.npy", tmp_path / "a" / f"{name}.{k:05d}.npy")
    linked_rows = {name for name in linker.linked if name.split(".")[0] in ROW_ARRAYS}
    assert linked_rows == {f"{n}.0000{k}.npy" for n in ROW_ARRAYS for k in (0, 1)}
    copy = make_buffer(size=20, rows=4)
    copy.load(tmp_path / "b")
    assert_same_buffer(copy, buffer)


def test_a_wrapped_ring_buffer_rewrites_the_chunks_it_overwrote(tmp_path):
    buffer = make_buffer(size=20, rows=4)  # chunks 0-4 of 4 rows
    rng = np.random.default_rng(2)
    fill(buffer, 0, 25, rng)  # full; pos 5
    buffer.save(tmp_path / "a")
    fill(buffer, 25, 6, rng)  # rows 5-10, observation row 11: chunks 1 and 2
    buffer.save(tmp_path / "b", previous=tmp_path / "a", link=Linker())
    fill(buffer, 31, 8, rng)  # rows 11-18, observation row 19: chunks 2, 3 and 4; pos 19
    buffer.save(tmp_path / "c", previous=tmp_path / "b", link=Linker())
    fill(buffer, 39, 1, rng)  # row 19 and, wrapping, the observation in row 0: chunks 4 and 0
    buffer.save(tmp_path / "d", previous=tmp_path / "c", link=Linker())
    expect_shared = {"b": {0, 3, 4}, "c": {0, 1}, "d": {1, 2, 3}}
    for new, old in (("b", "a"), ("c", "b"), ("d", "c")):
        for name in ROW_ARRAYS:
            shared = {k for k in range(5)
                      if shares_inode(tmp_path / new / f"{name}.{k:05d}.npy", tmp_path / old / f"{name}.{k:05d}.npy")}
            assert shared == expect_shared[new], (new, name)
    copy = make_buffer(size=20, rows=4)
    copy.load(tmp_path / "d")
    assert_same_buffer(copy, buffer)


def test_the_side_store_rewrites_only_the_chunks_of_new_truncations(tmp_path):
    buffer = make_buffer(size=40, rows=4, n_envs=1)  # side store: 16 slots of 4 per chunk
    assert (buffer.final_capacity, buffer.final_chunk_rows) == (16, 4)
    rng = np.random.default_rng(3)
    fill(buffer, 1, 20, rng)  # env 0 truncates at t = 3, 6, ...: 6 truncations, cursor 6
    assert int(buffer.final_cursor[0]) == 6
    buffer.save(tmp_path / "a")
    fill(buffer, 21, 9, rng)  # 3 more (t = 21, 24, 27): cursors 6-8, chunks 1 and 2
    buffer.save(tmp_path / "b", previous=tmp_path / "a", link=Linker())
    for name in FINAL_ARRAYS:
        shared = {k for k in range(4)
                  if shares_inode(tmp_path / "b" / f"{name}.{k:05d}.npy", tmp_path / "a" / f"{name}.{k:05d}.npy")}
        assert shared == {0, 3}, name
    assert not shares_inode(tmp_path / "b" / "final_cursor.00000.npy", tmp_path / "a" / "final_cursor.00000.npy")


def test_a_save_elsewhere_or_a_reset_breaks_the_chain(tmp_path):
    """Chunks are linked only from the directory the buffer last saved (or loaded)."""
    buffer = make_buffer()
    rng = np.random.default_rng(4)
    fill(buffer, 0, 9, rng)
    buffer.save(tmp_path / "a")
    buffer.save(tmp_path / "elsewhere")
    linker = Linker()
    buffer.save(tmp_path / "b", previous=tmp_path / "a", link=linker)
    assert linker.linked == []
    buffer.save(tmp_path / "c", previous=tmp_path / "b", link=linker)
    assert len(linker.linked) > 0
    buffer.reset()
    fill(buffer, 9, 1, rng)
    linker = Linker()
    buffer.save(tmp_path / "d", previous=tmp_path / "c", link=linker)
    assert linker.linked == []
    loaded = make_buffer()
    loaded.load(tmp_path / "c")  # a loaded buffer links from what it loaded
    loaded.save(tmp_path / "e", previous=tmp_path / "c", link=linker)
    # all but final_cursor and the chunk of the newest transition (always written: SB3 may mark it done)
    assert len(linker.linked) == len(list((tmp_path / "c").glob("*.npy"))) - 1 - len(ROW_ARRAYS)


def one_line(exc: BaseException) -> str:
    message = str(exc)
    assert "\n" not in message
    return message


@pytest.mark.parametrize("damage", ["missing chunk", "wrong shape", "wrong dtype", "chunk count", "extra chunk",
                                    "layout garbage", "pickled chunk", "position"])
def test_a_bad_chunked_replay_is_one_line_naming_the_file(tmp_path, damage):
    buffer = make_buffer()
    fill(buffer, 0, 11, np.random.default_rng(5))  # rows 0-11: chunks 0-2
    directory = tmp_path / "r"
    buffer.save(directory)
    layout = json.loads((directory / "replay.json").read_text())
    target = directory / "actions.00001.npy"
    if damage == "missing chunk":
        target.unlink()
        expected = [str(target), "is missing"]
    elif damage == "wrong shape":
        np.save(target, np.zeros((3, 2, 2), np.float32))
        expected = [str(target), "wrong shape"]
    elif damage == "wrong dtype":
        np.save(target, np.zeros((4, 2, 2), np.float64))
        expected = [str(target), "wrong dtype"]
    elif damage == "chunk count":
        layout["arrays"]["actions"]["chunks"] = 2
        (directory / "replay.json").write_text(json.dumps(layout))
        expected = [str(directory / "replay.json"), "chunk count mismatch"]
    elif damage == "extra chunk":
        shutil.copy(target, directory / "actions.00003.npy")
        expected = [str(directory), "4 chunk files of actions", "chunk count mismatch"]
    elif damage == "position":
        layout["pos"] = 3
        (directory / "replay.json").write_text(json.dumps(layout))
        expected = [str(directory / "replay.json"), "observations stores 12 rows, but position 3"]
    elif damage == "layout garbage":
        (directory / "replay.json").write_text("{not json")
        expected = [str(directory / "replay.json"), "unreadable"]
    else:
        np.save(target, np.array([{"a": 1}] * 8, dtype=object).reshape(4, 2), allow_pickle=True)
        expected = [str(target), "not a readable .npy array"]
    with pytest.raises(ReplayFormatError) as info:
        make_buffer().load(directory)
    message = one_line(info.value)
    assert all(part in message for part in expected), message


def test_a_missing_chunk_behind_a_consistent_manifest_is_named(tmp_path):
    buffer = make_buffer()
    fill(buffer, 0, 5, np.random.default_rng(6))
    buffer.save(tmp_path / "r")
    (tmp_path / "r" / "rewards.00000.npy").rename(tmp_path / "r" / "rewards.x.npy")
    with pytest.raises(ReplayFormatError, match=r"rewards\.00000\.npy is missing"):
        make_buffer().load(tmp_path / "r")


# ----------------------------------------------------------------------------- checkpoints


@pytest.fixture()
def small_chunks(monkeypatch):
    """Agents built now cut their replay into chunks of ``ROWS`` rows."""
    monkeypatch.setattr(replay_module, "CHUNK_BYTES", ROWS * N_ENVS * 10 * 4)


def make_agent():
    agent = SACAgent(toy_task.ENV_ID, seed=0, config_overrides=CONFIG, n_envs=N_ENVS)
    assert agent.model.replay_buffer.chunk_rows == ROWS
    return agent


def replay_files(step_dir: Path) -> dict[str, Path]:
    return {p.name: p for p in (step_dir / "replay_main").iterdir()}


def two_checkpoints(root: Path) -> tuple[Path, Path]:
    """Step directories of a fresh agent after 100 and after 200 steps, saved into ``root``."""
    agent = make_agent()
    try:
        agent.learn(100)
        first = agent.save_checkpoint(root)
        agent.learn(100)
        second = agent.save_checkpoint(root)
    finally:
        agent.close()
    return first, second


def written_in_between(before: dict[str, np.ndarray], buffer) -> set[int]:
    """Side-store chunk numbers the truncations since ``before`` wrote."""
    chunks = set()
    for env in range(buffer.n_envs):
        start, stop = int(before["final_cursor"][env]), int(buffer.final_cursor[env])
        count = (stop - start) % buffer.final_capacity
        chunks |= {(start + i) % buffer.final_capacity // buffer.final_chunk_rows for i in range(count)}
    return chunks


def test_checkpoints_write_only_the_dirty_chunks_and_load_after_prune(tmp_path, small_chunks):
    root = tmp_path / "ckpt"
    agent = make_agent()
    try:
        agent.learn(100)  # 50 rows and the next observation: row chunks 0-5
        first = agent.save_checkpoint(root)
        buffer = agent.model.replay_buffer
        cursors = {"final_cursor": buffer.final_cursor.copy()}
        agent.learn(100)  # rows 50-99, observation row 100: chunks 5-10
        second = agent.save_checkpoint(root)
        final_dirty = written_in_between(cursors, buffer)
        old, new = replay_files(first), replay_files(second)
        for name in ROW_ARRAYS:
            shared = {k for k in range(11) if shares_inode(new[f"{name}.{k:05d}.npy"], first / "replay_main"
                                                           / f"{name}.{k:05d}.npy")}
            assert shared == {0, 1, 2, 3, 4}, name
        for name in FINAL_ARRAYS:
            chunks = range(-(-buffer.final_capacity // buffer.final_chunk_rows))
            shared = {k for k in chunks if shares_inode(new[f"{name}.{k:05d}.npy"], old[f"{name}.{k:05d}.npy"])}
            assert shared == set(chunks) - final_dirty, name
        assert 0 < len(final_dirty) < len(chunks)
        # the manifest carries the linked entries, and they are the files' real size and sha256
        m1, m2 = verify_checkpoint(first), verify_checkpoint(second)
        assert m2["format"] == FORMAT_VERSION
        linked = [n for n, p in new.items() if p.stat().st_nlink > 1]
        assert linked and all(m2["files"][f"replay_main/{n}"] == m1["files"][f"replay_main/{n}"] for n in linked)
        # bytes written by the second save: the new chunks, not the whole replay
        written = sum(p.stat().st_size for n, p in new.items() if p.stat().st_nlink == 1)
        assert written < 0.7 * sum(p.stat().st_size for p in new.values())

        agent.learn(100)
        third = agent.save_checkpoint(root)  # checkpoint_keep 2: the first is deleted
        assert not first.exists() and second.is_dir()
        live = {n: getattr(buffer, n).copy() for n in CompactReplayBuffer._ARRAYS}
        live_pos = (buffer.pos, buffer.full)
        weights = {k: v.clone() for k, v in agent.model.policy.state_dict().items()}
    finally:
        agent.close()
    for step_dir in (second, third):
        verify_checkpoint(step_dir)
    # chunks 0-4 were written by the first save and are still in both kept checkpoints
    assert shares_inode(third / "replay_main" / "observations.00000.npy", second / "replay_main"
                        / "observations.00000.npy")
    prune_checkpoints(root, keep=1)
    assert not second.exists()
    verify_checkpoint(third)
    restored = load_agent(root)
    try:
        assert restored.num_timesteps == 300
        rb = restored.model.replay_buffer
        assert (rb.pos, rb.full) == live_pos
        for name, array in live.items():
            assert getattr(rb, name).tobytes() == array.tobytes(), name
        for key, value in restored.model.policy.state_dict().items():
            assert th.equal(value, weights[key]), key
        # a resumed run links its next checkpoint to the one it loaded
        restored.learn(20)
        fourth = restored.save_checkpoint(root)
        assert shares_inode(fourth / "replay_main" / "observations.00000.npy",
                            third / "replay_main" / "observations.00000.npy")
        verify_checkpoint(fourth)
    finally:
        restored.close()


def test_a_fallback_resume_does_not_link_into_the_checkpoint_it_did_not_load(tmp_path, small_chunks, capsys):
    root = tmp_path / "ckpt"
    first, second = two_checkpoints(root)
    restored = SACAgent.load_checkpoint(first)  # latest.json still names step 200
    try:
        restored.learn(100)
        again = restored.save_checkpoint(root)
    finally:
        restored.close()
    # The step 200 this agent did not load is moved aside and written anew, linking nothing of it.
    assert again == second and (root / "refused-step_000000000200").is_dir()
    assert "moved aside to refused-step_000000000200" in capsys.readouterr().err
    refused = replay_files(root / "refused-step_000000000200")
    assert not any(shares_inode(refused[name], path) for name, path in replay_files(again).items() if name in refused)
    verify_checkpoint(again)


def test_unlinkable_chunks_are_written(tmp_path, small_chunks, monkeypatch):
    """Another filesystem (EXDEV), or a previous manifest that fails its check: every chunk is written."""
    def cross_device(source, dest):
        raise OSError(errno.EXDEV, "Invalid cross-device link")

    for case in ("another filesystem", "previous manifest"):
        root = tmp_path / case
        agent = make_agent()
        try:
            agent.learn(100)
            first = agent.save_checkpoint(root)
            with monkeypatch.context() as patch:
                if case == "another filesystem":
                    patch.setattr(checkpoint_store.os, "link", cross_device)
                else:
                    manifest = json.loads((first / "manifest.json").read_text())
                    manifest["files"]["replay_main/observations.00000.npy"]["size"] += 1
                    (first / "manifest.json").write_text(json.dumps(manifest))
                agent.learn(100)
                second = agent.save_checkpoint(root)
        finally:
            agent.close()
        files = list((second / "replay_main").iterdir())
        if case == "another filesystem":
            assert all(p.stat().st_nlink == 1 for p in files), case
        else:  # the chunk the manifest no longer vouches for is written, the others linked
            assert (second / "replay_main" / "observations.00000.npy").stat().st_nlink == 1
            assert any(p.stat().st_nlink > 1 for p in files)
        verify_checkpoint(second)


def test_a_corrupt_shared_chunk_is_refused_by_both_checkpoints(tmp_path, small_chunks):
    root = tmp_path / "ckpt"
    first, second = two_checkpoints(root)
    shared = second / "replay_main" / "observations.00001.npy"
    assert shares_inode(shared, first / "replay_main" / shared.name)
    data = bytearray(shared.read_bytes())
    data[-8:] = bytes(b ^ 0xFF for b in data[-8:])
    with open(shared, "r+b") as handle:  # in place: the inode both checkpoints hold
        handle.write(bytes(data))
    for step_dir in (first, second):
        with pytest.raises(CheckpointError) as info:
            verify_checkpoint(step_dir)
        message = one_line(info.value)
        assert f"{step_dir / 'replay_main' / shared.name} is corrupt" in message
        assert "hardlinked" in message and "same damage" in message
    with pytest.raises(CheckpointError) as info:
        load_agent(root)
    message = one_line(info.value)
    assert str(second / "replay_main" / shared.name) in message and str(first / "replay_main" / shared.name) in message
    assert "no usable checkpoint" in message


def write_format_2(source: Path, dest: Path, buffer) -> None:
    """``dest``: the step directory ``source`` as the code before chunked replays wrote it
    (format 2: the replay as whole ``.npy`` files, ``state.pt`` and manifest of format 2)."""
    dest.mkdir(parents=True)
    state = th.load(source / "state.pt", weights_only=True)
    state["format"] = 2
    th.save(state, dest / "state.pt")
    buffer.save_whole_files(dest / "replay_main")
    manifest = json.loads((source / "manifest.json").read_text())
    manifest["format"] = 2
    manifest["files"] = {p.relative_to(dest).as_posix(): {"size": p.stat().st_size,
                                                          "sha256": hashlib.sha256(p.read_bytes()).hexdigest()}
                         for p in sorted(dest.rglob("*")) if p.is_file()}
    (dest / "manifest.json").write_text(json.dumps(manifest, indent=1, sort_keys=True))


def test_a_format_2_checkpoint_loads_and_resumes_exactly(tmp_path):
    agent = SACAgent(toy_task.ENV_ID, seed=0, config_overrides=CONFIG, n_envs=N_ENVS)
    try:
        agent.learn(160)  # a full episode and more: the side store holds final observations
        new = agent.save_checkpoint(tmp_path / "new")
        old = tmp_path / "old" / new.name
        write_format_2(new, old, agent.model.replay_buffer)
    finally:
        agent.close()
    names = {p.name for p in (old / "replay_main").iterdir()}
    assert names == {f"{n}.npy" for n in CompactReplayBuffer._ARRAYS} | {"position.npy"}
    assert verify_checkpoint(old)["format"] == 2
    runs = []
    for directory in (new, old):
        restored = load_agent(directory)
        try:
            rb = restored.model.replay_buffer
            runs.append({n: getattr(rb, n).copy() for n in CompactReplayBuffer._ARRAYS} | {"pos": rb.pos})
            restored.learn(60)
            runs[-1] |= {k: v.clone() for k, v in restored.model.policy.state_dict().items()}
            # the first save after an old-layout load writes every chunk, in the new format
            resaved = restored.save_checkpoint(tmp_path / f"resaved-{len(runs)}")
            assert verify_checkpoint(resaved)["format"] == FORMAT_VERSION
        finally:
            restored.close()
    a, b = runs
    assert a.keys() == b.keys()
    for key in a:
        if isinstance(a[key], th.Tensor):
            assert th.equal(a[key], b[key]), key
        elif isinstance(a[key], np.ndarray):
            assert a[key].tobytes() == b[key].tobytes(), key
        else:
            assert a[key] == b[key], key


def test_a_format_2_checkpoint_with_a_bad_replay_file_names_it(tmp_path):
    agent = SACAgent(toy_task.ENV_ID, seed=0, config_overrides=CONFIG, n_envs=N_ENVS)
    try:
        agent.learn(100)
        new = agent.save_checkpoint(tmp_path / "new")
        old = tmp_path / "old" / new.name
        # the attacker (or a bug) stores float64 actions and, knowing the format, fixes the manifest
        agent.model.replay_buffer.actions = agent.model.replay_buffer.actions.astype(np.float64)
        write_format_2(new, old, agent.model.replay_buffer)
    finally:
        agent.close()
    with pytest.raises(CheckpointError) as info:
        load_agent(old)
    message = one_line(info.value)
    assert str(old / "replay_main" / "actions.npy") in message and "wrong dtype" in message
