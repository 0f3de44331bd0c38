"""Road profiles under the four wheels: training square wave, sine, step, bump,
ISO 8608 random road and profiles read from CSV files.

Every generator returns a :class:`RoadProfile`: road heights ``u_r,i`` [m] and
their time derivatives ``u_r,i'`` [m/s] under wheels 1..4 (front-left,
front-right, rear-left, rear-right; SPEC section 1) on a uniform time grid.
The simulator takes the heights and rates as disturbances (SPEC section 2).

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

import csv
import inspect
import json
import math
import numbers
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any, Callable, Mapping, Sequence

import numpy as np

__all__ = [
    "RoadProfile",
    "time_grid",
    "square_road",
    "sine_road",
    "step_road",
    "bump_road",
    "iso8608_road",
    "iso8608_psd",
    "load_road_csv",
    "save_road_csv",
    "make_road",
    "ROAD_NAMES",
    "ISO8608_GD_N0",
    "ISO8608_N0",
    "ISO8608_BAND",
    "DEFAULT_WHEELBASE",
    "TRAINING_FREQUENCY",
    "TRAINING_AMPLITUDE",
    "TRAINING_STEPS_PER_PERIOD",
    "TRAINING_PERIODS",
    "training_road",
    "training_step",
]

DEFAULT_WHEELBASE = 1.011 + 1.803
"""Wheelbase ``l1 + l2`` of the paper's vehicle (appendix) [m]; equals
``model.parameters.Vehicle().wheelbase`` (a test checks it)."""

ISO8608_N0 = 0.1
"""Reference spatial frequency ``n0`` of ISO 8608 [cycle/m]."""

ISO8608_BAND = (0.011, 2.83)
"""Default spatial-frequency band of the synthesised random road [cycle/m]."""

ISO8608_GD_N0: Mapping[str, float] = MappingProxyType(
    {c: 16e-6 * 4.0**i for i, c in enumerate("ABCDEFGH")}
)
"""Geometric-mean displacement PSD ``G_d(n0)`` of ISO 8608 classes A..H
[m^3] (16e-6 m^3 for A, times 4 per class; *not* the class upper bounds)."""

TRAINING_FREQUENCY = 0.3334
"""Frequency of the paper's training square road [Hz]."""
TRAINING_AMPLITUDE = 0.01
"""Amplitude of the paper's training square road [m] (steps of 1 cm, then 2 cm)."""
TRAINING_STEPS_PER_PERIOD = 3000
"""RK4 steps per period of the training road: h = 0.9998 ms with the switches on grid
points (the integrator study in docs/model.md)."""
TRAINING_PERIODS = 3.0
"""Default training horizon in periods (about 9 s: a 1 cm first step and five 2 cm steps)."""


_SWITCH_TOL = 1e-6
"""A switch closer than this fraction of the grid step to a grid point is
taken at that grid point (the new value applies at the switch instant)."""

_N_WHEELS = 4
_LEFT = (0, 2)
_RIGHT = (1, 3)
_SIDES = ("both", "left", "right")


# --------------------------------------------------------------------------
# validation helpers
# --------------------------------------------------------------------------
def _real(name: str, value: Any, unit: str = "") -> float:
    """Return ``value`` as a finite float or raise a ValueError naming it."""
    suffix = f" {unit}" if unit else ""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} must be a real number{f' [{unit}]' if unit else ''}, "
                         f"got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value}{suffix}")
    return value


def _positive(name: str, value: Any, unit: str = "") -> float:
    value = _real(name, value, unit)
    if value <= 0.0:
        raise ValueError(f"{name} must be positive, got {value}{' ' + unit if unit else ''}")
    return value


def _non_negative(name: str, value: Any, unit: str = "") -> float:
    value = _real(name, value, unit)
    if value < 0.0:
        raise ValueError(f"{name} must be non-negative, got {value}{' ' + unit if unit else ''}")
    return value


def _int_at_least(name: str, value: Any, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
    value = int(value)
    if value < low:
        raise ValueError(f"{name} must be an integer >= {low}, got {value}")
    return value


def _choice(name: str, value: Any, options: Sequence[str]) -> str:
    if not isinstance(value, str) or value.lower() not in options:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, options))}, got {value!r}")
    return value.lower()


