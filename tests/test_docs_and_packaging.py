"""Env cards follow the registry, rendering works offscreen, the wheel carries every package, and the commands work from any folder."""
from __future__ import annotations

import posixpath
import re
import subprocess
import sys
import zipfile
from pathlib import Path, PurePosixPath

import gymnasium
import numpy as np
import pytest

from musclebench import cards, registry

REPO = Path(__file__).resolve().parents[1]


def test_card_tables_come_from_the_live_environment():
    entry = registry.get("musclebench/MyoLegsWalk-v0")
    text = cards.card(entry)
    env = gymnasium.make(entry.id)
    layout = env.unwrapped.observation_layout
    for name, sl in layout.slices.items():
        assert f"| `{name}` | {sl.stop - sl.start} | {sl.start}:{sl.stop} |" in text
    for term in env.unwrapped.reward_terms:
        assert f"| `{term.name}` |" in text
    assert "| `target_forward_velocity` | `1.2` |" in text
    env.close()


def test_every_registered_environment_has_a_card():
    missing = [e.name for e in registry.entries() if not (REPO / "docs" / "envs" / f"{e.name}.md").exists()]
    assert not missing, f"run `python -m musclebench.cards` to write the cards of {missing}"


def test_rgb_array_rendering_offscreen():
    env = gymnasium.make("musclebench/MyoLegsWalk-v0", render_mode="rgb_array", width=64, height=48)
    env.reset(seed=0)
    try:
        frame = env.render()
    except Exception as error:  # no GL backend on this machine: say so rather than pass silently
        pytest.skip(f"no offscreen GL backend (set MUJOCO_GL=egl or osmesa): {error}")
    finally:
        env.close()
    assert frame.shape == (48, 64, 3) and frame.dtype == np.uint8
    assert frame.std() > 1.0, "the frame is blank"


def test_invalid_render_mode_is_rejected():
    with pytest.raises(ValueError, match="render_mode"):
        gymnasium.make("musclebench/MyoLegsWalk-v0", render_mode="ascii").unwrapped


PACKAGES = ("musclebench", "synergy", "agents", "harness")


def test_wheel_carries_every_package_the_assets_and_the_front_door(tmp_path):
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(tmp_path), str(REPO)],
        check=True,
        capture_output=True,
    )
    (wheel,) = tmp_path.glob("musclebench-*.whl")
    archive = zipfile.ZipFile(wheel)
    names = set(archive.namelist())
    shipped = {f"musclebench_assets/{p.relative_to(REPO / 'assets').as_posix()}" for p in (REPO / "assets").rglob("*.json")}
    assert shipped, "assets/ holds no data files"
    groupings = {p.relative_to(REPO).as_posix() for p in (REPO / "synergy" / "groupings").glob("*.json")}
    assert groupings, "synergy/groupings/ holds no groupings"
    shipped |= groupings
    shipped |= {p.relative_to(REPO).as_posix() for p in (REPO / "agents" / "configs").glob("*.yaml")}
    # Every module of every top-level package: a package left out of setup.py fails here.
    for package in PACKAGES:
        shipped |= {p.relative_to(REPO).as_posix() for p in (REPO / package).rglob("*.py")}
    assert shipped <= names, f"missing from the wheel: {sorted(shipped - names)}"
    (entry_points,) = [n for n in names if n.endswith(".dist-info/entry_points.txt")]
    assert "musclebench = harness.front_door:main" in archive.read(entry_points).decode()


