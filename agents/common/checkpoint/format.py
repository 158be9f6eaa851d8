"""The on-disk format of one checkpoint step directory: its manifest, and ``state.pt`` as data.

Loading trusts nothing of what it reads (see docs/trust.md): every file is checked against the
manifest's size and SHA-256 before it is opened (:func:`verify_checkpoint`), ``state.pt`` is read
with ``torch.load(weights_only=True)`` (tensors and plain containers only: nothing is unpickled
as code; numpy arrays are stored as tensors of their bytes with dtype and shape, :func:`encode`),
and the replay arrays with ``numpy.load(allow_pickle=False)``. Checkpoints of format 2 (one whole
``.npy`` per array) still load.
"""
from __future__ import annotations

import json
import pickle
from pathlib import Path
from typing import Any

import numpy as np
import torch as th

from musclebench.assets import sha256_file


# 2: manifest lists every file's SHA-256; state.pt holds tensors and plain data only.
# 3: replay arrays as chunk files, unchanged chunks hardlinked from the previous checkpoint.
# 4: state.pt also holds the training envs' episodes in progress (agents.common.sampler_state),
#    so that a resumed run is the uninterrupted one; files as in 3.
FORMAT_VERSION = 4
READABLE_FORMATS = (2, 3, 4)
CHUNKED_FORMATS = (3, 4)  # replay chunks a later checkpoint may hardlink
MANIFEST = "manifest.json"
POLICY_ONLY_STATE = "state.pt"  # the one file a policy-only load reads


class CheckpointError(RuntimeError):
    """A checkpoint is missing, incomplete, corrupt, or holds something other than data."""


class WrongAgentError(CheckpointError):
    """The checkpoint is sound but of another agent than the class asked to load it."""


# ------------------------------------------------------------------------- plain data only

_NDARRAY = "__ndarray__"
_PLAIN = (bool, int, float, str, type(None))


