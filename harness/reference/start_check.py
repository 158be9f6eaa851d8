"""The paired check of the walks' start state: tables and figures from the harness's own entries.

Each run is one ``python -m agents.evaluate`` result entry (SAC at the paper's configuration,
seed 0), all of one env and one budget, differing in the start (``--env-set start=stand``
against the default stride start) or in the discount and soft-update rate the official DynSyn
code ran (``--set gamma=0.99 --set tau=0.005``). The entries are copied byte for byte into
the ``--out`` folder's ``results/`` and the report is written from those copies::

    python -m harness.reference.start_check --out docs/results/start_check \\
        --run "stride=RUNS/stride/results/sac__LegsWalk.yaml" \\
        --run "stand=RUNS/stand/results/sac__LegsWalk.yaml" ...

In the ``--out`` folder it writes ``summary.md`` (per env: every evaluation point's return,
forward velocity, distance and fall rate of each run) and a figure per env, named after it
(return and forward velocity against steps). Every number is read from the entries; none is
typed in.
"""
from __future__ import annotations

import argparse
import shutil
import sys
from collections.abc import Sequence
from pathlib import Path

from musclebench import registry
from musclebench.leaderboard import load_yaml

METRICS = ("forward_velocity", "distance", "fall_rate")
# The runs of the check, as they were started (label, env, options beyond the shared ones).
COMMANDS = (
    ("stride", "musclebench/LegsWalk-v0", ""),
    ("stand", "musclebench/LegsWalk-v0", "--env-set start=stand"),
    ("stride", "musclebench/MyoLegsWalk-v0", ""),
    ("stand", "musclebench/MyoLegsWalk-v0", "--env-set start=stand"),
    ("official", "musclebench/MyoLegsWalk-v0", "--set gamma=0.99 --set tau=0.005"),
)


def _settings(entry: dict) -> str:
    start = (entry.get("env_config") or {}).get("start", "?")
    config = entry.get("agent_config") or {}
    return f"start={start}, gamma={config.get('gamma')}, tau={config.get('tau')}"


def _mean(values: Sequence[float]) -> float:
    return sum(values) / len(values)


def rows(entry: dict) -> list[tuple[int, float, float, float, float]]:
    """(step, return, forward velocity, distance, fall rate) per evaluation point, means over episodes."""
    out = []
    for point in entry["curve"]:
        metrics = point.get("metrics") or {}
        values = [_mean(metrics[m]) if metrics.get(m) else float("nan") for m in METRICS]
        out.append((int(point["step"]), float(point["mean"]), *values))
    return out


def summary(runs: dict[str, dict]) -> str:
    by_env: dict[str, list[tuple[str, dict]]] = {}
    for label, entry in runs.items():
        by_env.setdefault(entry["env"], []).append((label, entry))
    lines = ["# The walks' start state: a paired check", "",
             "Commands (from a worktree at the entries' commit; RUNS a folder of one's own):", "",
             "```",
             *[f"python -m agents.evaluate sac --env {env} --steps 500000 --seeds 1 --n-envs 0 --eval-every 50000 "
               f"--eval-episodes 5 --out RUNS/{label} {extra}".rstrip()
               for label, env, extra in COMMANDS],
             "```", "",
             "Written by `python -m harness.reference.start_check` from the entries in `results/`; SAC at the paper's",
             "configuration (Tables A.3/A.4: 80 envs, 4 gradient steps per vectorized step), seed 0.",
             "Return, forward velocity (m/s), distance (m) and fall rate are means over each point's",
             "evaluation episodes.", ""]
    for env_id, labelled in by_env.items():
        name = registry.get(env_id).paper_name
        lines += [f"## {name}", ""]
        for label, entry in labelled:
            lines.append(f"- `{label}`: {_settings(entry)}; commit {entry['git_commit'][:12]}, "
                         f"{entry['steps']:,} steps, {entry['protocol'].get('eval_episodes', '?')} evaluation "
                         f"episodes per point, {entry['steps_per_second']:.0f} steps/s over "
                         f"{entry['wall_seconds'] / 3600:.2f} h on {entry['hardware'].get('cpu', '?')} "
                         f"({entry['hardware'].get('logical_cores', '?')} cores, shared with other work)")
        lines.append("")
        header = "| step | " + " | ".join(f"{label}: return, m/s, m, fall" for label, _ in labelled) + " |"
        lines += [header, "|---|" + "---|" * len(labelled)]
        tables = [rows(entry) for _, entry in labelled]
        for i, (step, *_rest) in enumerate(tables[0]):
            cells = []
            for table in tables:
                if i < len(table) and table[i][0] == step:
                    _, ret, vel, dist, fall = table[i]
                    cells.append(f"{ret:.1f}, {vel:.2f}, {dist:.2f}, {fall:.1f}")
                else:
                    cells.append("-")
            lines.append(f"| {step:,} | " + " | ".join(cells) + " |")
        lines += ["", f"![{name}]({registry.get(env_id).name}.png)", ""]
    return "\n".join(lines)


def figures(runs: dict[str, dict], out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    by_env: dict[str, list[tuple[str, dict]]] = {}
    for label, entry in runs.items():
        by_env.setdefault(entry["env"], []).append((label, entry))
    written = []
    for env_id, labelled in by_env.items():
        figure, (left, right) = plt.subplots(1, 2, figsize=(10, 3.6))
        for label, entry in labelled:
            table = rows(entry)
            steps = [r[0] for r in table]
            left.plot(steps, [r[1] for r in table], marker="o", label=label)
            right.plot(steps, [r[2] for r in table], marker="o", label=label)
        left.set(xlabel="env steps", ylabel="return (mean over episodes)", title=registry.get(env_id).paper_name)
        right.set(xlabel="env steps", ylabel="forward velocity (m/s)", title="SAC, seed 0")
        target = (labelled[0][1].get("env_config") or {}).get("target_forward_velocity")
        if target is not None:
            right.axhline(float(target), color="grey", linewidth=0.8, linestyle="--", label="target")
        left.legend(fontsize=8)
        figure.tight_layout()
        path = out / f"{registry.get(env_id).name}.png"
        figure.savefig(path, dpi=110)
        plt.close(figure)
        written.append(path)
    return written


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m harness.reference.start_check", description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--run", action="append", required=True, metavar="LABEL=ENTRY.yaml")
    args = parser.parse_args(argv)
    (args.out / "results").mkdir(parents=True, exist_ok=True)
    runs = {}
    for text in args.run:
        label, sep, path = text.partition("=")
        if not sep or not Path(path).is_file():
            print(f"error: --run expects LABEL=ENTRY.yaml of an existing entry, got {text!r}", file=sys.stderr)
            return 2
        entry = load_yaml(Path(path))
        kept = args.out / "results" / f"{label}__{registry.get(entry['env']).name}.yaml"
        if Path(path).resolve() != kept.resolve():
            shutil.copyfile(path, kept)
        runs[f"{label}/{registry.get(entry['env']).name}"] = load_yaml(kept)
    (args.out / "summary.md").write_text(summary(runs) + "\n")
    for path in figures(runs, args.out):
        print(f"wrote {path}")
    print(f"wrote {args.out / 'summary.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
