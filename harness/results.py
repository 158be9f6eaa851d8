"""From per-seed records to the result entry, the curve CSV and the figure."""
from __future__ import annotations

import csv
import datetime as _dt
import functools
import io
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

import musclebench
from musclebench import registry
from musclebench.leaderboard import (
    SCHEMA_VERSION,
    ValidationError,
    entry_label,
    entry_series,
    load_yaml,
    plot_learning_curves,
    validate_entry,
    write_yaml_atomic,
)
from musclebench.envs.base import config_sha256
from musclebench.fileio import write_text_atomic

from harness.machine import code_identity, git_state, other_code
from harness.protocol import point_score, seed_final_return
from harness.sources import AgentSource
from harness.spec import DEFAULTS, Layout, ResolvedConfig, RunSpec

@functools.cache
def model_provenance(env_id: str) -> dict[str, Any]:
    """Checksums of what the environment is built from (see docs/harness.md).

    * ``env_model_sha256`` (added by :func:`build_entry` from the seeds' evaluation envs): sha256
      of the compiled model of ``gymnasium.make(env_id)`` saved as MJB bytes
      (``mujoco.mj_saveModel``): the musculoskeletal model plus what the task adds (floor,
      terrain, targets). It depends on the MuJoCo version, recorded beside it.
    * ``env_config_sha256`` (added by :func:`build_entry`, beside the entry's ``env_config``, the
      seeds' ``musclebench.envs.base.task_config`` of their evaluation env, which must agree):
      ``config_sha256`` of that configuration, which ``validate`` recomputes.
    * the model's own: :func:`musclebench.registry.model_provenance` (its asset folders, their
      digests and verification status, or its myo-sim version and XML digest), declared in
      ``musclebench/models/provenance.py``.
    """
    return registry.model_provenance(env_id)


