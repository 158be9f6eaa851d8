"""Figures and tables of reference results, quoted from the harness's result files.

    python -m harness.reference.report OUT [OUT ...] --markdown TABLES_MD --figures FIGURE_DIR

Reads every ``OUT/results/<agent>__<Env>.yaml`` (result entries of ``python -m agents.evaluate``,
e.g. of ``python -m harness.reference.set``) and writes, per env:

* one figure with every agent's curve, mean ± SD over seeds (the band); an agent with a play
  phase (SAR, ``protocol.play_steps``) starts at the end of it, as in the paper's Figure 6;
* one figure of the task metrics the entries record at each evaluation point (a walk's distance,
  fall rate and velocity; a manipulation's success and errors), the same way: whether the
  policies do the task as they train, beside how much return they earn;
* where FIGURE_DIR holds the rollout GIFs of ``harness.reference.best_seed``
  (``<agent>__<Env>.gif``), one sheet of frames of each agent's best-seed episode, side by side
  (:mod:`harness.reference.figures`): what the final policies do;
* one table: final return (mean ± SD over seeds), the task metrics of the final evaluation
  (mean ± SD over seeds), the area under the curve and the steps each agent needs to reach
  SAC's final return.

Area under the curve: the trapezoidal integral of the mean return over the plotted curve,
divided by its step range, i.e. the mean return over training (the unit of a return).
Steps to SAC's final return: the first evaluation step of the plotted mean curve at or above
SAC's final mean return ("not reached" otherwise; "–" without a SAC entry for the env).

Where an OUT also holds ``reward_breakdown/<agent>__<Env>.json`` (``harness.reference.breakdown``,
which plays the best seed's final policy on the entry's evaluation seeds), a second table per
env gives each agent's reward per step by term over those episodes, with the episode length:
what each return is made of. A breakdown that does not reproduce its entry (another entry's
commit, another seed's return) is refused.

Above the envs' tables, for a reader who wants a choice, one table of every env: the agent with
the highest final return, the runner-up and whether every seed of the first ends above every seed
of the second (with three seeds against three, the only order a rank test at the 5 % level
accepts), the first's task metrics, the hardware and the wall time a seed took (the entry's
``wall_seconds``, summed over its seeds and sessions, over its seeds); then the paper's claim
(Section 6.1, "Efficient Learning", Figure 6) asked of each env: DynSyn's rank in final return and in area under the
curve among the agents given, and the steps DynSyn and SAC each need to reach SAC's final
return. With ``--set-plan`` an env of the reference set (``harness.reference.runs.REFERENCE_SET``)
also names the agents still to come.

Every number also goes to ``--json`` (default: beside the markdown: ``{"envs": {env: rows},
"choice": rows}``) with the file it is quoted from, so that a page quoting the tables can be
checked against it.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from harness.reference.figures import (
    RolloutSheetError,
    plot_reward_per_step,
    plot_rollout_sheet,
    plot_task_metric_curves,
)
from musclebench import registry
from musclebench.leaderboard import (
    METRIC_LABELS,
    entry_series,
    load_yaml,
    plot_learning_curves,
    validate_entry,
)
from musclebench.fileio import write_text_atomic  # noqa: E402

AGENT_ORDER = ("dynsyn", "sac", "sar", "deprl")


class ReportError(Exception):
    pass


def breakdowns(out_dirs: Sequence[Path], results: Mapping[str, list[tuple[Path, Mapping[str, Any]]]]
               ) -> dict[tuple[str, str], dict[str, Any]]:
    """(env id, agent) -> its reward breakdown record, each checked against the result it explains."""
    entries = {(env, entry["agent"]): entry for env, rows in results.items() for _, entry in rows}
    found: dict[tuple[str, str], dict[str, Any]] = {}
    for out in out_dirs:
        for path in sorted((Path(out) / "reward_breakdown").glob("*__*.json")):
            try:
                record = json.loads(path.read_text())
                key = (registry.get(record["env"]).id, record["agent"])
                entry = entries.get(key)
                problem = None
                if entry is None:
                    problem = "explains no result given"
                elif record["entry_commit"] != entry["git_commit"] or not record["matches_entry"]:
                    problem = f"is not of the result's entry (commit {entry['git_commit'][:10]})"
                elif not math.isclose(record["mean_return"], entry["final_returns"][list(entry["seeds"]).index(record["seed"])],
                                      rel_tol=1e-9, abs_tol=1e-9):
                    problem = f"does not give seed {record['seed']}'s final return of the entry"
            except (OSError, ValueError, KeyError, TypeError, registry.UnknownEnvironmentError) as exc:
                raise ReportError(f"{path} is not a reward breakdown: {type(exc).__name__}: {exc}") from None
            if problem:
                raise ReportError(f"{path} {problem}; run python -m harness.reference.breakdown again")
            found[key] = record
    return found


def collect(out_dirs: Sequence[Path]) -> dict[str, list[tuple[Path, dict[str, Any]]]]:
    """env id -> [(result file, entry)], agents in AGENT_ORDER; one entry per (env, agent)."""
    by_env: dict[str, dict[str, tuple[Path, dict[str, Any]]]] = {}
    for out in out_dirs:
        paths = sorted((Path(out) / "results").glob("*__*.yaml"))
        if not paths:
            raise ReportError(f"{out} holds no result entries (results/<agent>__<Env>.yaml); give a harness --out folder")
        for path in paths:
            entry = load_yaml(path)
            problems = validate_entry(entry, path=str(path))
            if problems:
                raise ReportError(str(problems[0]))
            env_id = registry.get(entry["env"]).id
            agents = by_env.setdefault(env_id, {})
            if entry["agent"] in agents:
                raise ReportError(f"two results of {entry['agent']} on {env_id}: {agents[entry['agent']][0]} and {path}; "
                                  "give each (env, agent) once")
            agents[entry["agent"]] = (path, entry)
    order = {a: i for i, a in enumerate(AGENT_ORDER)}
    return {env: [agents[a] for a in sorted(agents, key=lambda a: (order.get(a, len(order)), a))]
            for env, agents in by_env.items()}


def area_under_curve(steps: Sequence[float], values: Sequence[float]) -> float:
    """Trapezoidal integral divided by the step range (the value itself for a single point)."""
    if len(steps) < 2 or steps[-1] == steps[0]:
        return float(values[-1])
    area = sum((steps[i + 1] - steps[i]) * (values[i + 1] + values[i]) / 2 for i in range(len(steps) - 1))
    return float(area / (steps[-1] - steps[0]))


def steps_to_reach(steps: Sequence[int], values: Sequence[float], target: float) -> int | None:
    return next((int(s) for s, v in zip(steps, values) if v >= target), None)


def summarize(env_id: str, results: Sequence[tuple[Path, Mapping[str, Any]]],
              explained: Mapping[tuple[str, str], Mapping[str, Any]] | None = None) -> list[dict[str, Any]]:
    """One row per agent, every value quoted from (or computed from) its result file, and from
    its reward breakdown where ``explained`` has one."""
    sac = next((entry for _, entry in results if entry["agent"] == "sac"), None)
    target = float(sac["mean"]) if sac is not None else None
    rows = []
    for path, entry in results:
        series = entry_series(entry)
        rows.append({
            "env": env_id,
            "agent": entry["agent"],
            "source": str(path),
            "git_commit": entry["git_commit"],
            "steps": int(entry["steps"]),
            "seeds": list(entry["seeds"]),
            "play_steps": int((entry["protocol"] or {}).get("play_steps") or 0),
            "curve_start": int(series["steps"][0]),
            "final_mean": float(entry["mean"]),
            "final_std": float(entry["std"]),
            "final_per_seed": list(entry["final_returns"]),
            "task_metrics": {k: dict(v) for k, v in (entry.get("task_metrics") or {}).items()},
            "auc": area_under_curve(series["steps"], series["mean"]),
            "sac_final_mean": target,
            "steps_to_sac_final": None if target is None else steps_to_reach(series["steps"], series["mean"], target),
            "wall_seconds": float(entry.get("wall_seconds") or 0.0),
            "hardware": {k: (entry.get("hardware") or {}).get(k) for k in ("cpu", "logical_cores", "gpu")},
        })
        record = (explained or {}).get((env_id, entry["agent"]))
        if record is not None:
            steps = sum(e["length"] for e in record["episodes"])
            rows[-1]["breakdown"] = {
                "seed": int(record["seed"]),
                "episodes": len(record["episodes"]),
                "mean_length": float(record["mean_length"]),
                "per_step": {name: float(t["per_step"]) for name, t in record["terms"].items()},
                "return_per_step": sum(e["return"] for e in record["episodes"]) / steps,
            }
    return rows


def _planned_agents(env_id: str) -> list[str]:
    from harness.reference.runs import REFERENCE_SET

    return [run.agent for run in REFERENCE_SET if run.env == env_id]


def _env_order(env_ids: Sequence[str]) -> list[str]:
    """The reference set's envs in its order, then any other in the given order."""
    from harness.reference.runs import REFERENCE_SET

    planned = list(dict.fromkeys(run.env for run in REFERENCE_SET))
    return sorted(env_ids, key=lambda e: (planned.index(e) if e in planned else len(planned), list(env_ids).index(e)))


