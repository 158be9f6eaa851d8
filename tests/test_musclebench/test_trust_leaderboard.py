"""Leaderboards under hostile and concurrent input (docs/trust.md).

Every hostile file is refused by ``validate`` and by ``submit`` with one line naming the file
(and the entry and field where the parser got that far), after bounded work, and leaves the
board as it was. The work is counted here (YAML nodes composed, bytes read, nothing
constructed), not timed: how long a refusal takes is measured against an ordinary board by
``benchmarks/bench_hostile_yaml.py``.
"""
from __future__ import annotations

import io
import multiprocessing
import time
from pathlib import Path

import pytest
import yaml

import leaderboard_helpers
from leaderboard_helpers import ENV
from musclebench import leaderboard, registry
from musclebench.leaderboard import yamlio
from musclebench.leaderboard.render import _md

# nodes a refused file may cost: the limit, one past it, and the open nodes above it (at most
# the depth limit)
NODE_BOUND = yamlio.MAX_NODES + 1 + yamlio.MAX_DEPTH + 1


class Work:
    """What reading the boards cost: nodes composed, bytes read, documents constructed."""

    def __init__(self) -> None:
        self.nodes = self.bytes = self.documents = 0


@pytest.fixture
def work(monkeypatch) -> Work:
    counts = Work()
    compose = yamlio._BoundedLoader.compose_node
    construct = yamlio._BoundedLoader.construct_document

    def counting_compose(self, parent, index):
        counts.nodes += 1
        return compose(self, parent, index)

    def counting_construct(self, node):
        counts.documents += 1
        return construct(self, node)

    class CountingFile(io.FileIO):
        def read(self, size=-1):
            data = super().read(size)
            counts.bytes += len(data)
            return data

    monkeypatch.setattr(yamlio._BoundedLoader, "compose_node", counting_compose)
    monkeypatch.setattr(yamlio._BoundedLoader, "construct_document", counting_construct)
    monkeypatch.setattr(yamlio, "open", lambda path, mode="rb": CountingFile(path, "r"), raising=False)
    return counts


def make_entry(**changes):
    return leaderboard_helpers.make_entry(minimal=True, **changes)


def dump(data) -> str:
    return yaml.safe_dump(data, sort_keys=False)


def second_entry_board(hostile_entry_yaml: str) -> str:
    """A board whose entry 1 is valid and whose entry 2 is the given YAML (indented in)."""
    body = "\n".join("    " + line for line in hostile_entry_yaml.splitlines())
    first = "\n".join("    " + line for line in dump(make_entry(agent="good")).splitlines())
    return f"env: {ENV}\nentries:\n  -\n{first}\n  -\n{body}\n"


