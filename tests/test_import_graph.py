"""No import cycle in src/tramdyn, function-level imports included (issue 20).

The graph has an edge from module A to module B when A imports B anywhere (at the top or inside
a function; ``from pkg import name`` counts as importing ``pkg.name`` when that is a module,
else ``pkg``). Package ``__init__`` modules that only re-export are left out of the cycle search
(importing ``a.b.c`` runs them, but they do not import back).
"""

from __future__ import annotations

import ast
from pathlib import Path

import tramdyn

PACKAGE_ROOT = Path(tramdyn.__file__).resolve().parent


def _modules() -> dict[str, Path]:
    out = {}
    for path in PACKAGE_ROOT.rglob("*.py"):
        parts = ["tramdyn", *path.relative_to(PACKAGE_ROOT).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _known(name: str, modules: dict[str, Path]) -> str | None:
    """The innermost module of ``name`` that exists (``a.b.func`` -> ``a.b``)."""
    while name and name not in modules:
        name = name.rpartition(".")[0]
    return name or None


def import_graph() -> dict[str, set[str]]:
    modules = _modules()
    graph: dict[str, set[str]] = {name: set() for name in modules}
    for name, path in modules.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    parents = package.split(".")[: len(package.split(".")) - node.level + 1]
                    base = ".".join([*parents, base] if base else parents)
                targets = [f"{base}.{alias.name}" for alias in node.names]
            for target in targets:
                module = _known(target, modules)
                if module and module != name and module.startswith("tramdyn"):
                    graph[name].add(module)
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), without the
    package ``__init__`` modules."""
    packages = {name for name, path in _modules().items() if path.name == "__init__.py"}
    graph = {k: {v for v in vs if v not in packages} for k, vs in graph.items()
             if k not in packages}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for other in graph[node]:
            if other not in index:
                visit(other)
                low[node] = min(low[node], low[other])
            elif other in on_stack:
                low[node] = min(low[node], index[other])
        if low[node] == index[node]:
            component = []
            while True:
                top = stack.pop()
                on_stack.discard(top)
                component.append(top)
                if top == node:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for node in graph:
        if node not in index:
            visit(node)
    return found


def test_the_checker_finds_a_cycle():
    graph = {"tramdyn.a": {"tramdyn.b"}, "tramdyn.b": {"tramdyn.c"}, "tramdyn.c": {"tramdyn.a"},
             "tramdyn.d": {"tramdyn.a"}}
    assert cycles(graph) == [["tramdyn.a", "tramdyn.b", "tramdyn.c"]]


def test_function_level_imports_are_edges():
    graph = import_graph()
    # reproduce imports figures at the top; sweep.study imports sweep.conclusions in a function
    assert "tramdyn.analysis.figures" in graph["tramdyn.analysis.reproduce"]
    assert "tramdyn.sweep.conclusions" in graph["tramdyn.sweep.study"]


def test_no_import_cycle_in_tramdyn():
    assert cycles(import_graph()) == []
