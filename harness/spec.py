"""What a harness invocation is: its request (:class:`RunSpec`), what the agent source makes of
it (:class:`ResolvedConfig`), its out folder (:class:`Layout`), its errors.

``DEFAULTS`` is the embedded smoke run of ``python -m agents.evaluate`` with no options.
"""
from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

from musclebench import registry

DEFAULTS = {
    "env": ["musclebench/MyoLegsWalk-v0"],
    "steps": 2000,
    "seeds": 2,
    "n_envs": 4,
    "eval_every": 1000,
    "eval_episodes": 2,
    "out": "musclebench-runs",  # not "results": entries go to <out>/results/, which must not read results/results/
}
"""The smoke run: 2000 training steps per seed where the paper trains 3e6 (``docs/harness.md``)."""

EVAL_SEED_BASE = 10_000
PROGRESS_FILE = "progress.json"
CHECKPOINT_DIR = "checkpoint"
RUN_FILE = "run.json"
LOCK_FILE = ".lock"


class HarnessError(Exception):
    """A problem with the user's request (unknown agent, bad budget, occupied out folder)."""


def first_line(problem: object, fallback: str = "") -> str:
    """The first non-empty line of ``problem``'s text (an exception or a message), for a one-line
    error; ``fallback`` where it has none (an exception raised without a message)."""
    return next((line for line in (line.strip() for line in str(problem).splitlines()) if line), fallback)


@dataclasses.dataclass(frozen=True)
class RunSpec:
    """Everything that defines one harness invocation for one agent."""

    agent: str
    env_ids: tuple[str, ...]
    steps: int
    seeds: tuple[int, ...]
    eval_every: int
    eval_episodes: int
    out: Path
    n_envs: int | None = None
    config_overrides: dict[str, Any] = dataclasses.field(default_factory=dict)
    # Constructor options of the env (--env-set), for training and evaluation alike; {} is the
    # env's defaults. They reach the agent as its config key ``env_options`` (docs/agent_api.md).
    env_options: dict[str, Any] = dataclasses.field(default_factory=dict)
    backend: str = "local"
    address: str | None = None
    resume: bool = False
    progress_bar: bool = True
    notes: str | None = None

    @property
    def eval_seeds(self) -> list[int]:
        return [EVAL_SEED_BASE + i for i in range(self.eval_episodes)]

    def fingerprint(self, env_id: str) -> dict[str, Any]:
        """What must agree between a run and its resumption (``steps`` may grow)."""
        return {
            "agent": self.agent,
            "env": env_id,
            "steps": self.steps,
            "seeds": list(self.seeds),
            "eval_every": self.eval_every,
            "eval_episodes": self.eval_episodes,
            "eval_seeds": self.eval_seeds,
            "n_envs": self.n_envs,
            "config_overrides": self.config_overrides,
            # Only when set: a run folder written before envs took options resumes as it was.
            **({"env_options": self.env_options} if self.env_options else {}),
        }


@dataclasses.dataclass(frozen=True)
class ResolvedConfig:
    """What the agent source makes of a run's ``--set`` overrides on one env, asked once per run
    (``harness.runner.prepare``), written into the run's ``run.json`` and handed to every seed
    and to the result entry, so that no part of the harness asks again.

    ``overrides``: what each new seed's agent is made with (the budget split of
    ``budget_overrides``, the ``--set`` values, ``env_options`` from ``--env-set``);
    ``variant``: the entry's ``variant`` label (None: the agent itself); ``paper_budget``: the
    paper's steps per seed (None: unknown); ``config`` and ``config_hash``: the config a new seed's
    agent is built with, as plain values, and its hash (None: the source says them only once an
    agent is built), which every new seed's agent must match.
    """

    overrides: dict[str, Any]
    variant: str | None = None
    paper_budget: int | None = None
    config: dict[str, Any] | None = None
    config_hash: str | None = None

    def as_json(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


# ---------------------------------------------------------------------------- out folder


class Layout:
    """Paths inside the out folder; every backend writes the same ones."""

    def __init__(self, out: Path):
        self.out = Path(out)

    @staticmethod
    def env_name(env_id: str) -> str:
        return registry.get(env_id).name

    def run_dir(self, agent: str, env_id: str) -> Path:
        return self.out / "runs" / agent / self.env_name(env_id)

    def seed_dir(self, agent: str, env_id: str, seed: int) -> Path:
        return self.run_dir(agent, env_id) / f"seed_{seed}"

    def result(self, agent: str, env_id: str) -> Path:
        return self.out / "results" / f"{agent}__{self.env_name(env_id)}.yaml"

    def curve_csv(self, agent: str, env_id: str) -> Path:
        return self.out / "curves" / f"{agent}__{self.env_name(env_id)}.csv"

    def figure(self, env_id: str) -> Path:
        return self.out / "figures" / f"{self.env_name(env_id)}.png"

    def video(self, agent: str, env_id: str, suffix: str) -> Path:
        return self.out / "videos" / f"{agent}__{self.env_name(env_id)}{suffix}"


def saved_seed_field(progress_path: Path, key: str) -> Any:
    """What a seed's ``progress.json`` keeps under ``key`` (``code``, ``training``), or None: no
    seed yet, or a record that does not say (an unreadable one is the seed's own run to report)."""
    try:
        return json.loads(progress_path.read_text()).get(key)
    except (OSError, ValueError, AttributeError):
        return None
