"""The blocks of results.md's other readings, composite-cost and comfort-first sections,
rendered from synthetic summaries, and the commands of their experiments."""

from __future__ import annotations

import pytest

from analysis.published.blocks import find_block
from analysis.published.experiments import (COMFORT_COST, MIXED_ROADS, READINGS, SEEDS, expand,
                                            find_experiment, in_order)
from analysis.published.readings_blocks import columns_table, training_terms

_OUTPUTS = ("z_s1", "z_s2", "z_s3", "z_s4", "z_us5", "z_c", "pitch", "roll")
_META = {"commands": ["python -m x"], "commit": "c", "date": "d", "quick": False}


def _run(ise, sims=1220, **stats):
    return {"outputs": {o: {"ise_reduction": r, "peak_reduction": 0.5}
                        for o, r in zip(_OUTPUTS, ise)},
            "stats": {"closed_loop_simulations": sims, **stats}}


def _readings():
    runs = {
        "main": _run((0.973, 0.971, 0.958, 0.957, 0.99, 0.966, 0.989, 0.997),
                     final_pressure_ratio=0.14),
        "limits_off": _run((0.973, 0.971, 0.958, 0.956, 0.99, 0.966, 0.988, 0.997)),
        "literal": _run((0.9, 0.9, 0.8, 0.8, 0.9, 0.9, 0.8, -23.0)),
        "literal_sequential": _run((0.8, 0.7, 0.9, 0.8, 0.9, 0.8, 0.5, -37.0)),
        "literal_cooperative": _run((0.98, 0.97, 0.94, 0.91, 0.99, 0.97, 0.96, -8.0), 6100),
        "literal_joint": _run((0.9, 0.8, 0.5, 0.4, 0.8, 0.8, 0.3, -36.0)),
        "literal_raw": _run((0.85, 0.95, 0.9, 0.9, 0.85, 0.9, 0.8, -1.6)),
        "literal_valve": _run((0.91, 0.94, 0.82, 0.97, 1.0, 0.974, 0.54, -46.8), rejected=0,
                              overpressure=1220, final_pressure_ratio=1.95),
    }
    wall = {name: {"total": 4.456} for name in runs}
    wall["literal_sequential"] = 18.28
    return {"readings_seed0": {**_META, "results": {"runs": runs},
                               "machine": {"wall_time_s": wall}}}


def test_the_readings_table_has_a_row_per_run_in_the_page_order():
    text = find_block("readings_table").render(_readings())
    rows = [r for r in text.splitlines() if r.startswith("| ") and "---" not in r][1:]
    assert [r.split(" | ")[0] for r in rows] == [
        "| main job (Table 3 structure)",
        "| `--set relief_on=0 --set stops_on=0 --set lift_off_on=0`",
        "| `--literal` (lockstep, batch)", "| `--literal --update sequential`",
        "| `--literal --mode cooperative`", "| `--literal --mode joint` (one colony, D = 35)",
        "| `--literal --objective raw`", "| `--literal --actuator valve`"]
    assert "wall time [s] (machine-dependent)" in text
    assert rows[0] == ("| main job (Table 3 structure) | 1 220 | 4.46 | 97.3 | 97.1 | 95.8 | "
                       "95.7 | 99.0 | 96.6 | 98.9 | 99.7 |")
    assert "| 6 100 | 4.46 |" in rows[4] and "| 18.28 |" in rows[3]
    assert rows[-1].endswith("| -4680.0 |")


def test_the_readings_notes_are_drawn_from_the_runs():
    text = find_block("readings_notes").render(_readings())
    assert "the main job's ISE reductions move by at most 0.10 points" in text
    assert "its final run's load pressure peaks at 0.14 `P_s`" in text
    assert "`--literal --mode cooperative` has the best mean ISE reduction of the four " \
           "corners (95.0 %)" in text
    assert "cooperative tuning costs 5 times the simulations of the lockstep run, and its " \
           "roll ISE is 9.0 times passive's" in text
    assert "(`--mode joint`) is worse than the lockstep batch run on the corners' mean " \
           "(65.0 against 85.0 %)" in text
    assert "the sequential (original) update is worse than the lockstep batch run on the " \
           "corners' mean (80.0 against 85.0 %)" in text
    assert "z_s1 85.0 against 90.0 %, z_s2 95.0 against 90.0 %, seat z_us5 85.0 against " \
           "90.0 %; better on z_s2." in text
    assert "measured by hand" not in text
    assert "(0 of 1 220 simulations rejected, 1 220 with the load pressure above `P_s`); the " \
           "final run's load pressure peaks at 1.95 `P_s`; the centres ABC finds reduce the " \
           "displacement ISE by 82.0 to 100.0 % while its roll ISE is 47.8 times passive's; " \
           "these numbers lean on the relief valve." in text


def _stats(mean, std=0.0):
    return {"mean": mean, "std": std, "min": mean - std, "max": mean + std}


_CASES = ("square", "bump", "iso_c")


