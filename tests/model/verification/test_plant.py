"""The model's verification figures (model/verification/plant.py) and
``python -m model.verification plant``."""

import json

import numpy as np
import pytest

from model.experiment import experiment_memory
from model.parameters import GRAVITY, Parameters
from model.roads.profiles import TRAINING_FREQUENCY
from model.verification import plant
from model.verification.plant import (CHUNK_SIZES, RK4_STABILITY_LIMIT, VERIFICATION_FILE,
                                      airborne_episodes, generated_sizes, memory_example,
                                      read_verification, relief_figures, static_loads,
                                      step_errors, stiffness_at_rest, stop_figures,
                                      training_road_limits, verification_figures,
                                      write_verification)
from model.verification.cli import PLANT_PARTS, main

P = Parameters()


def test_the_force_loop_is_the_stiffest_mode_and_moves_with_tau_F():
    s = stiffness_at_rest()
    force = s["plants"]["active_force"]
    assert force["largest_eigenvalue_abs"] == pytest.approx(1 / P.hydraulics.tau_F
                                                            + P.hydraulics.beta, rel=1e-9)
    assert s["stiffest"] == "active_force"
    assert force["rk4_step_limit_s"] == pytest.approx(RK4_STABILITY_LIMIT
                                                      / force["largest_eigenvalue_abs"])
    assert s["step_fraction_of_limit"] == pytest.approx(s["step_s"] / force["rk4_step_limit_s"])
    assert s["plants"]["passive"]["rk4_step_limit_s"] > 10 * force["rk4_step_limit_s"]
    slower = stiffness_at_rest(P.with_overrides({"tau_F": 2e-3}))["plants"]["active_force"]
    assert slower["largest_eigenvalue_abs"] < 0.6 * force["largest_eigenvalue_abs"]


def test_the_relief_figures_follow_the_gain():
    r = relief_figures()
    assert r["step_product"] == pytest.approx(P.hydraulics.sigma * P.limits.relief_gain * 1e-3)
    assert r["cap_per_speed_Pa"] == pytest.approx(P.hydraulics.A_p * 0.1 / P.limits.relief_gain)
    assert r["catalogue_ratio"] == pytest.approx(r["catalogue_gain"] / r["gain"])
    # the valve's full flow at P_L = 0, the textbook orifice equation
    assert r["valve_flow_m3_s"] * 60e3 == pytest.approx(19.8, abs=0.1)
    doubled = relief_figures(P.with_overrides({"relief_gain": 2 * P.limits.relief_gain}))
    assert doubled["step_product"] == pytest.approx(2 * r["step_product"])
    assert doubled["catalogue_ratio"] == pytest.approx(r["catalogue_ratio"] / 2)


def test_airborne_episodes_are_the_runs_of_ones():
    assert airborne_episodes(np.array([0, 1, 1, 0, 0, 1, 0, 1, 1, 1])) == [2, 1, 3]
    assert airborne_episodes(np.zeros(5)) == []


def test_static_loads_carry_the_weight():
    s = static_loads()
    v = P.vehicle
    assert sum(s["contact_N"]) == pytest.approx((v.M_s + sum(v.M_us)) * GRAVITY, rel=1e-12)
    assert s["max_force_N"] == pytest.approx(P.hydraulics.A_p * P.hydraulics.P_s)
    assert 2 * sum(s["tyre_loads_N"]) == pytest.approx((v.M_s + sum(v.M_us[:4])) * GRAVITY,
                                                        rel=1e-12)


def test_the_memory_example_fits_its_limit():
    m = memory_example(limit_gib=1.0)
    assert m["values_per_sample"] * 8 == experiment_memory(1, ("passive", "active"))
    samples = int(m["longest_duration_s"] / m["step_s"]) + 1
    assert samples * m["values_per_sample"] * 8 <= 2 ** 30
    assert (samples + 2) * m["values_per_sample"] * 8 > 2 ** 30