def _check_time(t: Any, what: str = "time t") -> tuple[np.ndarray, float]:
    """Validate a uniform, strictly increasing, finite time grid.

    Returns the grid as a float array and its step [s].
    """
    try:
        arr = np.asarray(t, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be a 1-D array of times in s, got {type(t).__name__}") from None
    if arr.ndim != 1:
        raise ValueError(f"{what} must be 1-D, got shape {arr.shape}")
    if arr.size < 2:
        raise ValueError(f"{what} must have at least 2 samples, got {arr.size}")
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"{what} has {arr[i]} at index {i}")
    step = np.diff(arr)
    if np.any(step <= 0.0):
        i = int(np.flatnonzero(step <= 0.0)[0])
        raise ValueError(f"{what} must be strictly increasing: t[{i + 1}] = {arr[i + 1]!r} s "
                         f"<= t[{i}] = {arr[i]!r} s")
    dt = float((arr[-1] - arr[0]) / (arr.size - 1))
    tol = 1e-6 * dt + 16.0 * np.finfo(float).eps * float(np.max(np.abs(arr)))
    dev = np.abs(step - dt)
    if np.any(dev > tol):
        i = int(np.argmax(dev))
        raise ValueError(f"{what} must be uniformly spaced: step t[{i + 1}] - t[{i}] = "
                         f"{step[i]!r} s, expected {dt!r} s")
    return arr, dt


def _delay(wheelbase: Any, speed: Any) -> tuple[float, dict[str, float | None]]:
    """Rear-wheel delay [s] from an optional wheelbase [m] and speed [m/s]."""
    if (wheelbase is None) != (speed is None):
        raise ValueError("wheelbase and speed must be given together (both or neither), got "
                         f"wheelbase={wheelbase!r}, speed={speed!r}")
    if wheelbase is None:
        return 0.0, {"wheelbase": None, "speed": None}
    wheelbase = _non_negative("wheelbase", wheelbase, "m")
    speed = _positive("speed", speed, "m/s")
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
# the profile container
# --------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class RoadProfile:
    """Road heights and rates at the four wheels sampled on a time grid.

    Parameters
    ----------
    t : ndarray, shape (N,)
        Time [s], strictly increasing with a uniform step, N >= 2.
    height : ndarray, shape (N, 4)
        Road height ``u_r,i`` under wheels 1..4 = FL, FR, RL, RR [m].
    rate : ndarray, shape (N, 4)
        Time derivative of the height ``u_r,i'`` [m/s].
    name : str
        Name of the generator (a key of :data:`ROAD_NAMES`, or ``"csv"``).
    settings : dict
        The keyword arguments that made the profile (JSON-serialisable), for
        result files.  Stored as a copy.

    Raises
    ------
    ValueError
        If ``t`` is not a uniform increasing finite grid, if the shapes do not
        match, if any value is NaN or infinite (the message names the array,
        the time and the wheel) or if ``settings`` is not JSON-serialisable.

    Notes
    -----
    The arrays are stored read-only; the dataclass is frozen.
    """

    t: np.ndarray
    height: np.ndarray
    rate: np.ndarray
    name: str
    settings: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        t, _ = _check_time(self.t, "road time t")
        n = t.size
        arrays = {}
        for label in ("height", "rate"):
            try:
                arr = np.array(getattr(self, label), dtype=float)
            except (TypeError, ValueError):
                raise ValueError(f"road {label} must be a numeric array of shape ({n}, 4)") from None
            if arr.shape != (n, _N_WHEELS):
                raise ValueError(f"road {label} must have shape (N, 4) = ({n}, 4), got {arr.shape}")
            bad = np.argwhere(~np.isfinite(arr))
            if bad.size:
                k, w = (int(v) for v in bad[0])
                kind = "NaN" if np.isnan(arr[k, w]) else "inf"
                raise ValueError(f"road {label} has {kind} at t = {t[k]:.6g} s, wheel {w + 1}")
            arr.setflags(write=False)
            arrays[label] = arr
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"road name must be a non-empty string, got {self.name!r}")
        try:
            settings = json.loads(json.dumps(dict(self.settings), allow_nan=False))
        except (TypeError, ValueError) as exc:
            raise ValueError(f"road settings must be JSON-serialisable: {exc}") from None
        t = t.copy()
        t.setflags(write=False)
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "height", arrays["height"])
        object.__setattr__(self, "rate", arrays["rate"])
        object.__setattr__(self, "settings", settings)

    @property
    def dt(self) -> float:
        """Time step of the grid [s]."""
        return float((self.t[-1] - self.t[0]) / (self.t.size - 1))

    @property
    def duration(self) -> float:
        """Time span ``t[-1] - t[0]`` [s]."""
        return float(self.t[-1] - self.t[0])

    def __repr__(self) -> str:
        return (f"RoadProfile(name={self.name!r}, n={self.t.size}, dt={self.dt:.6g} s, "
                f"t=[{self.t[0]:.6g}, {self.t[-1]:.6g}] s, settings={self.settings})")


