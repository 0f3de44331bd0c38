"""Equations of motion of the 8-DOF vehicle, symbolically in CasADi.

One set of equations (docs/model.md) gives both plants: the active plant adds
five hydraulic actuators (eqs 4-7) to the springs and dampers of the passive
plant. Each equation has one home, and :func:`build_plant` wires them:

=====================================  ===========================================
kinematics, body points (eqs 8-9)      :mod:`model.kinematics`
springs and dampers (eqs 2-3), tyres   :mod:`model.forces`
actuator (eqs 4-7), force tracking     :mod:`model.actuator`
equations of motion (eqs 1, 10)        :func:`equations_of_motion` (this module)
=====================================  ===========================================

All parameters enter as a symbolic vector ordered as
:func:`model.parameters.flat_names`, so a compiled plant serves every
parameter set without recompilation.

State of the active plant (21, or 26 with the servo-valve lag)::

    q   = z_c, roll, pitch, z_us1..z_us4, z_us5         [m, rad, rad, m...]
    dq  = their rates                                   [m/s, rad/s...]
    p_L = load pressures 1..5 in MPa (scaled for conditioning)
    x_v = valve openings 1..5 [m] (only with the servo-valve lag)

Inputs (5): desired actuator forces F_d,i [N] (``actuator="force"``, the
force-tracking law of docs/model.md, actuator readings) or valve commands
x_v,i [m] (``actuator="valve"``). A positive F_i pushes the body up and the
unsprung mass (wheel or seat) down.

Disturbances (10): road heights u_r1..u_r4 [m], their rates [m/s],
roll torque T_x [N m], pitch torque T_y [N m].
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import casadi as ca

from model import actuator as hydraulic
from model.actuator import ACTUATORS, PRESSURE_SCALE, SQRT_FLOOR
from model.forces import (damper_force, spring_energy, spring_force, stop_energy, stop_force,
                          stop_penetration, tyre_contact, tyre_force, tyre_lift_energy)
from model.kinematics import N_BODY_DOF, attachment_jacobian, body_generalised_force, body_points
from model.parameters import N_SUSPENSIONS, N_WHEELS, flat_names, static_tyre_preloads

__all__ = [
    "Plant",
    "build_plant",
    "equations_of_motion",
    "POSITION_NAMES",
    "DISTURBANCE_NAMES",
    "N_POSITIONS",
    "N_ACTUATORS",
    "N_DISTURBANCES",
    "PRESSURE_SCALE",
    "SQRT_FLOOR",
    "ACTUATORS",
    "output_units",
    "signal_units",
]

POSITION_NAMES = ("z_c", "roll", "pitch") + tuple(f"z_us{i}" for i in range(1, N_SUSPENSIONS + 1))
"""Generalised coordinates: body heave, roll, pitch, wheels 1..4 and the seat."""
N_POSITIONS = len(POSITION_NAMES)
"""Number of generalised coordinates (8): the passive plant has ``2 N_POSITIONS`` states."""
N_ACTUATORS = N_SUSPENSIONS
"""Number of hydraulic actuators, one per suspension (5): the active plant's inputs."""
DISTURBANCE_NAMES = (tuple(f"u_r{i}" for i in range(1, N_WHEELS + 1))
                     + tuple(f"du_r{i}" for i in range(1, N_WHEELS + 1)) + ("T_x", "T_y"))
"""Road heights and rates under wheels 1..4, then roll and pitch torques."""
N_DISTURBANCES = len(DISTURBANCE_NAMES)
"""Number of disturbance inputs (10)."""

Actuator = Literal["force", "valve"]


