"""Compare passive, ABCF and LQR vehicles on the same roads and torques.

Library: :func:`default_cases` builds the comparison cases, :func:`default_contenders`
the three vehicles, :func:`compare` runs every case for every contender and
returns a :class:`ComparisonResult` with :func:`analysis.metrics.ride_metrics`
per run; :func:`write_comparison` writes ``comparison.json``,
``comparison.csv`` and ``comparison.pdf``.

Command line (only parses arguments and calls the library)::

    python -m analysis.compare --abc reports/abc/abc_result.json --out reports/compare

``docs/comparison.md`` describes the cases and the measures and holds the
measured table.
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import io
import json
import math
import shlex
import sys
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from model.cli import add_parameter_arguments, parameters_from_args, run_main
from model.compiled import CompileOptions
from model.files import atomic_write_bytes, package_versions, write_json
from model.parameters import Parameters
from model.roads import RoadProfile, bump_road, iso8608_road, step_road, time_grid, training_road
from model.simulation import SimulationError, SimulationResult

from tuning.results import load_abc_result

from .contenders import Contender, abcf, passive
from .contenders import lqr as lqr_contender
from .metrics import flatten, metric_unit, ride_metrics

__all__ = [
    "Case",
    "ComparisonResult",
    "CASE_NAMES",
    "HEADLINE",
    "square_case",
    "bump_case",
    "random_case",
    "torque_case",
    "default_cases",
    "default_contenders",
    "compare",
    "format_table",
    "write_comparison",
    "write_pdf",
    "build_parser",
    "main",
]

CASE_NAMES = ("square", "bump", "iso_c", "roll_torque", "pitch_torque")
"""Names of the default cases, in the order of :func:`default_cases`."""

DEFAULT_DT = 1e-3
"""Integration step of the cases other than the square road [s] (docs/model.md)."""

PAPER_CENTRES_NOTE = ("ABCF uses the paper's Table 3 centres, NOT a tuned result of this "
                      "project (pass --abc abc_result.json from python -m tuning.abc)")

HEADLINE: tuple[tuple[str, str], ...] = (
    ("z_s1 peak", "displacement.z_s1.peak_m"),
    ("seat z_us5 peak", "displacement.z_us5.peak_m"),
    ("seat z_us5 RMS", "displacement.z_us5.rms_m"),
    ("z_c RMS", "displacement.z_c.rms_m"),
    ("pitch peak", "displacement.pitch.peak_rad"),
    ("roll peak", "displacement.roll.peak_rad"),
    ("J (eq. 20)", "cost.J_eq20_m2s"),
    ("body Wk RMS", "acceleration.body.wk_rms_m_s2"),
    ("seat Wk RMS", "acceleration.seat.wk_rms_m_s2"),
    ("travel defl1 peak", "suspension_travel.defl1.peak_m"),
    ("tyre load 1 RMS/static", "tyre_load.tyre_load1.rms_ratio"),
    ("F1 peak / (A_p P_s)", "actuator.F1.peak_ratio"),
    ("valve saturated", "actuator.all.valve_saturated_fraction"),
)
"""Headline measures ``(label, flattened key)`` of the summary tables."""

_SKIP_GROUPS = ("window", "reference")


# --------------------------------------------------------------------------
# cases
# --------------------------------------------------------------------------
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
        :func:`analysis.metrics.ride_metrics`).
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
        if not (math.isfinite(self.settle_time) and 0.0 <= self.settle_time < self.road.duration):
            raise ValueError(f"case {self.name!r}: settle_time must be in [0, "
                             f"{self.road.duration:g}) s, got {self.settle_time} s")

    def to_dict(self) -> dict[str, Any]:
        """JSON description: road, grid, torques and settle time."""
        return {"name": self.name, "description": self.description,
                "road": self.road.name, "road_settings": dict(self.road.settings),
                "dt_s": self.road.dt, "duration_s": self.road.duration,
                "samples": int(self.road.t.size), "settle_time_s": self.settle_time,
                **self.settings}


def _duration(value: float | None, default: float) -> float:
    if value is None:
        return default
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or value < 0.1:
        raise ValueError(f"duration must be a number of seconds >= 0.1, got {value!r}")
    return float(value)


def square_case(duration: float | None = None, amplitude: float = 0.01,
                frequency: float = 0.3334) -> Case:
    """The paper's training road (:func:`tuning.closed_loop.training_road`).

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
    duration = _duration(duration, 3.0 / frequency)
    road = training_road(periods=duration * frequency, frequency=frequency, amplitude=amplitude)
    return Case("square", f"training square road, {amplitude * 100:g} cm at {frequency:g} Hz, "
                f"wheels in phase", road)


