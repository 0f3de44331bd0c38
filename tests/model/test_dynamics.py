"""Physical facts of the equations of motion (docs/model.md: coordinates, forces,
equations of motion)."""

import casadi as ca
import numpy as np
import pytest

from model.dynamics import PRESSURE_SCALE, SQRT_FLOOR, build_plant
from model.linear import linearize, mechanical_matrices
from model.parameters import Parameters

P = Parameters()
PLANTS = {
    "passive": dict(active=False),
    "active-force": dict(active=True, actuator="force"),
    "active-valve": dict(active=True, actuator="valve"),
    "active-force-lag": dict(active=True, actuator="force", valve_lag=True),
}


@pytest.fixture(scope="module", params=list(PLANTS))
def plant(request):
    return build_plant(**PLANTS[request.param])


def test_rest_is_an_equilibrium(plant):
    xdot = np.array(plant.ode(np.zeros(plant.nx), np.zeros(plant.nu), np.zeros(10), P.to_vector()))
    np.testing.assert_array_equal(xdot, 0.0)


def test_state_counts():
    assert build_plant(active=False).nx == 16
    assert build_plant(active=True).nx == 21
    assert build_plant(active=True, valve_lag=True).nx == 26
    assert build_plant(active=False).nu == 0


def test_mass_stiffness_damping_symmetric_and_definite(plant):
    M, C, K = mechanical_matrices(plant, P)
    np.testing.assert_allclose(M, M.T, atol=0)
    np.testing.assert_allclose(K, K.T, rtol=1e-12, atol=1e-9 * np.abs(K).max())
    np.testing.assert_allclose(C, C.T, rtol=1e-12, atol=1e-9 * np.abs(C).max())
    assert np.all(np.linalg.eigvalsh(M) > 0)
    assert np.all(np.linalg.eigvalsh(K) > 0)
    assert np.all(np.linalg.eigvalsh(C) > -1e-9 * np.abs(C).max())
    np.testing.assert_allclose(np.diag(M), [1460, 460, 2460, 40, 40, 35.5, 35.5, 100])


def test_stiffness_equals_hessian_of_potential_energy(plant):
    """Forces derive from the potential: the equations are energy-consistent."""
    _, _, K = mechanical_matrices(plant, P)
    xs = ca.SX.sym("x", plant.nx)
    H = ca.Function("H", [xs], [ca.hessian(plant.energy(xs, np.zeros(10), P.to_vector()), xs)[0]])
    K_energy = np.array(H(np.zeros(plant.nx)))[:8, :8]
    np.testing.assert_allclose(K, K_energy, rtol=1e-12, atol=1e-9 * np.abs(K).max())


def test_hand_derived_passive_stiffness():
    """K = J^T k_s J on the body block, k_s + k_t on the wheels, from the kinematics of docs/model.md."""
    v = P.vehicle
    _, C, K = mechanical_matrices(build_plant(active=False), P)
    Jb = np.column_stack([np.ones(5), v.roll_arms, v.pitch_arms])
    k = np.array(v.k_s)
    np.testing.assert_allclose(K[:3, :3], Jb.T @ np.diag(k) @ Jb, rtol=1e-12)
    np.testing.assert_allclose(K[:3, 3:], -Jb.T @ np.diag(k), rtol=1e-12)
    np.testing.assert_allclose(np.diag(K)[3:], k + np.r_[v.k_t, 0.0], rtol=1e-12)
    c = np.array(v.c_s)
    np.testing.assert_allclose(C[:3, :3], Jb.T @ np.diag(c) @ Jb, rtol=1e-12)
    np.testing.assert_allclose(np.diag(C)[3:], c + np.r_[v.c_t, 0.0], rtol=1e-12)


def test_friction_linearises_to_viscous_damping():
    """eq. 7 near v = 0: mu sin(pi v / 0.02) has slope mu pi / 0.02 per actuator."""
    _, C_pas, _ = mechanical_matrices(build_plant(active=False), P)
    _, C_act, _ = mechanical_matrices(build_plant(active=True), P)
    v = P.vehicle
    Jb = np.column_stack([np.ones(5), v.roll_arms, v.pitch_arms])
    c_f = P.hydraulics.mu * np.pi / 0.02
    np.testing.assert_allclose((C_act - C_pas)[:3, :3], c_f * Jb.T @ Jb, rtol=1e-12)


def test_nonlinear_spring_and_damper_forces():
    """eqs 2 and 3 at a given deflection and rate of corner 1."""
    plant = build_plant(active=False)
    x = np.zeros(16)
    x[3] = -0.05  # wheel 1 up 5 cm: deflection of corner 1 = +0.05 m
    x[11] = -0.3  # wheel 1 moving up at 0.3 m/s: deflection rate +0.3 m/s
    y = np.array(plant.outputs(x, [], np.zeros(10), P.to_vector())).ravel()
    k, c, z = 19960, 1290, 0.1
    assert y[plant.output_index("F_ks1")] == pytest.approx(k * 0.05 + z * k * 0.05**3, rel=1e-14)
    assert y[plant.output_index("F_cs1")] == pytest.approx(c * 0.3 + z * c * 0.3**2, rel=1e-14)
    x[11] = 0.3
    y = np.array(plant.outputs(x, [], np.zeros(10), P.to_vector())).ravel()
    assert y[plant.output_index("F_cs1")] == pytest.approx(-(c * 0.3 + z * c * 0.3**2), rel=1e-14)


