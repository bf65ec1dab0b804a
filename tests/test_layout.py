"""The import layout (issue 20), read from the import statements with ``ast``; nothing is imported.

An import is an ``import``/``from ... import`` statement anywhere in a module (function bodies
too), or a lazy ``importlib.import_module("asymgear.fem.compliance")`` with a literal name. A
name computed at run time (``import_module(table[name])``) is not followed: a string is no
import by itself (a cache key, a logger and a program name are spelled like modules too).
``from a.b import c`` imports ``a.b.c`` where that is a module, else ``a.b``.

The rules:
(a) no import circle among the project's modules;
(b) no command module (``pipelines/commands/*.py`` but ``common`` and ``__init__``) imports another;
(c) no module of pipelines/ outside ``commands`` imports ``commands``, but ``pipelines/cli.py``
    (it discovers them);
(d) a stage package imports neither pipelines, nor the ``asymgear`` API face, nor a stage to
    its right (geometry < fem < ltca < dynamics);
(e) no .py file of the repository (tests and benchmarks too) imports a bare ``geometry``,
    ``fem``, ``ltca``, ``dynamics`` or ``pipelines``.

Each rule is a function of a list of :class:`Import`, tested on a small fake list that breaks
it, then on the repository.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from typing import Callable
from pathlib import Path

import pytest

from asymgear.pipelines.sources import MAPPED, module_file

ROOT = Path(__file__).resolve().parents[1]
#: The stage packages, left to right: each may import only those before it.
STAGES = ("geometry", "fem", "ltca", "dynamics")
COMMANDS = "asymgear.pipelines.commands"
#: The modules of ``commands`` that are no command.
NOT_COMMANDS = frozenset({COMMANDS, f"{COMMANDS}.common"})
#: Folders that hold no source of the repository.
SKIPPED = frozenset({"build", "dist", "runs"})


@dataclass(frozen=True)
class Import:
    """``source`` (a dotted module name) imports ``target`` at ``path``:``line``."""

    source: str
    target: str
    path: str
    line: int

    def __str__(self) -> str:
        return f"{self.path}:{self.line}: {self.source} imports {self.target}"


def module_name(path: Path) -> str | None:
    """The dotted name of the project module in the repository file ``path`` (``ltca/plane.py``
    is ``asymgear.ltca.plane``), or None for a file outside the ``asymgear`` namespace."""
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[0] in MAPPED:
        parts.insert(0, "asymgear")
    elif parts[0] != "asymgear":
        return None
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def python_files(root: Path = ROOT) -> list[Path]:
    """Every .py file of the repository below ``root``, less hidden folders and build outputs."""
    return sorted(
        p for p in root.rglob("*.py")
        if not any(part.startswith(".") or part in SKIPPED or part.endswith(".egg-info") for part in p.relative_to(root).parts[:-1])
    )


def project_modules(root: Path = ROOT) -> dict[str, Path]:
    """The project's modules by dotted name."""
    found = {module_name(p): p for p in python_files(root)}
    return {name: path for name, path in found.items() if name is not None}


def _lazy_target(node: ast.Call) -> str | None:
    """The module named by ``importlib.import_module("x.y")`` (or a bare ``import_module``)."""
    func = node.func
    name = func.attr if isinstance(func, ast.Attribute) else func.id if isinstance(func, ast.Name) else None
    if name == "import_module" and node.args and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str):
        return node.args[0].value
    return None


def read_imports(path: Path, source: str, modules: frozenset[str]) -> list[Import]:
    """The imports of the file ``path`` (the module ``source``, or a script's name), resolved
    against the project's module names ``modules``."""
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    package = source if path.name == "__init__.py" else source.rpartition(".")[0]
    where = str(path.relative_to(ROOT)) if path.is_relative_to(ROOT) else str(path)
    found: list[Import] = []
    for node in ast.walk(tree):
        targets: list[str] = []
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*parts, *([base] if base else [])])
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base for a in node.names]
        elif isinstance(node, ast.Call) and (lazy := _lazy_target(node)):
            targets = [lazy]
        found.extend(Import(source, t, where, node.lineno) for t in dict.fromkeys(targets))
    return found