def build_entry(spec: RunSpec, env_id: str, records: Sequence[dict[str, Any]],
                resolved: ResolvedConfig) -> dict[str, Any]:
    """The leaderboard entry of one (agent, env) from its seeds' records, in seed order;
    ``resolved``: what the agent source made of the run's overrides (its ``variant`` label)."""
    finals = [seed_final_return(r) for r in records]
    n_points = min(len(r["curve"]) for r in records)
    steps_of = [[int(p["step"]) for p in r["curve"][:n_points]] for r in records]
    if any(s != steps_of[0] for s in steps_of):
        raise RuntimeError(f"seeds of {spec.agent} on {env_id} were evaluated at different steps: "
                           + "; ".join(f"seed {r['seed']}: {s}" for r, s in zip(records, steps_of)))
    curve = []
    for i in range(n_points):
        per_seed = [point_score(r["curve"][i]) for r in records]
        point = {"step": int(records[0]["curve"][i]["step"]),
                 "mean": float(np.mean(per_seed)), "std": float(np.std(per_seed)), "per_seed": per_seed}
        metrics = _point_metrics([r["curve"][i] for r in records])
        if metrics:
            point["metrics"] = metrics
        curve.append(point)
    throughput = [r["trained_steps"] / r["train_seconds"] for r in records if r["train_seconds"] > 0]
    hashes = {r["agent_config_hash"] for r in records}
    if len(hashes) != 1:
        raise RuntimeError(f"seeds of {spec.agent} on {env_id} ran with different configs: {sorted(hashes)}")
    model_hashes = {r["env_model_sha256"] for r in records}
    if len(model_hashes) != 1:
        raise RuntimeError(f"seeds of {spec.agent} on {env_id} ran on different compiled models: {sorted(model_hashes)}")
    unrecorded = [r["seed"] for r in records if not isinstance(r.get("env_config"), dict)]
    if unrecorded:  # a seed finished before the harness recorded the env configuration
        raise RuntimeError(f"seed(s) {unrecorded} of {spec.agent} on {env_id} hold no env configuration in their "
                           "progress.json (written by an earlier harness); run them again in another --out")
    env_config = records[0]["env_config"]
    config_hashes = {config_sha256(r["env_config"]) for r in records}
    if len(config_hashes) != 1:
        raise RuntimeError(f"seeds of {spec.agent} on {env_id} ran on different env configurations: "
                           + "; ".join(f"seed {r['seed']}: {config_sha256(r['env_config'])[:12]}" for r in records))
    commit, dirty = git_state()
    now = code_identity()
    for record in records:
        if (changed := other_code(record.get("code"), now)) is not None:
            raise RuntimeError(f"seed {record['seed']} of {spec.agent} on {env_id} was trained at {changed}: an entry "
                               "names the one commit that trained all its seeds; write it with that code")
    nodes = sorted({r["hardware"]["node"] for r in records})
    machine = dict(records[0]["hardware"])
    if len(nodes) > 1:
        machine["nodes"] = nodes
    # every CPU model a seed trained on, where a run went on on another kind of machine
    # (harness.protocol keeps the run's training mode there; the last bits of the arithmetic differ)
    cpus = sorted({str(cpu) for r in records for cpu in (r.get("cpus") or [r["hardware"].get("cpu")])})
    if len(cpus) > 1:
        machine["cpus"] = cpus
    entry = {
        "schema_version": SCHEMA_VERSION,
        "agent": spec.agent,
        **({"variant": resolved.variant} if resolved.variant else {}),
        "agent_config_hash": records[0]["agent_config_hash"],
        "agent_config": records[0]["agent_config"],
        "env": registry.get(env_id).id,
        "env_config": env_config,
        "musclebench_version": musclebench.__version__,
        "git_commit": commit,
        "git_dirty": dirty,
        "steps": int(spec.steps),
        "seeds": [int(r["seed"]) for r in records],
        "final_returns": finals,
        "mean": float(np.mean(finals)),
        "std": float(np.std(finals)),
        "curve": curve,
        "protocol": {
            "eval_every": spec.eval_every,
            "eval_episodes": spec.eval_episodes,
            "eval_seeds": spec.eval_seeds,
            "deterministic": True,
            "n_envs": records[0]["agent_config"].get("n_envs", spec.n_envs)
            if isinstance(records[0]["agent_config"], dict) else spec.n_envs,
            "backend": spec.backend,
            "trained_steps": [int(r["curve"][-1]["step"]) for r in records],
            **_play_steps(records),
            **_training_mode(records),
            **_resumes(records),
        },
        "steps_per_second": float(np.mean(throughput)) if throughput else 0.0,
        "wall_seconds": float(sum(r["wall_seconds"] for r in records)),
        "hardware": machine,
        "date": _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat(),
        "assets": {**model_provenance(env_id), "env_model_sha256": model_hashes.pop(),
                   "env_config_sha256": config_hashes.pop()},
    }
    final_metrics = _point_metrics([r["curve"][-1] for r in records])  # beside final_returns
    if final_metrics:
        entry["task_metrics"] = {name: {"mean": float(np.mean(values)), "std": float(np.std(values)),
                                        "per_seed": list(values)} for name, values in final_metrics.items()}
    if spec.notes:
        entry["notes"] = spec.notes
    problems = validate_entry(entry, path=str(Layout(spec.out).result(spec.agent, env_id)))
    if problems:  # the harness must never write what the leaderboard would refuse
        raise ValidationError(problems)
    return entry


def _point_metrics(points: Sequence[dict[str, Any]]) -> dict[str, list[float]]:
    """Each task metric every seed reports at one evaluation point, per seed (seed order)."""
    per_point = [p.get("metrics") or {} for p in points]
    names = [n for n in per_point[0] if all(n in m for m in per_point)]
    return {n: [float(m[n]) for m in per_point] for n in names}