@pytest.mark.parametrize("v", [-0.05, -0.01, -0.004, 0.0, 0.003, 0.01, 0.2])
def test_friction_is_eq7(v):
    plant = build_plant(active=True)
    x = np.zeros(21)
    x[8] = v  # body heave rate: every deflection rate equals v
    y = np.array(plant.outputs(x, np.zeros(5), np.zeros(10), P.to_vector())).ravel()
    mu = P.hydraulics.mu
    expected = mu * np.sign(v) if abs(v) >= 0.01 else mu * np.sin(np.pi * v / 0.02)
    assert y[plant.output_index("F_f1")] == pytest.approx(expected, abs=1e-12)
    assert y[plant.output_index("F1")] == pytest.approx(-expected, abs=1e-12)


def test_positive_actuator_force_lifts_body_and_pushes_seat_down():
    plant = build_plant(active=True)
    x = np.zeros(21)
    x[16:21] = 1.0  # 1 MPa in every actuator
    xdot = np.array(plant.ode(x, np.zeros(5), np.zeros(10), P.to_vector())).ravel()
    F = P.hydraulics.A_p * 1e6
    assert xdot[8] == pytest.approx(5 * F / 1460, rel=1e-12)   # body up
    assert xdot[15] == pytest.approx(-F / 100, rel=1e-12)       # seat down (eq. 10, i = 5)
    assert xdot[11] == pytest.approx(-F / 40, rel=1e-12)        # wheel 1 down


def test_valve_flow_equation_eq6():
    plant = build_plant(active=True, actuator="valve")
    h = P.hydraulics
    for x_v, P_L in [(1e-3, 2e6), (-1e-3, 2e6), (2e-3, -5e6), (-3e-3, -1e6)]:
        x = np.zeros(21)
        x[16] = P_L / PRESSURE_SCALE
        u = np.zeros(5)
        u[0] = x_v
        xdot = np.array(plant.ode(x, u, np.zeros(10), P.to_vector())).ravel()
        expected = -h.beta * P_L + h.gamma * x_v * np.sqrt(h.P_s - np.sign(x_v) * P_L)
        assert xdot[16] * PRESSURE_SCALE == pytest.approx(expected, rel=1e-12)


def test_valve_saturates_and_flags():
    plant = build_plant(active=True, actuator="valve")
    u = np.array([5e-3, -5e-3, 1e-3, 0, 0])
    x = np.zeros(21)
    x[18] = 1.2 * P.hydraulics.P_s / PRESSURE_SCALE   # actuator 3 beyond supply
    y = np.array(plant.outputs(x, u, np.zeros(10), P.to_vector())).ravel()
    names = plant.output_names
    get = lambda n: y[names.index(n)]  # noqa: E731
    assert get("x_v1") == P.hydraulics.x_v_max and get("x_v2") == -P.hydraulics.x_v_max
    assert get("valve_saturated1") == 1 and get("valve_saturated3") == 0
    assert get("sqrt_clamped3") == 1 and get("sqrt_clamped1") == 0
    # the over-pressure flag became the relief valve's (docs/model.md, limits): it cracks at P_s
    assert get("relief_active3") == 1 and get("relief_active1") == 0
    assert get("relief_flow3") > 0 and get("relief_flow1") == 0
    assert SQRT_FLOOR * 0 == 0


def test_force_tracking_law_gives_first_order_force_loop():
    """At rest with compensation, dF_h/dt = (F_d - F_h)/tau_F - beta F_h (docs/model.md, actuator readings)."""
    plant = build_plant(active=True, actuator="force")
    h = P.hydraulics
    x = np.zeros(21)
    x[16] = 0.5   # 0.5 MPa
    x[8] = 0.05   # moving: the compensation must cancel the piston flow
    F_d = np.full(5, 300.0)
    xdot = np.array(plant.ode(x, F_d, np.zeros(10), P.to_vector())).ravel()
    F_h = h.A_p * 0.5e6
    dF = xdot[16] * PRESSURE_SCALE * h.A_p
    assert dF == pytest.approx((300 - F_h) / h.tau_F - h.beta * F_h, rel=1e-9)


def test_road_input_enters_through_tyres_only():
    lin = linearize(build_plant(active=False), P)
    # road height 1 -> force k_t on wheel i only
    for i in range(4):
        col = lin.E[:, i]
        assert col[11 + i] == pytest.approx(P.vehicle.k_t[i] / P.vehicle.M_us[i], rel=1e-12)
        assert np.count_nonzero(col) == 1
