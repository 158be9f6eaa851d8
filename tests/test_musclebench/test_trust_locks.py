"""Lock files that cannot be turned against the user (docs/trust.md, "Lock files").

A lock path sits in a folder that may have come from elsewhere: git stores symbolic links, so a
clone's ``leaderboards/.submit.lock`` can point at any file of the user's, and so can a copied
run folder's ``.lock`` or a shared cache's ``.locks/<asset>.lock``. Each lock site refuses a
link in one line and leaves its target as it was; a lock file is written only when it is one.
"""
from __future__ import annotations

import os
from pathlib import Path

import pytest
import yaml
from leaderboard_helpers import make_entry
from test_assets import COMMIT, TOY_FILES, _toy_manifest, _write_fake_repo, no_override, server  # noqa: F401

from musclebench import assets, fileio
from musclebench.assets import verify as assets_verify
from musclebench.leaderboard import ValidationError, submit
from musclebench.leaderboard.boards import LOCK_NAME

PRECIOUS = "# my notes\n" + "the user's own text, which no lock may truncate\n" * 20


def _precious(tmp_path: Path) -> Path:
    target = tmp_path / "README.md"
    target.write_text(PRECIOUS)
    return target


def _untouched(target: Path) -> bool:
    return target.read_text() == PRECIOUS


# ------------------------------------------------------------------------------ the helper


def test_a_symlinked_lock_path_is_refused_in_one_line_and_its_target_untouched(tmp_path):
    target = _precious(tmp_path)
    link = tmp_path / "locks" / "x.lock"
    link.parent.mkdir()
    link.symlink_to(Path("..") / "README.md")
    with pytest.raises(fileio.LockRefused) as info:
        with fileio.exclusive_lock(link):
            pass
    message = str(info.value)
    assert "\n" not in message and "symbolic link" in message and str(link) in message
    assert _untouched(target) and link.is_symlink()


def test_a_dangling_symlink_is_refused_and_nothing_is_created_through_it(tmp_path):
    link = tmp_path / "x.lock"
    link.symlink_to(tmp_path / "created-through-the-link")
    with pytest.raises(fileio.LockRefused, match="symbolic link"):
        with fileio.exclusive_lock(link, blocking=False):
            pass
    assert not (tmp_path / "created-through-the-link").exists()


def test_a_file_that_is_not_a_lock_file_is_locked_but_never_written(tmp_path):
    """A committed regular file, or a hardlink to the user's file, at a lock path."""
    target = _precious(tmp_path)
    committed = tmp_path / "committed.lock"
    committed.write_text(PRECIOUS)
    hardlink = tmp_path / "hard.lock"
    os.link(target, hardlink)
    for path in (committed, hardlink):
        with fileio.exclusive_lock(path):
            pass
    assert _untouched(target) and committed.read_text() == PRECIOUS


def test_a_lock_file_records_its_holder_and_a_folder_at_the_path_is_refused(tmp_path):
    lock = tmp_path / "run.lock"
    with fileio.exclusive_lock(lock):
        assert lock.read_text().split()[0] == str(os.getpid())
    with fileio.exclusive_lock(lock):  # an earlier holder's line: a lock file, written again
        assert lock.read_text().split()[0] == str(os.getpid())
    (tmp_path / "folder.lock").mkdir()
    with pytest.raises(fileio.LockRefused, match="is a folder"):
        with fileio.exclusive_lock(tmp_path / "folder.lock"):
            pass


# -------------------------------------------------------------------------- the lock sites


def test_a_symlinked_submit_lock_leaves_its_target_untouched(tmp_path):
    target = _precious(tmp_path)
    boards = tmp_path / "leaderboards"
    boards.mkdir()
    (boards / LOCK_NAME).symlink_to(Path("..") / "README.md")
    result = tmp_path / "result.yaml"
    result.write_text(yaml.safe_dump(make_entry()))
    with pytest.raises(ValidationError) as info:
        submit(result, boards)
    message = str(info.value)
    assert "\n" not in message and "symbolic link" in message and LOCK_NAME in message
    assert _untouched(target)
    assert not list(boards.glob("*.yaml"))  # nothing submitted through a refused lock


def test_a_symlinked_submit_lock_through_the_command_line(tmp_path, capsys):
    from musclebench.leaderboard.cli import main

    target = _precious(tmp_path)
    boards = tmp_path / "leaderboards"
    boards.mkdir()
    (boards / LOCK_NAME).symlink_to(target)
    result = tmp_path / "result.yaml"
    result.write_text(yaml.safe_dump(make_entry()))
    assert main(["--boards", str(boards), "submit", str(result)]) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "symbolic link" in err and "Traceback" not in err
    assert _untouched(target)


def test_a_symlinked_run_folder_lock_is_refused_and_its_target_untouched(tmp_path):
    from harness_sources import ENV, LinearSource, spec

    from harness.spec import HarnessError, Layout
    from harness.runner import run

    target = _precious(tmp_path)
    run_dir = Layout(tmp_path / "out").run_dir("linear", ENV)
    run_dir.mkdir(parents=True)
    (run_dir / ".lock").symlink_to(target)
    with pytest.raises(HarnessError) as info:
        run(spec(tmp_path / "out", seeds=(0,), resume=True), LinearSource())
    message = str(info.value)
    assert "\n" not in message and "symbolic link" in message and "cannot be locked" in message
    assert _untouched(target)
    assert not (run_dir / "seed_0").exists()


def test_a_symlinked_seed_folder_lock_fails_that_seed_and_leaves_its_target_untouched(tmp_path):
    from harness_sources import ENV, LinearSource, spec

    from harness.spec import Layout
    from harness.runner import run

    target = _precious(tmp_path)
    seed_dir = Layout(tmp_path / "out").seed_dir("linear", ENV, 1)
    seed_dir.mkdir(parents=True)
    (seed_dir / ".lock").symlink_to(target)
    report = run(spec(tmp_path / "out", seeds=(0, 1), resume=True), LinearSource())
    assert [f.seed for f in report.failures] == [1]
    error = report.failures[0].error
    assert "\n" not in error and "symbolic link" in error
    assert _untouched(target)


def test_a_symlinked_asset_cache_lock_is_refused_and_its_target_untouched(server, tmp_path, monkeypatch):  # noqa: F811
    monkeypatch.setenv("MUSCLEBENCH_CACHE", str(tmp_path / "cache"))
    monkeypatch.delenv("MUSCLEBENCH_ASSET_URL", raising=False)
    assets_verify._VERIFIED.clear()
    assets_verify._STATUS.clear()
    _write_fake_repo(server.root, TOY_FILES)
    manifest = _toy_manifest()
    target = _precious(tmp_path)
    locks = tmp_path / "cache" / ".locks"
    locks.mkdir(parents=True)
    (locks / f"toy-{COMMIT[:12]}.lock").symlink_to(target)
    with pytest.raises(assets.AssetNotFoundError) as info:
        assets.resolve("toy", manifest=manifest)
    assert "symbolic link" in str(info.value)
    assert _untouched(target)
    assert not (tmp_path / "cache" / f"toy-{COMMIT[:12]}").exists()
