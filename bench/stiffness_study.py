"""Stiffness and accuracy study behind the integrator choice (docs/model.md).

Prints (1) the largest |lambda| of each plant's Jacobian at rest and the RK4
stability limit h_max = 2.785 / |lambda| (:func:`model.verification.plant.stiffness_at_rest`),
the oscillatory eigenvalues, and how the linear corner feedback's gains raise
the largest one; (2) the error of compiled RK4 against CVODES (rtol 1e-10) on
the training square road for several steps, open and closed loop
(:func:`model.verification.plant.step_errors`, the figures ``python -m model.verification plant``
publishes).

Run: python -m bench.stiffness_study
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from model.dynamics import build_plant
from model.feedback import corner_feedback
from model.linear import linearize
from model.parameters import Parameters
from model.verification.plant import STIFFNESS_PLANTS, step_errors, stiffness_at_rest


def eigen_table() -> None:
    print("== Jacobian eigenvalues at rest ==")
    table = stiffness_at_rest()["plants"]
    for name, options in STIFFNESS_PLANTS.items():
        ev = np.linalg.eigvals(linearize(build_plant(**options), Parameters()).A)
        osc = ev[np.abs(ev.imag) > 1e-6]
        row = table[name]
        print(f"{name:18s} max|lambda| = {row['largest_eigenvalue_abs']:8.1f} 1/s  RK4 h_max = "
              f"{row['rk4_step_limit_s'] * 1e3:6.2f} ms  oscillatory |lambda|: "
              f"{np.unique(np.round(np.abs(osc), 1))[-4:]}")
    # closed loop with the test controller: gains of the linear feedback raise it
    plant = build_plant(active=True)
    ctrl = corner_feedback(plant)
    xs = ca.SX.sym("x", plant.nx)
    p = Parameters().to_vector()
    for kp, kd in ((2e4, 3e3), (1e5, 1e4)):
        u = ctrl.law(plant.measurements(xs, np.zeros(10), p), [kp, kd])
        A = np.array(ca.Function("A", [xs], [ca.jacobian(plant.ode(xs, u, np.zeros(10), p), xs)])(
            np.zeros(plant.nx)))
        big = np.abs(np.linalg.eigvals(A)).max()
        print(f"closed loop kp={kp:.0e} N/m kd={kd:.0e} N s/m  max|lambda| = {big:8.1f} 1/s")


def accuracy_table() -> None:
    print("\n== RK4 (compiled) vs CVODES rtol 1e-10, training square road, one period ==")
    errors = step_errors()
    for name, rows in errors["runs"].items():
        for h, row in zip(errors["steps_s"], rows):
            pos = row["position_error"]
            text = "unstable" if pos is None else f"{pos:9.3g}"
            force = row.get("force_error_N")
            extra = f"  force err {force:9.3g} N" if force is not None else ""
            print(f"{name:9s} h = {h * 1e3:6.4f} ms  position err / peak {text}{extra}")


if __name__ == "__main__":
    eigen_table()
    accuracy_table()