def test_the_training_road_lifts_only_the_rear_tyres_and_touches_no_other_limit():
    t = training_road_limits()
    for run in t["runs"].values():
        assert run["relief_active"] == run["on_stop"] == 0.0
        assert run["wheels"]["1"]["fraction"] == run["wheels"]["2"]["fraction"] == 0.0
        assert run["wheels"]["3"]["fraction"] > 0 and run["wheels"]["4"]["fraction"] > 0
        assert 0 < run["airborne"] < 0.01
        assert 0 < run["wheels"]["4"]["longest_s"] < 0.02
    assert t["drop_tyre_force_N"][2] > max(t["static_contact_N"][2:])
    assert 0 < abs(t["passive_cost_change"]) < 1e-3


def test_rk4_errors_grow_with_the_step_and_the_active_plant_diverges_at_4_ms():
    """On the first half period, the first jump (the whole period against CVODES:
    tests/model/test_simulation.py::test_compiled_agrees_with_cvodes)."""
    e = step_errors(steps_per_period=(3000, 750), runs=("active",), periods=0.5)
    assert e["steps_s"] == pytest.approx([1 / TRAINING_FREQUENCY / n for n in (3000, 750)])
    fine, coarse = e["runs"]["active"]
    assert 0 < fine["position_error"] < 2e-4
    assert fine["force_error_N"] < 1e-6           # zero force commands: the pressures stay 0
    assert coarse == {"position_error": None, "force_error_N": None}


def test_stops_stiffen_with_penetration_and_stay_below_the_hydraulic_spring():
    s = stop_figures()
    k, e_p = P.limits.k_stop[0], P.limits.stop_progression
    assert s["corner_force_N"] == pytest.approx([k * e * (1 + (e / e_p) ** 2)
                                                 for e in s["depths_m"]])
    for r in s["roads"].values():
        assert r["penetration_m"] > 0
        assert r["tangent_stiffness"] < s["hydraulic_stiffness"]


def test_the_command_writes_the_parts_asked_for(tmp_path, capsys):
    out = tmp_path / "verify"
    assert main(["plant", "--part", "relief", "--part", "static", "--set", "relief_gain=1.1e-11",
                 "--quiet", "--out", str(out)]) == 0
    data = read_verification(out)
    assert set(data["figures"]) == {"relief", "static"}
    assert data["parameters"]["relief_gain"] == 1.1e-11
    assert data["figures"]["relief"]["step_product"] == pytest.approx(
        P.hydraulics.sigma * 1.1e-11 * 1e-3)
    assert "verification.json" in capsys.readouterr().out


def test_the_reader_refuses_another_version(tmp_path):
    write_verification(tmp_path, verification_figures(parts=["static"]))
    assert read_verification(tmp_path / VERIFICATION_FILE)["figures"]["static"]
    (tmp_path / VERIFICATION_FILE).write_text(json.dumps({"version": 0, "figures": {}}))
    with pytest.raises(ValueError, match="version"):
        read_verification(tmp_path)
    with pytest.raises(ValueError, match="unknown part"):
        verification_figures(parts=["nope"])


def test_the_generated_chunk_is_a_loop_not_unrolled(monkeypatch):
    g = generated_sizes(steps=(10, 1000))
    assert g["steps"] == [10, 1000]
    small, large = g["bytes"]
    assert small < large < 1.5 * small  # 100 times the steps
    # the part measures at CHUNK_SIZES (building the 10 000-step chunk takes seconds)
    assert CHUNK_SIZES == (100, 1000, 10000)
    monkeypatch.setattr(plant, "generated_sizes", lambda: {"steps": list(CHUNK_SIZES)})
    assert verification_figures(parts=["codegen"]) == {"codegen": {"steps": [100, 1000, 10000]}}


def test_the_command_offers_every_part():
    """The command's ``--part`` choices are the library's parts (kept apart for ``--help``)."""
    from model.verification.plant import PARTS

    assert PLANT_PARTS == tuple(PARTS)
