"""musclebench.fileio: atomic writers leave the old file or the new one, never a part or a temp
file; the lock excludes a second process and ends with its holder."""
from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from musclebench import fileio

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="flock and fsync of folders are POSIX")


def _listing(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def test_writers_replace_and_create_parents(tmp_path):
    target = tmp_path / "a" / "b" / "out.txt"
    assert fileio.write_text_atomic(target, "one\n") == target
    fileio.write_text_atomic(target, "two\n")
    assert target.read_text() == "two\n"
    fileio.write_bytes_atomic(tmp_path / "x.bin", b"\x00\x01")
    assert (tmp_path / "x.bin").read_bytes() == b"\x00\x01"
    fileio.write_json_atomic(tmp_path / "d.json", {"b": 1, "a": [1, 2]}, indent=1, sort_keys=True)
    assert (tmp_path / "d.json").read_text() == json.dumps({"a": [1, 2], "b": 1}, indent=1, sort_keys=True) + "\n"
    assert _listing(target.parent) == ["out.txt"]


def test_failed_replace_keeps_old_file_and_removes_temp(tmp_path, monkeypatch):
    target = tmp_path / "board.yaml"
    target.write_text("old\n")

    def broken_replace(src, dst):
        raise OSError("disk gone")

    monkeypatch.setattr(fileio.os, "replace", broken_replace)
    for write in (lambda: fileio.write_text_atomic(target, "new\n"),
                  lambda: fileio.write_bytes_atomic(target, b"new\n"),
                  lambda: fileio.write_json_atomic(target, {"new": 1}),
                  lambda: fileio.write_all_atomic({target: "new\n", tmp_path / "other": "x"})):
        with pytest.raises(OSError, match="disk gone"):
            write()
        assert target.read_text() == "old\n"
        assert _listing(tmp_path) == ["board.yaml"]


def test_failure_midway_through_the_write_removes_temp(tmp_path, monkeypatch):
    target = tmp_path / "page.txt"
    target.write_text("old\n")
    real_fsync = os.fsync

    def fsync_then_fail(fd):
        real_fsync(fd)
        raise OSError("fsync failed")

    monkeypatch.setattr(fileio.os, "fsync", fsync_then_fail)
    with pytest.raises(OSError, match="fsync failed"):
        fileio.write_text_atomic(target, "new " * 10_000)
    assert target.read_text() == "old\n"
    assert _listing(tmp_path) == ["page.txt"]


def test_unserializable_json_leaves_nothing(tmp_path):
    target = tmp_path / "run.json"
    with pytest.raises(TypeError):
        fileio.write_json_atomic(target, {"x": object()})
    assert _listing(tmp_path) == []


def test_write_all_stages_every_file_before_moving_any(tmp_path):
    first, second = tmp_path / "A.yaml", tmp_path / "B.yaml"
    first.write_text("old A\n")

    with pytest.raises(TypeError):
        fileio.write_all_atomic({first: "new A\n", second: object()})  # the second cannot be written
    assert first.read_text() == "old A\n"
    assert _listing(tmp_path) == ["A.yaml"]
    assert fileio.write_all_atomic({first: "new A\n", second: b"B\n"}) == [first, second]
    assert (first.read_text(), second.read_text()) == ("new A\n", "B\n")


def test_atomic_output_publishes_only_on_success(tmp_path):
    target = tmp_path / "fig.png"
    with fileio.atomic_output(target) as tmp:
        assert tmp.parent == tmp_path and tmp.suffix == ".png" and tmp != target
        tmp.write_bytes(b"png")
    assert target.read_bytes() == b"png"
    with pytest.raises(RuntimeError), fileio.atomic_output(target) as tmp:
        tmp.write_bytes(b"half")
        raise RuntimeError("savefig failed")
    assert target.read_bytes() == b"png"
    assert _listing(tmp_path) == ["fig.png"]


def test_replace_dir_atomic(tmp_path, monkeypatch):
    target = tmp_path / "asset"
    staging = tmp_path / "staging"
    staging.mkdir()
    (staging / "f").write_text("1")
    fileio.replace_dir_atomic(staging, target)
    assert (target / "f").read_text() == "1" and not staging.exists()

    staging.mkdir()
    (staging / "f").write_text("2")
    fileio.replace_dir_atomic(staging, target)  # replaces an existing folder, old one deleted
    assert (target / "f").read_text() == "2"
    assert _listing(tmp_path) == ["asset"]

    staging.mkdir()
    (staging / "f").write_text("3")
    real_replace = os.replace

    def fail_on_staging(src, dst):
        if Path(src) == staging:
            raise OSError("rename failed")
        real_replace(src, dst)

    monkeypatch.setattr(fileio.os, "replace", fail_on_staging)
    with pytest.raises(OSError, match="rename failed"):
        fileio.replace_dir_atomic(staging, target)
    assert (target / "f").read_text() == "2"  # the old folder is put back
    assert _listing(tmp_path) == ["asset", "staging"]


# ------------------------------------------------------------------------------------ lock

_HOLDER = textwrap.dedent("""
    import sys, time
    from musclebench import fileio
    with fileio.exclusive_lock(sys.argv[1]):
        print("locked", flush=True)
        time.sleep(float(sys.argv[2]))
""")


def _hold(lock: Path, seconds: float) -> subprocess.Popen:
    proc = subprocess.Popen([sys.executable, "-c", _HOLDER, str(lock), str(seconds)], stdout=subprocess.PIPE,
                            text=True)
    assert proc.stdout.readline().strip() == "locked"
    return proc


def test_lock_excludes_a_second_process_and_names_the_file(tmp_path):
    lock = tmp_path / "locks" / ".submit.lock"
    proc = _hold(lock, 60)
    try:
        with pytest.raises(fileio.LockBusy) as info:
            with fileio.exclusive_lock(lock, blocking=False):
                pytest.fail("got a lock another process holds")
        assert isinstance(info.value, RuntimeError)
        assert str(lock) in str(info.value)
        assert info.value.pid == proc.pid and f"pid {proc.pid}" in str(info.value)
        start = time.monotonic()
        with pytest.raises(fileio.LockBusy, match="after waiting"):
            with fileio.exclusive_lock(lock, timeout=0.3):
                pass
        assert time.monotonic() - start >= 0.3
    finally:
        proc.kill()
        proc.wait()
    assert lock.exists()  # the lock file is never deleted


def test_lock_is_released_when_the_holder_dies(tmp_path):
    lock = tmp_path / ".lock"
    proc = _hold(lock, 60)
    proc.kill()  # SIGKILL: no finally, no atexit; the kernel drops the flock
    proc.wait()
    with fileio.exclusive_lock(lock, blocking=False) as held:
        assert held == lock
        assert lock.read_text().split()[0] == str(os.getpid())


def test_blocking_lock_waits_for_the_holder(tmp_path):
    lock = tmp_path / ".lock"
    proc = _hold(lock, 0.5)
    try:
        start = time.monotonic()
        with fileio.exclusive_lock(lock):
            assert proc.poll() is not None or time.monotonic() - start > 0.2
    finally:
        proc.wait()


def test_lock_is_reentrant_across_sequential_uses(tmp_path):
    lock = tmp_path / ".lock"
    with fileio.exclusive_lock(lock, blocking=False):
        pass
    with fileio.exclusive_lock(lock, blocking=False):
        pass
