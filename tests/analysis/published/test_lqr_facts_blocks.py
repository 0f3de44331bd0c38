"""The lqr_facts summary (python -m analysis.lqr_facts) and the docs/lqr.md blocks rendered
from it: the bump check, the designs' stability, the gain, the closed-loop poles and the
design variants."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from analysis.linear.facts import FACTS_SCHEMA_VERSION, write_design_facts
from analysis.published.analysis_summaries import lqr_facts
from analysis.published.blocks import find_block
from analysis.published.lqr_blocks import sci

ROOT = Path(__file__).resolve().parents[3]
_META = {"commands": ["python -m analysis.lqr_facts"], "commit": "c", "date": "d",
         "quick": False}


@pytest.fixture(scope="module")
def committed():
    return {"lqr_facts": json.loads((ROOT / "docs" / "data" / "lqr_facts.json").read_text())}


def _variant(ise, body, seat, force, saturated=0.0):
    return {"ise": ise, "acc_body_rms": body, "acc_seat_rms": seat, "force_max": force,
            "valve_saturated": saturated}


def _facts():
    names = ["z_c", "roll", "pitch", "dz_c", "dpitch", "z_us5", "v_us5"]
    rows = [[-3.04e4, 3.5e3, -1.6e4, -5.46e3, -4.1e3, 0.0, 0.0]] + [[0.0] * 7] * 4
    variants = {k: _variant(1e-3, 0.5, 0.1, 600.0) for k in
                ("default", "hrovat", "heave_seat_0.005", "force_500", "force_2000", "full",
                 "wheel_heaves")}
    variants["passive"] = _variant(6.8e-3, 0.57, 0.81, 0.0)
    variants["friction"] = _variant(9.6e-3, 1.3, 9.49, 3461.3, 0.829)
    return {"schema_version": FACTS_SCHEMA_VERSION,
            "bump": {"amplitude_m": 1e-3, "relative_difference": {"z_c": 7.52e-4, "pitch": 1.3e-3},
                     "halving_ratio": {"z_c": 1.9999, "pitch": 1.9996},
                     "remainder": {"z_c": 1.2e-7, "pitch": 2.74e-7}},
            "stability": {"sample_time_s": 1e-3, "design_fastest_pole": 76.8,
                          "force_loop_rate": 1001.0, "full_plant_real_max": -4.0396,
                          "full_plant_sampled_real_max": -4.0382,
                          "full_design_fastest_pole": 10111.0,
                          "full_design_fastest_real": -10111.0,
                          "full_design_sampled_z_max": 5.42},
            "gain": {"state_names": names, "coefficients": rows,
                     "heave": [-3.04e4, -2.7e4, -2.26e4, -1.86e4],
                     "heave_rate": [-5.46e3, -5.2e3, -3.1e3, -2.78e3], "tyre_max": 1.56e4,
                     "wheel_rate_max": 449.07, "seat_body": 9.51e4, "seat_roll_arm": -0.3762,
                     "seat_pitch_arm": -0.2361, "seat_arms": [-0.375, -0.234],
                     "seat_heave": -8.56e4, "seat_rate": 1122.0, "seat_spring": 1e5},
            "closed_loop_modes": [
                {"eigenvalue": [-9.03, 9.86], "frequency_hz": 2.128, "damping": 0.675,
                 "dominant": "z_us5", "share": 0.58, "oscillatory": True},
                {"eigenvalue": [-8.32, 67.95], "frequency_hz": 10.895, "damping": 0.122,
                 "dominant": "z_us2", "share": 0.31, "oscillatory": True}],
            "passive_seat_hz": 5.303, "variants": variants}


@pytest.fixture(scope="module")
def summary(tmp_path_factory):
    folder = tmp_path_factory.mktemp("lqr_facts")
    write_design_facts(_facts(), folder)
    return {"lqr_facts": {**_META, **lqr_facts(folder, False)}}


def test_the_summary_keeps_the_first_row_by_name_and_drops_the_matrix(summary):
    results = summary["lqr_facts"]["results"]
    gain = results["gain"]
    assert "coefficients" not in gain and "state_names" not in gain
    assert gain["first_row"] == {"z_c": -3.04e4, "pitch": -1.6e4, "roll": 3.5e3,
                                 "dz_c": -5.46e3, "dpitch": -4.1e3}
    assert "oscillatory" not in results["closed_loop_modes"][0]
    assert results["variants"]["friction"]["valve_saturated"] == 0.829


def test_sci():
    assert sci(-3.04e4) == "-3.0e4" and sci(8.5404e-4, 3) == "8.54e-4" and sci(77.0) == "7.7e1"


def test_the_gain_line_is_rendered_from_the_gain(summary):
    text = find_block("lqr_gain_structure").render(summary)
    assert ("`F_d1 = -3.0e4 z_c - 1.6e4 pitch + 3.5e3 roll - 5.5e3 dz_c - 4.1e3 dpitch + ...`"
            in text)
    assert "1.9e4 to 3.0e4 N/m and 2.8e3 to 5.5e3 N s/m in heave" in text
    assert "`F_d5 = 9.5e4 z_s5 - 8.6e4 z_us5 + 1.1e3 v_us5 + ...`" in text
    assert "86 % of the 100 kN/m seat spring" in text
    assert "the seat mode moves from 5.3 Hz to 2.1 Hz" in text


def test_the_stability_facts(summary):
    text = find_block("lqr_design_stability").render(summary)
    assert "the force loop (1001 1/s) is 13 times faster" in text
    assert "a force-loop pole at -1.0e4 1/s" in text and "largest |z| is 5.4" in text
    assert "valves saturated 83 % of the time, ISE 41 % *worse* than passive" in text
    assert "<= -4.04 1/s, sampled and held at 1 ms <= -4.04 1/s" in text


def test_the_bump_check(summary):
    text = find_block("lqr_bump_check").render(summary)
    assert "within 7.5e-4 and 1.3e-3 of the peak" in text
    assert "the remainder is 1.2e-7 / 2.7e-7 of the peak" in text


def test_the_poles_and_the_variants(summary):
    poles = find_block("lqr_closed_loop_poles").render(summary).splitlines()
    assert poles[2] == "| -9.03 +- 9.86j | 2.128 | 0.675 | seat (0.58) |"
    assert poles[3].endswith("| wheel FR (0.31) |")
    rows = find_block("lqr_variants").render(summary).splitlines()
    assert len(rows) == 9
    assert rows[7] == "| `friction=True` | 9.60e-3 | 1.300 | 9.49 | 3461 |"


def test_the_committed_summary_renders_its_own_numbers(committed):
    facts = committed["lqr_facts"]["results"]
    text = find_block("lqr_variants").render(committed)
    default = facts["variants"]["default"]
    assert f"| default | {sci(default['ise'], 3)} | {default['acc_body_rms']:.3f} |" in text
    assert facts["variants"]["default"]["ise"] < 0.2 * facts["variants"]["passive"]["ise"]
    wheels = find_block("lqr_wheel_heaves").render(committed)
    assert f"instead of {sci(default['ise'], 3)} m^2 s" in wheels
