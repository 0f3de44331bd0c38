r"""Robustness sweeps of the paper's section 7 (Fig. 13) and parametric uncertainty.

Every point of a sweep is one run of the nonlinear vehicle; the cost is the
paper's eq. (20) summed over the samples of the run,

.. math::

    J = \frac{1}{2} \sum_{k=0}^{N-1} \sum_{i=1}^{5} z_i(t_k)^2
      = \frac{1}{2 h} \sum_{i=1}^{5} \mathrm{ISE}_i ,
    \qquad \mathrm{ISE}_i = \sum_k h\, z_i(t_k)^2 ,

with ``z_1..z_4`` the body corners ``z_s1..z_s4`` and ``z_5`` the seat
``z_us5`` (``point5="seat"``, default) or the body point under the seat
``z_s5`` (``point5="body"``); both are integrated in every run, so the choice
costs nothing. ``J`` is in m^2 (a sum of squared metres over samples) and the
step ``h`` is fixed (1 ms in Fig. 13), so that the sums of different cases
compare. ``docs/sweeps.md`` gives every definition and the measured results.

Sweeps (names for :func:`select_sweeps`):

* ``fig13a`` / ``fig13b``: sine / square road at 0.1 Hz on all four wheels in
  phase, amplitude 0.01 to 0.1 m;
* ``fig13c`` / ``fig13d``: constant roll torque ``T_x`` / pitch torque ``T_y``,
  1 000 to 10 000 N m from t = 0, on one seeded ISO 8608 road;
* ``spring``, ``damper``, ``actuator``: the uncertainty factors of
  :class:`model.parameters.Uncertainty`, 0.7 to 1.3, and ``friction``: ``mu``,
  0 to 200 N, on the training square road (:func:`tuning.closed_loop.training_road`);
* ``montecarlo``: all four drawn at random together (seeded), the spread of J.

The points of a sweep are independent: all points of one sweep for one
contender go to one :meth:`model.batch.BatchCostRunner.run` call (threads
over the points), or, given a Dask scheduler, to the cluster
(:mod:`analysis.distributed`). Results are cached per sweep and contender in
JSON files keyed by a hash of the sweep's settings, the contender's
provenance, the package versions and the model's source. A diverged or
over-pressured run (``|P_L| > P_s``) gets ``J = inf`` and a flag; it never
stops a sweep.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import hashlib
import importlib.util
import io
import json
import math
import shlex
import sys
import time
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterable, Mapping, Sequence

import numpy as np

from model.files import atomic_write_bytes, package_versions, write_json
from model.parameters import Parameters
from model.roads import ISO8608_GD_N0, RoadProfile, make_road, time_grid

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from model.batch import BatchCostRunner
    from fuzzy.abcf import ClosedLoopSettings

    from .contenders import Contender

__all__ = [
    "SIGNALS",
    "POINT5_SIGNALS",
    "FIG13_SWEEPS",
    "UNCERTAINTY_SWEEPS",
    "MONTE_CARLO",
    "SWEEP_NAMES",
    "SWEEP_GROUPS",
    "CONTENDER_KINDS",
    "RoadSpec",
    "SweepPoint",
    "SweepSpec",
    "SweepSettings",
    "ContenderSpec",
    "SweepCosts",
    "SweepsResult",
    "select_sweeps",
    "define_sweeps",
    "contender_specs",
    "parameter_overrides",
    "evaluate_sweep",
    "run_sweeps",
    "cache_key",
    "code_fingerprint",
    "monte_carlo_stats",
    "format_summary",
    "sweep_figures",
    "plot_fig13",
    "plot_fig13_relative",
    "plot_uncertainty",
    "plot_monte_carlo",
    "write_outputs",
    "build_parser",
    "settings_from_args",
    "main",
]

SIGNALS = ("z_s1", "z_s2", "z_s3", "z_s4", "z_s5", "z_us5")
"""Signals integrated in every run: the four corners, the body point under
the seat and the seat [m]."""

POINT5_SIGNALS = {"seat": "z_us5", "body": "z_s5"}
"""Readings of eq. (20)'s fifth point: the seat (default) or the body under it."""

FIG13_SWEEPS = ("fig13a", "fig13b", "fig13c", "fig13d")
UNCERTAINTY_SWEEPS = ("spring", "damper", "actuator", "friction")
MONTE_CARLO = "montecarlo"
SWEEP_NAMES = FIG13_SWEEPS + UNCERTAINTY_SWEEPS + (MONTE_CARLO,)
"""Every sweep :func:`define_sweeps` knows."""

SWEEP_GROUPS = {"all": SWEEP_NAMES, "fig13": FIG13_SWEEPS,
                "uncertainty": UNCERTAINTY_SWEEPS + (MONTE_CARLO,)}
"""Names that stand for several sweeps in :func:`select_sweeps`."""

CONTENDER_KINDS = ("passive", "abcf", "lqr")
"""Contenders a sweep can compare (:class:`ContenderSpec`)."""

CACHE_VERSION = 1
"""Bumped whenever the meaning of a cached result changes."""

_FACTORS = ("spring_factor", "damper_factor", "actuator_factor")
_UNCERTAIN = _FACTORS + ("mu",)
_AXIS = {"spring": "spring_factor", "damper": "damper_factor",
         "actuator": "actuator_factor", "friction": "mu"}
_TRAINING_FREQUENCY = 0.3334
_TRAINING_AMPLITUDE = 0.01
_STEPS_PER_PERIOD = 3000

Items = tuple[tuple[str, Any], ...]


def _items(mapping: Mapping[str, Any] | None) -> Items:
    """A mapping as a sorted tuple of (key, value) pairs (hashable, picklable)."""
    return tuple(sorted((str(k), v) for k, v in (mapping or {}).items()))


def _real(name: str, value: Any, unit: str = "") -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} must be a number{f' [{unit}]' if unit else ''}, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {v}")
    return v


