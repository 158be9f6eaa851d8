"""The fixture the harness's tests share: one reference run of the contract agent."""
from __future__ import annotations

import pytest

from harness_sources import LinearSource, spec

from harness import run


@pytest.fixture(scope="module")
def reference_run(tmp_path_factory):
    """An uninterrupted 2-seed run of the contract agent: 100 steps, evaluations at 0, 50, 100."""
    out = tmp_path_factory.mktemp("reference")
    report = run(spec(out), LinearSource())
    assert report.ok, report.failures
    return out, report