def _rank(rows: Sequence[Mapping[str, Any]], agent: str, key: str) -> int:
    """1 + the number of agents strictly above ``agent`` in ``key`` (ties share a rank)."""
    mine = next(r[key] for r in rows if r["agent"] == agent)
    return 1 + sum(1 for r in rows if r[key] > mine)


def choice(tables: Mapping[str, Sequence[Mapping[str, Any]]], plan: bool = False) -> list[dict[str, Any]]:
    """One row per env: which agent ends highest, by how much over the seeds, what its policies
    do (task metrics), on what hardware and in what wall time a seed; and DynSyn against the
    paper's claim. Every value is one of the env's table rows' or computed from them."""
    out = []
    for env_id in _env_order(list(tables)):
        rows = list(tables[env_id])
        ranked = sorted(rows, key=lambda r: (-r["final_mean"], r["agent"]))
        best = ranked[0]
        second = ranked[1] if len(ranked) > 1 else None
        present = [r["agent"] for r in rows]
        row: dict[str, Any] = {
            "env": env_id,
            "task": registry.get(env_id).paper_name,
            "steps": sorted({r["steps"] for r in rows}),
            "agents": present,
            "to_come": [a for a in _planned_agents(env_id) if a not in present] if plan else [],
            "best": {k: best[k] for k in ("agent", "final_mean", "final_std", "task_metrics", "hardware")},
            "best_wall_hours_per_seed": best["wall_seconds"] / len(best["seeds"]) / 3600.0,
            "runner_up": None if second is None else {k: second[k] for k in ("agent", "final_mean", "final_std")},
            # every seed of the best above every seed of the runner-up: with 3 against 3 seeds the
            # one order a one-sided Mann-Whitney test at p = 0.05 accepts
            "apart": None if second is None else min(best["final_per_seed"]) > max(second["final_per_seed"]),
            "dynsyn": None,
        }
        dynsyn = next((r for r in rows if r["agent"] == "dynsyn"), None)
        sac = next((r for r in rows if r["agent"] == "sac"), None)
        if dynsyn is not None and len(rows) > 1:
            row["dynsyn"] = {
                "final_rank": _rank(rows, "dynsyn", "final_mean"),
                "auc_rank": _rank(rows, "dynsyn", "auc"),
                "of": len(rows),
                "steps_to_sac_final": dynsyn["steps_to_sac_final"],
                "sac_steps_to_sac_final": None if sac is None else sac["steps_to_sac_final"],
            }
        out.append(row)
    return out


