"""harness.reference.figures: the rollout sheet, frames of each agent's best-seed GIF side by side."""
from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from harness.reference import figures, report
from leaderboard_helpers import reference_entry as fake_entry
from musclebench import leaderboard


def write_gif(path, n_frames, duration_ms=20, size=(32, 24)):
    """A GIF whose frame k is one solid grey of value 10 k (so a frame names its own index)."""
    frames = [Image.fromarray(np.full((size[1], size[0], 3), 10 * k, dtype=np.uint8)) for k in range(n_frames)]
    frames[0].save(path, save_all=True, append_images=frames[1:], duration=duration_ms, loop=0)
    return path


def test_frames_are_evenly_spaced_from_the_reset_to_the_episodes_end_with_their_times(tmp_path):
    gif = write_gif(tmp_path / "sac__Env.gif", 11)
    frames, times = figures.gif_frames(gif, 6)
    assert [int(f[0, 0, 0]) // 10 for f in frames] == [0, 2, 4, 6, 8, 10]
    assert times == pytest.approx([0.0, 0.04, 0.08, 0.12, 0.16, 0.20])
    short = write_gif(tmp_path / "short.gif", 3, duration_ms=40)
    frames, times = figures.gif_frames(short, 6)  # fewer frames than asked: every one, once
    assert [int(f[0, 0, 0]) // 10 for f in frames] == [0, 1, 2] and times == pytest.approx([0.0, 0.04, 0.08])
    with pytest.raises(ValueError, match="at least 2 frames"):
        figures.gif_frames(gif, 1)


def test_the_sheet_has_a_row_per_agent_with_a_gif_and_none_without(tmp_path):
    out = tmp_path / "sheet.png"
    gifs = [("dynsyn", write_gif(tmp_path / "dynsyn__Env.gif", 9)), ("sac", tmp_path / "sac__Env.gif"),
            ("sar", write_gif(tmp_path / "sar__Env.gif", 4))]
    assert figures.plot_rollout_sheet(gifs, out, "Env") == out
    with Image.open(out) as image:
        two_rows = image.size
    assert figures.plot_rollout_sheet(gifs[:1], tmp_path / "one.png", "Env") is not None
    with Image.open(tmp_path / "one.png") as image:
        assert image.size[1] < two_rows[1]  # one row is less tall than two
    assert figures.plot_rollout_sheet([("sac", tmp_path / "sac__Env.gif")], tmp_path / "none.png", "Env") is None
    assert not (tmp_path / "none.png").exists()
    mp4 = tmp_path / "ppo__Env.mp4"
    mp4.write_bytes(b"\x00" * 64)  # a rollout recorded as MP4 is not read
    assert figures.plot_rollout_sheet([("ppo", mp4)], tmp_path / "mp4.png", "Env") is None


def test_a_gif_that_cannot_be_read_is_one_line(tmp_path):
    broken = tmp_path / "sac__Env.gif"
    broken.write_bytes(b"GIF89a not really")
    with pytest.raises(figures.RolloutSheetError, match="not a readable GIF") as info:
        figures.plot_rollout_sheet([("sac", broken)], tmp_path / "sheet.png", "Env")
    assert "\n" not in str(info.value) and not (tmp_path / "sheet.png").exists()


def test_the_report_links_the_sheet_where_the_figure_folder_holds_the_gifs(tmp_path, capsys):
    steps = [0, 100, 200]
    entry = fake_entry("sac", [(0, 1, 2), (3, 4, 5), (5, 6, 7)], steps)
    leaderboard.write_yaml_atomic(tmp_path / "out" / "results" / "sac__MyoHandReorient100.yaml", entry)
    md, figure_dir = tmp_path / "tables.md", tmp_path / "figures"
    args = [str(tmp_path / "out"), "--markdown", str(md), "--figures", str(figure_dir)]
    assert report.main(args) == 0
    assert "frames of its final policy" not in md.read_text()
    write_gif(figure_dir / "sac__MyoHandReorient100.gif", 6)
    assert report.main(args) == 0
    assert (figure_dir / "MyoHandReorient100_rollouts.png").stat().st_size > 1000
    assert "(figures/MyoHandReorient100_rollouts.png)" in md.read_text()
    (figure_dir / "sac__MyoHandReorient100.gif").write_bytes(b"GIF89a broken")
    assert report.main(args) == 2
    assert "not a readable GIF" in capsys.readouterr().err
