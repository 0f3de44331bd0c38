"""What a sweep is: its roads, points, settings and the names of the sweeps.

Everything here is plain, frozen, hashable and picklable data, so that a
specification can be hashed for the cache (:mod:`analysis.sweeps.cache`) and
shipped to a Dask worker (:mod:`analysis.sweeps.distributed`). Definitions
and ranges: ``docs/sweeps.md``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Iterable, Mapping

from model.parameters import UNCERTAINTY_RANGE, Parameters
from model.roads.iso8608 import ISO8608_GD_N0
from model.roads.profiles import TRAINING_PERIODS, check_road_frequency, make_road
from model.roads.profile import RoadProfile, time_grid
from model.workbench.validation import (format_value, require_choice, require_int,
                                        require_non_negative, require_positive, require_range)

__all__ = [
    "SIGNALS",
    "POINT5_SIGNALS",
    "FIG13_SWEEPS",
    "UNCERTAINTY_SWEEPS",
    "CAPACITY_SWEEPS",
    "MONTE_CARLO",
    "SWEEP_NAMES",
    "SWEEP_GROUPS",
    "DISTRIBUTIONS",
    "QUICK",
    "UNCERTAIN_PARAMETERS",
    "RoadSpec",
    "SweepPoint",
    "SweepSpec",
    "SweepSettings",
    "check_point5",
    "select_sweeps",
    "parameter_overrides",
]

SIGNALS = ("z_s1", "z_s2", "z_s3", "z_s4", "z_s5", "z_us5")
"""Signals integrated in every run: the four corners, the body point under
the seat and the seat [m]."""

POINT5_SIGNALS = {"seat": "z_us5", "body": "z_s5"}
"""Readings of eq. (20)'s fifth point: the seat (default) or the body under it."""

FIG13_SWEEPS = ("fig13a", "fig13b", "fig13c", "fig13d")
UNCERTAINTY_SWEEPS = ("spring", "damper", "actuator", "friction")
MONTE_CARLO = "montecarlo"
CAPACITY_SWEEPS = ("valve", "supply")
"""Valve capacity: the valve limit ``x_v_max`` and the supply pressure ``P_s`` along a
range, on the Fig. 13b square road at :attr:`SweepSettings.capacity_amplitude`."""
SWEEP_NAMES = FIG13_SWEEPS + UNCERTAINTY_SWEEPS + (MONTE_CARLO,) + CAPACITY_SWEEPS
"""Every sweep :func:`analysis.sweeps.define.define_sweeps` knows."""

SWEEP_GROUPS = {"all": SWEEP_NAMES, "fig13": FIG13_SWEEPS,
                "uncertainty": UNCERTAINTY_SWEEPS + (MONTE_CARLO,),
                "capacity": CAPACITY_SWEEPS}
"""Names that stand for several sweeps in :func:`select_sweeps`."""

DISTRIBUTIONS = ("uniform", "normal")
"""Distributions of the Monte Carlo draws (:class:`SweepSettings`)."""

QUICK = {"points": 3, "uncertainty_points": 3, "monte_carlo": 4, "duration": 10.0,
         "training_periods": 1.0}
"""Settings of :meth:`SweepSettings.quick` (reports, tests, ``--quick``)."""

_FACTORS = ("spring_factor", "damper_factor", "actuator_factor")
UNCERTAIN_PARAMETERS = _FACTORS + ("mu",)
"""Parameters (flat names) of the uncertainty sweeps and of the Monte Carlo draws."""
Items = tuple[tuple[str, Any], ...]


def as_items(mapping: Mapping[str, Any] | None) -> Items:
    """A mapping as a sorted tuple of (key, value) pairs (hashable, picklable).

    Parameters
    ----------
    mapping : mapping or None
        The mapping (None: empty).

    Returns
    -------
    tuple of (str, object)
    """
    return tuple(sorted((str(k), v) for k, v in (mapping or {}).items()))


