"""The layering and house rules of docs/architecture.md, checked on the source.

Every import counts, at module level or inside a function; ``from pkg import name``
counts as an import of the submodule ``pkg.name`` when there is one.
"""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from functools import cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("model", "fuzzy", "tuning", "analysis")
MAX_LINES = 900
MAX_SINGLE_JOB_LINES = 600

LAYERS = (
    ("workbench", ("model.workbench",)),
    ("fuzzy core", ("fuzzy",)),
    ("vehicle", ("model",)),
    ("controllers", ("model.controllers",)),
    ("tuning", ("tuning",)),
    ("analysis", ("analysis",)),
)
"""The layers, bottom first: a module imports only its own layer and the layers below,
except that the fuzzy core imports nothing but :mod:`model.workbench.validation` and
the vehicle nothing of the fuzzy core (checked separately)."""


def _name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


@cache
def _all_modules() -> dict[str, Path]:
    return {_name(p): p for package in PACKAGES for p in sorted((ROOT / package).rglob("*.py"))}


def _modules(package: str) -> list[Path]:
    return sorted((ROOT / package).rglob("*.py"))


@cache
def _tree(path: Path) -> ast.Module:
    return ast.parse(path.read_text(), str(path))


def _resolve(node: ast.ImportFrom, path: Path) -> str:
    if not node.level:
        return node.module or ""
    parts = path.relative_to(ROOT).with_suffix("").parts
    base = parts[:len(parts) - node.level]
    return ".".join(base + ((node.module,) if node.module else ()))


@cache
def _imported(path: Path) -> frozenset[str]:
    """The in-repo modules a file imports (relative imports resolved)."""
    known = _all_modules()
    out = set()
    for node in ast.walk(_tree(path)):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            mod = _resolve(node, path)
            out.add(mod)
            out.update(f"{mod}.{a.name}" for a in node.names if f"{mod}.{a.name}" in known)
    return frozenset(m for m in out if m in known and m != _name(path))


def _layer(module: str) -> int:
    best, index = -1, -1
    for i, (_, prefixes) in enumerate(LAYERS):
        for prefix in prefixes:
            if (module == prefix or module.startswith(prefix + ".")) and len(prefix) > best:
                best, index = len(prefix), i
    return index


def _is_cli(path: Path) -> bool:
    """A command-line module: ``__main__`` or a module with a top-level ``main(argv)``."""
    if path.stem == "__main__":
        return True
    return any(isinstance(n, ast.FunctionDef) and n.name == "main" for n in _tree(path).body)


@pytest.mark.parametrize("package", PACKAGES)
def test_no_module_over_900_lines(package):
    long = {str(p.relative_to(ROOT)): n for p in _modules(package)
            if (n := len(p.read_text().splitlines())) > MAX_LINES}
    assert not long, f"modules over {MAX_LINES} lines: {long}"


def test_no_import_cycles():
    graph = {name: _imported(path) for name, path in _all_modules().items()}
    index, low, stack, on_stack, cycles = {}, {}, [], set(), []

    def visit(v):  # Tarjan's strongly connected components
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
            group = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                cycles.append(sorted(group))

    sys.setrecursionlimit(max(sys.getrecursionlimit(), 10_000))
    for v in sorted(graph):
        if v not in index:
            visit(v)
    assert not cycles, f"import cycles: {cycles}"


def test_every_import_points_down_the_layers():
    bad = {}
    for name, path in _all_modules().items():
        mine = _layer(name)
        up = sorted(m for m in _imported(path) if _layer(m) > mine)
        if up:
            bad[name] = up
    assert not bad, f"imports of a higher layer: {bad}"


TUNING_READERS = ("tuning.results", "tuning.result_kinds", "tuning.seeds.summary",
                  "tuning.pareto.files", "tuning.optimisers.benchmark_files")
"""The modules through which analysis reads tuning results (``abc_result.json``, seeds
folders, ``pareto.json``, ``abc_benchmarks.json``); none of them imports the tuning machinery."""

RETUNING = {"analysis.sensitivity": ("tuning.job", "tuning.settings"),
            "analysis.published.tuning_summaries": ("tuning.settings", "tuning.tune",
                                                    "tuning.evaluation")}
"""The analysis packages (or modules) that run the tuning library, and what of it they may
call beyond :data:`TUNING_READERS`: the sensitivity study runs tuning jobs
(``docs/sensitivity.md``); the published bound study simulates the untuned bound-corner
controller in the main job's closed loop (``docs/results.md``)."""


def _allowed_tuning(module: str) -> tuple[str, ...]:
    extra = [m for package, ms in RETUNING.items()
             if module == package or module.startswith(package + ".") for m in ms]
    return TUNING_READERS + tuple(extra)


