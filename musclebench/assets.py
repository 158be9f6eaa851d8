"""Find the third-party model files that musclebench builds on.

Every model builder asks this module for its files; nothing else knows where they come from.

=================  ==========================================================================
asset              sources, first match wins
=================  ==========================================================================
``ms_human_700``   ``$MUSCLEBENCH_ASSETS/ms_human_700/``, else the PyPI package
                   ``mujoco-menagerie`` (checksummed release archive in its own cache)
``ostrich``        ``$MUSCLEBENCH_ASSETS/ostrich/``, else the pinned raw files of
                   ``vittorione94/ostrichrl`` listed in ``musclebench_assets/upstream.json``
``motion``         ``$MUSCLEBENCH_ASSETS/motion/``, else the pinned raw file of
                   ``LNSGroup/msgym`` (``walking_gait.npz``)
``myolegs``,       the installed ``myo-sim`` package, through :func:`load_myo_sim_spec`
``myohand``
=================  ==========================================================================

Environment variables:

``MUSCLEBENCH_ASSETS``
    A folder laid out like the test mirror (``ms_human_700/``, ``ostrich/``, ``motion/``).
    A subfolder present there is used as is: a local copy is the user's choice. Where the asset
    is pinned its files are compared with the manifest, and any difference is an
    :class:`AssetOverrideWarning` naming the files (results record ``verified: false``). With ``ms_human_700/`` present it also becomes ``MENAGERIE_ROOT`` (unless that is
    set already), so code that asks ``mujoco_menagerie`` directly reads the same files.
``MUSCLEBENCH_CACHE``
    Where downloads are kept (default: ``platformdirs.user_cache_dir("musclebench")``), one
    folder ``<name>-<commit[:12]>/`` per asset, published atomically and marked ``.complete``.
    Every use checks the cached files against the pinned manifest (size, SHA-256, git blob id;
    the first use in a process reads every file, later ones only files whose size or mtime
    changed) and the Menagerie's cache against the digests recorded when its archive was
    verified; a mismatch is an :class:`AssetCacheError` naming the file, both digests and the
    folder to delete. See ``docs/trust.md``.
``MUSCLEBENCH_ASSET_URL``
    Base URL standing in for ``https://raw.githubusercontent.com`` (a mirror, or a
    ``file://`` / ``http://127.0.0.1:port`` tree laid out as ``<repository>/<commit>/<path>``).
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import importlib.resources
import json
import os
import shutil
import sys
import tempfile
import time
import urllib.error
import urllib.parse
import urllib.request
import warnings
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path, PurePosixPath
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import mujoco

__all__ = [
    "ASSET_NAMES",
    "MYO_SIM_MODELS",
    "AssetCacheError",
    "AssetChecksumError",
    "AssetNotFoundError",
    "AssetOverrideWarning",
    "AssetParseError",
    "UnknownAssetError",
    "asset_checksums",
    "asset_file",
    "asset_tree_digest",
    "cache_dir",
    "load_manifest",
    "load_myo_sim_spec",
    "parse_errors_named",
    "resolve",
    "verification_status",
]

ENV_ASSETS = "MUSCLEBENCH_ASSETS"
ENV_CACHE = "MUSCLEBENCH_CACHE"
ENV_URL = "MUSCLEBENCH_ASSET_URL"
DEFAULT_URL = "https://raw.githubusercontent.com"

MS_HUMAN_700 = "ms_human_700"
ASSET_NAMES: tuple[str, ...] = (MS_HUMAN_700, "ostrich", "motion")
MYO_SIM_MODELS: tuple[str, ...] = ("myolegs", "myohand")

OVERRIDE_HINT = (
    f"To use a local copy, set {ENV_ASSETS}=<folder laid out like the mirror: "
    "ms_human_700/, ostrich/, motion/>."
)
MYO_SIM_HINT = "Install or repair the package with: pip install 'myo-sim>=0.2.3'."

# Files whose absence means a folder is not the asset at all (a wrong override, a broken
# cache), checked so that the user gets this module's error instead of a MuJoCo parse error.
_REQUIRED_FILES: dict[str, tuple[str, ...]] = {
    MS_HUMAN_700: (
        "MS-Human-700.xml",
        "MS-Human-700-Locomotion.xml",
        "MS-Human-700-Manipulation.xml",
        "scene.xml",
    ),
    "ostrich": ("ostrich.xml",),
    "motion": ("walking_gait.npz",),
}

_COMPLETE = ".complete"
_LOCKS = ".locks"
_TIMEOUT_S = 60.0
_ATTEMPTS = 3
_LOCK_TIMEOUT_S = 1800.0  # another process may be downloading ~60 MB over a slow link
_CHUNK = 1 << 20


# --------------------------------------------------------------------------------- errors


def _restore_exception(cls: type[BaseException], args: tuple, state: dict) -> BaseException:
    exc = cls.__new__(cls)
    exc.args = args
    exc.__dict__.update(state)
    return exc


class AssetNotFoundError(RuntimeError):
    """No source could provide an asset.

    The message names the asset, every source tried with its path or URL and what happened
    there, and what the user can set to provide the files.

    Attributes:
        asset: the asset's name.
        sources: ``(source, outcome)`` pairs in the order they were tried.
        hint: what to do about it.
    """

    def __init__(
        self,
        asset: str,
        sources: Sequence[tuple[str, str]],
        *,
        headline: str | None = None,
        hint: str = OVERRIDE_HINT,
    ) -> None:
        self.asset = asset
        self.sources = tuple(sources)
        self.hint = hint
        lines = [headline or f"Asset {asset!r} was not found."]
        if self.sources:
            lines.append("Sources tried:")
            lines += [
                f"  {i}. {source}: {outcome}"
                for i, (source, outcome) in enumerate(self.sources, 1)
            ]
        lines.append(hint)
        super().__init__("\n".join(lines))

    def __reduce__(self) -> tuple[Callable[..., BaseException], tuple]:
        # The default reduce calls cls(*args) with the message alone; Ray and multiprocessing
        # pickle exceptions, so rebuild from the stored fields instead.
        return _restore_exception, (type(self), self.args, self.__dict__)


class AssetChecksumError(AssetNotFoundError):
    """A downloaded file does not match the pinned manifest; the download was discarded.

    Attributes:
        file: the file's path inside the asset folder.
        algorithm: ``"size"``, ``"sha256"`` or ``"git blob sha1"``.
        expected, actual: the pinned and the observed value.
        url: where the file came from.
    """

    def __init__(
        self,
        asset: str,
        file: str,
        *,
        algorithm: str,
        expected: str,
        actual: str,
        url: str,
        sources: Sequence[tuple[str, str]] = (),
    ) -> None:
        self.file = file
        self.algorithm = algorithm
        self.expected = expected
        self.actual = actual
        self.url = url
        headline = (
            f"Asset {asset!r}: file {file} downloaded from {url} failed verification: "
            f"{algorithm} expected {expected}, actual {actual}. Nothing was kept in the cache."
        )
        super().__init__(asset, sources, headline=headline)


class AssetCacheError(AssetNotFoundError):
    """A cached asset no longer matches what was pinned (changed, truncated, planted).

    Attributes:
        folder: the cache folder; deleting it makes the next use download the files again.
        file: the first file that does not match, inside ``folder``.
        expected, actual: what was pinned and what is there (a digest, a size, "absent").
    """

    def __init__(self, asset: str, folder: Path, file: str, *, what: str, expected: str, actual: str,
                 reference: str) -> None:
        self.folder, self.file, self.expected, self.actual = Path(folder), file, expected, actual
        headline = (
            f"Asset {asset!r}: cached file {file} in {folder} does not match {reference}: {what} expected "
            f"{expected}, found {actual}. The cache was changed after download; delete the folder "
            f"(rm -rf '{folder}') and the next use downloads and verifies it again."
        )
        super().__init__(asset, (), headline=headline, hint=f"Delete {folder} to download it again.")


class AssetParseError(ValueError):
    """A model or data file of an asset could not be parsed; names the file and its source."""

    def __init__(self, asset: str, path: Path, source: str, detail: str) -> None:
        self.asset, self.path, self.source = asset, Path(path), source
        super().__init__(
            f"Asset {asset!r}: cannot parse {path} (from {source}): {detail}. "
            + (f"Unset or fix {ENV_ASSETS}, or delete the cache folder {path.parent} to download it again."
               if source != "caller" else "Check the file.")
        )

    def __reduce__(self) -> tuple[Callable[..., BaseException], tuple]:
        return _restore_exception, (type(self), self.args, self.__dict__)


class AssetOverrideWarning(UserWarning):
    """Files of a ``MUSCLEBENCH_ASSETS`` folder differ from the pinned ones (results say so)."""


class UnknownAssetError(KeyError, ValueError):
    """An asset name this module does not know; the message lists the known ones."""

    def __init__(self, name: str, known: Sequence[str]) -> None:
        self.name = name
        self.known = tuple(known)
        super().__init__(f"Unknown asset {name!r}; known assets: {', '.join(self.known)}.")

    def __str__(self) -> str:
        # KeyError.__str__ would repr() the message, quoting it.
        return str(self.args[0])

    def __reduce__(self) -> tuple[Callable[..., BaseException], tuple]:
        return _restore_exception, (type(self), self.args, self.__dict__)


# ------------------------------------------------------------------------------ public API


@functools.cache
def _bundled_manifest() -> dict[str, Any]:
    text = (importlib.resources.files("musclebench_assets") / "upstream.json").read_text()
    return json.loads(text)


def load_manifest() -> dict[str, Any]:
    """The shipped manifest of pinned downloads (``musclebench_assets/upstream.json``).

    Its ``"assets"`` maps an asset name to ``repository``, ``commit``, ``strip_prefix`` and
    ``files`` (each with ``path``, ``size``, ``sha256``, ``git_blob_sha1``; ``null`` where
    unknown). A copy, so callers may edit it into a test manifest.
    """
    return json.loads(json.dumps(_bundled_manifest()))


def cache_dir() -> Path:
    """The per-user download cache: ``$MUSCLEBENCH_CACHE`` or the platform's cache folder."""
    configured = os.environ.get(ENV_CACHE)
    if configured:
        return Path(configured).expanduser().absolute()
    import platformdirs

    return Path(platformdirs.user_cache_dir("musclebench")).absolute()


