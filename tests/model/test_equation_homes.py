"""One physical fact per equation home: kinematics (eqs 8-9), springs and dampers
(eqs 2-3), actuator (eqs 4-7 and the force-tracking law), equations of motion."""

import casadi as ca
import numpy as np
import pytest

from model import actuator, forces, kinematics
from model.dynamics import (DISTURBANCE_NAMES, N_ACTUATORS, N_DISTURBANCES, N_POSITIONS,
                            POSITION_NAMES, build_plant, equations_of_motion)
from model.feedback import N_CONTROLLED
from model.parameters import N_SUSPENSIONS, N_WHEELS, Vehicle, pitch_arms, roll_arms
from model.simulation import divergence_bounds

V = Vehicle()


def _num(expr, *syms_values):
    syms = [s for s, _ in syms_values]
    return np.array(ca.Function("f", syms, [expr])(*[v for _, v in syms_values]), dtype=float)


def test_sizes_agree():
    assert (N_WHEELS, N_SUSPENSIONS, N_ACTUATORS, N_CONTROLLED) == (4, 5, 5, 5)
    assert N_POSITIONS == len(POSITION_NAMES) == kinematics.N_BODY_DOF + N_SUSPENSIONS == 8
    assert N_DISTURBANCES == len(DISTURBANCE_NAMES) == 2 * N_WHEELS + 2
    assert build_plant(active=False).nx == 2 * N_POSITIONS
    assert build_plant(active=True).nx == 2 * N_POSITIONS + N_ACTUATORS
    assert build_plant(active=True, valve_lag=True).nx == 2 * N_POSITIONS + 2 * N_ACTUATORS


def test_kinematics_jacobian_is_the_arms():
    """d z_s / d (z_c, alpha, eta) = [1, a_i, p_i], the arms of Vehicle (eq. 8)."""
    geo = ca.SX.sym("g", 5)
    q = ca.SX.sym("q", 3)
    J = kinematics.attachment_jacobian(*[geo[i] for i in range(5)])
    z_s = kinematics.body_points(J, q)
    values = [V.b, V.b_s, V.l1, V.l2, V.l_s]
    jac = _num(ca.jacobian(z_s, q), (geo, values), (q, np.zeros(3)))
    np.testing.assert_array_equal(jac, np.column_stack([np.ones(5), V.roll_arms, V.pitch_arms]))
    np.testing.assert_array_equal(V.roll_arms, roll_arms(V.b, V.b_s))
    np.testing.assert_array_equal(V.pitch_arms, pitch_arms(V.l1, V.l2, V.l_s))


def test_generalised_force_is_virtual_work():
    """Q . dq = F . dz_s for any virtual displacement: the force map is J^T (eq. 8)."""
    rng = np.random.default_rng(3)
    J = ca.DM(np.column_stack([np.ones(5), V.roll_arms, V.pitch_arms]))
    F = rng.normal(size=5) * 100
    dq = rng.normal(size=3)
    Q = np.array(kinematics.body_generalised_force(J, ca.DM(-F), 0, 0)).ravel()
    assert Q @ dq == pytest.approx(F @ (np.array(J) @ dq), rel=1e-12)


def test_springs_and_dampers_are_odd_and_linear_near_zero():
    """Eqs 2-3: odd in the deflection (rate) and k_s x (c_s v) for small ones."""
    x = ca.SX.sym("x")
    for law, coef in ((forces.spring_force, 2e4), (forces.damper_force, 1.3e3)):
        f = ca.Function("f", [x], [law(coef, 0.1, x)])
        for value in (1e-3, 0.05, 0.3):
            assert float(f(-value)) == -float(f(value))
        assert float(f(1e-6)) == pytest.approx(coef * 1e-6, rel=1e-6)
    # the spring force is the gradient of its energy
    e = forces.spring_energy(2e4, 0.1, x)
    g = ca.Function("g", [x], [ca.gradient(e, x) - forces.spring_force(2e4, 0.1, x)])
    assert abs(float(g(0.07))) < 1e-9


def test_friction_is_continuous_at_the_switch_and_full_beyond():
    """Eq. 7: mu sgn(v) for |v| >= v_f, no jump at v = +-v_f, zero at rest."""
    v = ca.SX.sym("v")
    f = ca.Function("f", [v], [actuator.friction_force(20.0, v)])
    vf = actuator.FRICTION_SMOOTHING_RATE
    assert actuator.FRICTION_SMOOTHING_SPAN == 2 * vf == 0.02
    assert float(f(0.0)) == 0.0
    for side in (1, -1):
        assert float(f(side * vf)) == pytest.approx(side * 20.0, abs=1e-12)
        assert float(f(side * vf * (1 - 1e-9))) == pytest.approx(side * 20.0, abs=1e-6)
        assert float(f(side * 5 * vf)) == side * 20.0


def test_force_tracking_opening_inverts_the_pressure_equation():
    """With the opening of the force-tracking law, eq. 6 gives dF_h/dt = (F_d - F_h)/tau_F
    - beta F_h (docs/model.md, actuator readings)."""
    from model.parameters import Hydraulics
    hy = Hydraulics()
    F_d, P_L, v = 1500.0, 2.0e6, 0.03
    F_h = hy.A_p * P_L
    x_v = actuator.force_tracking_opening(F_d, F_h, P_L, v, A_p=hy.A_p, tau_F=hy.tau_F,
                                          sigma=hy.sigma, gamma=hy.gamma, P_s=hy.P_s)
    root, clamped = actuator.signed_sqrt_flow(x_v, P_L, hy.P_s)
    dP = actuator.load_pressure_rate(hy.beta, hy.sigma, hy.A_p, hy.gamma, P_L, v, x_v, root)
    dF = hy.A_p * float(dP)
    assert not bool(clamped) and abs(float(x_v)) < hy.x_v_max
    assert dF == pytest.approx((F_d - F_h) / hy.tau_F - hy.beta * F_h, rel=1e-9)


def test_equations_of_motion_static_balance():
    """A force pair at the seat moves only the body and the seat: no tyre, no wheels."""
    J = ca.DM(np.column_stack([np.ones(5), V.roll_arms, V.pitch_arms]))
    F_susp = ca.DM([0, 0, 0, 0, 100.0])
    ddq = np.array(equations_of_motion(J, F_susp, ca.DM.zeros(4), 0, 0,
                                       ca.DM([V.M_s, V.J_x, V.J_y]), ca.DM(V.M_us))).ravel()
    np.testing.assert_allclose(ddq[:3], -100.0 * np.array([1, -V.b_s, -V.l_s])
                               / [V.M_s, V.J_x, V.J_y], rtol=1e-14)
    np.testing.assert_array_equal(ddq[3:7], 0.0)
    assert ddq[7] == pytest.approx(100.0 / V.M_us[4], rel=1e-14)


def test_divergence_bounds_cover_positions_and_angles_only():
    b = divergence_bounds(2 * N_POSITIONS + N_ACTUATORS)
    assert list(b[:N_POSITIONS]) == [1.0] * N_POSITIONS
    assert np.all(np.isinf(b[N_POSITIONS:]))
