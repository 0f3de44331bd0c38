"""Exact Jacobians of the plant at an operating point.

The matrices are computed by CasADi's automatic differentiation of the same
equations the simulator integrates, so they are the model's linearisation,
not a separate hand-derived one. Note that the friction of eq. 7 is smooth at
zero velocity (``mu sin(pi v / 0.02)``) and linearises to a viscous damper of
``mu pi / 0.02`` N s/m per actuator, while ``v |v|`` and ``x^3`` have zero
slope at rest.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from model.dynamics import N_POSITIONS, Plant
from model.parameters import Parameters

__all__ = ["LinearModel", "linearize", "mechanical_matrices"]


@dataclass(frozen=True)
class LinearModel:
    """``dx = A dx + B du + E dd``, ``dy = C dx + D du + F dd`` about an operating point.

    Attributes
    ----------
    A, B, E : ndarray
        State, input and disturbance matrices of the state equation.
    C, D, F : ndarray
        The same for the outputs.
    state_names, input_names, disturbance_names, output_names : tuple of str
        Names of the entries of ``x``, ``u``, ``d`` and ``y``, in order.
    """

    A: np.ndarray
    B: np.ndarray
    E: np.ndarray
    C: np.ndarray
    D: np.ndarray
    F: np.ndarray
    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    disturbance_names: tuple[str, ...]
    output_names: tuple[str, ...]


def linearize(plant: Plant, parameters: Parameters | None = None, x: np.ndarray | None = None,
              u: np.ndarray | None = None, d: np.ndarray | None = None) -> LinearModel:
    """Linearise a plant at ``(x, u, d)`` (rest by default).

    Parameters
    ----------
    plant : Plant
        The plant (:func:`model.dynamics.build_plant`).
    parameters : Parameters, optional
        Plant parameters (default: the paper's).
    x, u, d : ndarray, optional
        Operating point: state, input, disturbance (zeros by default; SI units,
        pressures in MPa).

    Returns
    -------
    LinearModel
        The Jacobians at the operating point.
    """
    p = (parameters or Parameters()).to_vector()
    nd = len(plant.disturbance_names)
    x0 = np.zeros(plant.nx) if x is None else np.asarray(x, float)
    u0 = np.zeros(plant.nu) if u is None else np.asarray(u, float)
    d0 = np.zeros(nd) if d is None else np.asarray(d, float)
    xs, us, ds = ca.SX.sym("x", plant.nx), ca.SX.sym("u", plant.nu), ca.SX.sym("d", nd)
    f = plant.ode(xs, us, ds, p)
    y = plant.outputs(xs, us, ds, p)
    jac = ca.Function("plant_jacobians", [xs, us, ds], [ca.jacobian(f, v) for v in (xs, us, ds)]
                      + [ca.jacobian(y, v) for v in (xs, us, ds)])
    A, B, E, C, D, F = (np.array(m) for m in jac(x0, u0, d0))
    return LinearModel(A, B, E, C, D, F, plant.state_names, plant.input_names,
                       plant.disturbance_names, plant.output_names)


def mechanical_matrices(plant: Plant, parameters: Parameters | None = None
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mass, damping and stiffness matrices of the 8 mechanical coordinates at rest.

    ``M`` is the Hessian of the kinetic energy in the velocities; ``K`` and
    ``C`` are read from the equations of motion, ``M ddq = -C dq - K q + ...``
    (for the active plant with the pressures held at zero).

    Parameters
    ----------
    plant : Plant
        The plant (:func:`model.dynamics.build_plant`).
    parameters : Parameters, optional
        Plant parameters (default: the paper's).

    Returns
    -------
    M, C, K : ndarray, shape (8, 8)
        [kg, kg m^2], [N s/m...], [N/m...] in the coordinates of
        :data:`model.dynamics.POSITION_NAMES`.
    """
    p = (parameters or Parameters()).to_vector()
    xs = ca.SX.sym("x", plant.nx)
    zeros_d = np.zeros(len(plant.disturbance_names))
    energy = plant.energy(xs, zeros_d, p)
    H = ca.Function("H", [xs], [ca.hessian(energy, xs)[0]])
    q, dq = slice(0, N_POSITIONS), slice(N_POSITIONS, 2 * N_POSITIONS)
    M = np.array(H(np.zeros(plant.nx)))[dq, dq]
    lin = linearize(plant, parameters)
    acc_q = lin.A[dq, q]
    acc_dq = lin.A[dq, dq]
    return M, -M @ acc_dq, -M @ acc_q
