"""The harness's resume: a stopped run continues as the uninterrupted one, and only with the code,
the settings and the training mode its seeds trained with.

Driven, like ``test_harness.py``, by the contract agent of ``tests/harness_sources.py``; the
``reference_run`` fixture is in this folder's ``conftest.py``.
"""
from __future__ import annotations

import json
import re

import pytest
import yaml

from harness_sources import ENV, LinearSource, curves, killed_at_first_progress, spec
from musclebench import leaderboard

from harness import HarnessError, run
from harness.machine import code_identity, other_code, resume_refusal
from harness.protocol import run_seed
from harness.results import build_entry
from harness.spec import PROGRESS_FILE, Layout, ResolvedConfig


def test_resume_after_interruption_reproduces_the_uninterrupted_run(reference_run, tmp_path):
    reference, _ = reference_run
    with pytest.raises(KeyboardInterrupt):
        run(spec(tmp_path), LinearSource(crash_at=(0, 2)))  # dies in seed 0's second chunk
    interrupted = json.loads((Layout(tmp_path).seed_dir("linear", ENV, 0) / PROGRESS_FILE).read_text())
    assert [p["step"] for p in interrupted["curve"]] == [0, 50]
    assert not Layout(tmp_path).result("linear", ENV).exists()

    # Without --resume the occupied folder is refused; with it the run continues.
    with pytest.raises(HarnessError, match="--resume"):
        run(spec(tmp_path), LinearSource())
    report = run(spec(tmp_path, resume=True), LinearSource())
    assert report.ok
    assert curves(tmp_path) == curves(reference)
    assert report.entries[ENV]["final_returns"] == yaml.safe_load(
        Layout(reference).result("linear", ENV).read_text())["final_returns"]
    # The entry says where a seed continued from a checkpoint (seed 0 at 50; seed 1 never
    # stopped); the uninterrupted run's entry says nothing of resumes.
    assert report.entries[ENV]["protocol"]["resumed_at"] == [[50], []]
    # this contract agent does not say that it continued its episodes (episodes_continued), so the
    # entry does not claim it
    assert report.entries[ENV]["protocol"]["resumed_exactly"] == [[False], []]
    assert "resumed_at" not in yaml.safe_load(Layout(reference).result("linear", ENV).read_text())["protocol"]
    assert leaderboard.validate_entry(report.entries[ENV]) == []


def test_a_seed_resumes_only_with_the_code_that_trained_it(reference_run, tmp_path):
    with pytest.raises(KeyboardInterrupt):
        run(spec(tmp_path), LinearSource(crash_at=(0, 2)))
    path = Layout(tmp_path).seed_dir("linear", ENV, 0) / PROGRESS_FILE
    progress = json.loads(path.read_text())
    assert progress["code"] == code_identity()  # kept when the seed starts
    # another commit (or, outside git, another version) trained it: refused before anything runs
    forged = {**progress, "code": {**progress["code"], "git_commit": "0" * 40, "musclebench_version": "0.0.0-other"}}
    path.write_text(json.dumps(forged))
    with pytest.raises(HarnessError, match=r"--resume: seed 0 of linear on \S+ in .* was trained at "
                                           r"(commit 000000000000|musclebench 0.0.0-other)") as info:
        run(spec(tmp_path, resume=True), LinearSource())
    assert "\n" not in str(info.value) and "git worktree add --detach" in str(info.value)
    assert json.loads(path.read_text()) == forged  # nothing was written
    # a seed started before its code was kept says nothing of it, and resumes
    path.write_text(json.dumps({k: v for k, v in progress.items() if k != "code"}))
    report = run(spec(tmp_path, resume=True), LinearSource())
    assert report.ok and curves(tmp_path) == curves(reference_run[0])


class _ModeSource(LinearSource):
    """The contract agent on a machine whose training mode (what precision ``auto`` and the
    default worker count resolve to) is ``mode``."""

    def __init__(self, mode, **kwargs):
        super().__init__(**kwargs)
        self.mode = mode

    def training_mode(self, name, agent):
        return dict(self.mode)