# --------------------------------------------------------------------------
# time grid
# --------------------------------------------------------------------------
def time_grid(duration: float, dt: float) -> np.ndarray:
    """Uniform time grid from 0 over ``duration``.

    Parameters
    ----------
    duration : float
        Length of the run [s], positive, at least ``dt``.
    dt : float
        Time step [s], positive.

    Returns
    -------
    ndarray, shape (N,)
        ``t_k = k dt`` for ``k = 0 .. N-1`` with ``N = round(duration/dt) + 1``.
        The step is exactly ``dt`` (as the integrator uses it); the last point
        is the multiple of ``dt`` nearest to ``duration``.

    Examples
    --------
    >>> period = 1 / 0.3334
    >>> t = time_grid(3 * period, period / 3000)   # aligned with the switches
    >>> t.size
    9001
    """
    duration = _positive("duration", duration, "s")
    dt = _positive("time step dt", dt, "s")
    n_steps = round(duration / dt)
    if n_steps < 1:
        raise ValueError(f"duration must be at least one time step dt = {dt} s, got {duration} s")
    return np.arange(n_steps + 1, dtype=float) * dt


# --------------------------------------------------------------------------
# deterministic profiles
# --------------------------------------------------------------------------
def square_road(t: Any, amplitude: float = TRAINING_AMPLITUDE,
                frequency: float = TRAINING_FREQUENCY, *,
                wheelbase: float | None = None, speed: float | None = None) -> RoadProfile:
    r"""Periodic square wave, the paper's training road (SPEC section 6).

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
    tt, dt = _check_time(t)
    amplitude = _real("amplitude", amplitude, "m")
    frequency = _positive("frequency", frequency, "Hz")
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
    """
    return 1.0 / frequency / steps_per_period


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
    tt, dt = _check_time(t)
    amplitude = _real("amplitude", amplitude, "m")
    frequency = _positive("frequency", frequency, "Hz")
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
    tt, dt = _check_time(t)
    amplitude = _real("amplitude", amplitude, "m")
    start = _real("start", start, "s")
    side = _choice("side", side, _SIDES)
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
    tt, _ = _check_time(t)
    amplitude = _real("amplitude", amplitude, "m")
    length = _positive("bump length", length, "m")
    speed = _positive("speed", speed, "m/s")
    start = _real("start", start, "s")
    side = _choice("side", side, _SIDES)
    if wheelbase is None:
        delay, wb = 0.0, None
    else:
        wb = _non_negative("wheelbase", wheelbase, "m")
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
# ISO 8608 random road
# --------------------------------------------------------------------------
def _iso_class(iso_class: Any) -> str:
    if not isinstance(iso_class, str) or iso_class.upper() not in ISO8608_GD_N0:
        raise ValueError(f"ISO 8608 class must be one of the letters A..H (case-insensitive), "
                         f"got {iso_class!r}")
    return iso_class.upper()


