"""The blocks of docs/model.md rendered from synthetic summaries."""

from __future__ import annotations

import pytest

from analysis.published.blocks import find_block
from analysis.published.model_blocks import grouped, scientific

_META = {"commands": ["python -m model.verification plant"], "commit": "c", "date": "d", "quick": False}

_WHEEL_ON_ROAD = {"fraction": 0.0, "shortest_s": 0.0, "longest_s": 0.0}


def _run(air3, air4):
    return {"valve_saturated": 0.0, "relief_active": 0.0, "on_stop": 0.0, "airborne": 0.003,
            "pressure_peak_ratio": 0.0,
            "wheels": {"1": _WHEEL_ON_ROAD, "2": _WHEEL_ON_ROAD,
                       "3": {"fraction": 0.002, "shortest_s": air3[0], "longest_s": air3[1]},
                       "4": {"fraction": 0.003, "shortest_s": air4[0], "longest_s": air4[1]}}}


def _stop(depth, suspension, stiffness, omega_h):
    return {"penetration_m": depth, "suspension": suspension, "tangent_stiffness": stiffness,
            "omega_h": omega_h}


FIGURES = {
    "stiffness": {"plants": {
        "passive": {"largest_eigenvalue_abs": 72.53, "rk4_step_limit_s": 0.0384},
        "active_force": {"largest_eigenvalue_abs": 1001.0, "rk4_step_limit_s": 0.002782},
        "active_valve": {"largest_eigenvalue_abs": 410.5, "rk4_step_limit_s": 0.006784},
        "active_force_lag": {"largest_eigenvalue_abs": 445.7, "rk4_step_limit_s": 0.006249}},
        "stiffest": "active_force", "step_s": 0.0009998, "step_fraction_of_limit": 0.3594},
    "relief": {"band_Pa": 517125.0, "gain": 2.2e-11, "gain_l_min_per_MPa": 1.32,
               "eigenvalue_abs": 993.3, "step_s": 0.001, "step_product": 0.9933,
               "rk4_limit": 2.785, "valve_flow_m3_s": 3.3015e-4, "override": 0.1,
               "catalogue_gain": 3.192e-10, "catalogue_ratio": 14.51, "piston_speed_m_s": 0.1,
               "cap_per_speed_Pa": 1522727.0},
    "static": {"max_force_N": 3464.74, "slew_rate_N_s_per_m": 1.6645e9,
               "hydraulic_stiffness": 5.067e6, "tyre_loads_N": [4980.8, 2921.1],
               "contact_N": [5390.1, 5118.5, 3245.9, 3030.4], "gravity": 9.81},
    "memory": {"values_per_sample": 903, "limit_gib": 11.8, "step_s": 0.001,
               "longest_duration_s": 1754.2},
    "codegen": {"steps": [100, 1000, 10000], "bytes": [86208, 93476, 100899]},
    "stops": {"depths_m": [0.02, 0.03], "corner_force_N": [8000.0, 19500.0],
              "roads": {"sweep_passive": _stop(0.046, 1, 3.38e6, 0.2906),
                        "sweep_active": _stop(0.0301, 1, 1.557e6, 0.1973),
                        "hard_run": _stop(0.0378, 2, 2.343e6, 0.242)},
              "hydraulic_stiffness": 5.067e6, "hydraulic_omega_h": 0.3778},
    "training_road": {"step_s": 0.0009998,
                      "runs": {"passive": _run((0.006, 0.007), (0.009, 0.009)),
                               "active": _run((0.006, 0.006), (0.008, 0.008))},
                      "drop_m": 0.02, "drop_tyre_force_N": [3510.0] * 4,
                      "static_contact_N": [5390.1, 5118.5, 3245.9, 3030.4],
                      "passive_cost_change": -3.01e-5},
    "hard_run": {"road": {"amplitude": 0.1, "frequency": 1.0, "duration": 1.2, "step_s": 0.001},
                 "rtol": 1e-10, "atol": 1e-12,
                 "flags": {"valve_saturated": 0.4147, "relief_active": 0.0733, "on_stop": 0.3247,
                           "airborne": 0.2648, "pressure_peak_ratio": 3.96},
                 "position_error": 1.297e-5, "position_peak": 0.4093, "rate_error": 3.371e-3,
                 "rate_peak": 5.097, "pressure_error_ratio": 0.004168},
    "step_errors": {"steps_s": [0.0004999, 0.0009998, 0.0019996, 0.0039992],
                    "runs": {"passive": [{"position_error": e}
                                         for e in (2.29e-6, 4.08e-5, 5.26e-5, 2.48e-4)],
                             "active": [{"position_error": 1.5e-5, "force_error_N": 3e-13},
                                        {"position_error": 7.82e-5, "force_error_N": 1e-12},
                                        {"position_error": 1.53e-4, "force_error_N": 9e-13},
                                        {"position_error": None, "force_error_N": None}],
                             "feedback": [{"position_error": 1.19e-5, "force_error_N": 0.01933},
                                          {"position_error": 8.0e-5, "force_error_N": 0.3425},
                                          {"position_error": 1.2e-4, "force_error_N": 12.76},
                                          {"position_error": None, "force_error_N": None}]}}}

SUMMARIES = {"model_verification": {**_META, "results": FIGURES}}


def _render(name, summaries=SUMMARIES):
    return find_block(name).render(summaries)


def test_numbers_are_written_as_the_pages_write_them():
    assert grouped(5390.1) == "5 390" and grouped(1754.9) == "1 755"
    assert scientific(1.6645e9) == "1.66e9"
    assert scientific(9.96e-6, 1) == "1.0e-5"
    assert scientific(3.371e-3, 1) == "3.4e-3"