def encode(value: Any, where: str = "state") -> Any:
    """``value`` with every numpy array as ``{__ndarray__: bytes tensor, dtype, shape}`` and every
    numpy scalar as a Python number, so that ``torch.load(weights_only=True)`` reads it back."""
    if isinstance(value, np.generic):  # before the plain types: np.float64 is a float subclass
        return value.item()
    if isinstance(value, th.Tensor) or isinstance(value, _PLAIN):
        return value
    if isinstance(value, np.ndarray):
        if value.dtype.hasobject:
            raise TypeError(f"{where}: a numpy array of objects cannot go into a checkpoint")
        data = np.ascontiguousarray(value)
        return {_NDARRAY: th.from_numpy(data.view(np.uint8).reshape(-1).copy()),
                "dtype": data.dtype.str, "shape": list(data.shape)}
    if isinstance(value, dict):
        return {key: encode(item, f"{where}.{key}") for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        items = [encode(item, f"{where}[{i}]") for i, item in enumerate(value)]
        return items if isinstance(value, list) else tuple(items)
    raise TypeError(f"{where}: a {type(value).__name__} cannot go into a checkpoint (tensors, numpy arrays "
                    "and plain data only)")


def decode(value: Any) -> Any:
    if isinstance(value, dict):
        if _NDARRAY in value:
            dtype = np.dtype(str(value["dtype"]))
            if dtype.hasobject:
                raise CheckpointError("a stored array claims an object dtype")
            raw = value[_NDARRAY].numpy().tobytes()
            return np.frombuffer(raw, dtype=dtype).reshape([int(n) for n in value["shape"]]).copy()
        return {key: decode(item) for key, item in value.items()}
    if isinstance(value, list):
        return [decode(item) for item in value]
    if isinstance(value, tuple):
        return tuple(decode(item) for item in value)
    return value


def file_table(step_dir: Path, linked: dict[str, tuple[Path, dict[str, Any]]] | None = None) -> dict[str, dict[str, Any]]:
    """Size and SHA-256 of every file under ``step_dir``. A file of ``linked`` (its name: the
    file it was hardlinked from and that file's manifest entry) takes the entry without being
    read when it is the same inode at the entry's size; any other file is hashed."""
    linked = linked or {}
    table = {}
    for path in sorted(step_dir.rglob("*")):
        if not path.is_file() or path.name == MANIFEST:
            continue
        name = path.relative_to(step_dir).as_posix()
        stat = path.stat()
        if name in linked:
            source, entry = linked[name]
            try:
                before = source.stat()
            except OSError:
                before = None
            if before is not None and (before.st_ino, before.st_dev) == (stat.st_ino, stat.st_dev) \
                    and stat.st_size == entry["size"]:
                table[name] = {"size": entry["size"], "sha256": entry["sha256"]}
                continue
        table[name] = {"size": stat.st_size, "sha256": sha256_file(path)}
    return table


def verify_checkpoint(step_dir: Path, only: tuple[str, ...] | None = None) -> dict[str, Any]:
    """The manifest of ``step_dir`` after checking every file it lists (size and SHA-256) and
    that no file is missing from it.

    ``only``: check just these listed files (a policy-only load reads ``state.pt`` alone; the
    replay arrays, gigabytes at the paper's budgets, are neither hashed nor read).

    Raises:
        CheckpointError: naming the file and what is wrong with it.
    """
    manifest_path = step_dir / MANIFEST
    if not step_dir.is_dir():
        raise CheckpointError(f"{step_dir} is missing")
    try:
        manifest = json.loads(manifest_path.read_text())
    except FileNotFoundError:
        raise CheckpointError(f"{step_dir} is incomplete: it has no {MANIFEST} (written last)") from None
    except (OSError, ValueError) as exc:
        raise CheckpointError(f"{manifest_path} is unreadable: {exc}") from None
    if not isinstance(manifest, dict) or manifest.get("format") not in READABLE_FORMATS:
        found = manifest.get("format") if isinstance(manifest, dict) else None
        raise CheckpointError(f"{step_dir} has checkpoint format {found!r}, not one of {READABLE_FORMATS} (a "
                              "checkpoint from before verified checkpoints cannot be loaded safely; start the run "
                              "again)")
    files = manifest.get("files")
    if not isinstance(files, dict) or "state.pt" not in files:
        raise CheckpointError(f"{manifest_path} lists no files")
    for name, expected in files.items():
        path = step_dir / name
        if ".." in Path(name).parts or Path(name).is_absolute():
            raise CheckpointError(f"{manifest_path} names a file outside the checkpoint: {name!r}")
        if only is not None and name not in only:
            continue
        if not path.is_file():
            raise CheckpointError(f"{path} is missing")
        size = path.stat().st_size
        if size != expected.get("size"):
            raise CheckpointError(f"{path} has {size} bytes, the manifest says {expected.get('size')} (truncated "
                                  "or changed)")
        digest = sha256_file(path)
        if digest != expected.get("sha256"):
            shared = (" (a chunk hardlinked from or into another checkpoint: that one holds the same damage)"
                      if path.stat().st_nlink > 1 else "")
            raise CheckpointError(f"{path} is corrupt: sha256 {digest}, the manifest says "
                                  f"{expected.get('sha256')}{shared}")
    unlisted = sorted(set(_listed_files(step_dir)) - set(files)) if only is None else []
    if unlisted:
        raise CheckpointError(f"{step_dir} holds files its manifest does not list: {', '.join(unlisted[:5])}")
    return manifest


def _listed_files(step_dir: Path) -> list[str]:
    return [p.relative_to(step_dir).as_posix() for p in step_dir.rglob("*") if p.is_file() and p.name != MANIFEST]


def read_state(step_dir: Path) -> dict[str, Any]:
    path = step_dir / "state.pt"
    try:
        state = th.load(path, weights_only=True, map_location="cpu")
    except pickle.UnpicklingError as exc:
        lines = [line.strip() for line in str(exc).splitlines() if "WeightsUnpickler error" in line]
        detail = lines[0].replace("WeightsUnpickler error: ", "").split(". Please use")[0] if lines else type(exc).__name__
        raise CheckpointError(f"{path} holds objects other than tensors and plain data; refused without running "
                              f"anything ({detail[:200]})") from None
    except Exception as exc:  # noqa: BLE001 - whatever a crafted file makes the reader raise is a refusal
        raise CheckpointError(f"{path} cannot be read: {type(exc).__name__}: {one_line(exc)}") from None
    if not isinstance(state, dict) or state.get("format") not in READABLE_FORMATS:
        raise CheckpointError(f"{path} is not a checkpoint state of format {' or '.join(map(str, READABLE_FORMATS))}")
    try:
        return decode(state)
    except CheckpointError as exc:
        raise CheckpointError(f"{path}: {exc}") from None
    except Exception as exc:  # noqa: BLE001 - an array whose dtype or shape does not fit its bytes
        raise CheckpointError(f"{path} holds an array that cannot be decoded: {type(exc).__name__}: "
                              f"{one_line(exc)}") from None


def one_line(exc: BaseException, limit: int = 200) -> str:
    return " ".join(str(exc).split())[:limit]
