"""The blocks of docs/sensitivity.md rendered from synthetic summaries."""

from __future__ import annotations

from analysis.published.blocks import find_block
from analysis.published.sensitivity_blocks import pp, seeds_text, value_text

_META = {"commands": ["python -m analysis.sensitivity"], "commit": "c", "date": "d",
         "quick": False}

_SETTINGS = {
    "parameters": ["g_e", "x_v_max", "tau_F"],
    "values": {"g_e": [25.0, 50.0], "x_v_max": [0.00075, 0.003], "tau_F": [0.00025, 0.001]},
    "seeds": [0, 1, 2], "controllers": ["abcf", "lqr"],
    "settings": {"g_e": {"label": "error gain g_e [1/m]", "nominal": 50.0, "scale": 1.0,
                         "lqr": False},
                 "x_v_max": {"label": "valve opening limit x_v,max [mm]", "nominal": 0.003,
                             "scale": 1e3, "lqr": True},
                 "tau_F": {"label": "force-loop time constant tau_F [ms]", "nominal": 0.001,
                           "scale": 1e3, "lqr": True}}}


def _stats(mean, std):
    return {"mean": mean, "std": std, "min": mean - std, "max": mean + std}


def _runs(diverged, unstable=(0, 0, 0)):
    return {"seed": [0, 1, 2], "simulations": [1220] * 3, "diverged": list(diverged),
            "unstable": list(unstable)}


def _summary(winners=None, wall=1680.0):
    # (parameter, value): ABCF mean, std; LQR mean, std
    table = {("g_e", 25.0): (93.2, 0.01, 99.5, 0.02), ("g_e", 50.0): (96.9, 0.03, 99.5, 0.02),
             ("x_v_max", 0.00075): (67.8, 2.0, 83.7, 3.2),
             ("x_v_max", 0.003): (96.9, 0.03, 99.5, 0.02),
             ("tau_F", 0.00025): (85.3, 1.5, 98.4, 0.04), ("tau_F", 0.001): (96.9, 0.03, 99.5, 0.02)}
    rows, verdicts = [], []
    for (p, v), (a, sa, q, sq) in table.items():
        low = p == "tau_F" and v == 0.00025
        rows.append({"parameter": p, "value": v, "controller": "abcf", "seeds": [0, 1, 2],
                     "failed": {}, "objective": _stats(a, sa),
                     "runs": _runs((3, 0, 1) if low else (0, 0, 0))})
        rows.append({"parameter": p, "value": v, "controller": "lqr", "seeds": [0, 1, 2],
                     "failed": {}, "objective": _stats(q, sq),
                     "runs": _runs((32, 7, 40) if low else (16, 15, 17),
                                   (16, 5, 17) if low else (16, 15, 17))})
        verdicts.append({"parameter": p, "value": v, "difference": a - q,
                         "winner": (winners or {}).get((p, v), "lqr")})
    return {"sensitivity": {**_META, "machine": {"experiment_wall_time_s": wall},
                            "results": {"settings": _SETTINGS, "rows": rows,
                                        "verdicts": verdicts,
                                        "jobs": {"distinct": 9, "without_result": 0}}}}


def test_the_helpers():
    assert pp(-0.04) == "0.0" and pp(-12.36) == "-12.4" and pp(None) == "-"
    assert value_text(_SETTINGS, "x_v_max", 0.00075) == "0.75 mm"
    assert value_text(_SETTINGS, "g_e", 12.5) == "12.5 1/m"
    assert seeds_text([2, 0, 1]) == "0-2" and seeds_text([0, 3]) == "0,3"
    assert seeds_text([0]) == "0"


def test_the_run_says_what_ran_and_its_wall_time():
    text = find_block("sensitivity_run").render(_summary())
    assert text == ("3 settings (`g_e`, `x_v_max`, `tau_F`), 2 values each, seeds 0-2, ABCF "
                    "and LQR re-tuned at every value, 1220 closed-loop simulations per tuning "
                    "run: 9 distinct tuning runs (every one with a result); 28 min in all "
                    "(wall time, machine-dependent).")
    assert "min in all" not in find_block("sensitivity_run").render(_summary(wall=None))


def test_the_table_has_a_row_per_value_with_the_verdict():
    rows = find_block("sensitivity_table").render(_summary()).splitlines()
    assert rows[0].startswith("| setting | value | ABCF [%] | tuned LQR [%]")
    assert len(rows) == 2 + 6
    assert rows[2] == "| `g_e` | 25 1/m | 93.2 ± 0.0 | 99.5 ± 0.0 | -6.3 | lqr |"
    assert rows[4] == "| `x_v_max` | 0.75 mm | 67.8 ± 2.0 | 83.7 ± 3.2 | -15.9 | lqr |"
    assert rows[6] == "| `tau_F` | 0.25 ms | 85.3 ± 1.5 | 98.4 ± 0.0 | -13.1 | lqr |"


def test_the_verdict_sentence_counts_the_winners():
    text = find_block("sensitivity_verdict").render(_summary())
    assert text == ("The tuned LQR has the larger mean reduction at every one of the 6 values "
                    "of the 3 settings, by 2.6 to 15.9 percentage points; no tie.")
    mixed = find_block("sensitivity_verdict").render(
        _summary({("g_e", 25.0): "tie", ("g_e", 50.0): "abcf"}))
    assert mixed.startswith("Of the 6 values of the 3 settings, the tuned LQR wins at 4, "
                            "ABCF at 1, and 1 are ties")
    assert mixed.endswith("ABCF - LQR ranges from -15.9 to -2.6 percentage points.")


def test_the_ranges_give_each_settings_lowest_and_highest():
    rows = find_block("sensitivity_ranges").render(_summary()).splitlines()
    assert rows[2] == ("| `g_e` | 93.2 (25 1/m) to 96.9 (50 1/m) | 99.5 at every value (not an "
                       "LQR setting) | -6.3 to -2.6 |")
    assert rows[3] == ("| `x_v_max` | 67.8 (0.75 mm) to 96.9 (3 mm) | 83.7 (0.75 mm) to 99.5 "
                       "(3 mm) | -15.9 to -2.6 |")


def test_the_artefact_sentence_compares_the_smallest_time_constant_with_the_nominal():
    text = find_block("sensitivity_artefact").render(_summary())
    assert text == ("At `tau_F` = 0.25 ms: ABCF 85.3 ± 1.5 %, LQR 98.4 ± 0.0 %; candidates "
                    "that diverged in each seed's tuning run of 1220: ABCF 3, 0, 1, LQR 32, 7, "
                    "40 (of them unstable designs: 16, 5, 17); at the nominal 1 ms: ABCF 0, 0, "
                    "0, LQR 16, 15, 17 (of them unstable designs: 16, 15, 17).")


def test_the_spread_sentence_lists_the_values_with_a_wide_spread():
    text = find_block("sensitivity_spread").render(_summary())
    assert text == ("The standard deviation over seeds of the objective's reduction is below "
                    "0.2 percentage points for ABCF at 4 of its 6 values, not at `x_v_max` "
                    "0.75 mm (2.0), `tau_F` 0.25 ms (1.5); for LQR at 5 of its 6 values, not "
                    "at `x_v_max` 0.75 mm (3.2).")