def repository_imports(root: Path = ROOT) -> list[Import]:
    """Every import of every .py file below ``root`` (scripts are named by their path)."""
    modules = frozenset(project_modules(root))
    return [
        i for p in python_files(root)
        for i in read_imports(p, module_name(p) or str(p.relative_to(root).with_suffix("")).replace("/", "."), modules)
    ]


def _within(name: str, package: str) -> bool:
    return name == package or name.startswith(f"{package}.")


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """One import circle per strongly connected set of modules (Tarjan), each as the path
    ``[a, b, ..., a]``; a module that imports itself is a circle too."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            if nxt not in index:
                visit(nxt)
                low[node] = min(low[node], low[nxt])
            elif nxt in stack:
                low[node] = min(low[node], index[nxt])
        if low[node] == index[node]:
            group: set[str] = set()
            while node not in group:
                group.add(stack.pop())
            if len(group) > 1 or node in graph.get(node, ()):
                found.append(_circle(graph, node, group))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return found


def _circle(graph: dict[str, set[str]], start: str, group: set[str]) -> list[str]:
    """A shortest path from ``start`` back to itself inside ``group`` (breadth first)."""
    paths = {start: [start]}
    todo = [start]
    while todo:
        node = todo.pop(0)
        for nxt in sorted(graph.get(node, ()) & group):
            if nxt == start:
                return [*paths[node], start]
            if nxt not in paths:
                paths[nxt] = [*paths[node], nxt]
                todo.append(nxt)
    raise AssertionError(f"{start} is in no circle")


def import_graph(imports: list[Import]) -> dict[str, set[str]]:
    """Who imports whom among the project's modules (``asymgear.*``); a module's own name
    (a logger's, say) is no import."""
    graph: dict[str, set[str]] = {}
    for i in imports:
        if _within(i.source, "asymgear") and _within(i.target, "asymgear") and i.target != i.source:
            graph.setdefault(i.source, set()).add(i.target)
    return graph


def _is_command(name: str) -> bool:
    return _within(name, COMMANDS) and name not in NOT_COMMANDS


def commands_importing_commands(imports: list[Import]) -> list[Import]:
    """(b) a command module that imports another command module."""
    return [i for i in imports if _is_command(i.source) and _is_command(i.target) and i.source != i.target]


def pipelines_importing_commands(imports: list[Import]) -> list[Import]:
    """(c) a module of pipelines/ outside commands, but cli, that imports commands."""
    return [
        i for i in imports
        if _within(i.source, "asymgear.pipelines") and not _within(i.source, COMMANDS)
        and i.source != "asymgear.pipelines.cli" and _within(i.target, COMMANDS)
    ]


def stages_importing_upwards(imports: list[Import]) -> list[Import]:
    """(d) a stage package that imports pipelines, the ``asymgear`` face or a later stage."""
    bad: list[Import] = []
    for i in imports:
        stage = next((s for s in STAGES if _within(i.source, f"asymgear.{s}")), None)
        if stage is None:
            continue
        later = STAGES[STAGES.index(stage) + 1:]
        if i.target == "asymgear" or _within(i.target, "asymgear.pipelines") or any(_within(i.target, f"asymgear.{s}") for s in later):
            bad.append(i)
    return bad


def bare_imports(imports: list[Import]) -> list[Import]:
    """(e) an import of a bare ``geometry``, ``pipelines``, ...: they are packages of ``asymgear`` only."""
    return [i for i in imports if i.target.split(".")[0] in MAPPED]


# --- each rule breaks on a fake list -------------------------------------------------------------

def _fake(*pairs: tuple[str, str]) -> list[Import]:
    return [Import(s, t, "fake.py", n) for n, (s, t) in enumerate(pairs, 1)]


def test_cycles_finds_each_circle_and_its_path() -> None:
    graph = import_graph(_fake(
        ("asymgear.a", "asymgear.b"), ("asymgear.b", "asymgear.c"), ("asymgear.c", "asymgear.a"),
        ("asymgear.c", "asymgear.d"), ("asymgear.d", "asymgear.e"), ("asymgear.e", "asymgear.d"),
        ("asymgear.f", "numpy"), ("asymgear.f", "asymgear.f"),
    ))
    assert cycles(graph) == [["asymgear.d", "asymgear.e", "asymgear.d"], ["asymgear.a", "asymgear.b", "asymgear.c", "asymgear.a"]]
    assert cycles({"x": {"x"}}) == [["x", "x"]]
    assert cycles({"x": {"y"}, "y": {"z"}}) == []


def test_each_rule_catches_its_breach() -> None:
    c = COMMANDS
    assert len(commands_importing_commands(_fake((f"{c}.ltca", f"{c}.fem"), (f"{c}.ltca", f"{c}.common"),
                                                 (f"{c}.ltca", "asymgear.pipelines.stages.fem")))) == 1
    assert len(pipelines_importing_commands(_fake(("asymgear.pipelines.report", f"{c}.ltca"),
                                                  ("asymgear.pipelines.stages.ltca", c),
                                                  ("asymgear.pipelines.cli", f"{c}.ltca"), (f"{c}.fem", f"{c}.common")))) == 2
    assert [i.target for i in stages_importing_upwards(_fake(
        ("asymgear.fem.mesh", "asymgear.geometry.pair"), ("asymgear.fem.mesh", "asymgear.ltca.plane"),
        ("asymgear.geometry", "asymgear.pipelines.config"), ("asymgear.ltca.plane", "asymgear"),
        ("asymgear.dynamics.model", "asymgear.ltca"), ("asymgear.pipelines.stages.fem", "asymgear.dynamics"),
    ))] == ["asymgear.ltca.plane", "asymgear.pipelines.config", "asymgear"]
    assert len(bare_imports(_fake(("tests.test_x", "pipelines.cli"), ("bench", "geometry"), ("a", "asymgear.ltca"),
                                  ("a", "geometrylib")))) == 2


def test_the_reader_sees_lazy_relative_and_string_imports(tmp_path: Path) -> None:
    pkg = tmp_path / "pipelines"
    pkg.mkdir()
    (pkg / "x.py").write_text(
        "import importlib\nfrom . import y\nfrom .y import z as w\n"
        "def f():\n    import fem.mesh\n    from asymgear.ltca import plane\n"
        "    return importlib.import_module('pipelines.cli'), {'k': 'asymgear.dynamics'}\n"
    )
    modules = frozenset({"asymgear.pipelines.y", "asymgear.ltca.plane", "asymgear.dynamics"})
    got = [(i.target, i.line) for i in read_imports(pkg / "x.py", "asymgear.pipelines.x", modules)]
    assert sorted(got) == sorted([
        ("importlib", 1), ("asymgear.pipelines.y", 2), ("asymgear.pipelines.y", 3), ("fem.mesh", 5),
        ("asymgear.ltca.plane", 6), ("pipelines.cli", 7),
    ])
    assert [str(i) for i in bare_imports(read_imports(pkg / "x.py", "asymgear.pipelines.x", modules))][0].endswith(
        "x.py:5: asymgear.pipelines.x imports fem.mesh")


def test_module_names_map_to_files_as_the_source_digest_does() -> None:
    modules = project_modules()
    assert {"asymgear", "asymgear.ltca.plane", "asymgear.pipelines.commands.common", "asymgear.fem"} <= set(modules)
    assert modules["asymgear.ltca.plane"] == ROOT / "ltca" / "plane.py"
    assert all(module_file(name) == path for name, path in modules.items())


# --- the repository ------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def imports() -> list[Import]:
    return repository_imports()


def test_no_import_circle(imports: list[Import]) -> None:
    found = cycles(import_graph(imports))
    assert not found, "import circles:\n" + "\n".join(" -> ".join(c) for c in found)


@pytest.mark.parametrize("rule", [
    commands_importing_commands, pipelines_importing_commands, stages_importing_upwards, bare_imports,
], ids=lambda rule: rule.__name__)
def test_no_import_breaks_the_rule(rule: Callable[[list[Import]], list[Import]], imports: list[Import]) -> None:
    found = rule(imports)
    assert not found, "\n".join(map(str, found))
