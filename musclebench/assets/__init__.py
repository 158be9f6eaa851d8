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
    A subfolder present there is used as is: a local copy is the user's choice. Its files are
    compared with the pinned ones (the download manifest; for ``ms_human_700`` the files the
    project pins of the Menagerie's tree, :func:`menagerie_pin`, also for a ``MENAGERIE_ROOT``
    copy), and any difference is an :class:`AssetOverrideWarning` naming the files (results
    record ``verified: false``). With ``ms_human_700/`` present it also becomes
    ``MENAGERIE_ROOT`` (unless that is set already), so code that asks ``mujoco_menagerie``
    directly reads the same files.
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

Modules, one job each: ``constants`` (names, variables, limits), ``errors``, ``resolve`` (which
source provides an asset), ``download`` (the pinned download cache), ``verify`` (files against
what was pinned; :func:`verification_status`), ``digests`` (SHA-256, git blob ids, folder
digests), ``myosim`` (myo-sim's models and :func:`quiet_spec_attach`).
"""
from __future__ import annotations

from musclebench.assets.constants import (
    ASSET_NAMES,
    DEFAULT_URL,
    ENV_ASSETS,
    ENV_CACHE,
    ENV_URL,
    MS_HUMAN_700,
    MYO_SIM_HINT,
    MYO_SIM_MODELS,
    OVERRIDE_HINT,
)
from musclebench.assets.digests import asset_tree_digest, sha256_file
from musclebench.assets.download import cache_dir
from musclebench.assets.errors import (
    AssetCacheError,
    AssetChecksumError,
    AssetNotFoundError,
    AssetOverrideWarning,
    AssetParseError,
    UnknownAssetError,
)
from musclebench.assets.myosim import EMPTY_PREFIX_WARNING, load_myo_sim_spec, quiet_spec_attach
from musclebench.assets.resolve import (
    asset_checksums,
    asset_file,
    load_manifest,
    menagerie_pin,
    parse_errors_named,
    resolve,
)
from musclebench.assets.verify import verification_status

__all__ = [
    "ASSET_NAMES",
    "DEFAULT_URL",
    "EMPTY_PREFIX_WARNING",
    "ENV_ASSETS",
    "ENV_CACHE",
    "ENV_URL",
    "MS_HUMAN_700",
    "MYO_SIM_HINT",
    "MYO_SIM_MODELS",
    "OVERRIDE_HINT",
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
    "menagerie_pin",
    "parse_errors_named",
    "quiet_spec_attach",
    "resolve",
    "sha256_file",
    "verification_status",
]
