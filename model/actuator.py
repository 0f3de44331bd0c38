"""The hydraulic actuator (paper eqs 4-7) and the force-tracking law.

Each active suspension has a double-acting cylinder fed by a servo-valve
(docs/model.md, forces and actuator readings):

.. math::

    F_i = A_p P_{L,i} - F_{f,i} \\quad \\text{(eqs 4-5)}, \\qquad
    \\dot P_{L,i} = -\\beta P_{L,i} - \\sigma A_p v_i
        + \\gamma x_{v,i} \\sqrt{P_s - \\operatorname{sgn}(x_{v,i}) P_{L,i}}
        \\quad \\text{(eq. 6)},

    F_{f,i} = \\mu \\sin\\left(\\pi\\, \\mathrm{sat}(v_i, v_f) / (2 v_f)\\right)
    \\quad \\text{(eq. 7)},

with ``v_f`` = :data:`FRICTION_SMOOTHING_RATE`. A cross-port relief valve
(:func:`relief_flow`, not in the paper; docs/model.md, limits) adds
``-sigma Q_r`` to eq. 6. The ``force`` reading of the
inputs turns a desired force ``F_d,i`` into a valve opening with
:func:`force_tracking_opening`. All functions are element-wise on CasADi
column vectors.
"""

from __future__ import annotations

import casadi as ca

__all__ = ["PRESSURE_SCALE", "SQRT_FLOOR", "FRICTION_SMOOTHING_RATE", "FRICTION_SMOOTHING_SPAN",
           "ACTUATORS", "signed_sqrt_flow", "hydraulic_force", "friction_force",
           "load_pressure_rate", "force_tracking_opening", "saturate_opening",
           "valve_lag_rate", "relief_flow"]

PRESSURE_SCALE = 1e6
"""Load pressures are states in MPa: ``P_L [Pa] = PRESSURE_SCALE * p_L``."""
SQRT_FLOOR = 1e-3
"""Floor of the valve's square-root argument ``P_s - sgn(x_v) P_L`` [Pa].

It keeps the derivative of the square root finite. It must be small enough
that the floored flow ``gamma x_v,max sqrt(SQRT_FLOOR)`` (1.5e5 Pa/s with the
defaults) stays below the leakage ``beta P_s`` (1.0e7 Pa/s), or the floor
itself would pump the load pressure beyond supply; the bound is about 5 Pa
and the floor sits 5000 times below it."""
FRICTION_SMOOTHING_RATE = 0.01
"""Deflection rate ``v_f`` [m/s] beyond which the friction of eq. 7 is the full
``mu sgn(v)``; below it the sine ramp makes friction continuous and branch-free."""
FRICTION_SMOOTHING_SPAN = 2 * FRICTION_SMOOTHING_RATE
"""Width ``2 v_f`` = 0.02 m/s of the friction ramp: ``sin(pi sat(v, v_f) / (2 v_f))``."""
ACTUATORS = ("force", "valve")
"""Readings of the active plant's inputs: desired forces [N] or valve openings [m]."""


def signed_sqrt_flow(x_v: ca.SX, P_L: ca.SX, P_s: ca.SX) -> tuple[ca.SX, ca.SX]:
    """``sqrt(P_s - sgn(x_v) P_L)`` floored at :data:`SQRT_FLOOR`, and the clamp flag.

    Parameters
    ----------
    x_v : casadi.SX
        Valve opening [m] (or any quantity with its sign).
    P_L, P_s : casadi.SX
        Load and supply pressure [Pa].

    Returns
    -------
    root : casadi.SX
        [Pa^0.5].
    clamped : casadi.SX
        1 where the floor acts, else 0.
    """
    arg = P_s - ca.sign(x_v) * P_L
    return ca.sqrt(ca.fmax(arg, SQRT_FLOOR)), arg < SQRT_FLOOR


