"""The download cache: pinned raw files fetched, checked against the manifest and published
as one folder per asset and commit, under one lock per folder."""
from __future__ import annotations

import contextlib
import os
import shutil
import sys
import tempfile
import time
import urllib.error
import urllib.parse
import urllib.request
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Any

from musclebench.assets.constants import (
    _ATTEMPTS, _CHUNK, _COMPLETE, _LOCK_TIMEOUT_S, _LOCKS, _TIMEOUT_S, DEFAULT_URL, ENV_CACHE, ENV_URL,
)
from musclebench.assets.digests import _file_digests, _local_path, _pinned_files, sha256_file
from musclebench.assets.errors import AssetChecksumError, AssetNotFoundError
from musclebench.assets.verify import _verify_cached
from musclebench.fileio import LockBusy, LockRefused, exclusive_lock, replace_dir_atomic, write_json_atomic


def cache_dir() -> Path:
    """The per-user download cache: ``$MUSCLEBENCH_CACHE`` or the platform's cache folder."""
    configured = os.environ.get(ENV_CACHE)
    if configured:
        return Path(configured).expanduser().absolute()
    import platformdirs

    return Path(platformdirs.user_cache_dir("musclebench")).absolute()


def _from_download(name: str, pinned: Mapping[str, Any], sources: list[tuple[str, str]]) -> Path:
    cache = cache_dir()
    target = cache / f"{name}-{pinned['commit'][:12]}"
    if (target / _COMPLETE).is_file():
        _verify_cached(name, target, _pinned_files(pinned), "the pinned manifest", f"download cache {target}")
        return target
    sources.append((f"cache {target}", "not downloaded yet"))
    base_url = (os.environ.get(ENV_URL) or DEFAULT_URL).rstrip("/")
    lock_path = cache / _LOCKS / f"{target.name}.lock"
    try:
        with exclusive_lock(lock_path, timeout=_LOCK_TIMEOUT_S):
            if not (target / _COMPLETE).is_file():  # another process may have finished it
                _download_asset(name, pinned, base_url, target, sources)
        _verify_cached(name, target, _pinned_files(pinned), "the pinned manifest", f"download cache {target}")
    except LockBusy as exc:
        sources.append((f"cache {target}", f"still locked by another process ({lock_path})"))
        raise AssetNotFoundError(name, sources) from exc
    except LockRefused as exc:  # a planted link at the lock path: refused, its target untouched
        sources.append((f"cache {target}", f"not used: {exc}"))
        raise AssetNotFoundError(name, sources) from None
    except OSError as exc:
        outcome = f"cannot write: {exc}; set {ENV_CACHE} to a writable folder"
        sources.append((f"cache {cache}", outcome))
        raise AssetNotFoundError(name, sources) from exc
    return target


def _download_asset(
    name: str,
    pinned: Mapping[str, Any],
    base_url: str,
    target: Path,
    sources: list[tuple[str, str]],
) -> None:
    """Downloads every file into a sibling staging folder, verifies it, then publishes it.

    Publishing is a rename on the same filesystem (:func:`musclebench.fileio.replace_dir_atomic`),
    so the target is either absent or complete; any failure removes the staging folder.
    """
    repo_url = f"{base_url}/{pinned['repository']}/{pinned['commit']}"
    strip_prefix = pinned.get("strip_prefix") or ""
    files = [(entry, _local_path(entry, strip_prefix)) for entry in pinned["files"]]
    sizes = [entry.get("size") for entry, _ in files]
    total = sum(sizes) if all(size is not None for size in sizes) else None

    staging = Path(
        tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".partial", dir=target.parent)
    )
    try:
        with _progress_bar(name, total) as advance:
            for entry, local in files:
                url = f"{repo_url}/{urllib.parse.quote(entry['path'])}"
                dest = staging / local
                dest.parent.mkdir(parents=True, exist_ok=True)
                try:
                    _fetch(url, dest, advance)
                except (urllib.error.URLError, OSError) as exc:
                    sources.append((f"download {url}", _describe(exc)))
                    raise AssetNotFoundError(name, sources) from exc
                _verify(name, entry, local, dest, url, sources)
        manifest = {
            "repository": pinned["repository"],
            "commit": pinned["commit"],
            "files": {local: sha256_file(staging / local) for _, local in files},
        }
        write_json_atomic(staging / _COMPLETE, manifest, indent=1)
        # a folder without .complete (left by hand or by an old version) is replaced
        replace_dir_atomic(staging, target)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def _fetch(url: str, dest: Path, advance: Callable[[int], None]) -> None:
    request = urllib.request.Request(url, headers={"User-Agent": "musclebench"})
    for attempt in range(_ATTEMPTS):
        try:
            with (
                urllib.request.urlopen(request, timeout=_TIMEOUT_S) as response,
                open(dest, "wb") as out,
            ):
                while chunk := response.read(_CHUNK):
                    out.write(chunk)
                    advance(len(chunk))
            return
        except (urllib.error.URLError, OSError) as exc:
            if attempt + 1 == _ATTEMPTS or not _is_transient(exc):
                raise
            time.sleep(2**attempt)


def _is_transient(exc: BaseException) -> bool:
    # Retrying a 404, a refused connection or an unknown host only delays the error.
    if isinstance(exc, urllib.error.HTTPError):
        return exc.code >= 500 or exc.code == 429
    reason = exc.reason if isinstance(exc, urllib.error.URLError) else exc
    return isinstance(reason, (TimeoutError, ConnectionResetError, ConnectionAbortedError))


def _describe(exc: BaseException) -> str:
    if isinstance(exc, urllib.error.HTTPError):
        return f"HTTP {exc.code} {exc.reason}"
    if isinstance(exc, urllib.error.URLError):
        return f"{exc.reason} (no network, or the URL is wrong)"
    return f"{type(exc).__name__}: {exc}"


def _verify(
    name: str,
    entry: Mapping[str, Any],
    local: str,
    path: Path,
    url: str,
    sources: list[tuple[str, str]],
) -> None:
    """Checks every digest the manifest knows; a null one (the ostrich head mesh) is skipped."""
    size, sha256, git_blob = _file_digests(path)
    checks = [
        ("size", entry.get("size"), size),
        ("sha256", entry.get("sha256"), sha256),
        # what git verifies, and the only identity known for files too large to pin otherwise
        ("git blob sha1", entry.get("git_blob_sha1"), git_blob),
    ]
    if all(expected is None for _, expected, _ in checks):
        raise ValueError(f"manifest entry {entry['path']!r} pins no digest")
    for algorithm, expected, actual in checks:
        if expected is not None and str(expected) != str(actual):
            sources.append((f"download {url}", f"{algorithm} mismatch"))
            raise AssetChecksumError(
                name,
                local,
                algorithm=algorithm,
                expected=str(expected),
                actual=str(actual),
                url=url,
                sources=sources,
            )


@contextlib.contextmanager
def _progress_bar(name: str, total: int | None) -> Iterator[Callable[[int], None]]:
    try:
        from tqdm.auto import tqdm
    except ImportError:  # progress is a nicety, never a reason to fail
        yield lambda _n: None
        return
    # disable=None: a bar on a terminal, silence in logs and CI.
    bar = tqdm(
        total=total,
        unit="B",
        unit_scale=True,
        desc=f"musclebench {name}",
        disable=None,
        file=sys.stderr,
    )
    with bar:
        yield bar.update
