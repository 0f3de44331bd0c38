"""Ride, handling and actuator measures of one simulation (docs/comparison.md).

:func:`ride_metrics` turns any :class:`model.simulation.SimulationResult`
(passive or active) into a nested, JSON-serialisable dictionary:

* ``displacement``: peak, RMS and ISE of the body points ``z_s1..z_s5``, the
  seat ``z_us5``, the centre ``z_c``, ``pitch`` and ``roll``;
* ``cost``: the paper's eq. 20 over the five controlled points
  (:func:`eq20_cost`, the one definition the sweeps use as well);
* ``acceleration``: peak, RMS and ISO 2631-1 ``Wk``-weighted RMS of the body
  heave acceleration (``acc_body``) and of the seat (``acc_seat``);
* ``suspension_travel``: peak and RMS of the working space ``defl1..defl5``,
  the share of the free travel used and the time on the bump and rebound
  stops (docs/model.md, limits);
* ``tyre_load``: dynamic tyre load ``tyre_load1..4`` over the static load
  (peak and RMS ratio, fraction of time above it) and the time each wheel
  was off the road;
* ``actuator`` (active results only): force ``F1..F5`` (peak, RMS, peak over
  ``A_p P_s``), valve opening ``x_v1..5`` (peak over ``x_v,max``, fraction of
  time saturated), the saturation / square-root floor / relief-valve
  fractions of :meth:`SimulationResult.flags` and the peak relief flow.

Units are part of every leaf key (``peak_m``, ``rms_rad``, ``ise_m2s``, ``J_eq20_m2``,
``wk_rms_m_s2``, ``peak_N``; ``*_ratio`` and ``*_fraction`` are
dimensionless), so they survive :func:`flatten` into CSV columns;
:func:`metric_unit` reads them back. ``docs/comparison.md`` lists the
definitions.
"""

from __future__ import annotations

import math
import numbers
from typing import Any, Mapping

import numpy as np

from model.feedback import CONTROLLED_POINTS, N_CONTROLLED
from model.parameters import Parameters
from model.simulation import SimulationResult
from model.workbench.validation import require_non_negative

from model.evaluation.comfort import weighted_rms

__all__ = [
    "ride_metrics",
    "eq20_cost",
    "flatten",
    "metric_unit",
    "DISPLACEMENTS",
    "ACCELERATIONS",
    "N_SUSPENSIONS",
    "N_TYRES",
]

DISPLACEMENTS = ("z_s1", "z_s2", "z_s3", "z_s4", "z_s5", "z_us5", "z_c", "pitch", "roll")
"""Displacement outputs measured: body points P1..P5, seat, centre [m]; pitch, roll [rad]."""

ACCELERATIONS = {"body": "acc_body", "seat": "acc_seat"}
"""Acceleration groups and the outputs they read: body heave and seat [m/s^2]."""

N_SUSPENSIONS = N_CONTROLLED
"""Suspensions (four corners and the seat) and actuators: one per controlled point."""

N_TYRES = 4
"""Tyres (corners 1..4)."""

_ANGLES = ("pitch", "roll")

# suffix of a leaf key -> unit (longest suffixes first)
_SUFFIX_UNITS = (
    ("_m3_s", "m^3/s"), ("_m2s", "m^2 s"), ("_rad2s", "rad^2 s"), ("_m_s2", "m/s^2"), ("_m2", "m^2"),
    ("_rad", "rad"),
    ("_ratio", "-"), ("_fraction", "-"), ("_N", "N"), ("_Pa", "Pa"), ("_m", "m"),
    ("_s", "s"),
)



def eq20_cost(ise: Any, h: float) -> Any:
    r"""The paper's eq. (20), :math:`J = \tfrac12 \sum_k \sum_i z_i(t_k)^2` [m^2].

    The sum runs over the samples ``t_k`` of a run on a fixed grid of step
    ``h`` and over the five controlled points (:data:`model.feedback.CONTROLLED_POINTS`,
    or another choice of point 5). It is computed from each point's
    integral of squares, ``ISE_i`` [m^2 s], as :math:`\tfrac12 \sum_i ISE_i / h`
    (the rectangle rule the integrator uses), so it depends on ``h``: compare
    only runs on the same step.

    Parameters
    ----------
    ise : array_like, shape (..., n_points)
        ISE of each point [m^2 s]; the last axis is summed.
    h : float
        Sample step [s].

    Returns
    -------
    float or ndarray
        J [m^2], one per leading index.
    """
    return 0.5 * np.sum(np.asarray(ise, float), axis=-1) / h


