"""The road-and-torque histories every contender of a comparison drives.

:class:`Case` holds one road (its time step is the integration step), the
roll and pitch torques on the body and the leading time left out of the
measures; :func:`square_case`, :func:`bump_case`, :func:`random_case` and
:func:`torque_case` build the cases of ``docs/comparison.md`` and
:func:`default_cases` all of them. :mod:`analysis.compare` runs them, and the composite costs of :mod:`tuning.costs` train on them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Sequence

import numpy as np

from model.roads.profiles import (TRAINING_AMPLITUDE, TRAINING_FREQUENCY, TRAINING_PERIODS,
                                  bump_road, step_road, training_road)
from model.roads.profile import RoadProfile, time_grid
from model.roads.iso8608 import iso8608_road
from model.workbench.validation import require_finite, require_positive, require_settle_time

__all__ = ["Case", "CASE_NAMES", "DEFAULT_DT", "DEFAULT_SEED", "DEFAULT_TORQUE",
           "DEFAULT_DURATIONS", "MIN_DURATION", "case_samples", "square_case", "bump_case",
           "random_case", "torque_case",
           "default_cases"]

CASE_NAMES = ("square", "bump", "iso_c", "roll_torque", "pitch_torque")
"""Names of the default cases, in the order of :func:`default_cases`."""

DEFAULT_DT = 1e-3
"""Integration step of the cases other than the square road [s] (docs/model.md)."""

DEFAULT_TORQUE = 3000.0
"""Magnitude of the roll and pitch torque steps [N m] (docs/comparison.md)."""

DEFAULT_SEED = 0
"""Seed of the random road's phases."""

MIN_DURATION = 0.1
"""Shortest simulated time of a case [s]."""

DEFAULT_DURATIONS = {"square": TRAINING_PERIODS / TRAINING_FREQUENCY, "bump": 3.0,
                     "iso_c": 10.0, "roll_torque": 5.0, "pitch_torque": 5.0}
"""Simulated time of each default case when no duration is given [s]."""

TORQUE_AXES = ("roll", "pitch")
"""Axes of :func:`torque_case`."""


@dataclass(frozen=True, eq=False)
class Case:
    """One road-and-torque history that every contender drives.

    Parameters
    ----------
    name : str
        Short identifier (CSV rows, JSON keys), e.g. ``"bump"``.
    description : str
        One line for tables and figure titles.
    road : RoadProfile
        Road under the four wheels; its time step is the integration step.
    torque_x, torque_y : float or ndarray of shape (N,)
        Roll and pitch torques [N m] on the body, per road sample.
    settle_time : float
        Leading time [s] left out of the measures (see
        :func:`model.evaluation.metrics.ride_metrics`).
    settings : dict
        How the case was made (JSON-serialisable): road and torque recipes.
    """

    name: str
    description: str
    road: RoadProfile
    torque_x: float | np.ndarray = 0.0
    torque_y: float | np.ndarray = 0.0
    settle_time: float = 0.0
    settings: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name or any(c in self.name for c in ",\n"):
            raise ValueError(f"case name must be a non-empty string without commas, "
                             f"got {self.name!r}")
        if not isinstance(self.road, RoadProfile):
            raise ValueError(f"case {self.name!r}: road must be a RoadProfile, "
                             f"got {type(self.road).__name__}")
        n = self.road.t.size
        for label in ("torque_x", "torque_y"):
            value = np.asarray(getattr(self, label), dtype=float)
            if value.ndim and value.shape != (n,):
                raise ValueError(f"case {self.name!r}: {label} must be a number or have one "
                                 f"value per road sample ({n}), got shape {value.shape}")
            if not np.all(np.isfinite(value)):
                raise ValueError(f"case {self.name!r}: {label} is not finite")
        require_settle_time(f"case {self.name!r}: settle_time", self.settle_time,
                            self.road.duration)

    def to_dict(self) -> dict[str, Any]:
        """JSON description: road, grid, torques and settle time.

        Returns
        -------
        dict
            ``name``, ``description``, ``road``, ``road_settings``, ``dt_s`` [s],
            ``duration_s`` [s], ``samples``, ``settle_time_s`` [s] and the case's settings.
        """
        return {"name": self.name, "description": self.description,
                "road": self.road.name, "road_settings": dict(self.road.settings),
                "dt_s": self.road.dt, "duration_s": self.road.duration,
                "samples": int(self.road.t.size), "settle_time_s": self.settle_time,
                **self.settings}


