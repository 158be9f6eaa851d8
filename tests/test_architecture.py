"""The house is built as docs/design.md draws it: no import cycle, each floor imports only the floors
below, and the two doors through a wall (``agents/evaluate.py`` to the harness, ``harness/sources.py``
to the agents) are the only ones.

The imports are read from the source (``ast``), so imports inside functions count too: two modules
that import each other are a cycle however late one of them does it.
"""
from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PACKAGES = ("musclebench", "synergy", "agents", "harness")

# What each floor may never import, of the project and of the learning frameworks (docs/design.md,
# "folder | may import"). A module's floor is the longest of these prefixes its name starts with.
FORBIDDEN = {
    "musclebench": ("synergy", "agents", "harness", "torch", "stable_baselines3"),
    "synergy": ("agents", "harness", "torch", "stable_baselines3"),
    "agents": ("harness",),
    "harness": ("agents", "synergy", "harness.reference", "torch", "stable_baselines3"),
    # the reference-set pipeline: above the harness, beside nothing of the learners
    "harness.reference": ("agents", "synergy", "torch", "stable_baselines3"),
}
# The one door each exception has through its floor's wall, and all it may import through it:
# ``python -m agents.evaluate`` is the harness's command under the name users know (it holds no
# code, and nothing imports it); ``harness.sources`` is the harness's agent source.
DOORS = {
    "agents.evaluate": ("harness", ("harness.cli",)),
    "harness.sources": ("agents", ("agents", "agents.registry")),
}
ENTRY_POINTS = ("agents.evaluate",)


def floor(name: str) -> str:
    return max((f for f in FORBIDDEN if name == f or name.startswith(f + ".")), key=len)


def reaches(imported: str, forbidden: str) -> bool:
    return imported == forbidden or imported.startswith(forbidden + ".")


def through(imported: str, wall: str, door: tuple[str, ...]) -> bool:
    """Whether ``imported`` is what a door lets through: one of its modules or a name in one
    (the wall's package itself only as ``from agents import registry`` names it)."""
    return any(imported == d or (d != wall and imported.startswith(d + ".")) for d in door)


