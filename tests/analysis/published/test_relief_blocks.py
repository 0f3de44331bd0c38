"""The blocks of docs/model.md's open relief, from synthetic and committed summaries."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from analysis.published.blocks import find_block
from analysis.published.relief_blocks import RELIEF_BLOCKS

ROOT = Path(__file__).resolve().parents[3]

_MACHINE = {"description": "2 cores (test CPU)", "load_average_before": [1.0, 1.0, 1.0],
            "load_average_after": [2.0, 1.0, 1.0], "date": "2026-12-21",
            "repeats": {"schemes": 7, "model_against_classical": 15}}


def _row(peak, peak_half, j_h, vs_cvodes=None, error=None):
    row = {"J_h1ms": None if peak is None else 0.75, "peak_h1ms": peak,
           "peak_h0.5ms": peak_half, "J_h_vs_h2_percent": j_h}
    if vs_cvodes is not None:
        row["vs_cvodes"] = {"J_window_error_percent": vs_cvodes, "peak_window": 1.1914}
    if error:
        row["error"] = error
    return row


def _contender(model_peak):
    return {"rk4-small-gain": _row(4.5536, 4.5571, 0.00505),
            "rk4": _row(None, None, None, error="h = 0.001: SimulationError: simulation "
                        "diverged at t = 0.0080 s: state z_us1 = 3.9"),
            "exp-rk4": _row(model_peak, 1.5227, 0.0128, vs_cvodes=0.0317),
            "cvodes": {"J_window": 0.3, "peak_window": 1.1923}}


def _summary():
    limit = {"h1ms": {"position_error_m": 2.4e-4, "pressure_rms_error_over_peak": 0.00998}}
    results = {"road": {"kind": "square", "frequency_Hz": 0.1, "amplitude_m": 0.1,
                        "duration_s": 20.0, "h_s": 0.001},
               "realistic_gain": 3.2e-10, "small_gain": 2.2e-11, "sigma_K_h": 14.448,
               "reference": {"kind": "cvodes", "window_s": 6.0}, "repeats": 7,
               "contenders": {"ABCF": _contender(1.5218), "LQR": _contender(1.5224)},
               "every_limit": {"rk4-small-gain": {"h1ms": {}, "energy_max_rise_over_E0": -1e-6},
                               "rk4": {"h1ms": "SimulationError",
                                       "energy_max_rise_over_E0": "SimulationError"},
                               "exp-rk4": {**limit, "energy_max_rise_over_E0": 8.5e-7}},
               "timing": {"kernel": {"ABCF": "simd", "LQR": "simd"}}}
    us = {"classical rk4, K_r = 2.2e-11": 1.86, "model (exp-rk4), K_r = 3.2e-10": 2.26}
    timings = {"schemes": {c: {"rk4-small-gain": {"cost_ratio": 1.0},
                               "rk4": {"cost_ratio": 0.6},
                               "exp-rk4": {"cost_ratio": r}} for c, r in (("ABCF", 1.21),
                                                                          ("LQR", 1.1))},
               "model_against_classical": {c: {p: {"us_per_step": us, "ratio": 1.214}
                                               for p in ("simulator", "cost_batch")}
                                           for c in ("ABCF", "LQR")}}
    return {"relief_study": {"commands": ["python -m bench.relief_study"], "commit": "c",
                             "date": "d", "quick": False, "results": results,
                             "machine": {**_MACHINE, "timings": timings}}}


def test_the_scheme_table_has_a_row_per_scheme_and_the_pairs():
    rows = find_block("relief_schemes").render(_summary()).splitlines()
    assert rows[2] == "| classical RK4 | diverges at 8 ms | - / - | - / - | - / - | diverges | diverges | - |"
    assert rows[3].startswith("| classical RK4, former gain 2.2e-11 (another relief) | stable | "
                              "4.554 (4.557) / 4.554 (4.557) | +0.0050 % / +0.0050 % | - | - | never rises | 1.0 |")
    assert rows[4] == ("| **RK4, exponential stages (`phi_1`; the model)** | stable | 1.522 (1.523) / "
                       "1.522 (1.523) | +0.013 % / +0.013 % | +0.032 % / +0.032 % | 2.4e-4 m, 1 % | "
                       "rises by 8.5e-7 in one step | 1.1 to 1.2 |")
    assert "relief gain 3.2e-10 (`sigma K_r h` = 14.4); pairs are ABCF / LQR" in rows[-1]
    assert "machine-dependent: 2 cores (test CPU), load average 1.0 to 2.0, 2026-12-21" in rows[-1]


def test_the_peaks_and_cvodes_sentences():
    s = _summary()
    peaks = find_block("relief_peaks").render(s)
    assert ("peak `|P_L|/P_s` at 1 ms is 1.52 for the ABCF and 1.52 for the LQR, against 4.55 "
            "for the ABCF and 4.55 for the LQR with the former gain 2.2e-11") in peaks
    cvodes = find_block("relief_cvodes").render(s)
    assert cvodes.startswith("CVODES gives peaks of 1.192 / 1.192 `P_s` over its 6 s "
                             "(the model: 1.191 / 1.191;")


def test_the_timing_table_is_headed_by_the_machine():
    rows = find_block("relief_timing").render(_summary()).splitlines()
    assert rows[0].startswith("(wall times, machine-dependent: 2 cores (test CPU)")
    assert rows[0].endswith("medians of 15 interleaved repeats)")
    assert rows[4] == ("| compiled simulator (CasADi's C, one run, states only) | 1.86, 2.26, "
                       "1.21 | 1.86, 2.26, 1.21 |")


def test_every_block_reads_the_relief_study():
    assert {b.needs for b in RELIEF_BLOCKS} == {("relief_study",)}


def test_the_committed_summary_renders_its_model_peaks():
    committed = {"relief_study": json.loads((ROOT / "docs" / "data" /
                                             "relief_study.json").read_text())}
    c = committed["relief_study"]["results"]["contenders"]
    text = find_block("relief_peaks").render(committed)
    for name, row in c.items():
        assert f"{row['exp-rk4']['peak_h1ms']:.2f} for the {name}" in text
    table = find_block("relief_schemes").render(committed)
    assert f"{c['LQR']['exp-rk4']['peak_h1ms']:.3f} ({c['LQR']['exp-rk4']['peak_h0.5ms']:.3f})" in table
    assert committed["relief_study"]["quick"] is False
    assert pytest.approx(14.448, rel=1e-3) == committed["relief_study"]["results"]["sigma_K_h"]
