"""Cached and local model files under tampering (docs/trust.md)."""
from __future__ import annotations

import hashlib
import json
import os
import shutil
import warnings
from pathlib import Path

import pytest
from test_assets import COMMIT, MIRROR, TOY_FILES, _toy_manifest, _write_fake_repo, no_override, server  # noqa: F401

from musclebench import assets, registry
from musclebench.assets import AssetCacheError, AssetOverrideWarning, AssetParseError
from musclebench.assets import verify as assets_verify


@pytest.fixture(autouse=True)
def _isolated(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setenv("MUSCLEBENCH_CACHE", str(tmp_path / "cache"))
    monkeypatch.delenv("MUSCLEBENCH_ASSET_URL", raising=False)
    assets_verify._VERIFIED.clear()  # each test starts like a fresh process
    assets_verify._STATUS.clear()


def fresh_process() -> None:
    """What a new process knows: nothing verified yet."""
    assets_verify._VERIFIED.clear()


def downloaded_toy(server) -> Path:  # noqa: F811
    _write_fake_repo(server.root, TOY_FILES)
    folder = assets.resolve("toy", manifest=_toy_manifest())
    assert assets.verification_status()["toy"]["verified"] is True
    return folder


@pytest.mark.parametrize("same_size", [False, True])
def test_an_altered_cached_file_is_refused(server, same_size):  # noqa: F811
    folder = downloaded_toy(server)
    xml = folder / "toy.xml"
    original = xml.read_bytes()
    # a muscle's force scaled, say: here the geom size
    altered = original.replace(b'0.1', b'0.9') if same_size else original.replace(b'0.1', b'0.01')
    stat = xml.stat()
    xml.write_bytes(altered)
    if same_size:  # and the modification time put back: only the content tells
        os.utime(xml, ns=(stat.st_atime_ns, stat.st_mtime_ns))
        fresh_process()
    with pytest.raises(AssetCacheError) as info:
        assets.resolve("toy", manifest=_toy_manifest())
    err = info.value
    message = str(err)
    assert err.file == "toy.xml" and err.folder == folder
    assert hashlib.sha256(original).hexdigest() in message or str(len(original)) in message
    assert err.actual in message and f"rm -rf '{folder}'" in message
    assert assets.verification_status()["toy"] == {"source": f"download cache {folder}", "folder": str(folder),
                                                   "verified": False, "differences": ["toy.xml"]}
    # the fix the message names works: the next use downloads the pinned files again
    shutil.rmtree(folder)
    assert (assets.resolve("toy", manifest=_toy_manifest()) / "toy.xml").read_bytes() == original


def test_zeroed_bytes_in_a_blob_pinned_mesh_are_refused(server):  # noqa: F811
    folder = downloaded_toy(server)
    mesh = folder / "meshes" / "big.bin"
    data = bytearray(mesh.read_bytes())
    data[100:200] = bytes(100)
    mesh.write_bytes(bytes(data))
    with pytest.raises(AssetCacheError, match="git blob sha1"):
        assets.resolve("toy", manifest=_toy_manifest())


def test_a_planted_cache_folder_with_a_bogus_complete_is_refused(server, tmp_path):  # noqa: F811
    planted = tmp_path / "cache" / f"toy-{COMMIT[:12]}"
    (planted / "meshes").mkdir(parents=True)
    (planted / "toy.xml").write_bytes(b'<mujoco><worldbody><geom size="5"/></worldbody></mujoco>\n')
    (planted / "meshes" / "big.bin").write_bytes(TOY_FILES["models/toy/meshes/big.bin"])
    (planted / "LICENSE").write_bytes(TOY_FILES["LICENSE"])
    (planted / "extra.xml").write_bytes(b"<mujoco/>")
    # the marker even lists the planted file's own digest: it is not what is trusted
    (planted / ".complete").write_text(json.dumps({"files": {"toy.xml": hashlib.sha256(
        (planted / "toy.xml").read_bytes()).hexdigest()}}))
    with pytest.raises(AssetCacheError) as info:
        assets.resolve("toy", manifest=_toy_manifest())
    assert info.value.file == "toy.xml" and "pinned manifest" in str(info.value)
    assert server.requests == []  # refused, not silently replaced
    (planted / "toy.xml").write_bytes(TOY_FILES["models/toy/toy.xml"])
    with pytest.raises(AssetCacheError, match="extra.xml"):  # an unpinned file planted beside them
        assets.resolve("toy", manifest=_toy_manifest())


def test_the_check_is_cheap_after_the_first_use_in_a_process(server, monkeypatch):  # noqa: F811
    downloaded_toy(server)
    calls = []
    original = assets.verify._file_digests
    monkeypatch.setattr(assets.verify, "_file_digests", lambda path: calls.append(path) or original(path))
    assets.resolve("toy", manifest=_toy_manifest())
    assert calls == []  # unchanged size and mtime: nothing re-read
    fresh_process()
    assets.resolve("toy", manifest=_toy_manifest())
    assert len(calls) == len(TOY_FILES)  # the first use in a process reads every file


# --------------------------------------------------------------------------- Menagerie cache


@pytest.fixture
def menagerie_cache(tmp_path, monkeypatch):
    if not (MIRROR / "ms_human_700").is_dir():
        pytest.skip(f"no asset mirror at {MIRROR}")
    import mujoco_menagerie

    robot = mujoco_menagerie.get("ms_human_700")
    cache = tmp_path / "menagerie"
    folder = cache / "models" / f"ms_human_700-{robot.oid[:16]}"
    shutil.copytree(MIRROR / "ms_human_700", folder)
    files = {p.relative_to(folder).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
             for p in sorted(folder.rglob("*")) if p.is_file()}
    (folder / ".complete").write_text(json.dumps({"oid": robot.oid, "files": files}))
    monkeypatch.delenv("MUSCLEBENCH_ASSETS", raising=False)
    monkeypatch.delenv("MENAGERIE_ROOT", raising=False)
    monkeypatch.setenv("MENAGERIE_CACHE_DIR", str(cache))
    monkeypatch.setenv("MENAGERIE_BASE_URL", "http://127.0.0.1:9")  # never downloads
    return folder, robot


def test_menagerie_cache_is_verified_against_its_recorded_digests(menagerie_cache):
    folder, _ = menagerie_cache
    assert assets.resolve("ms_human_700") == folder.resolve()
    assert assets.verification_status()["ms_human_700"]["verified"] is True
    scene = folder / "MS-Human-700-Locomotion.xml"
    scene.write_text(scene.read_text().replace('force="', 'force="0.1', 1) + " ")
    with pytest.raises(AssetCacheError) as info:
        assets.resolve("ms_human_700")
    assert info.value.file == "MS-Human-700-Locomotion.xml" and "rm -rf" in str(info.value)


@pytest.mark.parametrize("record", ["{}", "not json", "wrong oid"])
def test_menagerie_cache_with_a_bogus_complete_is_refused(menagerie_cache, record):
    folder, robot = menagerie_cache
    marker = folder / ".complete"
    if record == "wrong oid":
        data = json.loads(marker.read_text())
        data["oid"] = "0" * 40
        record = json.dumps(data)
    marker.write_text(record)
    with pytest.raises(AssetCacheError, match=r"\.complete"):
        assets.resolve("ms_human_700")


# ------------------------------------------------------------------------------ overrides


@pytest.fixture
def override(tmp_path, monkeypatch):
    if not (MIRROR / "motion").is_dir():
        pytest.skip(f"no asset mirror at {MIRROR}")
    root = tmp_path / "local"
    shutil.copytree(MIRROR / "motion", root / "motion")
    monkeypatch.setenv("MUSCLEBENCH_ASSETS", str(root))
    return root


def test_an_override_matching_the_pins_is_verified(override):
    with warnings.catch_warnings():
        warnings.simplefilter("error", AssetOverrideWarning)
        assert assets.resolve("motion") == (override / "motion").resolve()
    assert assets.verification_status()["motion"]["verified"] is True


def test_an_override_that_differs_warns_naming_the_files_and_is_recorded(override):
    gait = override / "motion" / "walking_gait.npz"
    data = bytearray(gait.read_bytes())
    data[-50] ^= 0xFF
    gait.write_bytes(bytes(data))
    with pytest.warns(AssetOverrideWarning, match="walking_gait.npz") as record:
        assets.resolve("motion")
    assert "verified: false" in str(record[0].message)
    status = assets.verification_status()["motion"]
    assert status["verified"] is False and status["differences"] == ["walking_gait.npz"]


def test_a_truncated_npz_names_the_file_and_its_source(override):
    gait = override / "motion" / "walking_gait.npz"
    gait.write_bytes(gait.read_bytes()[:1000])
    from musclebench.envs.gait import GaitReference

    with pytest.raises(AssetParseError) as info, pytest.warns(AssetOverrideWarning):
        GaitReference.from_file()  # what FullBody-Gait reads
    message = str(info.value)
    assert str(gait.resolve()) in message and "MUSCLEBENCH_ASSETS folder" in message


def test_a_truncated_model_xml_names_the_file_and_its_source(tmp_path, monkeypatch):
    if not (MIRROR / "ostrich").is_dir():
        pytest.skip(f"no asset mirror at {MIRROR}")
    root = tmp_path / "local"
    shutil.copytree(MIRROR / "ostrich", root / "ostrich")
    xml = root / "ostrich" / "ostrich.xml"
    text = xml.read_text()
    xml.write_text(text[: len(text) // 2])
    monkeypatch.setenv("MUSCLEBENCH_ASSETS", str(root))
    from musclebench.models import ostrich

    with pytest.warns(AssetOverrideWarning, match="ostrich.xml"):
        with pytest.raises(AssetParseError) as info:
            ostrich.build()
    assert str(xml.resolve()) in str(info.value) and "from MUSCLEBENCH_ASSETS folder" in str(info.value)


# ------------------------------------------------------------- ms_human_700 local copies


@pytest.fixture
def ms_human_copy(tmp_path, monkeypatch):
    """A writable copy of the mirror's ms_human_700, untouched, under ``<root>/ms_human_700`` (and its
    gait cycle under ``<root>/motion``)."""
    if not (MIRROR / "ms_human_700").is_dir():
        pytest.skip(f"no asset mirror at {MIRROR}")
    root = tmp_path / "local"
    shutil.copytree(MIRROR / "ms_human_700", root / "ms_human_700")
    if (MIRROR / "motion").is_dir():  # the Legs model's stride start reads the gait cycle too
        shutil.copytree(MIRROR / "motion", root / "motion")
    for path in (root / "ms_human_700").rglob("*"):
        path.chmod(0o755 if path.is_dir() else 0o644)
    monkeypatch.delenv("MENAGERIE_ROOT", raising=False)
    monkeypatch.setenv("MENAGERIE_BASE_URL", "http://127.0.0.1:9")  # never downloads
    monkeypatch.setenv("MENAGERIE_CACHE_DIR", str(tmp_path / "menagerie"))
    return root


def _edit_a_muscle(folder: Path) -> str:
    """Change one character of a model file in place, as an edit would: same size, other bytes."""
    local = "MS-Human-700-Locomotion.xml"
    xml = folder / local
    text = xml.read_text()
    assert '"' in text
    xml.write_text(text.replace('"', "'", 1))
    return local


def test_an_untouched_ms_human_700_copy_is_verified_against_the_pin_without_a_warning(ms_human_copy, monkeypatch):
    monkeypatch.setenv("MUSCLEBENCH_ASSETS", str(ms_human_copy))
    with warnings.catch_warnings():
        warnings.simplefilter("error", AssetOverrideWarning)
        assert assets.resolve("ms_human_700") == (ms_human_copy / "ms_human_700").resolve()
    status = assets.verification_status()["ms_human_700"]
    assert status["verified"] is True and status["differences"] == []


def test_an_edited_ms_human_700_copy_warns_and_is_recorded_as_changed(ms_human_copy, monkeypatch):
    monkeypatch.setenv("MUSCLEBENCH_ASSETS", str(ms_human_copy))
    folder = ms_human_copy / "ms_human_700"
    changed = _edit_a_muscle(folder)
    (folder / "assets" / "planted.xml").write_text("<mujoco/>")
    with pytest.warns(AssetOverrideWarning) as record:
        assets.resolve("ms_human_700")
    message = str(record[0].message)
    assert changed in message and "assets/planted.xml" in message and "verified: false" in message
    assert "mujoco-menagerie" in message and len(message.splitlines()) == 1
    status = assets.verification_status()["ms_human_700"]
    assert status == {"source": f"MUSCLEBENCH_ASSETS folder {folder.resolve()}", "folder": str(folder.resolve()),
                      "verified": False, "differences": [changed, "assets/planted.xml"]}
    # what a result then records of a Legs model: the same block, verified false
    record_of = registry.model_provenance("musclebench/LegsWalk-v0")["ms_human_700"]
    assert record_of["verified"] is False and record_of["files"] == 238


def test_an_edited_menagerie_root_copy_gets_the_same_warning_and_status(ms_human_copy, monkeypatch):
    monkeypatch.delenv("MUSCLEBENCH_ASSETS", raising=False)
    monkeypatch.setenv("MENAGERIE_ROOT", str(ms_human_copy))
    with warnings.catch_warnings():
        warnings.simplefilter("error", AssetOverrideWarning)
        assets.resolve("ms_human_700")
    assert assets.verification_status()["ms_human_700"]["verified"] is True
    changed = _edit_a_muscle(ms_human_copy / "ms_human_700")
    with pytest.warns(AssetOverrideWarning, match=f"MENAGERIE_ROOT=.*{changed}"):
        assets.resolve("ms_human_700")
    status = assets.verification_status()["ms_human_700"]
    assert status["verified"] is False and status["differences"] == [changed]
    assert status["source"] == f"MENAGERIE_ROOT={ms_human_copy}"


def test_the_ms_human_700_pin_is_consistent_with_the_registry_it_names():
    """The pinned files add up to the archive's installed size the registry gives; where the
    installed mujoco-menagerie is the version the pin names, its registry facts are the pin's."""
    import mujoco_menagerie

    pin = assets.menagerie_pin("ms_human_700")
    assert pin["package"] == "mujoco-menagerie"
    assert sum(f["size"] for f in pin["files"]) == pin["installed_size"]
    assert all(len(f["sha256"]) == 64 and len(f["git_blob_sha1"]) == 40 for f in pin["files"])
    if mujoco_menagerie.__version__ == pin["package_version"]:
        robot = mujoco_menagerie.get("ms_human_700")
        assert (robot.oid, robot.sha256, robot.installed_size, robot.download_size, robot.asset) == (
            pin["oid"], pin["archive_sha256"], pin["installed_size"], pin["download_size"], pin["archive"])
        assert mujoco_menagerie.commit() == pin["menagerie_commit"]