@dataclass(frozen=True)
class Plant:
    """A plant built by :func:`build_plant`.

    Attributes
    ----------
    active : bool
        Whether the plant has hydraulic actuators.
    actuator : str
        ``"force"`` (inputs are desired forces [N]) or ``"valve"`` (inputs are
        valve openings [m]); ``"none"`` for the passive plant.
    valve_lag : bool
        Whether the first-order servo-valve states are included.
    compensation : bool
        Whether the force-tracking law includes the piston-flow compensation.
    ode : casadi.Function
        ``(x, u, d, p) -> dx/dt``.
    outputs : casadi.Function
        ``(x, u, d, p) -> y`` with the named outputs :attr:`output_names`.
    measurements : casadi.Function
        ``(x, d, p) -> m``: the sensor signals a controller may use (they do
        not depend on the input, so a controller can close the loop on them),
        named :attr:`measurement_names`.
    energy : casadi.Function
        ``(x, d, p) -> E``: mechanical energy [J] (kinetic, spring incl. the
        cubic term, tyre with its lift-off branch, stops); hydraulic energy
        is not included.
    state_names, input_names, disturbance_names, output_names, measurement_names : tuple of str
        Names of the entries of ``x``, ``u``, ``d``, ``y`` and ``m``, in order.
    """

    active: bool
    actuator: str
    valve_lag: bool
    compensation: bool
    ode: ca.Function
    outputs: ca.Function
    measurements: ca.Function
    energy: ca.Function
    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    disturbance_names: tuple[str, ...]
    output_names: tuple[str, ...]
    measurement_names: tuple[str, ...]

    @property
    def nx(self) -> int:
        """Number of states."""
        return len(self.state_names)

    @property
    def nu(self) -> int:
        """Number of inputs (0 for the passive plant)."""
        return len(self.input_names)

    def state_index(self, name: str) -> int:
        """Index of a named state, with a clear error for a wrong name.

        Parameters
        ----------
        name : str
            One of :attr:`state_names`.

        Returns
        -------
        int
            Its position in the state vector.

        Raises
        ------
        ValueError
            For an unknown name; the message lists the valid ones.
        """
        return _index(self.state_names, name, "state")

    def output_index(self, name: str) -> int:
        """Index of a named output, with a clear error for a wrong name.

        Parameters
        ----------
        name : str
            One of :attr:`output_names`.

        Returns
        -------
        int
            Its position in the output vector.

        Raises
        ------
        ValueError
            For an unknown name; the message lists the valid ones.
        """
        return _index(self.output_names, name, "output")

    def measurement_index(self, name: str) -> int:
        """Index of a named measurement, with a clear error for a wrong name.

        Parameters
        ----------
        name : str
            One of :attr:`measurement_names`.

        Returns
        -------
        int
            Its position in the measurement vector.

        Raises
        ------
        ValueError
            For an unknown name; the message lists the valid ones.
        """
        return _index(self.measurement_names, name, "measurement")


def _index(names: tuple[str, ...], name: str, what: str) -> int:
    try:
        return names.index(name)
    except ValueError:
        raise ValueError(f"unknown {what} {name!r}; valid: {', '.join(names)}") from None


class _P:
    """Symbolic parameter vector with attribute access by flat name."""

    def __init__(self) -> None:
        self.names = flat_names()
        self.sym = ca.SX.sym("p", len(self.names))
        self._idx = {n: i for i, n in enumerate(self.names)}

    def __getattr__(self, name: str) -> ca.SX:
        return self.sym[self._idx[name]]

    def vec(self, base: str, n: int) -> ca.SX:
        return ca.vertcat(*[getattr(self, f"{base}{i}") for i in range(1, n + 1)])


