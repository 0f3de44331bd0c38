"""The physical limits: relief valve, bump and rebound stops, tyre lift-off (docs/model.md, limits)."""

import numpy as np
import pytest

from model.dynamics import PRESSURE_SCALE, build_plant
from model.linear import linearize
from model.parameters import GRAVITY, LIMIT_SWITCHES, Limits, Parameters
from model.roads.profile import RoadProfile, time_grid
from model.roads.profiles import sine_road, square_road
from model.reference import reference_states
from model.simulation import Simulator
from model.verification.plant import hard_run_agreement

P = Parameters()
OFF = Parameters.without_limits()
PARTLY_OFF = [P.with_overrides({name: 0.0}) for name in LIMIT_SWITCHES]


@pytest.fixture(scope="module")
def valve_sim():
    return Simulator(active=True, actuator="valve")


def _quiet_road(duration=3.0):
    """A road that touches no limit: a 5 mm, 1.5 Hz sine."""
    return sine_road(time_grid(duration, 1e-3), amplitude=0.005, frequency=1.5)


def _flat_road(duration, dt=1e-3):
    t = time_grid(duration, dt)
    return RoadProfile(t=t, height=np.zeros((t.size, 4)), rate=np.zeros((t.size, 4)),
                       name="flat")


def test_switches_are_zero_or_one():
    with pytest.raises(ValueError, match="relief_on must be 0"):
        Limits(relief_on=0.5)
    assert Parameters().to_flat()["lift_off_on"] == 1.0
    assert OFF.to_flat()["relief_on"] == OFF.to_flat()["stops_on"] == 0.0


def test_static_preloads_balance_the_weights():
    v = P.vehicle
    loads = v.tyre_preloads
    total = (v.M_s + sum(v.M_us)) * GRAVITY
    assert loads.sum() == pytest.approx(total, rel=1e-12)
    # moments about the centre of gravity: the seat's weight at (-l_s, +b_s)
    a, p = v.roll_arms[:4], v.pitch_arms[:4]
    wheels = np.array(v.M_us[:4]) * GRAVITY
    assert np.dot(loads - wheels, a) == pytest.approx(-v.M_us[4] * GRAVITY * v.b_s, rel=1e-12)
    assert np.dot(loads - wheels, p) == pytest.approx(-v.M_us[4] * GRAVITY * v.l_s, rel=1e-12)
    # without the seat it is the old lever-rule load
    no_seat = v.static_tyre_loads
    assert np.all(loads > no_seat)


@pytest.mark.parametrize("active", [False, True])
def test_untouched_limits_change_nothing(active, passive_sim, active_sim):
    sim = active_sim if active else passive_sim
    road = _quiet_road()
    inputs = None
    if active:
        t = road.t[:, None]
        inputs = 200.0 * np.sin(2 * np.pi * 0.7 * t + np.arange(5))  # desired forces [N]
    ref = sim.run(road, OFF, inputs=inputs)
    on = sim.run(road, P, inputs=inputs)
    flags = on.flags()
    assert flags["relief_active"] == flags["on_stop"] == flags["airborne"] == 0.0
    np.testing.assert_allclose(on.states, ref.states, rtol=0, atol=1e-12)
    shared = [i for i, n in enumerate(on.output_names) if n in ref.output_names]
    np.testing.assert_allclose(on.outputs[:, shared],
                               ref.outputs[:, [ref.output_names.index(on.output_names[i])
                                               for i in shared]], rtol=0, atol=1e-12)
    for partly in PARTLY_OFF:
        np.testing.assert_allclose(sim.run(road, partly, inputs=inputs).states, ref.states,
                                   rtol=0, atol=1e-12)


def test_limits_off_reproduce_the_paper_model_on_a_hard_road(passive_sim):
    """With the three switches off, a road that would hit every limit runs as eq. 1-10
    (a plant built without the limit terms would give the same: checked on the ODE)."""
    plant = passive_sim.plant
    rng = np.random.default_rng(3)
    for _ in range(20):
        x = rng.normal(0, 0.2, plant.nx)
        d = rng.normal(0, 0.1, 10)
        off = np.array(plant.ode(x, [], d, OFF.to_vector())).ravel()
        y = np.array(plant.outputs(x, [], d, OFF.to_vector())).ravel()
        names = plant.output_names
        F_t = np.array([y[names.index(f"tyre_load{i}")] for i in range(1, 5)])
        defl = x[3:7] - d[:4]
        rate = x[11:15] - d[4:8]
        np.testing.assert_allclose(F_t, P.vehicle.k_t[0] * defl + P.vehicle.c_t[0] * rate,
                                   rtol=1e-13)
        assert np.all(np.isfinite(off))
        assert all(y[names.index(f"F_stop{i}")] == 0 for i in range(1, 6))


