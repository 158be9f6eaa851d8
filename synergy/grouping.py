"""The muscle grouping: one type, its one validation, and its JSON file.

A grouping partitions the muscles of a model (indices in actuator order) into groups. Its
canonical form, the only one a :class:`Grouping` holds and the file stores, has every group
ascending and the groups sorted by their first member. :func:`partition` is the one check of
that (the DynSyn policy uses it for groups given in a config, :class:`Grouping` for its own);
:func:`group_of_muscle` is the one computation of each muscle's group.

The file (``format_version`` 1) is JSON with the keys, in this order: ``format_version``,
``env``, ``model``, ``n_muscles``, ``n_groups``, ``muscles`` (names), ``groups``, ``medoids``
(one per group, in group order), ``loss`` and ``params`` (how it was made). It has no
timestamps, so the same grouping is the same bytes. A file that is not such a grouping is
refused with a :class:`GroupingFileError` whose message is one line naming the file.
"""
from __future__ import annotations

import dataclasses
import importlib.resources
import json
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

FORMAT_VERSION = 1
MAX_FILE_BYTES = 4 * 1024 * 1024  # a grouping of a few thousand muscles is well under this
_KEYS = ("format_version", "env", "model", "n_muscles", "n_groups", "muscles", "groups", "medoids", "loss", "params")


class GroupingFileError(ValueError):
    """A file that is not a readable grouping; the message is one line and names the file."""


def partition(groups: Sequence[Sequence[int]], n_muscles: int, label: str | None = None) -> list[list[int]]:
    """The canonical form of ``groups``; ``ValueError`` unless they partition ``range(n_muscles)``.

    ``label`` (a file, an env id) starts the error message when given.
    """
    at = f"{label}: " if label else ""
    try:
        cleaned = [sorted(_index(m) for m in group) for group in groups]
    except TypeError as error:
        raise ValueError(f"{at}groups must be a list of lists of muscle indices, got {_short(groups)}") from error
    if any(len(group) == 0 for group in cleaned):
        raise ValueError(f"{at}groups must not be empty")
    members = sorted(m for group in cleaned for m in group)
    if members != list(range(n_muscles)):
        missing = sorted(set(range(n_muscles)) - set(members))
        extra = sorted(m for m in set(members) if not 0 <= m < n_muscles or members.count(m) > 1)
        raise ValueError(
            f"{at}groups must be a partition of the {n_muscles} muscle indices 0..{n_muscles - 1}; "
            f"missing {missing[:10]}, out of range or repeated {extra[:10]}"
        )
    return sorted(cleaned, key=lambda group: group[0])


def group_of_muscle(groups: Sequence[Sequence[int]], n_muscles: int) -> np.ndarray:
    """``out[m]`` is the index of the group holding muscle ``m`` (int64; ``groups`` a partition)."""
    out = np.empty(n_muscles, dtype=np.int64)
    for g, members in enumerate(groups):
        out[list(members)] = g
    return out


def same_group_matrix(groups: Sequence[Sequence[int]], n_muscles: int) -> np.ndarray:
    """``(n_muscles, n_muscles)`` float64: 1 where two muscles share a group, else 0."""
    labels = group_of_muscle(groups, n_muscles)
    return (labels[:, None] == labels[None, :]).astype(np.float64)


def groups_from_labels(labels: np.ndarray, medoids: Sequence[int]) -> tuple[list[list[int]], list[int]]:
    """Canonical groups from per-muscle cluster labels ``0..len(medoids)-1``; medoids in group order."""
    labels = np.asarray(labels)
    groups = [np.flatnonzero(labels == g).tolist() for g in range(len(medoids))]
    order = sorted(range(len(groups)), key=lambda g: groups[g][0])
    return [groups[g] for g in order], [int(medoids[g]) for g in order]