class _ActiveSuspension:
    """The actuator part of the active plant: states, inputs, force and outputs."""

    def __init__(self, P: _P, actuator: str, valve_lag: bool, compensation: bool,
                 v_d: ca.SX) -> None:
        n = N_ACTUATORS
        p_L = ca.SX.sym("p_L", n)
        self.states = [p_L]
        self.state_names = [f"p_L{i}" for i in range(1, n + 1)]
        P_L = PRESSURE_SCALE * p_L
        self.u = ca.SX.sym("u", n)
        F_h = hydraulic.hydraulic_force(P.A_p, P_L)
        if actuator == "force":
            x_cmd = hydraulic.force_tracking_opening(
                self.u, F_h, P_L, v_d, A_p=P.A_p, tau_F=P.tau_F, sigma=P.sigma,
                gamma=P.gamma, P_s=P.P_s, compensation=compensation)
            self.input_names = [f"F_d{i}" for i in range(1, n + 1)]
        else:
            x_cmd = self.u
            self.input_names = [f"x_v{i}" for i in range(1, n + 1)]
        x_cmd_sat, saturated = hydraulic.saturate_opening(x_cmd, P.x_v_max)
        if valve_lag:
            x_v = ca.SX.sym("x_v", n)
            self.states.append(x_v)
            self.state_names += [f"x_v{i}" for i in range(1, n + 1)]
            xdot_v = hydraulic.valve_lag_rate(x_cmd_sat, x_v, P.tau_v)
        else:
            x_v = x_cmd_sat
        root, clamped = hydraulic.signed_sqrt_flow(x_v, P_L, P.P_s)
        gamma = P.gamma * P.actuator_factor
        Q_r, relief = hydraulic.relief_flow(P_L, P.P_s, crack=P.relief_crack,
                                            band=P.relief_band, gain=P.relief_gain,
                                            on=P.relief_on)
        dP_L = hydraulic.load_pressure_rate(P.beta, P.sigma, P.A_p, gamma, P_L, v_d, x_v, root,
                                            Q_r)
        F_f = hydraulic.friction_force(P.mu, v_d)
        self.force = F_h - F_f  # F_i = F_h,i - F_f,i [N] (eq. 4), pushing the body up
        self.xdot = [dP_L / PRESSURE_SCALE]
        if valve_lag:
            self.xdot.append(xdot_v)
        self.outputs = (_named("F", self.force) + _named("F_h", F_h) + _named("F_f", F_f)
                        + _named("P_L", P_L) + _named("x_v", x_v)
                        + _named("valve_saturated", saturated)
                        + _named("sqrt_clamped", clamped)
                        + _named("relief_flow", Q_r) + _named("relief_active", relief))
        self.measurements = _named("F_h", F_h)


def equations_of_motion(J: ca.SX, F_susp: ca.SX, F_tyre: ca.SX, T_x: ca.SX, T_y: ca.SX,
                        M_body: ca.SX, M_us: ca.SX) -> ca.SX:
    r"""Accelerations of the 8 generalised coordinates (eqs 1 and 10).

    .. math::

        \mathrm{diag}(M_s, J_x, J_y)\, \ddot q_{body} = J^T (-F_{susp}) + (0, T_x, T_y),
        \qquad M_{us,i} \ddot z_{us,i} = F_{susp,i} - F_{tyre,i}

    with no tyre under the seat (docs/model.md, equations of motion).

    Parameters
    ----------
    J : casadi.SX, shape (5, 3)
        Attachment Jacobian (:func:`model.kinematics.attachment_jacobian`).
    F_susp : casadi.SX, shape (5, 1)
        ``F_ks + F_cs - F`` [N]: pulls body point ``i`` down and the unsprung
        mass (wheel or seat) up.
    F_tyre : casadi.SX, shape (4, 1)
        Tyre forces pushing wheels 1..4 down [N] (:func:`model.forces.tyre_force`).
    T_x, T_y : casadi.SX
        Roll and pitch torques on the body [N m].
    M_body : casadi.SX, shape (3, 1)
        ``(M_s, J_x, J_y)`` [kg, kg m^2, kg m^2].
    M_us : casadi.SX, shape (5, 1)
        Unsprung masses 1..4 and the seat mass [kg].

    Returns
    -------
    casadi.SX, shape (8, 1)
        ``(z_c'', alpha'', eta'', z_us1'' .. z_us5'')`` [m/s^2, rad/s^2 ...].
    """
    Q_body = body_generalised_force(J, F_susp, T_x, T_y)
    Q_us = F_susp - ca.vertcat(F_tyre, 0)
    return ca.vertcat(Q_body / M_body, Q_us / M_us)