def _count(name: str, value: Any, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
        raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
    return int(value)


def _range(name: str, bounds: Sequence[float], unit: str) -> tuple[float, float]:
    try:
        lo, hi = bounds
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be two numbers (low, high) [{unit}], got {bounds!r}") from None
    lo, hi = _real(f"{name} low", lo, unit), _real(f"{name} high", hi, unit)
    if not hi > lo:
        raise ValueError(f"{name}: empty range {lo:g} .. {hi:g} {unit}: the high end must "
                         f"exceed the low end")
    return lo, hi


def _linspace(name: str, bounds: tuple[float, float], n: int) -> tuple[float, ...]:
    lo, hi = bounds
    if n < 1:
        raise ValueError(f"{name}: empty range: needs at least one point, got {n}")
    return (lo,) if n == 1 else tuple(float(v) for v in np.linspace(lo, hi, n))


# --------------------------------------------------------------------------
# what a sweep is
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class RoadSpec:
    """A road to build on a worker: generator name, grid and keywords.

    Parameters
    ----------
    name : str
        Generator name of :func:`model.roads.make_road` ("sine", "square",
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
        """
        return _build_road(self, tuple(extra))

    def to_dict(self) -> dict[str, Any]:
        """JSON-able description."""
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
        """Plant parameters of point ``index``."""
        over = dict(self.base_overrides)
        over.update(dict(self.points[index].overrides))
        return Parameters().with_overrides(over)

    def to_dict(self) -> dict[str, Any]:
        """JSON-able description (the cache key is a hash of it)."""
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
        Frequency of the sine and square roads of Fig. 13a/b [Hz].
    amplitude_range : (float, float)
        Road amplitude of Fig. 13a/b [m].
    torque_range : (float, float)
        Torques of Fig. 13c/d [N m].
    iso_class, speed, road_seed, fade_in
        The random road of Fig. 13c/d: ISO 8608 class, speed [m/s], seed and
        raised-cosine fade-in [s] (:func:`model.roads.iso8608_road`).
    factor_range : (float, float)
        Range of the spring, damper and actuator factors [-].
    mu_range : (float, float)
        Range of the friction ``mu`` [N].
    training_periods : float
        Periods of the training square road in the uncertainty sweeps.
    point5 : {"seat", "body"}
        Fifth point of eq. (20): the seat ``z_us5`` or the body ``z_s5``.
    """

    points: int = 10
    uncertainty_points: int = 11
    monte_carlo: int = 50
    seed: int = 0
    distribution: str = "uniform"
    duration: float = 20.0
    dt: float = 1e-3
    frequency: float = 0.1
    amplitude_range: tuple[float, float] = (0.01, 0.1)
    torque_range: tuple[float, float] = (1000.0, 10000.0)
    iso_class: str = "C"
    speed: float = 20.0
    road_seed: int = 0
    fade_in: float = 1.0
    factor_range: tuple[float, float] = (0.7, 1.3)
    mu_range: tuple[float, float] = (0.0, 200.0)
    training_periods: float = 3.0
    point5: str = "seat"

    def __post_init__(self) -> None:
        _count("points", self.points, 1)
        _count("uncertainty_points", self.uncertainty_points, 1)
        _count("monte_carlo samples", self.monte_carlo, 0)
        _count("seed", self.seed, 0)
        _count("road_seed", self.road_seed, 0)
        if not isinstance(self.iso_class, str) or self.iso_class.upper() not in ISO8608_GD_N0:
            raise ValueError(f"iso_class must be one of {', '.join(ISO8608_GD_N0)}, got "
                             f"{self.iso_class!r}")
        if self.distribution not in ("uniform", "normal"):
            raise ValueError(f"distribution must be 'uniform' or 'normal', got "
                             f"{self.distribution!r}")
        if self.point5 not in POINT5_SIGNALS:
            raise ValueError(f"point5 must be 'seat' (z_us5) or 'body' (z_s5), got "
                             f"{self.point5!r}")
        for name, unit in (("duration", "s"), ("dt", "s"), ("frequency", "Hz"),
                           ("speed", "m/s"), ("training_periods", "")):
            if _real(name, getattr(self, name), unit) <= 0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)} {unit}")
        if self.duration < self.dt:
            raise ValueError(f"duration {self.duration} s is shorter than the step {self.dt} s")
        if _real("fade_in", self.fade_in, "s") < 0:
            raise ValueError(f"fade_in must be non-negative, got {self.fade_in} s")
        object.__setattr__(self, "amplitude_range", _range("amplitude range",
                                                           self.amplitude_range, "m"))
        object.__setattr__(self, "torque_range", _range("torque range", self.torque_range, "N m"))
        lo, hi = _range("factor range", self.factor_range, "-")
        if lo <= 0:
            raise ValueError(f"factor range must be positive, got {lo:g} .. {hi:g}")
        object.__setattr__(self, "factor_range", (lo, hi))
        lo, hi = _range("mu range", self.mu_range, "N")
        if lo < 0:
            raise ValueError(f"mu range must be non-negative, got {lo:g} .. {hi:g} N")
        object.__setattr__(self, "mu_range", (lo, hi))

    @classmethod
    def quick(cls, **changes: Any) -> "SweepSettings":
        """Short runs and few points (reports and tests): 3 points, 10 s, 4 samples."""
        base = dict(points=3, uncertainty_points=3, monte_carlo=4, duration=10.0,
                    training_periods=1.0)
        base.update(changes)
        return cls(**base)

    def to_dict(self) -> dict[str, Any]:
        """JSON-able copy."""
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
    if not items:
        raise ValueError("no sweep selected; valid names: " + ", ".join(SWEEP_NAMES)
                         + " (or " + ", ".join(SWEEP_GROUPS) + ")")
    chosen: set[str] = set()
    for s in items:
        if s in SWEEP_GROUPS:
            chosen.update(SWEEP_GROUPS[s])
        elif s in SWEEP_NAMES:
            chosen.add(s)
        else:
            raise ValueError(f"unknown sweep {s!r}; valid names: {', '.join(SWEEP_NAMES)} "
                             f"(or {', '.join(SWEEP_GROUPS)})")
    return tuple(s for s in SWEEP_NAMES if s in chosen)


def parameter_overrides(parameters: Parameters | None) -> dict[str, float]:
    """Flat parameters of ``parameters`` that differ from the defaults."""
    if parameters is None:
        return {}
    default = Parameters().to_flat()
    return {k: v for k, v in parameters.to_flat().items() if v != default[k]}


def _training_road_spec(periods: float) -> RoadSpec:
    period = 1.0 / _TRAINING_FREQUENCY  # the same arithmetic as tuning.closed_loop.training_road
    return RoadSpec("square", periods * period, period / _STEPS_PER_PERIOD,
                    _items({"amplitude": _TRAINING_AMPLITUDE, "frequency": _TRAINING_FREQUENCY}))


def _monte_carlo_draws(s: SweepSettings) -> np.ndarray:
    """Draws (n, 4): spring, damper, actuator factor [-], mu [N]."""
    rng = np.random.default_rng(s.seed)
    out = np.empty((s.monte_carlo, 4))
    ranges = [s.factor_range] * 3 + [s.mu_range]
    for j, (lo, hi) in enumerate(ranges):
        if s.distribution == "uniform":
            out[:, j] = rng.uniform(lo, hi, s.monte_carlo)
        else:
            out[:, j] = np.clip(rng.normal(0.5 * (lo + hi), 0.25 * (hi - lo), s.monte_carlo),
                                lo, hi)
    return out


def define_sweeps(names: Sequence[str], settings: SweepSettings | None = None,
                  overrides: Mapping[str, float] | None = None) -> tuple[SweepSpec, ...]:
    """The specifications of the named sweeps.

    Parameters
    ----------
    names : sequence of str
        Sweep names (see :func:`select_sweeps`).
    settings : SweepSettings, optional
    overrides : mapping, optional
        Parameter overrides (flat names, SI units) of every point; a sweep's
        own parameter (e.g. ``spring_factor``) wins over them.

    Returns
    -------
    tuple of SweepSpec

    Raises
    ------
    ValueError
        For an unknown sweep name, an empty range or a Monte Carlo sweep
        with no sample.
    """
    s = settings or SweepSettings()
    names = select_sweeps(names)
    base = _items(overrides)
    Parameters().with_overrides(dict(base))  # validate names and values now
    fig_road = dict(duration=s.duration, dt=s.dt)
    random_road = RoadSpec("random", kwargs=_items({
        "iso_class": s.iso_class, "speed": s.speed, "seed": s.road_seed,
        "fade_in": s.fade_in}), **fig_road)
    training = _training_road_spec(s.training_periods)
    specs = []
    for name in names:
        if name in ("fig13a", "fig13b"):
            amps = _linspace(f"{name} amplitude", s.amplitude_range, s.points)
            kind = "sine" if name == "fig13a" else "square"
            road = RoadSpec(kind, kwargs=_items({"frequency": s.frequency}), **fig_road)
            specs.append(SweepSpec(
                name, f"({name[-1]}) {kind} road at {s.frequency:g} Hz: cost against amplitude",
                "road amplitude", "m", amps, road,
                tuple(SweepPoint(road=_items({"amplitude": a})) for a in amps), base))
        elif name in ("fig13c", "fig13d"):
            torques = _linspace(f"{name} torque", s.torque_range, s.points)
            roll = name == "fig13c"
            what = "roll (cornering) torque T_x" if roll else "pitch (braking) torque T_y"
            specs.append(SweepSpec(
                name, f"({name[-1]}) {what} on an ISO 8608 class {s.iso_class} road",
                what, "N m", torques, random_road,
                tuple(SweepPoint(torque_x=t if roll else 0.0, torque_y=0.0 if roll else t)
                      for t in torques), base))
        elif name in UNCERTAINTY_SWEEPS:
            par = _AXIS[name]
            rng = s.mu_range if par == "mu" else s.factor_range
            unit = "N" if par == "mu" else "-"
            vals = _linspace(f"{name} ({par})", rng, s.uncertainty_points)
            label = "friction mu" if par == "mu" else par.replace("_", " ")
            specs.append(SweepSpec(
                name, f"Uncertainty: {label} on the training square road",
                label, unit, vals, training,
                tuple(SweepPoint(overrides=((par, v),)) for v in vals), base))
        else:  # Monte Carlo
            if s.monte_carlo < 1:
                raise ValueError("montecarlo: empty range: needs at least one sample "
                                 "(--monte-carlo N with N >= 1, or leave montecarlo out of "
                                 "--sweeps)")
            draws = _monte_carlo_draws(s)
            specs.append(SweepSpec(
                MONTE_CARLO,
                f"Monte Carlo: {s.monte_carlo} {s.distribution} draws of the spring, damper "
                f"and actuator factors ({s.factor_range[0]:g}..{s.factor_range[1]:g}) and mu "
                f"({s.mu_range[0]:g}..{s.mu_range[1]:g} N), seed {s.seed}",
                "sample", "-", tuple(float(i) for i in range(s.monte_carlo)), training,
                tuple(SweepPoint(overrides=tuple(zip(_UNCERTAIN, map(float, row))))
                      for row in draws), base))
    return tuple(specs)


# --------------------------------------------------------------------------
# contenders, as picklable specifications
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class ContenderSpec:
    """What a worker needs to build a contender: plain, hashable, picklable data.

    Parameters
    ----------
    kind : {"passive", "abcf", "lqr"}
    centres : tuple of 5 tuples of 7 float, optional
        ABCF output centres [N] (controller by controller).
    closed_loop : ClosedLoopSettings, optional
        ABCF closed-loop settings (gains, inference, actuator reading).
    source : str
        Where the centres come from (shown in results, not in the cache key).
    lqr_weights : tuple of (str, float), optional
        Weights passed to :func:`analysis.lqr.design_lqr` (default: its own).
    design_overrides : tuple of (str, float)
        Parameters (flat names) the LQR is designed for.
    """

    kind: str
    centres: tuple[tuple[float, ...], ...] | None = None
    closed_loop: "ClosedLoopSettings | None" = None
    source: str = ""
    lqr_weights: Items | None = None
    design_overrides: Items = ()

    def __post_init__(self) -> None:
        if self.kind not in CONTENDER_KINDS:
            raise ValueError(f"unknown contender {self.kind!r}; valid: "
                             + ", ".join(CONTENDER_KINDS))

    @property
    def name(self) -> str:
        """Label in tables and legends."""
        return {"passive": "passive", "abcf": "ABCF", "lqr": "LQR"}[self.kind]

    def build(self) -> "Contender":
        """The :class:`analysis.contenders.Contender` (builds CasADi functions)."""
        from . import contenders
        if self.kind == "passive":
            return contenders.passive()
        if self.kind == "abcf":
            centres = None if self.centres is None else np.asarray(self.centres, float)
            return contenders.abcf(centres, self.closed_loop, self.source or "paper Table 3")
        from . import lqr as lqr_module
        params = Parameters().with_overrides(dict(self.design_overrides))
        weights = dict(self.lqr_weights) if self.lqr_weights is not None else None
        return contenders.lqr(lqr_module.design_lqr(params, weights))

    def cost_runner(self, workers: int = 2) -> "BatchCostRunner":
        """Compiled batch runner of this contender integrating :data:`SIGNALS`."""
        return self.build().cost_runner(SIGNALS, workers)

    def key_material(self) -> dict[str, Any]:
        """What identifies the contender's numbers (provenance without labels)."""
        cl = None if self.closed_loop is None else dataclasses.asdict(self.closed_loop)
        return {"kind": self.kind, "centres": self.centres, "closed_loop": cl,
                "lqr_weights": None if self.lqr_weights is None else dict(self.lqr_weights),
                "design_overrides": dict(self.design_overrides)}

    def provenance(self) -> dict[str, Any]:
        """JSON-able provenance for result files."""
        out = self.key_material()
        out["name"] = self.name
        out["source"] = self.source or {"passive": "passive plant", "abcf": "paper Table 3",
                                        "lqr": "analysis.lqr defaults"}[self.kind]
        return out


def contender_specs(kinds: Sequence[str] = CONTENDER_KINDS, abc: str | Path | None = None,
                    parameters: Parameters | None = None,
                    lqr_weights: Mapping[str, float] | None = None) -> tuple[ContenderSpec, ...]:
    """Specifications of the contenders to compare.

    Parameters
    ----------
    kinds : sequence of str
        Some of :data:`CONTENDER_KINDS`.
    abc : path, optional
        ``abc_result.json`` of ``python -m tuning.abc``; without it ABCF uses
        the paper's Table 3 centres with the default closed-loop settings.
    parameters : Parameters, optional
        Parameters the LQR is designed for (default: the paper's).
    lqr_weights : mapping, optional
        Weights of :func:`analysis.lqr.design_lqr` (default: its own).

    Raises
    ------
    ValueError
        For an unknown kind, a bad ``abc`` file, or LQR without
        :mod:`analysis.lqr`.
    """
    from fuzzy.abcf import TABLE3, ClosedLoopSettings
    kinds = [k.strip().lower() for k in (kinds.split(",") if isinstance(kinds, str) else kinds)
             if k.strip()]
    if not kinds:
        raise ValueError("no contender selected; valid: " + ", ".join(CONTENDER_KINDS))
    out = []
    for k in dict.fromkeys(kinds):
        if k == "passive":
            out.append(ContenderSpec("passive"))
        elif k == "abcf":
            if abc is None:
                centres, settings, source = TABLE3, ClosedLoopSettings(), \
                    "paper Table 3 (no --abc file given)"
            else:
                from tuning.results import load_abc_result
                if Path(abc).is_dir():
                    raise ValueError(f"--abc {abc} is a folder; expected an abc_result.json file")
                centres, settings = load_abc_result(abc)
                source = str(abc)
            out.append(ContenderSpec("abcf", tuple(map(tuple, np.asarray(centres, float).tolist())),
                                     settings, source))
        elif k == "lqr":
            if importlib.util.find_spec("analysis.lqr") is None:
                raise ValueError("the LQR contender needs analysis.lqr, which is missing; "
                                 "choose --contenders passive,abcf")
            out.append(ContenderSpec("lqr", lqr_weights=None if lqr_weights is None
                                     else _items(lqr_weights),
                                     design_overrides=_items(parameter_overrides(parameters))))
        else:
            raise ValueError(f"unknown contender {k!r}; valid: " + ", ".join(CONTENDER_KINDS))
    return tuple(out)


# --------------------------------------------------------------------------
# costs
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class SweepCosts:
    """Costs of one contender over the points of one sweep.

    Attributes
    ----------
    sweep, contender : str
    h : float
        Step of the runs [s].
    ise : ndarray, shape (n, 6)
        ``sum h s^2`` of each of :data:`SIGNALS` [m^2 s]; ``inf`` for a
        rejected run.
    peak : ndarray, shape (n, 6)
        Peak ``|s|`` [m].
    pressure_ratio : ndarray, shape (n,)
        Largest ``|P_L| / P_s`` [-] (0 for the passive vehicle).
    saturated_fraction, clamped_fraction : ndarray, shape (n,)
        Fraction of the steps with a saturated valve / a floored square root.
    diverged, overpressure : ndarray of bool, shape (n,)
    wall_time : float
        Time spent computing [s] (0 when read from the cache).
    cached : bool
        Read from the cache.
    """

    sweep: str
    contender: str
    h: float
    ise: np.ndarray
    peak: np.ndarray
    pressure_ratio: np.ndarray
    saturated_fraction: np.ndarray
    clamped_fraction: np.ndarray
    diverged: np.ndarray
    overpressure: np.ndarray
    wall_time: float = 0.0
    cached: bool = False

    @property
    def rejected(self) -> np.ndarray:
        """Diverged or over-pressured runs (their J is inf)."""
        return self.diverged | self.overpressure

    def J(self, point5: str = "seat") -> np.ndarray:
        r"""Eq. (20) summed over the samples, :math:`0.5 \sum_i ISE_i / h` [m^2]."""
        if point5 not in POINT5_SIGNALS:
            raise ValueError(f"point5 must be 'seat' or 'body', got {point5!r}")
        cols = [SIGNALS.index(n) for n in SIGNALS[:4] + (POINT5_SIGNALS[point5],)]
        J = 0.5 * self.ise[:, cols].sum(axis=1) / self.h
        return np.where(self.rejected | ~np.isfinite(J), np.inf, J)

    def to_dict(self) -> dict[str, Any]:
        """JSON-able arrays (``inf`` as the string "inf")."""
        return {"sweep": self.sweep, "contender": self.contender, "h": self.h,
                "ise": self.ise, "peak": self.peak, "pressure_ratio": self.pressure_ratio,
                "saturated_fraction": self.saturated_fraction,
                "clamped_fraction": self.clamped_fraction,
                "diverged": self.diverged.tolist(), "overpressure": self.overpressure.tolist(),
                "wall_time": self.wall_time}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], cached: bool = True) -> "SweepCosts":
        """Inverse of :meth:`to_dict`."""
        f = lambda k: np.array(data[k], dtype=float)  # noqa: E731  ("inf" -> inf)
        return cls(sweep=data["sweep"], contender=data["contender"], h=float(data["h"]),
                   ise=f("ise").reshape(-1, len(SIGNALS)),
                   peak=f("peak").reshape(-1, len(SIGNALS)),
                   pressure_ratio=f("pressure_ratio"), saturated_fraction=f("saturated_fraction"),
                   clamped_fraction=f("clamped_fraction"),
                   diverged=np.array(data["diverged"], bool),
                   overpressure=np.array(data["overpressure"], bool),
                   wall_time=float(data.get("wall_time", 0.0)), cached=cached)

    @classmethod
    def concatenate(cls, parts: Sequence["SweepCosts"]) -> "SweepCosts":
        """Join the costs of consecutive point ranges of one sweep."""
        first = parts[0]
        cat = lambda k: np.concatenate([getattr(p, k) for p in parts])  # noqa: E731
        return cls(first.sweep, first.contender, first.h, cat("ise"), cat("peak"),
                   cat("pressure_ratio"), cat("saturated_fraction"), cat("clamped_fraction"),
                   cat("diverged"), cat("overpressure"),
                   wall_time=float(sum(p.wall_time for p in parts)))


