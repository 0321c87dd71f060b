"""The package's shape (docs/ARCHITECTURE.md): one folder per capability above shared layers,
every import pointing down the layer order or within a folder, no import cycle, and no two
modules with the same file name."""

from __future__ import annotations

import ast
from collections import Counter
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "ikbench"

# Lowest first. A module of a layer imports only modules of its own or a lower layer.
LAYERS = [
    ("untrusted", "yaml_bounds"),
    ("config", "storage", "kinematics"),
    ("solvers", "statistics"),
    ("paper",),
    ("rendering",),
    ("discrepancy",),
    ("report",),
    ("studies", "league"),
    ("pipeline", "cli"),
    ("__init__", "__main__"),
]
RANK = {place: rank for rank, places in enumerate(LAYERS) for place in places}


def _module(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_module(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def _place(module: str) -> str:
    """The top-level place of a module: its folder below ikbench/, or its own name."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def _imports(module: str) -> set[str]:
    """The ikbench modules a module's import statements name (function-level ones too)."""
    found = set()
    for node in ast.walk(ast.parse(MODULES[module].read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            named = {f"{node.module}.{a.name}" for a in node.names} & set(MODULES)
            found.update(named or {node.module})
    return {m for m in found if m in MODULES and m != module}


def test_every_place_has_a_layer():
    places = {_place(m) for m in MODULES}
    assert places <= set(RANK), sorted(places - set(RANK))


def test_no_module_imports_upward():
    upward = [
        f"{module} -> {target}"
        for module in MODULES
        for target in _imports(module)
        if RANK[_place(target)] > RANK[_place(module)]
    ]
    assert upward == []


def test_no_import_cycle():
    graph = {m: _imports(m) for m in MODULES}
    state: dict[str, int] = {}

    def visit(node: str, path: list[str]) -> None:
        state[node] = 1
        for target in sorted(graph[node]):
            if state.get(target) == 1:
                pytest.fail("import cycle: " + " -> ".join([*path, node, target]))
            if target not in state:
                visit(target, [*path, node])
        state[node] = 2

    for module in sorted(graph):
        if module not in state:
            visit(module, [])


def test_no_two_modules_share_a_file_name():
    names = Counter(p.name for p in PACKAGE.rglob("*.py") if p.name != "__init__.py")
    assert sorted(n for n, count in names.items() if count > 1) == []


def test_the_checks_see_a_planted_upward_import(tmp_path, monkeypatch):
    """The layer check is not vacuous: storage importing the report is found."""
    planted = tmp_path / "ikbench" / "storage" / "planted.py"
    planted.parent.mkdir(parents=True)
    planted.write_text("from ikbench.report import paper_report\n", encoding="utf-8")
    monkeypatch.setitem(MODULES, "ikbench.storage.planted", planted)
    assert _imports("ikbench.storage.planted") == {"ikbench.report.paper_report"}
    assert RANK[_place("ikbench.report.paper_report")] > RANK[_place("ikbench.storage.planted")]


def test_every_module_imports():
    """Every module of the package imports (a module run as a program, __main__ and the xacro
    child, only parses): no import names a module or a name that is not there."""
    import importlib

    for module, path in MODULES.items():
        if module.endswith(("__main__", "xacro_child")):
            ast.parse(path.read_text(encoding="utf-8"))
            continue
        importlib.import_module(module)
