"""What a finished result's return is made of: each reward term's share, from the best seed's final policy.

    python -m harness.reference.breakdown OUT AGENT ENV_ID [--seed S] [--to DIR]

Reads ``OUT/results/<agent>__<Env>.yaml`` (``harness.reference.best_seed`` is the one reader),
loads the final checkpoint of the seed with the highest final return (or ``--seed``), and plays
the deterministic episodes of the entry's own evaluation seeds, summing each reward term's
signed, weighted contribution (``info["reward_<term>"]``, through
``harness.protocol.evaluate_episodes``). Those sums add up to each episode's return, and the
episodes are the ones the harness scored at the end of training, so the mean return must equal
that seed's final return in the entry: the report says whether it does (it cannot when the env's
code changed since the entry's commit).

Writes ``<agent>__<Env>.json`` and ``.md`` into ``OUT/reward_breakdown/`` and, with ``--to``, into DIR
(``docs/results/reference/reward_breakdown`` for the reference set, quoted by docs/results.md). Per
term: its signed weight, its sum per episode (mean ± SD over the episodes, ddof=0), its mean per
step over all the episodes' steps, and its share of the summed return. Exit status 0, 2 for a
result that cannot be read, 1 when the episodes do not reproduce the entry's final return.
"""
from __future__ import annotations

import argparse
import datetime
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from harness.reference import best_seed as record_best_seed  # the one reader of a finished result


def term_table(env: Any) -> list[tuple[str, float]]:
    """(term, signed weight) of the env's reward, in its declared order."""
    return [(name, float(weight)) for name, weight, _ in env.unwrapped.reward_table()]


def summarize(episodes: list[dict[str, float]], returns: list[float], lengths: list[int],
              weights: list[tuple[str, float]]) -> dict[str, dict[str, float]]:
    """Per term: signed weight, sum per episode (mean, SD), mean per step, share of the summed return."""
    steps = int(sum(lengths))
    total = float(sum(returns))
    table = {}
    for name, weight in weights:
        sums = np.array([episode[name] for episode in episodes], dtype=float)
        table[name] = {
            "weight": weight,
            "per_episode_mean": float(sums.mean()),
            "per_episode_std": float(sums.std()),
            "per_step": float(sums.sum() / steps) if steps else 0.0,
            "share": float(sums.sum() / total) if total else math.nan,
        }
    return table


def report(out: Path, agent: str, env: str, seed: int | None = None) -> tuple[dict, str]:
    """(the JSON record, its Markdown page) of one seed's final policy."""
    from harness.protocol import evaluate_episodes
    from harness.results import git_state
    from harness.sources import RegistrySource
    from harness.spec import CHECKPOINT_DIR, Layout

    env_id, result, entry = record_best_seed.finished_result(out, agent, env)
    seeds = [int(s) for s in entry["seeds"]]
    if seed is None:
        seed, _ = record_best_seed.best_seed(entry)
        chosen = "the highest final return"
    elif seed not in seeds:
        raise record_best_seed.ResultError(f"seed {seed} is not in {result.name}, whose seeds are {seeds}")
    else:
        chosen = "--seed"
    entry_final = float(entry["final_returns"][seeds.index(seed)])
    eval_seeds = [int(s) for s in entry["protocol"]["eval_seeds"]]
    checkpoint = Layout(out).seed_dir(agent, env_id, seed) / CHECKPOINT_DIR
    if not checkpoint.is_dir():
        raise record_best_seed.ResultError(f"no checkpoint {checkpoint}: OUT lacks the run's checkpoints")
    import gymnasium

    policy = RegistrySource().load_policy(agent, checkpoint)  # no replay buffer, no training envs
    env = gymnasium.make(env_id)  # one env for the episodes and the weights
    episodes: list[dict[str, float]] = []
    try:
        returns, lengths, _ = evaluate_episodes(policy, env_id, eval_seeds, env, reward_terms=episodes)
        weights = term_table(env)
    finally:
        env.close()
        policy.close()
    mean_return = float(np.mean(returns))
    record = {
        "env": env_id,
        "agent": agent,
        "seed": seed,
        "seed_chosen_by": chosen,
        "entry": result.name,
        "entry_commit": str(entry["git_commit"]),
        "code_commit": git_state()[0],
        "code_dirty": git_state()[1],
        "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "eval_seeds": eval_seeds,
        "episodes": [{"eval_seed": s, "return": r, "length": n, "terms": t}
                     for s, r, n, t in zip(eval_seeds, returns, lengths, episodes)],
        "mean_return": mean_return,
        "std_return": float(np.std(returns)),
        "mean_length": float(np.mean(lengths)),
        "std_length": float(np.std(lengths)),
        "entry_final_return": entry_final,
        "matches_entry": bool(math.isclose(mean_return, entry_final, rel_tol=1e-9, abs_tol=1e-9)),
        "terms": summarize(episodes, returns, lengths, weights),
    }
    return record, markdown(record)


