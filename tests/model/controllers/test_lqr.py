"""model.controllers.lqr: weights, Riccati solution, the CasADi law and the nonlinear closed loop."""

from __future__ import annotations

import json
import math

import casadi as ca
import control
import numpy as np
import pytest

from model.controllers.lqr_weights import LQRWeights
from model.controllers.lqr import (closed_loop_poles, design_lqr, design_model, design_summary,
                                   lqr_controller, weight_matrices)
from model.dynamics import PRESSURE_SCALE, build_plant
from model.parameters import Parameters
from model.simulation import Simulator
from model.roads.profiles import training_road

P = Parameters()
PLANT = build_plant(True, "force")
CONTROLLED = ("z_s1", "z_s2", "z_s3", "z_s4", "z_us5")


@pytest.fixture(scope="module")
def design():
    return design_lqr()


@pytest.fixture(scope="module")
def runs(design, passive_sim):
    """Passive and LQR on the training square road (3 periods, h = 0.9998 ms)."""
    road = training_road()
    ctrl = lqr_controller(design)
    sim = Simulator(active=True, controller=ctrl)
    return {"passive": passive_sim.run(road), "lqr": sim.run(road),
            "sim": sim, "road": road}


# --------------------------------------------------------------------------- weights
def test_weight_matrices_closed_form():
    """Q = C^T W C, N = C^T W D, R = D^T W D + I/F^2 on a three-output toy model."""
    C = np.array([[1.0, 0.0], [0.0, 1.0], [2.0, 3.0]])
    D = np.array([[0.0], [0.0], [5.0]])
    names = ["z_c", "roll", "acc_body"]
    w = LQRWeights.only(acc_body=2.0, force=10.0)
    Q, N, R = weight_matrices(C, D, names, w)
    c = np.array([2.0, 3.0])
    np.testing.assert_allclose(Q, np.outer(c, c) / 4.0, rtol=1e-15)
    np.testing.assert_allclose(N, (c * 5.0 / 4.0)[:, None], rtol=1e-15)
    np.testing.assert_allclose(R, [[25.0 / 4.0 + 1.0 / 100.0]], rtol=1e-15)
    # one position weight: a pure state weight, no cross term
    Q, N, R = weight_matrices(C, D, names, LQRWeights.only(heave=0.1, force=10.0))
    np.testing.assert_allclose(Q, [[100.0, 0.0], [0.0, 0.0]], rtol=1e-14)
    np.testing.assert_array_equal(N, 0.0)
    np.testing.assert_allclose(R, [[0.01]], rtol=1e-15)


def test_scalar_riccati_with_cross_term():
    """dx = a x + b u, y = c x + d u weighted by 1/s^2, plus effort 1/F^2.

    With q = c^2/s^2, n = c d/s^2, r = d^2/s^2 + 1/F^2 the ARE
    2 a S - (b S + n)^2 / r + q = 0 has the stabilising root
    S = (r a - n b + sqrt((r a - n b)^2 + b^2 (q r - n^2))) / b^2.
    """
    a, b, c, d, s_max, F = 0.5, 2.0, 3.0, 0.7, 0.5, 4.0
    Q, N, R = weight_matrices([[c]], [[d]], ["acc_body"], LQRWeights.only(acc_body=s_max, force=F))
    q, n, r = c**2 / s_max**2, c * d / s_max**2, d**2 / s_max**2 + 1 / F**2
    assert (Q[0, 0], N[0, 0], R[0, 0]) == pytest.approx((q, n, r), rel=1e-15)
    S = (r * a - n * b + math.sqrt((r * a - n * b) ** 2 + b**2 * (q * r - n**2))) / b**2
    K, S_ctrl, E = control.lqr([[a]], [[b]], Q, R, N, method="scipy")
    assert S_ctrl[0, 0] == pytest.approx(S, rel=1e-10)
    assert K[0, 0] == pytest.approx((b * S + n) / r, rel=1e-10)
    assert E[0].real < 0


