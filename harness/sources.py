"""Where the harness gets its agents from: by default ``agents.registry``.

The harness talks to agents only through the contract of ``docs/agent_api.md`` (``learn`` in
chunks with a plain ``on_step`` callable, ``predict`` on raw observations,
``save_checkpoint``/``load_checkpoint``), never through a learning framework's types. An
:class:`AgentSource` names the agents it can build, builds one and reloads one from a
checkpoint, and may say how a budget maps onto an agent's config, what the paper's budget is,
which config keys exist and what the framework knows about the machine; tests pass their own
source, the command line always uses :class:`RegistrySource`. Sources are pickled into Ray
tasks, so they hold no open resources.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Protocol

from harness.spec import HarnessError


class AgentSource(Protocol):
    def names(self) -> tuple[str, ...]: ...

    def make(self, name: str, env_id: str, *, seed: int, config_overrides: dict | None,
             n_envs: int | None, log_dir: Path | None) -> Any: ...

    def load(self, name: str, directory: Path) -> Any: ...

    # Optional (the harness has a default for each; docs/agent_api.md):
    # budget_overrides(name, env_id, steps, overrides) -> dict   (ValueError: the budget does not fit)
    # paper_budget(name, env_id) -> int | None
    # check_overrides(name, env_id, overrides) -> str | None     (the problem with a --set key)
    # runtime_facts() -> dict                                      (recorded under ``hardware``)
    # variant(name, env_id, overrides) -> str | None               (the entry's ``variant`` label)
    # load_policy(name, directory) -> agent                        (to play a checkpoint's policy only,
    #                                                               without its replay buffer; default: load)


def load_policy(source: Any, name: str, directory: Path) -> Any:
    """The agent of a checkpoint, to play its policy: ``source.load_policy`` where the source
    has one (no replay buffer, no training envs), else ``source.load``."""
    loader = getattr(source, "load_policy", None)
    return loader(name, directory) if callable(loader) else source.load(name, directory)


class RegistrySource:
    """``agents.registry.make_agent`` and ``AGENTS[name].load_checkpoint``."""

    def _registry(self):
        try:
            from agents import registry
        except ImportError as exc:  # the agents are another package's work; say what is missing
            hint = ""
            from harness.front_door import EXTRA_PACKAGES  # the one table of which extra brings which package

            if isinstance(exc, ModuleNotFoundError) and EXTRA_PACKAGES.get((exc.name or "").partition(".")[0]) in (
                    "agents", "synergy"):  # the agents extra brings the synergy one
                hint = "; the core install leaves the learners out: pip install 'musclebench[agents]'"
            raise HarnessError(f"the agents are not available (import agents.registry failed: {exc}){hint}") from exc
        return registry

    def names(self) -> tuple[str, ...]:
        return tuple(self._registry().AGENTS)

    def make(self, name, env_id, *, seed, config_overrides, n_envs, log_dir):
        agent = self._registry().make_agent(name, env_id, seed=seed, config_overrides=config_overrides,
                                            n_envs=n_envs, log_dir=log_dir)
        return self._harness_checkpoints_only(agent)

    def load(self, name, directory):
        return self._harness_checkpoints_only(self._registry().agent_class(name).load_checkpoint(directory))

    def load_policy(self, name, directory):
        return self._registry().agent_class(name).load_checkpoint(directory, policy_only=True)

    # An agent name the registry lacks (a result written by another source, read back to plot it)
    # gets the harness's defaults.
    def budget_overrides(self, name, env_id, steps, overrides):
        if name not in self.names():
            return {"total_timesteps": int(steps), **overrides}
        return self._registry().agent_class(name).budget_overrides(env_id, steps, overrides)

    def paper_budget(self, name, env_id):
        return self._registry().agent_class(name).paper_budget(env_id) if name in self.names() else None

    def check_overrides(self, name, env_id, overrides):
        if name not in self.names():
            return None
        return self._registry().agent_class(name).check_overrides(env_id, overrides)

    def variant(self, name, env_id, overrides):
        if name not in self.names():
            return None
        variant = getattr(self._registry().agent_class(name), "variant", None)
        return variant(env_id, overrides) if callable(variant) else None

    def runtime_facts(self):
        return self._registry().runtime_facts()

    @staticmethod
    def _harness_checkpoints_only(agent):
        # The harness checkpoints after every evaluation chunk. The agent's own periodic
        # checkpoints (``checkpoint_interval``, into ``log_dir/checkpoints``) would write every
        # replay buffer a second time and could land between evaluation points.
        agent.checkpoint_dir = None
        return agent
