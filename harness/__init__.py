"""The evaluation harness behind ``python -m agents.evaluate`` (see docs/harness.md)."""
from harness.protocol import EVAL_SEED_BASE, HarnessError, Layout, RunSpec, evaluate_policy, run_seed
from harness.runner import RunReport, SeedFailure, prepare, run

__all__ = ["EVAL_SEED_BASE", "HarnessError", "Layout", "RunReport", "RunSpec", "SeedFailure",
           "evaluate_policy", "prepare", "run", "run_seed"]
