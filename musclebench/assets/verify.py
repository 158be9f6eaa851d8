"""Verification of resolved asset folders against what was pinned, and what this process found
(:func:`verification_status`, recorded in every result)."""
from __future__ import annotations

import json
import warnings
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from musclebench.assets.constants import _COMPLETE, _REQUIRED_FILES, ENV_ASSETS
from musclebench.assets.digests import _file_digests, _pinned_files
from musclebench.assets.errors import AssetCacheError, AssetOverrideWarning

# What this process found for each resolved asset (see verification_status).
_STATUS: dict[str, dict[str, Any]] = {}
# (folder, file) -> (size, mtime_ns) of a file that matched: later uses re-hash only what changed.
_VERIFIED: dict[tuple[str, str], tuple[int, int]] = {}
_WARNED: set[tuple[str, tuple[str, ...]]] = set()


def verification_status() -> dict[str, dict[str, Any]]:
    """How each asset resolved in this process was checked, for a result's provenance.

    ``{name: {"source", "folder", "verified", "differences"}}``: ``verified`` is True when every
    file matched what was pinned (the download manifest, or the digests the Menagerie package
    recorded after checking its archive), False for an override folder that differs from the
    pinned files or that nothing pins; ``differences`` names the files that differ.
    """
    return json.loads(json.dumps(_STATUS))


def _differences(folder: Path, expected: Mapping[str, Mapping[str, Any]]) -> list[tuple[str, str, str, str]]:
    """(file, what, expected, found) for every file that differs from ``expected``, extra
    files included. A file unchanged (size and mtime) since it last matched is not re-read."""
    found: list[tuple[str, str, str, str]] = []
    for local, entry in sorted(expected.items()):
        path = folder / local
        key = (str(folder), local)
        try:
            stat = path.stat()
        except OSError:
            found.append((local, "file", "present", "absent"))
            continue
        if _VERIFIED.get(key) == (stat.st_size, stat.st_mtime_ns):
            continue
        size, sha256, git_blob = _file_digests(path)
        checks = [("size", entry.get("size"), size), ("sha256", entry.get("sha256"), sha256),
                  ("git blob sha1", entry.get("git_blob_sha1"), git_blob)]
        bad = next(((what, str(want), str(got)) for what, want, got in checks
                    if want is not None and str(want) != str(got)), None)
        if bad is None:
            _VERIFIED[key] = (stat.st_size, stat.st_mtime_ns)
        else:
            _VERIFIED.pop(key, None)
            found.append((local, *bad))
    listed = set(expected)
    for path in sorted(folder.rglob("*")):
        local = path.relative_to(folder).as_posix()
        if path.is_file() and not path.name.startswith(".") and local not in listed:
            found.append((local, "file", "absent (not pinned)", "present"))
    return found


def _verify_cached(name: str, folder: Path, expected: Mapping[str, Mapping[str, Any]], reference: str,
                   source: str) -> None:
    problems = _differences(folder, expected)
    if problems:
        _STATUS[name] = {"source": source, "folder": str(folder), "verified": False,
                         "differences": [p[0] for p in problems]}
        local, what, want, got = problems[0]
        raise AssetCacheError(name, folder, local, what=what, expected=want, actual=got, reference=reference)
    _STATUS[name] = {"source": source, "folder": str(folder), "verified": True, "differences": []}


def _verify_menagerie(name: str, folder: Path, oid: str) -> None:
    """The Menagerie cache against the per-file digests its package recorded in ``.complete``
    after checking the archive's SHA-256, and that record against the registry's tree id."""
    marker = folder / _COMPLETE
    source = f"mujoco-menagerie cache {folder}"
    try:
        record = json.loads(marker.read_text())
        files = record["files"]
        recorded_oid = record["oid"]
        if not isinstance(files, dict) or not all(isinstance(v, str) for v in files.values()):
            raise TypeError("files is not a mapping of digests")
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise AssetCacheError(name, folder, _COMPLETE, what="record", expected="the Menagerie's file list",
                              actual=f"unreadable ({type(exc).__name__}: {exc})",
                              reference="the mujoco-menagerie registry") from None
    if recorded_oid != oid:
        raise AssetCacheError(name, folder, _COMPLETE, what="oid", expected=oid, actual=str(recorded_oid),
                              reference="the mujoco-menagerie registry")
    expected = {local: {"sha256": digest} for local, digest in files.items()}
    missing = [f for f in _REQUIRED_FILES.get(name, ()) if f not in files]
    if missing:
        raise AssetCacheError(name, folder, missing[0], what="file", expected="listed in .complete",
                              actual="not listed", reference="the mujoco-menagerie registry")
    _verify_cached(name, folder, expected, "the digests recorded when its archive was verified", source)


def _pin_label(name: str, pinned: Mapping[str, Any]) -> str:
    """What a pin is, for a warning: ``repository@commit`` of a download, or the package and the
    Menagerie tree a ``menagerie`` pin was made against."""
    if pinned.get("repository"):
        return f"{pinned.get('repository')}@{str(pinned.get('commit'))[:12]}"
    return (f"files of {name} (pinned with {pinned.get('package')} {pinned.get('package_version')}, "
            f"Menagerie tree {str(pinned.get('oid'))[:12]})")


def _check_override(name: str, folder: Path, pinned: Mapping[str, Any] | None, *, source: str | None = None,
                    variable: str = ENV_ASSETS) -> None:
    """A local copy (``variable`` names where it was set) against the pinned files: recorded as
    verified when every file matches, else as not verified with an :class:`AssetOverrideWarning`
    naming the files; recorded as not verified when nothing pins the asset."""
    source = source or f"{variable} folder {folder}"
    if pinned is None:  # an asset of a test manifest that pins nothing
        _STATUS[name] = {"source": source, "folder": str(folder), "verified": False,
                         "differences": ["(not pinned: a local copy)"]}
        return
    differing = [p[0] for p in _differences(folder, _pinned_files(pinned))]
    _STATUS[name] = {"source": source, "folder": str(folder), "verified": not differing, "differences": differing}
    if differing and (str(folder), tuple(differing)) not in _WARNED:
        _WARNED.add((str(folder), tuple(differing)))
        shown = ", ".join(differing[:8]) + (f" and {len(differing) - 8} more" if len(differing) > 8 else "")
        warnings.warn(
            f"Asset {name!r} from {variable}={folder}: {len(differing)} file(s) differ from the pinned "
            f"{_pin_label(name, pinned)}: {shown}. Results record "
            f"assets.{name}.verified: false; unset {variable} to use the "
            + ("pinned files." if pinned.get("repository") else "Menagerie's checksummed download."),
            AssetOverrideWarning, stacklevel=3)