def resolve(name: str, *, manifest: Mapping[str, Any] | None = None) -> Path:
    """The local folder of an asset, downloading and verifying it first if needed.

    Args:
        name: ``"ms_human_700"``, ``"ostrich"``, ``"motion"``, or any asset of ``manifest``.
        manifest: replaces the shipped manifest of pinned downloads (tests, mirrors); same
            layout as :func:`load_manifest`.

    Returns:
        An absolute path (MuJoCo 4 resolves mesh files of a relative model path wrongly).

    Raises:
        UnknownAssetError: ``name`` is not a known asset.
        AssetChecksumError: a downloaded file does not match the manifest.
        AssetNotFoundError: no source could provide the asset.
    """
    downloads: Mapping[str, Any] = (manifest if manifest is not None else _bundled_manifest())[
        "assets"
    ]
    if name != MS_HUMAN_700 and name not in downloads:
        raise UnknownAssetError(name, sorted({*ASSET_NAMES, *downloads}))
    sources: list[tuple[str, str]] = []
    local = _from_override(name, sources)
    if local is not None:
        _check_override(name, local, downloads.get(name))
        return local
    if name == MS_HUMAN_700:
        return _from_menagerie(name, sources)
    return _from_download(name, downloads[name], sources)


def verification_status() -> dict[str, dict[str, Any]]:
    """How each asset resolved in this process was checked, for a result's provenance.

    ``{name: {"source", "folder", "verified", "differences"}}``: ``verified`` is True when every
    file matched what was pinned (the download manifest, or the digests the Menagerie package
    recorded after checking its archive), False for an override folder that differs from the
    pinned files or that nothing pins; ``differences`` names the files that differ.
    """
    return json.loads(json.dumps(_STATUS))


