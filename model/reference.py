"""Tight-tolerance reference integration with CasADi's CVODES.

The reference solves the same problem as :class:`model.simulation.Simulator`
(inputs, road and torques held constant over each step, the controller
sampled at the step start) with the variable-step, variable-order BDF code
CVODES at tight tolerances, restarting at every step so that the
discontinuous inputs are resolved exactly. It is slow and meant for tests
and for the accuracy study in ``docs/model.md``.
"""

from __future__ import annotations

from typing import Sequence

import casadi as ca
import numpy as np

from model.dynamics import Plant
from model.integrator import Controller
from model.parameters import Parameters
from model.roads.profile import RoadProfile
from model.simulation import disturbance_matrix

__all__ = ["reference_states"]


def reference_states(plant: Plant, road: RoadProfile, parameters: Parameters | None = None, *,
                     controller: Controller | None = None, theta: Sequence[float] | None = None,
                     inputs: np.ndarray | None = None, torque_x: float = 0.0,
                     torque_y: float = 0.0, x0: np.ndarray | None = None,
                     rtol: float = 1e-10, atol: float = 1e-12) -> np.ndarray:
    """States on the road's time grid, integrated by CVODES.

    Parameters
    ----------
    plant : Plant
        The plant (:func:`model.dynamics.build_plant`).
    road : RoadProfile
        Road heights and rates; its uniform time step is the step of the restarts.
    parameters : Parameters, optional
        Plant parameters (default: the paper's).
    controller, theta : optional
        Feedback law and its parameters, sampled at each step start.
    inputs : ndarray, shape (N, nu), optional
        Open-loop inputs, held over each step.
    torque_x, torque_y : float
        Constant torques [N m].
    x0 : ndarray, optional
        Initial state (default: rest).
    rtol, atol : float
        CVODES tolerances (states are in m, rad, m/s, rad/s and MPa).

    Returns
    -------
    ndarray, shape (N, nx)
        The state at every sample of the road.
    """
    parameters = parameters or Parameters()
    p = parameters.to_vector()
    N = road.t.size
    h = float(road.t[1] - road.t[0])
    D = disturbance_matrix(road, torque_x, torque_y)
    nx, nu, nd = plant.nx, plant.nu, len(plant.disturbance_names)
    U = np.zeros((nu, N)) if inputs is None else np.asarray(inputs, float).T

    x = ca.MX.sym("x", nx)
    w = ca.MX.sym("w", nu + nd)  # held input and disturbance
    ode = plant.ode(x, w[:nu], w[nu:], p)
    integ = ca.integrator("ref", "cvodes", {"x": x, "p": w, "ode": ode}, 0.0, h,
                          {"abstol": atol, "reltol": rtol, "max_num_steps": 100000})
    xs = ca.MX.sym("xs", nx)
    us = ca.MX.sym("us", nu)
    ds = ca.MX.sym("ds", nd)
    u_total = us
    if controller is not None:
        th = np.asarray(controller.theta if theta is None else theta, float)
        u_total = us + controller.law(plant.measurements(xs, ds, p), th)
    x_next = integ(x0=xs, p=ca.vertcat(u_total, ds))["xf"]
    one = ca.Function("ref_step", [xs, us, ds], [x_next])
    run = one.mapaccum("ref_run", N - 1)
    x_init = np.zeros(nx) if x0 is None else np.asarray(x0, float)
    X = np.asarray(run(x_init, U[:, :-1], D[:, :-1]))
    return np.vstack([x_init, X.T])
