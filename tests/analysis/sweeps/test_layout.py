"""The package's layout: one job per module, imports pointing one way, no pyplot."""

from __future__ import annotations

import ast
from pathlib import Path

import analysis.sweeps

PACKAGE = Path(analysis.sweeps.__file__).parent

ORDER = ("budget", "spec", "define", "contenders", "rest", "stats", "results", "evaluate", "start",
         "cache", "distributed",
         "run", "plots", "files", "cli", "__init__", "__main__")
"""The modules from the bottom up: each imports only modules before it."""


def _runtime_nodes(tree: ast.AST):
    """The nodes of a module outside ``if TYPE_CHECKING:`` blocks (annotations only)."""
    for node in ast.iter_child_nodes(tree):
        if isinstance(node, ast.If) and getattr(node.test, "id", None) == "TYPE_CHECKING":
            continue
        yield node
        yield from _runtime_nodes(node)


def _imports(path: Path) -> tuple[set[str], set[str]]:
    """(sibling modules, absolute modules) a module of the package imports at run time."""
    siblings, absolute = set(), set()
    for node in _runtime_nodes(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level == 1:
                siblings.update([node.module] if node.module else [a.name for a in node.names])
            elif node.level == 0 and node.module:
                absolute.add(node.module)
                if node.module == "analysis.sweeps":
                    siblings.update(a.name for a in node.names)
                elif node.module.startswith("analysis.sweeps."):
                    siblings.add(node.module.split(".")[2])
        elif isinstance(node, ast.Import):
            absolute.update(a.name for a in node.names)
    return siblings, absolute


def test_every_module_is_listed_and_short():
    modules = {p.stem for p in PACKAGE.glob("*.py")}
    assert modules == set(ORDER)
    for p in PACKAGE.glob("*.py"):
        assert len(p.read_text().splitlines()) < 600, p.name


def test_imports_point_one_way():
    for name in ORDER:
        siblings, _ = _imports(PACKAGE / f"{name}.py")
        later = {s for s in siblings if s in ORDER and ORDER.index(s) >= ORDER.index(name)}
        assert not later, f"{name} imports {later}"


def test_no_pyplot():
    for p in PACKAGE.glob("*.py"):
        _, absolute = _imports(p)
        text = p.read_text()
        assert "matplotlib.pyplot" not in absolute and "matplotlib.use(" not in text, p.name


def test_public_api_is_importable():
    assert len(set(analysis.sweeps.__all__)) == len(analysis.sweeps.__all__)
    for name in analysis.sweeps.__all__:
        assert hasattr(analysis.sweeps, name), name