def evaluate_sweep(spec: SweepSpec, runner: "BatchCostRunner", contender: str = "",
                   indices: Sequence[int] | None = None) -> SweepCosts:
    """Run the points of a sweep (or some of them) in one batch.

    Parameters
    ----------
    spec : SweepSpec
    runner : BatchCostRunner
        Integrating :data:`SIGNALS` (:meth:`ContenderSpec.cost_runner`).
    contender : str
        Label stored in the result.
    indices : sequence of int, optional
        Points to run (default: all), in this order.

    Returns
    -------
    SweepCosts
        Rejected runs have ``ise = inf`` and a flag; nothing is raised for them.
    """
    idx = list(range(spec.n)) if indices is None else [int(i) for i in indices]
    t0 = time.perf_counter()
    roads: dict[Items, RoadProfile] = {}
    for i in idx:
        key = spec.points[i].road
        if key not in roads:
            roads[key] = spec.road.build(key)
    road_list = [roads[spec.points[i].road] for i in idx]
    params = [spec.parameters(i) for i in idx]
    tx = [spec.points[i].torque_x for i in idx]
    ty = [spec.points[i].torque_y for i in idx]
    batch = runner.run(road_list, params, None, tx, ty)
    n_samples = road_list[0].t.size
    return SweepCosts(
        sweep=spec.name, contender=contender, h=road_list[0].dt,
        ise=np.asarray(batch.ise, float), peak=np.asarray(batch.peak, float),
        pressure_ratio=np.asarray(batch.pressure_ratio, float),
        saturated_fraction=np.asarray(batch.saturated_steps, float) / n_samples,
        clamped_fraction=np.asarray(batch.clamped_steps, float) / n_samples,
        diverged=np.asarray(batch.diverged, bool), overpressure=np.asarray(batch.overpressure, bool),
        wall_time=time.perf_counter() - t0)


