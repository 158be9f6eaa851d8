"""Test configuration: third-party models come from the local mirror beside the repository.

``MUSCLEBENCH_ASSETS`` is set (unless the caller set it) to ``../shared/assets`` relative to the
repository root, the folder CI and developers have; nothing is downloaded during tests.

The tests are a map of the code: ``tests/test_<package>/`` holds each package's tests
(``test_reference``: ``harness/reference/``), ``tests/`` the project-wide checks and the helper
modules the folders share (``harness_sources``, ``leaderboard_helpers``, ...), which test modules
import by name: pytest puts this folder (the one holding this file) and each test's own folder
on the path (``tests/test_architecture.py`` keeps the layout).
"""
from __future__ import annotations

import os
import warnings
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]
SHARED_ASSETS = REPO_ROOT.parent / "shared" / "assets"

if "MUSCLEBENCH_ASSETS" not in os.environ and SHARED_ASSETS.is_dir():
    os.environ["MUSCLEBENCH_ASSETS"] = str(SHARED_ASSETS)
# Offscreen rendering needs a GL backend; EGL is the usual one on headless machines.
os.environ.setdefault("MUJOCO_GL", "egl")

# myo-sim composes its models with an empty attach prefix and warns about it on every load.
warnings.filterwarnings("ignore", message="Attaching a spec with an empty prefix")


def pytest_configure(config):
    config.addinivalue_line("filterwarnings", "ignore:Attaching a spec with an empty prefix")


@pytest.fixture(scope="session")
def shared_assets() -> Path:
    """The local asset mirror; a clone without one (offline, no ``../shared/assets``) skips, naming how to get it."""
    configured = os.environ.get("MUSCLEBENCH_ASSETS")
    if not configured:
        pytest.skip("no local asset mirror: MUSCLEBENCH_ASSETS is not set and ../shared/assets does not exist "
                    "(set MUSCLEBENCH_ASSETS=<folder with ms_human_700/, ostrich/, motion/>; see the README)")
    path = Path(configured)
    if not path.is_dir():
        pytest.skip(f"the local asset mirror {path} (MUSCLEBENCH_ASSETS) is missing")
    return path


def _missing_download(error: BaseException) -> str | None:
    """Why a test needs a model that is neither in ``MUSCLEBENCH_ASSETS`` nor downloadable, or None.

    Only "not found" counts (a fresh clone without ``../shared/assets`` and without network); a
    checksum mismatch or a broken local copy stays a failure.
    """
    from musclebench import assets

    if not isinstance(error, assets.AssetNotFoundError) or isinstance(error, assets.AssetChecksumError):
        return None
    configured = os.environ.get(assets.ENV_ASSETS)
    if configured and (Path(configured) / error.asset).is_dir():
        return None  # the mirror has it: whatever went wrong is a real failure
    return (f"needs the model {error.asset!r}, which is not in MUSCLEBENCH_ASSETS "
            f"({configured or 'not set'}) and could not be downloaded; set MUSCLEBENCH_ASSETS=<folder "
            "with ms_human_700/, ostrich/, motion/> (e.g. ../shared/assets) or connect to the network")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """Skip, naming MUSCLEBENCH_ASSETS, a test (or its fixture) that needs a model it cannot get."""
    outcome = yield
    report = outcome.get_result()
    if call.excinfo is None or report.when not in ("setup", "call"):
        return
    reason = _missing_download(call.excinfo.value)
    if reason is not None:
        report.outcome = "skipped"
        report.longrepr = (str(item.path), item.location[1] or 0, f"Skipped: {reason}")