def test_design_uses_the_output_weights():
    """Only a heave weight on the design model: Q = e_1 e_1^T / 0.1^2, N = 0, R = I/1e6."""
    dz = design_lqr(weights=LQRWeights.only(heave=0.1, force=1000.0))
    expected = np.zeros((16, 16))
    expected[0, 0] = 100.0
    np.testing.assert_allclose(dz.Q, expected, atol=1e-12)
    np.testing.assert_allclose(dz.N, 0.0, atol=1e-12)
    np.testing.assert_allclose(dz.R, np.eye(5) / 1e6, rtol=1e-12)
    assert np.all(dz.poles.real < 0)


@pytest.mark.parametrize("kwargs,message", [
    ({"acc_body": -1.0}, "acc_body must be a positive largest acceptable value"),
    ({"travel": float("nan")}, "travel must be a positive"),
    ({"force": 0.0}, "force must be a positive"),
    ({"tyre": "1 cm"}, "tyre (largest acceptable value) must be a real number"),
    ({"outputs": (("defl1", -0.1),)}, "outputs['defl1'] must be a positive"),
    ({"outputs": ("defl1",)}, "outputs must be (name, value) pairs"),
])
def test_bad_weights(kwargs, message):
    with pytest.raises(ValueError, match=re_escape(message)):
        LQRWeights(**kwargs)


def re_escape(text):
    import re
    return re.escape(text)


def test_bad_designs():
    with pytest.raises(ValueError, match="unknown output 'z_moon'"):
        design_lqr(weights=LQRWeights(outputs=(("z_moon", 1.0),)))
    with pytest.raises(ValueError, match="R is not positive definite"):
        design_lqr(weights=LQRWeights.only(heave=0.01))
    with pytest.raises(ValueError, match="unknown LQR weight"):
        design_lqr(weights={"comfort": 1.0})
    with pytest.raises(ValueError, match="unknown LQR weight"):
        LQRWeights.only(comfort=1.0)
    with pytest.raises(ValueError, match="unknown design model 'tiny'"):
        design_lqr(model="tiny")


def test_weights_dict_is_json_and_round_trips(design):
    d = design.weights_dict()
    text = json.dumps(d, allow_nan=False)
    assert json.loads(text)["model"] == "reduced"
    assert LQRWeights(**d["weights"]) == design.weights
    w = LQRWeights(heave=None, outputs=(("defl1", 0.03),))
    assert LQRWeights(**json.loads(json.dumps(w.to_dict()))) == w
    assert w.to_dict()["heave"] == "inf"          # one encoding of infinity in JSON
    assert design_lqr(weights=design.weights.to_dict()).K == pytest.approx(design.K)


# --------------------------------------------------------------------------- the design
def test_riccati_solution_and_closed_loop_poles(design):
    S, A, B, Q, R, N, K = design.S, design.A, design.B, design.Q, design.R, design.N, design.K
    assert K.shape == (5, 16) and len(design.state_names) == 16
    np.testing.assert_allclose(S, S.T, rtol=0, atol=1e-12 * np.abs(S).max())
    assert np.linalg.eigvalsh(S).min() >= -1e-12 * np.abs(S).max()
    np.testing.assert_allclose(K, np.linalg.solve(R, B.T @ S + N.T), rtol=1e-8,
                               atol=1e-8 * np.abs(K).max())
    residual = A.T @ S + S @ A - (S @ B + N) @ np.linalg.solve(R, B.T @ S + N.T) + Q
    assert np.abs(residual).max() < 1e-8 * np.abs(Q).max()
    assert np.all(design.poles.real < 0)
    eig = np.linalg.eigvals(A - B @ K)
    for pole in design.poles:
        assert np.abs(eig - pole).min() < 1e-8 * abs(pole)
    assert design.frequencies_hz == pytest.approx(np.abs(design.poles) / (2 * np.pi))
    assert np.all((design.damping > 0) & (design.damping <= 1))


def test_design_on_the_full_plant_with_sampling(design):
    """The 16-state gain closes the 21-state plant (force loop, friction) stably, also
    sampled and held at h = 1 ms as in the simulator."""
    cont = closed_loop_poles(design)
    samp = closed_loop_poles(design, sample_time=1e-3)
    assert cont.size == 21 and cont.real.max() < -3.0
    assert samp.real.max() < -3.0
    # the reduced model is the full one with the force loop residualised
    full = design_model(model="full")
    red = design_model()
    assert full.nstates == 21 and red.nstates == 16
    assert red.state_labels[3] == "tyre_defl1"