def iso8608_psd(n: Any, iso_class: str = "C", waviness: float = 2.0) -> np.ndarray:
    r"""One-sided ISO 8608 displacement PSD of a road class.

    .. math:: G_d(n) = G_d(n_0) \left(\frac{n}{n_0}\right)^{-w}, \qquad n_0 = 0.1\ \text{cycle/m}

    Parameters
    ----------
    n : array_like
        Spatial frequency [cycle/m], positive.
    iso_class : str
        Class letter A..H (case-insensitive); ``G_d(n0)`` is the class's
        geometric mean, :data:`ISO8608_GD_N0`.
    waviness : float
        Exponent ``w`` [-] (ISO 8608: 2).

    Returns
    -------
    ndarray
        ``G_d(n)`` [m^3], same shape as ``n``.
    """
    gd0 = ISO8608_GD_N0[_iso_class(iso_class)]
    waviness = _positive("waviness", waviness)
    n = np.asarray(n, dtype=float)
    if np.any(~np.isfinite(n)) or np.any(n <= 0.0):
        raise ValueError("spatial frequency n must be positive and finite [cycle/m]")
    return gd0 * (n / ISO8608_N0) ** (-waviness)


def _cosine_sum(t0: float, dt: float, n: int, omega: np.ndarray, coef: np.ndarray) -> np.ndarray:
    r"""``Re sum_k coef[k, m] exp(i omega_k (t0 + j dt))`` for ``j = 0..n-1``.

    Blocked evaluation: with ``j = b B + i``, ``exp(i w (t0 + j dt)) =
    exp(i w i dt) exp(i w (t0 + b B dt))``, so each block of ``B`` samples is
    one real matrix product ``[cos, -sin] @ [Re c; Im c]``; every phase is
    computed directly (no accumulated rounding), in ``O(n K)`` multiply-adds
    and ``O((B + n/B) K)`` trigonometric evaluations.
    """
    block = int(min(n, max(16, math.ceil(math.sqrt(n)))))
    phase = np.outer(np.arange(block) * dt, omega)                       # (B, K)
    inner = np.hstack([np.cos(phase), -np.sin(phase)])                   # (B, 2K)
    out = np.empty((n, coef.shape[1]))
    for first in range(0, n, block):
        rows = min(block, n - first)
        shifted = coef * np.exp(1j * omega * (t0 + first * dt))[:, None]  # (K, M)
        out[first:first + rows] = inner[:rows] @ np.vstack([shifted.real, shifted.imag])
    return out


def _fade(x: np.ndarray, length: float) -> tuple[np.ndarray, np.ndarray]:
    """Raised-cosine ramp ``w(x)`` from 0 at ``x <= 0`` to 1 at ``x >= length``
    and its derivative ``dw/dx`` [1/m]."""
    s = np.clip(x / length, 0.0, 1.0)
    w = 0.5 * (1.0 - np.cos(math.pi * s))
    dw = np.where((x > 0.0) & (x < length), 0.5 * math.pi / length * np.sin(math.pi * s), 0.0)
    return w, dw


