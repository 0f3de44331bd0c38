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
    """Nonlinear spring force ``k_s x + zeta k_s x^3`` (eq. 2).

    Parameters
    ----------
    k_s : casadi.SX
        Spring stiffness [N/m].
    zeta : casadi.SX
        Nonlinearity coefficient [-].
    x : casadi.SX
        Suspension deflection ``z_s - z_us`` [m].

    Returns
    -------
    casadi.SX
        The spring force [N].
    """
    return k_s * x + zeta * k_s * x**3


def damper_force(c_s: ca.SX, zeta: ca.SX, v: ca.SX) -> ca.SX:
    """Nonlinear damper force ``c_s v + zeta c_s v |v|`` (eq. 3).

    Parameters
    ----------
    c_s : casadi.SX
        Damping coefficient [N s/m].
    zeta : casadi.SX
        Nonlinearity coefficient [-].
    v : casadi.SX
        Suspension deflection rate [m/s].

    Returns
    -------
    casadi.SX
        The damper force [N].
    """
    return c_s * v + zeta * c_s * v * ca.fabs(v)


def tyre_force(k_t: ca.SX, c_t: ca.SX, deflection: ca.SX, rate: ca.SX) -> ca.SX:
    """Tyre force ``k_t (z_us - u_r) + c_t (z_us' - u_r')`` pushing the wheel down.

    Parameters
    ----------
    k_t : casadi.SX
        Tyre stiffness [N/m].
    c_t : casadi.SX
        Tyre damping [N s/m].
    deflection : casadi.SX
        ``z_us - u_r``, wheel height over the road [m].
    rate : casadi.SX
        ``z_us' - u_r'`` [m/s].

    Returns
    -------
    casadi.SX
        The tyre force [N].
    """
    return k_t * deflection + c_t * rate


def spring_energy(k_s: ca.SX, zeta: ca.SX, x: ca.SX) -> ca.SX:
    """Potential energy of the springs of eq. 2, ``sum 1/2 k_s x^2 + 1/4 zeta k_s x^4``.

    Parameters
    ----------
    k_s : casadi.SX
        Spring stiffness [N/m].
    zeta : casadi.SX
        Nonlinearity coefficient [-].
    x : casadi.SX
        Suspension deflection ``z_s - z_us`` [m].

    Returns
    -------
    casadi.SX
        The energy summed over the springs [J].
    """
    return ca.sum1(0.5 * k_s * x**2 + 0.25 * zeta * k_s * x**4)


def tyre_energy(k_t: ca.SX, deflection: ca.SX) -> ca.SX:
    """Potential energy of the tyre springs, ``sum 1/2 k_t (z_us - u_r)^2``.

    Parameters
    ----------
    k_t : casadi.SX
        Tyre stiffness [N/m].
    deflection : casadi.SX
        ``z_us - u_r`` [m].

    Returns
    -------
    casadi.SX
        The energy summed over the tyres [J].
    """
    return ca.sum1(0.5 * k_t * deflection ** 2)


def stop_penetration(x: ca.SX, travel_bump: ca.SX, travel_rebound: ca.SX) -> tuple[ca.SX, ca.SX]:
    """Penetrations into the bump and rebound stops (docs/model.md, limits).

    The deflection is negative in compression: the bump stop is entered by
    ``fmax(-x - travel_bump, 0)``, the rebound stop by
    ``fmax(x - travel_rebound, 0)``; both are exactly 0 within the free travel.

    Parameters
    ----------
    x : casadi.SX
        Suspension deflection ``z_s - z_us`` [m].
    travel_bump, travel_rebound : casadi.SX
        Free travel in compression and extension [m].

    Returns
    -------
    bump, rebound : casadi.SX
        The penetrations [m], never negative.
    """
    return ca.fmax(-x - travel_bump, 0), ca.fmax(x - travel_rebound, 0)


