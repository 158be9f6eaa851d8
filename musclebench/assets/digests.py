"""File digests: SHA-256, git blob ids, the checksums of a folder and its one-line digest."""
from __future__ import annotations

import functools
import hashlib
from collections.abc import Mapping
from pathlib import Path, PurePosixPath
from typing import Any

from musclebench.assets.constants import _CHUNK


def sha256_file(path: Path) -> str:
    """SHA-256 hex digest of a file, read in 1 MiB chunks (assets and agent checkpoints)."""
    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        while chunk := fh.read(_CHUNK):
            digest.update(chunk)
    return digest.hexdigest()


def asset_tree_digest(checksums: Mapping[str, str]) -> str:
    """One sha256 for a whole asset folder: over the sorted ``"<path>\\t<sha256>\\n"`` lines of
    :func:`asset_checksums`, so anyone can recompute and compare it."""
    digest = hashlib.sha256()
    for name in sorted(checksums):
        digest.update(f"{name}\t{checksums[name]}\n".encode())
    return digest.hexdigest()


@functools.cache
def _checksums(root: Path) -> tuple[tuple[str, str], ...]:
    files = sorted(p for p in root.rglob("*") if p.is_file() and not p.name.startswith("."))
    return tuple((p.relative_to(root).as_posix(), sha256_file(p)) for p in files)


def _file_digests(path: Path) -> tuple[int, str, str]:
    size = path.stat().st_size
    sha256 = hashlib.sha256()
    git_blob = hashlib.sha1(b"blob %d\0" % size)
    with open(path, "rb") as fh:
        while chunk := fh.read(_CHUNK):
            sha256.update(chunk)
            git_blob.update(chunk)
    return size, sha256.hexdigest(), git_blob.hexdigest()


def _local_path(entry: Mapping[str, Any], strip_prefix: str) -> str:
    path = entry["path"]
    local = path[len(strip_prefix) :] if strip_prefix and path.startswith(strip_prefix) else path
    parts = PurePosixPath(local).parts
    if not parts or local.startswith("/") or ".." in parts:
        raise ValueError(f"manifest path {path!r} would leave the asset folder")
    return local


def _pinned_files(pinned: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    strip_prefix = pinned.get("strip_prefix") or ""
    return {_local_path(entry, strip_prefix): dict(entry) for entry in pinned["files"]}