def test_analysis_reads_tuning_results_only_through_their_readers():
    known = _all_modules()
    bad = {name: sorted(m for m in _imported(path) if m.split(".")[0] == "tuning"
                        and m not in _allowed_tuning(name))
           for name, path in known.items() if name.split(".")[0] == "analysis"}
    assert not {k: v for k, v in bad.items() if v}
    heavy = {"tuning.tune", "tuning.job", "tuning.closed_loop", "tuning.lqr_loop", "tuning.online"}
    for reader in TUNING_READERS:
        assert not _imported(known[reader]) & heavy, reader
    # the re-tuning packages do import the job entry point (else the exception is stale)
    for package, modules in RETUNING.items():
        imported = set().union(*(_imported(p) for n, p in known.items()
                                 if n == package or n.startswith(package + ".")))
        assert set(modules) <= imported, (package, sorted(set(modules) - imported))
    assert _allowed_tuning("analysis.comparison.run") == TUNING_READERS
    assert "tuning.job" in _allowed_tuning("analysis.sensitivity.study")


def test_the_vehicle_imports_nothing_of_the_fuzzy_core():
    vehicle = LAYERS.index(("vehicle", ("model",)))
    bad = {name: sorted(m for m in _imported(path) if m.split(".")[0] == "fuzzy")
           for name, path in _all_modules().items() if _layer(name) == vehicle}
    assert not {k: v for k, v in bad.items() if v}


@pytest.mark.slow
def test_fuzzy_core_is_independent_of_the_plant():
    bad = {}
    for p in _modules("fuzzy"):
        others = sorted(m for m in _imported(p) if not m.startswith("fuzzy")
                        and m not in ("model", "model.workbench", "model.workbench.validation"))
        if others:
            bad[str(p.relative_to(ROOT))] = others
    assert not bad
    # and importing the package pulls in nothing of the plant (model.workbench.validation is
    # the standard-library-only helper module every settings object shares)
    assert not _imported(ROOT / "model" / "workbench" / "validation.py")
    code = ("import sys, fuzzy; print(sorted(m for m in sys.modules if m.startswith('model.')"
            " and m not in ('model.workbench', 'model.workbench.validation')))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"


def test_no_private_names_across_modules():
    """No ``from other import _name`` and no ``other._name`` of an imported in-repo module."""
    known = _all_modules()
    bad = []
    for name, path in known.items():
        aliases = {}
        for node in ast.walk(_tree(path)):
            if isinstance(node, ast.ImportFrom):
                mod = _resolve(node, path)
                for a in node.names:
                    full = f"{mod}.{a.name}"
                    if full in known:
                        aliases[a.asname or a.name] = full
                    elif mod in known and mod != name and a.name.startswith("_") \
                            and not a.name.startswith("__"):
                        bad.append(f"{name}: from {mod} import {a.name}")
            elif isinstance(node, ast.Import):
                for a in node.names:
                    if a.asname and a.name in known:
                        aliases[a.asname] = a.name
        for node in ast.walk(_tree(path)):
            if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
                    and node.value.id in aliases and node.attr.startswith("_")
                    and not node.attr.startswith("__") and aliases[node.value.id] != name):
                bad.append(f"{name}: {aliases[node.value.id]}.{node.attr}")
    assert not bad, "private names used across modules:\n" + "\n".join(sorted(set(bad)))


def test_no_library_module_imports_a_command_line_module():
    known = _all_modules()
    clis = {name for name, path in known.items() if _is_cli(path)}
    bad = {name: sorted(_imported(path) & clis) for name, path in known.items()
           if name not in clis and _imported(path) & clis}
    assert not bad, f"library modules importing a command line: {bad}"


@pytest.mark.parametrize("package", PACKAGES)
def test_figures_never_go_through_pyplot(package):
    bad = [str(p.relative_to(ROOT)) for p in _modules(package)
           if "matplotlib.use(" in p.read_text() or "matplotlib.pyplot" in p.read_text()]
    assert not bad, f"pyplot or matplotlib.use in {bad}: build on matplotlib.figure.Figure"


@pytest.mark.parametrize("package", PACKAGES + ("bench", "tests", "examples"))
def test_sources_cite_the_paper_and_docs_not_the_spec(package):
    bad = [str(p.relative_to(ROOT)) for p in sorted((ROOT / package).rglob("*.py"))
           if p.resolve() != Path(__file__).resolve() and re.search(r"\bSPEC\b", p.read_text())]
    assert not bad, f"'SPEC' cited in {bad}: cite the paper's equation and the docs/ page"


@pytest.mark.parametrize("folder", ["bench", "examples"])
def test_scripts_do_not_edit_sys_path(folder):
    bad = [p.name for p in sorted((ROOT / folder).glob("*.py"))
           if "sys.path" in p.read_text()]
    assert not bad