def _check_settle_time(settle_time: Any, t: np.ndarray) -> int:
    """Index of the first sample at or after ``t[0] + settle_time``."""
    settle_time = require_non_negative("settle_time", settle_time, "s")
    dt = float(t[1] - t[0])
    start = int(math.ceil(settle_time / dt - 1e-9))
    if t.size - start < 2:
        raise ValueError(f"settle_time = {settle_time:g} s leaves {max(t.size - start, 0)} "
                         f"sample(s) of a {t[-1] - t[0]:g} s result; need at least 2")
    return start


def _series_stats(y: np.ndarray, dt: float, unit: str, ise: bool = True) -> dict[str, float]:
    out = {f"peak_{unit}": float(np.max(np.abs(y))),
           f"rms_{unit}": float(np.sqrt(np.mean(y**2)))}
    if ise:
        out[f"ise_{unit}2s"] = float(np.sum(y**2) * dt)
    return out


def ride_metrics(result: SimulationResult, parameters: Parameters,
                 settle_time: float = 0.0) -> dict[str, Any]:
    r"""Ride, handling and actuator measures of one simulation.

    Parameters
    ----------
    result : SimulationResult
        A run with its named outputs recorded (``Simulator(outputs=True)``),
        passive or active. Active results are recognised by the actuator
        force outputs ``F1..F5``.
    parameters : Parameters
        The plant parameters of the run: static tyre loads
        (:attr:`model.parameters.Vehicle.static_tyre_loads`), the largest
        force ``A_p P_s`` and the valve limit ``x_v,max`` normalise the
        tyre and actuator measures.
    settle_time : float, optional
        Leading time [s] left out of every measure (default 0: the whole
        run). Use it to skip a road's lead-in (e.g. the fade-in of a random
        road); see Notes for the frequency weighting.

    Returns
    -------
    dict
        Nested, JSON-serialisable; units are the suffixes of the leaf keys:

        ``plant``
            ``"active"`` or ``"passive"``.
        ``window``
            ``settle_time_s``, ``start_s``, ``end_s`` [s] and ``samples``.
        ``reference``
            ``static_tyre_load{1..4}_N``, ``max_force_N`` (``A_p P_s``) and
            ``x_v_max_m`` used for the ratios.
        ``displacement``
            For each name of :data:`DISPLACEMENTS`: ``peak_m``, ``rms_m``,
            ``ise_m2s`` (``_rad``, ``_rad2s`` for pitch and roll).
        ``cost``
            ``J_eq20_m2``: the paper's eq. 20 over the five controlled points
            :data:`model.feedback.CONTROLLED_POINTS`, summed per sample
            (:func:`eq20_cost`: ``0.5 sum_i ISE_i / h`` [m^2]); compare it
            only between runs on the same step ``h``.
        ``acceleration``
            ``body`` (``acc_body``) and ``seat`` (``acc_seat``): ``peak_m_s2``,
            ``rms_m_s2`` and ``wk_rms_m_s2`` (ISO 2631-1 ``Wk``).
        ``suspension_travel``
            ``defl1..defl5``: ``peak_m``, ``rms_m``, ``free_travel_ratio``
            (the larger of peak compression over ``travel_bump`` and peak
            extension over ``travel_rebound``: above 1 the stop was reached) and
            ``stop_fraction`` (fraction of the window's time on a stop).
        ``tyre_load``
            ``tyre_load1..4``: ``peak_ratio``, ``rms_ratio`` (dynamic load
            over static load), ``lift_off_fraction`` (ratio above 1) and
            ``airborne_fraction`` (fraction of the window's time with no
            contact force; 0 when lift-off is switched off).
        ``actuator`` (active results only)
            ``F1..F5``: ``peak_N``, ``rms_N``, ``peak_ratio`` (over
            ``A_p P_s``); ``x_v1..x_v5``: ``peak_ratio`` (over ``x_v,max``)
            and ``saturated_fraction``; ``all``: ``valve_saturated_fraction``,
            ``sqrt_clamped_fraction``, ``relief_active_fraction`` (any of
            the five, as :meth:`SimulationResult.flags`),
            ``pressure_peak_ratio`` (largest ``|P_L,i| / P_s``) and
            ``relief_peak_flow_m3_s``.

    Raises
    ------
    ValueError
        If the result has no outputs or misses one that is needed, or if
        ``settle_time`` is negative, not finite or leaves fewer than 2
        samples.

    Notes
    -----
    Over the samples ``y_k`` after ``settle_time`` (``N`` of them, step
    ``h``):

    .. math::

        \mathrm{peak} = \max_k |y_k|, \quad
        \mathrm{RMS} = \sqrt{\tfrac{1}{N} \textstyle\sum_k y_k^2}, \quad
        \mathrm{ISE} = h \textstyle\sum_k y_k^2 ,

    equal to :meth:`SimulationResult.metrics` when ``settle_time`` is 0. The
    weighted RMS filters the *whole* acceleration history with
    :func:`model.evaluation.comfort.weight_signal` and averages after
    ``settle_time`` (:func:`model.evaluation.comfort.weighted_rms`). The filter starts
    at rest, and so does the simulated vehicle (zero acceleration before
    ``t = 0``), so the weighting adds no start-up transient of its own: the
    first seconds are the vehicle's true weighted response to the road.
    ``settle_time`` is only needed when the *road* starts abruptly or has a
    lead-in that is not part of what is measured.

    The dynamic tyre load ``k_t (z_us - u_r) + c_t (z_us' - u_r')`` is
    positive when the tyre extends, i.e. when the load on the road drops.
    ``lift_off_fraction`` compares it with the static load of
    :attr:`model.parameters.Vehicle.static_tyre_loads` (no seat); the
    plant's own lift-off threshold includes the seat's weight
    (:attr:`model.parameters.Vehicle.tyre_preloads`), and
    ``airborne_fraction`` is the time the plant had the wheel in the air.

    Examples
    --------
    >>> from model.roads import bump_road, time_grid
    >>> from model.simulation import simulate
    >>> p = Parameters()
    >>> r = simulate(bump_road(time_grid(2.0, 1e-3)), active=False, parameters=p)
    >>> m = ride_metrics(r, p)
    >>> sorted(m["acceleration"]["seat"])
    ['peak_m_s2', 'rms_m_s2', 'wk_rms_m_s2']
    >>> "actuator" in m
    False
    """
    if not isinstance(result, SimulationResult):
        raise ValueError(f"result must be a SimulationResult, got {type(result).__name__}")
    if not isinstance(parameters, Parameters):
        raise ValueError(f"parameters must be a model.parameters.Parameters, "
                         f"got {type(parameters).__name__}")
    if not result.output_names:
        raise ValueError("the result has no recorded outputs; run the Simulator with "
                         "outputs=True")
    t = np.asarray(result.t, dtype=float)
    if t.size < 2:
        raise ValueError(f"the result needs at least 2 samples, got {t.size}")
    start = _check_settle_time(settle_time, t)
    dt = result.dt
    active = "F1" in result.output_names

    def y(name: str) -> np.ndarray:
        return result.output(name)[start:]

    vehicle, hydraulics = parameters.vehicle, parameters.hydraulics
    static = np.asarray(vehicle.static_tyre_loads, dtype=float)
    f_max = float(hydraulics.max_force)
    x_v_max = float(hydraulics.x_v_max)

    out: dict[str, Any] = {
        "plant": "active" if active else "passive",
        "window": {"settle_time_s": float(settle_time), "start_s": float(t[start]),
                   "end_s": float(t[-1]), "samples": int(t.size - start)},
        "reference": {**{f"static_tyre_load{i + 1}_N": float(static[i]) for i in range(N_TYRES)},
                      "max_force_N": f_max, "x_v_max_m": x_v_max},
    }
    out["displacement"] = {
        name: _series_stats(y(name), dt, "rad" if name in _ANGLES else "m")
        for name in DISPLACEMENTS}
    out["cost"] = {"J_eq20_m2": float(eq20_cost(
        [out["displacement"][n]["ise_m2s"] for n in CONTROLLED_POINTS], dt))}
    acc = {}
    for group, name in ACCELERATIONS.items():
        stats = _series_stats(y(name), dt, "m_s2", ise=False)
        stats["wk_rms_m_s2"] = weighted_rms(result.output(name), dt, "Wk",
                                            settle_time=float(t[start] - t[0]))
        acc[group] = stats
    out["acceleration"] = acc
    limits = parameters.limits
    travel = {}
    for i in range(1, N_SUSPENSIONS + 1):
        x = y(f"defl{i}")
        stats = _series_stats(x, dt, "m", ise=False)
        stats["free_travel_ratio"] = float(max(np.max(-x) / limits.travel_bump[i - 1],
                                               np.max(x) / limits.travel_rebound[i - 1], 0.0))
        stats["stop_fraction"] = _flag_fraction(result, "on_stop", start, i)
        travel[f"defl{i}"] = stats
    out["suspension_travel"] = travel
    tyre = {}
    for i in range(1, N_TYRES + 1):
        ratio = y(f"tyre_load{i}") / static[i - 1]
        tyre[f"tyre_load{i}"] = {"peak_ratio": float(np.max(np.abs(ratio))),
                                 "rms_ratio": float(np.sqrt(np.mean(ratio**2))),
                                 "lift_off_fraction": float(np.mean(ratio > 1.0))}
        tyre[f"tyre_load{i}"]["airborne_fraction"] = _flag_fraction(result, "airborne", start, i)
    out["tyre_load"] = tyre
    if active:
        out["actuator"] = _actuator_metrics(result, start, f_max, x_v_max,
                                            float(hydraulics.P_s))
    return out


