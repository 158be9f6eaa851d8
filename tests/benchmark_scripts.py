"""The scripts of benchmarks/ as modules, for the tests that call their functions.

benchmarks/ holds scripts, not a package: each is loaded from its file and leaves ``sys.path`` as
it is; the scripts import the project as the installed package. The reference pipeline is the
package ``harness.reference``, which tests import as any other.
"""
from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


def load(name: str) -> ModuleType:
    """``benchmarks/<name>.py``, executed once per process and registered under ``name`` (its
    dataclasses look their module up in ``sys.modules``)."""
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, BENCHMARKS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[name]
        raise
    return module