def _play_steps(records: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """``{"play_steps": M}`` for an agent whose config has a play phase (SAR, Table A.3): the
    steps before its training phase, where its curve starts in the paper's figures."""
    config = records[0]["agent_config"]
    if isinstance(config, dict) and config.get("play_timesteps") is not None:
        return {"play_steps": int(config["play_timesteps"])}
    return {}


def _resumes(records: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """``{"resumed_at": [[steps], ...], "resumed_exactly": [[bools], ...]}``, one list per seed
    (seed order), when a seed continued from a checkpoint: its curve after such a step is an
    uninterrupted run's only where the agent put back the episodes in progress there
    (docs/harness.md, "Determinism"; a record from before this was kept counts as not). Absent
    when no seed's record names a resume."""
    resumed = [[int(step) for step in r.get("resumed_at", [])] for r in records]
    if not any(resumed):
        return {}
    exactly = []
    for record, steps in zip(records, resumed, strict=True):
        flags = record.get("resumed_exactly")
        flags = flags if isinstance(flags, list) and len(flags) == len(steps) else [False] * len(steps)
        exactly.append([flag is True for flag in flags])
    return {"resumed_at": resumed, "resumed_exactly": exactly}


def _training_mode(records: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """The seeds' precision / overlap / sampler workers (protocol.training_mode), which must agree."""
    modes = [r.get("training") or {} for r in records]
    if any(mode != modes[0] for mode in modes):
        raise RuntimeError(f"seeds trained in different modes: {modes}")
    return dict(modes[0])


def write_outputs(spec: RunSpec, env_id: str, records: Sequence[dict[str, Any]], source: AgentSource,
                  resolved: ResolvedConfig) -> dict[str, Any]:
    layout = Layout(spec.out)
    entry = build_entry(spec, env_id, records, resolved)
    write_yaml_atomic(layout.result(spec.agent, env_id), entry)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    seeds = [r["seed"] for r in records]
    writer.writerow(["step", "mean", "std", *(f"seed_{s}" for s in seeds)])
    for i, point in enumerate(entry["curve"]):
        writer.writerow([point["step"], repr(point["mean"]), repr(point["std"]),
                         *(repr(float(np.mean(r["curve"][i]["returns"]))) for r in records)])
    write_text_atomic(layout.curve_csv(spec.agent, env_id), buffer.getvalue())
    plot_out_folder(spec.out, env_id, source)
    return entry


BAND_LABEL = "mean ± SD over seeds (band)"


def run_kind(steps: int, budget: int | None) -> str | None:
    """"smoke run" (the harness's default budget), "short run" (below the paper's), or None."""
    if steps == DEFAULTS["steps"] and (budget is None or steps < budget):
        return "smoke run"
    if budget is not None and steps < budget:
        return "short run"
    return None


def figure_title(env_id: str, entries: Sequence[dict[str, Any]], source: AgentSource) -> str:
    """Task name; the longest entry's steps, against the paper's budget; what the band is."""
    title = registry.get(env_id).paper_name
    if entries:
        longest = max(entries, key=lambda e: int(e["steps"]))
        steps = int(longest["steps"])
        budget = source.paper_budget(str(longest["agent"]), env_id)  # of any agent in the folder
        kind = run_kind(steps, budget)
        length = f"{steps:,} of {budget:,} steps" if kind and budget else f"{steps:,} steps"
        title += "\n" + (f"{kind} · {length}" if kind else length)
    return f"{title}\n{BAND_LABEL}"


def plot_out_folder(out: Path, env_id: str, source: AgentSource) -> Path:
    """The figure of every agent whose result for ``env_id`` is in the out folder."""
    layout = Layout(out)
    name = Layout.env_name(env_id)
    series, entries = [], []
    for path in sorted((Path(out) / "results").glob(f"*__{name}.yaml")):
        entry = load_yaml(path)
        entries.append(entry)
        series.append(entry_series(entry, f"{entry_label(entry)} ({len(entry['seeds'])} seeds)"))
    return plot_learning_curves(series, layout.figure(env_id), title=figure_title(env_id, entries, source))
