"""Test configuration: third-party models come from the local mirror beside the repository.

``MUSCLEBENCH_ASSETS`` is set (unless the caller set it) to ``../shared/assets`` relative to the
repository root, the folder CI and developers have; nothing is downloaded during tests.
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
    path = Path(os.environ["MUSCLEBENCH_ASSETS"])
    if not path.is_dir():
        pytest.skip(f"the local asset mirror {path} is missing")
    return path