def bump_case(duration: float | None = None, amplitude: float = 0.05, length: float = 5.0,
              speed: float = 10.0, start: float = 0.5, dt: float = DEFAULT_DT) -> Case:
    """A half-cosine bump across both tracks (:func:`model.roads.bump_road`).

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
                seed: int = 0, dt: float = DEFAULT_DT) -> Case:
    """An ISO 8608 random road (:func:`model.roads.iso8608_road`).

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


def torque_case(axis: str, magnitude: float = 3000.0, duration: float | None = None,
                start: float = 0.5, dt: float = DEFAULT_DT) -> Case:
    """A step torque on the body on a flat road (cornering or braking).

    Parameters
    ----------
    axis : {"roll", "pitch"}
        ``"roll"``: ``T_x = +magnitude`` (left side down, as in a right-hand
        turn); ``"pitch"``: ``T_y = -magnitude`` (nose down, as in braking;
        positive pitch lifts the front, SPEC section 1).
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
    if axis not in ("roll", "pitch"):
        raise ValueError(f"torque axis must be 'roll' or 'pitch', got {axis!r}")
    if isinstance(magnitude, bool) or not isinstance(magnitude, (int, float)) \
            or not math.isfinite(magnitude) or magnitude <= 0:
        raise ValueError(f"torque magnitude must be positive and finite, got {magnitude!r} N m")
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


def default_cases(duration: float | None = None, seed: int = 0, torque: float = 3000.0,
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


# --------------------------------------------------------------------------
# contenders
# --------------------------------------------------------------------------
def _abc_contender(path: str | Path, parameters: Parameters) -> Contender:
    path = Path(path)
    if path.is_dir():
        raise ValueError(f"--abc {path} is a folder; expected an abc_result.json file")
    centres, settings = load_abc_result(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise ValueError(f"cannot read {path}: {exc.strerror}") from None
    info: dict[str, Any] = {"abc_file": str(path), "abc_sha256": hashlib.sha256(raw).hexdigest()}
    tuned_with = json.loads(raw).get("parameters")
    if isinstance(tuned_with, Mapping):
        now = parameters.to_flat()
        diff = {k: (tuned_with[k], now[k]) for k in now
                if k in tuned_with and isinstance(tuned_with[k], (int, float))
                and not math.isclose(float(tuned_with[k]), now[k], rel_tol=1e-12)}
        if diff:
            info["note"] = ("ABCF centres were tuned with other parameters: "
                            + ", ".join(f"{k} {a:g} (tuned) vs {b:g}" for k, (a, b) in diff.items()))
    c = abcf(centres, settings, source=f"tuned centres from {path}")
    return replace(c, info={**c.info, **info})


def default_contenders(parameters: Parameters | None = None, abc: str | Path | None = None,
                       lqr: bool = True) -> tuple[Contender, ...]:
    """Passive, ABCF and (optionally) LQR.

    Parameters
    ----------
    parameters : Parameters, optional
        Plant parameters (default: the paper's); the LQR is designed for them.
    abc : str or Path, optional
        An ``abc_result.json`` of ``python -m tuning.abc``: the ABCF centres
        and closed-loop settings come from it. Without it ABCF uses the
        paper's Table 3 centres and its ``info["note"]`` says so.
    lqr : bool
        Include the LQR contender (:func:`analysis.contenders.lqr`).

    Returns
    -------
    tuple of Contender
        ``(passive, ABCF[, LQR])``.

    Raises
    ------
    ValueError
        A missing or malformed ``abc`` file (from
        :func:`analysis.contenders.load_abc_result`), or ``lqr=True`` when
        :mod:`analysis.lqr` cannot be imported.
    """
    parameters = parameters or Parameters()
    if abc is not None:
        abcf_c = _abc_contender(abc, parameters)
    else:
        c = abcf(source="paper Table 3 (not a tuned result)")
        abcf_c = replace(c, info={**c.info, "note": PAPER_CENTRES_NOTE})
    out = [passive(), abcf_c]
    if lqr:
        try:
            out.append(lqr_contender(parameters=parameters))
        except ImportError as exc:
            raise ValueError(f"the LQR contender is unavailable ({exc}); "
                             f"leave it out with --no-lqr") from None
    return tuple(out)


def _provenance(c: Contender) -> dict[str, Any]:
    ctrl = c.controller
    return {"name": c.name, "active": c.active, "actuator": c.actuator if c.active else None,
            "valve_lag": c.valve_lag, "compensation": c.compensation,
            "controller": ctrl.name if ctrl is not None else None,
            "n_theta": ctrl.n_theta if ctrl is not None else 0, "info": c.info}


# --------------------------------------------------------------------------
# the comparison
# --------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class ComparisonResult:
    """Measures of every contender on every case.

    Attributes
    ----------
    cases : tuple of Case
    contenders : tuple of Contender
    parameters : Parameters
        Plant parameters of every run.
    metrics : dict
        ``metrics[case][contender]``: :func:`analysis.metrics.ride_metrics`
        of the run, or ``{"error": message}`` when it diverged.
    results : dict
        ``results[case][contender]``: the :class:`SimulationResult` (absent
        for a run that diverged); empty when ``compare(keep_results=False)``.
    reference : str or None
        Contender the reductions refer to (``"passive"``).
    wall_time_s : dict
        Build time of each contender's simulator and total time [s].
    """

    cases: tuple[Case, ...]
    contenders: tuple[Contender, ...]
    parameters: Parameters
    metrics: dict
    results: dict
    reference: str | None
    wall_time_s: dict

    @property
    def names(self) -> tuple[str, ...]:
        """Contender names, in order."""
        return tuple(c.name for c in self.contenders)

    @property
    def notes(self) -> tuple[str, ...]:
        """Provenance warnings and failed runs, one line each."""
        out = [f"{c.name}: {c.info['note']}" for c in self.contenders if c.info.get("note")]
        for case, row in self.metrics.items():
            for name, m in row.items():
                if "error" in m:
                    out.append(f"{name} on {case}: {m['error']}")
        return tuple(out)

    def flat(self, case: str, contender: str) -> dict[str, float]:
        """Flattened measures of one run (empty for a failed run)."""
        m = self.metrics[case][contender]
        return {} if "error" in m else flatten(m)

    def reductions(self) -> dict[str, dict[str, dict[str, float]]]:
        """Relative reduction ``1 - value / reference`` of every measure.

        Returns
        -------
        dict
            ``[case][contender][flattened key]`` -> fraction (0.9 = 90 %
            smaller than the reference, negative = larger), for every
            contender other than the reference and every measure the
            reference has with a non-zero value (window and reference
            entries excluded).
        """
        out: dict[str, dict[str, dict[str, float]]] = {}
        if self.reference is None:
            return out
        for case in self.metrics:
            ref = self.flat(case, self.reference)
            out[case] = {}
            for name in self.names:
                if name == self.reference:
                    continue
                values = self.flat(case, name)
                out[case][name] = {k: 1.0 - v / ref[k] for k, v in values.items()
                                   if k in ref and ref[k] != 0.0
                                   and not k.startswith(_SKIP_GROUPS)}
        return out

    def rows(self) -> list[dict[str, Any]]:
        """One row per case x contender: ``case``, ``contender``, flattened measures."""
        return [{"case": case.name, "contender": name, **self.flat(case.name, name),
                 "error": self.metrics[case.name][name].get("error", "")}
                for case in self.cases for name in self.names]

    def to_dict(self, command: str | None = None) -> dict[str, Any]:
        """JSON summary: settings, provenance, measures, reductions, versions."""
        return {
            "command": command,
            "notes": list(self.notes),
            "settings": {"cases": [c.to_dict() for c in self.cases],
                         "reference": self.reference,
                         "parameters": self.parameters.to_flat(),
                         "metric_definitions": "docs/comparison.md; units are the suffixes "
                                               "of the keys (_m, _rad, _m2s, _m_s2, _N; "
                                               "_ratio and _fraction dimensionless)"},
            "contenders": [_provenance(c) for c in self.contenders],
            "metrics": self.metrics,
            "reduction_vs_passive": self.reductions(),
            "versions": package_versions(),
            "wall_time_s": self.wall_time_s,
        }


def compare(contenders: Sequence[Contender], cases: Sequence[Case],
            parameters: Parameters | None = None, *, reference: str | None = "passive",
            progress: Callable[[int, int, str], None] | None = None,
            compile: CompileOptions | None = None, keep_results: bool = True
            ) -> ComparisonResult:
    """Run every case for every contender and measure each run.

    Parameters
    ----------
    contenders : sequence of Contender
        Vehicles (e.g. :func:`default_contenders`), distinct names.
    cases : sequence of Case
        Road and torque histories (e.g. :func:`default_cases`), distinct
        names; every contender drives the same ones.
    parameters : Parameters, optional
        Plant parameters of every run (default: the paper's).
    reference : str or None
        Contender the reductions refer to (default ``"passive"``; must be
        one of the contenders, or None for no reductions).
    progress : callable, optional
        Called as ``progress(done, total, label)`` after each simulator
        build and each run (``total`` = contenders + cases x contenders).
    compile : CompileOptions, optional
        Passed to :meth:`Contender.simulator`.
    keep_results : bool
        Keep the time histories (needed for the PDF figures).

    Returns
    -------
    ComparisonResult

    Raises
    ------
    ValueError
        No contender or case, duplicate names, or an unknown reference. A
        run that diverges (:class:`model.simulation.SimulationError`) does
        not raise: its measures are ``{"error": message}``.
    """
    contenders, cases = tuple(contenders), tuple(cases)
    parameters = parameters or Parameters()
    if not contenders or not cases:
        raise ValueError("compare needs at least one contender and one case")
    for what, names in (("contender", [c.name for c in contenders]),
                        ("case", [c.name for c in cases])):
        dup = {n for n in names if names.count(n) > 1}
        if dup:
            raise ValueError(f"duplicate {what} name(s): {', '.join(sorted(dup))}")
    if reference is not None and reference not in [c.name for c in contenders]:
        raise ValueError(f"reference {reference!r} is not a contender; "
                         f"valid: {', '.join(c.name for c in contenders)}")
    total = len(contenders) * (1 + len(cases))
    done = 0
    t_start = time.perf_counter()
    wall: dict[str, Any] = {"build": {}}
    metrics: dict[str, dict[str, dict]] = {case.name: {} for case in cases}
    results: dict[str, dict[str, SimulationResult]] = {case.name: {} for case in cases}
    for contender in contenders:
        t0 = time.perf_counter()
        sim = contender.simulator(compile)
        wall["build"][contender.name] = time.perf_counter() - t0
        done += 1
        if progress:
            progress(done, total, f"built {contender.name}")
        for case in cases:
            try:
                res = sim.run(case.road, parameters, torque_x=case.torque_x,
                              torque_y=case.torque_y,
                              settings={"case": case.name, "contender": contender.name})
            except SimulationError as exc:
                metrics[case.name][contender.name] = {"error": str(exc)}
            else:
                metrics[case.name][contender.name] = ride_metrics(res, parameters,
                                                                  case.settle_time)
                if keep_results:
                    results[case.name][contender.name] = res
            done += 1
            if progress:
                progress(done, total, f"{contender.name} on {case.name}")
    wall["total"] = time.perf_counter() - t_start
    return ComparisonResult(cases, contenders, parameters, metrics, results, reference, wall)


# --------------------------------------------------------------------------
# tables and files
# --------------------------------------------------------------------------
_DISPLAY = {"m": (1e3, "mm"), "rad": (1e3, "mrad"), "m^2 s": (1e6, "mm^2 s"),
            "rad^2 s": (1e6, "mrad^2 s"), "-": (1.0, "-")}


def _label(key: str) -> tuple[str, float, str]:
    """Row label, display scale and unit of a flattened key."""
    parts = key.split(".")
    unit = metric_unit(key)
    leaf = parts[-1]
    for suffix in ("_m2s", "_rad2s", "_m_s2", "_rad", "_N", "_m"):
        if leaf.endswith(suffix):
            leaf = leaf[: -len(suffix)]
            break
    scale, shown = _DISPLAY.get(unit, (1.0, unit))
    if leaf.endswith("fraction"):
        scale, shown = 100.0, "%"
    return " ".join(parts[1:-1] + [leaf]), scale, shown


def format_table(result: ComparisonResult, case: str, keys: Sequence[str] | None = None) -> str:
    """Text table of one case: rows = measures, columns = contenders and reductions.

    Parameters
    ----------
    result : ComparisonResult
    case : str
        Case name.
    keys : sequence of str, optional
        Flattened keys to show (default: every measure of any contender,
        except the window and reference entries).

    Returns
    -------
    str
        Monospace table; values in display units (mm, mrad, %), ``red.`` =
        reduction against the reference contender in percent.
    """
    if case not in result.metrics:
        raise ValueError(f"unknown case {case!r}; valid: {', '.join(result.metrics)}")
    flats = {n: result.flat(case, n) for n in result.names}
    if keys is None:
        keys = list(dict.fromkeys(k for f in flats.values() for k in f
                                  if not k.startswith(_SKIP_GROUPS)))
    red = result.reductions().get(case, {})
    header = f"{'measure':34s}" + "".join(
        f"{n:>11s}" + ("" if n == result.reference or result.reference is None else f"{'red.':>9s}")
        for n in result.names)
    lines = [header, "-" * len(header)]
    for key in keys:
        label, scale, shown = _label(key)
        row = f"{(label + ' [' + shown + ']')[:34]:34s}"
        for n in result.names:
            v = flats[n].get(key)
            row += f"{v * scale:11.4g}" if v is not None else f"{'-':>11s}"
            if n != result.reference and result.reference is not None:
                r = red.get(n, {}).get(key)
                row += f"{100 * r:8.1f}%" if r is not None else f"{'-':>9s}"
        lines.append(row)
    for n in result.names:
        err = result.metrics[case][n].get("error")
        if err:
            lines.append(f"{n}: {err}")
    return "\n".join(lines)


def _csv_bytes(rows: list[dict[str, Any]]) -> bytes:
    columns = list(dict.fromkeys(k for r in rows for k in r if k != "error")) + ["error"]
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(columns)
    for r in rows:
        writer.writerow([repr(r[c]) if isinstance(r.get(c), float) else r.get(c, "")
                         for c in columns])
    return buf.getvalue().encode()


def _text_page(text: str, title: str, fontsize: float = 6.3):
    import matplotlib.pyplot as plt
    fig = plt.figure(figsize=(8.27, 11.69))
    fig.text(0.05, 0.975, title, fontsize=12, weight="bold", va="top")
    fig.text(0.05, 0.95, text, family="monospace", fontsize=fontsize, va="top")
    return fig


def _summary_text(result: ComparisonResult) -> str:
    lines = ["Contenders:"]
    for c in result.contenders:
        lines.append(f"  {c.name:8s} {c.info.get('source', '')}")
    if result.notes:
        lines += ["", "Notes:"] + [f"  - {n}" for n in result.notes]
    lines += ["", "Cases:"]
    for c in result.cases:
        lines.append(f"  {c.name:13s} {c.description}; {c.road.duration:g} s, "
                     f"h = {c.road.dt * 1e3:.4g} ms, measures after {c.settle_time:g} s")
    lines += ["", "Headline measures (red. = reduction vs passive):", ""]
    keys = [k for _, k in HEADLINE]
    for case in result.cases:
        lines += [f"{case.name}:", format_table(result, case.name, keys), ""]
    return "\n".join(lines)


_BAR_FLOOR = 100.0
"""Bars of the reduction chart are clipped at -100 % (a cross-axis response that the
passive vehicle hardly has makes huge negative reductions); the value is printed."""


def _reduction_figure(result: ComparisonResult):
    import matplotlib.pyplot as plt
    keys = [("seat Wk RMS", "acceleration.seat.wk_rms_m_s2"),
            ("body Wk RMS", "acceleration.body.wk_rms_m_s2"),
            ("J (eq. 20)", "cost.J_eq20_m2s"),
            ("z_s1 peak", "displacement.z_s1.peak_m"),
            ("roll peak", "displacement.roll.peak_rad"),
            ("pitch peak", "displacement.pitch.peak_rad")]
    red = result.reductions()
    others = [n for n in result.names if n != result.reference]
    fig, axes = plt.subplots(len(result.cases), 1, figsize=(8.27, 2.0 * len(result.cases) + 1.2),
                             squeeze=False)
    width = 0.8 / max(1, len(others))
    x = np.arange(len(keys))
    for ax, case in zip(axes[:, 0], result.cases):
        for j, name in enumerate(others):
            vals = np.array([100 * red.get(case.name, {}).get(name, {}).get(k, np.nan)
                             for _, k in keys])
            xs = x + (j - (len(others) - 1) / 2) * width
            ax.bar(xs, np.clip(vals, -_BAR_FLOOR, 100.0), width, label=name)
            for xi, v in zip(xs, vals):
                if v < -_BAR_FLOOR:  # clipped bar: print its value
                    ax.text(xi, -_BAR_FLOOR, f"{v:.0f}", ha="center", va="bottom",
                            fontsize=6, rotation=90)
        ax.set_ylim(-_BAR_FLOOR * 1.05, 105.0)
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_xticks(x, [lab for lab, _ in keys], fontsize=8)
        ax.set_ylabel("reduction [%]")
        ax.set_title(case.description, fontsize=9)
        ax.grid(True, axis="y", alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    axes[-1, 0].set_xlabel("measure")
    fig.suptitle(f"Reduction against the {result.reference} vehicle (positive = smaller; "
                 f"clipped at -{_BAR_FLOOR:g} %)")
    fig.tight_layout()
    return fig


RIDE_OUTPUTS = ("acc_body", "acc_seat", "defl1", "defl3", "tyre_load1", "tyre_load3", "F1", "F5")
"""Outputs of the second figure per case: accelerations, travel, tyre loads, forces."""


def write_pdf(result: ComparisonResult, path: str | Path) -> Path:
    """Write the comparison report PDF atomically.

    Parameters
    ----------
    result : ComparisonResult
        With its time histories (``compare(keep_results=True)``).
    path : str or Path
        Output file.

    Returns
    -------
    Path
        The file written. Pages: summary; reductions (bar chart); per case a
        table page, the displacement responses (P1..P5, Pc, pitch, roll) and
        the accelerations, travels, tyre loads and forces.
    """
    import matplotlib.pyplot as plt
    from matplotlib.backends.backend_pdf import PdfPages

    from model.plots import RESPONSE_OUTPUTS, plot_responses

    buf = io.BytesIO()
    with PdfPages(buf) as pdf:
        figures = [lambda: _text_page(_summary_text(result), "Passive vs ABCF vs LQR: summary"),
                   lambda: _reduction_figure(result)]
        for case in result.cases:
            runs = result.results.get(case.name, {})
            figures.append(lambda case=case: _text_page(
                format_table(result, case.name), f"{case.name}: {case.description}"))
            figures.append(lambda case=case, runs=runs: plot_responses(
                runs, RESPONSE_OUTPUTS,
                title=f"{case.description}: displacements"))
            figures.append(lambda case=case, runs=runs: plot_responses(
                runs, RIDE_OUTPUTS,
                title=f"{case.description}: accelerations, travel, tyre loads, forces"))
        for make in figures:
            fig = make()
            pdf.savefig(fig)
            plt.close(fig)
    return atomic_write_bytes(path, buf.getvalue())


def write_comparison(result: ComparisonResult, out: str | Path, command: str | None = None,
                     pdf: bool = True) -> dict[str, Path]:
    """Write ``comparison.json``, ``comparison.csv`` and ``comparison.pdf``.

    Parameters
    ----------
    result : ComparisonResult
    out : str or Path
        Output folder (created).
    command : str, optional
        The command line, recorded in the JSON.
    pdf : bool
        Also write the PDF report.

    Returns
    -------
    dict of str to Path
        ``{"json": ..., "csv": ..., "pdf": ...}`` of the files written.
    """
    out = Path(out)
    files = {"csv": atomic_write_bytes(out / "comparison.csv", _csv_bytes(result.rows()))}
    if pdf:
        files["pdf"] = write_pdf(result, out / "comparison.pdf")
    files["json"] = write_json(out / "comparison.json", result.to_dict(command))
    return files


# --------------------------------------------------------------------------
# command line
# --------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m analysis.compare``.

    Returns
    -------
    argparse.ArgumentParser
    """
    p = argparse.ArgumentParser(
        prog="python -m analysis.compare",
        description="Compare the passive, ABCF and LQR vehicles on the training square road, a "
                    "bump, an ISO 8608 class C road and roll/pitch torque steps; writes "
                    "comparison.json, comparison.csv and comparison.pdf.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--abc", metavar="FILE",
                   help="abc_result.json of python -m tuning.abc (default: the paper's Table 3 "
                        "centres, which are not a tuned result)")
    p.add_argument("--out", default="reports/compare", help="output folder")
    p.add_argument("--duration", type=float, default=None,
                   help="simulated time of every case [s] (default: square 9, bump 3, "
                        "random 10, torques 5)")
    p.add_argument("--case", dest="cases", action="append", choices=CASE_NAMES, default=None,
                   help="run only this case (repeatable; default all)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random road")
    p.add_argument("--torque", type=float, default=3000.0,
                   help="magnitude of the roll and pitch torque steps [N m]")
    p.add_argument("--no-lqr", action="store_true", help="leave the LQR contender out")
    p.add_argument("--no-pdf", action="store_true", help="skip comparison.pdf")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    add_parameter_arguments(p)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``python -m analysis.compare``.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit code 0 (errors raise; :func:`model.cli.run_main` turns them into
        one line and exit code 2).
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    args = build_parser().parse_args(argv)
    if args.seed < 0:
        raise ValueError(f"--seed must be >= 0, got {args.seed}")
    params = parameters_from_args(args)
    cases = default_cases(args.duration, args.seed, args.torque, args.cases)
    contenders = default_contenders(params, args.abc, lqr=not args.no_lqr)
    from tqdm import tqdm
    with tqdm(total=len(contenders) * (1 + len(cases)), desc="compare", unit="run",
              file=sys.stderr, disable=args.quiet, dynamic_ncols=True) as bar:
        def progress(done: int, total: int, label: str) -> None:
            bar.set_postfix_str(label)
            bar.update(done - bar.n)
        result = compare(contenders, cases, params, progress=progress,
                         keep_results=not args.no_pdf)
    command = "python -m analysis.compare " + " ".join(shlex.quote(a) for a in argv)
    files = write_comparison(result, args.out, command, pdf=not args.no_pdf)
    print(_summary_text(result))
    print(f"\nwrote {', '.join(str(f) for f in files.values())}; builds and runs took "
          f"{result.wall_time_s['total']:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(run_main(main))
