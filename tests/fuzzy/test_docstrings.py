"""Every public function documents each of its parameters (numpydoc)."""

import importlib
import inspect
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

MODULES = ["fuzzy.rules", "fuzzy.settings", "fuzzy.controller", "fuzzy.reference",
           "fuzzy.plots"]


def _public(module):
    mod = importlib.import_module(module)
    for name in mod.__all__:
        obj = getattr(mod, name)
        if inspect.isfunction(obj) and obj.__module__ == module:
            yield name, obj


def _documented(doc):
    section = re.search(r"Parameters\n\s*-+\n(.*?)(\n\s*\n\s*[A-Z][a-z]+\n\s*-+\n|\Z)", doc, re.S)
    names = set()
    if section:
        for line in section.group(1).splitlines():
            m = re.match(r"^\s{0,8}([A-Za-z_][\w, ]*?)\s*:", line)
            if m:
                names.update(n.strip() for n in m.group(1).split(","))
    return names


@pytest.mark.parametrize("module", MODULES)
def test_parameters_documented(module):
    for name, func in _public(module):
        doc = inspect.getdoc(func) or ""
        assert "Returns" in doc, f"{module}.{name} has no Returns section"
        params = [p for p in inspect.signature(func).parameters if p not in ("self",)]
        missing = set(params) - _documented(doc)
        assert not missing, f"{module}.{name}: undocumented parameters {sorted(missing)}"


@pytest.mark.slow
def test_import_writes_no_files(tmp_path):
    root = Path(__file__).resolve().parents[2]
    code = "import " + ", ".join(MODULES)
    env = {**os.environ, "PYTHONPATH": str(root), "MPLCONFIGDIR": str(tmp_path / "mpl")}
    work = tmp_path / "cwd"
    work.mkdir()
    subprocess.run([sys.executable, "-B", "-c", code], cwd=work, env=env, check=True)
    assert list(work.iterdir()) == []