def _group(j, seat, travel5, force, std=0.0, travel1=0.1, tyre=0.02):
    return {"seeds": [0, 1], "diverged": [],
            "reduction": {"J": _stats(j, std), "seat Wk": _stats(seat),
                          "travel 5 RMS": _stats(travel5, std), "travel 1 RMS": _stats(travel1),
                          "tyre 1 RMS": _stats(tyre), "body Wk": _stats(0.3)},
            "values": {"force RMS [N]": _stats(force)}}


def _compare(abcf, lqr):
    return {**_META, "results": {"cases": {c: {"ABCF": a, "LQR": b}
                                           for c, a, b in zip(_CASES, abcf, lqr)}}}


def _seeds(terms, sims=3660, evals=1220, wall=(114.2, 408.0), table3=None):
    per_seed = {str(s): {"stats": {"closed_loop_simulations": sims, "abc_evaluations": evals,
                                   "final_cost_terms": t}} for s, t in enumerate(terms)}
    results = {"seeds": list(range(len(terms))), "per_seed": per_seed}
    if table3 is not None:
        results["table3_cost_terms"] = table3
    return {**_META, "results": results,
            "machine": {"wall_time_s": {str(s): {"total": w} for s, w in enumerate(wall)}}}


def _mixed():
    tuned_lqr = [_group(1.0, 0.7, 0.15, 212.0, 0.0), _group(0.89, 0.48, -1.6, 251.0),
                 _group(0.78, 0.17, -1.7, 380.0, 0.25)]
    paper = [_group(0.97, 0.82, -0.30, 166.0, std=0.01, travel1=0.05),
             _group(0.82, 0.59, -1.86, 185.0), _group(0.95, 0.76, -0.27, 256.0)]
    composite = [_group(0.96, 0.79, 0.07, 160.0, std=0.10, travel1=0.06),
                 _group(0.81, 0.64, -0.93, 171.0, tyre=0.03), _group(0.94, 0.75, 0.12, 248.0)]
    comfort = [_group(0.95, 0.81, -0.27, 150.0), _group(0.80, 0.69, -1.42, 160.0),
               _group(0.92, 0.77, -0.18, 240.0)]
    composite_lqr = [_group(0.99, 0.98, -0.07, 196.0), _group(0.85, 0.99, -1.29, 215.0),
                     _group(0.98, 0.60, 0.13, 309.0)]
    terms = [{"ise": 0.09, "seat_wk": 0.26, "travel": 1.05, "tyre": 0.91},
             {"ise": 0.10, "seat_wk": 0.30, "travel": 1.10, "tyre": 0.91}]
    return {"compare_main": _compare(paper, tuned_lqr),
            "compare_mixed_vs_lqr": _compare(composite, tuned_lqr),
            "compare_comfort": _compare(comfort, composite_lqr),
            "abc_mixed_seeds": _seeds(terms),
            "lqr_mixed_seeds": _seeds([{"ise": 0.05, "seat_wk": 0.02}, {"ise": 0.06,
                                                                        "seat_wk": 0.03}]),
            "abc_comfort_seeds": _seeds([{"ise": 0.1, "seat_wk": 0.24, "travel": 1.14},
                                         {"ise": 0.11, "seat_wk": 0.25, "travel": 1.15}],
                                        table3={"ise": 0.5437, "seat_wk": 1.0836,
                                                "travel": 0.9611, "tyre": 0.9852})}


def test_a_columns_table_reads_each_contender_from_its_comparison():
    s = _mixed()
    columns = (("compare_main", "ABCF", False), ("compare_mixed_vs_lqr", "ABCF", True),
               ("compare_main", "LQR", False))
    text = columns_table(s, columns, ("J", "travel 5 RMS"))
    assert "| square | 97 ± 1 / **96 ± 10** / 100 ± 0 | -30 ± 1 / **7 ± 10** / 15 ± 0 |" in text
    assert text.count("\n") == 4


def test_the_composite_tables_say_the_budget_and_bold_the_composite_abcf():
    text = find_block("composite_tables").render(_mixed())
    assert text.startswith("Simulations per seed: 3 660 (1 220 candidates, each on every road "
                           "of the set); 114 to 408 s per seed (wall time, machine-dependent). "
                           "Reduction against passive [%], mean ± std over 2 seeds")
    assert "| bump | 82 ± 0 / **81 ± 0** / 89 ± 0 |" in text
    assert "| force RMS (all 5) [N], paper-cost ABCF / composite ABCF / tuned LQR |" in text
    assert "| iso_c | 256 ± 0 / 248 ± 0 / 380 ± 0 |" in text


def test_the_training_terms_are_the_mean_and_sample_std_over_the_seeds():
    terms = training_terms(_mixed()["abc_mixed_seeds"])
    assert terms["seat_wk"]["mean"] == pytest.approx(0.28)
    assert terms["seat_wk"]["std"] == pytest.approx(0.04 / 2 ** 0.5)
    text = find_block("composite_training").render(_mixed())
    assert "over 2 seeds) ISE 0.095 ± 0.007, seat Wk 0.280 ± 0.028, travel 1.075 ± 0.035, " \
           "tyre 0.910 ± 0.000; the paper's Table 3 centres on the same set ISE 0.544, seat " \
           "Wk 1.084, travel 0.961, tyre 0.985." in text


