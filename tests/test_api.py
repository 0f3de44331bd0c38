"""One public namespace per package: ``__all__`` resolves, ``dir`` lists it, imports stay cheap."""

from __future__ import annotations

import ast
import importlib
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

LAZY_PACKAGES = ("model", "model.workbench", "model.compute", "model.roads", "model.evaluation",
                 "model.controllers", "tuning", "tuning.optimisers", "tuning.pareto",
                 "tuning.seeds", "tuning.studies", "analysis", "analysis.comparison",
                 "analysis.linear", "analysis.reporting", "analysis.diagrams", "analysis.sweeps",
                 "analysis.sensitivity", "model.verification")
"""Packages whose names load on first access (:func:`model.workbench.lazy_exports`)."""
PACKAGES = LAZY_PACKAGES + ("fuzzy",)

CURATED = ("model", "fuzzy", "tuning", "analysis", "analysis.sensitivity")
"""Packages exporting a chosen selection; every other package exports each of its library
modules' ``__all__`` whole, but for its command line (:func:`_is_command_line`)."""

NOT_EXPORTED = {"model.compute": {"kernel_source"}, "tuning.seeds": {"run_seeds_command"}}
"""Names of a module's ``__all__`` that its package leaves out: ``kernel_source`` is also the
name of a submodule (the import system would replace the package attribute by the module),
``run_seeds_command`` takes the parsed arguments of ``python -m tuning.abc --seeds``."""
EXTRA = {"model.workbench": {"lazy_exports"}}
"""Names a package defines itself rather than taking from a module."""
OWN_NAMESPACE = {
    "MANIFEST": {"analysis.comparison", "analysis.linear", "analysis.reporting",
                 "analysis.sweeps"},
    "OUTPUT_NAMES": {"analysis.comparison", "analysis.sweeps"},
    "csv_bytes": {"model.workbench", "analysis.comparison", "analysis.sweeps"},
    "write_pdf": {"model.workbench", "analysis.comparison"},
    "check_memory": {"model.workbench", "analysis.sweeps"},
    "probe_scheduler": {"model.workbench", "analysis.sweeps"},
    "seeds_spread": {"analysis.comparison", "analysis.sweeps"},
    "summarise": {"tuning.studies", "analysis", "analysis.sensitivity"},
    "STATISTICS": {"tuning.seeds", "analysis.comparison"},
    "summary_text": {"tuning", "analysis.comparison"},
    "seeds_summary_text": {"tuning.seeds", "analysis.reporting"},
}
"""Names that several packages export as different objects, each read through its own
package (``analysis.comparison.MANIFEST`` is ``comparison.manifest.json``,
``analysis.sweeps.MANIFEST`` the sweeps' manifest): a name listed here may differ between
the packages listed with it, and between no others."""


def _module_all(path: Path) -> list[str]:
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", None) == "__all__":
            return list(ast.literal_eval(node.value))
    raise AssertionError(f"{path.relative_to(ROOT)} has no literal __all__")


def _is_command_line(path: Path) -> bool:
    """A package's ``__main__`` or a module with a top-level ``main``: its command line, not
    part of its namespace (as ``tests/test_architecture.py`` tells them apart)."""
    return path.stem == "__main__" or any(isinstance(n, ast.FunctionDef) and n.name == "main"
                                          for n in ast.parse(path.read_text()).body)


def _directory(package: str) -> Path:
    return ROOT.joinpath(*package.split("."))


@pytest.mark.parametrize("package", PACKAGES)
def test_every_exported_name_resolves_and_is_listed_by_dir(package):
    pkg = importlib.import_module(package)
    assert len(pkg.__all__) == len(set(pkg.__all__)), "a name exported twice"
    missing = [name for name in pkg.__all__ if not hasattr(pkg, name)]
    assert not missing, f"{package}.__all__ names that do not resolve: {missing}"
    assert not set(pkg.__all__) - set(dir(pkg))


@pytest.mark.parametrize("package", LAZY_PACKAGES)
def test_an_unknown_name_raises_attribute_error(package):
    pkg = importlib.import_module(package)
    with pytest.raises(AttributeError, match="no_such_name"):
        pkg.no_such_name  # noqa: B018


