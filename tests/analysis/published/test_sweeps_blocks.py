"""The blocks of docs/sweeps.md and of results.md's Fig. 13 section, on a synthetic summary."""

from __future__ import annotations

import pytest

from analysis.published.blocks import find_block
from analysis.published.sweeps_blocks import SWEEPS_BLOCKS

_LABELS = ("passive", "ABCF", "LQR", "LQR-Bryson")


def _sweep(values, abcf, lqr, bryson, *, unit="m", lqr_std=0.01, passive=None, airborne=0.0):
    n = len(values)
    return {"title": "a sweep", "axis": "the axis", "unit": unit, "values": list(values),
            "passive_J": list(passive or [10.0 * (i + 1) for i in range(n)]),
            "ratio": {"ABCF": {"mean": list(abcf), "std": [0.002] * n,
                               "min": [a - 0.001 for a in abcf],
                               "max": [a + 0.001 for a in abcf]},
                      "LQR": {"mean": list(lqr), "std": [lqr_std] * n},
                      "LQR-Bryson": list(bryson)},
            "left_out": {"ABCF": 0, "LQR": 0},
            "rejected": {label: 0 for label in _LABELS},
            "point5": {"passive": [0.997, 1.0], "ABCF": [0.98, 1.1], "LQR": [1.1, 1.2],
                       "LQR-Bryson": [1.0, 1.19]},
            "pressure_peak": {"ABCF": 4.5, "LQR": 4.6, "LQR-Bryson": 4.4},
            "relief_open": {"ABCF": 0.0032, "LQR": 0.003, "LQR-Bryson": 0.001},
            "airborne": {label: airborne for label in _LABELS}}


def _summaries():
    amplitudes = (0.01, 0.05, 0.1)
    torques = (1000.0, 5000.0, 10000.0)
    sweeps = {
        "fig13a": _sweep(amplitudes, (0.035, 0.16, 0.5), (0.0, 0.13, 0.44), (0.19, 0.24, 0.45)),
        "fig13b": _sweep(amplitudes, (0.033, 0.4, 0.617), (0.002, 0.3, 0.571),
                         (0.166, 0.34, 0.565)),
        "fig13c": _sweep(torques, (0.135, 0.734, 0.95), (0.377, 0.8, 0.96), (0.465, 0.8, 0.93),
                         unit="N m", lqr_std=0.3, airborne=0.61),
        "fig13d": _sweep(torques, (0.079, 0.4, 0.81), (0.2, 0.376, 0.73), (0.285, 0.47, 0.75),
                         unit="N m"),
        "valve": _sweep((0.001, 0.01), (0.636, 0.608), (0.587, 0.563), (0.588, 0.554),
                        passive=[642.0, 642.0]),
        "supply": _sweep((5e6, 3e7), (0.614, 0.658), (0.557, 0.608), (0.555, 0.597),
                         unit="Pa", passive=[642.0, 642.0]),
        "spring": {**_sweep((0.7, 1.0, 1.3), (0.04, 0.03, 0.022), (0.032, 0.01, 0.004),
                            (0.275, 0.13, 0.11), unit="-"), "nominal_index": 1},
    }
    mc = {"draws": 50, "passive_J_mean": 3.38, "contenders": {
        name: {"mean": 0.044, "p5": 0.02, "p50": 0.039, "p95": 0.097, "beats_passive": beats,
               "rejected": 0}
        for name, beats in (("ABCF s0", 1.0), ("ABCF s1", 0.98), ("LQR s0", 1.0),
                            ("LQR-Bryson", 1.0))}}
    results = {"contenders": ["passive", "ABCF s0", "ABCF s1", "LQR s0", "LQR-Bryson"],
               "groups": {"ABCF": [0, 1], "LQR": [0, 1]}, "singles": ["LQR-Bryson"],
               "batches": 40, "rejected_runs": 0, "sweeps": sweeps, "monte_carlo": mc,
               "nominal": {"passive_J": 3.411, "seeds": {
                   "ABCF s0": {"J": 0.1912, "tuning_cost": 0.1912},
                   "ABCF s1": {"J": 0.2, "tuning_cost": 0.2}}}}
    return {"sweeps_main": {"commands": ["python -m analysis.sweeps"], "commit": "c",
                            "date": "d", "quick": False, "results": results,
                            "machine": {"experiment_wall_time_s": 25.4, "wall_time_s": 16.2}}}


def _render(name):
    return find_block(name).render(_summaries())


def test_every_block_reads_the_sweeps_summary_only():
    assert {b.needs for b in SWEEPS_BLOCKS} == {("sweeps_main",)}


def test_the_fig13_tables_hold_every_point_and_say_nothing_was_rejected():
    text = _render("sweeps_tables")
    assert text.startswith("**No run of any sweep was rejected or left out**")
    assert "mean ± std over 2 seeds" in text
    assert "| 0.01 | 10 | 0.033 ± 0.002 | 0.002 ± 0.010 | 0.166 |" in text
    assert "| 5e+06 | 642 | 0.614 ± 0.002 | 0.557 ± 0.010 | 0.555 |" in text
    assert "**spring**" not in text                # the uncertainty sweeps have their own table


