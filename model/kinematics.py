"""Kinematics of the body (paper eqs 8-9): where the five attachment points are.

Body point ``i`` (corners 1..4 and the seat's attachment point 5) moves with
the body's heave ``z_c``, roll ``alpha`` and pitch ``eta`` as

.. math::

    z_{s,i} = z_c + a_i \\alpha + p_i \\eta, \\qquad
    \\dot z_{s,i} = \\dot z_c + a_i \\dot\\alpha + p_i \\dot\\eta
    \\qquad \\text{(eqs 8-9)},

i.e. ``z_s = J q_body`` with the attachment Jacobian ``J = [1, a_i, p_i]``
(arms :func:`model.parameters.roll_arms`, :func:`model.parameters.pitch_arms`).
Every suspension force acts on the body through the same arms, as the
generalised force ``J^T F``; this makes the linearised mass, stiffness and
damping matrices symmetric (docs/model.md, coordinates and kinematics).
"""

from __future__ import annotations

import casadi as ca

from model.parameters import N_SUSPENSIONS, pitch_arms, roll_arms

__all__ = ["N_BODY_DOF", "attachment_jacobian", "body_points", "body_generalised_force"]

N_BODY_DOF = 3
"""Degrees of freedom of the rigid body: heave ``z_c``, roll ``alpha``, pitch ``eta``."""


def attachment_jacobian(b: ca.SX, b_s: ca.SX, l1: ca.SX, l2: ca.SX, l_s: ca.SX) -> ca.SX:
    """The Jacobian ``J`` (5 x 3) from ``(z_c, alpha, eta)`` to the body points ``z_s,i``.

    Parameters
    ----------
    b, b_s, l1, l2, l_s : casadi.SX
        Track width, seat's lateral offset, front and rear axle distances and
        seat's longitudinal offset [m] (:class:`model.parameters.Vehicle`).

    Returns
    -------
    casadi.SX, shape (5, 3)
        Rows ``[1, a_i, p_i]`` [-, m, m].
    """
    a = ca.vertcat(*roll_arms(b, b_s))
    pa = ca.vertcat(*pitch_arms(l1, l2, l_s))
    return ca.horzcat(ca.SX.ones(N_SUSPENSIONS), a, pa)


def body_points(J: ca.SX, q_body: ca.SX) -> ca.SX:
    """Heights (eq. 8) or, given the body rates, velocities (eq. 9) of the body points.

    Parameters
    ----------
    J : casadi.SX, shape (5, 3)
        :func:`attachment_jacobian` [-, m, m].
    q_body : casadi.SX, shape (3,)
        ``(z_c, alpha, eta)`` [m, rad, rad], or their rates [m/s, rad/s, rad/s].

    Returns
    -------
    casadi.SX, shape (5,)
        ``z_s = J q_body``: the heights [m] (or velocities [m/s]) of the five body points.
    """
    return ca.mtimes(J, q_body)


def body_generalised_force(J: ca.SX, F_down: ca.SX, T_x: ca.SX, T_y: ca.SX) -> ca.SX:
    """Generalised force on ``(z_c, alpha, eta)`` from forces at the body points.

    ``Q = J^T (-F_down) + (0, T_x, T_y)``.

    Parameters
    ----------
    J : casadi.SX, shape (5, 3)
        :func:`attachment_jacobian` [-, m, m].
    F_down : casadi.SX, shape (5,)
        Forces pulling body points 1..5 down [N].
    T_x, T_y : casadi.SX
        Roll and pitch torques of the disturbance [N m].

    Returns
    -------
    casadi.SX, shape (3,)
        The generalised force [N, N m, N m].
    """
    return ca.mtimes(J.T, -F_down) + ca.vertcat(0, T_x, T_y)
