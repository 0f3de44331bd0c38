"""Passive suspension and tyre forces (paper eqs 2-3 and the tyre term of eq. 10).

With the suspension deflection ``x_i = z_s,i - z_us,i`` [m] and its rate
``v_i`` [m/s] (docs/model.md, forces):

.. math::

    F_{ks,i} = k_{s,i} x_i + \\zeta k_{s,i} x_i^3 \\quad \\text{(eq. 2)}, \\qquad
    F_{cs,i} = c_{s,i} v_i + \\zeta c_{s,i} v_i |v_i| \\quad \\text{(eq. 3)}.

The tyres are linear springs and dampers between the wheel and the road;
with the physical limits (docs/model.md, limits) the tyre leaves the road
instead of pulling on it, and progressive stops end the suspension travel.
All functions work element-wise on CasADi column vectors.
"""

from __future__ import annotations

import casadi as ca

__all__ = ["spring_force", "damper_force", "tyre_force", "spring_energy", "tyre_energy",
           "stop_penetration", "stop_force", "stop_energy", "tyre_contact", "tyre_lift_energy"]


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


def stop_penetration(x: ca.SX, travel_bump: ca.SX, travel_rebound: ca.SX) -> tuple[ca.SX, ca.SX]:
    """Penetrations into the bump and rebound stops [m] (docs/model.md, limits).

    ``x = z_s - z_us`` [m] is negative in compression: the bump stop is
    entered by ``fmax(-x - travel_bump, 0)``, the rebound stop by
    ``fmax(x - travel_rebound, 0)``; both are exactly 0 within the free travel.
    """
    return ca.fmax(-x - travel_bump, 0), ca.fmax(x - travel_rebound, 0)


def stop_force(e: ca.SX, rate: ca.SX, k: ca.SX, e_p: ca.SX, c: ca.SX, e_d: ca.SX) -> ca.SX:
    """Force of a progressive, damped stop [N], never pulling.

    .. math::

        F = \\max\\left(k e \\left(1 + (e/e_p)^2\\right)
            + c \\min(e/e_d, 1)\\, \\dot e,\\; 0\\right)

    with the penetration ``e >= 0`` [m] and its rate ``de/dt`` [m/s]; ``k``
    [N/m], ``e_p`` [m], ``c`` [N s/m], ``e_d`` [m]. Zero (exactly) when
    ``e = 0``, continuous at contact. The damping grows with the penetration
    (so the force does not jump at contact), and the ``max`` keeps a fast
    retreat from pulling: the stop only dissipates or stores energy.
    """
    elastic = k * e * (1 + (e / e_p) ** 2)
    return ca.fmax(elastic + c * ca.fmin(e / e_d, 1) * rate, 0)


def stop_energy(e: ca.SX, k: ca.SX, e_p: ca.SX) -> ca.SX:
    """Energy stored in the stops, ``sum k (e^2/2 + e^4 / (4 e_p^2))`` [J]."""
    return ca.sum1(k * (0.5 * e**2 + 0.25 * e**4 / e_p**2))


def tyre_contact(F_dyn: ca.SX, preload: ca.SX, on: ca.SX) -> tuple[ca.SX, ca.SX]:
    """The tyre force with lift-off [N], and the airborne flag.

    The road pushes on the wheel with ``N = preload - F_dyn`` (``F_dyn`` the
    dynamic force of :func:`tyre_force`, positive when the tyre extends) and
    never pulls: ``N >= 0``, i.e. the tyre force is ``min(F_dyn, preload)``,
    written ``F_dyn - on max(F_dyn - preload, 0)`` so that ``on = 0`` gives
    ``F_dyn`` exactly (the glued tyre). ``preload`` is the static contact
    force [N] (:func:`model.parameters.static_tyre_preloads`).
    """
    lift = ca.fmax(F_dyn - preload, 0)
    return F_dyn - on * lift, on * (F_dyn > preload)


def tyre_lift_energy(k_t: ca.SX, deflection: ca.SX, preload: ca.SX, on: ca.SX) -> ca.SX:
    """Potential of the tyres with lift-off [J] (equals :func:`tyre_energy` when ``on = 0``).

    With ``d_s = preload / k_t`` the deflection where the wheel leaves the
    road, the potential is ``1/2 k_t d^2`` up to ``d_s`` and grows as
    ``preload (d - d_s)`` beyond (the wheel lifted against its static load).
    """
    beyond = on * ca.fmax(deflection - preload / k_t, 0)
    glued = deflection - beyond
    return ca.sum1(0.5 * k_t * glued**2 + preload * beyond)
