"""Does bf16 change learning? Per-seed curves of two harness runs that differ only in ``precision``.

Run the same agent, env, budget and seeds through the harness twice, with ``--set precision=fp32``
and ``--set precision=bf16``, into two out folders; then

    python benchmarks/compare_precision.py --fp32 OUT_FP32 --bf16 OUT_BF16 --agent sac \\
        --env musclebench/MyoHandReorient100-v0

reads each seed's curve from ``runs/<agent>/<Env>/seed_<k>/progress.json`` (the mean of its
evaluation episodes at every point), and writes a figure (mean +- SD over seeds, each seed
thin) and a table to ``docs/figures/training/``. The verdict: the two precisions are
*indistinguishable within the seeds' SD* when, at every evaluation point after step 0, the
difference of the two means is at most the larger of the two SDs.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
OUT = REPO / "docs" / "figures" / "training"


def seed_curves(out: Path, agent: str, env_name: str) -> tuple[np.ndarray, np.ndarray, dict]:
    """(steps, scores[seed, point], facts) from the seeds' progress files."""
    run_dir = out / "runs" / agent / env_name
    files = sorted(run_dir.glob("seed_*/progress.json"), key=lambda p: int(p.parent.name.split("_")[1]))
    if not files:
        raise SystemExit(f"no seed_*/progress.json under {run_dir}")
    steps, scores, rates, precisions = None, [], [], set()
    for path in files:
        progress = json.loads(path.read_text())
        curve_steps = [int(p["step"]) for p in progress["curve"]]
        if steps is None:
            steps = curve_steps
        elif curve_steps != steps:
            raise SystemExit(f"{path}: evaluation steps {curve_steps} differ from the first seed's {steps}")
        scores.append([float(np.mean(p["returns"])) for p in progress["curve"]])
        if progress.get("train_seconds"):
            rates.append(progress["trained_steps"] / progress["train_seconds"])
        precisions.add((progress.get("training") or {}).get("precision"))
    facts = {"seeds": len(files), "steps_per_second": float(np.mean(rates)) if rates else None,
             "precision": sorted(map(str, precisions)), "cpu": json.loads(files[0].read_text())["hardware"].get("cpu")}
    return np.array(steps), np.array(scores), facts


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fp32", type=Path, required=True, help="harness out folder of the fp32 run")
    parser.add_argument("--bf16", type=Path, required=True, help="harness out folder of the bf16 run")
    parser.add_argument("--agent", default="sac")
    parser.add_argument("--env", default="musclebench/MyoHandReorient100-v0")
    args = parser.parse_args()
    from musclebench import registry

    env_name = registry.get(args.env).name
    runs = {"fp32": seed_curves(args.fp32, args.agent, env_name), "bf16": seed_curves(args.bf16, args.agent, env_name)}
    steps = runs["fp32"][0]
    if not np.array_equal(steps, runs["bf16"][0]):
        raise SystemExit("the two runs were evaluated at different steps")
    stats = {name: (scores.mean(axis=0), scores.std(axis=0)) for name, (_, scores, _) in runs.items()}
    diff = np.abs(stats["fp32"][0] - stats["bf16"][0])
    allowed = np.maximum(stats["fp32"][1], stats["bf16"][1])
    later = steps > 0
    indistinguishable = bool(np.all(diff[later] <= allowed[later]))

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for name, color in (("fp32", "tab:blue"), ("bf16", "tab:orange")):
        _, scores, facts = runs[name]
        mean, std = stats[name]
        for seed_scores in scores:
            ax.plot(steps, seed_scores, color=color, alpha=0.3, linewidth=0.8)
        ax.plot(steps, mean, color=color, linewidth=2, label=f"{name} (mean of {facts['seeds']} seeds)")
        ax.fill_between(steps, mean - std, mean + std, color=color, alpha=0.2, label=f"{name} ± SD over seeds")
    ax.set_xlabel("environment steps")
    ax.set_ylabel("evaluation return (deterministic policy)")
    ax.set_title(f"{args.agent} on {env_name}: fp32 vs bf16 (thin: single seeds)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    OUT.mkdir(parents=True, exist_ok=True)
    figure = OUT / f"precision_{args.agent}_{env_name}.png"
    fig.savefig(figure, dpi=110)

    lines = [f"# fp32 vs bf16: {args.agent} on {args.env}", "",
             "Written by `benchmarks/compare_precision.py` from two harness runs that differ only in",
             "`precision`. Per evaluation point: mean ± SD over seeds of each seed's mean evaluation return.", "",
             "| step | fp32 | bf16 | abs(difference) | larger SD |", "|---|---|---|---|---|"]
    for i, step in enumerate(steps):
        lines.append(f"| {step} | {stats['fp32'][0][i]:.1f} ± {stats['fp32'][1][i]:.1f} "
                     f"| {stats['bf16'][0][i]:.1f} ± {stats['bf16'][1][i]:.1f} | {diff[i]:.1f} | {allowed[i]:.1f} |")
    lines += ["", "| run | seeds | precision in use | training steps/s | CPU |", "|---|---|---|---|---|"]
    for name, (_, _, facts) in runs.items():
        rate = "" if facts["steps_per_second"] is None else f"{facts['steps_per_second']:.0f}"
        lines.append(f"| {name} | {facts['seeds']} | {', '.join(facts['precision'])} | {rate} | {facts['cpu']} |")
    verdict = ("indistinguishable within the seeds' SD at every evaluation point" if indistinguishable else
               "NOT indistinguishable: at some evaluation point the means differ by more than the larger SD")
    lines += ["", f"Verdict: {verdict}.", "", f"![fp32 vs bf16]({figure.name})", ""]
    table = OUT / f"precision_{args.agent}_{env_name}.md"
    table.write_text("\n".join(lines))
    print("\n".join(lines))
    print(f"wrote {figure} and {table}")


if __name__ == "__main__":
    main()
