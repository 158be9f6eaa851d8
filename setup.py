"""Package layout that pyproject.toml cannot express alone.

The repository's top-level ``assets/`` folder (the pinned-download manifest and the shipped
DynSyn groupings) is installed as the package ``musclebench_assets`` so that a non-editable
install carries it too; code reads it with ``importlib.resources.files("musclebench_assets")``.
"""
from setuptools import find_packages, setup

setup(
    packages=find_packages(include=["musclebench", "musclebench.*", "agents", "agents.*"])
    + ["musclebench_assets"],
    package_dir={"musclebench_assets": "assets"},
    package_data={"musclebench_assets": ["*.json", "**/*.json"], "agents": ["configs/*.yaml"]},
)
