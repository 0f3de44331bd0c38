"""Every script of examples/ runs as written, in-process, at a tiny budget."""

from __future__ import annotations

import json
import runpy
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
TINY = {"simulate.py": ["--periods", "0.1"],
        "linearise.py": ["--periods", "0.1"],
        "tune_compare_export.py": ["--periods", "0.1", "--food-sources", "2", "--cycles", "1"]}
"""The budget each script runs at here; its defaults are a few times larger."""
WRITES = {"simulate.py": ["corner1_body.csv"],
          "linearise.py": ["active_linear.mat"],
          "tune_compare_export.py": ["comparison.json", "fis/controller_5.fis",
                                     "json/controllers.json"]}


def test_every_example_is_run_here():
    assert sorted(p.name for p in EXAMPLES.glob("*.py")) == sorted(TINY) == sorted(WRITES)
    readme = (EXAMPLES / "README.md").read_text()
    assert all(f"`{name}`" in readme for name in TINY)


@pytest.mark.parametrize("name", sorted(TINY))
def test_an_example_runs_and_writes_its_files(name, tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(sys, "argv", [str(EXAMPLES / name), *TINY[name], "--out",
                                      str(tmp_path)])
    runpy.run_path(str(EXAMPLES / name), run_name="__main__")
    out = capsys.readouterr().out
    for rel in WRITES[name]:
        assert (tmp_path / rel).is_file() and (tmp_path / rel).stat().st_size > 0, rel
    assert "J (eq. 20)" in out or " J " in out
    if name == "tune_compare_export.py":
        data = json.loads((tmp_path / "comparison.json").read_text())
        assert data["success"] is False and "Maximum number of cycles reached (1)" in \
            data["message"] and data["nfev"] == 2 + 2 * 2
        assert len(data["rows"]) == 6 and all(r["J_eq20_m2"] > 0 for r in data["rows"].values())
