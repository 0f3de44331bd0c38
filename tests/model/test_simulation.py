"""Compiled integration against references, energy, the linear limit, hydraulics, errors."""

import casadi as ca
import numpy as np
import pytest

from model.compute.compiled import CompileOptions
from model.dynamics import PRESSURE_SCALE, build_plant
from model.linear import linearize
from model.parameters import Parameters
from model.reference import reference_states
from model.roads.profile import RoadProfile, time_grid
from model.roads.profiles import sine_road, square_road
from model.simulation import SimulationError, Simulator

P = Parameters()
PERIOD = 1 / 0.3334


def zero_road(duration, dt=1e-3):
    t = time_grid(duration, dt)
    return RoadProfile(t, np.zeros((t.size, 4)), np.zeros((t.size, 4)), "zero")


def test_compiled_path_is_compiled(passive_sim, active_sim):
    assert passive_sim.compiled and active_sim.compiled


@pytest.mark.parametrize("sim_name", ["passive_sim", "active_sim", "closed_loop_sim"])
def test_compiled_agrees_with_cvodes(sim_name, request):
    """RK4 at h = period/3000 against CVODES (rtol 1e-10) on the training square road.

    Bound: 2e-4 of the largest displacement (the measured errors: docs/model.md, integrator,
    from ``python -m model.verification plant``).
    """
    sim = request.getfixturevalue(sim_name)
    road = square_road(time_grid(PERIOD, PERIOD / 3000))
    res = sim.run(road)
    ref = reference_states(sim.plant, road, controller=sim.controller)
    scale = np.abs(ref[:, :8]).max()
    assert np.abs(res.states[:, :8] - ref[:, :8]).max() < 2e-4 * scale
    if sim.plant.active:
        force_err = np.abs(res.states[:, 16:21] - ref[:, 16:21]).max() * PRESSURE_SCALE * P.hydraulics.A_p
        force_scale = np.abs(ref[:, 16:21]).max() * PRESSURE_SCALE * P.hydraulics.A_p
        assert force_err < 1e-3 * max(force_scale, 1.0)


