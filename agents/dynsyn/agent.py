"""DynSyn-SAC: SB3 SAC with the DynSyn actor (agents.dynsyn.policy) and the schedule of the weight bound.

The bound on the per-muscle corrections grows with the training step t (environment steps summed
over the vectorized envs, as upstream):

    c(t) = min(max(k_D (t - a_D), 0), kappa)      a_D = ``weight_start``, k_D = ``weight_rate``

It is set before every environment step and therefore before every training call (upstream sets
it in ``train()``; with train_freq 1 the two coincide). Before a_D each muscle takes exactly its
group's action. ``predict`` uses the bound of the agent's current step (after a full paper run,
kappa, which is what upstream evaluates with).
"""
from __future__ import annotations

import dataclasses
import os
from pathlib import Path
from typing import Any, ClassVar

from synergy import Grouping, load_default

from agents.common.agent import Agent, _CallEveryStep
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

    # Checkpoints written before ``weight_network`` existed meant the upstream head.
    FILL_MISSING: ClassVar[dict[str, Any]] = {"weight_network": "shared"}

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.weight_network not in WEIGHT_NETWORKS:
            raise ValueError(f"config key 'weight_network' must be one of {', '.join(WEIGHT_NETWORKS)}; "
                             f"got {self.weight_network!r}")
        for key in ("weight_start", "weight_rate", "weight_scale"):
            if getattr(self, key) < 0:
                raise ValueError(f"config key {key!r} must be >= 0, got {getattr(self, key)!r}")


def resolve_groups(groups: str | os.PathLike | list | None, env_id: str) -> list[list[int]]:
    """The config's ``groups``, else the shipped representation of the env's model.

    ``groups`` is a list of lists of muscle indices, or the path of a representation JSON
    written by ``python -m agents.dynsyn generate`` (e.g. one made with ``--similarity pearson``),
    which must belong to the env's model.
    """
    if isinstance(groups, (str, os.PathLike)):
        return _groups_from_file(Path(groups), env_id)
    if groups is not None:
        return groups
    return load_default(env_id).groups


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

    def _policy(self, venv):
        n_muscles = int(venv.action_space.shape[0])
        groups = validate_groups(resolve_groups(self.config.groups, self.env_id), n_muscles)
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
        return [_CallEveryStep(self._set_bound)]