def parse_errors_named(name: str, path: str | os.PathLike[str]):
    """A context manager turning a parser's error on ``path`` into :class:`AssetParseError`,
    naming the file and where the asset came from (override, cache, Menagerie)."""
    return _ParseContext(name, Path(path))


class _ParseContext:
    def __init__(self, name: str, path: Path) -> None:
        self.name, self.path = name, path

    def __enter__(self) -> None:
        return None

    def __exit__(self, kind: Any, exc: BaseException | None, tb: Any) -> bool:
        if exc is None or isinstance(exc, (AssetNotFoundError, AssetParseError)):
            return False
        import zipfile

        if isinstance(exc, (ValueError, OSError, EOFError, zipfile.BadZipFile, KeyError)):
            status = _STATUS.get(self.name, {})
            source = status.get("source", "caller")
            detail = " ".join(f"{type(exc).__name__}: {exc}".split())[:400]
            raise AssetParseError(self.name, self.path, source, detail) from exc
        return False


def asset_file(name: str, relative_path: str | os.PathLike[str]) -> Path:
    """One file of an asset, e.g. ``asset_file("ostrich", "ostrich.xml")``.

    Raises:
        AssetNotFoundError: the asset has no such file.
    """
    root = resolve(name)
    path = root / relative_path
    if not path.is_file():
        raise AssetNotFoundError(
            name,
            [(f"asset folder {root}", f"has no file {PurePosixPath(relative_path)}")],
            headline=f"Asset {name!r} has no file {relative_path!s}.",
        )
    return path


