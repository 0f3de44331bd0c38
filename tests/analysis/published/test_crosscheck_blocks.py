"""The blocks of docs/fuzzy.md and docs/export.md rendered from a synthetic crosscheck summary,
and the summary of what ``python -m analysis.crosscheck`` writes."""

from __future__ import annotations

import json

from analysis.published.blocks import find_block
from analysis.published.crosscheck_blocks import newtons
from analysis.published.summaries import SUMMARISERS

_META = {"commands": ["python -m analysis.crosscheck --out x"], "commit": "c", "date": "d",
         "quick": False}


def _checks():
    return {
        "table": {"antisymmetry_defect_N": 0.61, "per_controller_N": [0.1, 0.61, 0.2]},
        "layout": {"controller": 2, "max_centre_N": 180.04, "fraction": 0.9,
                   "radius_N": 210.0, "half_width_N": 21.0, "num_points": 101},
        "skfuzzy": {"grid_points": 11, "reach": 1.5, "points": 121, "distinct_share": 0.4321,
                    "distinct_error": 3.2e-13, "max_aggregated_error": 4.4e-13,
                    "shared_difference": 12.345},
        "fuzzylab": {"grid_points": 9, "reach": 1.2, "gains": [1.0, 1.0],
                     "errors_N": {"prod": {"table": 1e-13, "unsorted": 6.1e-13, "zero": 0.0},
                                  "min": {"table": 2e-13, "unsorted": 1e-13, "zero": 0.0}},
                     "layout_grid_points": 5, "layout_reach": 0.8, "inexact_samples": 100,
                     "layout_exact_N": 7e-14, "layout_inexact_N": 0.0234}}


def _summaries():
    return {"crosscheck": {**_META, "results": _checks()}}


def test_newtons():
    assert newtons(1.4921e-13) == "1.5e-13 N"
    assert newtons(0.0) == "0 N"


def test_the_antisymmetry_names_the_worst_controller():
    text = find_block("table3_antisymmetry").render(_summaries())
    assert text.startswith("Table 3 is antisymmetric to within 0.61 N")
    assert "largest for controller 2; 0.10, 0.61, 0.20 N for controllers 1 to 3)" in text


def test_the_skfuzzy_agreement_quotes_the_summary():
    text = find_block("skfuzzy_agreement").render(_summaries())
    assert text.startswith("On a 11 x 11 grid over [-1.5, 1.5]^2")
    assert "at the 43.2 % of the points where (b) holds" in text
    assert "differ by at most 3.2e-13 N" in text
    assert "per conclusion to 4.4e-13 N" in text
    assert "differs from our controller by up to 12.3 N (asserted: more than 1 N)" in text


def test_the_fuzzylab_agreement_is_the_worst_case():
    text = find_block("fuzzylab_agreement").render(_summaries())
    assert "On a 9 x 9 grid over `+-1.2` times the input range" in text
    assert "for Table 3's controller 2" in text
    assert "differ by at most 6.1e-13 N (asserted: 1e-9 N" in text


def test_the_layout_example_divides_by_the_fraction():
    text = find_block("fis_layout_example").render(_summaries())
    assert text.startswith("Table 3's widest controller, 2: `180.04 / 0.9 = 200.0`, so "
                           "`R = 210 N`, `w = 21 N`.")
    assert "on a 5 x 5 grid over `+-0.8` times" in text
    assert "sampled at its 101 points is off by 7.0e-14 N, sampled at 100 points instead " \
           "by 0.023 N" in text


def test_the_summary_is_the_file(tmp_path):
    (tmp_path / "crosscheck.json").write_text(json.dumps(_checks()))
    assert SUMMARISERS["crosscheck"](tmp_path, False) == {"results": _checks()}
