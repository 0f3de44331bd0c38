"""The blocks of docs/comfort.md and their summariser, from synthetic checks."""

from __future__ import annotations

import pytest

from model.workbench.files import write_json

from analysis.published.blocks import find_block
from analysis.published.comfort_blocks import significant_percent
from analysis.published.verification_summaries import comfort_checks

_META = {"commands": ["python -m model.verification comfort --out x"], "commit": "c",
         "date": "d", "quick": False}


def _error(e, f=80.0):
    return {n: {"error": e * k, "frequency_hz": f} for n, k in (("Wk", 1.0), ("Wd", 0.5))}


def _checks():
    errors = {"bilinear": _error(0.0338), "bilinear_prewarped": _error(0.014),
              "foh": _error(0.0209), "zoh": _error(0.0106),
              "impulse_invariance": {"Wk": {"error": 0.00022, "frequency_hz": 77.99},
                                     "Wd": {"error": 0.00018, "frequency_hz": 74.12}}}
    return {"schema": 1, "subject": "comfort", "results": {
        "table3": {"Wk": {"bands": 23, "worst": {"frequency_hz": 80.0, "computed": 0.13237,
                                                 "table": 0.132, "deviation": 0.0028},
                          "rms_deviation": 0.00086},
                   "Wd": {"bands": 22, "worst": {"frequency_hz": 16.0, "computed": 0.12459,
                                                 "table": 0.125, "deviation": -0.0033},
                          "rms_deviation": 0.00094}},
        "wd_10hz": {"table": 0.212, "computed": 0.20171, "deviation": -0.0486,
                    "neighbours": 0.20182},
        "discretisations": {"dt_s": 1e-3, "band_hz": [0.5, 80.0], "errors": errors},
        "against_dt": [{"dt_s": dt, "errors": [{"band": [0.5, 20.0], "Wk": e, "Wd": e / 2},
                                               {"band": [0.5, 80.0], "Wk": 10 * e, "Wd": e}]}
                       for dt, e in ((0.5e-3, 1.5e-6), (1e-3, 2.42e-5))],
        "low_frequency": {"dt_s": 1e-3, "band_hz": [0.01, 0.5], "Wk": 9.2e-7, "Wd": 1e-7},
        "dc_leak": {"dt_s": 1e-3, "Wk": 4.07e-5, "Wd": 6.2e-6},
        "startup": {"time_constant_s": 0.5627, "settle_time_s": 10.0, "remaining": 1.9e-8}},
        "machine": {}}


@pytest.fixture
def summaries(tmp_path):
    write_json(tmp_path / "comfort_checks.json", _checks())
    return {"comfort_checks": {**_META, **comfort_checks(tmp_path, False)}}


@pytest.mark.parametrize("x, text", [(0.00021919, "0.022"), (0.012, "1.2"), (0.31, "31"),
                                     (1.5e-6, "0.00015"), (0.0009, "0.090"), (0.0, "0")])
def test_significant_percent(x, text):
    assert significant_percent(x) == text


def test_the_table3_agreement_is_signed_per_weighting(summaries):
    text = find_block("comfort_table3").render(summaries)
    assert "| Wk (23 bands) | +0.28 % (80 Hz: 0.1324 vs 0.132) | 0.09 % |" in text
    assert "| Wd (22 bands) | -0.33 % (16 Hz: 0.1246 vs 0.125) | 0.09 % |" in text


def test_the_wd_entry_and_the_leak(summaries):
    text = find_block("comfort_wd_10hz").render(summaries)
    assert "gives 0.2017, which is 4.9 % lower than the printed 0.212" in text
    assert "midpoint of 0.2018" in text
    leak = find_block("comfort_dc_leak").render(summaries)
    assert "4.1e-05 (Wk) and 6.2e-06 (Wd)" in leak


def test_the_discretisations_and_where_they_peak(summaries):
    text = find_block("comfort_discretisations").render(summaries)
    assert "| bilinear on the whole system, no pre-warping | 3.38 % | 1.69 % |" in text
    assert "| **impulse invariance + DC correction (used)** | **0.022 %** | **0.018 %** |" in text
    assert "alternatives peak at 80 Hz; that of the filter used at 78 Hz for Wk and 74 Hz" in text


def test_the_error_against_dt_and_the_start_up(summaries):
    text = find_block("comfort_against_dt").render(summaries)
    assert text.startswith("| dt [ms] | Wk 0.5-20 Hz | Wk 0.5-80 Hz | Wd 0.5-20 Hz | "
                           "Wd 0.5-80 Hz |")
    assert "| 1 | 0.0024 % | 0.024 % | 0.0012 % | 0.0024 % |" in text
    assert "down to 0.01 Hz, the error is at most 9.2e-05 % at 1 ms" in text
    start = find_block("comfort_startup").render(summaries)
    assert "time constant of 0.56 s" in start and "is 1.9e-08" in start


def test_a_file_of_another_subject_is_refused(tmp_path):
    write_json(tmp_path / "comfort_checks.json", {**_checks(), "subject": "roads"})
    with pytest.raises(ValueError, match="not a comfort checks file"):
        comfort_checks(tmp_path, False)
