"""``python -m X --help`` stays light: no command line loads a plotting, control or
optimisation library to build its parser.

Import cost is only seen in a fresh interpreter, so each command line runs in its own
subprocess. The time itself is not asserted (it depends on the machine's load); the heavy
libraries below are what makes a ``--help`` take seconds instead of one.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("model", "tuning", "analysis")

HEAVY = ("control", "scipy.signal", "matplotlib.pyplot", "matplotlib.figure", "pymoo", "dask")
"""Modules that no ``--help`` may import: each takes about a second or more to load."""


def command_lines() -> list[str]:
    """Every ``python -m`` module of :data:`PACKAGES`: a package's ``__main__`` or a module
    that runs under ``if __name__ == "__main__"``."""
    found = set()
    for package in PACKAGES:
        for path in (ROOT / package).rglob("*.py"):
            parts = path.relative_to(ROOT).with_suffix("").parts
            if parts[-1] == "__main__":
                found.add(".".join(parts[:-1]))
            elif 'if __name__ == "__main__"' in path.read_text():
                found.add(".".join(parts))
    return sorted(found)


_PROBE = """
import json, runpy, sys
sys.argv = [{module!r}, "--help"]
try:
    runpy.run_module({module!r}, run_name="__main__", alter_sys=True)
except SystemExit as exc:
    code = exc.code
else:
    code = 0
print(json.dumps({{"code": code, "heavy": sorted(m for m in {heavy!r} if m in sys.modules)}}))
"""


def test_the_command_lines_are_found():
    assert {"model.simulate", "tuning.abc", "analysis.compare", "analysis.linearize",
            "analysis.report", "analysis.sweeps", "analysis.sensitivity",
            "analysis.diagrams"} <= set(command_lines())


@pytest.mark.parametrize("module", command_lines())
def test_help_imports_no_heavy_library(module):
    out = subprocess.run([sys.executable, "-c", _PROBE.format(module=module, heavy=HEAVY)],
                         cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    *help_text, last = out.stdout.rstrip("\n").split("\n")
    result = json.loads(last)
    assert result["code"] in (0, None)
    assert "usage:" in "\n".join(help_text)
    assert result["heavy"] == [], f"python -m {module} --help imports {result['heavy']}"
