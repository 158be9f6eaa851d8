"""Env cards follow the registry, rendering works offscreen, and a wheel carries assets/."""
from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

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


def test_wheel_carries_the_assets_folder(tmp_path):
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(tmp_path), str(REPO)],
        check=True,
        capture_output=True,
    )
    (wheel,) = tmp_path.glob("musclebench-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    shipped = {f"musclebench_assets/{p.relative_to(REPO / 'assets').as_posix()}" for p in (REPO / "assets").rglob("*.json")}
    assert shipped, "assets/ holds no data files"
    assert shipped <= names, f"missing from the wheel: {sorted(shipped - names)}"
    assert "musclebench/envs/base.py" in names and "agents/__init__.py" in names


def test_quoted_analysis_summaries_match_the_files_analyze_wrote():
    """docs/dynsyn_representation.md quotes each summary.md between markers; no number typed in."""
    import re

    page = (REPO / "docs" / "dynsyn_representation.md").read_text()
    quoted = re.findall(r"<!-- begin (\S+) -->\n(.*?)\n<!-- end \1 -->", page, flags=re.S)
    assert len(quoted) >= 2, "the analysis sections quote no summary"
    for relative, text in quoted:
        source = (REPO / "docs" / relative).read_text()
        assert text.strip() and text.strip() in source, f"the quote of {relative} differs from the file"