def build_plant(
    active: bool = True,
    actuator: Actuator = "force",
    valve_lag: bool = False,
    compensation: bool = True,
) -> Plant:
    """Build the passive or active plant as CasADi functions.

    Parameters
    ----------
    active : bool
        ``False`` gives the passive vehicle: the same springs and dampers and
        no actuator at all (no force, no friction, no pressure state).
    actuator : {"force", "valve"}
        Meaning of the five inputs of the active plant (docs/model.md,
        actuator readings): ``"force"``: desired actuator forces F_d,i [N],
        turned into valve openings by the force-tracking law
        (:func:`model.actuator.force_tracking_opening`); ``"valve"``: valve
        openings [m].
    valve_lag : bool
        Add first-order servo-valve states ``x_v' = (x_v,cmd - x_v) / tau_v``.
    compensation : bool
        Include the piston-flow compensation in the force-tracking law.

    Returns
    -------
    Plant

    Notes
    -----
    Body point ``i`` moves as ``z_s,i = z_c + a_i roll + p_i pitch`` (eqs 8-9,
    :mod:`model.kinematics`) and every force acts through the same arms
    (generalised force ``J^T F``), so the linearised mass, stiffness and
    damping matrices are symmetric. With ``x_i = z_s,i - z_us,i`` and
    ``v_i = dx_i/dt``::

        F_ks,i = k_s,i x_i (1 + zeta x_i^2)               (eq. 2)
        F_cs,i = c_s,i v_i (1 + zeta |v_i|)               (eq. 3)
        F_i    = A_p P_L,i - mu sin(pi sat(v_i, 0.01)/0.02)  (eqs 4, 5, 7)
        dP_L,i/dt = -beta P_L,i - sigma A_p v_i
                    + gamma x_v,i sqrt(P_s - sgn(x_v,i) P_L,i)   (eq. 6)

    (:mod:`model.forces`, :mod:`model.actuator`). Not in the paper, and
    each switched by a parameter (docs/model.md, physical limits): a
    cross-port relief flow ``-sigma Q_r`` in eq. 6, bump and rebound stops
    ``F_stop`` beside ``F_ks + F_cs - F``, and tyres that never pull,
    ``F_tyre = min(F_dyn, F_static)``. The friction form is
    exactly eq. 7: ``sin(pi sat(v)/0.02)`` equals ``sgn(v)`` for
    ``|v| >= 0.01`` m/s. The force-tracking law is

        q_i   = (F_d,i - A_p P_L,i) / (A_p tau_F) + sigma A_p v_i
        x_v,i = sat(q_i / (gamma sqrt(P_s - sgn(q_i) P_L,i)), x_v,max)

    i.e. the valve opening that makes ``dF_h/dt = (F_d - F_h)/tau_F`` (up to
    the leakage ``beta``); at ``P_L = 0`` it equals term by term the
    proportional-plus-compensation law recorded in docs/model.md (actuator
    readings). It uses the nominal ``gamma``; the plant's ``gamma`` is
    multiplied by ``actuator_factor``.
    """
    if actuator not in ACTUATORS:
        raise ValueError(f"unknown actuator {actuator!r}; valid: {', '.join(ACTUATORS)}")
    P = _P()
    nb, nw = N_BODY_DOF, N_WHEELS
    q = ca.SX.sym("q", N_POSITIONS)
    dq = ca.SX.sym("dq", N_POSITIONS)
    d = ca.SX.sym("d", N_DISTURBANCES)
    u_r, du_r = d[0:nw], d[nw:2 * nw]
    T_x, T_y = d[2 * nw], d[2 * nw + 1]

    J = attachment_jacobian(P.b, P.b_s, P.l1, P.l2, P.l_s)
    z_s = body_points(J, q[0:nb])
    v_s = body_points(J, dq[0:nb])
    z_us, v_us = q[nb:N_POSITIONS], dq[nb:N_POSITIONS]
    x_d = z_s - z_us
    v_d = v_s - v_us

    k_s = P.vec("k_s", N_SUSPENSIONS) * P.spring_factor
    c_s = P.vec("c_s", N_SUSPENSIONS) * P.damper_factor
    F_ks = spring_force(k_s, P.zeta, x_d)
    F_cs = damper_force(c_s, P.zeta, v_d)

    x_sym = [q, dq]
    state_names = list(POSITION_NAMES) + ["d" + n for n in POSITION_NAMES]
    extra_outputs: list[tuple[str, ca.SX]] = []
    extra_meas: list[tuple[str, ca.SX]] = []
    xdot_extra: list[ca.SX] = []

    if active:
        act = _ActiveSuspension(P, actuator, valve_lag, compensation, v_d)
        x_sym += act.states
        state_names += act.state_names
        u, input_names, F_act = act.u, act.input_names, act.force
        xdot_extra += act.xdot
        extra_outputs += act.outputs
        extra_meas += act.measurements
    else:
        u = ca.SX.sym("u", 0)
        input_names = []
        F_act = ca.SX.zeros(N_SUSPENSIONS)

    # bump and rebound stops (docs/model.md, limits): F_stop pushes the body point up
    e_bump, e_reb = stop_penetration(x_d, P.vec("travel_bump", N_SUSPENSIONS),
                                     P.vec("travel_rebound", N_SUSPENSIONS))
    k_stop, c_stop = P.vec("k_stop", N_SUSPENSIONS), P.vec("c_stop", N_SUSPENSIONS)
    F_stop = P.stops_on * (
        stop_force(e_bump, -v_d, k_stop, P.stop_progression, c_stop, P.stop_damping_depth)
        - stop_force(e_reb, v_d, k_stop, P.stop_progression, c_stop, P.stop_damping_depth))
    on_stop = P.stops_on * ((e_bump > 0) + (e_reb > 0))
    F_susp = F_ks + F_cs - F_act  # force pulling body point down / unsprung mass up
    F_susp = F_susp - F_stop
    M_body = ca.vertcat(P.M_s, P.J_x, P.J_y)
    k_t, c_t = P.vec("k_t", nw), P.vec("c_t", nw)
    M_us = P.vec("M_us", N_SUSPENSIONS)
    preload = ca.vertcat(*static_tyre_preloads(P.M_s, [M_us[i] for i in range(N_SUSPENSIONS)],
                                               P.l1, P.l2, P.l_s, P.b, P.b_s))
    F_dyn = tyre_force(k_t, c_t, z_us[0:nw] - u_r, v_us[0:nw] - du_r)
    F_tyre, airborne = tyre_contact(F_dyn, preload, P.lift_off_on)
    ddq = equations_of_motion(J, F_susp, F_tyre, T_x, T_y, M_body, M_us)

    x = ca.vertcat(*x_sym)
    xdot = ca.vertcat(dq, ddq, *xdot_extra)
    p = P.sym

    seat = N_POSITIONS - 1
    outputs = (
        _named("z_s", z_s) + [("z_c", q[0]), ("roll", q[1]), ("pitch", q[2])]
        + _named("z_us", z_us) + _named("v_s", v_s) + _named("v_us", v_us)
        + [("acc_body", ddq[0]), ("acc_roll", ddq[1]), ("acc_pitch", ddq[2])]
        + _named("acc_us", ddq[nb:N_POSITIONS])
        + [("acc_seat", ddq[seat])]
        + _named("defl", x_d) + _named("defl_rate", v_d)
        + _named("F_ks", F_ks) + _named("F_cs", F_cs)
        + _named("tyre_defl", z_us[0:nw] - u_r) + _named("tyre_load", F_tyre)
        + _named("F_stop", F_stop) + _named("on_stop", on_stop)
        + _named("contact", preload - F_tyre) + _named("airborne", airborne)
        + extra_outputs
    )
    measurements = (
        _named("z_s", z_s) + _named("v_s", v_s) + _named("z_us", z_us) + _named("v_us", v_us)
        + [("z_c", q[0]), ("roll", q[1]), ("pitch", q[2])]
        + [("dz_c", dq[0]), ("droll", dq[1]), ("dpitch", dq[2])]
        + _named("defl", x_d) + _named("defl_rate", v_d)
        + _named("tyre_defl", z_us[0:nw] - u_r)
        + extra_meas
    )
    kinetic = 0.5 * ca.sum1(ca.vertcat(M_body, M_us) * dq**2)
    potential = (spring_energy(k_s, P.zeta, x_d)
                 + tyre_lift_energy(k_t, z_us[0:nw] - u_r, preload, P.lift_off_on)
                 + P.stops_on * (stop_energy(e_bump, k_stop, P.stop_progression)
                                 + stop_energy(e_reb, k_stop, P.stop_progression)))

    y = ca.vertcat(*[ca.SX(e) for _, e in outputs])
    m = ca.vertcat(*[ca.SX(e) for _, e in measurements])
    return Plant(
        active=active,
        actuator=actuator if active else "none",
        valve_lag=bool(valve_lag and active),
        compensation=bool(compensation and active and actuator == "force"),
        ode=ca.Function("vehicle_ode", [x, u, d, p], [xdot], ["x", "u", "d", "p"], ["xdot"]),
        outputs=ca.Function("vehicle_outputs", [x, u, d, p], [y], ["x", "u", "d", "p"], ["y"]),
        measurements=ca.Function("vehicle_meas", [x, d, p], [m], ["x", "d", "p"], ["m"]),
        energy=ca.Function("vehicle_energy", [x, d, p], [kinetic + potential],
                           ["x", "d", "p"], ["E"]),
        state_names=tuple(state_names),
        input_names=tuple(input_names),
        disturbance_names=DISTURBANCE_NAMES,
        output_names=tuple(n for n, _ in outputs),
        measurement_names=tuple(n for n, _ in measurements),
    )