def markdown(record: dict) -> str:
    same = "yes" if record["matches_entry"] else "NO: the env's code differs from the entry's commit, or the checkpoint is not the final one"
    lines = [
        f"# Reward terms: {record['agent']} on {record['env']}, seed {record['seed']}",
        "",
        f"`python -m harness.reference.breakdown` played the final policy of seed {record['seed']} "
        f"({record['seed_chosen_by']}) on the {len(record['eval_seeds'])} evaluation seeds of "
        f"`{record['entry']}` (entry from {record['entry_commit'][:10]}, played at "
        f"{record['code_commit'][:10]}{' with uncommitted changes' if record['code_dirty'] else ''}, "
        f"{record['date']}). Return per episode "
        f"{record['mean_return']:.2f} ± {record['std_return']:.2f}, length "
        f"{record['mean_length']:.1f} ± {record['std_length']:.1f} steps; the entry's final return of "
        f"this seed is {record['entry_final_return']:.2f} (same: {same}).",
        "",
        "| term | signed weight | sum per episode (mean ± SD over episodes) | mean per step | share of the return |",
        "|---|---|---|---|---|",
    ]
    for name, row in record["terms"].items():
        share = "–" if math.isnan(row["share"]) else f"{100 * row['share']:.1f} %"
        weight = "0" if row["weight"] == 0 else f"{row['weight']:+g}"
        lines.append(f"| {name} | {weight} | {row['per_episode_mean']:.2f} ± {row['per_episode_std']:.2f} "
                     f"| {row['per_step']:.3f} | {share} |")
    steps = sum(e["length"] for e in record["episodes"])
    lines.append(f"| all (the return) | | {record['mean_return']:.2f} ± {record['std_return']:.2f} "
                 f"| {sum(e['return'] for e in record['episodes']) / steps:.3f} | 100.0 % |")
    return "\n".join(lines) + "\n"


def write(record: dict, page: str, folder: Path) -> tuple[Path, Path]:
    from musclebench import fileio, registry

    folder.mkdir(parents=True, exist_ok=True)
    stem = f"{record['agent']}__{registry.get(record['env']).name}"
    json_path, md_path = folder / f"{stem}.json", folder / f"{stem}.md"
    fileio.write_json_atomic(json_path, record, indent=1)
    fileio.write_text_atomic(md_path, page)
    return json_path, md_path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m harness.reference.breakdown", description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path, help="the harness --out folder of the result")
    parser.add_argument("agent", help="registry name of the agent (sac, dynsyn, sar, deprl)")
    parser.add_argument("env", help="env id, e.g. musclebench/LegsWalk-v0")
    parser.add_argument("--seed", type=int, help="this training seed instead of the best one")
    parser.add_argument("--to", type=Path, help="also write the report into this folder")
    args = parser.parse_args(argv)
    try:
        record, page = report(args.out, args.agent, args.env, args.seed)
    except record_best_seed.ResultError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    for folder in [args.out / "reward_breakdown", *([args.to] if args.to is not None else [])]:
        for path in write(record, page, folder):
            print(f"wrote {path}")
    print(page, end="")
    if not record["matches_entry"]:
        print(f"error: the episodes' mean return {record['mean_return']:.2f} is not the entry's final return "
              f"{record['entry_final_return']:.2f} of seed {record['seed']}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