def test_the_composite_reading_says_what_the_cost_bought():
    text = find_block("composite_reading").render(_mixed())
    assert "square 7 against -30 %, bump -93 against -186 %, iso_c 12 against -27 %; less " \
           "seat stroke on 3 of 3 cases (square, bump, iso_c). Corner travel (`travel 1 RMS`) " \
           "moves by at most 1 points." in text
    assert "better on bump, worse on square, iso_c" in text
    assert "the composite one gives up 1 points of J; it is ahead of the tuned LQR on iso_c, " \
           "as the paper-cost ABCF is." in text
    assert "less RMS force than the paper-cost ABCF on 3 of 3 cases" in text
    assert "the largest std over seeds of the seat travel reduction is 10 points (paper-cost " \
           "1)" in text
    assert "- **Tyre load** (`tyre 1 RMS`): moves by at most 1 points." in text


def test_the_comfort_blocks_compare_with_the_composite_abcf_and_lqr():
    s = _mixed()
    table = find_block("comfort_tables").render(s)
    assert "| square | 96 ± 10 / **95 ± 0** / 99 ± 0 |" in table
    text = find_block("comfort_reading").render(s)
    assert "it scores ISE 0.105 ± 0.007, seat Wk 0.245 ± 0.007, travel 1.145 ± 0.007" in text
    assert "seat Wk of the composite ABCF 0.280, of the composite LQR 0.025." in text
    assert "it gains 2 to 5 points of seat Wk (better on 3 of 3 cases) and gives up 1 to 2 " \
           "points of J" in text
    assert "It stays behind the composite LQR's seat Wk on 2 of 3 cases (by 17 to 30 points) " \
           "and keeps the lead on iso_c (iso_c 77 against 60 %)." in text


def test_the_new_experiments_commands():
    readings = expand(find_experiment("readings_seed0"), "OUT", {}, quick=False)
    assert [c[-1] for c in readings] == [f"OUT/{folder}" for folder, _ in READINGS]
    for command, (_, words) in zip(readings, READINGS):
        assert command == ["tuning.abc", "--seed", "0", *words, "--no-pdf", "--quiet", "--out",
                           command[-1]]
    quick = expand(find_experiment("readings_seed0"), "OUT", {}, quick=True)
    assert all(c[c.index("--cycles") + 1] == "3" for c in quick)
    assert expand(find_experiment("compare_mixed_vs_lqr"), "OUT",
                  {"abc_mixed_seeds": "A", "lqr_seeds": "L"}, quick=False) == [
        ["analysis.compare", "--abc", "A", "--lqr", "L", "--no-pdf", "--quiet", "--out", "OUT"]]
    comfort = expand(find_experiment("abc_comfort_seeds"), "OUT", {}, quick=False)
    assert comfort == [["tuning.abc", "--seeds", SEEDS, "--cost", COMFORT_COST, "--roads",
                        MIXED_ROADS, "--no-pdf", "--quiet", "--out", "OUT"]]
    assert COMFORT_COST == "ise=1,seat_wk=2"
    assert [e.name for e in in_order(["compare_comfort"])] == [
        "lqr_mixed_seeds", "abc_comfort_seeds", "compare_comfort"]


def _tune(*words):
    from tuning.abc import main

    assert main(["--colony", "4", "--cycles", "1", "--horizon", "1.5", "--no-pdf", "--quiet",
                 *words]) == 0


def test_the_summaries_read_what_tuning_abc_writes(tmp_path):
    from analysis.published.summaries import cost_seeds_run, readings

    _tune("--seed", "0", "--literal", "--actuator", "valve", "--out",
          str(tmp_path / "readings" / "literal_valve"))
    _tune("--seeds", "0", "--cost", COMFORT_COST, "--roads", "square", "--out",
          str(tmp_path / "comfort"))
    (tmp_path / "readings" / "empty").mkdir()
    got = readings(tmp_path / "readings", False)
    assert list(got["results"]["runs"]) == ["literal_valve"]
    run = got["results"]["runs"]["literal_valve"]
    assert set(run["outputs"]) == set(_OUTPUTS)
    assert run["stats"]["closed_loop_simulations"] > 0
    assert run["stats"]["final_pressure_ratio"] > 1.0
    assert got["machine"]["wall_time_s"]["literal_valve"]["total"] > 0
    comfort = cost_seeds_run(tmp_path / "comfort", False)["results"]
    assert comfort["seeds"] == [0]
    assert set(comfort["table3_cost_terms"]) >= {"ise", "seat_wk", "travel", "tyre"}
    assert set(comfort["per_seed"]["0"]["stats"]["final_cost_terms"]) >= {"ise", "seat_wk"}
    assert training_terms({"results": comfort})["ise"]["std"] == 0.0