def module_name(path: Path) -> str:
    parts = list(path.relative_to(REPO).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def project_modules() -> dict[str, Path]:
    modules = {}
    for package in PACKAGES:
        for path in sorted((REPO / package).rglob("*.py")):
            modules[module_name(path)] = path
    return modules


MODULES = project_modules()


def imported_names(path: Path, name: str) -> set[str]:
    """Every module name ``path`` imports, anywhere in the file (relative imports resolved)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            found.add(module)
            for alias in node.names:  # ``from pkg import submodule``
                found.add(f"{module}.{alias.name}")
    return found


def project_edges() -> dict[str, set[str]]:
    edges: dict[str, set[str]] = {}
    for name, path in MODULES.items():
        targets = set()
        for imported in imported_names(path, name):
            if imported in MODULES and imported != name:
                targets.add(imported)
        edges[name] = targets
    return edges


def cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []
    counter = [0]

    def visit(node: str) -> None:
        index[node] = low[node] = counter[0]
        counter[0] += 1
        stack.append(node)
        on_stack.add(node)
        for target in sorted(edges.get(node, ())):
            if target not in index:
                visit(target)
                low[node] = min(low[node], low[target])
            elif target in on_stack:
                low[node] = min(low[node], index[target])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.append(member)
                if member == node:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for node in sorted(edges):
        if node not in index:
            visit(node)
    return found


def test_the_walk_sees_the_whole_project():
    assert {"musclebench.envs.base", "synergy.grouping", "agents.common.agent", "harness.protocol"} <= set(MODULES)
    edges = project_edges()
    assert "agents.common.agent" in edges["agents.sac"]  # a plain import is seen
    assert "agents.common.checkpoint" in edges["agents.common.agent"]


def test_the_cycle_finder_finds_a_planted_cycle():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_no_import_cycle_anywhere():
    found = cycles(project_edges())
    assert not found, "import cycles: " + "; ".join(" <-> ".join(component) for component in found)


@pytest.mark.parametrize("package", PACKAGES)
def test_each_floor_imports_only_the_floors_below(package):
    offending = []
    for name, path in MODULES.items():
        if name.split(".")[0] != package:
            continue
        wall, door = DOORS.get(name, (None, ()))
        for imported in sorted(imported_names(path, name)):
            for forbidden in FORBIDDEN[floor(name)]:
                if not reaches(imported, forbidden):
                    continue
                if forbidden == "harness.reference" and floor(name) == "harness.reference":
                    continue
                if forbidden == wall and through(imported, wall, door):
                    continue
                offending.append(f"{name} imports {imported}")
    assert not offending, f"{package} reaches above its floor: " + "; ".join(offending)


def test_the_doors_are_the_only_ones():
    """Of harness/, only the agent source imports agents (agents.registry); of agents/, only the
    command imports the harness (harness.cli)."""
    edges = project_edges()
    for package, other in (("harness", "agents"), ("agents", "harness")):
        importers = sorted(name for name, targets in edges.items()
                           if floor(name) == package and any(reaches(t, other) for t in targets))
        assert importers == [door for door, (wall, _) in DOORS.items() if wall == other], importers


def test_the_walls_are_seen():
    """A planted import through a wall is caught: the rules are not vacuous."""
    assert floor("harness.reference.pipeline") == "harness.reference" and floor("harness.cli") == "harness"
    assert reaches("agents.registry", "agents") and not reaches("agentsx", "agents")
    assert any(reaches("agents.common.agent", f) for f in FORBIDDEN["harness"])
    assert not any(reaches("harness.spec", f) for f in FORBIDDEN["harness.reference"])
    assert through("agents.registry", "agents", DOORS["harness.sources"][1])
    assert not through("agents.common", "agents", DOORS["harness.sources"][1])
    assert through("harness.cli.main", "harness", DOORS["agents.evaluate"][1])
    assert not through("harness.runner", "harness", DOORS["agents.evaluate"][1])


def test_nothing_imports_the_entry_point():
    edges = project_edges()
    importers = sorted(name for name, targets in edges.items() if set(ENTRY_POINTS) & targets)
    assert not importers, f"the entry points are imported by {importers}"


# ------------------------------------------------------------------ the reference pipeline's floor
# harness/reference/ (python -m harness.reference.<tool>) turns harness runs into the published
# reference set: a floor of its own above the harness. It imports the harness and the
# environments, no agent nor learning framework (policies come through the harness's agent
# source), and nothing of the harness proper imports it. Its tools start child processes of
# other commits' code with programs of their own (``python -c``, not imports): those may import
# ``agents``, as that commit's harness did.
REFERENCE = "harness.reference"
REFERENCE_FORBIDDEN = ("agents", "synergy", "torch", "stable_baselines3")
MAX_MODULE_LINES = 500  # a module longer than this does more than one job: split it by job


def _in_reference(name: str) -> bool:
    return name == REFERENCE or name.startswith(REFERENCE + ".")


def test_the_reference_pipeline_is_seen_by_the_walk():
    assert {REFERENCE, f"{REFERENCE}.set", f"{REFERENCE}.runs", f"{REFERENCE}.checkout"} <= set(MODULES)


def test_the_reference_pipeline_imports_only_the_harness_and_the_environments():
    offending = [f"{name} imports {imported}" for name, path in MODULES.items() if _in_reference(name)
                 for imported in sorted(imported_names(path, name)) if imported.split(".")[0] in REFERENCE_FORBIDDEN]
    assert not offending, "harness.reference reaches past the harness: " + "; ".join(offending)


def test_nothing_below_the_reference_pipeline_imports_it():
    importers = sorted(f"{name} imports {target}" for name, targets in project_edges().items()
                       if not _in_reference(name) for target in targets if _in_reference(target))
    assert not importers, "the floors below import the reference pipeline: " + "; ".join(importers)


def test_no_module_of_the_project_its_benchmarks_or_tests_is_over_500_lines():
    files = sorted(p for folder in (*PACKAGES, "benchmarks", "tests") for p in (REPO / folder).rglob("*.py"))
    long = {path.relative_to(REPO).as_posix(): n for path in files
            if (n := len(path.read_text().splitlines())) > MAX_MODULE_LINES}
    assert files and not long, f"split these by job: {long}"


# ------------------------------------------------------------------ no sys.path edits
# The project is imported as the installed package (README: pip install -e), a worktree's
# commands as ``python -m`` from its root, child processes of another checkout through
# PYTHONPATH. Test modules import their helpers from tests/, which pytest puts on the path.
SYS_PATH_EDIT = re.compile(r"\bsys\.path\s*(?:\[[^\]]*\]\s*)?(?:\+?=(?!=)|\.(?:insert|append|extend)\()")


def test_the_planted_sys_path_edits_are_found():
    for line in ("sys.path.insert(0, str(ROOT))", "sys.path[:0] = [root]", "sys.path += [root]",
                 "sys.path.append(root)"):
        assert SYS_PATH_EDIT.search(line), line
    assert not SYS_PATH_EDIT.search("first on sys.path, so") and not SYS_PATH_EDIT.search("sys.path == x")


def test_no_file_edits_sys_path():
    files = sorted(p for folder in (*PACKAGES, "benchmarks", "tests", ".ci") for p in (REPO / folder).rglob("*.py"))
    offending = [f"{path.relative_to(REPO).as_posix()}:{number}" for path in files
                 if path.name != "test_architecture.py"
                 for number, line in enumerate(path.read_text().splitlines(), 1) if SYS_PATH_EDIT.search(line)]
    assert not offending, "these edit sys.path; import the installed package instead: " + ", ".join(offending)


# ------------------------------------------------------------------ the tests as a map of the code
# tests/test_<package>/ holds the tests of that package (test_reference: harness/reference/);
# tests/ itself only the project-wide checks and the helpers the folders share.
TEST_FOLDERS = {"test_musclebench", "test_synergy", "test_agents", "test_harness", "test_reference"}
PROJECT_WIDE_TESTS = {"test_architecture.py", "test_docs_and_packaging.py", "test_behaviour_unchanged.py"}


def test_the_tests_mirror_the_packages():
    tests = REPO / "tests"
    folders = {p.name for p in tests.iterdir() if p.is_dir() and p.name.startswith("test_")}
    assert folders == TEST_FOLDERS, f"tests/ folders {sorted(folders)}: one per package, named test_<package>"
    for name in TEST_FOLDERS:
        package = REPO / ("harness/reference" if name == "test_reference" else name.removeprefix("test_"))
        assert package.is_dir(), f"tests/{name} mirrors no package"
        assert not (tests / name / "__init__.py").exists(), f"tests/{name} must stay a plain folder (no package)"
    loose = {p.name for p in tests.glob("test_*.py")}
    assert loose == PROJECT_WIDE_TESTS, f"tests of one package belong in its folder: {sorted(loose - PROJECT_WIDE_TESTS)}"
    names = [p.name for p in tests.rglob("test_*.py")]
    assert len(names) == len(set(names)), "test module names must be unique across the folders (pytest imports them by name)"
