"""The packages stand in layers: an import only ever points down, and no two modules import
each other in a ring.

Ground up: domains < planning, sim (side by side, never each other) < skills < agent.
Every import counts, also one inside a function or under `if TYPE_CHECKING:`, read with
`ast` from the source files, so a lazy import cannot hide an upward dependency.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LAYER = {"domains": 0, "planning": 1, "sim": 1, "skills": 2, "agent": 3}


def _modules() -> dict[str, Path]:
    mods: dict[str, Path] = {}
    for package in LAYER:
        for path in (ROOT / package).rglob("*.py"):
            parts = path.relative_to(ROOT).with_suffix("").parts
            if parts[-1] == "__init__":
                parts = parts[:-1]
            mods[".".join(parts)] = path
    return mods


MODULES = _modules()


def _imported(name: str, path: Path) -> set[str]:
    """Every project module `name` imports (resolved to the longest existing module name)."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        targets: list[str] = []
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            targets = [module] + [f"{module}.{a.name}" for a in node.names]
        for target in targets:
            while target and target not in MODULES:
                target = target.rpartition(".")[0]
            if target and target != name:
                found.add(target)
    return found


GRAPH = {name: _imported(name, path) for name, path in MODULES.items()}


def _top(module: str) -> str:
    return module.split(".")[0]


def test_every_package_is_known() -> None:
    assert {_top(m) for m in MODULES} == set(LAYER)
    for sub in ("agent.kb", "agent.cli", "agent.bench"):
        assert sub in MODULES, f"{sub} is missing"


@pytest.mark.parametrize("module", sorted(MODULES))
def test_imports_point_down(module: str) -> None:
    here = _top(module)
    bad = []
    for target in sorted(GRAPH[module]):
        there = _top(target)
        if there == here:
            continue
        if LAYER[there] >= LAYER[here]:
            bad.append(target)
    assert not bad, f"{module} imports {bad}: not below layer {here!r}"


def test_no_import_cycle() -> None:
    """Tarjan's strongly connected components over the module graph: all of size one."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    cycles: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in GRAPH[v]:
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
                cycles.append(sorted(component))

    for v in sorted(GRAPH):
        if v not in index:
            visit(v)
    assert not cycles, f"import cycles: {cycles}"


def test_checker_sees_imports_inside_functions(tmp_path: Path) -> None:
    """The reader finds a lazy import, so the rule above cannot be dodged by one."""
    source = tmp_path / "lazy.py"
    source.write_text("def f():\n    from agent.episode import run_episode\n", encoding="utf-8")
    assert "agent.episode" in _imported("domains.lazy", source)