def test_full_model_design_is_too_fast_for_the_1ms_sampling():
    """Designing on all 21 states moves a force-loop pole to about -1e4 1/s:
    stable in continuous time, unstable once sampled at 1 ms (docs/lqr.md)."""
    full = design_lqr(model="full")
    assert full.K.shape == (5, 21) and np.all(full.poles.real < 0)
    assert np.abs(full.poles).max() > 5e3
    assert closed_loop_poles(full, sample_time=1e-3).real.max() > 0


def test_design_summary(design):
    text = design_summary(design)
    assert "reduced model (16 states" in text and "tyre_defl1" in text
    assert "F_d5" in text and "zeta" in text
    assert f"{design.poles[0].real:.4g}" in text


# --------------------------------------------------------------------------- the law
def _lqr_state(design, x, d):
    """The design's state from the plant state and the road (tyre deflections)."""
    names = PLANT.state_names
    out = []
    for s in design.state_names:
        if s.startswith("tyre_defl"):
            i = int(s[-1])
            out.append(x[names.index(f"z_us{i}")] - d[i - 1])
        elif s.startswith("v_us"):
            out.append(x[names.index(f"dz_us{s[-1]}")])
        else:
            out.append(x[names.index(s)])
    return np.array(out)


def test_law_is_minus_K_x(design):
    ctrl = lqr_controller(design)
    rng = np.random.default_rng(20240611)
    assert ctrl.n_theta == 80
    np.testing.assert_array_equal(np.array(ctrl.theta), design.K.ravel())
    p = P.to_vector()
    for _ in range(20):
        x = rng.normal(scale=1e-3, size=21)          # |-K x| well below A_p P_s
        d = np.r_[rng.normal(scale=1e-3, size=4), rng.normal(scale=0.01, size=4), 0, 0]
        m = PLANT.measurements(x, d, p)
        u = np.array(ctrl.law(m, ctrl.theta)).ravel()
        expected = -design.K @ _lqr_state(design, x, d)
        assert np.abs(expected).max() < 0.5 * design.max_force
        np.testing.assert_allclose(u, expected, rtol=1e-12, atol=1e-9)
        # flat road: the LQR state is the plant's mechanical state
        m0 = PLANT.measurements(x, np.zeros(10), p)
        np.testing.assert_allclose(np.array(ctrl.law(m0, ctrl.theta)).ravel(),
                                   -design.K @ x[:16], rtol=1e-12, atol=1e-9)


def test_theta_is_a_run_time_gain(design):
    ctrl = lqr_controller(design)
    K2 = np.arange(80.0).reshape(5, 16)
    x = np.zeros(21)
    x[3] = 1e-3                                         # wheel 1 up 1 mm
    m = PLANT.measurements(x, np.zeros(10), P.to_vector())
    np.testing.assert_allclose(np.array(ctrl.law(m, K2.ravel())).ravel(), -K2[:, 3] * 1e-3)


def test_full_design_law_reads_pressures():
    full = design_lqr(model="full")
    ctrl = lqr_controller(full)
    x = np.zeros(21)
    x[16:] = [0.5, -0.2, 0.1, 0.0, 0.3]                 # MPa
    m = PLANT.measurements(x, np.zeros(10), P.to_vector())
    np.testing.assert_allclose(np.array(ctrl.law(m, ctrl.theta)).ravel(),
                               np.clip(-full.K @ x, -full.max_force, full.max_force),
                               rtol=1e-12, atol=1e-9)
    assert full.state_names[16:] == tuple(f"p_L{i}" for i in range(1, 6))
    assert PRESSURE_SCALE == 1e6