def check_point5(point5: Any) -> str:
    """``point5`` if it is a reading of eq. (20)'s fifth point ("seat" or "body").

    Parameters
    ----------
    point5 : object
        The value to check.

    Returns
    -------
    str
        ``point5``.

    Raises
    ------
    ValueError
        Otherwise.
    """
    if point5 not in POINT5_SIGNALS:
        raise ValueError(f"point5 must be 'seat' (z_us5) or 'body' (z_s5), got {point5!r}")
    return point5


@dataclass(frozen=True)
class RoadSpec:
    """A road to build on a worker: generator name, grid and keywords.

    Parameters
    ----------
    name : str
        Generator name of :func:`model.roads.profiles.make_road` ("sine", "square",
        "random").
    duration : float
        Length of the run [s].
    dt : float
        Integration step [s] (the road's sample time).
    kwargs : tuple of (str, value)
        Keywords of the generator (units as documented there).
    """

    name: str
    duration: float
    dt: float
    kwargs: Items = ()

    def build(self, extra: Items = ()) -> RoadProfile:
        """The road profile, with the point's keywords ``extra`` on top.

        Profiles are immutable (read-only arrays), so the last few built in
        this process are kept and shared (a random road takes 0.3 s).

        Parameters
        ----------
        extra : tuple of (str, object)
            Keywords of the road maker that override the specification's.

        Returns
        -------
        RoadProfile
        """
        return _build_road(self, tuple(extra))

    def to_dict(self) -> dict[str, Any]:
        """JSON-able description.

        Returns
        -------
        dict
        """
        return {"name": self.name, "duration_s": self.duration, "dt_s": self.dt,
                "kwargs": dict(self.kwargs)}


@lru_cache(maxsize=8)
def _build_road(spec: RoadSpec, extra: Items) -> RoadProfile:
    kw = dict(spec.kwargs)
    kw.update(dict(extra))
    return make_road(spec.name, time_grid(spec.duration, spec.dt), **kw)


@dataclass(frozen=True)
class SweepPoint:
    """One run of a sweep.

    Parameters
    ----------
    road : tuple of (str, value)
        Road keywords of this point on top of the sweep's road (e.g. the
        amplitude [m]).
    torque_x, torque_y : float
        Constant roll and pitch torques from t = 0 [N m].
    overrides : tuple of (str, float)
        Parameter overrides (flat names) on top of the sweep's base.
    """

    road: Items = ()
    torque_x: float = 0.0
    torque_y: float = 0.0
    overrides: Items = ()


@dataclass(frozen=True)
class SweepSpec:
    """A sweep: named points that share a road generator and a time grid.

    Parameters
    ----------
    name : str
        Key (one of :data:`SWEEP_NAMES`).
    title : str
        Figure title.
    axis : str
        What varies along the sweep (x-axis label without unit).
    unit : str
        Unit of ``values``.
    values : tuple of float
        The x coordinate of each point.
    road : RoadSpec
        The road every point starts from.
    points : tuple of SweepPoint
        One per value.
    base_overrides : tuple of (str, float)
        Parameter overrides applied to every point (``--set``/``--config``).
    """

    name: str
    title: str
    axis: str
    unit: str
    values: tuple[float, ...]
    road: RoadSpec
    points: tuple[SweepPoint, ...]
    base_overrides: Items = ()

    def __post_init__(self) -> None:
        if len(self.values) != len(self.points) or not self.points:
            raise ValueError(f"sweep {self.name}: {len(self.values)} values for "
                             f"{len(self.points)} points (need the same number, at least 1)")

    @property
    def n(self) -> int:
        """Number of points."""
        return len(self.points)

    def parameters(self, index: int) -> Parameters:
        """Plant parameters of point ``index``.

        Parameters
        ----------
        index : int
            The point.

        Returns
        -------
        Parameters
            The defaults with the sweep's overrides and the point's own.
        """
        over = dict(self.base_overrides)
        over.update(dict(self.points[index].overrides))
        return Parameters().with_overrides(over)

    def to_dict(self) -> dict[str, Any]:
        """JSON-able description (the cache key is a hash of it).

        Returns
        -------
        dict
        """
        return {"name": self.name, "title": self.title, "axis": self.axis, "unit": self.unit,
                "values": list(self.values), "road": self.road.to_dict(),
                "points": [{"road": dict(p.road), "torque_x": p.torque_x,
                            "torque_y": p.torque_y, "overrides": dict(p.overrides)}
                           for p in self.points],
                "base_overrides": dict(self.base_overrides)}