def asset_checksums(name: str) -> dict[str, str]:
    """``{relative path: sha256}`` of every file of the resolved asset, for result provenance.

    Computed once per process and folder (about 60 MB for the ostrich).
    """
    root = resolve(name)
    return dict(_checksums(root))


def load_myo_sim_spec(name: str) -> mujoco.MjSpec:
    """The uncompiled ``MjSpec`` of a myo-sim model (``"myolegs"`` or ``"myohand"``).

    Raises:
        UnknownAssetError: ``name`` is not one of :data:`MYO_SIM_MODELS`.
        AssetNotFoundError: ``myo-sim`` is missing or cannot build the model.
    """
    if name not in MYO_SIM_MODELS:
        raise UnknownAssetError(name, MYO_SIM_MODELS)
    source = "myo-sim package (myo_sim.load_spec)"
    try:
        import myo_sim
    except ImportError as exc:
        raise AssetNotFoundError(
            name, [(source, f"not importable: {exc}")], hint=MYO_SIM_HINT
        ) from exc
    source = f"myo-sim {getattr(myo_sim, '__version__', '?')} (myo_sim.load_spec({name!r}))"
    try:
        with _quiet_empty_prefix_warning():
            return myo_sim.load_spec(name)
    # myo-sim reports missing files, unknown names and MuJoCo parse errors with these.
    except (ImportError, OSError, ValueError, KeyError, RuntimeError) as exc:
        raise AssetNotFoundError(
            name, [(source, f"{type(exc).__name__}: {exc}")], hint=MYO_SIM_HINT
        ) from exc


# ------------------------------------------------------------------------------- sources


def _from_override(name: str, sources: list[tuple[str, str]]) -> Path | None:
    configured = os.environ.get(ENV_ASSETS)
    if not configured:
        sources.append((ENV_ASSETS, "not set"))
        return None
    root = Path(configured).expanduser().resolve()
    if not root.is_dir():
        # A typo here would otherwise silently turn into a download.
        sources.append((f"{ENV_ASSETS}={configured}", f"{root} is not a directory"))
        raise AssetNotFoundError(name, sources)
    folder = root / name
    if not folder.is_dir():
        sources.append((f"{ENV_ASSETS}={configured}", f"no folder {folder}"))
        return None
    if name == MS_HUMAN_700:
        os.environ.setdefault("MENAGERIE_ROOT", str(root))
    _check_required(name, folder, f"{ENV_ASSETS}={configured}", sources)
    return folder


