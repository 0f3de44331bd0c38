"""model.evaluation.metrics: closed forms on hand-built results, and a real passive run."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from model.evaluation.comfort import weighted_rms, weighting_response
from model.evaluation.metrics import DISPLACEMENTS, eq20_cost, flatten, metric_unit, ride_metrics
from model.feedback import CONTROLLED_POINTS
from model.parameters import Parameters
from model.simulation import SimulationResult

DT = 1e-3
N = 10_000                     # 10 s: exactly 10 periods of 1 Hz and 50 of 5 Hz
T = np.arange(N) * DT
A = 0.02                       # displacement amplitude [m]
PARAMS = Parameters()


def _sine(amplitude: float, frequency: float = 1.0) -> np.ndarray:
    return amplitude * np.sin(2 * np.pi * frequency * T)


def _result(active: bool, extra: dict | None = None) -> SimulationResult:
    cols: dict[str, np.ndarray] = {n: _sine(A) for n in DISPLACEMENTS}
    cols["acc_body"] = _sine(1.0, 5.0)
    cols["acc_seat"] = _sine(2.0, 5.0)
    for i in range(1, 6):
        cols[f"defl{i}"] = _sine(0.01 * i)
    for i in range(1, 5):
        cols[f"tyre_load{i}"] = _sine(500.0)
    if active:
        for i in range(1, 6):
            cols[f"F{i}"] = _sine(1000.0)
            cols[f"x_v{i}"] = _sine(1.5e-3)
            cols[f"P_L{i}"] = _sine(2e6)
            cols[f"valve_saturated{i}"] = np.zeros(N)
            cols[f"sqrt_clamped{i}"] = np.zeros(N)
            cols[f"relief_active{i}"] = np.zeros(N)
            cols[f"relief_flow{i}"] = np.zeros(N)
    cols.update(extra or {})
    names = tuple(cols)
    return SimulationResult(t=T, states=np.zeros((N, 1)),
                            outputs=np.column_stack([cols[n] for n in names]),
                            state_names=("x",), output_names=names)


def test_sine_peak_rms_ise_are_closed_forms():
    m = ride_metrics(_result(False), PARAMS)
    for name in DISPLACEMENTS:
        unit = "rad" if name in ("pitch", "roll") else "m"
        d = m["displacement"][name]
        assert d[f"peak_{unit}"] == pytest.approx(A, rel=1e-12)
        assert d[f"rms_{unit}"] == pytest.approx(A / math.sqrt(2), rel=1e-12)
        assert d[f"ise_{unit}2s"] == pytest.approx(A**2 / 2 * N * DT, rel=1e-12)
    # eq. 20 sums per sample (m^2): 0.5 * sum_i sum_k z_i(t_k)^2 = 0.5 * 5 * N * A^2 / 2
    assert m["cost"]["J_eq20_m2"] == pytest.approx(0.5 * len(CONTROLLED_POINTS) * A**2 / 2 * N,
                                                   rel=1e-12)
    assert m["cost"]["J_eq20_m2"] == pytest.approx(
        eq20_cost([m["displacement"][n]["ise_m2s"] for n in CONTROLLED_POINTS], DT), rel=1e-15)
    assert metric_unit("cost.J_eq20_m2") == "m^2"
    assert m["acceleration"]["seat"]["peak_m_s2"] == pytest.approx(2.0, rel=1e-12)
    assert m["acceleration"]["body"]["rms_m_s2"] == pytest.approx(1 / math.sqrt(2), rel=1e-12)
    assert m["suspension_travel"]["defl3"] == pytest.approx(
        {"peak_m": 0.03, "rms_m": 0.03 / math.sqrt(2), "free_travel_ratio": 0.03 / 0.08,
         "stop_fraction": 0.0}, rel=1e-12)
    # equal to SimulationResult.metrics without a settle time
    r = _result(False)
    ref = r.metrics(["z_s1"])["z_s1"]
    assert m["displacement"]["z_s1"] == {"peak_m": ref["peak"], "rms_m": ref["rms"],
                                         "ise_m2s": ref["ise"]}


def test_tyre_load_ratio_uses_static_loads():
    static = PARAMS.vehicle.static_tyre_loads
    np.testing.assert_allclose(static, [4981, 4981, 2921, 2921], atol=0.5)
    tyre = ride_metrics(_result(False), PARAMS)["tyre_load"]
    for i, s in enumerate(static, 1):
        assert tyre[f"tyre_load{i}"]["peak_ratio"] == pytest.approx(500 / s, rel=1e-12)
        assert tyre[f"tyre_load{i}"]["rms_ratio"] == pytest.approx(500 / s / math.sqrt(2))
        assert tyre[f"tyre_load{i}"]["lift_off_fraction"] == 0.0
    lifted = _result(False, {"tyre_load3": np.full(N, 1.5 * static[2])})
    assert ride_metrics(lifted, PARAMS)["tyre_load"]["tyre_load3"]["lift_off_fraction"] == 1.0


def test_travel_used_time_on_stops_and_airborne_time():
    lim = PARAMS.limits
    defl = np.full(N, -0.5 * lim.travel_bump[1])
    defl[:100] = -1.25 * lim.travel_bump[1]                # 0.1 s a quarter into the bump stop
    defl[5000:5300] = 1.1 * lim.travel_rebound[1]          # 0.3 s into the rebound stop
    on = ((defl < -lim.travel_bump[1]) | (defl > lim.travel_rebound[1])).astype(float)
    air = np.zeros(N)
    air[2000:2040] = 1.0                                   # wheel 4 off the road for 40 ms
    m = ride_metrics(_result(False, {"defl2": defl, "on_stop2": on, "airborne4": air}), PARAMS)
    d2 = m["suspension_travel"]["defl2"]
    assert d2["free_travel_ratio"] == pytest.approx(1.25, rel=1e-12)
    assert d2["stop_fraction"] == pytest.approx(0.04)                 # 0.4 s of 10 s
    assert m["suspension_travel"]["defl1"]["stop_fraction"] == 0.0
    assert m["tyre_load"]["tyre_load4"]["airborne_fraction"] == pytest.approx(0.004)
    assert m["tyre_load"]["tyre_load1"]["airborne_fraction"] == 0.0
    assert metric_unit("suspension_travel.defl2.stop_fraction") == "-"
    assert metric_unit("actuator.all.relief_peak_flow_m3_s") == "m^3/s"


def test_real_run_over_a_large_step_reports_the_limits(active_sim):
    from model.roads.profiles import square_road
    from model.roads.profile import time_grid
    road = square_road(time_grid(12.0, DT), amplitude=0.1, frequency=0.1)
    r = active_sim.run(road, PARAMS)
    m = ride_metrics(r, PARAMS)
    flags = r.flags()
    travel = m["suspension_travel"]
    assert max(travel[f"defl{i}"]["free_travel_ratio"] for i in range(1, 6)) > 1.0
    assert max(travel[f"defl{i}"]["stop_fraction"] for i in range(1, 6)) <= flags["on_stop"]
    assert max(travel[f"defl{i}"]["stop_fraction"] for i in range(1, 6)) > 0
    assert max(m["tyre_load"][f"tyre_load{i}"]["airborne_fraction"] for i in range(1, 5)) > 0
    assert m["actuator"]["all"]["relief_active_fraction"] == pytest.approx(flags["relief_active"])
    assert m["actuator"]["all"]["relief_peak_flow_m3_s"] > 0
    assert m["actuator"]["all"]["pressure_peak_ratio"] == pytest.approx(
        flags["pressure_peak_ratio"])


def test_weighted_rms_matches_comfort_module():
    r = _result(False)
    for settle in (0.0, 4.0):
        m = ride_metrics(r, PARAMS, settle_time=settle)
        for group, name, amp in (("body", "acc_body", 1.0), ("seat", "acc_seat", 2.0)):
            expected = weighted_rms(r.output(name), DT, "Wk", settle_time=settle)
            assert m["acceleration"][group]["wk_rms_m_s2"] == pytest.approx(expected, rel=1e-12)
    # after the start-up transient: A |Wk(5 Hz)| / sqrt(2)
    m = ride_metrics(r, PARAMS, settle_time=4.0)
    gain = abs(weighting_response("Wk", 5.0))
    assert m["acceleration"]["seat"]["wk_rms_m_s2"] == pytest.approx(2 * gain / math.sqrt(2),
                                                                     rel=2e-3)


def test_settle_time_window_and_validation():
    m = ride_metrics(_result(False), PARAMS, settle_time=2.5)
    assert m["window"] == {"settle_time_s": 2.5, "start_s": pytest.approx(2.5), "end_s": T[-1],
                           "samples": N - 2500}
    for bad, msg in ((-1.0, "non-negative"), (float("nan"), "finite"), (10.0, "leaves"),
                     ("1", "number")):
        with pytest.raises(ValueError, match=msg):
            ride_metrics(_result(False), PARAMS, settle_time=bad)
    with pytest.raises(ValueError, match="unknown output 'acc_seat'"):
        r = _result(False)
        keep = [i for i, n in enumerate(r.output_names) if n != "acc_seat"]
        ride_metrics(SimulationResult(T, r.states, r.outputs[:, keep], r.state_names,
                                      tuple(r.output_names[i] for i in keep)), PARAMS)


def test_passive_has_no_actuator_entries_active_has_them():
    assert "actuator" not in ride_metrics(_result(False), PARAMS)
    sat = np.zeros(N)
    sat[:1000] = 1.0                                    # 10 % of the time, actuator 2
    r = _result(True, {"valve_saturated2": sat})
    m = ride_metrics(r, PARAMS)
    act = m["actuator"]
    assert m["plant"] == "active"
    f_max = PARAMS.hydraulics.max_force
    assert f_max == pytest.approx(3464.7375)
    assert act["F1"]["peak_N"] == pytest.approx(1000.0)
    assert act["F1"]["rms_N"] == pytest.approx(1000.0 / math.sqrt(2))
    assert act["F5"]["peak_ratio"] == pytest.approx(1000.0 / f_max)
    assert act["x_v3"]["peak_ratio"] == pytest.approx(0.5)          # 1.5 mm of 3 mm
    assert act["x_v2"]["saturated_fraction"] == pytest.approx(0.1)
    assert act["x_v1"]["saturated_fraction"] == 0.0
    assert act["all"]["valve_saturated_fraction"] == pytest.approx(r.flags()["valve_saturated"])
    assert act["all"]["valve_saturated_fraction"] == pytest.approx(0.1)
    assert act["all"]["pressure_peak_ratio"] == pytest.approx(2e6 / PARAMS.hydraulics.P_s)
    # the window applies to the flags too
    assert ride_metrics(r, PARAMS, settle_time=1.0)["actuator"]["all"][
        "valve_saturated_fraction"] == 0.0


def test_flatten_is_json_and_units_are_in_the_keys():
    m = ride_metrics(_result(True), PARAMS)
    json.dumps(m, allow_nan=False)
    flat = flatten(m)
    assert all(isinstance(v, float) for v in flat.values())
    assert "plant" not in flat and flat["window.samples"] == N
    assert flat["displacement.pitch.peak_rad"] == pytest.approx(A)
    assert metric_unit("displacement.pitch.rms_rad") == "rad"
    assert metric_unit("displacement.z_c.ise_m2s") == "m^2 s"
    assert metric_unit("acceleration.seat.wk_rms_m_s2") == "m/s^2"
    assert metric_unit("actuator.F1.peak_N") == "N"
    assert metric_unit("tyre_load.tyre_load1.rms_ratio") == "-"
    assert metric_unit("window.samples") == ""
    leaves = [k for k in flat if not k.startswith("window.samples")]
    assert all(metric_unit(k) for k in leaves), [k for k in leaves if not metric_unit(k)]


def test_real_passive_run(passive_sim):
    from model.roads.profiles import bump_road
    from model.roads.profile import time_grid
    r = passive_sim.run(bump_road(time_grid(1.5, DT)), PARAMS)
    m = ride_metrics(r, PARAMS)
    assert "actuator" not in m and m["plant"] == "passive"
    ref = r.metrics(["z_us5", "defl1"])
    assert m["displacement"]["z_us5"]["peak_m"] == ref["z_us5"]["peak"]
    assert m["suspension_travel"]["defl1"]["rms_m"] == ref["defl1"]["rms"]
    assert 0 < m["acceleration"]["seat"]["wk_rms_m_s2"] < m["acceleration"]["seat"]["rms_m_s2"] * 2