def test_commands_saturate_at_A_p_P_s(design):
    ctrl = lqr_controller(design)
    F_max = P.hydraulics.A_p * P.hydraulics.P_s
    x = np.zeros(21)
    for sign in (1.0, -1.0):
        x[0] = sign * 0.5                                # body 50 cm off: far beyond the limit
        m = PLANT.measurements(x, np.zeros(10), P.to_vector())
        u = np.array(ctrl.law(m, ctrl.theta)).ravel()
        raw = -design.K @ x[:16]
        assert np.all(np.abs(raw[np.abs(raw) > F_max]) > F_max)
        np.testing.assert_allclose(u, np.clip(raw, -F_max, F_max), rtol=1e-14)
        assert np.abs(u).max() == pytest.approx(F_max, rel=1e-14)
    # the nominal parameters of the design set the limit
    small = design_lqr(P.with_overrides({"A_p": 1e-4}))
    m = PLANT.measurements(x, np.zeros(10), P.to_vector())
    u = np.array(lqr_controller(small).law(m, small.K.ravel())).ravel()
    assert np.abs(u).max() == pytest.approx(1e-4 * P.hydraulics.P_s, rel=1e-14)


# --------------------------------------------------------------------------- nonlinear plant
def test_lqr_beats_passive_on_the_training_road(runs):
    """Measured (docs/lqr.md): ISE of z_s1..z_s4, z_us5 summed 8.55e-4 against
    6.82e-3 m^2 s passive (-87 %; per signal ratios 0.08, 0.12, 0.19, 0.25,
    0.02); body acceleration RMS 0.446 against 0.567 m/s^2 (-21 %); seat
    acceleration RMS 0.098 against 0.814 m/s^2. Asserted with margin."""
    pas, lqr = runs["passive"].metrics(), runs["lqr"].metrics()
    ise = {k: sum(r[s]["ise"] for s in CONTROLLED) for k, r in (("p", pas), ("l", lqr))}
    assert ise["l"] < 0.2 * ise["p"]
    for s in CONTROLLED:
        assert lqr[s]["ise"] < 0.35 * pas[s]["ise"], s
        assert lqr[s]["peak"] < 0.5 * pas[s]["peak"], s
    assert lqr["acc_body"]["rms"] < 0.85 * pas["acc_body"]["rms"]
    assert lqr["acc_seat"]["rms"] < 0.3 * pas["acc_seat"]["rms"]


def test_nonlinear_closed_loop_is_bounded_and_physical(runs):
    res = runs["lqr"]
    flags = res.flags()
    assert flags["relief_active"] == 0.0 and flags["sqrt_clamped"] == 0.0
    assert flags["valve_saturated"] < 0.02                  # measured 0.4 % of the time
    F = np.column_stack([res.output(f"F_h{i}") for i in range(1, 6)])
    assert np.abs(F).max() < 0.3 * P.hydraulics.max_force  # measured 628 N
    # it settles: over the last 0.5 s of each half period the body is quiet
    assert np.abs(res.output("acc_body")[-400:]).max() < 0.05


def test_friction_free_design_is_the_better_one(runs):
    """The design that keeps the friction's rest slope (3 142 N s/m per actuator)
    relies on damping that the Coulomb friction does not give above 0.01 m/s:
    on the nonlinear plant the seat chatters (measured seat acceleration RMS
    9.5 against 0.10 m/s^2) and the valves saturate 83 % of the time."""
    with_friction = design_lqr(friction=True)
    res = runs["sim"].run(runs["road"], theta=with_friction.K.ravel())
    assert res.metrics(["acc_seat"])["acc_seat"]["rms"] > \
        10 * runs["lqr"].metrics(["acc_seat"])["acc_seat"]["rms"]
    assert res.flags()["valve_saturated"] > 0.3


def test_contender_uses_the_design(design):
    from analysis.contenders import lqr
    c = lqr(design)
    assert c.name == "LQR" and c.active and c.actuator == "force"
    assert c.controller.theta == tuple(design.K.ravel())
    json.dumps(c.info, allow_nan=False)


def test_law_is_pure_casadi(design):
    ctrl = lqr_controller(design, name="lqr_test")
    assert isinstance(ctrl.law, ca.Function) and ctrl.law.name() == "lqr_test"
    assert ctrl.law.size1_in(0) == len(PLANT.measurement_names)