def _from_menagerie(name: str, sources: list[tuple[str, str]]) -> Path:
    try:
        import mujoco_menagerie
    except ImportError as exc:
        sources.append(("mujoco-menagerie package", f"not importable: {exc}"))
        raise AssetNotFoundError(name, sources) from exc
    try:
        cache = mujoco_menagerie.Cache()
        robot = mujoco_menagerie.get(name)
        if cache.root is not None:
            source = f"mujoco-menagerie (MENAGERIE_ROOT={cache.root})"
        else:
            source = (
                f"mujoco-menagerie {mujoco_menagerie.__version__} "
                f"({cache.base_url}/{robot.asset}, cache {cache.model_path(robot)})"
            )
    except mujoco_menagerie.MenagerieError as exc:
        sources.append(("mujoco-menagerie package", f"{type(exc).__name__}: {exc}"))
        raise AssetNotFoundError(name, sources) from exc
    try:
        folder = robot.path(cache)  # downloads and checksums the archive on first use
    except (mujoco_menagerie.MenagerieError, OSError) as exc:
        sources.append((source, f"{type(exc).__name__}: {exc}"))
        raise AssetNotFoundError(name, sources) from exc
    folder = Path(folder).resolve()
    _check_required(name, folder, source, sources)
    if cache.root is None:
        _verify_menagerie(name, folder, robot.oid)
    else:
        _STATUS[name] = {"source": f"MENAGERIE_ROOT={cache.root}", "folder": str(folder), "verified": False,
                         "differences": ["(not pinned: a local copy)"]}
    return folder


def _from_download(name: str, pinned: Mapping[str, Any], sources: list[tuple[str, str]]) -> Path:
    cache = cache_dir()
    target = cache / f"{name}-{pinned['commit'][:12]}"
    if (target / _COMPLETE).is_file():
        _verify_cached(name, target, _pinned_files(pinned), "the pinned manifest", f"download cache {target}")
        return target
    sources.append((f"cache {target}", "not downloaded yet"))
    base_url = (os.environ.get(ENV_URL) or DEFAULT_URL).rstrip("/")
    import filelock

    lock_path = cache / _LOCKS / f"{target.name}.lock"
    try:
        lock_path.parent.mkdir(parents=True, exist_ok=True)
        with filelock.FileLock(str(lock_path), timeout=_LOCK_TIMEOUT_S):
            if not (target / _COMPLETE).is_file():  # another process may have finished it
                _download_asset(name, pinned, base_url, target, sources)
        _verify_cached(name, target, _pinned_files(pinned), "the pinned manifest", f"download cache {target}")
    except filelock.Timeout as exc:
        sources.append((f"cache {target}", f"still locked by another process ({lock_path})"))
        raise AssetNotFoundError(name, sources) from exc
    except OSError as exc:
        outcome = f"cannot write: {exc}; set {ENV_CACHE} to a writable folder"
        sources.append((f"cache {cache}", outcome))
        raise AssetNotFoundError(name, sources) from exc
    return target


# ------------------------------------------------------------------------------ download


def _local_path(entry: Mapping[str, Any], strip_prefix: str) -> str:
    path = entry["path"]
    local = path[len(strip_prefix) :] if strip_prefix and path.startswith(strip_prefix) else path
    parts = PurePosixPath(local).parts
    if not parts or local.startswith("/") or ".." in parts:
        raise ValueError(f"manifest path {path!r} would leave the asset folder")
    return local


