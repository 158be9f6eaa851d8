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