def case_samples(name: str, duration: float | None = None) -> int:
    """Number of time samples of a default case, known before its road is made.

    Parameters
    ----------
    name : str
        One of :data:`CASE_NAMES`.
    duration : float, optional
        Simulated time [s] (default :data:`DEFAULT_DURATIONS`).

    Returns
    -------
    int
        An upper bound of the road's samples (the square road's step is
        ``1 / (3000 f)``, the others' :data:`DEFAULT_DT`), for
        :func:`model.workbench.memory.check_memory`.
    """
    if name not in DEFAULT_DURATIONS:
        raise ValueError(f"unknown case {name!r}; valid: {', '.join(CASE_NAMES)}")
    duration = DEFAULT_DURATIONS[name] if duration is None else float(duration)
    dt = 1.0 / (3000 * TRAINING_FREQUENCY) if name == "square" else DEFAULT_DT
    return int(duration / dt) + 2


def _duration(value: float | None, default: float) -> float:
    if value is None:
        return default
    v = require_finite("duration", value, "s")
    if v < MIN_DURATION:
        raise ValueError(f"duration must be at least {MIN_DURATION:g} s, got {v} s")
    return v


def square_case(duration: float | None = None, amplitude: float = TRAINING_AMPLITUDE,
                frequency: float = TRAINING_FREQUENCY) -> Case:
    """The paper's training road (:func:`model.roads.profiles.training_road`).

    Parameters
    ----------
    duration : float, optional
        Simulated time [s] (default three periods, 9.0 s: a 1 cm first step
        and five 2 cm steps).
    amplitude : float
        Half the peak-to-peak height [m] (paper: 0.01).
    frequency : float
        [Hz] (paper: 0.3334).

    Returns
    -------
    Case
        Named ``"square"``; all four wheels in phase, step ``period/3000``
        (0.9998 ms) with the switches on grid points.
    """
    duration = _duration(duration, TRAINING_PERIODS / frequency)
    road = training_road(periods=duration * frequency, frequency=frequency, amplitude=amplitude)
    return Case("square", f"training square road, {amplitude * 100:g} cm at {frequency:g} Hz, "
                f"wheels in phase", road)


def bump_case(duration: float | None = None, amplitude: float = 0.05, length: float = 5.0,
              speed: float = 10.0, start: float = 0.5, dt: float = DEFAULT_DT) -> Case:
    """A half-cosine bump across both tracks (:func:`model.roads.profiles.bump_road`).

    Parameters
    ----------
    duration : float, optional
        Simulated time [s] (default 3.0).
    amplitude : float
        Bump height [m] (default 0.05).
    length : float
        Bump length [m] (default 5.0: 0.5 s under each wheel at 10 m/s).
    speed : float
        Forward speed [m/s] (default 10); the rear wheels meet the bump
        ``wheelbase / speed`` = 0.281 s after the front ones.
    start : float
        Time the front wheels reach the bump [s].
    dt : float
        Integration step [s].

    Returns
    -------
    Case
        Named ``"bump"``.
    """
    duration = _duration(duration, 3.0)
    road = bump_road(time_grid(duration, dt), amplitude, length, speed, start)
    return Case("bump", f"half-cosine bump {amplitude * 100:g} cm x {length:g} m at "
                f"{speed:g} m/s", road)


