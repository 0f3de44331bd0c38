"""Passive suspension and tyre forces (paper eqs 2-3 and the tyre term of eq. 10).

With the suspension deflection ``x_i = z_s,i - z_us,i`` [m] and its rate
``v_i`` [m/s] (docs/model.md, forces):

.. math::

    F_{ks,i} = k_{s,i} x_i + \\zeta k_{s,i} x_i^3 \\quad \\text{(eq. 2)}, \\qquad
    F_{cs,i} = c_{s,i} v_i + \\zeta c_{s,i} v_i |v_i| \\quad \\text{(eq. 3)}.

The tyres are linear springs and dampers between the wheel and the road.
All functions work element-wise on CasADi column vectors.
"""

from __future__ import annotations

import casadi as ca

__all__ = ["spring_force", "damper_force", "tyre_force", "spring_energy", "tyre_energy"]


def spring_force(k_s: ca.SX, zeta: ca.SX, x: ca.SX) -> ca.SX:
    """Nonlinear spring force ``k_s x + zeta k_s x^3`` [N] (eq. 2); ``k_s`` [N/m], ``x`` [m]."""
    return k_s * x + zeta * k_s * x**3


def damper_force(c_s: ca.SX, zeta: ca.SX, v: ca.SX) -> ca.SX:
    """Nonlinear damper force ``c_s v + zeta c_s v |v|`` [N] (eq. 3).

    ``c_s`` [N s/m], ``v`` [m/s].
    """
    return c_s * v + zeta * c_s * v * ca.fabs(v)


def tyre_force(k_t: ca.SX, c_t: ca.SX, deflection: ca.SX, rate: ca.SX) -> ca.SX:
    """Tyre force ``k_t (z_us - u_r) + c_t (z_us' - u_r')`` [N] pushing the wheel down.

    ``deflection = z_us - u_r`` [m], ``rate = z_us' - u_r'`` [m/s].
    """
    return k_t * deflection + c_t * rate


def spring_energy(k_s: ca.SX, zeta: ca.SX, x: ca.SX) -> ca.SX:
    """Potential energy of the springs of eq. 2, ``sum 1/2 k_s x^2 + 1/4 zeta k_s x^4`` [J]."""
    return ca.sum1(0.5 * k_s * x**2 + 0.25 * zeta * k_s * x**4)


def tyre_energy(k_t: ca.SX, deflection: ca.SX) -> ca.SX:
    """Potential energy of the tyre springs, ``sum 1/2 k_t (z_us - u_r)^2`` [J]."""
    return ca.sum1(0.5 * k_t * deflection ** 2)