def test_a_rejected_point_is_shown_and_counted():
    summaries = _summaries()
    results = summaries["sweeps_main"]["results"]
    results["rejected_runs"] = 1
    results["sweeps"]["fig13b"]["ratio"]["LQR-Bryson"][2] = None
    results["sweeps"]["fig13b"]["left_out"]["ABCF"] = 2
    text = find_block("sweeps_tables").render(summaries)
    assert text.startswith("**1 run rejected and 2 seed runs left out of the spread**")
    assert "| 0.1 | 30 | 0.617 ± 0.002 | 0.571 ± 0.010 | rejected |" in text


def test_the_fig13_reading_is_drawn_from_the_ratios():
    text = _render("fig13_over_seeds")
    assert "is confirmed**: J / J_passive 0.033 to 0.617 from 1 cm to 10 cm" in text
    assert "the tuned LQR is lower at every point, the Bryson LQR from 5 cm" in text
    assert "|P_L| peaks at 4.60 P_s (above the supply)" in text
    assert "open for up to 0.32 % of a run" in text
    assert ("lowest ABCF from 1 kN m to 5 kN m, the Bryson LQR at 10 kN m; at 1 kN m ABCF "
            "0.135 against 0.38 ± 0.30 (tuned LQR) and 0.47 (Bryson LQR)") in text
    assert "from 10 kN m on the three are within 0.06 of each other (0.93 to 0.96)" in text
    assert "- **(d) pitch torque on ISO C**: lowest ABCF at 1 kN m, the tuned LQR from 5 kN m " \
           "to 10 kN m;" in text
    assert "(J rises with the supply for every contender)" in text
    assert "x_v,max from 1 mm to 10 mm moves ABCF 0.636 to 0.608" in text


def test_the_claim_is_not_confirmed_when_a_seed_is_above_passive():
    summaries = _summaries()
    summaries["sweeps_main"]["results"]["sweeps"]["fig13b"]["ratio"]["ABCF"]["max"][2] = 1.02
    text = find_block("fig13_over_seeds").render(summaries)
    assert "is not confirmed**" in text and "(the largest of any seed 1.020)" in text


def test_the_uncertainty_table_and_the_nominal_check():
    text = _render("sweeps_uncertainty_table")
    assert "the passive J is 3.411 m^2 and ABCF's 0.1912 to 0.2000 m^2" in text
    assert "each of 2 seeds equals `0.5 * sum(tuned_ise) / h` of its own `abc_result.json` " \
           "exactly." in text
    assert "| spring | 0.7 to 1.3 | 0.022 to 0.040 | 0.004 to 0.032 (std ≤ 0.010) | " \
           "0.110 to 0.275 |" in text


def test_a_nominal_cost_that_differs_from_the_tuning_is_shown():
    summaries = _summaries()
    summaries["sweeps_main"]["results"]["nominal"]["seeds"]["ABCF s1"]["J"] = 0.2002
    text = find_block("sweeps_uncertainty_table").render(summaries)
    assert "to 1.0e-03 relative" in text


def test_the_monte_carlo_table_counts_the_draws_that_beat_passive():
    text = _render("sweeps_monte_carlo_table")
    assert text.startswith("50 draws; passive J mean 3.38 m^2.")
    assert "| ABCF s1 | 0.044 | 0.039 | 0.020 to 0.097 | 49 of 50 | 0 |" in text
    limits = _render("sweeps_limits_now")
    assert "49 of 50 (ABCF), 50 of 50 (the tuned LQR)" in limits
    assert "worst ratio on the spring sweep is 0.275, at spring factor 0.7" in limits
    assert "the passive J is 30 m^2 (a wheel in the air up to 61 % of the run)" in limits


def test_the_point5_ranges_and_the_seed_spread_sentence():
    point5 = _render("sweeps_point5")
    assert "on the sine and square roads, passive 0.997 to 1.000, ABCF 0.980 to 1.100" in point5
    spread = _render("sweeps_seed_spread")
    assert "40 sweep x contender batches (5 contenders), every seed at rest at every point" \
        in spread
    assert "Fig. 13b at 1 cm 0.033 ± 0.002 [0.032, 0.034] (0.166)" in spread
    assert "the training road at nominal 0.030 ± 0.002 [0.029, 0.031] (0.130)" in spread


@pytest.mark.parametrize("machine, text", [
    ({"experiment_wall_time_s": 25.4, "wall_time_s": 16.2},
     "nothing cached: 25 s, of which 16 s in `run_sweeps` (wall time, machine-dependent; 40 "),
    ({}, "Wall time not recorded.")])
def test_the_wall_time_is_marked_machine_dependent(machine, text):
    summaries = _summaries()
    summaries["sweeps_main"]["machine"] = machine
    assert text in find_block("sweeps_wall_time").render(summaries)
