"""Physical parameters of the 8-DOF vehicle and its hydraulic actuators.

Defaults are the paper's appendix (SI units, its typos read as the table
"Parameters and sources" of ``docs/model.md`` says) plus the hydraulic data of
that table, whose values come from the Alleyne-Hedrick / Lin-Kanellakopoulos
actuator literature, not from the paper.

Every parameter has a *flat name* (``k_s1``, ``M_us5``, ``A_p``,
``spring_factor``...) used by ``--set NAME=VALUE``, by TOML files and by the
run-time parameter vector of the compiled simulation.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields, replace
from typing import Any, Mapping

import numpy as np

from model.workbench.validation import format_value, require_non_negative, require_positive

__all__ = [
    "Vehicle",
    "Hydraulics",
    "Uncertainty",
    "Limits",
    "Parameters",
    "GRAVITY",
    "N_WHEELS",
    "N_SUSPENSIONS",
    "roll_arms",
    "pitch_arms",
    "static_tyre_preloads",
    "LIMIT_SWITCHES",
    "UNCERTAINTY_RANGE",
    "flat_names",
]

GRAVITY = 9.81
"""Standard gravity used for static loads [m/s^2] (docs/model.md, derived facts)."""


N_WHEELS = 4
"""Number of wheels (corners 1..4: front-left, front-right, rear-left, rear-right)."""
N_SUSPENSIONS = N_WHEELS + 1
"""Number of suspensions: one per wheel and the passenger seat (point 5); each
active suspension has one hydraulic actuator."""


def roll_arms(b, b_s) -> tuple:
    """Roll arms ``a_i`` of the five attachment points (docs/model.md, kinematics).

    Works on floats and on CasADi symbols alike (the one definition of the arms).

    Parameters
    ----------
    b : float or casadi.SX
        Track width [m].
    b_s : float or casadi.SX
        Lateral distance of the seat (to the left) from the centre of gravity [m].

    Returns
    -------
    tuple of 5
        ``(-b/2, +b/2, -b/2, +b/2, -b_s)`` [m]: corners 1..4, then the seat.
    """
    h = b / 2
    return (-h, h, -h, h, -b_s)


def pitch_arms(l1, l2, l_s) -> tuple:
    """Pitch arms ``p_i`` of the five attachment points (docs/model.md, kinematics).

    Works on floats and on CasADi symbols alike.

    Parameters
    ----------
    l1, l2 : float or casadi.SX
        Distance from the centre of gravity to the front and rear axle [m].
    l_s : float or casadi.SX
        Longitudinal distance of the seat behind the centre of gravity [m].

    Returns
    -------
    tuple of 5
        ``(+l1, +l1, -l2, -l2, -l_s)`` [m]: corners 1..4, then the seat.
    """
    return (l1, l1, -l2, -l2, -l_s)


def static_tyre_preloads(M_s, M_us, l1, l2, l_s, b, b_s, g=GRAVITY) -> tuple:
    """Static contact force of tyres 1..4 with the seat on board (docs/model.md, limits).

    The weights of the body ``M_s g`` (at the centre of gravity) and of the
    seat ``M_us5 g`` (``l_s`` behind it and ``b_s`` to the left) are shared
    between the corners by the lever rule lengthwise and crosswise (the
    bilinear share, which meets the force, roll-moment and pitch-moment
    balances), and each wheel adds its own weight ``M_us,i g``. Works on
    floats and on CasADi symbols alike.

    Parameters
    ----------
    M_s : float or casadi.SX
        Sprung (body) mass [kg].
    M_us : sequence of 5
        Unsprung masses 1..4 and seat mass 5 [kg].
    l1, l2 : float or casadi.SX
        Distance from the centre of gravity to the front and rear axle [m].
    l_s : float or casadi.SX
        Longitudinal distance of the seat behind the centre of gravity [m].
    b : float or casadi.SX
        Track width [m].
    b_s : float or casadi.SX
        Lateral distance of the seat (to the left) from the centre of gravity [m].
    g : float
        Gravity [m/s^2] (default :data:`GRAVITY`).

    Returns
    -------
    tuple of 4
        The contact forces of tyres 1..4 [N].
    """
    L = l1 + l2
    front_body, rear_body = M_s * l2 / L / 2, M_s * l1 / L / 2
    front_seat, rear_seat = M_us[4] * (l2 - l_s) / L, M_us[4] * (l1 + l_s) / L
    left, right = 0.5 + b_s / b, 0.5 - b_s / b
    return ((front_body + front_seat * left + M_us[0]) * g,
            (front_body + front_seat * right + M_us[1]) * g,
            (rear_body + rear_seat * left + M_us[2]) * g,
            (rear_body + rear_seat * right + M_us[3]) * g)


def _as_tuple(name: str, values: Any, n: int) -> tuple[float, ...]:
    try:
        out = tuple(float(v) for v in values)
    except TypeError:
        raise ValueError(f"{name} must be a sequence of {n} numbers, "
                         f"got {format_value(values)}") from None
    if len(out) != n:
        raise ValueError(f"{name} must have {n} entries, got {len(out)}")
    return out


@dataclass(frozen=True)
class Vehicle:
    """Mechanical parameters of the 8-DOF vehicle with passenger seat.

    Index convention for the tuples: 1 front-left, 2 front-right, 3 rear-left,
    4 rear-right, 5 passenger seat (docs/model.md, coordinates). Values from the paper's
    appendix.

    Parameters
    ----------
    M_s : float
        Sprung (body) mass [kg].
    J_x, J_y : float
        Roll and pitch moments of inertia of the body [kg m^2].
    M_us : tuple of 5 float
        Unsprung masses 1..4 and seat mass 5 [kg].
    k_s : tuple of 5 float
        Linear suspension (1..4) and seat (5) stiffness [N/m].
    c_s : tuple of 5 float
        Linear suspension and seat damping [N s/m] (printed "N/m").
    k_t : tuple of 4 float
        Tyre stiffness [N/m] (printed "1,75,500" = 175 500).
    c_t : tuple of 4 float
        Tyre damping [N s/m].
    l1, l2 : float
        Distance from the centre of gravity to the front and rear axle [m].
    l_s : float
        Longitudinal distance of the seat behind the centre of gravity [m].
    b : float
        Track width, distance between left and right wheels [m].
    b_s : float
        Lateral distance of the seat (to the left) from the centre of gravity [m].
    zeta : float
        Nonlinearity coefficient of springs and dampers (eqs 2-3) [-].
    """

    M_s: float = 1460.0
    J_x: float = 460.0
    J_y: float = 2460.0
    M_us: tuple[float, ...] = (40.0, 40.0, 35.5, 35.5, 100.0)
    k_s: tuple[float, ...] = (19960.0, 19960.0, 17500.0, 17500.0, 100000.0)
    c_s: tuple[float, ...] = (1290.0, 1290.0, 1620.0, 1620.0, 500.0)
    k_t: tuple[float, ...] = (175500.0,) * N_WHEELS
    c_t: tuple[float, ...] = (14.6,) * N_WHEELS
    l1: float = 1.011
    l2: float = 1.803
    l_s: float = 0.234
    b: float = 1.51
    b_s: float = 0.375
    zeta: float = 0.1

    def __post_init__(self) -> None:
        for name, n in (("M_us", N_SUSPENSIONS), ("k_s", N_SUSPENSIONS),
                        ("c_s", N_SUSPENSIONS), ("k_t", N_WHEELS), ("c_t", N_WHEELS)):
            object.__setattr__(self, name, _as_tuple(name, getattr(self, name), n))
        require_positive("sprung mass M_s", self.M_s, "kg")
        require_positive("roll inertia J_x", self.J_x, "kg m^2")
        require_positive("pitch inertia J_y", self.J_y, "kg m^2")
        for i, m in enumerate(self.M_us, 1):
            require_positive(f"unsprung mass M_us{i}", m, "kg")
        for i, k in enumerate(self.k_s, 1):
            require_positive(f"spring stiffness k_s{i}", k, "N/m")
        for i, c in enumerate(self.c_s, 1):
            require_non_negative(f"damping c_s{i}", c, "N s/m")
        for i, k in enumerate(self.k_t, 1):
            require_positive(f"tyre stiffness k_t{i}", k, "N/m")
        for i, c in enumerate(self.c_t, 1):
            require_non_negative(f"tyre damping c_t{i}", c, "N s/m")
        for name in ("l1", "l2", "l_s", "b", "b_s"):
            require_positive(f"length {name}", getattr(self, name), "m")
        require_non_negative("nonlinearity zeta", self.zeta, "")

    @property
    def roll_arms(self) -> np.ndarray:
        """Roll arms ``a_i`` of the five attachment points [m] (:func:`roll_arms`)."""
        return np.array(roll_arms(self.b, self.b_s))

    @property
    def pitch_arms(self) -> np.ndarray:
        """Pitch arms ``p_i`` of the five attachment points [m] (:func:`pitch_arms`)."""
        return np.array(pitch_arms(self.l1, self.l2, self.l_s))

    @property
    def wheelbase(self) -> float:
        """Distance between front and rear axle ``l1 + l2`` [m]."""
        return self.l1 + self.l2

    @property
    def static_tyre_loads(self) -> np.ndarray:
        """Static vertical load on each tyre 1..4 [N] (body split by lever rule)."""
        front = (self.M_s * self.l2 / self.wheelbase / 2 + np.array(self.M_us[0:2])) * GRAVITY
        rear = (self.M_s * self.l1 / self.wheelbase / 2 + np.array(self.M_us[2:N_WHEELS])) * GRAVITY
        return np.concatenate([front, rear])

    @property
    def tyre_preloads(self) -> np.ndarray:
        """Static contact force of tyres 1..4 with the seat on board [N]
        (:func:`static_tyre_preloads`; the lift-off threshold)."""
        return np.array(static_tyre_preloads(self.M_s, self.M_us, self.l1, self.l2, self.l_s,
                                             self.b, self.b_s), dtype=float)


@dataclass(frozen=True)
class Hydraulics:
    """Hydraulic actuator, valve and friction data (docs/model.md, parameters and sources).

    None of these values is in the paper. Sources: Alleyne and Hedrick (1995),
    Lin and Kanellakopoulos (1997) and the public implementations that share
    their constant set; ``mu``, ``x_v_max`` and ``tau_F`` are assumptions.

    Parameters
    ----------
    A_p : float
        Piston area [m^2]. Source: Alleyne & Hedrick 1995.
    sigma : float
        Hydraulic coefficient ``sigma`` of eq. 6 (``alpha`` in the sources) [N/m^5].
    beta : float
        Leakage coefficient of eq. 6 [1/s].
    gamma : float
        Lumped valve flow gain ``sigma C_d w / sqrt(rho)`` [N/(m^2.5 kg^0.5)].
    P_s : float
        Supply pressure [Pa] (1500 psi).
    mu : float
        Friction force amplitude of eq. 7 [N]. Assumed: no source found.
    x_v_max : float
        Valve opening limit [m]. Assumed (about 20 L/min at ``P_s``).
    tau_v : float
        Time constant of the optional first-order servo-valve lag [s]
        (1/30 s in Lin & Kanellakopoulos; only used when the lag is enabled).
    tau_F : float
        Time constant of the force-tracking loop of the ``force`` actuator
        reading (docs/model.md, actuator readings) [s]. Assumed.
    """

    A_p: float = 3.35e-4
    sigma: float = 4.515e13
    beta: float = 1.0
    gamma: float = 1.545e9
    P_s: float = 10342500.0
    mu: float = 20.0
    x_v_max: float = 3e-3
    tau_v: float = 1.0 / 30.0
    tau_F: float = 1e-3

    def __post_init__(self) -> None:
        require_positive("piston area A_p", self.A_p, "m^2")
        require_positive("hydraulic coefficient sigma", self.sigma, "N/m^5")
        require_non_negative("leakage beta", self.beta, "1/s")
        require_positive("valve gain gamma", self.gamma, "N/(m^2.5 kg^0.5)")
        require_positive("supply pressure P_s", self.P_s, "Pa")
        require_non_negative("friction mu", self.mu, "N")
        require_positive("valve limit x_v_max", self.x_v_max, "m")
        require_positive("valve time constant tau_v", self.tau_v, "s")
        require_positive("force-loop time constant tau_F", self.tau_F, "s")

    @property
    def max_force(self) -> float:
        """Largest hydraulic force ``A_p P_s`` [N]."""
        return self.A_p * self.P_s


@dataclass(frozen=True)
class Uncertainty:
    """Multiplicative parametric uncertainty (the paper's "spring, damper and actuator").

    Parameters
    ----------
    spring_factor : float
        Factor on every suspension and seat stiffness ``k_s,i`` [-].
    damper_factor : float
        Factor on every suspension and seat damping ``c_s,i`` [-].
    actuator_factor : float
        Factor on the valve flow gain ``gamma`` of the plant [-]. The
        force-tracking law keeps using the nominal ``gamma``, so this is a
        true model mismatch for the controller.
    """

    spring_factor: float = 1.0
    damper_factor: float = 1.0
    actuator_factor: float = 1.0

    def __post_init__(self) -> None:
        for f in fields(self):
            require_positive(f.name, getattr(self, f.name), "")


UNCERTAINTY_RANGE = (0.7, 1.3)
"""Range of the spring, damper and actuator factors of :class:`Uncertainty` that the
robustness sweeps cover and the robust training (``tuning.abc --robust N``) draws from
[-] (docs/sweeps.md, the uncertainty sweeps: +-30 %)."""


LIMIT_SWITCHES = ("relief_on", "stops_on", "lift_off_on")
"""The switches of the three physical limits (1 on, 0 off; docs/model.md, limits)."""


@dataclass(frozen=True)
class Limits:
    """Physical limits: relief valve, bump and rebound stops, tyre lift-off.

    None of them is in the paper; sources and assumptions are in
    docs/model.md (limits). Each limit has a switch (1 on, 0 off): with all
    three off the plant is the paper's model exactly. Index convention of the
    tuples as :class:`Vehicle` (corners 1..4, then the seat).

    Parameters
    ----------
    relief_on : float
        Cross-port relief valve of each actuator (1) or none (0).
    relief_crack : float
        Cracking pressure over the supply pressure ``P_cr / P_s`` [-].
    relief_band : float
        Width of the relief's quadratic onset over ``P_s`` [-]: the relief flow
        grows as ``e^2 / (2 w)`` for the first ``w = relief_band P_s`` past
        cracking, then linearly.
    relief_gain : float
        Flow gain ``K_r`` of the open relief [m^3/(s Pa)]: the largest the RK4
        step of 1 ms integrates stably and accurately (``sigma K_r h`` = 1).
    stops_on : float
        Bump and rebound stops (1) or free travel without end (0).
    travel_bump, travel_rebound : tuple of 5 float
        Free travel in compression (bump) and extension (rebound) from the
        static position before the stop engages [m].
    k_stop : tuple of 5 float
        Initial stiffness of each stop [N/m].
    stop_progression : float
        Penetration at which the stop's stiffness has doubled its secant
        value: ``F = k e (1 + (e / e_p)^2)`` [m].
    c_stop : tuple of 5 float
        Damping of a fully engaged stop [N s/m].
    stop_damping_depth : float
        Penetration over which the stop's damping grows from 0 to ``c_stop``
        [m] (so the force is continuous at contact).
    lift_off_on : float
        Tyres that leave the road (1) or glued to it (0).
    """

    relief_on: float = 1.0
    relief_crack: float = 1.0
    relief_band: float = 0.05
    relief_gain: float = 2.2e-11
    stops_on: float = 1.0
    travel_bump: tuple[float, ...] = (0.08,) * N_WHEELS + (0.05,)
    travel_rebound: tuple[float, ...] = (0.10,) * N_WHEELS + (0.05,)
    k_stop: tuple[float, ...] = (2.0e5,) * N_WHEELS + (1.0e5,)
    stop_progression: float = 0.02
    c_stop: tuple[float, ...] = (1000.0,) * N_WHEELS + (500.0,)
    stop_damping_depth: float = 0.005
    lift_off_on: float = 1.0

    def __post_init__(self) -> None:
        for name in ("travel_bump", "travel_rebound", "k_stop", "c_stop"):
            object.__setattr__(self, name, _as_tuple(name, getattr(self, name), N_SUSPENSIONS))
        for name in LIMIT_SWITCHES:
            value = getattr(self, name)
            if value not in (0.0, 1.0):
                raise ValueError(f"switch {name} must be 0 (off) or 1 (on), "
                                 f"got {format_value(value)}")
        require_positive("relief cracking ratio relief_crack", self.relief_crack, "")
        require_positive("relief onset band relief_band", self.relief_band, "")
        require_positive("relief flow gain relief_gain", self.relief_gain, "m^3/(s Pa)")
        for name, unit in (("travel_bump", "m"), ("travel_rebound", "m"), ("k_stop", "N/m")):
            for i, v in enumerate(getattr(self, name), 1):
                require_positive(f"{name}{i}", v, unit)
        for i, v in enumerate(self.c_stop, 1):
            require_non_negative(f"c_stop{i}", v, "N s/m")
        require_positive("stop_progression", self.stop_progression, "m")
        require_positive("stop_damping_depth", self.stop_damping_depth, "m")

    @classmethod
    def off(cls) -> "Limits":
        """All three limits switched off: the paper's model.

        Returns
        -------
        Limits
            The defaults with ``relief_on``, ``stops_on`` and ``lift_off_on`` at 0.
        """
        return cls(relief_on=0.0, stops_on=0.0, lift_off_on=0.0)


@dataclass(frozen=True)
class Parameters:
    """All plant parameters: vehicle, hydraulics, uncertainty factors and limits.

    Parameters
    ----------
    vehicle : Vehicle
        Mechanical parameters (default: the paper's appendix).
    hydraulics : Hydraulics
        Actuator, valve and friction data.
    uncertainty : Uncertainty
        Multiplicative factors on springs, dampers and the valve gain (default 1).
    limits : Limits
        Relief valve, stops and tyre lift-off (default: all on).
    """

    vehicle: Vehicle = field(default_factory=Vehicle)
    hydraulics: Hydraulics = field(default_factory=Hydraulics)
    uncertainty: Uncertainty = field(default_factory=Uncertainty)
    limits: Limits = field(default_factory=Limits)

    @classmethod
    def without_limits(cls) -> "Parameters":
        """The defaults with relief, stops and lift-off switched off (the paper's model).

        Returns
        -------
        Parameters
            ``Parameters(limits=Limits.off())``.
        """
        return cls(limits=Limits.off())

    def to_flat(self) -> dict[str, float]:
        """The parameters by flat name.

        Returns
        -------
        dict of str to float
            ``{flat name: value}`` in the order of :func:`flat_names`, SI units.
        """
        out: dict[str, float] = {}
        for group, obj in self._groups():
            for f in fields(obj):
                value = getattr(obj, f.name)
                if isinstance(value, tuple):
                    for i, v in enumerate(value, 1):
                        out[f"{f.name}{i}"] = float(v)
                else:
                    out[f.name] = float(value)
        return out

    def to_vector(self) -> np.ndarray:
        """The flat values as one array (the run-time parameter vector of the compiled plant).

        Returns
        -------
        ndarray, shape (n,)
            The values of :meth:`to_flat`, ordered as :func:`flat_names`.
        """
        return np.array(list(self.to_flat().values()), dtype=float)

    def with_overrides(self, overrides: Mapping[str, float]) -> "Parameters":
        """Return a copy with some flat-named values replaced.

        Parameters
        ----------
        overrides : mapping of str to float
            Flat names (see :func:`flat_names`) and new values in SI units.

        Returns
        -------
        Parameters
            The copy; ``self`` is unchanged.

        Raises
        ------
        ValueError
            For an unknown name (the message lists the valid ones) or a
            non-physical value.
        """
        index = _flat_index()
        pending: dict[tuple[str, str], Any] = {}
        for name, value in overrides.items():
            if name not in index:
                raise ValueError(
                    f"unknown parameter {name!r}; valid names are: {', '.join(flat_names())}"
                )
            group, attr, i = index[name]
            obj = getattr(self, group)
            key = (group, attr)
            if i is None:
                pending[key] = value
            else:
                current = list(pending.get(key, getattr(obj, attr)))
                current[i] = value
                pending[key] = tuple(current)
        groups = {}
        for group, _ in self._groups():
            changes = {attr: v for (g, attr), v in pending.items() if g == group}
            groups[group] = replace(getattr(self, group), **changes) if changes else getattr(self, group)
        return Parameters(**groups)

    def _groups(self):
        return (("vehicle", self.vehicle), ("hydraulics", self.hydraulics),
                ("uncertainty", self.uncertainty), ("limits", self.limits))


def _flat_index() -> dict[str, tuple[str, str, int | None]]:
    index: dict[str, tuple[str, str, int | None]] = {}
    for group, obj in Parameters()._groups():
        for f in fields(obj):
            value = getattr(obj, f.name)
            if isinstance(value, tuple):
                for i in range(len(value)):
                    index[f"{f.name}{i + 1}"] = (group, f.name, i)
            else:
                index[f.name] = (group, f.name, None)
    return index


def flat_names() -> tuple[str, ...]:
    """Names of all parameters, in the order of :meth:`Parameters.to_vector`.

    Returns
    -------
    tuple of str
        ``("M_s", "J_x", ..., "k_s1", ...)``: a tuple field ``k_s`` gives ``k_s1..k_s5``.
    """
    return tuple(_flat_index())