def stop_force(e: ca.SX, rate: ca.SX, k: ca.SX, e_p: ca.SX, c: ca.SX, e_d: ca.SX) -> ca.SX:
    r"""Force of a progressive, damped stop, never pulling.

    .. math::

        F = \max\left(k e \left(1 + (e/e_p)^2\right)
            + c \min(e/e_d, 1)\, \dot e,\; 0\right)

    Zero (exactly) when ``e = 0``, continuous at contact. The damping grows
    with the penetration (so the force does not jump at contact), and the
    ``max`` keeps a fast retreat from pulling: the stop only dissipates or
    stores energy.

    Parameters
    ----------
    e : casadi.SX
        Penetration, ``e >= 0`` [m].
    rate : casadi.SX
        Penetration rate ``de/dt`` [m/s].
    k : casadi.SX
        Stop stiffness at contact [N/m].
    e_p : casadi.SX
        Penetration that doubles the stiffness [m].
    c : casadi.SX
        Full stop damping [N s/m].
    e_d : casadi.SX
        Penetration at which the damping is full [m].

    Returns
    -------
    casadi.SX
        The stop force [N].
    """
    elastic = k * e * (1 + (e / e_p) ** 2)
    return ca.fmax(elastic + c * ca.fmin(e / e_d, 1) * rate, 0)


def stop_energy(e: ca.SX, k: ca.SX, e_p: ca.SX) -> ca.SX:
    """Energy stored in the stops, ``sum k (e^2/2 + e^4 / (4 e_p^2))``.

    Parameters
    ----------
    e : casadi.SX
        Penetration [m].
    k : casadi.SX
        Stop stiffness at contact [N/m].
    e_p : casadi.SX
        Penetration that doubles the stiffness [m].

    Returns
    -------
    casadi.SX
        The energy summed over the stops [J].
    """
    return ca.sum1(k * (0.5 * e**2 + 0.25 * e**4 / e_p**2))


def tyre_contact(F_dyn: ca.SX, preload: ca.SX, on: ca.SX) -> tuple[ca.SX, ca.SX]:
    """The tyre force with lift-off, and the airborne flag.

    The road pushes on the wheel with ``N = preload - F_dyn`` and never pulls:
    ``N >= 0``, i.e. the tyre force is ``min(F_dyn, preload)``, written
    ``F_dyn - on max(F_dyn - preload, 0)`` so that ``on = 0`` gives ``F_dyn``
    exactly (the glued tyre).

    Parameters
    ----------
    F_dyn : casadi.SX
        Dynamic tyre force of :func:`tyre_force`, positive when the tyre extends [N].
    preload : casadi.SX
        Static contact force [N] (:func:`model.parameters.static_tyre_preloads`).
    on : casadi.SX
        1 with lift-off, 0 for the glued tyre.

    Returns
    -------
    force : casadi.SX
        The tyre force [N].
    airborne : casadi.SX
        1 where the wheel is off the road, else 0.
    """
    lift = ca.fmax(F_dyn - preload, 0)
    return F_dyn - on * lift, on * (F_dyn > preload)


def tyre_lift_energy(k_t: ca.SX, deflection: ca.SX, preload: ca.SX, on: ca.SX) -> ca.SX:
    """Potential of the tyres with lift-off (equals :func:`tyre_energy` when ``on = 0``).

    With ``d_s = preload / k_t`` the deflection where the wheel leaves the
    road, the potential is ``1/2 k_t d^2`` up to ``d_s`` and grows as
    ``preload (d - d_s)`` beyond (the wheel lifted against its static load).

    Parameters
    ----------
    k_t : casadi.SX
        Tyre stiffness [N/m].
    deflection : casadi.SX
        ``z_us - u_r`` [m].
    preload : casadi.SX
        Static contact force [N].
    on : casadi.SX
        1 with lift-off, 0 for the glued tyre.

    Returns
    -------
    casadi.SX
        The energy summed over the tyres [J].
    """
    beyond = on * ca.fmax(deflection - preload / k_t, 0)
    glued = deflection - beyond
    return ca.sum1(0.5 * k_t * glued**2 + preload * beyond)
