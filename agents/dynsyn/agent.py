"""DynSyn-SAC: SB3 SAC with the DynSyn actor (agents.dynsyn.policy) and the schedule of the weight bound.

The bound on the per-muscle corrections grows with the training step t (environment steps summed
over the vectorized envs, as upstream):

    c(t) = min(max(k_D (t - a_D), 0), kappa)      a_D = ``weight_start``, k_D = ``weight_rate``

It is set before every environment step and therefore before every training call (upstream sets
it in ``train()``; with train_freq 1 the two coincide). Before a_D each muscle takes exactly its
group's action. ``predict`` uses the bound of the agent's current step (after a full paper run,
kappa, which is what upstream evaluates with).

The representation (``groups``, ``n_groups``, ``groups_seed``, ``generation_steps``; see
:func:`resolve_groups`) is the shipped grouping by default; the paper's ablations (Section 5,
Figure 7) are configurations of it: ``groups: random`` (a seeded random partition into the same
number of groups), ``groups: random_sized`` (a seeded random assignment of the muscles into groups
of exactly the DynSyn grouping's sizes) and ``n_groups: K`` (Algorithm 1's grouping into K groups). A run whose
representation keys differ from the defaults is a *variant*, named by :meth:`DynSynAgent.variant`
(e.g. ``dynsyn[groups=random]``), which the harness records in the result entry.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import os
from pathlib import Path
from typing import Any, ClassVar

from synergy import Grouping, load_default
from synergy.grouping import partition, random_groups, size_matched_groups

from agents.common.agent import Agent
from agents.common.callbacks import CallEveryStep
from agents.common.config import SACConfig
from agents.dynsyn.policy import WEIGHT_NETWORKS, DynSynPolicy, validate_groups


def weight_bound(step: int, start: float, rate: float, scale: float) -> float:
    """c(t) of the module docstring."""
    return min(max(rate * (step - start), 0.0), scale)


@dataclasses.dataclass(frozen=True)
class DynSynConfig(SACConfig):
    """SAC's settings plus DynSyn's own (``agents/configs/dynsyn.yaml``; Sec. 4, Tables A.3/A.4)."""

    weight_start: float
    weight_rate: float
    weight_scale: float
    weight_log_std: float
    weight_network: str
    groups: str | list[list[int]] | None
    n_groups: int | None
    groups_seed: int | None
    generation_steps: int | None

    # Checkpoints written before these keys existed meant the upstream head and the shipped grouping.
    FILL_MISSING: ClassVar[dict[str, Any]] = {"weight_network": "shared", "n_groups": None, "groups_seed": None,
                                              "generation_steps": None}

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.weight_network not in WEIGHT_NETWORKS:
            raise ValueError(f"config key 'weight_network' must be one of {', '.join(WEIGHT_NETWORKS)}; "
                             f"got {self.weight_network!r}")
        for key in ("weight_start", "weight_rate", "weight_scale"):
            if getattr(self, key) < 0:
                raise ValueError(f"config key {key!r} must be >= 0, got {getattr(self, key)!r}")
        check_representation(self.groups, self.n_groups, self.groups_seed, self.generation_steps)


RANDOM = "random"  # the value of ``groups`` that asks for a random partition (a file named so: ./random)
# the value that asks for a random assignment into groups of the DynSyn grouping's sizes (a file: ./random_sized)
RANDOM_SIZED = "random_sized"
RANDOM_KINDS = (RANDOM, RANDOM_SIZED)


def check_representation(groups: Any, n_groups: int | None, groups_seed: int | None, generation_steps: int | None,
                         n_muscles: int | None = None) -> None:
    """``ValueError`` (one line, naming the key) unless the representation keys make sense together.

    ``n_groups`` must be from 1 to the number of muscles (when known); it applies to the shipped
    representation (Algorithm 1 for K groups), to ``groups: random`` and to ``groups:
    random_sized`` (the sizes of Algorithm 1's K groups), not to a given list or file, which has
    its own count. ``groups_seed`` applies to the random groupings only; ``generation_steps``
    (Algorithm 1's N_s) only to a generated grouping.
    """
    given = groups is not None and groups not in RANDOM_KINDS
    if n_groups is not None:
        if n_groups < 1 or (n_muscles is not None and n_groups > n_muscles):
            bound = f"between 1 and the number of muscles ({n_muscles})" if n_muscles is not None else "at least 1"
            raise ValueError(f"config key 'n_groups' must be {bound}, got {n_groups!r}")
        if given:
            raise ValueError("config key 'n_groups' applies to the shipped representation or to groups: random "
                             "or random_sized; a groups list or file has its own number of groups (set n_groups: null)")
    if groups_seed is not None:
        if groups not in RANDOM_KINDS:
            raise ValueError("config key 'groups_seed' applies to groups: random or random_sized only "
                             "(set groups_seed: null)")
        if groups_seed < 0:
            raise ValueError(f"config key 'groups_seed' must be >= 0, got {groups_seed!r}")
    if generation_steps is not None:
        if groups is not None:
            raise ValueError("config key 'generation_steps' applies to a generated grouping (groups: null) only "
                             "(set generation_steps: null)")
        if generation_steps < 100:
            raise ValueError(f"config key 'generation_steps' must be at least 100 frames (one segment), "
                             f"got {generation_steps!r}")


def resolve_groups(groups: str | os.PathLike | list | None, env_id: str, *, n_groups: int | None = None,
                   groups_seed: int | None = None, generation_steps: int | None = None, seed: int = 0,
                   n_muscles: int | None = None) -> list[list[int]]:
    """The muscle groups of the config's representation on ``env_id``.

    * ``groups`` a list of lists of muscle indices: those groups.
    * ``groups`` a path: the representation JSON written by ``python -m agents.dynsyn generate``
      (e.g. one made with ``--similarity pearson``), which must belong to the env's model.
    * ``groups: random`` (paper Figure 7b): :func:`synergy.grouping.random_groups` of the env's
      muscles into ``n_groups`` groups (``None``: as many as the shipped grouping has, e.g. 40 on
      Legs), drawn from ``groups_seed`` (``None``: ``seed``, the run's training seed, so each
      training seed has its own random partition).
    * ``groups: random_sized`` (the size-matched reading of Figure 7b):
      :func:`synergy.grouping.size_matched_groups`, the muscles assigned at random into groups of
      exactly the sizes of the DynSyn grouping this config would otherwise use (the shipped one;
      with ``n_groups`` K, Algorithm 1's K groups), drawn from ``groups_seed`` (``None``: ``seed``).
    * ``groups`` null: the shipped grouping of the env's model; with ``n_groups`` K or
      ``generation_steps`` N_s, Algorithm 1's grouping into K groups from N_s frames, shipped,
      cached or generated once (:func:`synergy.store.grouping_for`; paper Figure 7a).
    """
    if groups == RANDOM:
        return _random_groups(env_id, n_groups, seed if groups_seed is None else groups_seed, n_muscles)
    if groups == RANDOM_SIZED:
        return _size_matched_groups(env_id, n_groups, seed if groups_seed is None else groups_seed, n_muscles)
    if isinstance(groups, (str, os.PathLike)):
        return _groups_from_file(Path(groups), env_id)
    if groups is not None:
        return groups
    if n_groups is not None or generation_steps is not None:
        from synergy.store import grouping_for

        count = n_groups if n_groups is not None else load_default(env_id).n_groups
        return grouping_for(env_id, count, steps=generation_steps)[0].groups
    return load_default(env_id).groups


def _random_groups(env_id: str, n_groups: int | None, seed: int, n_muscles: int | None) -> list[list[int]]:
    from musclebench import registry

    try:
        entry = registry.get(env_id)
    except KeyError:
        entry = None
    if n_muscles is None:
        if entry is None:
            raise ValueError(f"DynSyn on {env_id}: groups: random needs the number of muscles of an unregistered env")
        n_muscles = entry.n_muscles
    if n_groups is None:
        if entry is None:
            raise ValueError(f"DynSyn on {env_id}: groups: random on an env without a shipped grouping needs n_groups")
        n_groups = load_default(env_id).n_groups
    check_representation(RANDOM, n_groups, seed, None, n_muscles)
    return random_groups(n_muscles, n_groups, seed)


def _size_matched_groups(env_id: str, n_groups: int | None, seed: int, n_muscles: int | None) -> list[list[int]]:
    from musclebench import registry

    try:
        registry.get(env_id)
    except KeyError:
        raise ValueError(f"DynSyn on {env_id}: groups: random_sized takes its group sizes from the DynSyn grouping "
                         "of a registered env's model; this env has none") from None
    check_representation(RANDOM_SIZED, n_groups, seed, None, n_muscles)
    sizes = [len(group) for group in resolve_groups(None, env_id, n_groups=n_groups)]
    if n_muscles is not None and sum(sizes) != n_muscles:
        raise ValueError(f"DynSyn on {env_id}: the DynSyn grouping's sizes cover {sum(sizes)} muscles, "
                         f"the env has {n_muscles}")
    return size_matched_groups(sizes, seed)


def _label_value(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, list):
        digest = hashlib.sha256(json.dumps(value, separators=(",", ":")).encode()).hexdigest()[:10]
        return f"list:{digest}"
    if isinstance(value, (str, os.PathLike)) and str(value) not in RANDOM_KINDS:
        name = "".join(ch if ch.isascii() and (ch.isalnum() or ch in "_.-") else "_" for ch in Path(value).name)
        return f"file:{name[:40] or '_'}"
    return str(value)


def _groups_from_file(path: Path, env_id: str) -> list[list[int]]:
    from musclebench import registry

    if not path.is_file():
        raise FileNotFoundError(f"DynSyn on {env_id}: the groups file {path} does not exist")
    rep = Grouping.load(path)
    entry = registry.get(env_id)
    if rep.model != entry.model or len(rep.muscles) != entry.n_muscles:
        raise ValueError(
            f"DynSyn on {env_id}: {path} groups the {len(rep.muscles)} muscles of model {rep.model!r}, "
            f"but the env uses model {entry.model!r} with {entry.n_muscles} muscles"
        )
    return rep.groups


class DynSynAgent(Agent):
    """DynSyn-SAC (paper Sec. 4, Tables A.3/A.4); the config's ``groups`` or the shipped grouping."""

    name = "dynsyn"
    config_files = ("sac", "dynsyn")
    config_class = DynSynConfig

    # The config keys that choose the representation: a run that changes one is a variant.
    REPRESENTATION_KEYS: ClassVar[tuple[str, ...]] = ("groups", "n_groups", "groups_seed", "generation_steps")

    @classmethod
    def load_config(cls, env_id: str, overrides: dict[str, Any] | None = None) -> DynSynConfig:
        """As :meth:`Agent.load_config`; ``n_groups`` is also checked against the env's muscles."""
        config = super().load_config(env_id, overrides)
        from musclebench import registry

        try:
            n_muscles = registry.get(env_id).n_muscles
        except KeyError:
            return config  # an unregistered env: checked against its action space when built
        check_representation(config.groups, config.n_groups, config.groups_seed, config.generation_steps, n_muscles)
        return config

    @classmethod
    def check_overrides(cls, env_id: str, overrides: dict[str, Any]) -> str | None:
        """As :meth:`Agent.check_overrides`, and a given grouping (a file or a list) is read and
        checked against the env's model before anything runs, so a seed cannot fail on it."""
        problem = super().check_overrides(env_id, overrides)
        if problem is not None or overrides.get("groups") is None or overrides.get("groups") in RANDOM_KINDS:
            return problem
        from musclebench import registry

        groups = overrides["groups"]
        try:
            n_muscles = registry.get(env_id).n_muscles
        except KeyError:
            return None  # an unregistered env: checked against its action space when built
        try:
            if isinstance(groups, (str, os.PathLike)):
                groups = _groups_from_file(Path(groups), env_id)
            partition(groups, n_muscles, f"DynSyn on {env_id}")
        except (OSError, ValueError, KeyError, TypeError) as exc:
            return " ".join(str(exc).split()) or type(exc).__name__
        return None

    @classmethod
    def variant(cls, env_id: str, overrides: dict[str, Any] | None = None) -> str | None:
        """The variant label of a run with ``overrides``, e.g. ``dynsyn[groups=random]`` or
        ``dynsyn[n_groups=20]`` or ``dynsyn[groups=random_sized]``: the representation keys whose resolved values differ from the
        env's defaults, in :data:`REPRESENTATION_KEYS` order; None for the default representation.

        A list of groups is named by a digest of it (``groups=list:<sha256[:10]>``), a file by
        its name (``groups=file:<name>``, characters outside ``A-Za-z0-9_.-`` replaced by ``_``).
        """
        default = cls.load_config(env_id).as_dict()
        config = cls.load_config(env_id, overrides).as_dict()
        parts = []
        for key in cls.REPRESENTATION_KEYS:
            if config[key] != default[key]:
                parts.append(f"{key}={_label_value(config[key])}")
        return f"{cls.name}[{','.join(parts)}]" if parts else None

    def _policy(self, venv):
        n_muscles = int(venv.action_space.shape[0])
        config = self.config
        groups = resolve_groups(config.groups, self.env_id, n_groups=config.n_groups, groups_seed=config.groups_seed,
                                generation_steps=config.generation_steps, seed=self.seed, n_muscles=n_muscles)
        groups = validate_groups(groups, n_muscles)
        self.groups = groups
        return DynSynPolicy, {
            "groups": groups,
            "weight_scale": float(self.config.weight_scale),
            "weight_log_std": float(self.config.weight_log_std),
            "weight_network": self.config.weight_network,
        }

    def current_weight_bound(self, step: int | None = None) -> float:
        config = self.config
        return weight_bound(
            self.num_timesteps if step is None else step,
            float(config.weight_start), float(config.weight_rate), float(config.weight_scale),
        )

    def _set_bound(self, step: int) -> None:
        self.model.policy.actor.set_weight_bound(self.current_weight_bound(step))

    def _extra_callbacks(self):
        return [CallEveryStep(lambda: self._set_bound(self.model.num_timesteps), at_start=True)]
