"""The rest_start summary (an ABCF whose ZE centres are not 0: rest offset, start-up, the
sweeps from rest and from zero) and the blocks of docs/comparison.md and docs/sweeps.md
rendered from it."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from analysis.published.analysis_summaries import rest_start
from analysis.published.blocks import find_block
from analysis.sweeps.start import START_SCHEMA_VERSION, write_start_effect
from model.workbench.outputs import write_file_set

ROOT = Path(__file__).resolve().parents[3]
_META = {"commands": ["python -m x"], "commit": "c", "date": "d", "quick": False}


def _comparison(folder: Path, offset: float, force: float, seat: float) -> None:
    row = {"displacement": {o: {"peak_m": offset * (2.0 if o == "z_us5" else 1.0)}
                            for o in ("z_s1", "z_s2", "z_s3", "z_s4", "z_us5")},
           "authority": {"force": {"peak_N": force}},
           "acceleration": {"seat": {"peak_m_s2": seat}}}
    centres = [[0.0, -500.0, -500.0, c4, 500.0, 500.0, 0.0] for c4 in (29.4, 29.4, 1.4, 1.4,
                                                                          -112.6)]
    data = {"metrics": {"roll_torque": {"passive": {}, "ABCF": row}},
            "contenders": [{"name": "passive", "info": {}},
                           {"name": "ABCF", "info": {"centres": centres}}],
            "settings": {"cases": [{"name": "roll_torque", "duration_s": 0.5}]}}
    write_file_set(folder, {"comparison.json": json.dumps(data).encode()},
                   "comparison.manifest.json")


@pytest.fixture(scope="module")
def summary(tmp_path_factory):
    folder = tmp_path_factory.mktemp("rest_start")
    _comparison(folder / "compare_rest", 3e-4, 68.6, 1e-16)
    _comparison(folder / "compare_zero", 3.1e-4, 96.3, 0.947)
    write_start_effect({"schema_version": START_SCHEMA_VERSION, "contender": "ABCF",
                        "point5": "seat", "sweeps": {
                            "fig13b": {"relative": [-0.0012, 0.00058], "at_rest": [True, True]},
                            "spring": {"relative": [0.00076, 0.0018], "at_rest": [True, False]}}},
                       folder / "start_effect")
    return {"rest_start": {**_META, **rest_start(folder, False)}}


def test_the_summary_reads_both_starts_and_the_sweeps(summary):
    r = summary["rest_start"]["results"]
    assert r["c4"] == [29.4, 29.4, 1.4, 1.4, -112.6]
    assert r["rest"]["force_peak_N"] == 68.6 and r["zero"]["seat_acc_peak_m_s2"] == 0.947
    assert "c4" not in r["zero"] and r["rest"]["duration_s"] == 0.5
    assert r["sweeps"]["fig13b"] == {"min": -0.0012, "max": 0.00058, "points": 2,
                                     "all_at_rest": True}
    assert r["sweeps"]["spring"]["all_at_rest"] is False


def test_the_comparison_sentence(summary):
    text = find_block("comparison_rest_start").render(summary)
    assert "`c4` = 29.4, 29.4, 1.4, 1.4, -112.6 N" in text
    assert "rests off zero by 0.30 mm at the front corners, 0.30 mm at the rear and 0.60 mm" \
        in text
    assert "largest actuator force is 96 N and its peak seat acceleration 0.95 m/s^2" in text
    assert "from its rest, 69 N" in text


def test_the_sweeps_sentence(summary):
    text = find_block("sweeps_rest_start").render(summary)
    assert "rests up to 0.60 mm off zero" in text
    assert "-0.12 to +0.06 % on Fig. 13b, +0.08 to +0.18 % on the spring sweep" in text
    assert "(not every point settled)" in text


def test_the_committed_summary_renders_its_own_numbers():
    committed = {"rest_start": json.loads((ROOT / "docs/data/rest_start.json").read_text())}
    r = committed["rest_start"]["results"]
    text = find_block("sweeps_rest_start").render(committed)
    assert f"rests up to {max(r['rest']['peak_m'].values()) * 1e3:.2f} mm" in text
    assert r["zero"]["seat_acc_peak_m_s2"] > r["rest"]["seat_acc_peak_m_s2"]