# --------------------------------------------------------------------------
# cache
# --------------------------------------------------------------------------
def code_fingerprint() -> str:
    """Hash of the source that shapes the numbers: ``model/``, ``fuzzy/``, the
    ABCF closed loop and the contenders (``analysis/contenders.py``, ``lqr.py``,
    ``linearize.py``)."""
    root = Path(__file__).resolve().parents[1]
    files = (sorted((root / "model").glob("*.py")) + sorted((root / "fuzzy").glob("*.py"))
             + [root / "tuning" / "closed_loop.py"]
             + [root / "analysis" / f for f in ("contenders.py", "lqr.py", "linearize.py")])
    h = hashlib.sha256()
    for f in files:
        if f.exists():
            h.update(f.relative_to(root).as_posix().encode())
            h.update(f.read_bytes())
    return h.hexdigest()[:16]


def cache_key(spec: SweepSpec, contender: ContenderSpec, versions: Mapping[str, str] | None = None,
              code: str | None = None) -> str:
    """Hash of a sweep's settings, a contender's provenance, package versions and code."""
    material = {"cache_version": CACHE_VERSION, "signals": SIGNALS, "sweep": spec.to_dict(),
                "contender": contender.key_material(),
                "versions": dict(versions if versions is not None else package_versions()),
                "code": code if code is not None else code_fingerprint()}
    text = json.dumps(material, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def _cache_path(cache_dir: Path, spec: SweepSpec, contender: ContenderSpec, key: str) -> Path:
    return cache_dir / f"{spec.name}_{contender.kind}_{key}.json"


def _load_cached(path: Path, spec: SweepSpec, key: str) -> SweepCosts | None:
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    if data.get("key") != key:
        return None
    try:
        costs = SweepCosts.from_dict(data["costs"], cached=True)
    except (KeyError, TypeError, ValueError):
        return None
    return costs if costs.ise.shape[0] == spec.n else None


# --------------------------------------------------------------------------
# running
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class SweepsResult:
    """All sweeps of a run.

    Attributes
    ----------
    specs : tuple of SweepSpec
    contenders : tuple of str
        Contender names, in legend order.
    provenance : dict
        Contender name -> :meth:`ContenderSpec.provenance`.
    costs : dict
        Sweep name -> contender name -> :class:`SweepCosts`.
    settings : dict
        :class:`SweepSettings` (when given) and how the run was made.
    versions : dict
        :func:`model.files.package_versions`.
    notes : tuple of str
        Remarks for the reader (e.g. which centres ABCF uses).
    wall_time : float
        Wall time of :func:`run_sweeps` [s].
    point5 : str
        Reading of eq. (20)'s fifth point ("seat" or "body").
    """

    specs: tuple[SweepSpec, ...]
    contenders: tuple[str, ...]
    provenance: dict
    costs: dict
    settings: dict = field(default_factory=dict)
    versions: dict = field(default_factory=dict)
    notes: tuple[str, ...] = ()
    wall_time: float = 0.0
    point5: str = "seat"

    def spec(self, name: str) -> SweepSpec:
        """The specification of a sweep."""
        for s in self.specs:
            if s.name == name:
                return s
        raise ValueError(f"no sweep {name!r} in this result; it has "
                         + ", ".join(s.name for s in self.specs))

    def J(self, sweep: str, contender: str) -> np.ndarray:
        """Cost of eq. (20) of one contender along one sweep [m^2] (inf: rejected)."""
        return self.costs[sweep][contender].J(self.point5)

    def to_dict(self) -> dict[str, Any]:
        """Everything in ``sweeps.json``."""
        sweeps = {}
        for s in self.specs:
            entry = s.to_dict()
            entry["J"] = {c: self.J(s.name, c) for c in self.costs[s.name]}
            entry["J_body_point5"] = {c: k.J("body") for c, k in self.costs[s.name].items()}
            entry["J_seat_point5"] = {c: k.J("seat") for c, k in self.costs[s.name].items()}
            entry["rejected"] = {c: k.rejected.tolist() for c, k in self.costs[s.name].items()}
            entry["runs"] = {c: k.to_dict() for c, k in self.costs[s.name].items()}
            entry["cached"] = {c: k.cached for c, k in self.costs[s.name].items()}
            sweeps[s.name] = entry
        out = {"cost": "J = 0.5 * sum over samples of sum_i z_i^2 (eq. 20), z = z_s1..z_s4 and "
                       f"{POINT5_SIGNALS[self.point5]}; J = 0.5 * ISE / h [m^2]",
               "point5": self.point5, "signals": list(SIGNALS), "contenders": list(self.contenders),
               "provenance": self.provenance, "settings": self.settings,
               "versions": self.versions, "notes": list(self.notes),
               "wall_time_s": self.wall_time, "sweeps": sweeps}
        if any(s.name == MONTE_CARLO for s in self.specs):
            out["monte_carlo"] = monte_carlo_stats(self)
        return out


def run_sweeps(specs: Sequence[SweepSpec], contenders: Sequence[ContenderSpec], *,
               cache_dir: str | Path | None = None, use_cache: bool = True, workers: int = 2,
               scheduler: Any = None, progress: bool = False, point5: str = "seat",
               settings: SweepSettings | None = None, notes: Sequence[str] = ()) -> SweepsResult:
    """Evaluate sweeps for contenders, reading and writing the cache.

    Parameters
    ----------
    specs : sequence of SweepSpec
        From :func:`define_sweeps`.
    contenders : sequence of ContenderSpec
        From :func:`contender_specs`.
    cache_dir : path, optional
        Folder of cached results (none: no cache).
    use_cache : bool
        Read cached results (``False``: recompute; new results are still written).
    workers : int
        Threads of one batch (:class:`model.batch.BatchCostRunner`), on this
        machine or on each Dask worker.
    scheduler : str or distributed.Client, optional
        Address of a Dask scheduler (or a client): run the points there
        (:func:`analysis.distributed.evaluate_on_cluster`).
    progress : bool
        Show a tqdm bar of the points.
    point5 : {"seat", "body"}
    settings : SweepSettings, optional
        Recorded in the result.
    notes : sequence of str
        Recorded in the result.

    Returns
    -------
    SweepsResult
    """
    if point5 not in POINT5_SIGNALS:
        raise ValueError(f"point5 must be 'seat' or 'body', got {point5!r}")
    if not specs:
        raise ValueError("no sweep to run")
    if not contenders:
        raise ValueError("no contender to compare")
    _count("workers", workers, 1)
    t0 = time.perf_counter()
    versions, code = package_versions(), code_fingerprint()
    cache = Path(cache_dir) if cache_dir is not None else None
    costs: dict[str, dict[str, SweepCosts]] = {s.name: {} for s in specs}
    pending: list[tuple[SweepSpec, ContenderSpec, str]] = []
    for c in contenders:
        for s in specs:
            key = cache_key(s, c, versions, code)
            hit = _load_cached(_cache_path(cache, s, c, key), s, key) if (
                cache is not None and use_cache) else None
            if hit is not None:
                costs[s.name][c.name] = hit
            else:
                pending.append((s, c, key))
    if pending:
        from tqdm.auto import tqdm
        bar = tqdm(total=sum(s.n for s, _, _ in pending), unit="run", desc="sweeps",
                   disable=not progress, file=sys.stderr)
        try:
            if scheduler is not None:
                from .distributed import evaluate_on_cluster
                done = evaluate_on_cluster([(s, c) for s, c, _ in pending], scheduler,
                                           workers=workers, progress=bar.update)
            else:
                done = _evaluate_locally([(s, c) for s, c, _ in pending], workers, bar)
        finally:
            bar.close()
        for (s, c, key), result in zip(pending, done):
            costs[s.name][c.name] = result
            if cache is not None:
                write_json(_cache_path(cache, s, c, key),
                           {"key": key, "sweep": s.to_dict(), "contender": c.provenance(),
                            "versions": versions, "code": code, "costs": result.to_dict()})
    names = tuple(c.name for c in contenders)
    costs = {s: {n: costs[s][n] for n in names} for s in costs}
    return SweepsResult(
        specs=tuple(specs), contenders=names,
        provenance={c.name: c.provenance() for c in contenders}, costs=costs,
        settings={**(settings.to_dict() if settings else {}), "workers": workers,
                  "scheduler": None if scheduler is None else str(scheduler),
                  "cache": None if cache is None else str(cache), "code": code},
        versions=versions, notes=tuple(notes), wall_time=time.perf_counter() - t0,
        point5=point5)


def _evaluate_locally(tasks: Sequence[tuple[SweepSpec, ContenderSpec]], workers: int,
                      bar: Any) -> list[SweepCosts]:
    """Evaluate tasks on this machine, one compiled runner per contender."""
    runners: dict[ContenderSpec, Any] = {}
    out = []
    for s, c in tasks:
        if c not in runners:
            runners[c] = c.cost_runner(workers)
        out.append(evaluate_sweep(s, runners[c], c.name))
        bar.update(s.n)
    return out


# --------------------------------------------------------------------------
# statistics and text
# --------------------------------------------------------------------------
_PERCENTILES = (5, 25, 50, 75, 95)


def _stats(x: np.ndarray) -> dict[str, float]:
    x = x[np.isfinite(x)]
    if x.size == 0:
        return {"n": 0}
    out = {"n": int(x.size), "mean": float(np.mean(x)),
           "std": float(np.std(x, ddof=1)) if x.size > 1 else 0.0,
           "min": float(np.min(x)), "max": float(np.max(x))}
    out.update({f"p{p}": float(np.percentile(x, p)) for p in _PERCENTILES})
    return out


def monte_carlo_stats(result: SweepsResult, sweep: str = MONTE_CARLO) -> dict[str, Any]:
    """Spread of J over the Monte Carlo samples, per contender.

    Returns
    -------
    dict
        Contender -> ``{"J": stats, "rejected": count, "ratio_to_passive":
        stats, "beats_passive": fraction}``; stats have ``n``, ``mean``,
        ``std`` (ddof 1), ``min``, ``max`` and ``p5..p95`` over the finite
        values [m^2 for J, - for ratios]. The ratios pair each sample with the
        passive vehicle on the same draw.
    """
    costs = result.costs[sweep]
    out: dict[str, Any] = {}
    passive = result.J(sweep, "passive") if "passive" in costs else None
    for name in costs:
        J = result.J(sweep, name)
        entry: dict[str, Any] = {"J": _stats(J), "rejected": int(costs[name].rejected.sum())}
        if passive is not None and name != "passive":
            ratio = J / passive
            entry["ratio_to_passive"] = _stats(ratio)
            entry["beats_passive"] = float(np.mean(ratio < 1.0))
        out[name] = entry
    return out


def _fmt(v: float) -> str:
    return "rejected" if not np.isfinite(v) else f"{v:.4g}"


def format_summary(result: SweepsResult) -> str:
    """Plain-text tables: J per sweep point and contender, ratios to passive."""
    lines = [f"Cost J = 0.5 sum_k sum_i z_i^2 [m^2] (eq. 20 per sample; point 5 = "
             f"{POINT5_SIGNALS[result.point5]}); 'rejected' = diverged or |P_L| > P_s"]
    names = result.contenders
    for s in result.specs:
        if s.name == MONTE_CARLO:
            continue
        lines += ["", s.title]
        head = f"{s.axis + ' [' + s.unit + ']':>28s}" + "".join(f"{n:>12s}" for n in names)
        if "passive" in names:
            head += "".join(f"{n + '/pas':>12s}" for n in names if n != "passive")
        lines.append(head)
        Js = {n: result.J(s.name, n) for n in names}
        for i, v in enumerate(s.values):
            row = f"{v:28.4g}" + "".join(f"{_fmt(Js[n][i]):>12s}" for n in names)
            if "passive" in names:
                row += "".join(f"{_fmt(Js[n][i] / Js['passive'][i]):>12s}"
                               for n in names if n != "passive")
            lines.append(row)
    if any(s.name == MONTE_CARLO for s in result.specs):
        st = monte_carlo_stats(result)
        lines += ["", result.spec(MONTE_CARLO).title,
                  f"{'':10s}{'mean':>10s}{'std':>10s}{'p5':>10s}{'p50':>10s}{'p95':>10s}"
                  f"{'rejected':>10s}{'ratio mean':>12s}{'beats pas.':>12s}"]
        for n, e in st.items():
            j = e["J"]
            r = e.get("ratio_to_passive", {})
            lines.append(f"{n:10s}" + "".join(f"{_fmt(j.get(k, math.nan)):>10s}"
                                              for k in ("mean", "std", "p5", "p50", "p95"))
                         + f"{e['rejected']:>10d}"
                         + (f"{_fmt(r.get('mean', math.nan)):>12s}"
                            f"{100 * e['beats_passive']:>11.0f}%" if r else ""))
    return "\n".join(lines)


# --------------------------------------------------------------------------
# plots
# --------------------------------------------------------------------------
_STYLE = {"passive": dict(color="0.35", marker="o", ls="-"),
          "ABCF": dict(color="tab:red", marker="s", ls="-"),
          "LQR": dict(color="tab:blue", marker="^", ls="-")}


def _plot_sweep(ax: Any, result: SweepsResult, name: str, relative: bool = False,
                log: bool = False) -> None:
    from matplotlib.transforms import blended_transform_factory
    s = result.spec(name)
    x = np.asarray(s.values)
    base = result.J(name, "passive") if relative else None
    any_rejected = False
    for k, c in enumerate(result.contenders):
        if relative and c == "passive":
            continue
        J = result.J(name, c)
        y = J / base if relative else J
        style = _STYLE.get(c, {})
        ok = np.isfinite(y)
        ax.plot(x[ok], y[ok], label=c, ms=4, lw=1.3, **style)
        if (~ok).any():
            any_rejected = True
            trans = blended_transform_factory(ax.transData, ax.transAxes)
            ax.plot(x[~ok], np.full((~ok).sum(), 0.97 - 0.04 * k), ls="none", marker="x", ms=7,
                    color=style.get("color"), transform=trans, clip_on=False,
                    label=f"{c} rejected (|P_L| > P_s or diverged)")
    if relative:
        ax.axhline(1.0, color="0.35", lw=1, ls="--", label="passive")
    ax.set_xlabel(f"{s.axis} [{s.unit}]")
    ax.set_ylabel("J / J_passive [-]" if relative else "J [m^2]")
    ax.set_title(s.title, fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    if log:
        ax.set_yscale("log")
    elif any_rejected:
        ax.set_ylim(bottom=0)


def _grid_figure(result: SweepsResult, names: Sequence[str], title: str,
                 relative: bool = False, log: bool = False) -> "Figure":
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    names = [n for n in names if n in result.costs]
    ncol = 2 if len(names) > 1 else 1
    nrow = max(1, -(-len(names) // ncol))
    fig, axes = plt.subplots(nrow, ncol, figsize=(11, 4.0 * nrow + 0.8), squeeze=False)
    for ax, n in zip(axes.flat, names):
        _plot_sweep(ax, result, n, relative, log)
    for ax in axes.flat[len(names):]:
        ax.set_visible(False)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def plot_fig13(result: SweepsResult) -> "Figure":
    """The paper's Fig. 13 a-d: J against amplitude and torque, all contenders."""
    return _grid_figure(result, FIG13_SWEEPS,
                        "Fig. 13 analogue: cost J of eq. (20) against the disturbance")


def plot_fig13_relative(result: SweepsResult) -> "Figure":
    """Fig. 13 a-d as ratios of each active contender's J to the passive J."""
    return _grid_figure(result, FIG13_SWEEPS,
                        "Fig. 13 analogue relative to the passive vehicle", relative=True)


def plot_uncertainty(result: SweepsResult, relative: bool = False) -> "Figure":
    """J against the spring, damper and actuator factors and the friction mu
    (logarithmic J axis: the contenders differ by orders of magnitude)."""
    what = "relative to passive" if relative else "cost J (log scale)"
    return _grid_figure(result, UNCERTAINTY_SWEEPS,
                        f"Parametric uncertainty on the training square road: {what}", relative,
                        log=not relative)


def plot_monte_carlo(result: SweepsResult) -> "Figure":
    """Spread of J over the Monte Carlo draws: box plots and paired ratios."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    s = result.spec(MONTE_CARLO)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.8))
    names = list(result.contenders)
    data = [result.J(MONTE_CARLO, n) for n in names]
    a1.boxplot([d[np.isfinite(d)] for d in data], tick_labels=names, whis=(5, 95))
    for k, (n, d) in enumerate(zip(names, data), 1):
        ok = np.isfinite(d)
        jitter = np.linspace(-0.12, 0.12, max(ok.sum(), 1))[:ok.sum()]
        a1.plot(k + jitter, d[ok], ls="none", marker=".", ms=4, alpha=0.6,
                color=_STYLE.get(n, {}).get("color"), label=f"{n} ({ok.sum()} of {d.size})")
    a1.set_yscale("log")
    a1.set_ylabel("J [m^2] (log scale)")
    a1.set_xlabel("contender")
    a1.set_title("J over the draws (box: quartiles, whiskers: 5-95 %)", fontsize=9)
    a1.grid(True, alpha=0.3)
    a1.legend(fontsize=7)
    if "passive" in names:
        p = result.J(MONTE_CARLO, "passive")
        ratios = {n: result.J(MONTE_CARLO, n) / p for n in names if n != "passive"}
        ratios = {n: r[np.isfinite(r) & (r > 0)] for n, r in ratios.items()}
        every = np.concatenate([r for r in ratios.values()] + [np.array([1.0])])
        bins = np.geomspace(every.min() / 1.05, every.max() * 1.05, 30)
        for n, r in ratios.items():
            if r.size:
                a2.hist(r, bins=bins, alpha=0.6, label=f"{n} ({r.size} finite)",
                        color=_STYLE.get(n, {}).get("color"))
        a2.axvline(1.0, color="0.35", ls="--", label="passive")
        a2.set_xscale("log")
    a2.set_xlabel("J / J_passive on the same draw [-] (log scale)")
    a2.set_ylabel("number of draws [-]")
    a2.set_title("Paired ratio to the passive vehicle", fontsize=9)
    a2.grid(True, alpha=0.3)
    a2.legend(fontsize=7)
    fig.suptitle(s.title, fontsize=10)
    fig.tight_layout()
    return fig


def sweep_figures(result: SweepsResult) -> list[tuple[str, "Figure"]]:
    """(page title, figure) of every plot the result supports, in report order."""
    names = {s.name for s in result.specs}
    figs: list[tuple[str, Any]] = []
    if names & set(FIG13_SWEEPS):
        figs.append(("Fig. 13 a-d: robustness sweeps", plot_fig13(result)))
        if "passive" in result.contenders and len(result.contenders) > 1:
            figs.append(("Fig. 13 a-d relative to passive", plot_fig13_relative(result)))
    if names & set(UNCERTAINTY_SWEEPS):
        figs.append(("Parametric uncertainty sweeps", plot_uncertainty(result)))
        if "passive" in result.contenders and len(result.contenders) > 1:
            figs.append(("Parametric uncertainty relative to passive",
                         plot_uncertainty(result, relative=True)))
    if MONTE_CARLO in names:
        figs.append(("Monte Carlo over combined uncertainty", plot_monte_carlo(result)))
    return figs


# --------------------------------------------------------------------------
# files
# --------------------------------------------------------------------------
def _csv_bytes(result: SweepsResult) -> bytes:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["sweep", "axis", "unit", "index", "value", "contender", "J", "J_seat_point5",
                "J_body_point5", "rejected", "diverged", "overpressure", "pressure_ratio",
                "saturated_fraction", "torque_x", "torque_y", "amplitude", *_UNCERTAIN])
    for s in result.specs:
        for c, k in result.costs[s.name].items():
            J, Js, Jb = k.J(result.point5), k.J("seat"), k.J("body")
            for i, v in enumerate(s.values):
                flat = s.parameters(i).to_flat()
                pt = s.points[i]
                amp = dict(s.road.kwargs, **dict(pt.road)).get("amplitude", "")
                w.writerow([s.name, s.axis, s.unit, i, repr(float(v)), c, repr(float(J[i])),
                            repr(float(Js[i])), repr(float(Jb[i])), int(k.rejected[i]),
                            int(k.diverged[i]), int(k.overpressure[i]),
                            repr(float(k.pressure_ratio[i])),
                            repr(float(k.saturated_fraction[i])), pt.torque_x, pt.torque_y, amp,
                            *[repr(flat[n]) for n in _UNCERTAIN]])
    return buf.getvalue().encode()


def write_outputs(result: SweepsResult, out_dir: str | Path,
                  command: str | None = None) -> dict[str, Path]:
    """Write ``sweeps.json``, ``sweeps.csv`` and ``sweeps.pdf`` atomically.

    Parameters
    ----------
    result : SweepsResult
    out_dir : path
    command : str, optional
        Command line recorded in the JSON.

    Returns
    -------
    dict
        ``{"json": path, "csv": path, "pdf": path}``.
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.backends.backend_pdf import PdfPages
    out = Path(out_dir)
    data = result.to_dict()
    if command:
        data["command"] = command
    paths = {"json": write_json(out / "sweeps.json", data),
             "csv": atomic_write_bytes(out / "sweeps.csv", _csv_bytes(result))}
    buf = io.BytesIO()
    with PdfPages(buf, metadata={"Title": "Robustness sweeps (Fig. 13 analogue)"}) as pdf:
        for _, fig in sweep_figures(result):
            pdf.savefig(fig)
            plt.close(fig)
    paths["pdf"] = atomic_write_bytes(out / "sweeps.pdf", buf.getvalue())
    return paths


# --------------------------------------------------------------------------
# command line
# --------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m analysis.sweeps``."""
    from model.cli import add_parameter_arguments
    d = SweepSettings()
    p = argparse.ArgumentParser(
        prog="python -m analysis.sweeps",
        description="Robustness sweeps of the paper's Fig. 13 (sine and square road amplitude, "
                    "roll and pitch torque) and parametric uncertainty (spring, damper, "
                    "actuator, friction, Monte Carlo) for the passive, ABCF and LQR vehicles.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--abc", metavar="FILE",
                   help="abc_result.json of python -m tuning.abc (default: the paper's Table 3)")
    p.add_argument("--sweeps", default="all",
                   help="comma-separated: " + ", ".join(SWEEP_NAMES) + ", or "
                        + ", ".join(SWEEP_GROUPS))
    p.add_argument("--contenders", default="passive,abcf,lqr",
                   help="comma-separated: " + ", ".join(CONTENDER_KINDS))
    p.add_argument("--points", type=int, default=d.points, help="points per Fig. 13 sweep")
    p.add_argument("--uncertainty-points", type=int, default=d.uncertainty_points,
                   help="points per uncertainty sweep")
    p.add_argument("--monte-carlo", type=int, default=d.monte_carlo,
                   help="Monte Carlo samples")
    p.add_argument("--seed", type=int, default=d.seed, help="seed of the Monte Carlo draws")
    p.add_argument("--distribution", choices=("uniform", "normal"), default=d.distribution,
                   help="Monte Carlo draws (normal: mean mid-range, std a quarter of the range, "
                        "clipped)")
    p.add_argument("--duration", type=float, default=d.duration, help="Fig. 13 run length [s]")
    p.add_argument("--amplitudes", type=float, nargs=2, metavar=("LO", "HI"),
                   default=d.amplitude_range, help="road amplitudes of Fig. 13a/b [m]")
    p.add_argument("--torques", type=float, nargs=2, metavar=("LO", "HI"),
                   default=d.torque_range, help="torques of Fig. 13c/d [N m]")
    p.add_argument("--factors", type=float, nargs=2, metavar=("LO", "HI"),
                   default=d.factor_range, help="spring, damper, actuator factors [-]")
    p.add_argument("--mu", type=float, nargs=2, metavar=("LO", "HI"), default=d.mu_range,
                   help="friction mu [N]")
    p.add_argument("--iso-class", default=d.iso_class, help="ISO 8608 class of Fig. 13c/d")
    p.add_argument("--speed", type=float, default=d.speed, help="speed on the random road [m/s]")
    p.add_argument("--road-seed", type=int, default=d.road_seed, help="seed of the random road")
    p.add_argument("--point5", choices=tuple(POINT5_SIGNALS), default=d.point5,
                   help="fifth point of eq. 20: the seat z_us5 or the body under it z_s5")
    p.add_argument("--quick", action="store_true",
                   help="3 points, 10 s runs, 4 Monte Carlo samples (explicit options win)")
    p.add_argument("--out", default="reports/sweeps", help="output folder")
    p.add_argument("--cache", metavar="DIR", help="cache folder (default OUT/cache)")
    p.add_argument("--no-cache", action="store_true", help="recompute every sweep")
    p.add_argument("--workers", type=int, default=2, help="threads per batch")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="Dask scheduler address (e.g. tcp://host:8786): run there "
                        "(needs the optional extra dask[distributed])")
    p.add_argument("--quiet", action="store_true", help="no progress bar or tables")
    add_parameter_arguments(p)
    return p


def settings_from_args(args: argparse.Namespace, argv: Sequence[str]) -> SweepSettings:
    """:class:`SweepSettings` from parsed arguments (``--quick`` then explicit options)."""
    given = {a.split("=")[0] for a in argv if a.startswith("--")}
    values = dict(points=args.points, uncertainty_points=args.uncertainty_points,
                  monte_carlo=args.monte_carlo, seed=args.seed, distribution=args.distribution,
                  duration=args.duration, amplitude_range=tuple(args.amplitudes),
                  torque_range=tuple(args.torques), factor_range=tuple(args.factors),
                  mu_range=tuple(args.mu), iso_class=args.iso_class, speed=args.speed,
                  road_seed=args.road_seed, point5=args.point5)
    if not args.quick:
        return SweepSettings(**values)
    flag = {"points": "--points", "uncertainty_points": "--uncertainty-points",
            "monte_carlo": "--monte-carlo", "duration": "--duration"}
    return SweepSettings.quick(**{k: v for k, v in values.items()
                                  if k not in flag or flag[k] in given})


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m analysis.sweeps``: parse, run the sweeps, write the files."""
    from model.cli import parameters_from_args
    argv = list(sys.argv[1:] if argv is None else argv)
    args = build_parser().parse_args(argv)
    settings = settings_from_args(args, argv)
    parameters = parameters_from_args(args)
    names = select_sweeps(args.sweeps)
    specs = define_sweeps(names, settings, parameter_overrides(parameters))
    contenders = contender_specs(args.contenders, args.abc, parameters)
    notes = []
    if args.abc is None and any(c.kind == "abcf" for c in contenders):
        notes.append("no --abc file: ABCF uses the paper's Table 3 centres with the default "
                     "closed-loop settings")
        print("note: " + notes[-1], file=sys.stderr)
    out = Path(args.out)
    result = run_sweeps(specs, contenders, cache_dir=Path(args.cache) if args.cache
                        else out / "cache", use_cache=not args.no_cache, workers=args.workers,
                        scheduler=args.scheduler, progress=not args.quiet,
                        point5=settings.point5, settings=settings, notes=notes)
    command = "python -m analysis.sweeps " + shlex.join(argv)
    paths = write_outputs(result, out, command)
    if not args.quiet:
        print(format_summary(result))
    n_cached = sum(k.cached for d in result.costs.values() for k in d.values())
    n_all = sum(len(d) for d in result.costs.values())
    print(f"wall time {result.wall_time:.1f} s ({n_cached} of {n_all} sweep runs from the "
          f"cache); wrote {paths['json']}, {paths['csv'].name}, {paths['pdf'].name}")
    return 0


if __name__ == "__main__":
    # run the imported module's main, so that pickled specs (Dask) name
    # analysis.sweeps, not __main__
    from analysis.sweeps import main as _main
    from model.cli import run_main
    sys.exit(run_main(_main))