@dataclass(frozen=True)
class SweepSettings:
    """Ranges, durations and roads of the sweeps.

    Parameters
    ----------
    points : int
        Points per Fig. 13 sweep (default 10).
    uncertainty_points : int
        Points per uncertainty sweep (default 11: the nominal 1.0 and
        ``mu`` = 20 N are grid points).
    monte_carlo : int
        Samples of the Monte Carlo sweep (default 50).
    seed : int
        Seed of the Monte Carlo draws (``numpy.random.default_rng``).
    distribution : {"uniform", "normal"}
        Monte Carlo draws: uniform over ``factor_range`` and ``mu_range``, or
        normal with the range's midpoint as mean and a quarter of its width as
        standard deviation, clipped to the range.
    duration : float
        Length of a Fig. 13 run [s] (default 20 s: two periods at 0.1 Hz).
    dt : float
        Step of the Fig. 13 runs [s] (default 1 ms).
    frequency : float
        Frequency of the sine and square roads of Fig. 13a/b [Hz] (within
        :func:`model.roads.profiles.check_road_frequency` for ``dt``).
    amplitude_range : (float, float)
        Road amplitude of Fig. 13a/b [m].
    torque_range : (float, float)
        Torques of Fig. 13c/d [N m].
    iso_class, speed, road_seed, fade_in
        The random road of Fig. 13c/d: ISO 8608 class, speed [m/s], seed and
        raised-cosine fade-in [s] (:func:`model.roads.iso8608.iso8608_road`).
    factor_range : (float, float)
        Range of the spring, damper and actuator factors [-].
    mu_range : (float, float)
        Range of the friction ``mu`` [N].
    training_periods : float
        Periods of the training square road in the uncertainty sweeps
        (default :data:`model.roads.profiles.TRAINING_PERIODS`).
    point5 : {"seat", "body"}
        Fifth point of eq. (20): the seat ``z_us5`` or the body ``z_s5``.
    valve_range : (float, float)
        Valve limit ``x_v_max`` of the ``valve`` sweep [m].
    supply_range : (float, float)
        Supply pressure ``P_s`` of the ``supply`` sweep [Pa] (the relief
        cracks at ``relief_crack P_s``, so it follows).
    capacity_amplitude : float
        Amplitude of the 0.1 Hz square road of the capacity sweeps [m]
        (default 0.1 m, the largest step of Fig. 13b).
    """

    points: int = 10
    uncertainty_points: int = 11
    monte_carlo: int = 50
    seed: int = 0
    distribution: str = DISTRIBUTIONS[0]
    duration: float = 20.0
    dt: float = 1e-3
    frequency: float = 0.1
    amplitude_range: tuple[float, float] = (0.01, 0.1)
    torque_range: tuple[float, float] = (1000.0, 10000.0)
    iso_class: str = "C"
    speed: float = 20.0
    road_seed: int = 0
    fade_in: float = 1.0
    factor_range: tuple[float, float] = UNCERTAINTY_RANGE
    mu_range: tuple[float, float] = (0.0, 200.0)
    training_periods: float = TRAINING_PERIODS
    point5: str = "seat"
    valve_range: tuple[float, float] = (1e-3, 1e-2)
    supply_range: tuple[float, float] = (5e6, 3e7)
    capacity_amplitude: float = 0.1

    def __post_init__(self) -> None:
        require_int("points", self.points, 1)
        require_int("uncertainty_points", self.uncertainty_points, 1)
        require_int("monte_carlo", self.monte_carlo, 0)
        require_int("seed", self.seed, 0)
        require_int("road_seed", self.road_seed, 0)
        if not isinstance(self.iso_class, str) or self.iso_class.upper() not in ISO8608_GD_N0:
            raise ValueError(f"iso_class must be one of {', '.join(ISO8608_GD_N0)}, got "
                             f"{format_value(self.iso_class)}")
        require_choice("distribution", self.distribution, DISTRIBUTIONS)
        check_point5(self.point5)
        for name, unit in (("duration", "s"), ("dt", "s"), ("frequency", "Hz"),
                           ("speed", "m/s"), ("training_periods", "")):
            require_positive(name, getattr(self, name), unit)
        check_road_frequency(self.frequency, self.dt)
        if self.duration < self.dt:
            raise ValueError(f"duration must be at least the step dt = {self.dt:g} s, got "
                             f"{self.duration:g} s")
        require_non_negative("fade_in", self.fade_in, "s")
        object.__setattr__(self, "amplitude_range", require_range("amplitude_range",
                                                                  self.amplitude_range, "m"))
        object.__setattr__(self, "torque_range",
                           require_range("torque_range", self.torque_range, "N m"))
        lo, hi = require_range("factor_range", self.factor_range, "-")
        if lo <= 0:
            raise ValueError(f"factor_range must be positive, got {lo:g} .. {hi:g}")
        object.__setattr__(self, "factor_range", (lo, hi))
        lo, hi = require_range("mu_range", self.mu_range, "N")
        if lo < 0:
            raise ValueError(f"mu_range must be non-negative, got {lo:g} .. {hi:g} N")
        object.__setattr__(self, "mu_range", (lo, hi))
        for name, unit in (("valve_range", "m"), ("supply_range", "Pa")):
            lo, hi = require_range(name, getattr(self, name), unit)
            if lo <= 0:
                raise ValueError(f"{name} must be positive, got {lo:g} .. {hi:g} {unit}")
            object.__setattr__(self, name, (lo, hi))
        require_positive("capacity_amplitude", self.capacity_amplitude, "m")

    @classmethod
    def quick(cls, **changes: Any) -> "SweepSettings":
        """Short runs and few points (reports and tests): :data:`QUICK` (3 points,
        10 s, 1 training period, 4 samples), then ``changes``.

        Parameters
        ----------
        **changes
            Fields of :class:`SweepSettings` set after :data:`QUICK`.

        Returns
        -------
        SweepSettings
        """
        base = dict(QUICK)
        base.update(changes)
        return cls(**base)

    def to_dict(self) -> dict[str, Any]:
        """JSON-able copy.

        Returns
        -------
        dict
        """
        return dataclasses.asdict(self)