@dataclasses.dataclass
class Grouping:
    """A canonical partition of the muscles ``muscles`` (actuator order) into ``groups``.

    ``env`` and ``model`` name where it was made (an env id and the registry's model key, or a
    test's label), ``medoids`` the representative muscle of each group, ``loss`` the k-medoids
    loss and ``params`` everything else that made it (Algorithm 1's parameters, the command).
    """

    env: str
    model: str
    muscles: tuple[str, ...]
    groups: list[list[int]]
    medoids: list[int]
    loss: float
    params: dict[str, Any]

    def __post_init__(self) -> None:
        self.muscles = tuple(self.muscles)
        canonical = partition(self.groups, len(self.muscles), self.env)
        if canonical != [list(g) for g in self.groups]:
            raise ValueError(f"{self.env}: groups must be ascending and sorted by their first index")
        self.groups = canonical
        self.medoids = [int(m) for m in self.medoids]
        if len(self.medoids) != len(self.groups) or any(m not in g for m, g in zip(self.medoids, self.groups)):
            raise ValueError(f"{self.env}: each group needs exactly one medoid that belongs to it")

    @property
    def n_groups(self) -> int:
        return len(self.groups)

    @property
    def n_muscles(self) -> int:
        return len(self.muscles)

    @property
    def group_of_muscle(self) -> np.ndarray:
        return group_of_muscle(self.groups, self.n_muscles)

    def same_group(self) -> np.ndarray:
        """``(n_muscles, n_muscles)`` float64: 1 where two muscles share a group, else 0."""
        return same_group_matrix(self.groups, self.n_muscles)

    # ------------------------------------------------------------------ the file
    def to_dict(self) -> dict[str, Any]:
        return {
            "format_version": FORMAT_VERSION,
            "env": self.env,
            "model": self.model,
            "n_muscles": self.n_muscles,
            "n_groups": self.n_groups,
            "muscles": list(self.muscles),
            "groups": self.groups,
            "medoids": self.medoids,
            "loss": self.loss,
            "params": self.params,
        }

    def to_text(self) -> str:
        """The file's text: readable and stable, one key per line, one group per line."""
        lines = []
        for key, value in self.to_dict().items():
            if key == "groups":
                inner = ",\n".join("  " + json.dumps(g, separators=(",", ":")) for g in value)
                text = "[\n" + inner + "\n ]"
            elif key == "params":
                text = json.dumps(value, indent=2, sort_keys=True).replace("\n", "\n ")
            else:
                text = json.dumps(value, separators=(", ", ": "))
            lines.append(f" {json.dumps(key)}: {text}")
        return "{\n" + ",\n".join(lines) + "\n}\n"

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the file atomically (a reader sees the old file or the new one); its path."""
        from musclebench.fileio import write_text_atomic

        return write_text_atomic(path, self.to_text())

    @classmethod
    def from_dict(cls, data: Any, source: str = "grouping") -> "Grouping":
        """The grouping of a decoded file; :class:`GroupingFileError` (one line) unless it is one."""
        try:
            return cls._from_dict(data, source)
        except GroupingFileError:
            raise
        except (ValueError, TypeError, KeyError) as error:
            message = str(error.args[0] if isinstance(error, KeyError) and error.args else error)
            if not message.startswith(source):
                message = f"{source}: {message}"
            raise GroupingFileError(" ".join(message.split())) from error

    @classmethod
    def _from_dict(cls, data: Any, source: str) -> "Grouping":
        if not isinstance(data, dict):
            raise GroupingFileError(f"{source}: not a DynSyn grouping (a JSON object with the keys {', '.join(_KEYS)})")
        missing = [k for k in ("env", "model", "muscles", "groups", "medoids", "loss", "params") if k not in data]
        if missing:
            raise GroupingFileError(f"{source}: not a DynSyn grouping, missing keys {missing}")
        version = data.get("format_version", FORMAT_VERSION)
        if version != FORMAT_VERSION:
            raise GroupingFileError(f"{source}: format_version {version!r}, this musclebench reads {FORMAT_VERSION}")
        muscles = data["muscles"]
        if not isinstance(muscles, list) or not all(isinstance(m, str) for m in muscles):
            raise GroupingFileError(f"{source}: 'muscles' must be a list of muscle names")
        groups, medoids = data["groups"], data["medoids"]
        if not isinstance(groups, list) or not all(isinstance(g, list) for g in groups):
            raise GroupingFileError(f"{source}: 'groups' must be a list of lists of muscle indices")
        if not isinstance(medoids, list):
            raise GroupingFileError(f"{source}: 'medoids' must be a list of muscle indices")
        if not isinstance(data["params"], dict):
            raise GroupingFileError(f"{source}: 'params' must be an object")
        grouping = cls(
            env=str(data["env"]), model=str(data["model"]), muscles=tuple(muscles),
            groups=[[_index(m) for m in g] for g in groups], medoids=[_index(m) for m in medoids],
            loss=float(data["loss"]), params=dict(data["params"]),
        )
        for key, actual in (("n_muscles", grouping.n_muscles), ("n_groups", grouping.n_groups)):
            if key in data and data[key] != actual:
                raise GroupingFileError(f"{source}: {key} is {data[key]!r} but the file lists {actual}")
        return grouping

    @classmethod
    def load(cls, path) -> "Grouping":
        """Read a grouping file (a path or an ``importlib.resources`` ``Traversable``), at most
        :data:`MAX_FILE_BYTES`; :class:`GroupingFileError` (one line) for a file that is not one."""
        source = str(path)
        if isinstance(path, (str, os.PathLike)):
            path = Path(path)
        try:
            with path.open("rb") as fh:
                raw = fh.read(MAX_FILE_BYTES + 1)
        except FileNotFoundError:
            raise
        except OSError as error:
            raise GroupingFileError(f"{source}: cannot be read ({error.strerror or error})") from error
        if len(raw) > MAX_FILE_BYTES:
            raise GroupingFileError(f"{source}: larger than {MAX_FILE_BYTES} bytes, not a DynSyn grouping")
        try:
            data = json.loads(raw.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as error:
            raise GroupingFileError(f"{source}: not a DynSyn grouping (invalid JSON: {error})") from error
        return cls.from_dict(data, source=source)


def _index(value: Any) -> int:
    """A muscle index: an int (or an integral numpy scalar), never a bool, float or string."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"muscle indices must be integers, got {value!r}")
    return int(value)