def iso8608_road(t: Any, iso_class: str = "C", speed: float = 20.0, seed: int = 0,
                 wheelbase: float | None = DEFAULT_WHEELBASE,
                 band: Sequence[float] = ISO8608_BAND, n_waves: int = 2000, *,
                 spacing: str = "log", waviness: float = 2.0, fade_in: float = 0.0,
                 tracks: str = "independent") -> RoadProfile:
    r"""ISO 8608 random road synthesised as a sum of cosines (SPEC section 8).

    Each track is, as a function of the distance ``x`` [m] travelled by the
    front axle (``x = v t``),

    .. math::

        z(x) = \sum_{k=1}^{K} \sqrt{2\, G_d(n_k)\, \Delta n_k}\,
               \cos(2 \pi n_k x + \varphi_k),
        \qquad G_d(n) = G_d(n_0) \left(\frac{n}{n_0}\right)^{-w},

    with phases ``phi_k`` uniform on ``[0, 2 pi)``. Each cosine carries the
    power ``G_d(n_k) Delta n_k`` of its frequency bin, so the one-sided PSD of
    ``z`` is ``G_d`` over the band. At speed ``v`` the temporal frequency is
    ``f = n v``; the rate is the analytic derivative
    ``z' = -v sum_k a_k 2 pi n_k sin(2 pi n_k x + phi_k)``.

    Parameters
    ----------
    t : array_like, shape (N,)
        Uniform time grid [s].
    iso_class : str
        ISO 8608 class letter A..H (case-insensitive); ``G_d(n0)`` is the
        class's geometric mean (16e-6 m^3 for A, x4 per class).
    speed : float
        Forward speed ``v`` [m/s], positive.
    seed : int
        Seed of ``numpy.random.default_rng``: the same seed gives identical
        arrays.
    wheelbase : float or None
        Wheelbase [m]; the rear wheels see the front track of their side at
        ``x - wheelbase``, i.e. delayed by ``wheelbase / speed``. ``None`` or 0
        gives no delay.
    band : (float, float)
        Spatial-frequency band ``(n_min, n_max)`` [cycle/m], positive and
        increasing (default 0.011 to 2.83 cycle/m).
    n_waves : int
        Number ``K`` of cosines per track.
    spacing : {"log", "linear"}
        Frequency bins log-spaced (default: geometric bin edges, ``n_k`` the
        geometric mean of its bin's edges, for which ``G_d(n_k) Delta n_k`` is
        exactly the bin's integral when ``w = 2``; the road is not periodic)
        or evenly spaced (``Delta n = (n_max - n_min)/K``, midpoints; the road
        then repeats every ``1/Delta n`` metres, 709 m with the defaults, and
        its variance sits in the few lowest cosines, 11 % in the first one).
    waviness : float
        PSD exponent ``w`` [-] (ISO 8608: 2).
    fade_in : float
        Length of a raised-cosine ramp [s of travel, i.e. ``fade_in * v`` metres]
        that brings the road in from zero height at ``x = 0``, so that a vehicle
        starting at rest on a flat road sees no jump; the rate includes the
        ramp's derivative. 0 (default) disables it: the road is then defined
        for all ``x``, also behind the start.
    tracks : {"independent", "identical"}
        Left and right tracks with independent phases (default; drawn from
        the same generator, left first) or the left track on both sides.

    Returns
    -------
    RoadProfile
        Named ``"random"``.

    Warns
    -----
    RuntimeWarning
        If ``n_max v`` exceeds the Nyquist frequency ``1/(2 dt)`` of the grid
        (the sampled road is then aliased).

    Notes
    -----
    The variance of each track is ``sum_k G_d(n_k) Delta n_k``, close to
    ``G_d(n0) n0^2 (1/n_min - 1/n_max)`` for ``w = 2`` (class C: 15 mm RMS).
    """
    tt, dt = _check_time(t)
    iso_class = _iso_class(iso_class)
    speed = _positive("speed", speed, "m/s")
    seed = _int_at_least("seed", seed, 0)
    wb = None if wheelbase is None else _non_negative("wheelbase", wheelbase, "m")
    try:
        lo, hi = band
    except (TypeError, ValueError):
        raise ValueError(f"band must be a pair (n_min, n_max) in cycle/m, got {band!r}") from None
    lo = _positive("band lower limit n_min", lo, "cycle/m")
    hi = _positive("band upper limit n_max", hi, "cycle/m")
    if not lo < hi:
        raise ValueError(f"band must be increasing (n_min < n_max), got ({lo}, {hi}) cycle/m")
    n_waves = _int_at_least("n_waves", n_waves, 1)
    spacing = _choice("spacing", spacing, ("linear", "log"))
    waviness = _positive("waviness", waviness)
    fade_in = _non_negative("fade_in", fade_in, "s")
    tracks = _choice("tracks", tracks, ("independent", "identical"))
    nyquist = 0.5 / dt
    if hi * speed > nyquist:
        warnings.warn(f"road band reaches {hi * speed:.4g} Hz at {speed} m/s (n_max = {hi} "
                      f"cycle/m), above the grid's Nyquist frequency {nyquist:.4g} Hz "
                      f"(dt = {dt:.4g} s): the sampled road is aliased", RuntimeWarning,
                      stacklevel=2)

    if spacing == "linear":
        edges = np.linspace(lo, hi, n_waves + 1)
        n_k = 0.5 * (edges[:-1] + edges[1:])
    else:
        edges = np.geomspace(lo, hi, n_waves + 1)
        n_k = np.sqrt(edges[:-1] * edges[1:])
    dn = np.diff(edges)
    amp = np.sqrt(2.0 * iso8608_psd(n_k, iso_class, waviness) * dn)          # [m]

    rng = np.random.default_rng(seed)
    phases = rng.uniform(0.0, 2.0 * math.pi, size=(2, n_waves))
    if tracks == "identical":
        phases[1] = phases[0]

    omega = 2.0 * math.pi * n_k * speed                                     # [rad/s]
    delay = 0.0 if wb is None else wb / speed
    c_left = amp * np.exp(1j * phases[0])
    c_right = amp * np.exp(1j * phases[1])
    rear = np.exp(-1j * omega * delay)
    # columns: height, rate of FL, FR, RL, RR
    coef = np.column_stack([c_left, 1j * omega * c_left, c_right, 1j * omega * c_right,
                            c_left * rear, 1j * omega * c_left * rear,
                            c_right * rear, 1j * omega * c_right * rear])
    # Evaluate at the exact grid start; uniform to 1e-6 dt by _check_time.
    out = _cosine_sum(float(tt[0]), dt, tt.size, omega, coef)
    height = out[:, 0::2].copy()
    rate = out[:, 1::2].copy()

    if fade_in > 0.0:
        ramp = fade_in * speed
        for wheel in range(_N_WHEELS):
            x = speed * (tt - (delay if wheel >= 2 else 0.0))
            w, dw = _fade(x, ramp)
            rate[:, wheel] = w * rate[:, wheel] + speed * dw * height[:, wheel]
            height[:, wheel] = w * height[:, wheel]

    settings = {"iso_class": iso_class, "speed": speed, "seed": seed, "wheelbase": wb,
                "band": [lo, hi], "n_waves": n_waves, "spacing": spacing,
                "waviness": waviness, "fade_in": fade_in, "tracks": tracks}
    return RoadProfile(tt, height, rate, "random", settings)