def test_a_run_goes_on_only_in_the_mode_its_seeds_trained_in(reference_run, tmp_path):
    fp32, bf16 = {"precision": "fp32", "sampler_workers": 2}, {"precision": "bf16", "sampler_workers": 2}
    with pytest.raises(KeyboardInterrupt):
        run(spec(tmp_path), _ModeSource(fp32, crash_at=(0, 2)))  # seed 0 stops after its 50-step point
    layout = Layout(tmp_path)
    path = layout.seed_dir("linear", ENV, 0) / PROGRESS_FILE
    before = path.read_text()
    assert json.loads(before)["training"] == fp32
    # a session on a CPU with native bf16: seed 0 would go on in bf16, half its curve in fp32
    report = run(spec(tmp_path, resume=True), _ModeSource(bf16))
    assert not report.ok and not report.entries
    errors = {f.seed: f.error for f in report.failures}
    assert re.search(r"seed 0 of linear on \S+ would train in another mode on this machine than "
                     r"seed 0 trained in \(precision 'fp32' -> 'bf16'\)", errors[0]), errors
    assert "\n" not in errors[0] and "new out folder" in errors[0]
    assert path.read_text() == before  # nothing was written
    # seed 0 finishes in fp32; seed 1, not started, would train in bf16 beside it: refused at its
    # start, not when the entry is written after its last step
    with pytest.raises(KeyboardInterrupt):
        run(spec(tmp_path, resume=True), _ModeSource(fp32, crash_at=(1, 1)))
    seed_1 = layout.seed_dir("linear", ENV, 1)
    for item in sorted(seed_1.rglob("*"), reverse=True):  # as if seed 1 had not started
        item.rmdir() if item.is_dir() else item.unlink()
    report = run(spec(tmp_path, resume=True), _ModeSource(bf16))
    assert [f.seed for f in report.failures] == [1] and not report.entries
    assert re.search(r"seed 1 of linear on \S+ would train in another mode on this machine than "
                     r"seed 0 trained in \(precision 'fp32' -> 'bf16'\)", report.failures[0].error)
    assert not (seed_1 / PROGRESS_FILE).exists()
    # on a machine like the first the run goes on, and is the uninterrupted one
    report = run(spec(tmp_path, resume=True), _ModeSource(fp32))
    assert report.ok and curves(tmp_path) == curves(reference_run[0])
    assert report.entries[ENV]["protocol"]["precision"] == "fp32"


def test_a_seed_run_outside_the_runner_is_refused_with_the_runners_words(reference_run, tmp_path):
    # run_seed is what a Ray task calls: it checks the code itself, in the runner's one message
    with pytest.raises(KeyboardInterrupt):
        run(spec(tmp_path), LinearSource(crash_at=(0, 2)))
    seed_dir = Layout(tmp_path).seed_dir("linear", ENV, 0)
    progress = json.loads((seed_dir / PROGRESS_FILE).read_text())
    forged = {**progress, "code": {**progress["code"], "git_commit": "1" * 40, "musclebench_version": "0.0.0-other"}}
    (seed_dir / PROGRESS_FILE).write_text(json.dumps(forged))
    expected = resume_refusal(forged["code"], f"seed 0 of linear on {ENV} in {seed_dir}",
                              f"delete {seed_dir} to train this seed again from step 0")
    assert expected is not None and "\n" not in expected
    with pytest.raises(HarnessError) as info:
        run_seed(spec(tmp_path, resume=True), ENV, 0, LinearSource(), ResolvedConfig(overrides={}))
    assert str(info.value) == expected
    assert json.loads((seed_dir / PROGRESS_FILE).read_text()) == forged  # nothing was written


def test_the_resume_refusal_names_the_commit_to_check_out():
    now = code_identity()
    assert resume_refusal(dict(now), "seed 0", "choose another --out") is None
    assert resume_refusal(None, "seed 0", "choose another --out") is None  # a record from before the code was kept
    other = {**now, "git_commit": "c" * 40, "musclebench_version": "0.0.0-other"}
    refusal = resume_refusal(other, "seed 0 of sac on E in D", "choose another --out")
    assert refusal is not None and refusal.startswith("seed 0 of sac on E in D was trained at ")
    if now["git_commit"] != "unknown":
        assert "git worktree add --detach DIR cccccccccccc, then run from DIR" in refusal
    assert refusal.endswith("or choose another --out")
    unknown = {**other, "git_commit": "unknown"}
    assert "git worktree add --detach DIR <commit>" in (resume_refusal(unknown, "seed 0", "x") or "")


def test_an_entry_is_not_written_from_seeds_of_other_code(reference_run):
    out, _ = reference_run
    records = [json.loads((Layout(out).seed_dir("linear", ENV, seed) / PROGRESS_FILE).read_text()) for seed in (0, 1)]
    records[1]["code"] = {**records[1]["code"], "git_commit": "0" * 40, "musclebench_version": "0.0.0-other"}
    with pytest.raises(RuntimeError, match="seed 1 of linear on .* was trained at"):
        build_entry(spec(out), ENV, records, ResolvedConfig(overrides={}))


def test_other_code_compares_commits_and_else_versions():
    now = {"git_commit": "a" * 40, "git_dirty": False, "musclebench_version": "1.0"}
    assert other_code(None, now) is None  # a record from before the code was kept
    assert other_code(dict(now), now) is None
    assert other_code({**now, "git_commit": "b" * 40}, now) == "commit bbbbbbbbbbbb, this code is at aaaaaaaaaaaa"
    outside_git = {**now, "git_commit": "unknown"}
    assert other_code(now, outside_git) is None  # same version
    assert other_code({**now, "musclebench_version": "0.9"}, outside_git) == "musclebench 0.9, this code is 1.0"


def test_resume_with_other_settings_is_refused(reference_run):
    out, _ = reference_run
    with pytest.raises(HarnessError, match="eval_episodes"):
        run(spec(out, resume=True, eval_episodes=3), LinearSource())