def hydraulic_force(A_p: ca.SX, P_L: ca.SX) -> ca.SX:
    """Hydraulic force ``F_h = A_p P_L`` (eq. 5).

    Parameters
    ----------
    A_p : casadi.SX
        Piston area [m^2].
    P_L : casadi.SX
        Load pressure [Pa].

    Returns
    -------
    casadi.SX
        The hydraulic force [N].
    """
    return A_p * P_L


def friction_force(mu: ca.SX, v: ca.SX) -> ca.SX:
    """Friction ``F_f = mu sin(pi sat(v, v_f) / (2 v_f))`` (eq. 7).

    Equal to ``mu sgn(v)`` for ``|v| >= v_f`` (:data:`FRICTION_SMOOTHING_RATE`)
    and continuous through ``v = 0``.

    Parameters
    ----------
    mu : casadi.SX
        Friction force amplitude [N].
    v : casadi.SX
        Piston (suspension deflection) rate [m/s].

    Returns
    -------
    casadi.SX
        The friction force [N].
    """
    v_sat = ca.fmin(ca.fmax(v, -FRICTION_SMOOTHING_RATE), FRICTION_SMOOTHING_RATE)
    return mu * ca.sin(ca.pi * v_sat / FRICTION_SMOOTHING_SPAN)


def load_pressure_rate(beta: ca.SX, sigma: ca.SX, A_p: ca.SX, gamma: ca.SX, P_L: ca.SX,
                       v: ca.SX, x_v: ca.SX, root: ca.SX, Q_r: ca.SX | float = 0.0) -> ca.SX:
    """``dP_L/dt = -beta P_L - sigma A_p v + gamma x_v root - sigma Q_r`` (eq. 6).

    Parameters
    ----------
    beta : casadi.SX
        Leakage coefficient [1/s].
    sigma : casadi.SX
        Hydraulic coefficient [N/m^5].
    A_p : casadi.SX
        Piston area [m^2].
    gamma : casadi.SX
        The plant's valve flow gain (nominal times ``actuator_factor``)
        [N/(m^2.5 kg^0.5)].
    P_L : casadi.SX
        Load pressure [Pa].
    v : casadi.SX
        Piston (suspension deflection) rate [m/s].
    x_v : casadi.SX
        Valve opening [m].
    root : casadi.SX
        :func:`signed_sqrt_flow` of ``(x_v, P_L, P_s)`` [Pa^0.5].
    Q_r : casadi.SX or float
        Relief flow of :func:`relief_flow` [m^3/s]; omitted (0.0), eq. 6 as printed.

    Returns
    -------
    casadi.SX
        The load-pressure rate [Pa/s].
    """
    rate = -beta * P_L - sigma * A_p * v + gamma * x_v * root
    if isinstance(Q_r, float) and Q_r == 0.0:
        return rate
    return rate - sigma * Q_r


def relief_flow(P_L: ca.SX, P_s: ca.SX, *, crack: ca.SX, band: ca.SX, gain: ca.SX,
                on: ca.SX) -> tuple[ca.SX, ca.SX]:
    r"""Flow through the cross-port relief valve, and the open flag.

    .. math::

        e = \max(|P_L| - r_c P_s, 0), \quad e_1 = \min(e, w), \quad
        Q_r = \mathrm{on}\, K_r \operatorname{sgn}(P_L)
              \left(\frac{e_1^2}{2 w} + e - e_1\right)

    with ``w = band P_s``: exactly zero below the cracking pressure
    ``r_c P_s``, a quadratic onset (continuous slope) over ``w``, then the
    linear pressure-flow line of gain ``K_r``. The flow runs from the high- to
    the low-pressure chamber, so ``P_L Q_r >= 0``: it only dissipates
    (docs/model.md, limits).

    Parameters
    ----------
    P_L : casadi.SX
        Load pressure [Pa].
    P_s : casadi.SX
        Supply pressure [Pa].
    crack : casadi.SX
        Cracking pressure over the supply pressure ``r_c`` [-].
    band : casadi.SX
        Width of the quadratic onset over the supply pressure [-].
    gain : casadi.SX
        Flow gain ``K_r`` of the open relief [m^3/(s Pa)].
    on : casadi.SX
        1 with the relief valve, 0 without.

    Returns
    -------
    Q_r : casadi.SX
        The relief flow [m^3/s].
    open : casadi.SX
        1 where the relief is open, else 0.
    """
    w = band * P_s
    e = ca.fmax(ca.fabs(P_L) - crack * P_s, 0)
    e1 = ca.fmin(e, w)
    Q = on * gain * ca.sign(P_L) * (e1 * e1 / (2 * w) + (e - e1))
    return Q, on * (e > 0)