def random_case(duration: float | None = None, iso_class: str = "C", speed: float = 20.0,
                seed: int = DEFAULT_SEED, dt: float = DEFAULT_DT) -> Case:
    """An ISO 8608 random road (:func:`model.roads.iso8608.iso8608_road`).

    Parameters
    ----------
    duration : float, optional
        Simulated time [s] (default 10.0, 200 m at 20 m/s).
    iso_class : str
        ISO 8608 class letter (default ``"C"``, 15 mm RMS per track).
    speed : float
        Forward speed [m/s] (default 20).
    seed : int
        Seed of the road's phases; left and right tracks independent, rear
        wheels delayed by ``wheelbase / speed``.
    dt : float
        Integration step [s].

    Returns
    -------
    Case
        Named ``"iso_c"`` for class C (``"iso_<class>"`` otherwise). The road
        fades in over ``min(1, duration/4)`` s of travel (raised cosine) so
        that the vehicle, at rest on a flat road, meets no jump; the first
        ``min(2, duration/2)`` s (fade-in and the body's response to it) are
        left out of the measures.
    """
    duration = _duration(duration, 10.0)
    fade = min(1.0, duration / 4.0)
    road = iso8608_road(time_grid(duration, dt), iso_class, speed, seed, fade_in=fade)
    cls = road.settings["iso_class"]
    return Case(f"iso_{cls.lower()}", f"ISO 8608 class {cls} random road at {speed:g} m/s, "
                f"seed {seed}", road, settle_time=min(2.0, duration / 2.0))


def torque_case(axis: str, magnitude: float = DEFAULT_TORQUE, duration: float | None = None,
                start: float = 0.5, dt: float = DEFAULT_DT) -> Case:
    """A step torque on the body on a flat road (cornering or braking).

    Parameters
    ----------
    axis : {"roll", "pitch"}
        ``"roll"``: ``T_x = +magnitude`` (left side down, as in a right-hand
        turn); ``"pitch"``: ``T_y = -magnitude`` (nose down, as in braking;
        positive pitch lifts the front, docs/model.md).
    magnitude : float
        Torque [N m], positive (default 3000).
    duration : float, optional
        Simulated time [s] (default 5.0).
    start : float
        Time of the step [s]; the torque is then held to the end.
    dt : float
        Integration step [s].

    Returns
    -------
    Case
        Named ``"roll_torque"`` or ``"pitch_torque"``.
    """
    if axis not in TORQUE_AXES:
        raise ValueError(f"torque axis must be 'roll' or 'pitch', got {axis!r}")
    magnitude = require_positive("torque magnitude", magnitude, "N m")
    duration = _duration(duration, 5.0)
    t = time_grid(duration, dt)
    road = step_road(t, amplitude=0.0)  # flat road (a step of zero height)
    sign = 1.0 if axis == "roll" else -1.0
    torque = np.where(t >= start - 1e-9 * dt, sign * float(magnitude), 0.0)
    label = "T_x" if axis == "roll" else "T_y"
    what = "cornering, left side down" if axis == "roll" else "braking, nose down"
    kw = {"torque_x": torque} if axis == "roll" else {"torque_y": torque}
    return Case(f"{axis}_torque", f"{label} = {sign * magnitude:+g} N m step at {start:g} s "
                f"({what}), flat road", road, settle_time=0.0,
                settings={"torque": {"axis": label, "value_Nm": sign * float(magnitude),
                                     "start_s": start, "shape": "step, held"}}, **kw)


def default_cases(duration: float | None = None, seed: int = DEFAULT_SEED,
                  torque: float = DEFAULT_TORQUE,
                  names: Sequence[str] | None = None) -> tuple[Case, ...]:
    """The comparison cases of ``docs/comparison.md``.

    Parameters
    ----------
    duration : float, optional
        Simulated time of every case [s]; default each case's own (square
        9.0, bump 3.0, random 10.0, torques 5.0 s).
    seed : int
        Seed of the random road.
    torque : float
        Magnitude of the roll and pitch torque steps [N m].
    names : sequence of str, optional
        Subset of :data:`CASE_NAMES` (default all), in the given order.

    Returns
    -------
    tuple of Case
    """
    builders: dict[str, Callable[[], Case]] = {
        "square": lambda: square_case(duration),
        "bump": lambda: bump_case(duration),
        "iso_c": lambda: random_case(duration, seed=seed),
        "roll_torque": lambda: torque_case("roll", torque, duration),
        "pitch_torque": lambda: torque_case("pitch", torque, duration),
    }
    names = CASE_NAMES if names is None else tuple(names)
    unknown = [n for n in names if n not in builders]
    if unknown:
        raise ValueError(f"unknown case {unknown[0]!r}; valid: {', '.join(CASE_NAMES)}")
    if not names:
        raise ValueError("at least one case is needed")
    return tuple(builders[n]() for n in dict.fromkeys(names))
