"""Where the harness gets its agents from: by default ``agents.registry``.

The harness talks to agents only through the contract of ``docs/agent_api.md`` (``learn`` in
chunks with a plain ``on_step`` callable, ``predict`` on raw observations,
``save_checkpoint``/``load_checkpoint``), never through a learning framework's types, and to
the code that builds them only through an :class:`AgentSource`. Tests subclass it with their
own learners; the command line (and only it, or a caller above the harness) constructs
:class:`RegistrySource`, the reference agents. This module is the one of ``harness/`` that
imports ``agents`` (``docs/design.md``). Sources are pickled into Ray tasks, so they hold no
open resources.
"""
from __future__ import annotations

import abc
from pathlib import Path
from typing import Any

from harness.spec import HarnessError


class AgentSource(abc.ABC):
    """The agents the harness can run (``docs/agent_api.md``, "Agent sources").

    A subclass implements :meth:`names`, :meth:`make` and :meth:`load`; every other call has the
    default written here, which a subclass overrides where its agents know better. The harness
    calls each directly, never asking whether a source has it.
    """

    @abc.abstractmethod
    def names(self) -> tuple[str, ...]:
        """The agent names this source builds."""

    @abc.abstractmethod
    def make(self, name: str, env_id: str, *, seed: int, config_overrides: dict | None,
             n_envs: int | None, log_dir: Path | None) -> Any:
        """A new agent ``name`` for ``env_id`` (``docs/agent_api.md``, "Construction")."""

    @abc.abstractmethod
    def load(self, name: str, directory: Path) -> Any:
        """The agent of a checkpoint, ready to train on."""

    def make_in_mode(self, name: str, env_id: str, mode: dict[str, Any], *, seed: int,
                     config_overrides: dict | None, n_envs: int | None, log_dir: Path | None) -> Any:
        """:meth:`make`'s agent, training in ``mode`` (what :meth:`training_mode` recorded of this
        run's seeds) where its config leaves that to the machine, so that a run started on another
        machine goes on in its mode (docs/harness.md, "Determinism"). Default: :meth:`make`, the
        mode unused (the harness then refuses a seed whose mode differs from the run's)."""
        return self.make(name, env_id, seed=seed, config_overrides=config_overrides, n_envs=n_envs, log_dir=log_dir)

    def load_in_mode(self, name: str, directory: Path, mode: dict[str, Any]) -> Any:
        """:meth:`load`'s agent, training on in ``mode`` as :meth:`make_in_mode`. Default: :meth:`load`."""
        return self.load(name, directory)

    def load_policy(self, name: str, directory: Path) -> Any:
        """The agent of a checkpoint, to play its policy only (no replay buffer, no training
        envs, where the agent can leave them out). Default: :meth:`load`."""
        return self.load(name, directory)

    def budget_overrides(self, name: str, env_id: str, steps: int, overrides: dict[str, Any]) -> dict[str, Any]:
        """The config overrides that make ``steps`` the whole training budget of a seed;
        ``ValueError`` for a budget the agent cannot take. Default: ``total_timesteps = steps``."""
        return {"total_timesteps": int(steps), **overrides}

    def paper_budget(self, name: str, env_id: str) -> int | None:
        """The paper's training steps per seed (Tables A.3/A.4), shown beside shorter runs. Default: None."""
        return None

    def check_overrides(self, name: str, env_id: str, overrides: dict[str, Any]) -> str | None:
        """The problem with a ``--set`` key or value, in one line, or None. Default: None (any key)."""
        return None

    def variant(self, name: str, env_id: str, overrides: dict[str, Any]) -> str | None:
        """The entry's ``variant`` label for a run with ``overrides`` (an ablation of the agent,
        ``<agent>[key=value,...]``), or None for the agent itself. Default: None."""
        return None

    def config(self, name: str, env_id: str, overrides: dict[str, Any], n_envs: int | None) -> tuple[Any, str] | None:
        """(config, its hash) that a new agent made with ``overrides`` and ``n_envs`` will have, asked
        once per run and recorded in ``run.json``; every new seed's agent must report the same
        hash. Default: None (known only once an agent is built)."""
        return None

    def runtime_facts(self) -> dict[str, Any]:
        """What the agents' framework knows about this machine, recorded under ``hardware``. Default: nothing."""
        return {}

    def training_mode(self, name: str, agent: Any) -> dict[str, Any]:
        """How ``agent`` trains (precision, overlap, sampler workers), recorded in the entry's
        ``protocol``. Default: nothing."""
        return {}

    def prune_checkpoints(self, name: str, directory: Path) -> None:
        """Called when a seed has finished: drop what ``directory`` holds beyond the newest
        checkpoint. Default: keep everything."""

    def drop_replay(self, name: str, directory: Path) -> int:
        """Called for a finished, published seed (``harness.reference.publish --drop-replay``): delete
        the replay buffers of the checkpoints in ``directory``, keep what plays the policy; the
        bytes freed. Default: keep everything (0)."""
        return 0

    def export_policy(self, name: str, directory: Path, dest: Path) -> Path:
        """Called for a finished seed whose run is to go on on another machine
        (``harness.reference.carry``): write under ``dest`` a checkpoint of the newest one in
        ``directory`` that :meth:`load_policy` plays with the same actions and that holds no
        training state (small enough to travel in a repository); its step directory. Default:
        refused, since only the agent knows what of its checkpoint plays."""
        raise HarnessError(f"the agent source {type(self).__name__} cannot export the policy of a {name!r} "
                           "checkpoint (AgentSource.export_policy, docs/agent_api.md)")