def billion_laughs() -> str:
    levels = ['l0: &l0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    for i in range(1, 10):
        levels.append(f"l{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * 9) + "]")
    text = dump(make_entry()).replace("agent_config_hash:", "agent_config:\n  "
                                      + "\n  ".join(levels) + "\nagent_config_hash:")
    return second_entry_board(text)


def deep_nesting() -> str:
    depth = 500
    text = dump(make_entry()).replace("hardware:\n  cpu: test cpu", "hardware: " + "{a: " * depth + "1" + "}" * depth)
    return second_entry_board(text)


def replaced(old: str, new: str) -> str:
    text = dump(make_entry())
    assert old in text
    return second_entry_board(text.replace(old, new, 1))


HOSTILE = {
    # name: (file text, entry, field, words of the message)
    "billion laughs": (billion_laughs, "entry 2", "agent_config.l", "aliases"),
    "invalid date": (lambda: replaced("date: '2026-01-02T03:04:05+00:00'", "date: 2026-13-45"),
                     "entry 2", "date", "not a valid date"),
    "deep nesting": (deep_nesting, "entry 2", "hardware.a", "nested deeper"),
    "5000-digit integer": (lambda: replaced("eval_every: 1000", "eval_every: " + "9" * 5000),
                           "entry 2", "protocol.eval_every", "integer of 5,000 characters"),
    "huge integers in final_returns": (
        lambda: replaced("- 10.0\n- 14.0", "- " + "9" * 400 + "\n- " + "8" * 300),
        "entry 2", "final_returns[0]", "integer of 400 characters"),
    "20-digit integers in final_returns": (
        lambda: replaced("- 10.0\n- 14.0", "- 99999999999999999999\n- 1"),
        "entry 2 ", "final_returns[0]", "magnitude"),
    "400-digit steps": (lambda: replaced("steps: 2000", "steps: " + "1" * 400),
                        "entry 2", "steps", "integer of 400 characters"),
    "notes of 5000 characters": (lambda: second_entry_board(dump(make_entry(notes="n" * 5000))),
                                 "entry 2 ", "notes", "at most 2,000"),
    "agent name with |": (lambda: second_entry_board(dump(make_entry(agent="sac | 999 |"))),
                          "entry 2 ", "agent", "must be 1-64 characters"),
    "agent name with a newline": (lambda: second_entry_board(dump(make_entry(agent="sac\n| 1 | fake |"))),
                                  "entry 2 ", "agent", "control character"),
    "agent name with <script>": (
        lambda: second_entry_board(dump(make_entry(agent="<script>alert(1)</script>"))),
        "entry 2 ", "agent", "must be 1-64 characters"),
    "notes with a newline": (lambda: second_entry_board(dump(make_entry(notes="a\n| x |"))),
                             "entry 2 ", "notes", "control character"),
    "python object tag": (lambda: replaced("agent: sac", "agent: !!python/object/apply:os.system ['true']"),
                          None, None, "!!python/object"),
    # PyYAML keeps the last of two equal keys: this entry read as agent 'evil'
    "duplicate agent key": (lambda: replaced("agent: sac\n", "agent: sac\nagent: evil\n"),
                            "entry 2", "agent", "given twice"),
    "duplicate key in a curve point": (lambda: replaced("- step: 2000\n", "- step: 2000\n  step: 1\n"),
                                       "entry 2", "curve[0].step", "given twice"),
    # YAML 1.1 sexagesimal: read by PyYAML as 48,250,962,367 steps
    "sexagesimal steps": (lambda: replaced("steps: 2000", "steps: 1:2:3:4:5:6:7"), "entry 2", "steps",
                          "must be int, got str (1:2:3:4:5:6:7)"),
    "underscored steps": (lambda: replaced("steps: 2000", "steps: 2_000"), "entry 2", "steps", "must be int, got str (2_000)"),
    "curve point beyond the budget": (lambda: replaced("- step: 2000\n", "- step: 2000000\n"),
                                      "entry 2", "curve[0].step", "beyond the entry's budget: at most 2000"),
}

# refused by the bounded composer, before the constructor sees the document
REFUSED_WHILE_COMPOSING = ("billion laughs", "invalid date", "deep nesting", "5000-digit integer",
                           "huge integers in final_returns", "400-digit steps", "duplicate agent key",
                           "duplicate key in a curve point")


@pytest.mark.parametrize("case", list(HOSTILE))
def test_hostile_board_is_refused_in_one_line_after_bounded_work(tmp_path, case, capsys, work):
    make_text, entry, field, words = HOSTILE[case]
    path = tmp_path / "MyoLegsWalk.yaml"
    path.write_text(make_text())
    problems = leaderboard.validate_paths([path])
    if case == "billion laughs":  # 10 levels of 9 aliases would expand to 9**10 nodes
        assert work.nodes < 1_000, work.nodes
    assert work.nodes <= NODE_BOUND and work.bytes == path.stat().st_size, vars(work)
    if case in REFUSED_WHILE_COMPOSING:  # nothing is built from the file
        assert work.documents == 0, vars(work)
    assert len(problems) == 1, [str(p) for p in problems]
    line = str(problems[0])
    assert "\n" not in line and len(line) < 600
    assert line.startswith(str(path)) and words in line, line
    if entry is not None:
        assert problems[0].entry is not None and problems[0].entry.startswith(entry), line
        assert problems[0].field is not None and problems[0].field.startswith(field), line
    # the command line says the same, in two lines (the problem, then the count)
    assert leaderboard.main(["validate", str(path)]) == 1
    err = capsys.readouterr().err.splitlines()
    assert err == [line, "1 problem(s) in 1 file(s)"]


@pytest.mark.parametrize("case", list(HOSTILE))
def test_hostile_result_is_refused_by_submit_and_the_board_is_unchanged(tmp_path, case, work):
    boards = tmp_path / "leaderboards"
    leaderboard.init_boards(boards)
    before = {p.name: p.read_bytes() for p in boards.glob("*.yaml")}
    result = tmp_path / "result.yaml"
    result.write_text(HOSTILE[case][0]())
    with pytest.raises(leaderboard.ValidationError) as info:
        leaderboard.submit(result, boards)
    assert work.nodes <= NODE_BOUND * (1 + len(before)), vars(work)  # each file within its limit
    assert len(info.value.problems) == 1 and "\n" not in str(info.value)
    assert {p.name: p.read_bytes() for p in boards.glob("*.yaml")} == before


def test_a_50_megabyte_file_is_refused_by_its_size_without_reading_it_all(tmp_path, work):
    path = tmp_path / "big.yaml"
    text = dump(make_entry(notes="x"))
    with open(path, "w") as fh:
        fh.write(text.replace("notes: x", "notes: '"))
        chunk = "x" * (1 << 20)
        for _ in range(50):
            fh.write(chunk)
        fh.write("'\n")
    problems = leaderboard.validate_paths([path])
    assert work.bytes == leaderboard.MAX_FILE_BYTES + 1 and work.nodes == 0, vars(work)
    assert [str(p) for p in problems] == [f"{path}: larger than {leaderboard.MAX_FILE_BYTES:,} bytes, "
                                          "the limit of a leaderboard file"]


def test_worst_case_parse_stops_at_the_node_limit(tmp_path, work):
    """A file at the size limit made of the smallest YAML nodes (half a million of them) is
    composed up to the node limit and no further, and nothing is built from it."""
    path = tmp_path / "many.yaml"
    path.write_text("[" + "0," * (leaderboard.MAX_FILE_BYTES // 2 - 2) + "0]")
    problems = leaderboard.validate_paths([path])
    assert yamlio.MAX_NODES < work.nodes <= NODE_BOUND and work.documents == 0, vars(work)
    assert len(problems) == 1 and "YAML nodes" in str(problems[0])


def test_rendering_escapes_what_reaches_the_page():
    cell = _md("a|b\n<script>alert(1)</script> `x` *y*")
    assert "|" not in cell.replace("\\|", "") and "\n" not in cell and "<" not in cell and ">" not in cell
    assert "&lt;script&gt;" in cell and "\\*y\\*" in cell


def test_render_of_valid_free_text_cannot_break_the_table(tmp_path):
    boards, docs = tmp_path / "leaderboards", tmp_path / "docs"
    boards.mkdir()
    path = boards / "MyoLegsWalk.yaml"
    path.write_text(dump({"env": ENV, "entries": [make_entry(notes="a | b <b>bold</b> [link](http://x)")]}))
    assert leaderboard.validate_paths([path]) == []
    text = leaderboard.render(boards, docs).read_text()
    notes = [line for line in text.splitlines() if line.startswith("Notes: ")]
    assert notes == ["Notes: 1. a \\| b &lt;b&gt;bold&lt;/b&gt; \\[link\\](http://x)"]


# ------------------------------------------------------------------ validate == submit


def test_validate_accepts_the_list_files_that_submit_accepts(tmp_path):
    boards = tmp_path / "leaderboards"
    leaderboard.init_boards(boards)
    result = tmp_path / "results.yaml"
    result.write_text(dump([make_entry(), make_entry(env="musclebench/MyoLegsWalkRough-v0")]))
    assert leaderboard.validate_paths([result]) == []
    assert leaderboard.main(["validate", str(result)]) == 0
    leaderboard.submit(result, boards)
    for name in ("MyoLegsWalk", "MyoLegsWalkRough"):
        assert len(yaml.safe_load((boards / f"{name}.yaml").read_text())["entries"]) == 1
    # and a list with a bad entry is refused by both, naming the entry from 1
    bad = tmp_path / "bad.yaml"
    bad.write_text(dump([make_entry(seeds=[4, 5]), make_entry(seeds=[6, 7], mean=1.0)]))
    problems = leaderboard.validate_paths([bad])
    assert [p.entry.split(" (")[0] for p in problems] == ["entry 2"] and problems[0].field == "mean"
    with pytest.raises(leaderboard.ValidationError, match="entry 2"):
        leaderboard.submit(bad, boards)


def test_a_multi_entry_submit_is_all_or_nothing(tmp_path):
    boards = tmp_path / "leaderboards"
    leaderboard.init_boards(boards)
    leaderboard.submit(_write(tmp_path / "first.yaml", make_entry(env="musclebench/MyoLegsWalkRough-v0")), boards)
    before = {p.name: p.read_bytes() for p in boards.glob("*.yaml")}
    # entry 1 is new and valid, entry 2 is already on its board: nothing may be written
    mixed = _write(tmp_path / "mixed.yaml", [make_entry(seeds=[3, 4]), make_entry(env="musclebench/MyoLegsWalkRough-v0")])
    with pytest.raises(leaderboard.ValidationError) as info:
        leaderboard.submit(mixed, boards)
    assert "entry 2" in str(info.value) and "already on the board" in str(info.value) and "as entry 1" in str(info.value)
    assert {p.name: p.read_bytes() for p in boards.glob("*.yaml")} == before
    # the same entry twice in one file
    twice = _write(tmp_path / "twice.yaml", [make_entry(seeds=[8, 9]), make_entry(seeds=[9, 8], final_returns=[14.0, 10.0])])
    with pytest.raises(leaderboard.ValidationError, match="duplicate of"):
        leaderboard.submit(twice, boards)
    assert {p.name: p.read_bytes() for p in boards.glob("*.yaml")} == before
    # an invalid board that an entry would go to blocks the whole submit
    (boards / "MyoLegsWalkHilly.yaml").write_text("env: musclebench/MyoLegsWalkHilly-v0\nentries: [1]\n")
    before = {p.name: p.read_bytes() for p in boards.glob("*.yaml")}
    with pytest.raises(leaderboard.ValidationError, match="MyoLegsWalkHilly"):
        leaderboard.submit(_write(tmp_path / "two.yaml", [make_entry(seeds=[5, 6]),
                                                           make_entry(env="musclebench/MyoLegsWalkHilly-v0")]), boards)
    assert {p.name: p.read_bytes() for p in boards.glob("*.yaml")} == before
    assert not list(boards.glob(".*.tmp"))
    # the lock file stays (it must never be deleted while another process may hold it)
    assert (boards / leaderboard.LOCK_NAME).is_file()


def _write(path: Path, data) -> Path:
    path.write_text(dump(data))
    return path


# ------------------------------------------------------------------------- concurrency

PROCESSES, SUBMITS = 8, 50


def _submit_many(args: tuple[str, str, int]) -> int:
    boards, folder, worker = args
    envs = [e.id for e in registry.entries()]
    added = 0
    for i in range(SUBMITS):
        path = Path(folder) / f"w{worker}_{i}.yaml"
        # a small entry, a different board for consecutive submits, every board shared by all workers
        seed = worker * SUBMITS + i
        path.write_text(leaderboard.dump_yaml(make_entry(env=envs[i % len(envs)], seeds=[seed],
                                                         final_returns=[1.0], mean=1.0, std=0.0)))
        leaderboard.submit(path, boards)
        added += 1
    return added


def test_concurrent_submits_lose_nothing(tmp_path):
    boards = tmp_path / "leaderboards"
    leaderboard.init_boards(boards)
    context = multiprocessing.get_context("fork")
    started = time.perf_counter()
    with context.Pool(PROCESSES) as pool:
        added = pool.map(_submit_many, [(str(boards), str(tmp_path), w) for w in range(PROCESSES)])
    elapsed = time.perf_counter() - started
    assert added == [SUBMITS] * PROCESSES
    seeds = []
    for path in boards.glob("*.yaml"):
        seeds += [e["seeds"][0] for e in leaderboard.load_yaml(path)["entries"]]
    assert sorted(seeds) == list(range(PROCESSES * SUBMITS)), f"{PROCESSES * SUBMITS - len(set(seeds))} lost"
    assert leaderboard.validate_paths(sorted(boards.glob("*.yaml"))) == []
    assert elapsed < 60  # a few seconds on two cores


# ------------------------------------------------------------------ YAML 1.2 numbers, one key once


@pytest.mark.parametrize("text, value", [
    ("1:2:3:4:5:6:7", "1:2:3:4:5:6:7"), ("1:20.5", "1:20.5"), ("2_000", "2_000"), ("0b101", "0b101"),
    ("012", 12), ("0o17", 15), ("0x1F", 31), ("-3", -3), ("1e5", 1e5), ("1.0e+20", 1e20), (".inf", float("inf")),
])
def test_numbers_are_read_as_yaml_1_2_core_schema_numbers(tmp_path, text, value):
    path = tmp_path / "x.yaml"
    path.write_text(f"value: {text}\n")
    read = yamlio.load_yaml(path)["value"]
    assert read == value and type(read) is type(value)


def test_text_that_either_yaml_version_reads_as_a_number_is_written_quoted(tmp_path):
    """A commit id such as ``1234567e8`` is text; written plain, YAML 1.2 would read a float."""
    data = {"git_commit": "1234567e8", "a": "0o17", "b": "1_000", "c": "012", "n": 12, "x": 0.5}
    path = yamlio.write_yaml_atomic(tmp_path / "x.yaml", data)
    assert yamlio.load_yaml(path) == data and yaml.safe_load(path.read_text()) == data


def test_a_curve_may_pass_the_budget_by_less_than_one_vectorized_step(tmp_path):
    entry = leaderboard_helpers.make_entry()  # protocol n_envs 4, steps 2000
    assert entry["protocol"]["n_envs"] == 4 and entry["steps"] == 2000
    entry["curve"][-1]["step"] = 2003
    assert leaderboard.validate_entry(entry) == []
    entry["curve"][-1]["step"] = 2004
    problems = leaderboard.validate_entry(entry)
    assert len(problems) == 1 and "beyond the entry's budget: at most 2003" in str(problems[0])


def test_an_entry_with_a_duplicate_agent_key_does_not_validate_or_submit(tmp_path):
    boards = tmp_path / "leaderboards"
    leaderboard.init_boards(boards)
    before = {p.name: p.read_bytes() for p in boards.glob("*.yaml")}
    result = tmp_path / "result.yaml"
    result.write_text(dump(make_entry()).replace("agent: sac\n", "agent: sac\nagent: evil\n", 1))
    problems = leaderboard.validate_paths([result])
    assert len(problems) == 1 and problems[0].field == "agent" and "given twice" in str(problems[0])
    with pytest.raises(leaderboard.ValidationError, match="given twice"):
        leaderboard.submit(result, boards)
    assert {p.name: p.read_bytes() for p in boards.glob("*.yaml")} == before
