"""The packages' import graph, every import counted (inside functions and under
``TYPE_CHECKING`` too): no cycle between modules, and the layers of docs/DESIGN.md section 2."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from tests.conftest import REPO

PACKAGES = ("asppomdp", "reasoning", "pomdp", "robot", "bt")


def _modules() -> dict[str, Path]:
    out = {}
    for pkg in PACKAGES:
        for path in (REPO / pkg).rglob("*.py"):
            parts = path.relative_to(REPO).with_suffix("").parts
            name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
            out[name] = path
    return out


def _imported(path: Path, name: str) -> set[str]:
    """Every module name ``path`` imports (and, for ``from m import x``, ``m.x``)."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()

    def visit(node: ast.AST) -> None:
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            found.add(module)
            found.update(f"{module}.{a.name}" for a in node.names)
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(ast.parse(path.read_text(encoding="utf-8")))
    return found


def _graph() -> dict[str, set[str]]:
    modules = _modules()
    graph: dict[str, set[str]] = {}
    for name, path in modules.items():
        deps = set()
        for d in _imported(path, name):
            while d and d not in modules:
                d = d.rpartition(".")[0]
            if d and d != name:
                deps.add(d)
        graph[name] = deps
    return graph


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_no_import_cycle_between_modules():
    assert _cycles(_graph()) == []


def test_the_cycle_finder_finds_one():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


# Layers, lowest first: a module imports only its own layer and the ones below. The longest
# prefix of a module's name places it.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("asppomdp",),  # foundation: errors, files, grid geometry, settings, the sensing schema
    ("reasoning", "pomdp", "robot"),  # the KB; the POMDPs; the world, backends and vision
    ("bt",),  # the executive: tree, behaviours, mission, knowledge, human, scene, streams
    ("bt.record",),  # run recording and viewing
    ("bt.runner",),  # one mission, built from a scenario and run
    ("bt.experiments", "bt.check", "bt.calibration"),  # what runs missions by the many
    ("bt.explain",),  # a mission run again, to explain it
    ("bt.cli",),  # the command line
    ("asppomdp.api", "asppomdp.pytest_plugin", "asppomdp.__main__"),  # the entry points
)
# Within the second layer, and inside calibration: who never imports whom
NEVER = {
    "pomdp": ("robot", "reasoning"),
    "reasoning": ("pomdp", "robot"),
    "robot": ("pomdp",),
    "bt.calibration.rigs": ("pomdp", "bt.calibration.fit"),
}


def _prefix(name: str, prefixes) -> str | None:
    best = None
    for p in prefixes:
        if (name == p or name.startswith(p + ".")) and (best is None or len(p) > len(best)):
            best = p
    return best


def layer(name: str) -> int:
    """The index in ``LAYERS`` of the module ``name``."""
    prefix = _prefix(name, [p for group in LAYERS for p in group])
    assert prefix is not None, name
    return next(i for i, group in enumerate(LAYERS) if prefix in group)


def _violations(graph: dict[str, set[str]]) -> list[tuple[str, str]]:
    bad = []
    for name, deps in sorted(graph.items()):
        never = NEVER.get(_prefix(name, NEVER) or "", ())
        for d in sorted(deps):
            if layer(d) > layer(name) or _prefix(d, never):
                bad.append((name, d))
    return bad


def test_layers():
    """Every import goes down the layers or stays in its own (docs/DESIGN.md section 2)."""
    assert _violations(_graph()) == []


def test_every_module_has_a_layer():
    for name in _graph():
        assert 0 <= layer(name) < len(LAYERS), name


@pytest.mark.parametrize(
    ("graph", "bad"),
    [
        ({"pomdp.a": {"bt.mission"}, "bt.mission": set()}, [("pomdp.a", "bt.mission")]),
        ({"robot.a": {"pomdp.b"}, "pomdp.b": set()}, [("robot.a", "pomdp.b")]),
        ({"bt.runner": {"bt.cli.run"}, "bt.cli.run": {"bt.runner"}}, [("bt.runner", "bt.cli.run")]),
        (
            {
                "bt.calibration.rigs.views": {"bt.calibration.fit.model"},
                "bt.calibration.fit.model": set(),
            },
            [("bt.calibration.rigs.views", "bt.calibration.fit.model")],
        ),
        (
            {
                "asppomdp.api": {"bt.runner"},
                "bt.runner": {"asppomdp.errors"},
                "asppomdp.errors": set(),
            },
            [],
        ),
    ],
)
def test_the_layer_check_finds_upward_imports(graph, bad):
    assert _violations(graph) == bad
