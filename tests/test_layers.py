"""The house rules, read from the source (ast): data flows one way, no import cycles (function-
local imports included), each layer imports only what lies below it, modules stay small."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
MODULES = {f"hom.{p.stem}": p for p in (ROOT / "hom").glob("*.py") if p.stem not in ("__init__", "__main__")}
MODULES |= {f"hom.kernels.{p.stem}": p for p in (ROOT / "kernels").glob("*.py") if p.stem != "__init__"}


def imports(path: Path) -> set[str]:
    """Every hom module a file imports, at any depth (function-local imports too)."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module:
            names = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
        else:
            continue
        found |= {n for n in names if n in MODULES}
    return found


GRAPH = {name: imports(path) - {name} for name, path in MODULES.items()}

#: module -> modules it must never import (directly); with no cycles this fixes the direction.
FORBIDDEN = {
    "hom.analysis": {"hom.engine", "hom.batch", "hom.runner", "hom.sweep", "hom.rerun", "hom.device", "hom.plan", "hom.cli"},
    "hom.distinguish": {"hom.engine", "hom.batch", "hom.runner", "hom.sweep", "hom.rerun", "hom.device", "hom.plan"},
    "hom.engine": {"hom.sweep", "hom.runner", "hom.plan", "hom.store", "hom.config", "hom.rerun", "hom.analysis",
                   "hom.batch"},
    "hom.batch": {"hom.sweep", "hom.runner", "hom.plan", "hom.store", "hom.config", "hom.rerun", "hom.analysis"},
    "hom.classify": {"hom.engine", "hom.batch", "hom.device", "hom.runner", "hom.numerics"},
    "hom.plots": {"hom.engine", "hom.batch", "hom.runner", "hom.sweep", "hom.rerun", "hom.device", "hom.plan", "hom.store"},
    "hom.config": {"hom.engine", "hom.device", "hom.runner", "hom.plan", "hom.store", "hom.sweep"},
    "hom.plan": {"hom.engine", "hom.runner", "hom.store", "hom.sweep", "hom.rerun"},
    "hom.store": {"hom.engine", "hom.runner", "hom.sweep", "hom.rerun", "hom.analysis"},
    "hom.runner": {"hom.sweep", "hom.rerun", "hom.analysis", "hom.cli"},
    "hom.numerics": {"hom.device", "hom.engine"},
    "hom.calibration": {"hom.engine", "hom.runner", "hom.sweep", "hom.rerun"},
}


def test_no_import_cycle():
    state = {}

    def visit(node, path):
        state[node] = "open"
        for nxt in GRAPH.get(node, ()):
            if state.get(nxt) == "open":
                pytest.fail("import cycle: " + " -> ".join(path + [nxt]))
            if nxt not in state:
                visit(nxt, path + [nxt])
        state[node] = "done"

    for name in GRAPH:
        if name not in state:
            visit(name, [name])


@pytest.mark.parametrize("module", sorted(FORBIDDEN))
def test_layer_imports_only_what_lies_below(module):
    assert not GRAPH[module] & FORBIDDEN[module], GRAPH[module] & FORBIDDEN[module]


def test_kernels_import_nothing_of_the_host():
    for name, deps in GRAPH.items():
        if name.startswith("hom.kernels."):
            assert all(d.startswith("hom.kernels.") for d in deps), (name, deps)


def test_modules_stay_small():
    big = {name: n for name, path in MODULES.items()
           if name != "hom.kernels.bessel" and (n := len(path.read_text().splitlines())) > 400}
    assert not big, big


def test_the_graph_is_read():
    assert "hom.batch" in GRAPH["hom.runner"] and "hom.engine" in GRAPH["hom.batch"]
    assert "hom.kernels.walker" in GRAPH["hom.engine"]