@pytest.mark.parametrize(
    "command",
    [
        ["-m", "agents.evaluate", "--help"],
        ["-m", "musclebench.leaderboard", "--boards", str(REPO / "leaderboards"), "validate"],
        ["-m", "harness.front_door", "leaderboard", "--help"],
        ["-m", "harness.reference.set", "--help"],
        ["-m", "harness.reference.publish", "--help"],  # imports every other tool but start_check
        ["-m", "harness.reference.start_check", "--help"],
    ],
    ids=["evaluate-help", "leaderboard-validate", "front-door", "reference-set", "reference-publish",
         "reference-start-check"],
)
def test_the_commands_work_from_a_folder_outside_the_repository(tmp_path, command):
    """The installed package, not the checkout's root on sys.path, must carry every module a command needs."""
    run = subprocess.run([sys.executable, *command], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr[-2000:]
    assert "Traceback" not in run.stderr


def test_the_evaluate_help_names_every_registered_agent(tmp_path):
    from agents.registry import AGENTS

    run = subprocess.run([sys.executable, "-m", "agents.evaluate", "--help"], cwd=tmp_path, capture_output=True,
                         text=True, timeout=300)
    assert run.returncode == 0, run.stderr[-2000:]
    helptext = " ".join(run.stdout.split())
    missing = [name for name in AGENTS if name not in helptext]
    assert not missing, f"python -m agents.evaluate --help does not name {missing}"


def test_the_front_door_names_a_missing_extra_in_one_line(monkeypatch, capsys):
    from harness import front_door

    def no_torch(_name):
        raise ModuleNotFoundError("No module named 'torch'", name="torch")

    monkeypatch.setattr(front_door, "_command_main", no_torch)
    assert front_door.main(["evaluate", "sac"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "musclebench[agents]" in err
    assert front_door.main(["nope"]) == 2
    assert "unknown command 'nope'" in capsys.readouterr().err


def test_quoted_analysis_summaries_match_the_files_analyze_wrote():
    """docs/dynsyn_representation.md quotes each summary.md between markers; no number typed in."""
    page = (REPO / "docs" / "dynsyn_representation.md").read_text()
    quoted = re.findall(r"<!-- begin (\S+) -->\n(.*?)\n<!-- end \1 -->", page, flags=re.S)
    assert len(quoted) >= 2, "the analysis sections quote no summary"
    for relative, text in quoted:
        source = (REPO / "docs" / relative).read_text()
        assert text.strip() and text.strip() in source, f"the quote of {relative} differs from the file"


# ------------------------------------------------------------------ references inside the repository
_TEXT_SUFFIXES = {".py", ".md", ".yaml", ".yml", ".toml", ".txt", ".cfg", ".ini", ".json"}
# A path that only exists on some machine: a home, a scratch folder, a mounted workspace.
_MACHINE_PATH = re.compile(r"(?<![\w.:/])(?:/(?:work|tmp|home|root|Users|mnt|opt|scratch|var/folders)/|[A-Za-z]:\\)")
# A Markdown file named in text (`docs/decisions.md`, README.md, or one in a folder above the repository).
_MARKDOWN_NAME = re.compile(r"(?<![\w/.:-])((?:\.{1,2}/)?[\w./-]*[\w-]+\.md)\b")
_MARKDOWN_LINK = re.compile(r"\]\(([^)\s]+)\)")


_THIS_FILE = "tests/test_docs_and_packaging.py"
_MANIFEST = "assets/upstream.json"


def _tracked_files() -> list[str]:
    result = subprocess.run(["git", "-C", str(REPO), "ls-files", "-z"], capture_output=True, text=True)
    if result.returncode != 0:
        pytest.skip(f"not a git checkout: {result.stderr.strip()}")
    return [name for name in result.stdout.split("\0") if name and (REPO / name).is_file()]


def _reference_problems(tracked: list[str]) -> dict[str, list[str]]:
    """{file: [problem, ...]} for machine paths and for references to files not in the repository."""
    present = set(tracked)
    basenames = {PurePosixPath(name).name for name in tracked}
    folders = {str(parent) for name in tracked for parent in PurePosixPath(name).parents}

    def exists(reference: str, source: str) -> bool:
        for base in (PurePosixPath(source).parent, PurePosixPath(".")):
            candidate = posixpath.normpath(str(base / reference))
            if candidate in present or candidate in folders:
                return True
        return "/" not in reference and reference in basenames

    problems: dict[str, list[str]] = {}
    for name in tracked:
        # This file's own examples of bad references are the checker's test data.
        if PurePosixPath(name).suffix not in _TEXT_SUFFIXES or name == _THIS_FILE:
            continue
        for number, line in enumerate((REPO / name).read_text(errors="replace").splitlines(), 1):
            found = []
            if _MACHINE_PATH.search(line):
                found.append("machine path")
            links = _MARKDOWN_LINK.findall(line) if name.endswith(".md") else []
            # The asset manifest's file paths name third-party files (upstream's CHANGELOG.md...).
            upstream_path = name == _MANIFEST and line.lstrip().startswith('"path": ')
            found += [f"missing file {m}" for m in _MARKDOWN_NAME.findall(line)
                      if m not in links and not exists(m, name) and not upstream_path]
            if links:
                for target in links:
                    target = target.split("#", 1)[0]
                    if target and not re.match(r"[a-z][a-z0-9+.-]*:", target) and not exists(target, name):
                        found.append(f"broken link {target}")
            problems.setdefault(name, []).extend(f"line {number}: {p}" for p in found)
    return {name: found for name, found in problems.items() if found}


def test_the_repository_cites_only_itself():
    """No absolute machine paths, no references to files that are not in the repository."""
    problems = _reference_problems(_tracked_files())
    assert not problems, "fix these references (cite the paper's section/table or docs/decisions.md):\n" + "\n".join(
        f"{name} {problem}" for name, found in sorted(problems.items()) for problem in found)


def test_the_reference_check_catches_what_it_is_for(tmp_path, monkeypatch):
    monkeypatch.setattr(sys.modules[__name__], "REPO", tmp_path)
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "real.md").write_text("[ok](../README.md) [up](real.md#anchor) [web](https://example.org/x.md)\n")
    (tmp_path / "README.md").write_text("see docs/real.md and [cards](docs/envs/README.md)\n")
    # The planted offences are assembled here so that this file does not itself cite them.
    missing_note, machine_path = "NOTES" + ".md", "/" + "tmp/venvs/x/bin/python"
    (tmp_path / "code.py").write_text(f'"""Facts from {missing_note}; run {machine_path}; C:\\\\Users\\\\me"""\n')
    problems = _reference_problems(["docs/real.md", "README.md", "code.py"])
    assert problems == {
        "README.md": ["line 1: broken link docs/envs/README.md"],
        "code.py": ["line 1: machine path", f"line 1: missing file {missing_note}"],
    }


def test_the_environment_index_page_is_committed():
    tracked = set(_tracked_files())
    assert "docs/envs/README.md" in tracked, "run `python -m musclebench.cards` and commit docs/envs/README.md"
    index = (REPO / "docs" / "envs" / "README.md").read_text()
    for entry in registry.entries():
        assert f"[`{entry.id}`]({entry.name}.md)" in index


def test_every_card_has_a_version_history():
    for entry in registry.entries():
        text = (REPO / "docs" / "envs" / f"{entry.name}.md").read_text()
        assert "## Version history" in text, f"{entry.name}: regenerate the cards (python -m musclebench.cards)"
        for version, change in entry.history:
            assert f"| {version} | {change} |" in text
    assert registry.get("musclebench/ArmLocate-v0").history[-1][0] == "v0"
    assert "vertical" in registry.get("musclebench/ArmLocate-v0").history[-1][1]


def test_cards_are_regenerated_after_env_changes():
    """The committed description and tables of each card match what the generator writes now."""
    for entry in registry.entries():
        if entry.slow:
            continue
        committed = (REPO / "docs" / "envs" / f"{entry.name}.md").read_text()
        image = f"../figures/envs/{entry.name}.png" if (REPO / "docs" / "figures" / "envs" / f"{entry.name}.png").exists() else None
        assert committed == cards.card(entry, image), f"{entry.name}: run `python -m musclebench.cards`"


def test_pinned_versions_are_the_installed_tested_ones():
    """pyproject pins exactly the versions of the libraries whose internals and APIs the code uses."""
    import importlib.metadata
    import tomllib

    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    declared = {}
    # the core dependencies and the extras (torch and stable-baselines3 come with `agents`)
    requirements = [*project["dependencies"], *(r for extra in project["optional-dependencies"].values() for r in extra)]
    for requirement in requirements:
        name = re.match(r"[A-Za-z0-9_.-]+", requirement).group(0).lower()
        if name != "musclebench":  # an extra that names others
            declared[name] = requirement[len(name):].strip()
    core = {re.match(r"[A-Za-z0-9_.-]+", r).group(0).lower() for r in project["dependencies"]}
    assert not core & {"torch", "stable-baselines3", "scikit-learn", "tensorboard"}, "the core install must not need torch"
    for name in ("stable-baselines3", "gymnasium", "torch", "mujoco"):
        pinned = re.fullmatch(r"==\s*([0-9][\w.]*)", declared[name])
        assert pinned, f"{name} must be pinned with ==, got {name}{declared[name]}"
        installed = importlib.metadata.version(name).split("+", 1)[0]  # torch's local tag: 2.13.0+cpu
        assert pinned.group(1) == installed, f"{name}: pyproject pins {pinned.group(1)}, tested with {installed}"


def test_without_models_or_network_the_tests_that_need_them_skip(tmp_path):
    """A fresh clone without the asset mirror beside it and offline: skips that name MUSCLEBENCH_ASSETS, no failure."""
    import os

    empty = tmp_path / "no_assets"
    empty.mkdir()
    env = {k: v for k, v in os.environ.items() if k != "MENAGERIE_ROOT"}
    env.update(MUSCLEBENCH_ASSETS=str(empty), MUSCLEBENCH_CACHE=str(tmp_path / "cache"),
               MENAGERIE_CACHE_DIR=str(tmp_path / "menagerie"), MENAGERIE_BASE_URL="http://127.0.0.1:9",
               MUSCLEBENCH_ASSET_URL="http://127.0.0.1:9")
    tests = ["tests/test_musclebench/test_walk.py::test_reset_pose_satisfies_the_knee_couplings",  # LegsWalk: MS-Human-700
             "tests/test_musclebench/test_walk.py::test_phase_advances_per_step_and_wraps"]  # MyoLegs: from the myo-sim package
    result = subprocess.run([sys.executable, "-m", "pytest", "-q", "-rs", "-p", "no:cacheprovider", *tests],
                            cwd=REPO, env=env, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-2000:]
    assert "2 passed, 1 skipped" in result.stdout, result.stdout[-3000:]
    assert "needs the model 'ms_human_700', which is not in MUSCLEBENCH_ASSETS" in result.stdout
