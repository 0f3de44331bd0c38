"""The road profile container and its time grid.

A :class:`RoadProfile` holds road heights ``u_r,i`` [m] and their time
derivatives ``u_r,i'`` [m/s] under wheels 1..4 (front-left, front-right,
rear-left, rear-right; docs/roads.md, conventions) on a uniform time grid;
the simulator takes them as disturbances (docs/model.md, equations of
motion). The generators live in :mod:`model.roads` (deterministic profiles
and the registry), :mod:`model.roads.iso8608` (random road) and
:mod:`model.roads.files` (CSV files).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from model.parameters import N_WHEELS, Vehicle
from model.workbench.memory import ROAD_COLUMNS, check_memory
from model.workbench.validation import format_value, require_positive

__all__ = ["RoadProfile", "time_grid", "check_time_grid", "DEFAULT_WHEELBASE"]

DEFAULT_WHEELBASE = Vehicle().wheelbase
"""Wheelbase ``l1 + l2`` of the paper's vehicle (appendix), 2.814 m: the
default of the travelled roads (bump, random), read from
:class:`model.parameters.Vehicle`."""


def check_time_grid(t: Any, what: str = "time t") -> tuple[np.ndarray, float]:
    """Validate a uniform, strictly increasing, finite time grid.

    Parameters
    ----------
    t : array_like, shape (N,)
        Times [s], N >= 2.
    what : str
        How error messages name the grid.

    Returns
    -------
    t : ndarray, shape (N,)
        The grid as a float array.
    dt : float
        Its step [s].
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
        raise ValueError(f"{what} has {format_value(arr[i])} at index {i}")
    step = np.diff(arr)
    if np.any(step <= 0.0):
        i = int(np.flatnonzero(step <= 0.0)[0])
        raise ValueError(f"{what} must be strictly increasing: "
                         f"t[{i + 1}] = {format_value(arr[i + 1])} s "
                         f"<= t[{i}] = {format_value(arr[i])} s")
    dt = float((arr[-1] - arr[0]) / (arr.size - 1))
    tol = 1e-6 * dt + 16.0 * np.finfo(float).eps * float(np.max(np.abs(arr)))
    dev = np.abs(step - dt)
    if np.any(dev > tol):
        i = int(np.argmax(dev))
        raise ValueError(f"{what} must be uniformly spaced: step t[{i + 1}] - t[{i}] = "
                         f"{format_value(step[i])} s, expected {format_value(dt)} s")
    return arr, dt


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
        t, _ = check_time_grid(self.t, "road time t")
        n = t.size
        arrays = {}
        for label in ("height", "rate"):
            try:
                arr = np.array(getattr(self, label), dtype=float)
            except (TypeError, ValueError):
                raise ValueError(f"road {label} must be a numeric array of shape ({n}, 4)") from None
            if arr.shape != (n, N_WHEELS):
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

    Raises
    ------
    ValueError
        For a non-positive or non-finite ``duration`` or ``dt``, or a grid
        whose road would exceed the memory limit (:mod:`model.workbench.memory`).

    Examples
    --------
    >>> period = 1 / 0.3334
    >>> t = time_grid(3 * period, period / 3000)   # aligned with the switches
    >>> t.size
    9001
    """
    duration = require_positive("duration", duration, "s")
    dt = require_positive("time step dt", dt, "s")
    ratio = duration / dt
    if not np.isfinite(ratio):
        raise ValueError(f"duration {duration:g} s at time step dt {dt:g} s is too many steps")
    n_steps = round(ratio)
    if n_steps < 1:
        raise ValueError(f"duration must be at least one time step dt = {dt} s, got {duration} s")
    check_memory("the road", n_steps + 1, ROAD_COLUMNS,
                 f"duration {duration:g} s at time step dt {dt:g} s; shorten the duration or "
                 "enlarge the step")
    return np.arange(n_steps + 1, dtype=float) * dt
