"""Formatting of the rendered numbers and the findings drawn from the summaries."""

from __future__ import annotations

import math

import pytest

from analysis.published.blocks import find_block
from analysis.published.format import mean_std, min_max, percent


@pytest.mark.parametrize("x, digits, text", [(0.97312, 1, "97.3"), (-0.0001, 1, "0.0"),
                                              (-0.25, 0, "-25"), (1.0, 0, "100"),
                                              (math.nan, 1, "-"), (None, 1, "-")])
def test_percent(x, digits, text):
    assert percent(x, digits) == text


def test_mean_std_and_min_max():
    stats = {"mean": 0.9566, "std": 0.0012, "min": 0.955, "max": 0.9581}
    assert mean_std(stats) == "95.7 ± 0.1"
    assert mean_std(stats, 0) == "96 ± 0"
    assert mean_std({"mean": 166.13, "std": 0.04}, 0, scale=1.0) == "166 ± 0"
    assert min_max(stats) == "95.5 .. 95.8"


def _stats(mean):
    return {"mean": mean, "std": 0.0, "min": mean, "max": mean}


def _comparison(j_abcf, j_lqr, seat_abcf, seat_lqr):
    cases = {}
    for case, ja, jl, sa, sl in zip(("square", "bump", "iso_c"), j_abcf, j_lqr, seat_abcf,
                                    seat_lqr):
        row = {}
        for name, j, seat in (("ABCF", ja, sa), ("LQR", jl, sl)):
            row[name] = {"seeds": [0, 1], "diverged": [],
                         "reduction": {"J": _stats(j), "seat Wk": _stats(seat),
                                       "travel 5 RMS": _stats(0.1)},
                         "values": {}}
        cases[case] = row
    return {"cases": cases, "relief": {"relief_on": 1.0, "relief_gain": 2.2e-11}}


def _summaries():
    meta = {"commands": ["python -m x"], "commit": "c", "date": "d", "quick": False}
    corner = {o: 0.96 for o in ("z_s1", "z_us5")}
    return {
        "compare_mixed": {**meta, "results": _comparison((0.9, 0.8, 0.7), (0.95, 0.7, 0.75),
                                                         (0.5, 0.6, 0.7), (0.9, 0.9, 0.9))},
        "centre_bound": {**meta, "results": {"bounds": {
            "250": {"corner": {o: 0.9 for o in corner}, "tuned": {o: _stats(0.88) for o in corner}},
            "500": {"corner": corner, "tuned": {o: _stats(0.955) for o in corner}}}}},
        "fig13b_mixed": {**meta, "results": {"sweeps": {"fig13b": {
            "values": [0.01, 0.1], "unit": "m", "contenders": {
                "ABCF": {"pressure_peak": [0.1, 4.5], "relief_open": [0.0, 0.004]},
                "LQR": {"pressure_peak": [0.1, 4.6], "relief_open": [0.0, 0.003]}}}}}}}


def test_the_findings_count_the_cases_each_controller_wins():
    text = find_block("readme_findings").render(_summaries())
    assert "**The LQR has the larger J reduction on 2 cases of 3** (square, iso_c; ABCF on bump)" \
        in text
    assert "**and the better seat comfort on 3 of 3**" in text
    assert "2 seeds" in text


def test_the_findings_state_the_bound_and_the_relief_from_the_summaries():
    text = find_block("readme_findings").render(_summaries())
    assert "reduces the ISE of every output by 96.0 to 96.0 %" in text
    assert "At ±250 N the same corner gives 90.0 to 90.0 %" in text
    assert "| ±250 | 90.0 .. 90.0 | 88.0 .. 88.0 | 2 / 2 of 2 |" in text
    assert "peaks at 4.50 P_s (ABCF) and 4.60 P_s (LQR)" in text
    assert "up to 10 cm" in text
    assert "about 14 times below" in text
