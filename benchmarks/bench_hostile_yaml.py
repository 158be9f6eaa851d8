"""What a hostile leaderboard file costs to refuse, against reading an ordinary full board.

The unit tests (tests/test_musclebench/test_trust_leaderboard.py) count the work a refusal does: YAML nodes
composed, bytes read, nothing constructed. This benchmark times it. The baseline, measured in
the same run, is ``validate`` of a well-formed board of ``--entries`` copies of the largest entry
on the committed boards (``leaderboards/``; a synthetic entry with a 100-point curve when they
are empty). Each case is the best of ``--rounds`` rounds of wall time. Target: every refusal
costs at most as much as reading that board (ratio <= 1.0); a refusal that grew with the
attacker's input (an expanded alias bomb, a fully composed file) would be tens to thousands of
times the baseline.

    python benchmarks/bench_hostile_yaml.py [--entries 40] [--rounds 5]
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

from musclebench import leaderboard
from musclebench.leaderboard import yamlio

ROOT = Path(__file__).resolve().parents[1]  # the checkout whose committed boards give the baseline


def _largest_entry() -> dict:
    entries = []
    for path in sorted((ROOT / "leaderboards").glob("*.yaml")):
        entries += leaderboard.load_yaml(path).get("entries") or []
    if entries:
        return max(entries, key=lambda e: len(yamlio.dump_yaml(e)))
    raise SystemExit("no committed leaderboard entry to build the baseline board from")


def _cases(entry: dict, n_entries: int) -> dict[str, str]:
    env = entry["env"]
    board = {"env": env, "entries": [dict(entry, seeds=[s + 100 * i for s in entry["seeds"]]) for i in range(n_entries)]}
    one = yamlio.dump_yaml(entry)

    def second(text: str) -> str:
        body = "\n".join("    " + line for line in text.splitlines())
        first = "\n".join("    " + line for line in one.splitlines())
        return f"env: {env}\nentries:\n  -\n{first}\n  -\n{body}\n"

    levels = ['l0: &l0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    levels += [f"l{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * 9) + "]" for i in range(1, 10)]
    bomb = "agent_config:\n  " + "\n  ".join(levels) + "\n" + "\n".join(
        line for line in one.splitlines() if not line.startswith("agent_config:") and not line.startswith("  "))
    return {
        f"baseline: valid board of {n_entries} entries": yamlio.dump_yaml(board),
        "billion laughs (9**10 nodes)": second(bomb),
        "1 MiB of one-character nodes": "[" + "0," * (yamlio.MAX_FILE_BYTES // 2 - 2) + "0]",
        "nesting 500 deep": second("hardware: " + "{a: " * 500 + "1" + "}" * 500 + "\n" + one),
        "a 5000-digit integer": second("steps: " + "9" * 5000 + "\n" + one),
        "50 MiB of notes": "notes: '" + "x" * (50 << 20) + "'\n",
        # in place of the entry's agent: a key given twice would be refused before the tag is seen
        "a Python object tag": second("agent: !!python/object/apply:os.system ['true']\n" + "\n".join(
            line for line in one.splitlines() if not line.startswith("agent:"))),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--entries", type=int, default=40, help="entries of the baseline board (default 40)")
    parser.add_argument("--rounds", type=int, default=5, help="rounds per case, best kept (default 5)")
    args = parser.parse_args(argv)
    entry = _largest_entry()
    env = entry["env"]
    cases = _cases(entry, args.entries)
    with tempfile.TemporaryDirectory() as folder:
        paths = {}
        for i, (name, text) in enumerate(cases.items()):  # each in its own folder, named as its board
            (Path(folder) / str(i)).mkdir()
            paths[name] = Path(folder) / str(i) / leaderboard.board_filename(env)
            paths[name].write_text(text)
        best = {name: float("inf") for name in cases}
        outcome = {}
        for _ in range(args.rounds):
            for name, path in paths.items():  # interleaved, so drift hits every case alike
                started = time.perf_counter()
                problems = leaderboard.validate_paths([path])
                best[name] = min(best[name], time.perf_counter() - started)
                outcome[name] = "accepted" if not problems else f"refused: {str(problems[0])[len(str(path)) + 2:][:60]}"
    baseline = best[next(iter(cases))]
    print(f"{'case':<40} {'best ms':>9} {'x baseline':>11}  outcome")
    worst = 0.0
    for name in cases:
        ratio = best[name] / baseline
        if not name.startswith("baseline"):
            worst = max(worst, ratio)
        print(f"{name:<40} {best[name] * 1e3:9.2f} {ratio:11.3f}  {outcome[name]}")
    print(f"worst refusal: {worst:.3f}x the baseline (target <= 1.0)")
    return 0 if worst <= 1.0 else 1


if __name__ == "__main__":
    sys.exit(main())