def test_the_stiffness_table_and_the_step_against_the_limit():
    rows = _render("model_stiffness").splitlines()
    assert rows[2] == "| passive | 72.5 1/s (wheel hop) | 38.4 ms |"
    assert rows[3] == ("| active, force loop (`tau_F` = 1 ms) | 1 001 1/s (the force loop, "
                       "`1/tau_F + beta`) | 2.78 ms |")
    assert rows[5] == "| active, force loop + valve lag | 446 1/s | 6.25 ms |"
    assert rows[-1] == ("The step of the training road, 0.9998 ms, is 36 % of the stability limit "
                        "of the stiffest mode, the active plant's force loop.")


def test_the_step_table_marks_the_diverged_runs():
    rows = _render("model_step_errors").splitlines()
    assert rows[2] == "| 0.50 | 2.3e-6 | 1.5e-5 | 1.2e-5 | 0.019 N |"
    assert rows[3] == "| 1.00 | 4.1e-5 | 7.8e-5 | 8.0e-5 | 0.34 N |"
    assert rows[5] == "| 4.00 | 2.5e-4 | unstable | unstable | - |"
    assert rows[-1] == "At h = 0.9998 ms the largest displacement error is 8.0e-5 of the response."


def test_the_hard_run_sentence_quotes_the_flags_and_errors():
    text = _render("model_hard_run")
    assert text.startswith("The run: a 10 cm, 1 Hz square road for 1.2 s at 1 ms")
    assert "saturated 41 % of the time, reliefs open 7 %, stops 32 %, a wheel airborne 26 %" in text
    assert "positions agree to 1.3e-5 m and the rates to 3.4e-3 m/s (peaks 0.41 m and 5.1 m/s)" in text
    assert "the pressures to 0.4 % of their peak" in text


def test_the_training_road_sentence():
    text = _render("model_training_road")
    assert ("passive: no stop or relief is touched, wheels 3 and 4 leave the road for 6 to 9 ms "
            "after each drop, 0.3 % of the time; active with zero force commands: no stop or "
            "relief is touched, wheels 3 and 4 leave the road for 6 to 8 ms") in text
    same = {**FIGURES["training_road"], "runs": {"passive": _run((0.006, 0.009), (0.009, 0.009)),
                                                 "active": _run((0.006, 0.009), (0.009, 0.009))}}
    alike = _render("model_training_road", {"model_verification": {
        **_META, "results": {**FIGURES, "training_road": same}}})
    assert "passive and active with zero force commands alike: no stop or relief" in alike
    assert "`k_t` x 2 cm = 3.5 kN against 3.0-3.2 kN of static load at the rear" in text
    assert "changes by -3.0e-5 (relative)" in text


def test_the_relief_stops_contact_derived_memory_and_code_sentences():
    relief = _render("model_relief")
    assert "`w` = 0.52 MPa wide and `K_r` = 2.2e-11 m^3/(s Pa) passes 1.3 L/min per MPa" in relief
    assert "`-sigma K_r` = -993 1/s" in relief and "`sigma K_r h` = 0.99 at `h` = 1 ms" in relief
    assert "(19.8 L/min at `P_s`) with a 10 % override would have 3.2e-10 m^3/(s Pa), 14.5 times" in relief
    assert "capped 1.52 MPa above" in relief
    stops = _render("model_stops")
    assert "8.0 kN at 2 cm and 19.5 kN at 3 cm" in stops
    assert "by 4.6 cm (suspension 1, tangent stiffness 3.4e6 N/m, wheel mode `omega h` = 0.29)" in stops
    assert "The stiffest of these is below the hydraulic spring `sigma A_p^2` = 5.07e6 N/m" in stops
    assert "5 390, 5 118, 3 246 and 3 030 N" in _render("model_contact")
    derived = _render("model_derived")
    assert "`A_p P_s` = 3 465 N" in derived and "1.66e9 N/s" in derived
    assert "4 981 N (front) and 2 921 N (rear)" in derived
    assert "(903 values a sample) can last 1 754 s at 1 ms" in _render("model_memory")
    assert _render("model_codegen") == ("The C source of the active chunk is 86 kB for 100 steps, "
                                        "93 kB for 1 000 steps and 101 kB for 10 000 steps: "
                                        "the loop is not unrolled.")


def test_a_stop_stiffer_than_the_hydraulic_spring_is_said_so():
    stops = dict(FIGURES["stops"], hydraulic_stiffness=2e6)
    summaries = {"model_verification": {**_META, "results": {**FIGURES, "stops": stops}}}
    assert "The stiffest of these is above the hydraulic spring" in _render("model_stops",
                                                                             summaries)


def test_the_seed0_runs_with_and_without_the_limits():
    def outputs(x):
        return {o: {"ise_reduction": x + 0.001 * i, "peak_reduction": 0.5}
                for i, o in enumerate(("z_s1", "z_s2", "z_s3", "z_s4", "z_us5", "roll"))}

    runs = {"main": {"outputs": outputs(0.9725)}, "limits_off": {"outputs": outputs(0.9700)}}
    text = _render("model_seed0_limits", {"readings_seed0": {**_META, "results": {"runs": runs}}})
    assert "by 97.25, 97.35, 97.45, 97.55, 97.65 % (z_s1..z_s4, z_us5) with the limits on" in text
    assert "by 97.00, 97.10" in text
    assert "differ by at most 0.25 percentage points" in text


@pytest.mark.parametrize("name", ["model_stiffness", "model_step_errors", "model_hard_run",
                                  "model_training_road", "model_relief", "model_stops",
                                  "model_contact", "model_derived", "model_memory",
                                  "model_codegen"])
def test_every_block_reads_the_verification_summary(name):
    assert find_block(name).needs == ("model_verification",)
