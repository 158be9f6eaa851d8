"""Per-environment hyperparameters as data (paper Tables A.3 and A.4), read into a typed config per agent.

``agents/configs/sac.yaml`` holds the SAC settings every agent starts from; ``dynsyn.yaml`` and
``sar.yaml`` add what is specific to those agents. Each file has a ``default`` section and an
``envs`` section keyed by the registry name of a task (``MyoLegsWalk``, ``FullBodyGait``...).
An agent class names its files once (``config_files``) and its config type once
(``config_class``: :class:`SACConfig` or a subclass adding the agent's own fields).

The resolved configuration of agent ``A`` on env ``E`` is, later layers winning::

    sac.default, sac.envs[standard(E)], sac.envs[E], A.default, A.envs[standard(E)], A.envs[E], overrides

where ``standard(E)`` is the standard task a generalization task reuses (registry ``standard_id``).
An id that is not in the musclebench registry (a test task, a user's own env) gets the
``default`` sections only. The result is checked against the config type when it is loaded: an
unknown or missing key, a value of the wrong type or outside its range is a one-line error
naming the key. It is hashed (:func:`config_hash`) and recorded as the plain dict
:meth:`SACConfig.as_dict` returns, exactly as the YAML gave it.
"""
from __future__ import annotations

import copy
import dataclasses
import hashlib
import json
import types
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Any, ClassVar

import yaml

CONFIG_DIR = Path(__file__).resolve().parents[1] / "configs"
# Integers YAML may give as floats (3e6 without a dot reads as a string, 3.0e6 as a float).
_INTEGER_KEYS = ("buffer_size", "total_timesteps", "n_envs", "batch_size", "learning_starts", "play_timesteps")


def _matches(value: Any, hint: Any) -> bool:
    """Whether ``value`` is of the annotated type (``int`` for a ``float`` field too; never ``bool``
    for a number)."""
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        return any(_matches(value, arm) for arm in typing.get_args(hint))
    if hint is type(None):
        return value is None
    if origin is list:
        (item,) = typing.get_args(hint) or (Any,)
        return isinstance(value, (list, tuple)) and all(_matches(v, item) for v in value)
    if hint is Any:
        return True
    if hint is bool:
        return isinstance(value, bool)
    if hint is float:
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if hint is int:
        return isinstance(value, int) and not isinstance(value, bool)
    return isinstance(value, hint)


def _type_name(hint: Any) -> str:
    return str(hint).replace("typing.", "").replace("<class '", "").replace("'>", "")


