"""Road profiles under the four wheels: training square wave, sine, step, bump,
ISO 8608 random road and profiles read from CSV files.

Every generator returns a :class:`RoadProfile`: road heights ``u_r,i`` [m] and
their time derivatives ``u_r,i'`` [m/s] under wheels 1..4 (front-left,
front-right, rear-left, rear-right; docs/model.md, coordinates) on a uniform
time grid. The simulator takes the heights and rates as disturbances.

This module holds the deterministic profiles, the paper's training road and
the registry :func:`make_road`; it is also the one import for every road:
the container and time grid live in :mod:`model.roads.profile`, the ISO 8608
random road in :mod:`model.roads.iso8608` and the CSV files in
:mod:`model.roads.files`, and their public names are importable from here.

Conventions
-----------
* The deterministic profiles (square, sine, step, bump) are *causal*: the road
  is flat (height and rate zero) before the front axle reaches its start, and
  the vehicle rests there.  With a ``wheelbase`` and a ``speed`` the rear
  wheels see the front profile delayed by ``wheelbase / speed``.
* Left track = wheels 1 and 3, right track = wheels 2 and 4.
* Every generator stores its keyword arguments in ``RoadProfile.settings`` so
  that ``make_road(road.name, road.t, **road.settings)`` rebuilds the same
  road and result files can record how a road was made.

``docs/roads.md`` gives the formulas and sources.
"""

from __future__ import annotations

import inspect
import math
from types import MappingProxyType
from typing import Any, Callable, Mapping

import numpy as np

from model.roads.iso8608 import iso8608_road
from model.roads.profile import DEFAULT_WHEELBASE, RoadProfile, check_time_grid, time_grid
from model.workbench.validation import (format_value, require_choice, require_finite,
                                        require_non_negative, require_positive)

__all__ = [
    "square_road",
    "sine_road",
    "step_road",
    "bump_road",
    "make_road",
    "ROAD_NAMES",
    "TRAINING_FREQUENCY",
    "TRAINING_AMPLITUDE",
    "TRAINING_STEPS_PER_PERIOD",
    "TRAINING_PERIODS",
    "training_road",
    "training_step",
    "aligned_step",
    "MAX_FREQUENCY_FRACTION",
    "MAX_ROAD_PERIOD",
    "check_road_frequency",
]

TRAINING_FREQUENCY = 0.3334
"""Frequency of the paper's training square road [Hz]."""
TRAINING_AMPLITUDE = 0.01
"""Amplitude of the paper's training square road [m] (steps of 1 cm, then 2 cm)."""
TRAINING_STEPS_PER_PERIOD = 3000
"""RK4 steps per period of the training road: h = 0.9998 ms with the switches on grid
points (the integrator study in docs/model.md)."""
TRAINING_PERIODS = 3.0
"""Default training horizon in periods (about 9 s: a 1 cm first step and five 2 cm steps)."""


MAX_FREQUENCY_FRACTION = 0.2
"""Highest square or sine frequency a time step ``h`` represents, as a fraction of its
Nyquist limit ``1 / (2 h)``: 0.2, ten steps per period (100 Hz at the 1 ms step)."""
MAX_ROAD_PERIOD = 1e6
"""Longest period of a square or sine road [s] (about 11.6 days; frequencies below
1e-6 Hz are refused)."""


