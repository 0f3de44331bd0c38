"""The layering and house rules of docs/architecture.md, checked on the source."""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("model", "fuzzy", "tuning", "analysis")
MAX_LINES = 900


def _modules(package: str) -> list[Path]:
    return sorted((ROOT / package).rglob("*.py"))


def _imported(path: Path) -> set[str]:
    """Absolute names of the in-repo modules a file imports (relative imports resolved)."""
    tree = ast.parse(path.read_text(), str(path))
    parts = path.relative_to(ROOT).with_suffix("").parts
    package = parts[:-1] if parts[-1] != "__init__" else parts[:-1]
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[:len(package) - node.level + 1]
                mod = ".".join(base + ((node.module,) if node.module else ()))
            else:
                mod = node.module or ""
            out.add(mod)
            out.update(f"{mod}.{a.name}" for a in node.names)
    return {m for m in out if m.split(".")[0] in PACKAGES}


@pytest.mark.parametrize("package", PACKAGES)
def test_no_module_over_900_lines(package):
    long = {str(p.relative_to(ROOT)): n for p in _modules(package)
            if (n := len(p.read_text().splitlines())) > MAX_LINES}
    assert not long, f"modules over {MAX_LINES} lines: {long}"


def test_model_is_the_bottom_layer():
    bad = {str(p.relative_to(ROOT)): sorted(m for m in _imported(p) if not m.startswith("model"))
           for p in _modules("model")}
    assert not {k: v for k, v in bad.items() if v}


def test_fuzzy_core_is_independent_of_the_plant():
    bad = {}
    for p in _modules("fuzzy"):
        if p.name == "abcf.py":
            continue
        others = sorted(m for m in _imported(p) if not m.startswith("fuzzy")
                        and not m.startswith("model.validation"))
        if others:
            bad[str(p.relative_to(ROOT))] = others
    assert not bad
    # and importing the package pulls in nothing of the plant (model.validation is the
    # standard-library-only helper module every settings object shares)
    assert not _imported(ROOT / "model" / "validation.py")
    code = ("import sys, fuzzy; print(sorted(m for m in sys.modules if m.startswith('model.')"
            " and m != 'model.validation'))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"


def test_analysis_reads_tuning_only_through_its_results_module():
    bad = {}
    for p in _modules("analysis"):
        tuning = sorted(m for m in _imported(p)
                        if m.startswith("tuning") and not m.startswith("tuning.results")
                        and m != "tuning")
        if tuning or "tuning" in _imported(p):
            bad[str(p.relative_to(ROOT))] = tuning or ["tuning"]
    assert not bad


@pytest.mark.parametrize("package", PACKAGES)
def test_figures_never_go_through_pyplot(package):
    bad = [str(p.relative_to(ROOT)) for p in _modules(package)
           if "matplotlib.use(" in p.read_text() or "matplotlib.pyplot" in p.read_text()]
    assert not bad, f"pyplot or matplotlib.use in {bad}: build on matplotlib.figure.Figure"


@pytest.mark.parametrize("package", PACKAGES + ("bench", "tests"))
def test_sources_cite_the_paper_and_docs_not_the_spec(package):
    bad = [str(p.relative_to(ROOT)) for p in sorted((ROOT / package).rglob("*.py"))
           if p.resolve() != Path(__file__).resolve() and re.search(r"\bSPEC\b", p.read_text())]
    assert not bad, f"'SPEC' cited in {bad}: cite the paper's equation and the docs/ page"


def test_bench_scripts_do_not_edit_sys_path():
    bad = [p.name for p in sorted((ROOT / "bench").glob("*.py"))
           if "sys.path" in p.read_text()]
    assert not bad
