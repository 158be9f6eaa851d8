"""Tests for musclebench.assets: the local override, pinned downloads, myo-sim specs."""

from __future__ import annotations

import functools
import hashlib
import http.server
import os
import pickle
import socket
import threading
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import pytest

from musclebench import assets, registry
from musclebench.assets import AssetChecksumError, AssetNotFoundError

# The third-party mirror sits beside the repository root (in CI's clone too); a
# MUSCLEBENCH_ASSETS already set by the caller wins.
MIRROR = Path(
    os.environ.get("MUSCLEBENCH_ASSETS")
    or Path(__file__).resolve().parents[3] / "shared" / "assets"
)
needs_mirror = pytest.mark.skipif(not MIRROR.is_dir(), reason=f"no asset mirror at {MIRROR}")

COMMIT = "0123456789abcdef0123456789abcdef01234567"
REPOSITORY = "someone/toy-models"


@pytest.fixture(autouse=True)
def _isolated(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setenv("MUSCLEBENCH_CACHE", str(tmp_path / "cache"))
    monkeypatch.delenv("MUSCLEBENCH_ASSET_URL", raising=False)


@pytest.fixture
def mirror(monkeypatch: pytest.MonkeyPatch) -> Path:
    if not MIRROR.is_dir():
        pytest.skip(f"no asset mirror at {MIRROR}")
    monkeypatch.setenv("MUSCLEBENCH_ASSETS", str(MIRROR))
    monkeypatch.delenv("MENAGERIE_ROOT", raising=False)  # restored after the test
    return MIRROR.resolve()


@pytest.fixture
def no_override(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("MUSCLEBENCH_ASSETS", raising=False)


# ------------------------------------------------------------------------- fake upstream


def _blob_sha1(data: bytes) -> str:
    return hashlib.sha1(b"blob %d\0" % len(data) + data).hexdigest()


TOY_FILES: dict[str, bytes] = {
    "models/toy/toy.xml": b'<mujoco><worldbody><geom size="0.1"/></worldbody></mujoco>\n',
    "models/toy/meshes/big.bin": bytes(range(256)) * 40,  # pinned by git blob id only
    "LICENSE": b"MIT, for the test\n",
}


def _toy_manifest() -> dict[str, Any]:
    files = []
    for path, data in TOY_FILES.items():
        blob_only = path.endswith("big.bin")
        files.append(
            {
                "path": path,
                "size": None if blob_only else len(data),
                "sha256": None if blob_only else hashlib.sha256(data).hexdigest(),
                "git_blob_sha1": _blob_sha1(data),
            }
        )
    pinned = {
        "repository": REPOSITORY,
        "commit": COMMIT,
        "strip_prefix": "models/toy/",
        "files": files,
    }
    return {"assets": {"toy": pinned}}


def _write_fake_repo(root: Path, files: dict[str, bytes]) -> None:
    """Lays files out like raw.githubusercontent.com: <repository>/<commit>/<path>."""
    for path, data in files.items():
        dest = root / REPOSITORY / COMMIT / path
        dest.parent.mkdir(parents=True, exist_ok=True)
        dest.write_bytes(data)


class _Server:
    def __init__(self, root: Path) -> None:
        self.root = root
        self.requests: list[str] = []
        requests = self.requests

        class Handler(http.server.SimpleHTTPRequestHandler):
            def do_GET(self) -> None:  # noqa: N802 (http.server's naming)
                requests.append(self.path)
                super().do_GET()

            def log_message(self, *args: Any) -> None:
                pass

        self.httpd = http.server.ThreadingHTTPServer(
            ("127.0.0.1", 0), functools.partial(Handler, directory=str(root))
        )
        self.url = f"http://127.0.0.1:{self.httpd.server_address[1]}"
        self.thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)
        self.thread.start()

    def stop(self) -> None:
        self.httpd.shutdown()
        self.httpd.server_close()
        self.thread.join()


@pytest.fixture
def server(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, no_override: None) -> Iterator[_Server]:
    root = tmp_path / "upstream"
    root.mkdir()
    srv = _Server(root)
    monkeypatch.setenv("MUSCLEBENCH_ASSET_URL", srv.url)
    yield srv
    if srv.thread.is_alive():
        srv.stop()


def _cache_leftovers(tmp_path: Path) -> list[str]:
    cache = tmp_path / "cache"
    return sorted(p.name for p in cache.iterdir() if p.name != ".locks") if cache.exists() else []


# ------------------------------------------------------------------------------ override


@needs_mirror
def test_override_ostrich_loads(mirror: Path) -> None:
    folder = assets.resolve("ostrich")
    assert folder == mirror / "ostrich"
    model = mujoco.MjModel.from_xml_path(str(assets.asset_file("ostrich", "ostrich.xml")))
    assert model.nu == 120


@needs_mirror
def test_override_ms_human_700_loads_and_sets_menagerie_root(mirror: Path) -> None:
    folder = assets.resolve("ms_human_700")
    assert folder == mirror / "ms_human_700"
    for xml in ("MS-Human-700.xml", "MS-Human-700-Manipulation.xml", "scene.xml"):
        assert (folder / xml).is_file()
    assert os.environ["MENAGERIE_ROOT"] == str(mirror)
    import mujoco_menagerie

    assert Path(mujoco_menagerie.get("ms_human_700").path()).resolve() == folder
    model = mujoco.MjModel.from_xml_path(str(folder / "MS-Human-700-Locomotion.xml"))
    assert model.nu == 100


@needs_mirror
def test_override_keeps_an_existing_menagerie_root(
    mirror: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("MENAGERIE_ROOT", "/somewhere/else")
    assert assets.resolve("ms_human_700") == mirror / "ms_human_700"
    assert os.environ["MENAGERIE_ROOT"] == "/somewhere/else"


@needs_mirror
def test_override_motion_loads(mirror: Path) -> None:
    path = assets.asset_file("motion", "walking_gait.npz")
    assert path == mirror / "motion" / "walking_gait.npz"
    with np.load(path, allow_pickle=False) as gait:
        assert gait["qpos_traj"].shape == (117, 85)
        assert gait["xpos_traj"].shape == (117, 81, 3)


@needs_mirror
def test_asset_checksums_of_override(mirror: Path) -> None:
    sums = assets.asset_checksums("ostrich")
    pinned = {f["path"]: f["sha256"] for f in assets.load_manifest()["assets"]["ostrich"]["files"]}
    assert sums["ostrich.xml"] == pinned["ostrichrl/assets/models/ostrich/ostrich.xml"]
    assert len(sums) == len(pinned)
    assert assets.asset_checksums("ostrich") == sums
    human = assets.asset_checksums("ms_human_700")
    robots = {"MS-Human-700.xml", "MS-Human-700-Locomotion.xml", "MS-Human-700-Manipulation.xml"}
    assert robots <= set(human)


def test_override_folder_that_does_not_exist(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setenv("MUSCLEBENCH_ASSETS", str(tmp_path / "typo"))
    with pytest.raises(AssetNotFoundError, match="not a directory") as info:
        assets.resolve("ostrich")
    assert "typo" in str(info.value)


def test_override_folder_without_the_model_file(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    (tmp_path / "local" / "ostrich").mkdir(parents=True)
    monkeypatch.setenv("MUSCLEBENCH_ASSETS", str(tmp_path / "local"))
    with pytest.raises(AssetNotFoundError, match="ostrich.xml"):
        assets.resolve("ostrich")


def test_menagerie_failure_is_wrapped(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, no_override: None
) -> None:
    monkeypatch.setenv("MENAGERIE_ROOT", str(tmp_path / "empty"))
    with pytest.raises(AssetNotFoundError) as info:
        assets.resolve("ms_human_700")
    message = str(info.value)
    assert "'ms_human_700'" in message and "mujoco-menagerie" in message
    assert str(tmp_path / "empty") in message and "MUSCLEBENCH_ASSETS=" in message


# ------------------------------------------------------------------------------ download


def test_download_then_reuse_without_network(server: _Server, tmp_path: Path) -> None:
    _write_fake_repo(server.root, TOY_FILES)
    manifest = _toy_manifest()
    folder = assets.resolve("toy", manifest=manifest)
    assert folder == tmp_path / "cache" / f"toy-{COMMIT[:12]}"
    assert (folder / "toy.xml").read_bytes() == TOY_FILES["models/toy/toy.xml"]
    assert (folder / "meshes" / "big.bin").read_bytes() == TOY_FILES["models/toy/meshes/big.bin"]
    assert (folder / "LICENSE").is_file()
    assert (folder / ".complete").is_file()
    assert len(server.requests) == len(TOY_FILES)
    assert _cache_leftovers(tmp_path) == [folder.name]

    server.stop()
    assert assets.resolve("toy", manifest=manifest) == folder
    assert len(server.requests) == len(TOY_FILES)


def test_download_from_file_url(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, no_override: None
) -> None:
    _write_fake_repo(tmp_path / "upstream", TOY_FILES)
    monkeypatch.setenv("MUSCLEBENCH_ASSET_URL", (tmp_path / "upstream").as_uri())
    folder = assets.resolve("toy", manifest=_toy_manifest())
    assert (folder / "toy.xml").is_file()


@pytest.mark.parametrize(
    ("corrupted", "local", "algorithm"),
    [
        ("models/toy/toy.xml", "toy.xml", "size"),
        ("models/toy/meshes/big.bin", "meshes/big.bin", "git blob sha1"),
    ],
)
def test_corrupt_download_is_rejected_and_leaves_nothing(
    server: _Server, tmp_path: Path, corrupted: str, local: str, algorithm: str
) -> None:
    _write_fake_repo(server.root, {**TOY_FILES, corrupted: TOY_FILES[corrupted] + b"tampered"})
    with pytest.raises(AssetChecksumError) as info:
        assets.resolve("toy", manifest=_toy_manifest())
    err = info.value
    assert err.file == local and err.algorithm == algorithm
    assert local in str(err) and err.expected in str(err) and err.actual in str(err)
    assert isinstance(err, AssetNotFoundError)
    assert _cache_leftovers(tmp_path) == []


def test_same_size_corruption_is_caught_by_sha256(server: _Server, tmp_path: Path) -> None:
    data = TOY_FILES["LICENSE"]
    _write_fake_repo(server.root, {**TOY_FILES, "LICENSE": data.upper()})
    with pytest.raises(AssetChecksumError, match="sha256") as info:
        assets.resolve("toy", manifest=_toy_manifest())
    assert info.value.expected == hashlib.sha256(data).hexdigest()
    assert _cache_leftovers(tmp_path) == []


def test_missing_file_names_asset_url_and_variable(server: _Server, tmp_path: Path) -> None:
    _write_fake_repo(server.root, {k: v for k, v in TOY_FILES.items() if k != "LICENSE"})
    with pytest.raises(AssetNotFoundError) as info:
        assets.resolve("toy", manifest=_toy_manifest())
    message = str(info.value)
    assert "'toy'" in message
    assert f"{server.url}/{REPOSITORY}/{COMMIT}/LICENSE" in message
    assert "404" in message
    assert "MUSCLEBENCH_ASSETS" in message
    assert not isinstance(info.value, AssetChecksumError)
    assert _cache_leftovers(tmp_path) == []


def test_no_network_names_asset_url_and_variable(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, no_override: None
) -> None:
    with socket.socket() as sock:  # a port nobody listens on
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    monkeypatch.setenv("MUSCLEBENCH_ASSET_URL", f"http://127.0.0.1:{port}")
    with pytest.raises(AssetNotFoundError) as info:
        assets.resolve("motion")
    message = str(info.value)
    pinned = assets.load_manifest()["assets"]["motion"]
    assert "'motion'" in message
    path = "msgym/motion_data/walking_gait.npz"
    url = f"http://127.0.0.1:{port}/LNSGroup/msgym/{pinned['commit']}/{path}"
    assert url in message
    assert "MUSCLEBENCH_ASSETS=" in message and "MUSCLEBENCH_ASSETS: not set" in message
    assert _cache_leftovers(tmp_path) == []


def test_stale_unmarked_cache_folder_is_replaced(server: _Server, tmp_path: Path) -> None:
    _write_fake_repo(server.root, TOY_FILES)
    stale = tmp_path / "cache" / f"toy-{COMMIT[:12]}"
    stale.mkdir(parents=True)
    (stale / "half-written").write_text("")
    folder = assets.resolve("toy", manifest=_toy_manifest())
    assert folder == stale and not (folder / "half-written").exists()
    assert (folder / ".complete").is_file()


@needs_mirror
def test_shipped_manifest_matches_the_mirror(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, no_override: None
) -> None:
    """Serves the mirror as the pinned commits; only the ostrich head stand-in differs."""
    manifest = assets.load_manifest()
    for name, pinned in manifest["assets"].items():
        prefix = pinned["strip_prefix"]
        for entry in pinned["files"]:
            local = entry["path"].removeprefix(prefix)
            link = tmp_path / "upstream" / pinned["repository"] / pinned["commit"] / entry["path"]
            link.parent.mkdir(parents=True, exist_ok=True)
            link.symlink_to(MIRROR / name / local)
    monkeypatch.setenv("MUSCLEBENCH_ASSET_URL", (tmp_path / "upstream").as_uri())

    motion = assets.resolve("motion")
    gait = (MIRROR / "motion" / "walking_gait.npz").read_bytes()
    assert (motion / "walking_gait.npz").read_bytes() == gait
    with pytest.raises(AssetChecksumError) as info:
        assets.resolve("ostrich")
    assert info.value.file == "meshes/head.stl"
    assert info.value.algorithm == "git blob sha1"
    assert _cache_leftovers(tmp_path) == [motion.name]


# ---------------------------------------------------------------------- myo-sim and names


@pytest.mark.parametrize(("name", "nu"), [("myolegs", 80), ("myohand", 39)])
def test_myo_sim_specs(name: str, nu: int, capfd: pytest.CaptureFixture[str]) -> None:
    spec = assets.load_myo_sim_spec(name)
    assert isinstance(spec, mujoco.MjSpec)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the empty-prefix warning would fail the compile here
        with assets.quiet_spec_attach():
            assert spec.compile().nu == nu
    assert "empty prefix" not in capfd.readouterr().err


def test_the_empty_prefix_warning_is_silenced_only_inside_the_block() -> None:
    import subprocess
    import sys

    code = ("import warnings, musclebench, musclebench.assets, musclebench.models.myolegs\n"
            "print(sum('empty prefix' in str(f[1]) for f in warnings.filters))")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert run.stdout.strip() == "0", run.stderr  # no process-wide filter at import
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with assets.quiet_spec_attach():
            warnings.warn(assets.EMPTY_PREFIX_WARNING + " may prevent the model from being saved", UserWarning)
            warnings.warn("another warning", UserWarning)
        warnings.warn(assets.EMPTY_PREFIX_WARNING + " outside", UserWarning)
    assert [str(w.message) for w in caught] == ["another warning", assets.EMPTY_PREFIX_WARNING + " outside"]


def test_unknown_names_list_the_known_ones() -> None:
    with pytest.raises(KeyError, match="ms_human_700.*ostrich|ostrich.*ms_human_700"):
        assets.resolve("ostrichh")
    with pytest.raises(ValueError, match="myolegs"):
        assets.load_myo_sim_spec("myolegz")


def test_errors_survive_pickling() -> None:
    err = AssetChecksumError("toy", "a.xml", algorithm="sha256", expected="e", actual="a", url="u")
    again = pickle.loads(pickle.dumps(err))
    assert str(again) == str(err) and again.file == "a.xml"
    unknown = pickle.loads(pickle.dumps(assets.UnknownAssetError("x", ["y"])))
    assert str(unknown) == "Unknown asset 'x'; known assets: y."


def test_every_registry_model_declares_what_it_is_built_from():
    from musclebench.models.provenance import MODEL_ASSETS

    for entry in registry.entries():
        assert entry.model in MODEL_ASSETS, f"{entry.model} of {entry.id} declares no asset folders"
        assert all(name in assets.ASSET_NAMES for name in MODEL_ASSETS[entry.model])



def test_a_walk_that_starts_from_the_gait_cycle_records_the_motion_folder(shared_assets, monkeypatch):
    """Legs-Walk's stride start reads the gait cycle: a changed cycle must leave a trace in the entry."""
    import gymnasium

    from musclebench.envs import gait
    from musclebench.models.provenance import MODEL_ASSETS

    opened = []
    read = gait.GaitReference.from_file.__func__
    monkeypatch.setattr(gait.GaitReference, "from_file",
                        classmethod(lambda cls, *a, **k: opened.append(cls) or read(cls, *a, **k)))
    legs = [entry for entry in registry.entries() if entry.model == "legs"]
    assert legs
    for entry in legs:
        opened.clear()
        gymnasium.make(entry.id).close()
        assert opened, f"{entry.id} no longer reads the gait cycle: drop motion from the legs model's folders"
        assert "motion" in MODEL_ASSETS[entry.model], f"{entry.id} reads the gait cycle but does not record it"
