"""The evaluation harness behind ``python -m agents.evaluate`` (see docs/harness.md)."""
from harness.protocol import evaluate_policy, run_seed
from harness.runner import RunReport, SeedFailure, prepare, run
from harness.sources import AgentSource, RegistrySource
from harness.spec import EVAL_SEED_BASE, HarnessError, Layout, ResolvedConfig, RunSpec

__all__ = ["EVAL_SEED_BASE", "AgentSource", "HarnessError", "Layout", "RegistrySource", "ResolvedConfig",
           "RunReport", "RunSpec", "SeedFailure", "evaluate_policy", "prepare", "run", "run_seed"]