def test_compiled_equals_virtual_machine(closed_loop_sim):
    road = square_road(time_grid(1.5, 1e-3))
    vm = Simulator(active=True, controller=closed_loop_sim.controller,
                   compile=CompileOptions(enabled=False))
    assert not vm.compiled
    a, b = closed_loop_sim.run(road), vm.run(road)
    np.testing.assert_allclose(a.states, b.states, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(a.outputs, b.outputs, rtol=1e-12, atol=1e-12)


def test_rest_stays_at_rest(passive_sim, active_sim, closed_loop_sim):
    for sim in (passive_sim, active_sim, closed_loop_sim):
        res = sim.run(zero_road(2.0))
        assert np.all(res.states == 0.0)


def test_free_response_energy_never_increases(passive_sim):
    x0 = np.zeros(16)
    x0[[0, 1, 2, 7]] = [0.05, 0.02, -0.01, 0.03]   # heave, roll, pitch, seat
    x0[11] = 0.2
    res = passive_sim.run(zero_road(5.0), x0=x0)
    E = np.array([float(passive_sim.plant.energy(x, np.zeros(10), P.to_vector()))
                  for x in res.states])
    assert np.all(np.diff(E) <= 1e-12 * E[0])
    assert E[-1] < 1e-3 * E[0]  # and it does decay


def test_free_response_matches_linear_decay_at_small_amplitude(passive_sim):
    """Small initial heave: the nonlinear free response equals expm(A t) x0."""
    from scipy.linalg import expm
    x0 = np.zeros(16)
    x0[0] = 1e-5
    res = passive_sim.run(zero_road(1.0), x0=x0)
    A = linearize(passive_sim.plant, P).A
    expected = expm(A * 1.0) @ x0
    # RK4 at h = 1 ms and the v|v| damper term: measured 4e-5 of x0
    np.testing.assert_allclose(res.states[-1], expected, atol=2e-4 * x0[0])


@pytest.mark.parametrize("f", [0.5, 1.5, 5.0])
def test_small_sine_matches_linear_frequency_response(passive_sim, f):
    """Heave at the centre for a 0.1 mm in-phase sine road against C (jw - A)^-1 E.

    The road is held over each step, which delays it by h/2 on average: the
    linear reference includes that delay, exp(-j w h / 2). Tolerance 1e-3
    relative (measured: a few 1e-5, from the nonlinear terms and RK4).
    """
    A_r, h = 1e-4, 1e-3
    lin = linearize(passive_sim.plant, P)
    w = 2 * np.pi * f
    road_vec = np.r_[np.ones(4), 1j * w * np.ones(4), 0, 0]
    X = np.linalg.solve(1j * w * np.eye(16) - lin.A, lin.E @ road_vec) * np.exp(-1j * w * h / 2)
    # start on the steady state so that no transient needs to die out
    t = time_grid(4 / f, h)
    x0 = (A_r * X * np.exp(1j * 0)).imag  # response to A sin(wt) = Im(A e^{jwt})
    res = passive_sim.run(sine_road(t, amplitude=A_r, frequency=f), x0=x0)
    z = res.output("z_c")
    basis = np.column_stack([np.sin(w * t), np.cos(w * t)])
    coef, *_ = np.linalg.lstsq(basis, z, rcond=None)
    measured = coef[0] + 1j * coef[1]  # z = Im(G A e^{jwt}) = Re(G) A sin + Im(G) A cos
    expected = A_r * X[0]
    assert abs(measured - expected) < 1e-3 * abs(expected)


def test_blocked_piston_with_open_valve_settles_at_supply_force():
    """Valve held fully open, piston blocked (mechanics frozen): F_h -> A_p P_s, never above.

    Integrated by CVODES, since near supply pressure the valve's square
    root makes the pressure equation very stiff. Starting above supply
    makes the square-root floor act, and the plant reports it.
    """
    plant = build_plant(active=True, actuator="valve")
    h = P.hydraulics
    i_p = plant.state_index("p_L1")
    pL = ca.SX.sym("pL")
    u = np.r_[h.x_v_max, np.zeros(4)]

    def x_of(pl):
        return ca.vertcat(ca.SX.zeros(i_p), pl, ca.SX.zeros(plant.nx - i_p - 1))

    rhs = plant.ode(x_of(pL), u, np.zeros(10), P.to_vector())[i_p]
    for start, clamp_expected in ((0.0, False), (1.2 * h.P_s / PRESSURE_SCALE, True)):
        F = ca.integrator("blocked", "cvodes", {"x": pL, "ode": rhs}, 0.0,
                          np.linspace(0.0, 0.5, 501)[1:], {"abstol": 1e-12, "reltol": 1e-12})
        traj = np.r_[start, np.array(F(x0=start)["xf"]).ravel()] * PRESSURE_SCALE
        force = h.A_p * traj
        assert force[-1] == pytest.approx(h.max_force, rel=1e-6)
        if start == 0.0:
            assert force.max() <= h.max_force * (1 + 1e-12)
        y = np.array(plant.outputs(np.r_[np.zeros(i_p), traj[0] / PRESSURE_SCALE,
                                         np.zeros(plant.nx - i_p - 1)],
                                   u, np.zeros(10), P.to_vector())).ravel()
        assert y[plant.output_index("sqrt_clamped1")] == (1 if clamp_expected else 0)
        # the relief valve cracks at P_s (docs/model.md, limits): open above supply only
        assert y[plant.output_index("relief_active1")] == (1 if clamp_expected else 0)


def test_result_metrics_and_names(passive_sim):
    road = square_road(time_grid(PERIOD, PERIOD / 3000))
    res = passive_sim.run(road)
    z = res.output("z_s1")
    m = res.metrics(["z_s1"])["z_s1"]
    assert m["ise"] == pytest.approx(np.sum(z**2) * road.dt)
    assert m["peak"] == pytest.approx(np.abs(z).max())
    assert m["rms"] == pytest.approx(np.sqrt(np.mean(z**2)))
    assert 0.01 < m["peak"] < 0.03  # a 1 cm step overshoots but stays below 3 cm
    with pytest.raises(ValueError, match="unknown output 'z_s9'"):
        res.output("z_s9")
    flags = res.flags()
    assert {k: flags[k] for k in ("valve_saturated", "sqrt_clamped", "relief_active",
                                  "on_stop", "pressure_peak_ratio")} == dict.fromkeys(
        ("valve_saturated", "sqrt_clamped", "relief_active", "on_stop", "pressure_peak_ratio"), 0.0)
    # the rear tyres leave the road for a few ms after each 2 cm drop of the square road
    assert 0 < flags["airborne"] < 0.01


def test_parameters_change_without_recompiling(passive_sim):
    road = square_road(time_grid(PERIOD / 2, PERIOD / 3000))
    soft = passive_sim.run(road, P.with_overrides({"spring_factor": 0.7}))
    stiff = passive_sim.run(road, P.with_overrides({"spring_factor": 1.3}))
    assert soft.metrics(["z_c"])["z_c"]["peak"] != stiff.metrics(["z_c"])["z_c"]["peak"]


def test_divergence_raises_with_time_and_state(closed_loop_sim):
    """RK4 at h = 10 ms is unstable for the 1000 1/s force loop: a clear error, no garbage."""
    road = square_road(time_grid(5.0, 1e-2))
    with pytest.raises(SimulationError, match=r"diverged at t = \d+\.\d+ s: state \w+") as exc:
        closed_loop_sim.run(road)
    assert 0 < exc.value.time <= 5.0


def test_bad_inputs_are_rejected(passive_sim, active_sim):
    road = zero_road(0.1)
    with pytest.raises(ValueError, match="torque_x is not finite"):
        passive_sim.run(road, torque_x=np.full(road.t.size, np.nan))
    with pytest.raises(ValueError, match="inputs must have shape"):
        active_sim.run(road, inputs=np.zeros((3, 5)))
    with pytest.raises(ValueError, match="x0 must have 16 entries"):
        passive_sim.run(road, x0=np.zeros(3))
    with pytest.raises(ValueError, match="road height has NaN at t = 0.05 s, wheel 2"):
        h = np.zeros((road.t.size, 4))
        h[50, 1] = np.nan
        RoadProfile(road.t, h, np.zeros_like(h), "bad")


def test_simulator_refuses_non_finite_controller_parameters(closed_loop_sim):
    from model.roads.profiles import square_road
    from model.roads.profile import time_grid
    road = square_road(time_grid(0.1, 1e-3))
    with pytest.raises(ValueError, match=r"theta\[0\] must be finite, got nan"):
        closed_loop_sim.run(road, theta=[float("nan"), 1.0])


def test_simulator_checks_memory_before_allocating(monkeypatch, passive_sim):
    from model.workbench.memory import MEMORY_LIMIT_ENV
    from model.roads.profiles import square_road
    from model.roads.profile import time_grid
    road = square_road(time_grid(10.0, 1e-3))
    monkeypatch.setenv(MEMORY_LIMIT_ENV, "0.001")
    with pytest.raises(ValueError, match="this simulation needs about"):
        passive_sim.run(road)
