"""The physical limits: relief valve, bump and rebound stops, tyre lift-off (docs/model.md, limits)."""

import numpy as np
import pytest

from model.dynamics import PRESSURE_SCALE, build_plant
from model.linear import linearize
from model.parameters import GRAVITY, LIMIT_SWITCHES, Limits, Parameters
from model.roads.profile import RoadProfile, time_grid
from model.roads.profiles import sine_road, square_road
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


def test_relief_caps_the_pressure_of_a_locked_valve_with_the_piston_driven(valve_sim):
    """Piston driven at a constant rate, valve shut: without relief the pressure grows
    as sigma A_p v t; with it, it settles where the relief flow takes the piston flow."""
    plant = valve_sim.plant
    h_par, lim = P.hydraulics, P.limits
    v = -0.2                                   # compression [m/s] raises P_L1
    x = np.zeros(plant.nx)
    x[11] = -v                                 # wheel 1 moves up: deflection rate v
    h, n = 1e-3, 2000                          # 2 s of pressure dynamics at the model's step

    def pressure_history(params):
        p = params.to_vector()
        state = x.copy()
        out = np.empty(n)
        for k in range(n):  # RK4 on the pressure only, the motion held (a kinematic drive)
            def f(s):
                return np.array(plant.ode(s, np.zeros(5), np.zeros(10), p)).ravel()[16]
            s0 = state[16]
            k1 = f(state)
            state[16] = s0 + h / 2 * k1
            k2 = f(state)
            state[16] = s0 + h / 2 * k2
            k3 = f(state)
            state[16] = s0 + h * k3
            k4 = f(state)
            state[16] = s0 + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            out[k] = state[16] * PRESSURE_SCALE
        return out

    free = pressure_history(OFF)
    capped = pressure_history(P)
    assert free[-1] > 5 * h_par.P_s
    # steady state: -beta P - sigma A_p v - sigma K_r (P - P_cr - w/2) = 0 (linear branch)
    P_cr, w = lim.relief_crack * h_par.P_s, lim.relief_band * h_par.P_s
    sK = h_par.sigma * lim.relief_gain
    expected = (-h_par.sigma * h_par.A_p * v + sK * (P_cr + w / 2)) / (h_par.beta + sK)
    assert capped[-1] == pytest.approx(expected, rel=1e-9)
    assert np.all(np.diff(capped) >= 0) and capped.max() <= expected * (1 + 1e-9)


def test_relief_limits_a_locked_actuator_on_a_road_step(valve_sim):
    road = square_road(time_grid(2.0, 1e-3), amplitude=0.05, frequency=0.5)
    free = valve_sim.run(road, OFF)
    capped = valve_sim.run(road, P)
    peak_free = free.flags()["pressure_peak_ratio"]
    peak = capped.flags()["pressure_peak_ratio"]
    assert capped.flags()["relief_active"] > 0 and free.flags()["relief_active"] == 0
    assert peak_free > 2.0 and peak < 0.6 * peak_free


def test_compiled_run_hitting_every_limit_agrees_with_cvodes():
    """A 10 cm square road with the actuators commanded to zero force: valves saturate,
    reliefs open, stops engage and wheels leave the road; RK4 at 1 ms against CVODES
    (:func:`model.verification.plant.hard_run_agreement`, the figures of docs/model.md)."""
    a = hard_run_agreement(P, rtol=1e-10, atol=1e-12)
    flags = a["flags"]
    assert min(flags["relief_active"], flags["on_stop"], flags["airborne"],
               flags["valve_saturated"]) > 0
    assert a["position_error"] < 1e-4         # positions [m, rad] (peaks 0.1-0.7)
    assert a["rate_error"] < 1e-2             # rates [m/s] (peaks about 5)
    assert a["pressure_error_ratio"] < 1e-2   # pressures, over their peak


@pytest.mark.parametrize("active", [False, True])
def test_linearisation_at_rest_is_unchanged(active):
    plant = build_plant(active=active)
    on, off = linearize(plant, P), linearize(plant, OFF)
    for name in ("A", "B", "E", "C", "D", "F"):
        np.testing.assert_array_equal(getattr(on, name), getattr(off, name), err_msg=name)
