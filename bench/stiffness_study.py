"""Stiffness and accuracy study behind the integrator choice (docs/model.md).

Prints (1) the Jacobian eigenvalues of each plant at rest, the largest
|lambda| and the RK4 stability limit h_max = 2.785 / |lambda|; (2) the error
of compiled RK4 against CVODES (rtol 1e-10) on the training square road for
several steps, open and closed loop (a linear corner feedback making the
pressures move).

Run: python -m bench.stiffness_study
"""

from __future__ import annotations

import time

import numpy as np


from model.dynamics import N_POSITIONS, PRESSURE_SCALE, build_plant
from model.linear import linearize
from model.parameters import Parameters
from model.reference import reference_states
from model.roads.profiles import TRAINING_FREQUENCY, square_road
from model.roads.profile import time_grid
from model.simulation import Simulator
from model.feedback import corner_feedback

RK4_LIMIT = 2.785  # |h lambda| on the negative real axis


def eigen_table() -> None:
    print("== Jacobian eigenvalues at rest ==")
    cases = {
        "passive": build_plant(active=False),
        "active, force loop (tau_F = 1 ms)": build_plant(active=True, actuator="force"),
        "active, valve closed (x_v = 0)": build_plant(active=True, actuator="valve"),
        "active, force loop + valve lag": build_plant(active=True, valve_lag=True),
    }
    for label, plant in cases.items():
        ev = np.linalg.eigvals(linearize(plant, Parameters()).A)
        big = np.abs(ev).max()
        osc = ev[np.abs(ev.imag) > 1e-6]
        print(f"{label:40s} max|lambda| = {big:8.1f} 1/s  RK4 h_max = {RK4_LIMIT / big * 1e3:6.2f} ms"
              f"  oscillatory |lambda|: {np.unique(np.round(np.abs(osc), 1))[-4:]}")
    # closed loop with the test controller: gains of the linear feedback raise it
    plant = build_plant(active=True)
    for kp, kd in ((2e4, 3e3), (1e5, 1e4)):
        ctrl = corner_feedback(plant)
        import casadi as ca
        xs = ca.SX.sym("x", plant.nx)
        p = Parameters().to_vector()
        u = ctrl.law(plant.measurements(xs, np.zeros(10), p), [kp, kd])
        A = np.array(ca.Function("A", [xs], [ca.jacobian(plant.ode(xs, u, np.zeros(10), p), xs)])(
            np.zeros(plant.nx)))
        big = np.abs(np.linalg.eigvals(A)).max()
        print(f"closed loop kp={kp:.0e} N/m kd={kd:.0e} N s/m      max|lambda| = {big:8.1f} 1/s")


def accuracy_table() -> None:
    print(f"\n== RK4 (compiled) vs CVODES rtol 1e-10, square road {TRAINING_FREQUENCY} Hz, "
          "one period ==")
    period = 1 / TRAINING_FREQUENCY
    plant = build_plant(active=True)
    sims = {"passive": Simulator(active=False),
            "active open loop": Simulator(active=True),
            "active + corner feedback": Simulator(active=True, controller=corner_feedback(plant))}
    A_p = Parameters().hydraulics.A_p
    for label, sim in sims.items():
        for div in (6000, 3000, 1500, 750):
            h = period / div
            road = square_road(time_grid(period, h))
            t0 = time.perf_counter()
            res = sim.run(road)
            t_rk4 = time.perf_counter() - t0
            ref = reference_states(sim.plant, road, controller=sim.controller)
            q = slice(0, N_POSITIONS)
            pos = np.abs(res.states[:, q] - ref[:, q]).max() / np.abs(ref[:, q]).max()
            extra = ""
            if sim.plant.active:
                p_L = [i for i, n in enumerate(sim.plant.state_names) if n.startswith("p_L")]
                f_err = np.abs(res.states[:, p_L] - ref[:, p_L]).max() * PRESSURE_SCALE * A_p
                extra = f"  force err {f_err:9.3g} N"
            print(f"{label:26s} h = {h * 1e3:6.4f} ms  position err / peak {pos:9.3g}{extra}"
                  f"  ({t_rk4 * 1e3:.0f} ms wall)")


if __name__ == "__main__":
    eigen_table()
    accuracy_table()