class _KeepingModeSource(_ModeSource):
    """As :class:`_ModeSource`, with agents that train in the run's mode where the harness gives
    one (``AgentSource.make_in_mode``/``load_in_mode``, as the reference agents do) and that say
    they continued their episodes when loaded."""

    def make_in_mode(self, name, env_id, mode, **kwargs):
        agent = self.make(name, env_id, **kwargs)
        agent.mode = dict(mode or self.mode)
        return agent

    def load_in_mode(self, name, directory, mode):
        agent = self.load(name, directory)
        agent.mode, agent.episodes_continued = dict(mode or self.mode), True
        return agent

    def training_mode(self, name, agent):
        return dict(getattr(agent, "mode", self.mode))


def test_a_run_goes_on_in_its_mode_on_another_kind_of_machine_and_the_entry_names_both_cpus(
        reference_run, tmp_path, monkeypatch):
    import harness.protocol as protocol

    fp32, bf16 = {"precision": "fp32", "sampler_workers": 2}, {"precision": "bf16", "sampler_workers": 4}
    real_hardware, cpu = protocol.hardware, ["CPU A"]
    monkeypatch.setattr(protocol, "hardware", lambda source: {**real_hardware(source), "cpu": cpu[0]})
    results = {}
    for other_cpu in ("CPU A", "CPU B"):
        out = tmp_path / other_cpu.replace(" ", "_")
        cpu[0] = "CPU A"
        with pytest.raises(KeyboardInterrupt):
            run(spec(out), _KeepingModeSource(fp32, crash_at=(0, 2)))  # seed 0 stops after its 50-step point
        cpu[0] = other_cpu  # a session on a machine whose own mode is bf16 with 4 workers
        report = run(spec(out, resume=True), _KeepingModeSource(bf16))
        assert report.ok, report.failures
        assert curves(out) == curves(reference_run[0])  # the uninterrupted run, in the run's mode
        results[other_cpu] = report.entries[ENV]
        progress = [json.loads((Layout(out).seed_dir("linear", ENV, s) / PROGRESS_FILE).read_text()) for s in (0, 1)]
        assert [p["training"] for p in progress] == [fp32, fp32]
        assert [p["cpus"] for p in progress] == [sorted({"CPU A", other_cpu}), [other_cpu]]
    same, other = results["CPU A"], results["CPU B"]
    assert same["protocol"]["precision"] == other["protocol"]["precision"] == "fp32"
    assert same["protocol"]["sampler_workers"] == other["protocol"]["sampler_workers"] == 2
    # continued episodes are the uninterrupted run only on the CPU model that trained the first part
    assert same["protocol"]["resumed_exactly"] == [[True], []]
    assert other["protocol"]["resumed_exactly"] == [[False], []]
    assert "cpus" not in same["hardware"] and other["hardware"]["cpus"] == ["CPU A", "CPU B"]
    assert leaderboard.validate_entry(other) == []


class _NoBf16Source(_KeepingModeSource):
    """A machine that cannot train in bf16: a load in that mode is refused, as
    ``Agent.load_checkpoint(training=...)`` refuses it before reading the checkpoint."""

    def load_in_mode(self, name, directory, mode):
        if (mode or {}).get("precision") == "bf16":
            raise ValueError("this run's seeds trained in precision 'bf16'; this CPU has no native bf16 to go on in")
        return super().load_in_mode(name, directory, mode)


def test_a_first_save_that_does_not_load_here_is_reported_with_its_reason(tmp_path, monkeypatch):
    """Seed 1 was killed between its step-0 checkpoint and its first progress.json; on a machine
    that cannot load it in the run's mode the refusal says why, not only that the curve is missing."""
    bf16 = {"precision": "bf16", "sampler_workers": 2}
    seed_1 = Layout(tmp_path).seed_dir("linear", ENV, 1)
    with killed_at_first_progress(monkeypatch, seed_1 / PROGRESS_FILE), pytest.raises(KeyboardInterrupt):
        run(spec(tmp_path), _KeepingModeSource(bf16))
    assert (seed_1 / "checkpoint").is_dir() and not (seed_1 / PROGRESS_FILE).exists()
    report = run(spec(tmp_path, resume=True), _NoBf16Source({"precision": "fp32", "sampler_workers": 2}))
    assert [f.seed for f in report.failures] == [1] and not report.entries
    error = report.failures[0].error
    assert f"has a checkpoint but no {PROGRESS_FILE}" in error and "\n" not in error
    assert "the checkpoint does not load here (ValueError: this run's seeds trained in precision 'bf16'" in error
    assert (seed_1 / "checkpoint").is_dir() and not (seed_1 / PROGRESS_FILE).exists()  # nothing lost
    # on a machine that can, the seed goes on from its step-0 checkpoint
    assert run(spec(tmp_path, resume=True), _KeepingModeSource(bf16)).ok
