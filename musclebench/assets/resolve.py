"""Resolution: which source provides an asset (override folder, Menagerie package, download
cache), its files, and parse errors that name them."""
from __future__ import annotations

import functools
import importlib.resources
import json
import os
from collections.abc import Mapping
from pathlib import Path, PurePosixPath
from typing import Any

from musclebench.assets.constants import _REQUIRED_FILES, ASSET_NAMES, ENV_ASSETS, MS_HUMAN_700
from musclebench.assets.digests import _checksums
from musclebench.assets.download import _from_download
from musclebench.assets.errors import AssetNotFoundError, AssetParseError, UnknownAssetError
from musclebench.assets.verify import _STATUS, _check_override, _verify_menagerie


def shipped_data_dir() -> Any:
    """Where the project's shipped data (``upstream.json``) is read from.

    The ``assets/`` folder of the source tree ``musclebench`` itself was imported from, when it
    is imported from a checkout; otherwise the installed package ``musclebench_assets``. An
    editable install maps ``musclebench_assets`` to the checkout it was made from, so without
    the first rule a ``git worktree`` of another commit (``python -m harness.reference.set``) would
    run its own code on that other checkout's data.
    """
    source_tree = Path(__file__).resolve().parents[2] / "assets"
    if (source_tree / "__init__.py").is_file() and (source_tree / "upstream.json").is_file():
        return source_tree
    return importlib.resources.files("musclebench_assets")


@functools.cache
def _bundled_manifest() -> dict[str, Any]:
    return json.loads((shipped_data_dir() / "upstream.json").read_text())


def load_manifest() -> dict[str, Any]:
    """The shipped manifest of pinned downloads (``musclebench_assets/upstream.json``).

    Its ``"assets"`` maps an asset name to ``repository``, ``commit``, ``strip_prefix`` and
    ``files`` (each with ``path``, ``size``, ``sha256``, ``git_blob_sha1``; ``null`` where
    unknown). A copy, so callers may edit it into a test manifest.
    """
    return json.loads(json.dumps(_bundled_manifest()))


def menagerie_pin(name: str, manifest: Mapping[str, Any] | None = None) -> dict[str, Any] | None:
    """The project's pin of a Menagerie model (``"menagerie"`` of the shipped manifest, or of
    ``manifest`` where it has that key): the files of the tree musclebench was developed on
    (path, size, SHA-256, git blob id) and the ``mujoco-menagerie`` registry facts of the package
    the pin was made with (version, tree id, archive SHA-256 and sizes). Local copies
    (``MUSCLEBENCH_ASSETS``, ``MENAGERIE_ROOT``) are compared with these files; None when nothing
    pins ``name``."""
    source = manifest if manifest is not None and "menagerie" in manifest else _bundled_manifest()
    pinned = (source.get("menagerie") or {}).get(name)
    return json.loads(json.dumps(pinned)) if pinned is not None else None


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
        _check_override(name, local, downloads.get(name) or menagerie_pin(name, manifest))
        return local
    if name == MS_HUMAN_700:
        return _from_menagerie(name, sources, menagerie_pin(name, manifest))
    return _from_download(name, downloads[name], sources)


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


def _from_menagerie(name: str, sources: list[tuple[str, str]], pinned: Mapping[str, Any] | None) -> Path:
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
        _check_override(name, folder, pinned, source=f"MENAGERIE_ROOT={cache.root}", variable="MENAGERIE_ROOT")
    return folder


def _check_required(name: str, folder: Path, source: str, sources: list[tuple[str, str]]) -> None:
    missing = [f for f in _REQUIRED_FILES.get(name, ()) if not (folder / f).is_file()]
    if missing:
        sources.append((source, f"{folder} lacks {', '.join(missing)}"))
        headline = f"Asset {name!r} at {folder} is incomplete."
        raise AssetNotFoundError(name, sources, headline=headline)