def _flag_fraction(result: SimulationResult, base: str, start: int,
                   index: int | None = None) -> float:
    """Fraction of samples after ``start`` with flag ``base`` (one actuator or any)."""
    cols = [k for k, n in enumerate(result.output_names)
            if n.startswith(base) and n[len(base):].isdigit()
            and (index is None or n == f"{base}{index}")]
    if not cols:
        return 0.0
    on = result.outputs[start:, cols] > 0.5
    return float(np.mean(on[:, 0] if len(cols) == 1 else np.any(on, axis=1)))


def _actuator_metrics(result: SimulationResult, start: int, f_max: float, x_v_max: float,
                      p_s: float) -> dict[str, Any]:
    dt = result.dt
    out: dict[str, Any] = {}
    for i in range(1, N_SUSPENSIONS + 1):
        force = result.output(f"F{i}")[start:]
        stats = _series_stats(force, dt, "N", ise=False)
        stats["peak_ratio"] = stats["peak_N"] / f_max
        out[f"F{i}"] = stats
    for i in range(1, N_SUSPENSIONS + 1):
        x_v = result.output(f"x_v{i}")[start:]
        out[f"x_v{i}"] = {"peak_ratio": float(np.max(np.abs(x_v))) / x_v_max,
                          "saturated_fraction": _flag_fraction(result, "valve_saturated",
                                                               start, i)}
    pressures = [result.output(f"P_L{i}")[start:] for i in range(1, N_SUSPENSIONS + 1)
                 if f"P_L{i}" in result.output_names]
    out["all"] = {
        "valve_saturated_fraction": _flag_fraction(result, "valve_saturated", start),
        "sqrt_clamped_fraction": _flag_fraction(result, "sqrt_clamped", start),
        "relief_active_fraction": _flag_fraction(result, "relief_active", start),
        "pressure_peak_ratio": (float(max(np.max(np.abs(p)) for p in pressures)) / p_s
                                if pressures else 0.0),
        "relief_peak_flow_m3_s": float(max((np.max(np.abs(result.output(n)[start:]))
                                            for n in result.output_names
                                            if n.startswith("relief_flow")), default=0.0)),
    }
    return out