def _short(value: Any, limit: int = 80) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


# ---------------------------------------------------------------------- the shipped groupings
def default_path(model_key: str):
    """The shipped grouping of a model (a ``Traversable`` inside the package ``synergy``)."""
    return importlib.resources.files("synergy") / "groupings" / f"{model_key}.json"


def load_default(env_id: str) -> Grouping:
    """The shipped grouping of the env's model (generalization tasks share their model's file)."""
    from musclebench import registry

    entry = registry.get(env_id)
    path = default_path(entry.model)
    if not path.is_file():
        raise FileNotFoundError(
            f"no shipped DynSyn grouping for model {entry.model!r} (expected synergy/groupings/{entry.model}.json); "
            f"make it with: python -m synergy generate --env {entry.standard_id} --out synergy/groupings/{entry.model}.json"
        )
    return Grouping.load(path)


# ------------------------------------------------------------------ muscle names


def side_of(name: str) -> str | None:
    """``"l"``/``"r"`` for a muscle of the left/right leg (name suffix ``_l``/``_r``), else None."""
    if name.endswith("_l"):
        return "l"
    if name.endswith("_r"):
        return "r"
    return None


def display_order(names: tuple[str, ...]) -> np.ndarray:
    """Left-leg muscles first, then the right-leg muscles in the mirrored order, then the rest."""
    left = [i for i, n in enumerate(names) if side_of(n) == "l"]
    index = {n: i for i, n in enumerate(names)}
    right = [index[names[i][:-1] + "r"] for i in left if names[i][:-1] + "r" in index]
    rest = [i for i in range(len(names)) if i not in set(left) | set(right)]
    return np.array(left + right + rest, dtype=np.intp)


# ------------------------------------------------------------------ the random grouping (ablation)
RANDOM_METHOD = (
    "numpy PCG64(seed): permutation of the muscles; the first n_groups of it found one group each, "
    "every other muscle joins a group drawn uniformly"
)