@pytest.mark.parametrize("active", [False, True])
def test_energy_never_increases_without_input(active, passive_sim, valve_sim):
    """From a state deep in the stops, in the air and (active) above the relief's cracking
    pressure, with a locked valve and no road, the energy only falls."""
    sim = valve_sim if active else passive_sim
    plant = sim.plant
    x0 = np.zeros(plant.nx)
    x0[0] = 0.05                      # body up 5 cm
    x0[3:7] = [0.09, -0.05, 0.06, -0.13]  # wheels: in the air, in bump, in rebound
    x0[7] = -0.02                     # seat
    x0[8] = -0.5                      # body falling
    if active:
        x0[16:21] = np.array([1.3, -1.2, 0.5, 1.1, -1.4]) * P.hydraulics.P_s / PRESSURE_SCALE
    road = _flat_road(3.0)
    r = sim.run(road, P, x0=x0)
    D = np.zeros((10, road.t.size))
    E = np.array(plant.energy.map(road.t.size)(r.states.T, D, P.to_vector())).ravel()
    if active:  # hydraulic spring energy P_L^2 / (2 sigma) of each actuator
        P_L = r.states[:, 16:21] * PRESSURE_SCALE
        E = E + np.sum(P_L**2, axis=1) / (2 * P.hydraulics.sigma)
    flags = r.flags()
    assert flags["on_stop"] > 0 and flags["airborne"] > 0
    if active:
        assert flags["relief_active"] > 0
    assert np.all(np.diff(E) <= 1e-9 * E[0])
    assert E[-1] < 0.05 * E[0]


def test_wheel_dropped_from_a_height_leaves_the_ground_and_lands(passive_sim):
    """The whole car 5 cm above its rest on the road, at rest: every wheel starts in the
    air and falls with (its static contact force) / (its mass), then lands and settles."""
    v = P.vehicle
    x0 = np.zeros(16)
    x0[0] = 0.05
    x0[3:8] = 0.05
    road = _flat_road(4.0)
    r = passive_sim.run(road, P, x0=x0)
    air = np.column_stack([r.output(f"airborne{i}") for i in range(1, 5)])
    contact = np.column_stack([r.output(f"contact{i}") for i in range(1, 5)])
    assert np.all(air[0] == 1) and np.all(contact[0] == 0)
    acc0 = np.array([r.output(f"acc_us{i}")[0] for i in range(1, 5)])
    np.testing.assert_allclose(acc0, -v.tyre_preloads / np.array(v.M_us[:4]), rtol=1e-12)
    assert r.output("acc_body")[0] == pytest.approx(0.0, abs=1e-9)  # the springs still carry it
    landed = np.argmax(air == 0, axis=0)
    assert np.all(landed > 0) and np.all(landed < 200)       # lands within 0.2 s
    assert np.all(contact >= 0)
    assert np.all(air[-500:] == 0)                            # and stays on the road
    assert np.max(np.abs(r.states[-1, :8])) < 2e-3           # back to rest
    # the glued tyre instead pulls the wheels down at once
    glued = passive_sim.run(road, OFF, x0=x0)
    assert np.all(np.array([glued.output(f"contact{i}")[0] for i in range(1, 5)]) < 0)


HEAVY = {**{name: 1e12 for name in ("M_s", "J_x", "J_y", "M_us1", "M_us2", "M_us3", "M_us4",
                                     "M_us5")}, "lift_off_on": 0.0, "stops_on": 0.0}
"""Masses and inertias that no force moves: the motion is a kinematic drive (tyres glued
to the road, or their preload, the weight of those masses, would pull them; no stops, or
a travel of 1 m would compress them into a force that even these masses feel)."""


def _driven_pressure(sim, params, v, duration=0.5):
    """Pressure 1 [Pa] of a shut valve with wheel 1 driven at a constant deflection rate
    ``v`` (every mass 1e12 kg: the motion is held), stepped by the compiled model at 1 ms."""
    x0 = np.zeros(sim.plant.nx)
    x0[11] = -v                                # wheel 1 moves: deflection rate v
    return sim.run(_flat_road(duration), params.with_overrides(HEAVY), x0=x0).output("P_L1")


