"""The newcomer's path through the main job: what a first run prints, writes and refuses."""
from __future__ import annotations

import argparse
from pathlib import Path

import pytest

from harness import cli as evaluate
from harness import results
from musclebench import assets

from harness_sources import LinearSource  # the harness tests' contract agent (tests/ is on sys.path)

ENV = "musclebench/MyoLegsWalk-v0"
TINY = ["--steps", "50", "--eval-every", "50", "--seeds", "1", "--eval-episodes", "1", "--no-progress"]


def _listed_files(stdout: str, out: Path) -> dict[str, str]:
    """{path relative to out: what} from the summary's list of written files."""
    lines = stdout.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(f"files written in {out}/"))
    listed = {}
    for line in lines[start + 1:]:
        if not line.startswith("  "):
            break
        path, what = line.strip().split(None, 1)
        listed[path] = what
    return listed


def test_the_default_run_says_it_is_a_smoke_run_and_lists_every_file(tmp_path, capsys, monkeypatch):
    titles = []
    original = results.plot_learning_curves
    monkeypatch.setattr(results, "plot_learning_curves", lambda *a, **k: titles.append(k["title"]) or original(*a, **k))
    monkeypatch.setitem(evaluate.DEFAULTS, "steps", 50)  # the default budget, kept tiny here
    out = tmp_path / "results"  # the default folder name: results/results/... must not read as a bug
    argv = ["linear", "--out", str(out), "--eval-every", "50", "--seeds", "1", "--eval-episodes", "1", "--no-progress"]
    assert evaluate.main(argv, source=LinearSource()) == 0
    stdout = capsys.readouterr().out
    assert "this is a smoke run: 50 training steps per seed" in stdout
    listed = _listed_files(stdout, out)
    assert set(listed) == {"results/linear__MyoLegsWalk.yaml", "curves/linear__MyoLegsWalk.csv",
                           "figures/MyoLegsWalk.png", "runs/linear/MyoLegsWalk/"}
    for path in listed:
        assert (out / path).exists()
    written = {p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file() and "runs" not in p.parts}
    assert written <= set(listed), f"written but not listed: {written - set(listed)}"
    assert titles == ["MyoLegs-Walk\nsmoke run · 50 steps\nmean ± SD over seeds (band)"]


def test_figure_title_compares_with_the_papers_budget():
    from harness.sources import RegistrySource

    source = RegistrySource()
    assert results.figure_title(ENV, [{"agent": "dynsyn", "steps": 2000}], source) == (
        "MyoLegs-Walk\nsmoke run · 2,000 of 3,000,000 steps\nmean ± SD over seeds (band)")
    assert results.figure_title(ENV, [{"agent": "sac", "steps": 500_000}], source).splitlines()[1] == "short run · 500,000 of 3,000,000 steps"
    assert results.figure_title(ENV, [{"agent": "sac", "steps": 3_000_000}], source).splitlines()[1] == "3,000,000 steps"
    assert source.paper_budget("sac", "musclebench/FullBodyGait-v0") == 50_000_000  # Table A.3
    assert source.paper_budget("linear", ENV) is None  # an agent of another source, read back to plot it