def random_groups(n_muscles: int, n_groups: int, seed: int) -> list[list[int]]:
    """A random partition of ``range(n_muscles)`` into exactly ``n_groups`` non-empty groups (canonical).

    The paper's ablation (Section 5, Figure 7b) compares the DynSyn grouping with a random one of
    the same number of groups. A pure function of its arguments (:data:`RANDOM_METHOD`): a
    permutation of the muscles, whose first ``n_groups`` muscles each found a group (so none is
    empty) while every other muscle joins a group drawn uniformly at random.
    """
    for name, value in (("n_muscles", n_muscles), ("n_groups", n_groups), ("seed", seed)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
            raise TypeError(f"random grouping: {name} must be an integer, got {value!r}")
    if n_muscles < 1:
        raise ValueError(f"random grouping: n_muscles must be at least 1, got {n_muscles}")
    if not 1 <= n_groups <= n_muscles:
        raise ValueError(f"random grouping: n_groups must be between 1 and n_muscles ({n_muscles}), got {n_groups}")
    if seed < 0:
        raise ValueError(f"random grouping: seed must be >= 0, got {seed}")
    rng = np.random.Generator(np.random.PCG64(int(seed)))
    order = rng.permutation(int(n_muscles))
    labels = np.empty(int(n_muscles), dtype=np.int64)
    labels[order[:n_groups]] = np.arange(n_groups)
    labels[order[n_groups:]] = rng.integers(0, n_groups, size=int(n_muscles) - int(n_groups))
    groups = [np.flatnonzero(labels == g).tolist() for g in range(n_groups)]
    return partition(groups, int(n_muscles))


def random_grouping(n_muscles: int, n_groups: int, seed: int, *, muscles: Sequence[str] | None = None,
                    env: str = "random", model: str = "custom") -> Grouping:
    """:func:`random_groups` as a :class:`Grouping`; ``params`` records how it was drawn.

    A random group has no medoid: each group's first (lowest-index) muscle stands in for one,
    and ``loss`` is NaN (no clustering happened).
    """
    groups = random_groups(n_muscles, n_groups, seed)
    names = tuple(muscles) if muscles is not None else tuple(f"muscle_{i}" for i in range(n_muscles))
    if len(names) != n_muscles:
        raise ValueError(f"random grouping: {len(names)} muscle names for {n_muscles} muscles")
    params = {"kind": "random", "seed": int(seed), "groups": int(n_groups), "method": RANDOM_METHOD}
    return Grouping(env=env, model=model, muscles=names, groups=groups, medoids=[g[0] for g in groups],
                    loss=float("nan"), params=params)


SIZE_MATCHED_METHOD = (
    "numpy PCG64(seed): permutation of the muscles, cut in order into consecutive runs of the given "
    "group sizes (largest first)"
)


def size_matched_groups(sizes: Sequence[int], seed: int) -> list[list[int]]:
    """A random partition of ``range(sum(sizes))`` into groups of exactly ``sizes`` (canonical).

    The size-matched reading of the paper's random grouping (Section 5, Figure 7b): the group
    sizes of a DynSyn grouping kept, the members drawn at random, so that the ablation compares
    membership alone. A pure function of the multiset of sizes and the seed
    (:data:`SIZE_MATCHED_METHOD`): a permutation of the muscles cut, in order, into runs of the
    sizes sorted largest first.
    """
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"size-matched random grouping: seed must be an integer, got {seed!r}")
    if seed < 0:
        raise ValueError(f"size-matched random grouping: seed must be >= 0, got {seed}")
    sizes = list(sizes)
    if not sizes or any(isinstance(s, bool) or not isinstance(s, (int, np.integer)) or s < 1 for s in sizes):
        raise ValueError(f"size-matched random grouping: sizes must be integers >= 1, got {_short(sizes)}")
    sizes = sorted((int(s) for s in sizes), reverse=True)
    n_muscles = sum(sizes)
    order = np.random.Generator(np.random.PCG64(int(seed))).permutation(n_muscles)
    bounds = np.cumsum([0, *sizes])
    groups = [sorted(order[a:b].tolist()) for a, b in zip(bounds[:-1], bounds[1:])]
    return partition(groups, n_muscles)