@dataclasses.dataclass(frozen=True)
class SACConfig:
    """SAC's hyperparameters (Table A.3; ``agents/configs/sac.yaml`` says what each one is)."""

    learning_rate: float
    learning_rate_schedule: str
    batch_size: int
    buffer_size: int
    learning_starts: int
    gamma: float
    tau: float
    train_freq: int
    gradient_steps: int
    target_update_interval: int
    n_envs: int
    ent_coef: float | str
    target_entropy: float | str
    net_arch: list[int]
    activation: str
    total_timesteps: int
    normalize_observation: bool
    clip_observation: float
    normalize_reward: bool
    n_workers: int | None
    checkpoint_interval: int
    checkpoint_keep: int
    device: str
    overlap: bool
    precision: str
    torch_threads: int
    # Constructor options of the training envs (gymnasium.make(env_id, **env_options)), e.g.
    # {start: stand}; {} is the env's defaults. The harness sets it from --env-set and builds its
    # evaluation env with the same options (docs/harness.md).
    env_options: dict

    CHOICES: ClassVar[dict[str, tuple[str, ...]]] = {
        "learning_rate_schedule": ("linear", "constant"),
        "activation": ("relu", "tanh", "elu"),
        "precision": ("fp32", "bf16", "auto"),
    }
    POSITIVE: ClassVar[tuple[str, ...]] = ("learning_rate", "batch_size", "buffer_size", "gamma", "tau", "train_freq",
                                           "gradient_steps", "target_update_interval", "n_envs", "torch_threads",
                                           "checkpoint_keep")
    NON_NEGATIVE: ClassVar[tuple[str, ...]] = ("learning_starts", "total_timesteps", "checkpoint_interval",
                                               "n_workers")
    AT_MOST_ONE: ClassVar[tuple[str, ...]] = ("gamma", "tau")
    # Keys an older checkpoint may lack, with the value it meant (a subclass adds its own).
    FILL_MISSING: ClassVar[dict[str, Any]] = {"env_options": {}}  # checkpoints before env options: the defaults

    def __post_init__(self) -> None:
        hints = typing.get_type_hints(type(self))
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if not _matches(value, hints[field.name]):
                raise TypeError(f"config key {field.name!r} must be {_type_name(hints[field.name])}, got {value!r}")
        for key, allowed in self.CHOICES.items():
            if getattr(self, key, None) not in allowed and hasattr(self, key):
                raise ValueError(f"config key {key!r} must be one of {', '.join(allowed)}; got {getattr(self, key)!r}")
        for key in self.POSITIVE:
            if not getattr(self, key) > 0:
                raise ValueError(f"config key {key!r} must be > 0, got {getattr(self, key)!r}")
        for key in self.NON_NEGATIVE:
            value = getattr(self, key)
            if value is not None and value < 0:
                raise ValueError(f"config key {key!r} must be >= 0, got {value!r}")
        for key in self.AT_MOST_ONE:
            if getattr(self, key) > 1:
                raise ValueError(f"config key {key!r} must be <= 1, got {getattr(self, key)!r}")
        if not all(isinstance(key, str) for key in self.env_options):
            raise TypeError(f"config key 'env_options' must map option names to values, got {self.env_options!r}")
        for key in ("ent_coef", "target_entropy"):
            value = getattr(self, key)
            if isinstance(value, str) and not (value == "auto" or (key == "ent_coef" and value.startswith("auto_"))):
                raise ValueError(f"config key {key!r} must be a number or 'auto', got {value!r}")

    @classmethod
    def keys(cls) -> tuple[str, ...]:
        return tuple(field.name for field in dataclasses.fields(cls))

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any], *, agent: str) -> SACConfig:
        """The typed config of ``values``; ``KeyError`` for an unknown or missing key."""
        known = cls.keys()
        unknown = sorted(set(values) - set(known))
        if unknown:
            raise KeyError(f"unknown config keys for agent {agent!r}: {unknown}; known keys: {sorted(known)}")
        values = {**SACConfig.FILL_MISSING, **cls.FILL_MISSING, **values}
        missing = [key for key in known if key not in values]
        if missing:
            raise KeyError(f"config of agent {agent!r} lacks keys {missing} (agents/configs/*.yaml)")
        return cls(**{key: copy.deepcopy(values[key]) for key in known})

    def as_dict(self) -> dict[str, Any]:
        """The plain values, as recorded in checkpoints and result entries and hashed.

        ``env_options`` is left out when empty (the env's defaults), so a config's hash is what it
        was before envs took options; ``from_mapping`` fills it back.
        """
        values = {field.name: copy.deepcopy(getattr(self, field.name)) for field in dataclasses.fields(self)}
        if not values["env_options"]:
            del values["env_options"]
        return values

    def replace(self, **changes: Any) -> SACConfig:
        return dataclasses.replace(self, **changes)


def load_config(files: tuple[str, ...], config_class: type[SACConfig], agent: str, env_id: str,
                overrides: Mapping[str, Any] | None = None) -> SACConfig:
    """The resolved, checked configuration of ``agent`` on ``env_id`` (see the module docstring).

    Agents call it through ``Agent.load_config``; by name, ``agents.registry.load_config``.
    """
    name, standard = env_names(env_id)
    config: dict[str, Any] = {}
    for file_name in files:
        data = _read(file_name)
        config.update(copy.deepcopy(data.get("default") or {}))
        envs = data.get("envs") or {}
        for key in dict.fromkeys(k for k in (standard, name) if k is not None):
            config.update(copy.deepcopy(envs.get(key) or {}))
    if overrides:
        unknown = set(overrides) - set(config)
        if unknown:
            raise KeyError(
                f"unknown config keys for agent {agent!r}: {sorted(unknown)}; known keys: {sorted(config)}"
            )
        config.update(copy.deepcopy(dict(overrides)))
    for key in _INTEGER_KEYS:  # 3.0e6 -> 3000000; 25.6 stays and is refused by the type check
        value = config.get(key)
        if isinstance(value, float) and value.is_integer():
            config[key] = int(value)
    return config_class.from_mapping(config, agent=agent)


def _read(name: str) -> dict[str, Any]:
    path = CONFIG_DIR / f"{name}.yaml"
    with open(path) as handle:
        data = yaml.safe_load(handle) or {}
    unknown = set(data) - {"default", "envs"}
    if unknown:
        raise ValueError(f"{path}: unknown top-level keys {sorted(unknown)}; expected 'default' and 'envs'")
    return data


def env_names(env_id: str) -> tuple[str | None, str | None]:
    """(registry name, registry name of its standard task), or (None, None) for an unregistered id."""
    from musclebench import registry

    try:
        entry = registry.get(env_id)
    except KeyError:
        return None, None
    standard = registry.get(entry.standard_id).name if entry.standard is not None else entry.name
    return entry.name, standard


def config_hash(config: SACConfig | Mapping[str, Any]) -> str:
    """sha256 of the canonical JSON of a config (its plain values), first 12 hex characters."""
    if isinstance(config, SACConfig):
        config = config.as_dict()
    canonical = json.dumps(config, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(canonical.encode()).hexdigest()[:12]