def _metrics_text(metrics: Mapping[str, Mapping[str, float]]) -> str:
    names = [n for n in METRIC_LABELS if n in metrics] + sorted(n for n in metrics if n not in METRIC_LABELS)
    return ", ".join(f"{METRIC_LABELS.get(n, n)} {metrics[n]['mean']:.2f} ± {metrics[n]['std']:.2f}" for n in names) or "–"


def _hardware_text(hardware: Mapping[str, Any]) -> str:
    text = str(hardware.get("cpu") or "unknown CPU")
    if hardware.get("logical_cores"):
        text += f", {hardware['logical_cores']} cores"
    return text + (f", {hardware['gpu']}" if hardware.get("gpu") else ", no GPU")


def choice_markdown(rows: Sequence[Mapping[str, Any]]) -> list[str]:
    if not rows:
        return []
    lines = ["## Which agent, for which task", "",
             "The highest final return at each env's budget (mean ± SD over seeds), the runner-up, whether every "
             "seed of the first ends above every seed of the second, what the first's final policies do, and the "
             "hardware and wall time a seed of it took (training and evaluations):", "",
             "| task | steps per seed | agents | highest final return | runner-up | every seed above | "
             "its task metrics | hardware | wall time per seed |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        agents = ", ".join(r["agents"]) + (f" ({', '.join(r['to_come'])} to come)" if r["to_come"] else "")
        best, second = r["best"], r["runner_up"]
        cells = [r["task"], " / ".join(f"{s:,}" for s in r["steps"]), agents,
                 f"{best['agent']}: {best['final_mean']:.2f} ± {best['final_std']:.2f}",
                 "–" if second is None else f"{second['agent']}: {second['final_mean']:.2f} ± {second['final_std']:.2f}",
                 "–" if r["apart"] is None else ("yes" if r["apart"] else "no"),
                 _metrics_text(best["task_metrics"]), _hardware_text(best["hardware"]),
                 f"{r['best_wall_hours_per_seed']:.2f} h"]
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", "The paper's claim (Section 6.1, Figure 6: DynSyn reaches higher returns in fewer steps), asked of "
              "each env with DynSyn and another agent:", "",
              "| task | agents | DynSyn's rank in final return | DynSyn's rank in area under curve | "
              "steps to SAC's final return: dynsyn | and sac |", "|---|---|---|---|---|---|"]
    asked = [r for r in rows if r["dynsyn"] is not None]
    for r in asked:
        d = r["dynsyn"]
        cells = [r["task"], ", ".join(r["agents"]), f"{d['final_rank']} of {d['of']}", f"{d['auc_rank']} of {d['of']}",
                 _fmt_steps(d["steps_to_sac_final"], "sac" in r["agents"]),
                 _fmt_steps(d["sac_steps_to_sac_final"], "sac" in r["agents"])]
        lines.append("| " + " | ".join(cells) + " |")
    if not asked:
        lines.append("| – | no env has DynSyn beside another agent yet | – | – | – | – |")
    return lines + [""]


