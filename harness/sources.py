"""Where the harness gets its agents from: by default ``agents.registry``.

The harness talks to agents only through the contract of ``docs/agent_api.md`` (``learn`` in
chunks, ``predict`` on raw observations, ``save_checkpoint``/``load_checkpoint``). An
:class:`AgentSource` names the agents it can build, builds one and reloads one from a
checkpoint; tests pass their own source, the command line always uses :class:`RegistrySource`.
Sources are pickled into Ray tasks, so they hold no open resources.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Protocol

from agents.harness.protocol import HarnessError


class AgentSource(Protocol):
    def names(self) -> tuple[str, ...]: ...

    def make(self, name: str, env_id: str, *, seed: int, config_overrides: dict | None,
             n_envs: int | None, log_dir: Path | None) -> Any: ...

    def load(self, name: str, directory: Path) -> Any: ...


class RegistrySource:
    """``agents.registry.make_agent`` and ``AGENTS[name].load_checkpoint``."""

    def _registry(self):
        try:
            from agents import registry
        except ImportError as exc:  # the agents are another package's work; say what is missing
            raise HarnessError(f"the agents are not available (import agents.registry failed: {exc})") from exc
        return registry

    def names(self) -> tuple[str, ...]:
        return tuple(self._registry().AGENTS)

    def make(self, name, env_id, *, seed, config_overrides, n_envs, log_dir):
        agent = self._registry().make_agent(name, env_id, seed=seed, config_overrides=config_overrides,
                                            n_envs=n_envs, log_dir=log_dir)
        return self._harness_checkpoints_only(agent)

    def load(self, name, directory):
        return self._harness_checkpoints_only(self._registry().AGENTS[name].load_checkpoint(directory))

    @staticmethod
    def _harness_checkpoints_only(agent):
        # The harness checkpoints after every evaluation chunk. The agent's own periodic
        # checkpoints (``checkpoint_interval``, into ``log_dir/checkpoints``) would write every
        # replay buffer a second time and could land between evaluation points.
        agent.checkpoint_dir = None
        return agent