# --------------------------------------------------------------------------
# CSV files
# --------------------------------------------------------------------------
_CSV_HEIGHTS = ("z1", "z2", "z3", "z4")
_CSV_RATES = ("dz1", "dz2", "dz3", "dz4")


def save_road_csv(road: RoadProfile, path: str | Path) -> Path:
    """Write a road to a CSV file readable by :func:`load_road_csv`.

    Columns ``t, z1..z4, dz1..dz4`` (time [s], heights [m], rates [m/s]) with
    17 significant digits, so that a round trip is exact; two ``#`` comment
    lines record the road's name and settings (JSON).

    Parameters
    ----------
    road : RoadProfile
        The road to write.
    path : str or Path
        Output file.

    Returns
    -------
    Path
        The path written.
    """
    if not isinstance(road, RoadProfile):
        raise ValueError(f"road must be a RoadProfile, got {type(road).__name__}")
    path = Path(path)
    data = np.column_stack([road.t, road.height, road.rate])
    header = (f"name: {road.name}\nsettings: {json.dumps(road.settings)}\n"
              + ",".join(("t",) + _CSV_HEIGHTS + _CSV_RATES))
    np.savetxt(path, data, delimiter=",", fmt="%.17g", header=header, comments="# ")
    # np.savetxt prefixes the column line with "# " too; rewrite it as a plain header.
    lines = path.read_text().splitlines()
    lines[2] = lines[2][2:]
    path.write_text("\n".join(lines) + "\n")
    return path