def select_sweeps(names: str | Iterable[str]) -> tuple[str, ...]:
    """Sweep names from a comma-separated list or sequence, groups expanded.

    Parameters
    ----------
    names : str or iterable of str
        E.g. ``"fig13a,fig13b"``, ``"all"``, ``"fig13"``, ``"uncertainty"``.

    Returns
    -------
    tuple of str
        Known sweep names without repeats, in the order of :data:`SWEEP_NAMES`.

    Raises
    ------
    ValueError
        For an unknown name (the message lists the valid ones) or an empty list.
    """
    items = names.split(",") if isinstance(names, str) else list(names)
    items = [str(s).strip().lower() for s in items if str(s).strip()]
    valid = f"{', '.join(SWEEP_NAMES)} (or {', '.join(SWEEP_GROUPS)})"
    if not items:
        raise ValueError("no sweep selected; valid names: " + valid)
    chosen: set[str] = set()
    for s in items:
        if s in SWEEP_GROUPS:
            chosen.update(SWEEP_GROUPS[s])
        elif s in SWEEP_NAMES:
            chosen.add(s)
        else:
            raise ValueError(f"unknown sweep {s!r}; valid names: {valid}")
    return tuple(s for s in SWEEP_NAMES if s in chosen)


def parameter_overrides(parameters: Parameters | None) -> dict[str, float]:
    """Flat parameters of ``parameters`` that differ from the defaults.

    Parameters
    ----------
    parameters : Parameters or None
        The parameters (None: no override).

    Returns
    -------
    dict of str to float
        Flat name to value (SI units).
    """
    if parameters is None:
        return {}
    default = Parameters().to_flat()
    return {k: v for k, v in parameters.to_flat().items() if v != default[k]}