@pytest.mark.parametrize("v", [-0.5, -0.1])
def test_relief_caps_the_pressure_of_a_locked_valve_with_the_piston_driven(valve_sim, v):
    """Piston driven at a constant rate ``v`` [m/s] (compression raises P_L1), valve shut:
    without relief the pressure grows as sigma A_p v t; with it, it settles where the
    relief flow takes the piston flow, at the analytic pressure of the catalogue-class
    gain (on the linear branch at 0.5 m/s, in the quadratic onset at 0.1 m/s), stepped
    by the compiled model at 1 ms."""
    h_par, lim = P.hydraulics, P.limits
    free = _driven_pressure(valve_sim, OFF, v)
    capped = _driven_pressure(valve_sim, P, v)
    assert free[-1] > 5 * h_par.P_s
    P_cr, w = lim.relief_crack * h_par.P_s, lim.relief_band * h_par.P_s
    K, sigma, beta = lim.relief_gain, h_par.sigma, h_par.beta
    assert sigma * K * 1e-3 > 2.785            # beyond classical RK4's stability at 1 ms
    q = -h_par.A_p * v                         # piston flow [m^3/s]
    # steady state: beta P / sigma + Q_r(P) = q, Q_r = K (e - w/2) or K e^2 / (2 w)
    e_lin = (q - beta * P_cr / sigma + K * w / 2) / (K + beta / sigma)
    a, b, c = K / (2 * w), beta / sigma, beta * P_cr / sigma - q
    e_quad = (-b + np.sqrt(b * b - 4 * a * c)) / (2 * a)
    e = e_lin if e_lin >= w else e_quad
    assert (e_lin >= w) == (v == -0.5) and (e_quad < w) == (v == -0.1)
    expected = P_cr + e
    # (1e-8: the springs still slow the 1e12 kg masses by a few 1e-9 of their rate)
    assert capped[-1] == pytest.approx(expected, rel=1e-8)
    # the step in which the relief cracks starts with it closed: the pressure overshoots
    # the cap by at most 1 % (0.9 % at 0.1 m/s), then settles on it by a factor 0.375 a
    # step (classical RK4's amplification at w = e^z - 1 = -1, docs/model.md, integrator)
    assert capped.max() <= 1.01 * expected
    assert np.abs(capped[40:] / expected - 1).max() < 1e-8
    assert expected < 1.1 * h_par.P_s          # the catalogue relief holds P_L near P_s


def test_classical_rk4_cannot_step_the_catalogue_relief_at_1_ms(valve_sim):
    """The same drive stepped by classical RK4 (written here) at 1 ms: the open relief's
    eigenvalue ``-sigma K_r`` (h lambda = -14.4) throws the pressure away from the cap,
    while the model's step settles on it."""
    plant = valve_sim.plant
    p = P.with_overrides(HEAVY).to_vector()
    x = np.zeros(plant.nx)
    x[11] = 0.2
    h = 1e-3
    trace = []
    for _ in range(200):
        k1 = np.array(plant.ode(x, np.zeros(5), np.zeros(10), p)).ravel()
        k2 = np.array(plant.ode(x + h / 2 * k1, np.zeros(5), np.zeros(10), p)).ravel()
        k3 = np.array(plant.ode(x + h / 2 * k2, np.zeros(5), np.zeros(10), p)).ravel()
        k4 = np.array(plant.ode(x + h * k3, np.zeros(5), np.zeros(10), p)).ravel()
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        trace.append(x[16] * PRESSURE_SCALE)
    classical = np.array(trace)
    model = _driven_pressure(valve_sim, P, -0.2, duration=0.2)
    cap = model[-1]
    assert np.abs(np.diff(model[-50:])).max() < 1e-9 * cap
    assert np.abs(classical[-50:] - cap).max() > 0.1 * cap


def test_the_step_is_classical_rk4_to_the_bit_where_the_relief_is_closed(active_sim):
    """Below the cracking pressure the stiff rate is exactly 0 and the step equals a
    classical RK4 step written here, bit for bit (the training road never opens a relief)."""
    import casadi as ca
    from model.integrator import make_stepper
    plant = active_sim.plant
    step = make_stepper(plant, n_steps=1).step
    x, u, d = ca.SX.sym("x", plant.nx), ca.SX.sym("u", plant.nu), ca.SX.sym("d", 10)
    p, h = ca.SX.sym("p", P.to_vector().size), ca.SX.sym("h")
    k1 = plant.ode(x, u, d, p)
    k2 = plant.ode(x + h / 2 * k1, u, d, p)
    k3 = plant.ode(x + h / 2 * k2, u, d, p)
    k4 = plant.ode(x + h * k3, u, d, p)
    x_next = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    classical = ca.Function("classical", [x, u, d, p, h], [x_next])
    rng = np.random.default_rng(3)
    c_par = P.to_vector()
    for _ in range(20):
        x0 = np.concatenate([rng.normal(0, 0.02, 16), rng.uniform(-0.9, 0.9, 5) * 10.3425])
        u0, d0 = rng.normal(0, 500, 5), rng.normal(0, 0.01, 10)
        mine = np.array(step(x0, u0, d0, np.append(c_par, 1e-3))[0]).ravel()
        ref = np.array(classical(x0, u0, d0, c_par, 1e-3)).ravel()
        assert np.array_equal(mine, ref)
    # with a relief open (|P_L| above P_s) the steps differ in the pressures
    x0[16] = 1.1 * 10.3425
    mine = np.array(step(x0, u0, d0, np.append(c_par, 1e-3))[0]).ravel()
    assert mine[16] != np.array(classical(x0, u0, d0, c_par, 1e-3)).ravel()[16]