def _download_asset(
    name: str,
    pinned: Mapping[str, Any],
    base_url: str,
    target: Path,
    sources: list[tuple[str, str]],
) -> None:
    """Downloads every file into a sibling staging folder, verifies it, then publishes it.

    Publishing is one rename on the same filesystem, so the target is either absent or
    complete; any failure removes the staging folder.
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
        (staging / _COMPLETE).write_text(json.dumps(manifest, indent=1))
        if target.exists():  # a folder without .complete: left by hand or by an old version
            shutil.rmtree(target)
        os.replace(staging, target)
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


# --------------------------------------------------------------------------------- helpers


def _check_required(name: str, folder: Path, source: str, sources: list[tuple[str, str]]) -> None:
    missing = [f for f in _REQUIRED_FILES.get(name, ()) if not (folder / f).is_file()]
    if missing:
        sources.append((source, f"{folder} lacks {', '.join(missing)}"))
        headline = f"Asset {name!r} at {folder} is incomplete."
        raise AssetNotFoundError(name, sources, headline=headline)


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


# ------------------------------------------------------------------------- verification

# What this process found for each resolved asset (see verification_status).
_STATUS: dict[str, dict[str, Any]] = {}
# (folder, file) -> (size, mtime_ns) of a file that matched: later uses re-hash only what changed.
_VERIFIED: dict[tuple[str, str], tuple[int, int]] = {}
_WARNED: set[tuple[str, tuple[str, ...]]] = set()


def _pinned_files(pinned: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    strip_prefix = pinned.get("strip_prefix") or ""
    return {_local_path(entry, strip_prefix): dict(entry) for entry in pinned["files"]}


def _file_digests(path: Path) -> tuple[int, str, str]:
    size = path.stat().st_size
    sha256 = hashlib.sha256()
    git_blob = hashlib.sha1(b"blob %d\0" % size)
    with open(path, "rb") as fh:
        while chunk := fh.read(_CHUNK):
            sha256.update(chunk)
            git_blob.update(chunk)
    return size, sha256.hexdigest(), git_blob.hexdigest()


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


def _check_override(name: str, folder: Path, pinned: Mapping[str, Any] | None) -> None:
    source = f"{ENV_ASSETS} folder {folder}"
    if pinned is None:  # ms_human_700: the Menagerie pins an archive, not files
        _STATUS[name] = {"source": source, "folder": str(folder), "verified": False,
                         "differences": ["(not pinned: a local copy)"]}
        return
    differing = [p[0] for p in _differences(folder, _pinned_files(pinned))]
    _STATUS[name] = {"source": source, "folder": str(folder), "verified": not differing, "differences": differing}
    if differing and (str(folder), tuple(differing)) not in _WARNED:
        _WARNED.add((str(folder), tuple(differing)))
        shown = ", ".join(differing[:8]) + (f" and {len(differing) - 8} more" if len(differing) > 8 else "")
        warnings.warn(
            f"Asset {name!r} from {ENV_ASSETS}={folder}: {len(differing)} file(s) differ from the pinned "
            f"{pinned.get('repository')}@{str(pinned.get('commit'))[:12]}: {shown}. Results record "
            f"assets.{name}.verified: false; unset {ENV_ASSETS} to use the pinned files.",
            AssetOverrideWarning, stacklevel=3)


_EMPTY_PREFIX_WARNING = "Attaching a spec with an empty prefix"

# myo-sim composes its models from specs attached without a prefix; MuJoCo repeats the
# warning as a UserWarning on every compile of such a spec, and the compile happens in the
# caller, outside load_myo_sim_spec. The filter matches only that message.
warnings.filterwarnings("ignore", message=_EMPTY_PREFIX_WARNING, category=UserWarning)


@contextlib.contextmanager
def _quiet_empty_prefix_warning() -> Iterator[None]:
    """Drops MuJoCo's harmless empty-prefix warning while myo-sim composes a model.

    At attach time MuJoCo prints it to stderr through its warning hook (the later compile
    raises it as a UserWarning, which the module-level filter drops); other warnings still
    reach the user.
    """
    import mujoco

    previous = mujoco.get_mju_user_warning()

    def handler(message: str) -> None:
        if not message.startswith(_EMPTY_PREFIX_WARNING):
            warnings.warn(message, UserWarning, stacklevel=2)

    mujoco.set_mju_user_warning(handler)
    try:
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message=_EMPTY_PREFIX_WARNING, category=UserWarning)
            yield
    finally:
        mujoco.set_mju_user_warning(previous)
