"""Simple feedback laws on the plant's measurements.

The fuzzy controllers live in :mod:`fuzzy`; this module holds a linear
baseline used by tests, studies and as an example of the
:class:`model.integrator.Controller` interface.
"""

from __future__ import annotations

import casadi as ca

from model.dynamics import Plant
from model.integrator import Controller

__all__ = ["CONTROLLED_POINTS", "CONTROLLED_RATES", "N_CONTROLLED", "controlled_signals",
           "corner_feedback"]

CONTROLLED_POINTS = ("z_s1", "z_s2", "z_s3", "z_s4", "z_us5")
"""The points the controllers regulate to zero: the body above corners 1..4 (P1..P4,
``z_s,i``) and the seat (P5, ``z_us5``); the paper's eq. 20 sums their squares."""
CONTROLLED_RATES = ("v_s1", "v_s2", "v_s3", "v_s4", "v_us5")
"""The rates of :data:`CONTROLLED_POINTS` [m/s], in the same order."""
N_CONTROLLED = len(CONTROLLED_POINTS)
"""Number of controlled points (and of actuators and controllers): 5."""


def controlled_signals(plant: Plant, m: ca.SX) -> tuple[ca.SX, ca.SX]:
    """Displacements and rates of the five controlled points from a measurement vector.

    Corners 1..4 are the body points ``z_s,i``; point 5 is the seat
    ``z_us5`` (docs/fuzzy.md, the sign convention of the seat).

    Parameters
    ----------
    plant : Plant
        The plant whose measurements ``m`` are.
    m : casadi.SX
        Measurement vector (:attr:`model.dynamics.Plant.measurement_names`).

    Returns
    -------
    z, v : casadi.SX, shape (5, 1)
        Displacements [m] and rates [m/s] of :data:`CONTROLLED_POINTS`.
    """
    z = ca.vertcat(*[m[plant.measurement_index(n)] for n in CONTROLLED_POINTS])
    v = ca.vertcat(*[m[plant.measurement_index(n)] for n in CONTROLLED_RATES])
    return z, v


def corner_feedback(plant: Plant, name: str = "corner_pd",
                    gains: tuple[float, float] = (2.0e4, 3.0e3)) -> Controller:
    """Linear feedback ``u_i = -(k_p z_i + k_d v_i)`` at each controlled point.

    The command is a desired actuator force [N] (``actuator="force"``); for
    the seat ``F_d,5 = -u_5`` so that a positive ``u_5`` pushes the seat up
    (docs/fuzzy.md, the sign convention of the seat).

    Parameters
    ----------
    plant : Plant
        An active plant.
    name : str
        Function name (C symbol).
    gains : (float, float)
        Default ``theta = (k_p [N/m], k_d [N s/m])``.

    Returns
    -------
    Controller
        The law ``(m, theta) -> u``, ``theta = (k_p, k_d)``.
    """
    m = ca.SX.sym("m", len(plant.measurement_names))
    th = ca.SX.sym("theta", 2)
    z, v = controlled_signals(plant, m)
    u = -(th[0] * z + th[1] * v)
    u[-1] = -u[-1]
    return Controller(ca.Function(name, [m, th], [u]), theta=tuple(gains), name=name)