def check_road_frequency(frequency: Any, step: float) -> float:
    """Refuse a square or sine frequency that a time step cannot represent.

    A frequency above :data:`MAX_FREQUENCY_FRACTION` of the Nyquist limit
    ``1 / (2 step)`` (fewer than ten steps per period: the wave aliases on the
    grid, and a square road's aligned step would shrink without bound), or
    with a period longer than :data:`MAX_ROAD_PERIOD`, is refused.

    Parameters
    ----------
    frequency : float
        The road's frequency [Hz].
    step : float
        The time step of the grid it is sampled on [s].

    Returns
    -------
    float
        ``frequency``, checked.

    Raises
    ------
    ValueError
        One line naming both limits that apply.

    Examples
    --------
    >>> check_road_frequency(0.3334, 1e-3)
    0.3334
    """
    frequency = require_positive("frequency", frequency, "Hz")
    step = require_positive("step", step, "s")
    highest = MAX_FREQUENCY_FRACTION / (2.0 * step)
    if frequency > highest:
        raise ValueError(
            f"frequency {frequency:g} Hz is above {highest:g} Hz, the most a time step of "
            f"{step:g} s represents ({MAX_FREQUENCY_FRACTION:g} of its Nyquist limit "
            f"1/(2 h) = {1.0 / (2.0 * step):g} Hz, {2.0 / MAX_FREQUENCY_FRACTION:g} "
            "steps per period at least); lower it or the step dt")
    if frequency < 1.0 / MAX_ROAD_PERIOD:
        raise ValueError(f"frequency {frequency:g} Hz is below {1.0 / MAX_ROAD_PERIOD:g} Hz "
                         f"(a period longer than {MAX_ROAD_PERIOD:g} s)")
    return frequency


_SWITCH_TOL = 1e-6
"""A switch closer than this fraction of the grid step to a grid point is
taken at that grid point (the new value applies at the switch instant)."""

_LEFT = (0, 2)
_RIGHT = (1, 3)
_SIDES = ("both", "left", "right")


def _delay(wheelbase: Any, speed: Any) -> tuple[float, dict[str, float | None]]:
    """Rear-wheel delay [s] from an optional wheelbase [m] and speed [m/s]."""
    if (wheelbase is None) != (speed is None):
        raise ValueError("wheelbase and speed must be given together (both or neither), got "
                         f"wheelbase={format_value(wheelbase)}, speed={format_value(speed)}")
    if wheelbase is None:
        return 0.0, {"wheelbase": None, "speed": None}
    wheelbase = require_non_negative("wheelbase", wheelbase, "m")
    speed = require_positive("speed", speed, "m/s")
    return wheelbase / speed, {"wheelbase": wheelbase, "speed": speed}


def _assemble(t: np.ndarray, front: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]],
              delay: float, side: str = "both") -> tuple[np.ndarray, np.ndarray]:
    """Heights and rates (N, 4) from a front-axle profile ``front(t)``."""
    h_front, r_front = front(t)
    if delay > 0.0:
        h_rear, r_rear = front(t - delay)
    else:
        h_rear, r_rear = h_front, r_front
    height = np.column_stack([h_front, h_front, h_rear, h_rear])
    rate = np.column_stack([r_front, r_front, r_rear, r_rear])
    if side != "both":
        off = _RIGHT if side == "left" else _LEFT
        height[:, off] = 0.0
        rate[:, off] = 0.0
    return height, rate


