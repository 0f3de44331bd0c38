"""The named sweeps built from the settings: :func:`define_sweeps` and their memory.

Each named sweep (:data:`analysis.sweeps.spec.SWEEP_NAMES`) becomes a
:class:`~analysis.sweeps.spec.SweepSpec` with its road and points; :func:`sweep_memory`
estimates what its batch needs before anything is built (:mod:`analysis.sweeps.budget`).
Definitions and ranges: ``docs/sweeps.md``.
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

from model.parameters import Parameters
from model.workbench.errors import SettingError
from model.roads.profiles import TRAINING_AMPLITUDE, TRAINING_FREQUENCY, training_step

from analysis.sweeps.budget import batch_bytes, check_memory
from analysis.sweeps.spec import (CAPACITY_SWEEPS, MONTE_CARLO, UNCERTAIN_PARAMETERS,
                                  UNCERTAINTY_SWEEPS, Items, RoadSpec, SweepPoint, SweepSettings,
                                  SweepSpec, as_items, select_sweeps)

__all__ = ["define_sweeps", "sweep_memory"]

_AXIS = {"spring": "spring_factor", "damper": "damper_factor",
         "actuator": "actuator_factor", "friction": "mu"}


def _linspace(name: str, bounds: tuple[float, float], n: int) -> tuple[float, ...]:
    lo, hi = bounds
    if n < 1:
        raise ValueError(f"{name}: empty range: needs at least one point, got {n}")
    return (lo,) if n == 1 else tuple(float(v) for v in np.linspace(lo, hi, n))


def _training_road_spec(periods: float) -> RoadSpec:
    """The training square road (:func:`model.roads.profiles.training_road`) as a RoadSpec."""
    period = 1.0 / TRAINING_FREQUENCY  # the same arithmetic as model.roads.profiles.training_road
    return RoadSpec("square", periods * period, training_step(),
                    as_items({"amplitude": TRAINING_AMPLITUDE, "frequency": TRAINING_FREQUENCY}))


def _monte_carlo_draws(s: SweepSettings) -> np.ndarray:
    """Draws (n, 4): spring, damper, actuator factor [-], mu [N]."""
    rng = np.random.default_rng(s.seed)
    out = np.empty((s.monte_carlo, len(UNCERTAIN_PARAMETERS)))
    ranges = [s.factor_range] * (len(UNCERTAIN_PARAMETERS) - 1) + [s.mu_range]
    for j, (lo, hi) in enumerate(ranges):
        if s.distribution == "uniform":
            out[:, j] = rng.uniform(lo, hi, s.monte_carlo)
        else:
            out[:, j] = np.clip(rng.normal(0.5 * (lo + hi), 0.25 * (hi - lo), s.monte_carlo),
                                lo, hi)
    return out


def _fig13_road_sweep(name: str, s: SweepSettings, base: Items) -> SweepSpec:
    """Fig. 13a (sine) or 13b (square): cost against the road amplitude."""
    amps = _linspace(f"{name} amplitude", s.amplitude_range, s.points)
    kind = "sine" if name == "fig13a" else "square"
    road = RoadSpec(kind, s.duration, s.dt, as_items({"frequency": s.frequency}))
    return SweepSpec(name, f"({name[-1]}) {kind} road at {s.frequency:g} Hz: cost against "
                     "amplitude", "road amplitude", "m", amps, road,
                     tuple(SweepPoint(road=as_items({"amplitude": a})) for a in amps), base)


def _fig13_torque_sweep(name: str, s: SweepSettings, base: Items) -> SweepSpec:
    """Fig. 13c (roll) or 13d (pitch): cost against a constant torque on the random road."""
    random_road = RoadSpec("random", s.duration, s.dt, as_items({
        "iso_class": s.iso_class, "speed": s.speed, "seed": s.road_seed,
        "fade_in": s.fade_in}))
    torques = _linspace(f"{name} torque", s.torque_range, s.points)
    roll = name == "fig13c"
    what = "roll (cornering) torque T_x" if roll else "pitch (braking) torque T_y"
    return SweepSpec(name, f"({name[-1]}) {what} on an ISO 8608 class {s.iso_class} road",
                     what, "N m", torques, random_road,
                     tuple(SweepPoint(torque_x=t if roll else 0.0, torque_y=0.0 if roll else t)
                           for t in torques), base)


def _uncertainty_sweep(name: str, s: SweepSettings, base: Items) -> SweepSpec:
    """One uncertain parameter along its range on the training road."""
    par = _AXIS[name]
    rng = s.mu_range if par == "mu" else s.factor_range
    unit = "N" if par == "mu" else "-"
    vals = _linspace(f"{name} ({par})", rng, s.uncertainty_points)
    label = "friction mu" if par == "mu" else par.replace("_", " ")
    return SweepSpec(name, f"Uncertainty: {label} on the training square road", label, unit,
                     vals, _training_road_spec(s.training_periods),
                     tuple(SweepPoint(overrides=((par, v),)) for v in vals), base)


def _monte_carlo_sweep(s: SweepSettings, base: Items) -> SweepSpec:
    """All uncertain parameters drawn together (seeded) on the training road."""
    if s.monte_carlo < 1:
        raise SettingError("montecarlo: empty range: needs at least one sample "
                           "(monte_carlo=N with N >= 1, or leave montecarlo out of names)",
                           "monte_carlo", "names")
    draws = _monte_carlo_draws(s)
    return SweepSpec(
        MONTE_CARLO,
        f"Monte Carlo: {s.monte_carlo} {s.distribution} draws of the spring, damper "
        f"and actuator factors ({s.factor_range[0]:g}..{s.factor_range[1]:g}) and mu "
        f"({s.mu_range[0]:g}..{s.mu_range[1]:g} N), seed {s.seed}",
        "sample", "-", tuple(float(i) for i in range(s.monte_carlo)),
        _training_road_spec(s.training_periods),
        tuple(SweepPoint(overrides=tuple(zip(UNCERTAIN_PARAMETERS, map(float, row))))
              for row in draws), base)


_CAPACITY = {"valve": ("x_v_max", "valve_range", "valve limit x_v_max", "m"),
             "supply": ("P_s", "supply_range", "supply pressure P_s", "Pa")}


def _capacity_sweep(name: str, s: SweepSettings, base: Items) -> SweepSpec:
    """The valve limit or the supply pressure along its range on the large square road."""
    par, attr, label, unit = _CAPACITY[name]
    vals = _linspace(f"{name} ({par})", getattr(s, attr), s.points)
    road = RoadSpec("square", s.duration, s.dt,
                    as_items({"frequency": s.frequency, "amplitude": s.capacity_amplitude}))
    return SweepSpec(name, f"Valve capacity: {label} on the {s.capacity_amplitude * 100:g} cm, "
                     f"{s.frequency:g} Hz square road", label, unit, vals, road,
                     tuple(SweepPoint(overrides=((par, v),)) for v in vals), base)


def _samples(duration: float, dt: float) -> float:
    """Samples of a run (as :func:`model.roads.profile.time_grid` makes them), as a float."""
    return float(round(duration / dt)) + 1.0


def sweep_memory(names: str | Sequence[str],
                 settings: SweepSettings | None = None) -> list[tuple[str, float]]:
    """Estimated peak memory of each named sweep's batch [bytes], computed from the
    settings alone (nothing is allocated; :mod:`analysis.sweeps.budget`).

    Parameters
    ----------
    names : str or sequence of str
        Sweep names (see :func:`select_sweeps`).
    settings : SweepSettings, optional
        Default :class:`SweepSettings`.

    Returns
    -------
    list of (str, float)
        Sweep name and its estimate [bytes].
    """
    s = settings or SweepSettings()
    fig13 = _samples(s.duration, s.dt)
    training = _training_road_spec(s.training_periods)
    train = _samples(training.duration, training.dt)
    out = []
    for name in select_sweeps(names):
        if name in ("fig13a", "fig13b"):  # one road per amplitude
            out.append((name, batch_bytes(fig13, s.points, True, True)))
        elif name in ("fig13c", "fig13d"):  # one road, one block per torque
            out.append((name, batch_bytes(fig13, s.points, False, True)))
        elif name in UNCERTAINTY_SWEEPS:
            out.append((name, batch_bytes(train, s.uncertainty_points, False, False)))
        elif name in CAPACITY_SWEEPS:  # one road, one block
            out.append((name, batch_bytes(fig13, s.points, False, False)))
        else:
            out.append((name, batch_bytes(train, s.monte_carlo, False, False)))
    return out


def define_sweeps(names: str | Sequence[str], settings: SweepSettings | None = None,
                  overrides: Mapping[str, float] | None = None,
                  memory_limit: float | None = None) -> tuple[SweepSpec, ...]:
    """The specifications of the named sweeps.

    Parameters
    ----------
    names : str or sequence of str
        Sweep names (see :func:`select_sweeps`).
    settings : SweepSettings, optional
        Ranges, durations and points (default :class:`SweepSettings`).
    overrides : mapping, optional
        Parameter overrides (flat names, SI units) of every point; a sweep's
        own parameter (e.g. ``spring_factor``) wins over them.
    memory_limit : float, optional
        Bytes a sweep's batch may need (:func:`sweep_memory`; default
        :func:`model.workbench.memory.memory_limit`, the limit of every command), checked before anything
        is built.

    Returns
    -------
    tuple of SweepSpec

    Raises
    ------
    ValueError
        For an unknown sweep name, an empty range, a Monte Carlo sweep
        with no sample, or a run that would need more than ``memory_limit``.
    """
    s = settings or SweepSettings()
    check_memory(sweep_memory(names, s), memory_limit)
    base = as_items(overrides)
    Parameters().with_overrides(dict(base))  # validate names and values now
    specs = []
    for name in select_sweeps(names):
        if name in ("fig13a", "fig13b"):
            specs.append(_fig13_road_sweep(name, s, base))
        elif name in ("fig13c", "fig13d"):
            specs.append(_fig13_torque_sweep(name, s, base))
        elif name in UNCERTAINTY_SWEEPS:
            specs.append(_uncertainty_sweep(name, s, base))
        elif name in CAPACITY_SWEEPS:
            specs.append(_capacity_sweep(name, s, base))
        else:
            specs.append(_monte_carlo_sweep(s, base))
    return tuple(specs)