@pytest.mark.parametrize("package", PACKAGES)
def test_no_exported_name_is_also_a_submodule(package):
    here = _directory(package)
    submodules = {p.stem for p in here.glob("*.py")} | {p.name for p in here.iterdir()
                                                       if (p / "__init__.py").exists()}
    pkg = importlib.import_module(package)
    assert not set(pkg.__all__) & submodules


@pytest.mark.parametrize("package", sorted(set(PACKAGES) - set(CURATED)))
def test_a_package_exports_its_modules_all(package):
    expected = set()
    for path in sorted(_directory(package).glob("*.py")):
        if path.stem != "__init__" and not _is_command_line(path):
            expected.update(_module_all(path))
    expected -= NOT_EXPORTED.get(package, set())
    expected |= EXTRA.get(package, set())
    assert set(importlib.import_module(package).__all__) == expected


def test_no_name_is_exported_by_two_packages_as_different_objects():
    seen: dict[str, tuple[str, object]] = {}
    clashes = []
    for package in PACKAGES:
        pkg = importlib.import_module(package)
        for name in pkg.__all__:
            value = getattr(pkg, name)
            if name in seen and seen[name][1] is not value \
                    and not {seen[name][0], package} <= OWN_NAMESPACE.get(name, set()):
                clashes.append(f"{name}: {seen[name][0]} and {package}")
            seen.setdefault(name, (package, value))
    assert not clashes, clashes


def test_importing_the_packages_loads_no_casadi_and_no_module():
    code = ("import sys; import " + ", ".join(LAZY_PACKAGES) + "; "
            "print(sorted(m for m in sys.modules if m.split('.')[0] in "
            "('casadi', 'numpy', 'scipy', 'matplotlib', 'control', 'pymoo'))); "
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('model', 'tuning', "
            "'analysis') "
            "and m not in " + repr(LAZY_PACKAGES) + "))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         check=True)
    assert out.stdout.split("\n")[:2] == ["[]", "[]"]


def test_a_name_is_cached_after_its_first_access():
    code = ("import sys, model; assert 'Parameters' not in vars(model); "
            "model.Parameters; assert 'Parameters' in vars(model); "
            "assert 'model.parameters' in sys.modules; assert 'casadi' not in sys.modules")
    subprocess.run([sys.executable, "-c", code], cwd=ROOT, check=True)


def test_the_main_job_is_two_names_away():
    """``python -m tuning.abc``'s job from the package namespace, as docs/api.md shows it."""
    import tuning
    from tuning.job import run_job
    from tuning.settings import TuningSettings

    assert tuning.run_job is run_job and tuning.TuningSettings is TuningSettings
    assert tuning.TuningSettings.main_job() == TuningSettings.main_job()


def test_lazy_exports_refuses_a_name_from_two_modules():
    from model.workbench import lazy_exports

    with pytest.raises(ValueError, match="'x' from both a and b"):
        lazy_exports("model.workbench", {"a": ("x",), "b": ("x",)})


LIBRARIES = ("model", "fuzzy", "tuning", "analysis")
"""Packages whose modules are held to importing from modules, never from a package's
namespace (so that no import cycle goes through an ``__init__``)."""


def test_library_modules_import_names_from_modules_not_from_packages():
    bad = []
    for library in LIBRARIES:
        for path in sorted((ROOT / library).rglob("*.py")):
            if path.name == "__init__.py":
                continue
            for node in ast.walk(ast.parse(path.read_text())):
                if not isinstance(node, ast.ImportFrom) or node.level or not node.module:
                    continue
                package = _directory(node.module)
                if not (package / "__init__.py").exists():
                    continue
                names = [a.name for a in node.names if not (package / f"{a.name}.py").exists()
                         and not (package / a.name / "__init__.py").exists()]
                if names:
                    bad.append(f"{path.relative_to(ROOT)}: from {node.module} import "
                               f"{', '.join(names)}")
    assert not bad, "\n".join(bad)
