"""The package's shape: no import cycles, no module past ~700 lines, Exudyn only in its
engine's package, engines independent of their callers, the public API importable."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import railmbs

PACKAGE = Path(railmbs.__file__).parent
MAX_LINES = 700
LONG_MODULES: dict[str, str] = {}
"""Modules allowed past MAX_LINES, each with its reason."""


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}
SCRIPTS = {f"validation/{p.name}": p for p in sorted((PACKAGE.parent / "validation").glob("*.py"))}
"""The validation scripts: held to the same line limit (one job a module)."""


def imports_of(name: str) -> set[str]:
    """Every railmbs module ``name`` imports, at the top or inside a function."""
    path = MODULES[name]
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            # "from railmbs.track import loader" imports the submodule railmbs.track.loader
            targets = [f"{mod}.{a.name}" if f"{mod}.{a.name}" in MODULES else mod
                       for a in node.names]
        else:
            continue
        out.update(t for t in targets if t in MODULES and t != name)
    return out


GRAPH = {name: imports_of(name) for name in MODULES}


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in graph:
        if v not in index:
            visit(v)
    return found


class TestImports:
    def test_valid_no_import_cycles(self):
        assert cycles(GRAPH) == []

    def test_invalid_cycle_is_found(self):
        """The cycle finder itself: a → b → c → a is reported, d → a is not part of it."""
        graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
        assert cycles(graph) == [["a", "b", "c"]]

    def test_valid_graph_sees_function_level_imports(self):
        # the command modules import the packages inside their functions
        assert "railmbs.engines.base" in GRAPH["railmbs.cli.run"]
        assert "railmbs.io.resultfiles" in GRAPH["railmbs.cli.run"]

    @pytest.mark.parametrize("name", [n for n in MODULES if n.startswith("railmbs.engines")])
    def test_valid_engines_do_not_import_their_callers(self, name):
        callers = [m for m in GRAPH[name]
                   if m.startswith(("railmbs.analysis", "railmbs.cli")) or m == "railmbs"]
        assert callers == [], f"{name} imports {callers}"

    @pytest.mark.parametrize("name", sorted(MODULES))
    def test_valid_exudyn_only_in_its_engine(self, name):
        if name.startswith("railmbs.engines.exudyn"):
            return
        tree = ast.parse(MODULES[name].read_text(encoding="utf-8"))
        used = [n for n in ast.walk(tree)
                if isinstance(n, ast.Import) and any(a.name.split(".")[0] == "exudyn"
                                                     for a in n.names)
                or isinstance(n, ast.ImportFrom) and (n.module or "").split(".")[0] == "exudyn"]
        assert used == [], f"{name} imports exudyn at line {used[0].lineno if used else 0}"


class TestModuleSize:
    @pytest.mark.parametrize("name", sorted(MODULES) + sorted(SCRIPTS))
    def test_valid_module_size(self, name):
        lines = len({**MODULES, **SCRIPTS}[name].read_text(encoding="utf-8").splitlines())
        if name in LONG_MODULES:
            return
        assert lines <= MAX_LINES, (f"{name} has {lines} lines (> {MAX_LINES}): usually two "
                                    "concepts; split it along them")


class TestPublicApi:
    @pytest.mark.parametrize("name", ["load", "simulate", "Model", "Body", "Link",
                                      "LinearLaw", "BilinearLaw", "DryFrictionLaw",
                                      "CarterCreepLaw", "Track", "load_track", "RunSettings",
                                      "Results", "Assembly", "Equations", "ENGINES",
                                      "get_engine", "register_engine", "Engine"])
    def test_valid_importable_from_railmbs(self, name):
        assert hasattr(railmbs, name) and name in railmbs.__all__
