"""``python -m analysis.crosscheck``: parses, calls fuzzy.crosscheck.cross_checks, writes the file."""

from __future__ import annotations

import functools
import json

import pytest

from analysis.crosscheck import OUTPUT_NAME, main
from fuzzy.crosscheck import cross_checks
from model.controllers.abcf import TABLE3
from model.workbench.cli import run_main


def test_it_writes_every_check_for_table3(tmp_path, capsys, monkeypatch):
    """On small grids (the bounds on the published grids: tests/fuzzy/test_crosscheck.py)."""
    pytest.importorskip("skfuzzy.control")
    pytest.importorskip("fuzzylab")
    import analysis.crosscheck

    small = functools.partial(cross_checks, skfuzzy_points=7, fuzzylab_points=5,
                              layout_points=5)
    monkeypatch.setattr(analysis.crosscheck, "cross_checks", small)
    assert main(["--out", str(tmp_path)]) == 0
    data = json.loads((tmp_path / OUTPUT_NAME).read_text())
    assert data["skfuzzy"]["points"] == 7 ** 2 and data["skfuzzy"]["distinct_share"] > 0.1
    assert data["fuzzylab"]["grid_points"] == data["fuzzylab"]["layout_grid_points"] == 5
    assert set(data) == {"table", "layout", "skfuzzy", "fuzzylab"}
    assert len(data["table"]["per_controller_N"]) == len(TABLE3)
    assert 0 < data["table"]["antisymmetry_defect_N"] < 0.5
    assert data["layout"]["radius_N"] == 260.0 and data["layout"]["half_width_N"] == 26.0
    assert data["skfuzzy"]["distinct_error"] <= 1e-9
    assert max(v for d in data["fuzzylab"]["errors_N"].values() for v in d.values()) <= 1e-9
    assert data["fuzzylab"]["layout_inexact_N"] > 1e-3
    assert "Table 3 antisymmetric to within 0.495 N" in capsys.readouterr().out


def test_an_empty_out_is_refused_in_one_line(capsys):
    assert run_main(main, ["--out", ""]) == 2
    assert capsys.readouterr().err.startswith("error: --out")