def force_tracking_opening(F_d: ca.SX, F_h: ca.SX, P_L: ca.SX, v: ca.SX, *, A_p: ca.SX,
                           tau_F: ca.SX, sigma: ca.SX, gamma: ca.SX, P_s: ca.SX,
                           compensation: bool = True) -> ca.SX:
    r"""Valve opening (before saturation) that tracks a desired force.

    .. math::

        q_i = \frac{F_{d,i} - A_p P_{L,i}}{A_p \tau_F} + \sigma A_p v_i, \qquad
        x_{v,i} = \frac{q_i}{\gamma \sqrt{P_s - \operatorname{sgn}(q_i) P_{L,i}}}

    the opening that makes ``dF_h/dt = (F_d - F_h)/tau_F`` up to the leakage
    ``beta`` (the exact inversion of eq. 6; docs/model.md, actuator readings).

    Parameters
    ----------
    F_d : casadi.SX
        Desired actuator force [N].
    F_h : casadi.SX
        Hydraulic force ``A_p P_L`` [N].
    P_L : casadi.SX
        Load pressure [Pa].
    v : casadi.SX
        Piston (suspension deflection) rate [m/s].
    A_p : casadi.SX
        Piston area [m^2].
    tau_F : casadi.SX
        Time constant of the force-tracking loop [s].
    sigma : casadi.SX
        Hydraulic coefficient [N/m^5].
    gamma : casadi.SX
        Valve flow gain; the law uses the nominal one [N/(m^2.5 kg^0.5)].
    P_s : casadi.SX
        Supply pressure [Pa].
    compensation : bool
        Keep the piston-flow term ``sigma A_p v`` (default); ``False`` drops it.

    Returns
    -------
    casadi.SX
        The commanded valve opening [m].
    """
    q_flow = (F_d - F_h) / (A_p * tau_F)
    if compensation:
        q_flow = q_flow + sigma * A_p * v
    root_cmd, _ = signed_sqrt_flow(q_flow, P_L, P_s)
    return q_flow / (gamma * root_cmd)


def saturate_opening(x_cmd: ca.SX, x_v_max: ca.SX) -> tuple[ca.SX, ca.SX]:
    """The opening clipped to ``[-x_v_max, x_v_max]``, and the saturation flag.

    Parameters
    ----------
    x_cmd : casadi.SX
        Commanded valve opening [m].
    x_v_max : casadi.SX
        Valve opening limit [m].

    Returns
    -------
    opening : casadi.SX
        The clipped opening [m].
    saturated : casadi.SX
        1 where ``|x_cmd| > x_v_max``, else 0.
    """
    return ca.fmin(ca.fmax(x_cmd, -x_v_max), x_v_max), ca.fabs(x_cmd) > x_v_max


def valve_lag_rate(x_cmd: ca.SX, x_v: ca.SX, tau_v: ca.SX) -> ca.SX:
    """First-order servo-valve ``x_v' = (x_v,cmd - x_v) / tau_v``.

    Parameters
    ----------
    x_cmd : casadi.SX
        Commanded valve opening [m].
    x_v : casadi.SX
        Valve opening [m].
    tau_v : casadi.SX
        Valve time constant [s].

    Returns
    -------
    casadi.SX
        The opening rate [m/s].
    """
    return (x_cmd - x_v) / tau_v