def _fmt_steps(value: int | None, has_target: bool) -> str:
    if not has_target:
        return "–"
    return "not reached" if value is None else f"{value:,}"


def markdown(tables: Mapping[str, list[dict[str, Any]]], figures: Mapping[str, Path], relative_to: Path,
             term_figures: Mapping[str, Path] | None = None, chosen: Sequence[Mapping[str, Any]] = (),
             metric_figures: Mapping[str, Path] | None = None,
             rollout_figures: Mapping[str, Path] | None = None) -> str:
    lines = choice_markdown(chosen)
    for env_id, rows in tables.items():
        entry = registry.get(env_id)
        lines += [f"## {entry.paper_name} (`{env_id}`)", ""]
        figure = os.path.relpath(figures[env_id], relative_to).replace(os.sep, "/")
        lines += [f"![{entry.paper_name}: mean ± SD over seeds]({figure})", ""]
        if metric_figures and env_id in metric_figures:
            figure = os.path.relpath(metric_figures[env_id], relative_to).replace(os.sep, "/")
            lines += [f"![{entry.paper_name}: task metrics over training, mean ± SD over seeds]({figure})", ""]
        if rollout_figures and env_id in rollout_figures:
            figure = os.path.relpath(rollout_figures[env_id], relative_to).replace(os.sep, "/")
            lines += [f"![{entry.paper_name}: each agent's best seed, frames of its final policy's episode]({figure})", ""]
        names = [n for n in METRIC_LABELS if any(n in r["task_metrics"] for r in rows)]
        header = ["agent", "steps per seed", "seeds", "final return"] + [METRIC_LABELS[n] for n in names] + [
            "area under curve (mean return)", "steps to SAC's final return"]
        lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        for r in rows:
            agent = r["agent"] + (f" (play {r['play_steps']:,})" if r["play_steps"] else "")
            cells = [agent, f"{r['steps']:,}", str(len(r["seeds"])), f"{r['final_mean']:.2f} ± {r['final_std']:.2f}"]
            for n in names:
                m = r["task_metrics"].get(n)
                cells.append(f"{m['mean']:.2f} ± {m['std']:.2f}" if m else "–")
            cells += [f"{r['auc']:.2f}", _fmt_steps(r["steps_to_sac_final"], r["sac_final_mean"] is not None)]
            lines.append("| " + " | ".join(cells) + " |")
        lines += ["", "Quoted from: " + ", ".join(f"`{Path(r['source']).name}` ({r['git_commit'][:10]})" for r in rows), ""]
        explained = [r for r in rows if "breakdown" in r]
        if explained:
            terms = list(explained[0]["breakdown"]["per_step"])
            lines += ["Reward per step by term, over the final evaluation episodes of each agent's best seed "
                      "(`reward_breakdown/<agent>__<Env>.md`):", ""]
            header = ["agent", "seed", "episode length"] + terms + ["return per step"]
            lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
            for r in explained:
                b = r["breakdown"]
                cells = [r["agent"], str(b["seed"]), f"{b['mean_length']:.1f}"]
                cells += [f"{b['per_step'].get(t, 0.0):.3f}" for t in terms] + [f"{b['return_per_step']:.3f}"]
                lines.append("| " + " | ".join(cells) + " |")
            lines.append("")
            if term_figures and env_id in term_figures:
                figure = os.path.relpath(term_figures[env_id], relative_to).replace(os.sep, "/")
                lines += [f"![{entry.paper_name}: reward per step by term]({figure})", ""]
    return "\n".join(lines).rstrip() + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m harness.reference.report", description=__doc__.split("\n\n")[0])
    parser.add_argument("outs", nargs="+", type=Path, help="harness out folders (each with results/)")
    parser.add_argument("--markdown", type=Path, required=True, help="the tables and figure links, as Markdown")
    parser.add_argument("--figures", type=Path, required=True, help="folder of the figures, one <Env>.png per env")
    parser.add_argument("--json", type=Path, default=None, help="every number with its source (default: beside --markdown)")
    parser.add_argument("--set-plan", action="store_true",
                        help="name the agents of the reference set's plan (harness.reference.runs) still to come per env")
    args = parser.parse_args(argv)
    try:
        results = collect(args.outs)
    except (ReportError, registry.UnknownEnvironmentError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    try:
        explained = breakdowns(args.outs, results)
    except ReportError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    tables, figures, metric_figures, rollout_figures = {}, {}, {}, {}
    for env_id, env_results in results.items():
        tables[env_id] = summarize(env_id, env_results, explained)
        entry = registry.get(env_id)
        series = []
        for _, result in env_results:
            label = f"{result['agent']} ({len(result['seeds'])} seeds)"
            if (result["protocol"] or {}).get("play_steps"):
                label += ", from the end of its play phase"
            series.append(entry_series(result, label))
        figures[env_id] = plot_learning_curves(series, args.figures / f"{entry.name}.png",
                                               title=f"{entry.paper_name}\nmean ± SD over seeds (band)")
        metrics_figure = plot_task_metric_curves(env_results, args.figures / f"{entry.name}_task_metrics.png",
                                                 f"{entry.paper_name}: task metrics over training")
        if metrics_figure is not None:
            metric_figures[env_id] = metrics_figure
        gifs = [(result["agent"], args.figures / f"{result['agent']}__{entry.name}.gif") for _, result in env_results]
        try:
            sheet = plot_rollout_sheet(gifs, args.figures / f"{entry.name}_rollouts.png",
                                       f"{entry.paper_name}: each agent's best seed, its final policy")
        except RolloutSheetError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
        if sheet is not None:
            rollout_figures[env_id] = sheet
    term_figures = {}
    for env_id, rows in tables.items():
        if any("breakdown" in r for r in rows):
            entry = registry.get(env_id)
            term_figures[env_id] = plot_reward_per_step(rows, args.figures / f"{entry.name}_reward_per_step.png",
                                                        f"{entry.paper_name}: what the return is made of")
    chosen = choice(tables, plan=args.set_plan)
    write_text_atomic(args.markdown, markdown(tables, figures, args.markdown.parent, term_figures, chosen,
                                              metric_figures, rollout_figures))
    json_path = args.json or args.markdown.with_suffix(".json")
    write_text_atomic(json_path, json.dumps({"envs": {env: rows for env, rows in tables.items()}, "choice": chosen},
                                            indent=1) + "\n")
    count = len(figures) + len(metric_figures) + len(term_figures) + len(rollout_figures)
    print(f"wrote {args.markdown}, {json_path} and {count} figure(s) "
          f"in {args.figures}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
