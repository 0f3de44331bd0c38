"""analysis.linear.checks and analysis.linear.facts: the bump check, the LQR design's facts,
their file and ``python -m analysis.lqr_facts``."""

from __future__ import annotations

import json

import numpy as np
import pytest

from analysis.linear.checks import bump_agreement
from analysis.linear.facts import (FACTS_FILE, closed_loop_modes, design_facts, gain_structure,
                                   read_design_facts, stability, wheel_heave_names,
                                   write_design_facts)
from analysis.lqr_facts import main
from model.controllers.lqr import design_lqr
from model.parameters import Parameters
from tests.cli import run_in_process


@pytest.fixture(scope="module")
def facts():
    return design_facts()


def test_bump_difference_is_the_damper_term():
    """The difference halves with the amplitude; what remains at zero amplitude is small."""
    b = bump_agreement()
    for q in ("z_c", "pitch"):
        assert 0 < b["relative_difference"][q] < 3e-3
        assert b["halving_ratio"][q] == pytest.approx(2.0, rel=0.1)
        assert b["remainder"][q] < 1e-5


def test_stability_of_the_designs():
    design, full = design_lqr(), design_lqr(model="full")
    s = stability(design, full)
    assert s["force_loop_rate"] == pytest.approx(1 / design.parameters.hydraulics.tau_F
                                                 + design.parameters.hydraulics.beta)
    assert s["design_fastest_pole"] == pytest.approx(np.abs(design.poles).max())
    assert s["full_plant_real_max"] < -3.0 and s["full_plant_sampled_real_max"] < -3.0
    assert s["full_design_fastest_pole"] > 5e3 and s["full_design_fastest_real"] < 0
    assert s["full_design_sampled_z_max"] > 1.0          # unstable once sampled


def test_gain_structure_reads_minus_K():
    design = design_lqr()
    g = gain_structure(design)
    C = np.array(g["coefficients"])
    np.testing.assert_array_equal(C, -design.K)
    j = g["state_names"].index("z_c")
    assert g["heave"] == list(-design.K[:4, j])
    assert g["seat_body"] == -design.K[4, j]
    assert g["seat_spring"] == Parameters().vehicle.k_s[4]
    assert g["tyre_max"] >= max(abs(C[i, g["state_names"].index("tyre_defl1")])
                                for i in range(4))


def test_closed_loop_modes_name_the_wheels():
    design = design_lqr()
    modes = closed_loop_modes(design)
    assert len(modes) == 8 and all(m["eigenvalue"][0] < 0 for m in modes)
    assert {m["dominant"] for m in modes} <= set(wheel_heave_names(design.state_names))
    assert wheel_heave_names(("tyre_defl2", "z_c")) == ("z_us2", "z_c")


def test_design_facts_and_variants(facts):
    v = facts["variants"]
    assert set(v) == {"passive", "default", "hrovat", "heave_seat_0.005", "force_500",
                      "force_2000", "friction", "full", "wheel_heaves"}
    assert v["default"]["ise"] < 0.2 * v["passive"]["ise"]
    assert v["friction"]["acc_seat_rms"] > 10 * v["default"]["acc_seat_rms"]
    assert v["friction"]["valve_saturated"] > 0.3
    assert v["force_500"]["force_max"] < v["default"]["force_max"] < v["force_2000"]["force_max"]
    assert v["passive"]["force_max"] == 0.0
    assert facts["passive_seat_hz"] == pytest.approx(5.3, abs=0.1)


def test_file_round_trip_and_errors(facts, tmp_path):
    path = write_design_facts(facts, tmp_path)
    assert path == tmp_path / FACTS_FILE
    back = read_design_facts(tmp_path)
    assert back == json.loads(json.dumps(back)) and back["stability"] == facts["stability"]
    (tmp_path / "bad.json").write_text('{"schema_version": 99}')
    with pytest.raises(ValueError, match="schema version"):
        read_design_facts(tmp_path / "bad.json")
    (tmp_path / "text.json").write_text("not json")
    with pytest.raises(ValueError, match="not JSON"):
        read_design_facts(tmp_path / "text.json")


def test_cli_writes_the_facts(facts, tmp_path, capsys, monkeypatch):
    """The command writes what design_facts gives for its parameters (computed once, by the
    module's fixture)."""
    import analysis.lqr_facts

    asked = []
    monkeypatch.setattr(analysis.lqr_facts, "design_facts",
                        lambda parameters: asked.append(parameters) or facts)
    run = run_in_process(main, ["--quiet", "--set", "k_s5=21000", "--out", str(tmp_path / "f")],
                         capsys)
    assert run.returncode == 0 and run.stdout == ""
    assert [p.vehicle.k_s[4] for p in asked] == [21000.0]
    written = read_design_facts(tmp_path / "f")
    assert written == json.loads(json.dumps(facts))
    assert written["variants"]["default"]["ise"] > 0


def test_cli_refuses_an_output_under_a_file(tmp_path, capsys):
    (tmp_path / "file").write_text("x")
    run = run_in_process(main, ["--out", str(tmp_path / "file" / "sub")], capsys)
    assert run.returncode == 2
    assert "--out" in run.stderr
