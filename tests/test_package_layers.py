"""The package layers: no import cycle between AHEAD's packages, and the core stays I/O-free.

Every import counts, including those under ``TYPE_CHECKING`` and inside functions: a cycle hidden in
a function is still a cycle a newcomer has to untangle.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "ahead"


def unit(module: str) -> str | None:
    """The layer a module belongs to: ``ahead.<package>`` (or a top-level module ``ahead.<name>``)."""
    parts = module.split(".")
    if parts[0] != "ahead" or len(parts) < 2:
        return None
    return ".".join(parts[:2])


def imports() -> dict[str, set[str]]:
    """Layer -> the layers it imports."""
    graph: dict[str, set[str]] = {}
    for path in PACKAGE.rglob("*.py"):
        rel = path.relative_to(ROOT).with_suffix("")
        module = ".".join(rel.parts).removesuffix(".__init__")
        me = unit(module)
        if me is None:
            continue
        targets = graph.setdefault(me, set())
        package = module if path.name == "__init__.py" else module.rsplit(".", 1)[0]
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            names: list[str] = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    up = package.split(".")[: len(package.split(".")) - node.level + 1]
                    base = ".".join([*up, base] if base else up)
                names = [base] + ([f"{base}.{a.name}" for a in node.names] if base == "ahead" else [])
            for name in names:
                other = unit(name)
                if other is not None and other != me:
                    targets.add(other)
    return graph


def cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One cycle of the graph, if it has any."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(n: str) -> list[str] | None:
        state[n] = 1
        stack.append(n)
        for m in sorted(graph.get(n, ())):
            if state.get(m) == 1:
                return [*stack[stack.index(m) :], m]
            if m not in state and (found := visit(m)) is not None:
                return found
        stack.pop()
        state[n] = 2
        return None

    for n in sorted(graph):
        if n not in state and (found := visit(n)) is not None:
            return found
    return None


def test_the_detector_finds_a_cycle() -> None:
    assert cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert cycle({"a": {"b"}, "b": set()}) is None


def test_no_import_cycle_between_packages() -> None:
    found = cycle(imports())
    assert found is None, "import cycle: " + " -> ".join(found or [])


@pytest.mark.parametrize("layer", ["ahead.core", "ahead.protocol", "ahead.motion", "ahead.control"])
def test_the_lower_layers_know_nothing_of_the_service(layer: str) -> None:
    above = {"ahead.server", "ahead.pipeline", "ahead.plugins", "ahead.cli", "ahead.study", "ahead.collect"}
    assert not imports().get(layer, set()) & above
