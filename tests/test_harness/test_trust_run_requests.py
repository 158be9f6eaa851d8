"""Run settings a result entry could not record are refused before the work (docs/trust.md,
"Runs"): before, ``--notes`` with a newline trained the whole budget and then died writing the
entry, and ``--seed-list -1`` or a 20-digit seed failed minutes into the run."""
from __future__ import annotations

import pytest

from harness import cli as evaluate

BASE = ["--steps", "40", "--eval-every", "40", "--n-envs", "2", "--eval-episodes", "1", "--no-progress"]


@pytest.mark.parametrize("extra, says", [
    (["--notes", "first line\nsecond line"], "--notes holds the control character '\\n'"),
    (["--notes", "x" * 2001], "--notes is 2,001 characters long (at most 2,000)"),
    (["--seed-list", "-1"], "seeds must be integers from 0 to 2147483647, got [-1]"),
    (["--seed-list", "0," + "9" * 20], "seeds must be integers from 0 to 2147483647, got [99999999999999999999]"),
    (["--steps", "1" + "0" * 23], "--steps must be positive and at most 1e+12"),
])
def test_a_setting_the_entry_could_not_record_is_refused_before_anything_runs(tmp_path, capsys, extra, says):
    out = tmp_path / "out"
    seeds = [] if "--seed-list" in extra else ["--seeds", "1"]
    argv = ["sac", "--out", str(out), *BASE, *seeds, *extra]
    assert evaluate.main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and says in err[0] and "nothing was run or written" in err[0], err
    assert not out.exists()


def test_an_out_folder_that_cannot_be_written_is_one_line(tmp_path, capsys):
    """A file where --out's folders should go: the first folder the harness makes fails."""
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    argv = ["sac", "--out", str(blocker / "out"), *BASE, "--seeds", "1"]
    assert evaluate.main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cannot be written" in err[0] and "writable --out" in err[0], err
    assert blocker.read_text() == "not a folder"


@pytest.mark.parametrize("error, says", [(30, "Read-only file system"), (28, "No space left on device")])
def test_a_read_only_or_full_out_folder_is_one_harness_error(tmp_path, monkeypatch, error, says):
    import os

    from harness_sources import LinearSource, spec

    from harness import HarnessError, runner
    from harness import protocol

    real_lock = protocol.fileio.exclusive_lock

    def refusing_lock(path, **kwargs):
        if error == 30:
            raise OSError(error, os.strerror(error), str(path))
        return real_lock(path, **kwargs)

    def full_disk(path, data):
        raise OSError(error, os.strerror(error), str(path))

    monkeypatch.setattr(protocol.fileio, "exclusive_lock", refusing_lock)
    monkeypatch.setattr(runner, "write_json_atomic", full_disk)
    with pytest.raises(HarnessError) as info:
        runner.run(spec(tmp_path / "out", seeds=(0,)), LinearSource())
    message = str(info.value)
    assert "\n" not in message and says in message and "--out" in message