def test_a_bad_set_key_is_refused_before_anything_runs(tmp_path, capsys):
    out = tmp_path / "out"
    assert evaluate.main(["dynsyn", "--out", str(out), "--set", "no_such_key=1", "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "--set: unknown config keys for agent 'dynsyn': ['no_such_key']" in err and "nothing was run" in err
    assert "--resume" not in err and not out.exists()


class _FailingSource(LinearSource):
    def __init__(self, error):
        super().__init__()
        self.error = error

    def make(self, name, env_id, *, seed, **kwargs):
        if seed == 1:
            raise self.error
        return super().make(name, env_id, seed=seed, **kwargs)


@pytest.mark.parametrize(("error", "retry"), [
    (RuntimeError("worker crashed"), True),
    (assets.AssetNotFoundError("ms_human_700", [("MUSCLEBENCH_ASSETS", "not set")]), False),
    (KeyError("unknown config keys for agent 'linear'"), False),
])
def test_the_resume_hint_only_where_a_retry_can_help(tmp_path, capsys, error, retry):
    argv = ["linear", "--out", str(tmp_path), *TINY[:4], "--seed-list", "0,1", "--eval-episodes", "1", "--no-progress"]
    assert evaluate.main(argv, source=_FailingSource(error)) == 1
    err = capsys.readouterr().err
    assert "seed 1 on musclebench/MyoLegsWalk-v0 failed" in err
    assert ("rerun with --resume to retry the failed ones" in err) is retry
    assert ("a retry would fail the same way" in err) is not retry


def _parsers(main, argv) -> list[argparse.ArgumentParser]:
    """The parser ``main`` builds (and its subcommand parsers), caught at parse time."""
    caught = []

    class Caught(Exception):
        pass

    def parse_args(self, args=None, namespace=None):
        caught.append(self)
        raise Caught

    original = argparse.ArgumentParser.parse_args
    argparse.ArgumentParser.parse_args = parse_args
    try:
        with pytest.raises(Caught):
            main(argv)
    finally:
        argparse.ArgumentParser.parse_args = original
    parsers = list(caught)
    for parser in caught:
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                parsers += list(action.choices.values())
    return parsers


@pytest.mark.parametrize("module", ["agents.evaluate", "agents.dynsyn.__main__", "musclebench.leaderboard"])
def test_every_command_line_option_has_help(module):
    import importlib

    main = importlib.import_module(module).main
    parsers = _parsers(main, ["--help"])
    assert parsers
    missing = [f"{parser.prog} {'/'.join(action.option_strings) or action.dest}"
               for parser in parsers for action in parser._actions
               if not isinstance(action, (argparse._HelpAction, argparse._SubParsersAction)) and not action.help]
    assert not missing, f"options without help text: {missing}"


def test_video_recording_shows_its_progress(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(evaluate, "VIDEO_STEPS", 12)
    argv = ["linear", "--out", str(tmp_path), *[a for a in TINY if a != "--no-progress"], "--video"]
    assert evaluate.main(argv, source=LinearSource()) == 0
    captured = capsys.readouterr()
    assert "recording the video of linear on musclebench/MyoLegsWalk-v0: one episode of up to 12 steps" in captured.err
    if "video skipped" in captured.err:  # no offscreen GL here: the message says what to set
        assert "MUJOCO_GL=egl" in captured.err
        return
    assert "video:" in captured.err and "/12" in captured.err  # the progress bar
    listed = _listed_files(captured.out, tmp_path)
    videos = [path for path, what in listed.items() if what == "video of the final policy"]
    assert len(videos) == 1 and (tmp_path / videos[0]).stat().st_size > 1000


def test_the_smoke_runs_hint_is_the_papers_whole_protocol_not_only_its_steps():
    hint = evaluate.paper_protocol_hint("sac", ENV, 3_000_000, 18.0, steps=400)
    command = hint[hint.index("python -m"):].split(";")[0]
    args = command.split()
    assert args[:3] == ["python", "-m", "agents.evaluate"]
    parsed = evaluate.build_parser().parse_args(args[3:])
    assert (parsed.steps, parsed.n_envs, parsed.eval_every, parsed.eval_episodes, parsed.seeds) == (3_000_000, 0, 100_000, 5, 3)
    assert "h per seed" not in hint, "a 400-step run's pace is its start-up: no estimate from it"
    timed = evaluate.paper_protocol_hint("sac", ENV, 3_000_000, 1000.0, steps=evaluate.PACE_MIN_STEPS)
    assert "about 0.8 h per seed" in timed


def test_without_progress_bars_each_seed_says_when_it_starts_and_ends(tmp_path, capsys):
    assert evaluate.main(["linear", "--out", str(tmp_path / "out"), *TINY], source=LinearSource()) == 0
    err = capsys.readouterr().err
    assert f"start: linear on {ENV} seed 0 (1 of 1): 50 steps, evaluation every 50" in err
    assert f"done: linear on {ENV} seed 0: step 50" in err


def test_the_default_output_folder_does_not_nest_results_in_results():
    out = evaluate.build_parser().parse_args(["sac"]).out
    assert out.name != "results", "entries go to <out>/results/: the default must not read results/results/"


def test_a_groups_file_of_another_model_is_refused_before_anything_runs(tmp_path, capsys):
    from synergy import load_default

    other = load_default("musclebench/MyoHandReorient100-v0")  # the hand's grouping on a walk
    path = tmp_path / "hand_groups.json"
    other.save(path)
    out = tmp_path / "out"
    assert evaluate.main(["dynsyn", "--env", ENV, *TINY, "--set", f"groups={path}", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "groups" in err and "nothing was run or written" in err and not out.exists()
    assert evaluate.main(["dynsyn", "--env", ENV, *TINY, "--set", "groups=[[0, 1]]", "--out", str(out)]) == 2
    assert "partition" in capsys.readouterr().err and not out.exists()


def test_sar_without_a_play_phase_names_the_synergy_file_before_anything_runs(tmp_path, capsys):
    out = tmp_path / "out"
    argv = ["sar", "--env", ENV, *TINY, "--set", "play_timesteps=0", "--out", str(out)]
    assert evaluate.main(argv) == 2
    err = capsys.readouterr().err
    assert "--set synergy_path=FILE" in err and "nothing was run or written" in err and not out.exists()
    missing = tmp_path / "none.npz"
    assert evaluate.main([*argv, "--set", f"synergy_path={missing}"]) == 2
    assert "not a SAR synergy file" in capsys.readouterr().err and not out.exists()