def flatten(metrics: Mapping[str, Any], sep: str = ".") -> dict[str, float]:
    """Flatten nested metrics into ``{"group.name.key": value}`` for CSV rows.

    Parameters
    ----------
    metrics : mapping
        A dictionary of :func:`ride_metrics` (or any nesting of mappings
        whose leaves are numbers).
    sep : str, optional
        Separator between the levels (default ``"."``).

    Returns
    -------
    dict of str to float
        Numeric leaves as floats (booleans as 0/1), in the order of the
        nesting; string leaves (``plant``) are left out.

    Examples
    --------
    >>> flatten({"plant": "passive", "displacement": {"z_c": {"peak_m": 0.01}}})
    {'displacement.z_c.peak_m': 0.01}
    """
    out: dict[str, float] = {}

    def walk(prefix: str, node: Any) -> None:
        if isinstance(node, Mapping):
            for key, value in node.items():
                walk(f"{prefix}{sep}{key}" if prefix else str(key), value)
        elif isinstance(node, (numbers.Real, np.floating, np.integer)):
            out[prefix] = float(node)

    walk("", metrics)
    return out


def metric_unit(key: str) -> str:
    """Unit of a metric from its (leaf or flattened) key.

    Parameters
    ----------
    key : str
        E.g. ``"peak_m"`` or ``"displacement.pitch.rms_rad"``.

    Returns
    -------
    str
        ``"m"``, ``"rad"``, ``"m^2 s"``, ``"m/s^2"``, ``"N"``, ``"s"``,
        ``"-"`` for ratios and fractions, or ``""`` when the key carries no
        unit (``samples``).

    Examples
    --------
    >>> metric_unit("acceleration.seat.wk_rms_m_s2")
    'm/s^2'
    """
    leaf = key.rsplit(".", 1)[-1]
    for suffix, unit in _SUFFIX_UNITS:
        if leaf.endswith(suffix):
            return unit
    return ""
