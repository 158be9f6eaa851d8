"""Package layout that pyproject.toml cannot express alone.

The repository's top-level ``assets/`` folder (the pinned-download manifest) is installed as the
package ``musclebench_assets`` so that a non-editable install carries it too; code reads it with
``importlib.resources.files("musclebench_assets")``. The shipped DynSyn groupings are package
data of ``synergy`` (``synergy/groupings/*.json``, read with ``importlib.resources.files("synergy")``).
"""
from setuptools import find_packages, setup

setup(
    packages=find_packages(include=["musclebench", "musclebench.*", "synergy", "synergy.*", "agents", "agents.*", "harness", "harness.*"])
    + ["musclebench_assets"],
    package_dir={"musclebench_assets": "assets"},
    package_data={"musclebench_assets": ["*.json"], "agents": ["configs/*.yaml"], "synergy": ["groupings/*.json"]},
)