# --------------------------------------------------------------------------
# deterministic profiles
# --------------------------------------------------------------------------
def square_road(t: Any, amplitude: float = TRAINING_AMPLITUDE,
                frequency: float = TRAINING_FREQUENCY, *,
                wheelbase: float | None = None, speed: float | None = None) -> RoadProfile:
    r"""Periodic square wave, the paper's training road (docs/roads.md, square wave).

    .. math::

        u_r(t) = \begin{cases} 0 & t < 0 \\
                 +A & \lfloor 2 f t \rfloor \text{ even} \\
                 -A & \lfloor 2 f t \rfloor \text{ odd} \end{cases}

    i.e. ``+A`` on ``[0, T/2)``, ``-A`` on ``[T/2, T)``, periodic with
    ``T = 1/f``.  The vehicle rests at 0 before ``t = 0``, so the first jump
    is ``A`` and the later ones ``2 A``.

    Parameters
    ----------
    t : array_like, shape (N,)
        Uniform time grid [s].
    amplitude : float
        Half the peak-to-peak height ``A`` [m] (paper: 0.01 m). A negative
        value inverts the wave.
    frequency : float
        Frequency ``f`` [Hz] (paper: 0.3334 Hz for training, 0.1 Hz in the
        robustness sweep).
    wheelbase, speed : float, optional
        Wheelbase [m] and forward speed [m/s]. Given together, the rear wheels
        see the front profile delayed by ``wheelbase / speed``; by default all
        four wheels are in phase, as in the paper's training.

    Returns
    -------
    RoadProfile
        Named ``"square"``.

    Notes
    -----
    The rate is exactly zero everywhere: the Dirac impulse of the derivative
    at each jump is ignored (it would enter through the tyre damping, ``c_t``
    times the jump; ``c_t`` is only 14.6 N s/m).

    The switch index is ``floor(2 f t + tol)`` with ``tol`` a millionth of a
    grid step (in half periods): on a grid aligned with the switches, e.g.
    ``dt = T/3000``, each switch falls exactly on a grid point and the new
    value is taken at the switch instant, despite rounding in ``2 f t``.
    """
    tt, dt = check_time_grid(t)
    amplitude = require_finite("amplitude", amplitude, "m")
    frequency = check_road_frequency(frequency, dt)
    delay, extra = _delay(wheelbase, speed)
    tol = _SWITCH_TOL * 2.0 * frequency * dt

    def front(time: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        k = np.floor(2.0 * frequency * time + tol)
        h = np.where(k % 2.0 == 0.0, amplitude, -amplitude)
        h = np.where(k < 0.0, 0.0, h)
        return h, np.zeros_like(time)

    height, rate = _assemble(tt, front, delay)
    settings = {"amplitude": amplitude, "frequency": frequency, **extra}
    return RoadProfile(tt, height, rate, "square", settings)


def training_step(frequency: float = TRAINING_FREQUENCY,
                  steps_per_period: int = TRAINING_STEPS_PER_PERIOD) -> float:
    """The RK4 step [s] of square roads: a whole number of steps per period.

    Parameters
    ----------
    frequency : float
        Square-wave frequency [Hz] (default the training road's 0.3334 Hz).
    steps_per_period : int
        Steps per period (default 3000: h = 0.9998 ms).

    Returns
    -------
    float
        ``1 / (frequency steps_per_period)`` [s].
    """
    return 1.0 / frequency / steps_per_period


def aligned_step(frequency: float, step: float) -> float:
    """The time step [s] nearest to ``step`` with a whole number of steps per
    half period of a square wave, so that every switch falls on a grid point.

    Parameters
    ----------
    frequency : float
        Square-wave frequency [Hz].
    step : float
        Wanted step [s] (e.g. :data:`model.integrator.DEFAULT_STEP`).

    Returns
    -------
    float
        The aligned step [s].
    """
    half = 0.5 / frequency
    return half / max(1, round(half / step))


def training_road(periods: float = TRAINING_PERIODS, frequency: float = TRAINING_FREQUENCY,
                  amplitude: float = TRAINING_AMPLITUDE,
                  steps_per_period: int = TRAINING_STEPS_PER_PERIOD) -> RoadProfile:
    """The paper's training road: a square wave on all four wheels in phase.

    Parameters
    ----------
    periods : float
        Horizon in periods (default 3, about 9 s: a 1 cm first step and
        five 2 cm steps).
    frequency : float
        [Hz], paper: 0.3334.
    amplitude : float
        [m], paper: 0.01.
    steps_per_period : int
        RK4 steps per period; 3000 gives h = 0.9998 ms with the switches on
        grid points.

    Returns
    -------
    RoadProfile
        The square road on its time grid.
    """
    period = 1.0 / frequency
    return square_road(time_grid(periods * period, training_step(frequency, steps_per_period)),
                       amplitude=amplitude, frequency=frequency)


def sine_road(t: Any, amplitude: float = 0.01, frequency: float = 0.1, *,
              wheelbase: float | None = None, speed: float | None = None) -> RoadProfile:
    r"""Sine wave road (the paper's robustness sweep, Fig. 13a).

    .. math::

        u_r(t) = A \sin(2 \pi f t), \qquad
        u_r'(t) = 2 \pi f A \cos(2 \pi f t) \qquad (t \ge 0),

    and zero for ``t < 0`` (the vehicle rests on a flat road before).

    Parameters
    ----------
    t : array_like, shape (N,)
        Uniform time grid [s].
    amplitude : float
        Amplitude ``A`` [m] (paper: 0.01 to 0.1 m).
    frequency : float
        Frequency ``f`` [Hz] (paper: 0.1 Hz).
    wheelbase, speed : float, optional
        Wheelbase [m] and forward speed [m/s]; given together, the rear wheels
        see the front profile delayed by ``wheelbase / speed``. Default: all
        wheels in phase.

    Returns
    -------
    RoadProfile
        Named ``"sine"``.

    Notes
    -----
    The height is continuous at ``t = 0``; the rate jumps from 0 to
    ``2 pi f A`` there.
    """
    tt, dt = check_time_grid(t)
    amplitude = require_finite("amplitude", amplitude, "m")
    frequency = check_road_frequency(frequency, dt)
    delay, extra = _delay(wheelbase, speed)
    omega = 2.0 * math.pi * frequency
    tol = _SWITCH_TOL * dt

    def front(time: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        on = time >= -tol
        h = np.where(on, amplitude * np.sin(omega * time), 0.0)
        r = np.where(on, amplitude * omega * np.cos(omega * time), 0.0)
        return h, r

    height, rate = _assemble(tt, front, delay)
    settings = {"amplitude": amplitude, "frequency": frequency, **extra}
    return RoadProfile(tt, height, rate, "sine", settings)


def step_road(t: Any, amplitude: float = 0.01, start: float = 0.5, *,
              wheelbase: float | None = None, speed: float | None = None,
              side: str = "both") -> RoadProfile:
    r"""Step of height ``A`` reached by the front wheels at ``t = start``.

    .. math::

        u_r(t) = A \ \text{for}\ t \ge t_0, \qquad 0 \ \text{before}.

    Parameters
    ----------
    t : array_like, shape (N,)
        Uniform time grid [s].
    amplitude : float
        Step height ``A`` [m]; negative for a step down.
    start : float
        Instant ``t_0`` the front wheels meet the step [s]. A grid point within
        a millionth of a step of ``t_0`` already takes the new value.
    wheelbase, speed : float, optional
        Wheelbase [m] and forward speed [m/s]; given together, the rear wheels
        meet the step ``wheelbase / speed`` later. Default: all wheels at once.
    side : {"both", "left", "right"}
        Which track has the step (left = wheels 1, 3; right = wheels 2, 4).

    Returns
    -------
    RoadProfile
        Named ``"step"``.

    Notes
    -----
    The rate is zero everywhere (the impulse at the jump is ignored, as for
    :func:`square_road`).
    """
    tt, dt = check_time_grid(t)
    amplitude = require_finite("amplitude", amplitude, "m")
    start = require_finite("start", start, "s")
    side = require_choice("side", side, _SIDES, case_sensitive=False)
    delay, extra = _delay(wheelbase, speed)
    tol = _SWITCH_TOL * dt

    def front(time: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return np.where(time >= start - tol, amplitude, 0.0), np.zeros_like(time)

    height, rate = _assemble(tt, front, delay, side)
    settings = {"amplitude": amplitude, "start": start, **extra, "side": side}
    return RoadProfile(tt, height, rate, "step", settings)


def bump_road(t: Any, amplitude: float = 0.05, length: float = 5.0, speed: float = 10.0,
              start: float = 0.5, *, wheelbase: float | None = DEFAULT_WHEELBASE,
              side: str = "both") -> RoadProfile:
    r"""Half-cosine (``1 - cos``) bump of given height and length, travelled at
    constant speed.

    With ``x = v (t - t_0)`` the distance travelled onto the bump,

    .. math::

        u_r = \frac{A}{2}\left(1 - \cos\frac{2\pi x}{L}\right), \qquad
        u_r' = \frac{\pi A v}{L} \sin\frac{2\pi x}{L}
        \qquad (0 \le x \le L),

    and zero outside. The peak ``A`` is at ``x = L/2``; the bump lasts
    ``L / v`` seconds under each wheel and its rate is continuous.

    Parameters
    ----------
    t : array_like, shape (N,)
        Uniform time grid [s].
    amplitude : float
        Bump height ``A`` [m]; negative for a pothole.
    length : float
        Bump length ``L`` along the road [m], positive.
    speed : float
        Forward speed ``v`` [m/s], positive.
    start : float
        Instant ``t_0`` the front wheels reach the bump [s].
    wheelbase : float or None
        Wheelbase [m]. Because the bump is a travelled obstacle and the speed
        is known, the rear wheels meet it ``wheelbase / speed`` later *by
        default* (paper's vehicle: 2.814 m). ``None`` or 0 puts all four wheels
        in phase.
    side : {"both", "left", "right"}
        Which track has the bump (left = wheels 1, 3; right = wheels 2, 4).

    Returns
    -------
    RoadProfile
        Named ``"bump"``.
    """
    tt, _ = check_time_grid(t)
    amplitude = require_finite("amplitude", amplitude, "m")
    length = require_positive("bump length", length, "m")
    speed = require_positive("speed", speed, "m/s")
    start = require_finite("start", start, "s")
    side = require_choice("side", side, _SIDES, case_sensitive=False)
    if wheelbase is None:
        delay, wb = 0.0, None
    else:
        wb = require_non_negative("wheelbase", wheelbase, "m")
        delay = wb / speed
    k = 2.0 * math.pi / length

    def front(time: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        x = speed * (time - start)
        on = (x >= 0.0) & (x <= length)
        h = np.where(on, 0.5 * amplitude * (1.0 - np.cos(k * x)), 0.0)
        r = np.where(on, 0.5 * amplitude * k * speed * np.sin(k * x), 0.0)
        return h, r

    height, rate = _assemble(tt, front, delay, side)
    settings = {"amplitude": amplitude, "length": length, "speed": speed, "start": start,
                "wheelbase": wb, "side": side}
    return RoadProfile(tt, height, rate, "bump", settings)


# --------------------------------------------------------------------------
# registry
# --------------------------------------------------------------------------
_REGISTRY: Mapping[str, Callable[..., RoadProfile]] = MappingProxyType({
    "square": square_road,
    "sine": sine_road,
    "step": step_road,
    "bump": bump_road,
    "random": iso8608_road,
})

ROAD_NAMES: tuple[str, ...] = tuple(_REGISTRY)
"""Names accepted by :func:`make_road`."""


def make_road(name: str, t: Any, **kwargs: Any) -> RoadProfile:
    """Build a road by name.

    Parameters
    ----------
    name : str
        One of :data:`ROAD_NAMES`: ``"square"`` (:func:`square_road`),
        ``"sine"`` (:func:`sine_road`), ``"step"`` (:func:`step_road`),
        ``"bump"`` (:func:`bump_road`), ``"random"`` (:func:`iso8608_road`);
        case-insensitive.
    t : array_like, shape (N,)
        Uniform time grid [s].
    **kwargs
        Keyword arguments of that generator (units as documented there).

    Returns
    -------
    RoadProfile
        ``make_road(road.name, road.t, **road.settings)`` rebuilds ``road``.

    Raises
    ------
    ValueError
        For an unknown name (the message lists the valid ones) or a keyword
        the generator does not take (the message lists those it takes).
    """
    key = name.lower() if isinstance(name, str) else name
    if key not in _REGISTRY:
        raise ValueError(f"unknown road {name!r}; valid names: {', '.join(ROAD_NAMES)}")
    func = _REGISTRY[key]
    params = inspect.signature(func).parameters
    unknown = [k for k in kwargs if k not in params or k == "t"]
    if unknown:
        valid = [p for p in params if p != "t"]
        raise ValueError(f"road {key!r} does not take {', '.join(map(repr, unknown))}; "
                         f"valid keywords: {', '.join(valid)}")
    return func(t, **kwargs)