def test_relief_limits_a_locked_actuator_on_a_road_step(valve_sim):
    road = square_road(time_grid(2.0, 1e-3), amplitude=0.05, frequency=0.5)
    free = valve_sim.run(road, OFF)
    capped = valve_sim.run(road, P)
    peak_free = free.flags()["pressure_peak_ratio"]
    peak = capped.flags()["pressure_peak_ratio"]
    assert capped.flags()["relief_active"] > 0 and free.flags()["relief_active"] == 0
    assert peak_free > 2.0 and peak < 0.6 * peak_free and peak < 1.2


def test_compiled_run_hitting_every_limit_agrees_with_cvodes():
    """A 10 cm square road with the actuators commanded to zero force: valves saturate,
    reliefs open, stops engage and wheels leave the road; RK4 at 1 ms against CVODES
    (:func:`model.verification.plant.hard_run_agreement`, the figures of docs/model.md)."""
    a = hard_run_agreement(P, rtol=1e-10, atol=1e-12, half_step=False)
    flags = a["flags"]
    assert min(flags["relief_active"], flags["on_stop"], flags["airborne"],
               flags["valve_saturated"]) > 0
    assert 1.3 < a["reference_peak_ratio"] < 1.5    # the reliefs work hard
    assert a["position_error"] < 5e-4         # positions [m, rad] (peaks 0.1-0.7)
    assert a["rate_error"] < 0.15             # rates [m/s] (peaks about 5)
    # pressures: a relief that closes within a step closes one step early or late, so
    # single samples differ by up to a third of the peak; their RMS error stays small
    assert a["pressure_rms_error_ratio"] < 0.01
    assert a["pressure_error_ratio"] < 0.4
    assert a["pressure_outlier_fraction"] < 0.02


@pytest.mark.parametrize("active", [False, True])
def test_linearisation_at_rest_is_unchanged(active):
    plant = build_plant(active=active)
    on, off = linearize(plant, P), linearize(plant, OFF)
    for name in ("A", "B", "E", "C", "D", "F"):
        np.testing.assert_array_equal(getattr(on, name), getattr(off, name), err_msg=name)


def test_closed_loop_run_opening_the_reliefs_agrees_with_cvodes():
    """The LQR at equal authority on a 10 cm step from rest (a Fig. 13b jump): the reliefs
    open at the catalogue gain, and the model's 1 ms step gives CVODES's J and peak."""
    from analysis.contenders import lqr
    from model.controllers.lqr import DEFAULT_FORCE_BOUND
    from model.feedback import CONTROLLED_POINTS
    c = lqr(force_bound=DEFAULT_FORCE_BOUND)
    sim = c.simulator()
    road = square_road(time_grid(1.0, 1e-3), amplitude=0.1, frequency=0.1)
    r = sim.run(road, P)
    assert r.flags()["relief_active"] > 0
    X = reference_states(sim.plant, road, P, controller=c.controller)
    from model.simulation import disturbance_matrix
    m = np.asarray(sim.plant.measurements.map(X.shape[0])(
        X.T, disturbance_matrix(road, 0.0, 0.0), P.to_vector()))
    rows = [sim.plant.measurement_index(n) for n in CONTROLLED_POINTS]
    J_ref = np.sum(m[rows] ** 2) * 1e-3
    J = sum(np.sum(r.output(n) ** 2) for n in CONTROLLED_POINTS) * 1e-3
    assert J == pytest.approx(J_ref, rel=2e-3)           # 7e-4 measured
    peak = np.abs(r.states[:, 16:]).max()
    peak_ref = np.abs(X[:, 16:]).max()
    assert peak == pytest.approx(peak_ref, rel=0.01)      # 8e-4 measured
    assert 1.05 < peak_ref * PRESSURE_SCALE / P.hydraulics.P_s < 1.2
    assert np.abs(r.states[:, :8] - X[:, :8]).max() < 2e-3 * np.abs(X[:, :8]).max()  # 9e-4