class RegistrySource(AgentSource):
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

    def _known(self, name: str):
        """The class of agent ``name``, or None for a name the registry lacks (a result written by
        another source, read back to plot it), which gets the defaults of :class:`AgentSource`."""
        return self._registry().AGENTS.get(name)

    def names(self) -> tuple[str, ...]:
        return tuple(self._registry().AGENTS)

    def make(self, name, env_id, *, seed, config_overrides, n_envs, log_dir, training=None):
        # training: the run's mode (make_in_mode), which precision 'auto' and the default worker count take
        agent = self._registry().make_agent(name, env_id, seed=seed, config_overrides=config_overrides,
                                            n_envs=n_envs, log_dir=log_dir, training=training)
        return self._harness_checkpoints_only(agent)

    def load(self, name, directory, training=None):
        agent_class = self._registry().agent_class(name)
        return self._harness_checkpoints_only(agent_class.load_checkpoint(directory, training=training))

    def make_in_mode(self, name, env_id, mode, *, seed, config_overrides, n_envs, log_dir):
        return self.make(name, env_id, seed=seed, config_overrides=config_overrides, n_envs=n_envs, log_dir=log_dir,
                         training=dict(mode) or None)

    def load_in_mode(self, name, directory, mode):
        return self.load(name, directory, training=dict(mode) or None)

    def load_policy(self, name, directory):
        return self._registry().agent_class(name).load_checkpoint(directory, policy_only=True)

    def budget_overrides(self, name, env_id, steps, overrides):
        cls = self._known(name)
        if cls is None:
            return super().budget_overrides(name, env_id, steps, overrides)
        return cls.budget_overrides(env_id, steps, overrides)

    def paper_budget(self, name, env_id):
        cls = self._known(name)
        return None if cls is None else cls.paper_budget(env_id)

    def check_overrides(self, name, env_id, overrides):
        cls = self._known(name)
        return None if cls is None else cls.check_overrides(env_id, overrides)

    def variant(self, name, env_id, overrides):
        cls = self._known(name)
        return None if cls is None else cls.variant(env_id, overrides)

    def config(self, name, env_id, overrides, n_envs):
        cls = self._known(name)
        return None if cls is None else cls.new_config_and_hash(env_id, overrides, n_envs)

    def runtime_facts(self):
        return self._registry().runtime_facts()

    def training_mode(self, name, agent):
        return agent.training_mode()

    def prune_checkpoints(self, name, directory):
        # one checkpoint (with its replay buffer) is enough to extend a finished run
        self._registry().agent_class(name).prune_checkpoints(directory, keep=1)

    def drop_replay(self, name, directory):
        return self._registry().agent_class(name).drop_replay(directory)

    def export_policy(self, name, directory, dest):
        return self._registry().agent_class(name).export_policy(directory, dest)

    @staticmethod
    def _harness_checkpoints_only(agent):
        # The harness checkpoints after every evaluation chunk. The agent's own periodic
        # checkpoints (``checkpoint_interval``, into ``log_dir/checkpoints``) would write every
        # replay buffer a second time and could land between evaluation points.
        agent.checkpoint_dir = None
        return agent