def _named(base: str, expr: ca.SX) -> list[tuple[str, ca.SX]]:
    """Split a column vector into ``[(base1, e1), (base2, e2), ...]``."""
    return [(f"{base}{i + 1}", expr[i]) for i in range(expr.shape[0])]


def output_units(name: str) -> str:
    """Unit of a named output or measurement, for files and plot labels.

    Parameters
    ----------
    name : str
        An output or measurement name (``"z_s1"``, ``"acc_pitch"``, ``"P_L3"``...).

    Returns
    -------
    str
        Its SI unit (``"m"``, ``"rad/s^2"``, ``"Pa"``...), or ``""`` for a flag or an unknown name.
    """
    for prefix, unit in _UNITS:
        if name.startswith(prefix):
            return unit
    return ""


def signal_units(name: str) -> str:
    """Unit of a named state, input, disturbance, output or measurement, for files.

    States carry the load pressures in MPa (``p_L1`` .. ``p_L5``, scaled by
    :data:`PRESSURE_SCALE`); the outputs ``P_L1`` .. ``P_L5`` are in Pa; the
    torques ``T_x``, ``T_y`` in N m; the rest as :func:`output_units`.

    Parameters
    ----------
    name : str
        A state (``"dz_us3"``, ``"p_L2"``), input (``"F_d1"``), disturbance
        (``"u_r1"``, ``"T_x"``) or output name.

    Returns
    -------
    str
        Its unit (``"MPa"``, ``"N m"``, ``"m/s"``, ...), ``""`` for an unknown name.
    """
    if name.startswith("p_L"):
        return "MPa"
    if name in ("T_x", "T_y"):
        return "N m"
    if name.startswith("du_r"):
        return "m/s"
    if name.startswith("u_r"):
        return "m"
    return output_units(name)


_UNITS = (
    ("acc_roll", "rad/s^2"), ("acc_pitch", "rad/s^2"), ("acc", "m/s^2"),
    ("droll", "rad/s"), ("dpitch", "rad/s"), ("roll", "rad"), ("pitch", "rad"),
    ("defl_rate", "m/s"), ("v_", "m/s"), ("dz", "m/s"), ("defl", "m"), ("tyre_defl", "m"),
    ("tyre_load", "N"), ("F", "N"), ("P_L", "Pa"), ("x_v", "m"), ("z", "m"),
    ("valve_saturated", "-"), ("sqrt_clamped", "-"), ("relief_flow", "m^3/s"),
    ("relief_active", "-"), ("on_stop", "-"), ("contact", "N"), ("airborne", "-"),
)