def load_road_csv(path: str | Path) -> RoadProfile:
    """Read a road from a CSV file.

    The file has a header line naming the columns ``t, z1, z2, z3, z4`` and
    optionally ``dz1..dz4`` (time [s], heights under wheels 1..4 [m], rates
    [m/s]); other columns are ignored, lines starting with ``#`` are comments.
    Without a header line the columns are taken in that order (5 or 9
    columns). Rates absent from the file are computed with ``numpy.gradient``
    (second-order central differences).

    Parameters
    ----------
    path : str or Path
        CSV file.

    Returns
    -------
    RoadProfile
        Named ``"csv"``, settings ``{"path", "rates"}`` (``rates`` is
        ``"file"`` or ``"gradient"``), plus ``source_name`` and
        ``source_settings`` if the file carries the comment lines written by
        :func:`save_road_csv`.

    Raises
    ------
    ValueError
        If the file is missing, a column is missing, a value is not a number,
        or any value is NaN or infinite (the message names the file, the
        column, the line and the time), or if the time grid is not uniform.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"road CSV file {str(path)!r} does not exist")
    meta: dict[str, Any] = {}
    rows: list[tuple[int, list[str]]] = []
    header: list[str] | None = None
    with path.open(newline="") as fh:
        for lineno, row in enumerate(csv.reader(fh), 1):
            if not row or not "".join(row).strip():
                continue
            first = row[0].strip()
            if first.startswith("#"):
                text = ",".join(row).lstrip("#").strip()
                key, _, value = text.partition(":")
                if key.strip() == "name":
                    meta["source_name"] = value.strip()
                elif key.strip() == "settings":
                    try:
                        meta["source_settings"] = json.loads(value)
                    except ValueError:
                        pass
                continue
            cells = [c.strip() for c in row]
            if header is None and not rows:
                try:
                    [float(c) for c in cells]
                except ValueError:
                    header = [c.lower() for c in cells]
                    continue
            rows.append((lineno, cells))
    if header is None:
        if rows and len(rows[0][1]) in (5, 9):
            header = ["t", *_CSV_HEIGHTS, *(_CSV_RATES if len(rows[0][1]) == 9 else ())]
        else:
            ncol = len(rows[0][1]) if rows else 0
            raise ValueError(f"road CSV {str(path)!r}: without a header line expected 5 columns "
                             f"(t, z1..z4) or 9 (t, z1..z4, dz1..dz4), got {ncol}")
    missing = [c for c in ("t",) + _CSV_HEIGHTS if c not in header]
    if missing:
        raise ValueError(f"road CSV {str(path)!r}: missing column(s) {', '.join(missing)}; "
                         f"found {', '.join(header)}")
    rate_cols = [c for c in _CSV_RATES if c in header]
    if rate_cols and len(rate_cols) != 4:
        raise ValueError(f"road CSV {str(path)!r}: give all of dz1..dz4 or none, "
                         f"found {', '.join(rate_cols)}")
    wanted = ["t", *_CSV_HEIGHTS, *rate_cols]
    index = [header.index(c) for c in wanted]
    if len(rows) < 2:
        raise ValueError(f"road CSV {str(path)!r}: needs at least 2 data lines, got {len(rows)}")
    data = np.empty((len(rows), len(wanted)))
    for r, (lineno, cells) in enumerate(rows):
        if len(cells) < len(header):
            raise ValueError(f"road CSV {str(path)!r} line {lineno}: expected {len(header)} "
                             f"columns, got {len(cells)}")
        for c, i in enumerate(index):
            try:
                data[r, c] = float(cells[i])
            except ValueError:
                raise ValueError(f"road CSV {str(path)!r} line {lineno}, column {wanted[c]}: "
                                 f"not a number: {cells[i]!r}") from None
    bad = np.argwhere(~np.isfinite(data))
    if bad.size:
        r, c = (int(v) for v in bad[0])
        at = f"t = {data[r, 0]:.6g} s, " if c > 0 and np.isfinite(data[r, 0]) else ""
        raise ValueError(f"road CSV {str(path)!r}: column {wanted[c]} has {data[r, c]} at "
                         f"{at}line {rows[r][0]}")
    t, _ = _check_time(data[:, 0], f"time column t of road CSV {str(path)!r}")
    height = data[:, 1:5]
    if rate_cols:
        rate = data[:, 5:9]
    else:
        rate = np.gradient(height, t, axis=0)
    settings = {"path": str(path), "rates": "file" if rate_cols else "gradient", **meta}
    return RoadProfile(t, height, rate, "csv", settings)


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
