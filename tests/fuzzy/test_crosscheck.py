"""The cross-checks of fuzzy/crosscheck.py: the bounds docs/fuzzy.md and docs/export.md state."""

from __future__ import annotations

import importlib

import numpy as np
import pytest

from fuzzy.crosscheck import (SKFUZZY_POINTS, antisymmetry_defect, fuzzylab_agreement,
                              fuzzylab_octave_semantics, input_grid, max_aggregated_output,
                              skfuzzy_agreement)
from fuzzy.rules import RULE_TABLE
from fuzzy.settings import FuzzySettings
from model.controllers.abcf import TABLE3

TOLERANCE = 1e-9  # [N], on outputs of a few hundred N


def test_antisymmetry_defect_is_the_largest_sum_of_mirrored_centres():
    odd = np.array([-300.0, -30.0, -220.0, 0.0, 220.0, 30.0, 300.0])
    assert antisymmetry_defect(odd) == 0.0
    bent = odd.copy()
    bent[5] = 30.5  # c6 + c2 = 0.5
    bent[3] = 0.1   # c4 + c4 = 0.2
    assert antisymmetry_defect(np.vstack([odd, bent])) == pytest.approx(0.5, abs=1e-12)
    with pytest.raises(ValueError, match="7 centres"):
        antisymmetry_defect(np.zeros(6))


def test_table3_is_nearly_but_not_exactly_antisymmetric():
    defect = antisymmetry_defect(TABLE3)
    assert 0.0 < defect < 0.5  # [N]; controller 5's c3 + c5 is the largest
    assert defect == pytest.approx(abs(TABLE3[4][2] + TABLE3[4][4]), abs=1e-12)


def test_input_grid_spans_reach_times_the_range():
    grid = input_grid((50.0, 5.0), 3, 1.5)
    assert grid.shape == (9, 2)
    assert grid[0].tolist() == pytest.approx([-0.03, -0.3])
    assert grid[-1].tolist() == pytest.approx([0.03, 0.3])


def test_max_aggregation_equals_eq11_on_one_firing_rule():
    c = np.arange(-3.0, 4.0) * 100.0
    assert max_aggregated_output(0.0, 0.0, c, 30.0) == pytest.approx(0.0, abs=1e-12)
    assert max_aggregated_output(-1.0, -1.0, c, 30.0) == pytest.approx(c[RULE_TABLE[0][0]],
                                                                       abs=1e-12)


@pytest.mark.filterwarnings("ignore::DeprecationWarning")
def test_scikit_fuzzy_agrees_where_no_conclusion_is_shared():
    pytest.importorskip("skfuzzy.control")
    got = skfuzzy_agreement()
    assert got.points == SKFUZZY_POINTS ** 2
    assert 0.1 < got.distinct_share < 0.9  # both cases are well represented
    assert got.distinct_error <= TOLERANCE
    assert got.max_aggregated_error <= TOLERANCE  # elsewhere it is max per conclusion ...
    assert got.shared_difference > 1.0  # ... a genuinely different controller


def test_fuzzylab_agrees_with_the_exported_file_and_needs_the_layout():
    pytest.importorskip("fuzzylab")
    for and_op in ("prod", "min"):  # 7 x 7 inputs over the check's range, saturation included
        assert fuzzylab_agreement(TABLE3[3], settings=FuzzySettings(and_op=and_op),
                                  points=7) <= TOLERANCE
    assert fuzzylab_agreement(TABLE3[3], (50.0, 5.0), points=7, reach=0.9) <= TOLERANCE
    assert fuzzylab_agreement(TABLE3[3], (50.0, 5.0), points=7, reach=0.9,
                              num_points=100) > 1e-3


def test_fuzzylab_is_restored_after_the_block():
    pytest.importorskip("fuzzylab")
    ev = importlib.import_module("fuzzylab.evalfis")
    before = (ev.evalmf, ev.eval_rules_mamdani, ev.aggregate_output_mamdani)
    with pytest.raises(RuntimeError):
        with fuzzylab_octave_semantics():
            assert ev.evalmf is not before[0]
            raise RuntimeError("leave the block")
    assert (ev.evalmf, ev.eval_rules_mamdani, ev.aggregate_output_mamdani) == before
