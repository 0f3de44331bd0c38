"""One simulation experiment: a road, the passive and/or active plant, the
result files and a printed summary (what ``python -m model.simulate`` does).

Each step is a function a notebook user can call: :func:`experiment_road`
builds the road with the command line's defaults, :func:`run_plants`
simulates, :func:`experiment_summary` gathers the JSON record,
:func:`write_experiment` writes the files and :func:`summary_lines` formats
the table that the command prints.
"""

from __future__ import annotations

import inspect
import io
import json
import time
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from model.compute.compiled import CompileOptions
from model.dynamics import N_DISTURBANCES, Actuator, build_plant, output_units, signal_units
from model.feedback import corner_feedback
from model.workbench.errors import SettingError
from model.workbench.files import csv_bytes, json_bytes, mat_bytes, package_versions
from model.workbench.outputs import FolderLock, write_file_set
from model.integrator import DEFAULT_STEP
from model.workbench.memory import ROAD_COLUMNS, check_memory
from model.parameters import Parameters
from model.roads.profile import DEFAULT_WHEELBASE
from model.roads.profiles import (TRAINING_PERIODS, aligned_step, bump_road, check_road_frequency,
                                  make_road, sine_road,
                                  square_road)
from model.roads.profile import RoadProfile, time_grid
from model.simulation import SimulationResult, Simulator
from model.workbench.validation import require_non_negative

__all__ = ["PLANT_CHOICES", "CONTROLLER_CHOICES", "DEFAULT_GAINS", "DEFAULT_DURATION",
           "SUMMARY_OUTPUTS", "default_frequency", "default_amplitude",
           "experiment_road", "experiment_memory", "run_plants", "experiment_summary",
           "write_experiment",
           "summary_lines", "MANIFEST"]

MANIFEST = "manifest.json"
"""Written last into an experiment's folder: the size and SHA-256 of each file
of the result set (:func:`model.workbench.outputs.verify_file_set` checks them)."""

PLANT_CHOICES = ("passive", "active", "both")
"""Which vehicle to simulate; ``"both"`` runs the passive then the active plant."""
CONTROLLER_CHOICES = ("none", "pd")
"""Active plant: open loop with zero command, or :func:`model.feedback.corner_feedback`."""
DEFAULT_GAINS = (2e4, 3e3)
"""Gains ``(k_p [N/m], k_d [N s/m])`` of the ``pd`` controller."""
DEFAULT_DURATION = 10.0
"""Simulated time of every road but the square one [s]."""
SUMMARY_OUTPUTS = ("z_s1", "z_s2", "z_s3", "z_s4", "z_us5", "z_c", "pitch", "roll",
                   "acc_body", "acc_seat")
"""Outputs whose peak and RMS :func:`summary_lines` prints."""


def _default(func: Any, name: str) -> Any:
    return inspect.signature(func).parameters[name].default


def default_frequency(road: str) -> float | None:
    """Frequency of a periodic road when none is given.

    Parameters
    ----------
    road : str
        A name of :data:`model.roads.profiles.ROAD_NAMES`.

    Returns
    -------
    float or None
        The generator's default frequency [Hz] for ``"square"`` and ``"sine"``, else ``None``.
    """
    return {"square": _default(square_road, "frequency"),
            "sine": _default(sine_road, "frequency")}.get(road)


def default_amplitude(road: str) -> float:
    """Amplitude the road generator uses when none is given.

    Parameters
    ----------
    road : str
        A name of :data:`model.roads.profiles.ROAD_NAMES`.

    Returns
    -------
    float
        The bump road's default height for ``"bump"``, else the square road's amplitude [m].
    """
    func = bump_road if road == "bump" else square_road
    return _default(func, "amplitude")


def experiment_road(road: str = "square", *, amplitude: float | None = None,
                    frequency: float | None = None, duration: float | None = None,
                    dt: float | None = None, speed: float | None = None,
                    iso_class: str = "C", seed: int = 0,
                    wheelbase: float = DEFAULT_WHEELBASE) -> RoadProfile:
    """The road of an experiment, with the command line's defaults.

    Parameters
    ----------
    road : str
        A name of :data:`model.roads.profiles.ROAD_NAMES`.
    amplitude : float, optional
        Road amplitude [m] (default: the generator's).
    frequency : float, optional
        Square or sine frequency [Hz] (default: :func:`default_frequency`), at most
        :func:`model.roads.profiles.check_road_frequency` allows for ``dt`` (or the default step).
    duration : float, optional
        Simulated time [s] (default: :data:`model.roads.profiles.TRAINING_PERIODS`
        periods of the square road, else :data:`DEFAULT_DURATION`).
    dt : float, optional
        Time step [s] (default: :data:`model.integrator.DEFAULT_STEP`, for the
        square road aligned with its switches by :func:`model.roads.profiles.aligned_step`).
    speed : float, optional
        Forward speed [m/s] (random and bump roads; with square, sine and step
        it delays the rear wheels by ``wheelbase / speed``).
    iso_class : str
        ISO 8608 class of the random road.
    seed : int
        Seed of the random road.
    wheelbase : float
        Wheelbase [m] for the rear-wheel delay.

    Returns
    -------
    RoadProfile
        The road.
    """
    name = road
    kw: dict = {}
    freq = frequency if frequency is not None else default_frequency(name)
    if name in ("square", "sine"):
        kw["frequency"] = freq
    if amplitude is not None:
        kw["amplitude"] = amplitude
    if name in ("square", "sine", "step") and speed is not None:
        kw.update(wheelbase=wheelbase, speed=speed)
    if name == "bump":
        kw["wheelbase"] = wheelbase
        if speed is not None:
            kw["speed"] = speed
    if name == "random":
        kw.update(iso_class=iso_class, seed=seed, wheelbase=wheelbase)
        if speed is not None:
            kw["speed"] = speed
    if freq is not None and name in ("square", "sine"):
        if not (np.isfinite(freq) and freq > 0):
            raise SettingError(f"frequency must be positive and finite, got {freq}", "frequency")
        step = dt if dt is not None and np.isfinite(dt) and dt > 0 else DEFAULT_STEP
        try:
            check_road_frequency(freq, step)
        except ValueError as exc:
            raise SettingError(str(exc), "frequency", "dt") from None
    if duration is None:
        duration = TRAINING_PERIODS / freq if name == "square" else DEFAULT_DURATION
    if dt is None:
        dt = DEFAULT_STEP
        if name == "square":
            dt = aligned_step(freq, DEFAULT_STEP)
    return make_road(name, time_grid(duration, dt), **kw)


CSV_TEXT_VALUES = 3
"""Memory of one value of ``timeseries.csv`` while it is written, in float64
values (its text, up to 24 characters, is held in memory before the atomic write)."""


def experiment_memory(samples: int, plants: Sequence[str], *, actuator: Actuator = "force",
                      valve_lag: bool = False, compensation: bool = True) -> int:
    """Estimate the memory an experiment needs, and refuse it above the limit.

    ``samples x (road columns + per plant (states + outputs + inputs and
    disturbances, twice) + CSV text) x 8`` bytes; see :mod:`model.workbench.memory`.

    Parameters
    ----------
    samples : int
        Road samples.
    plants : sequence of {"passive", "active"}
        The plants to run.
    actuator : {"force", "valve"}
        Input meaning of the active plant.
    valve_lag, compensation : bool
        Options of :func:`model.dynamics.build_plant`.

    Returns
    -------
    int
        The estimate [bytes].

    Raises
    ------
    ValueError
        When the estimate exceeds :func:`model.workbench.memory.memory_limit` (the
        message says how much was asked for).
    """
    columns = ROAD_COLUMNS
    csv_columns = 1
    for label in plants:
        plant = build_plant(label == "active", actuator, valve_lag, compensation)
        columns += plant.nx + len(plant.output_names) + 2 * (N_DISTURBANCES + plant.nu)
        csv_columns += len(plant.output_names)
    columns += CSV_TEXT_VALUES * csv_columns
    return check_memory("this run", samples, columns, "shorten duration or enlarge dt",
                        ("duration", "dt"))


def run_plants(road: RoadProfile, parameters: Parameters, plants: Sequence[str], *,
               actuator: Actuator = "force", valve_lag: bool = False,
               compensation: bool = True, controller: str = "none",
               gains: Sequence[float] = DEFAULT_GAINS, torque_x: float = 0.0,
               torque_y: float = 0.0, compile: CompileOptions | None = None
               ) -> tuple[dict[str, SimulationResult], dict[str, dict[str, float]]]:
    """Simulate each plant over the road.

    Parameters
    ----------
    road : RoadProfile
        Road heights and rates; its uniform time step is the integration step.
    parameters : Parameters
        Plant parameters.
    plants : sequence of {"passive", "active"}
        The plants to run, in order.
    actuator, valve_lag, compensation
        Options of the active plant (:func:`model.dynamics.build_plant`).
    controller : {"none", "pd"}
        Open loop with zero command, or the linear corner feedback.
    gains : (float, float)
        ``(k_p [N/m], k_d [N s/m])`` of the ``pd`` controller.
    torque_x, torque_y : float
        Roll and pitch torques [N m].
    compile : CompileOptions, optional
        How to compile the plants (default: to C, cached).

    Returns
    -------
    results : dict of str to SimulationResult
        One run per plant label.
    timings : dict of str to dict
        ``{"build_s", "run_s"}`` per plant [s].

    Raises
    ------
    ValueError
        For non-finite or negative gains, or a run above the memory limit
        (:func:`experiment_memory`), before anything is simulated.
    """
    experiment_memory(road.t.size, plants, actuator=actuator, valve_lag=valve_lag,
                      compensation=compensation)
    results: dict[str, SimulationResult] = {}
    timings = {}
    for label in plants:
        active = label == "active"
        law = None
        if active and controller == "pd":
            gains = _check_gains(gains)
            if actuator != "force":
                raise SettingError("controller='pd' commands forces: use actuator='force'",
                                   "controller", "actuator")
            law = corner_feedback(build_plant(True, actuator, valve_lag, compensation),
                                  gains=tuple(gains))
        t0 = time.perf_counter()
        sim = Simulator(active, actuator, valve_lag, compensation, law, compile)
        t1 = time.perf_counter()
        results[label] = sim.run(road, parameters, torque_x=torque_x, torque_y=torque_y)
        timings[label] = {"build_s": t1 - t0, "run_s": time.perf_counter() - t1}
    return results, timings


def _check_gains(gains: Sequence[float]) -> tuple[float, float]:
    try:
        kp, kd = gains
    except (TypeError, ValueError):
        raise SettingError(f"gains expects two numbers (k_p, k_d), got {gains!r}",
                           "gains") from None
    try:
        return (require_non_negative("gains k_p", kp, "N/m"),
                require_non_negative("gains k_d", kd, "N s/m"))
    except ValueError as exc:
        raise SettingError(str(exc), "gains") from None


def experiment_summary(command: str, road: RoadProfile, results: dict[str, SimulationResult],
                       timings: dict[str, dict[str, float]], parameters: Parameters,
                       torque_x: float = 0.0, torque_y: float = 0.0) -> dict[str, Any]:
    """The JSON record of an experiment.

    Parameters
    ----------
    command : str
        The command line that ran it.
    road : RoadProfile
        The road.
    results : dict of str to SimulationResult
        The runs by plant label, as :func:`run_plants` returns them.
    timings : dict of str to dict
        ``{"build_s", "run_s"}`` per plant [s], as :func:`run_plants` returns them.
    parameters : Parameters
        The plant parameters.
    torque_x, torque_y : float
        Roll and pitch torques [N m].

    Returns
    -------
    dict
        JSON-serialisable: command, road, torques, per-plant settings, metrics,
        flags and timings, parameters and package versions.
    """
    return {
        "command": command,
        "road": {"name": road.name, "settings": road.settings, "dt": road.dt,
                 "duration": road.duration},
        "torques": {"T_x": torque_x, "T_y": torque_y},
        "results": {label: {"settings": {k: v for k, v in r.settings.items() if k != "parameters"},
                            "metrics": r.metrics(), "flags": r.flags(), "timing": timings[label]}
                    for label, r in results.items()},
        "parameters": parameters.to_flat(),
        "versions": package_versions(),
    }


def _columns(results: dict[str, SimulationResult]) -> dict[str, np.ndarray]:
    first = next(iter(results.values()))
    cols = {"t": first.t}
    for label, res in results.items():
        prefix = f"{label}_" if len(results) > 1 else ""
        for j, name in enumerate(res.output_names):
            cols[prefix + name] = res.outputs[:, j]
    return cols


def _mat_variables(cols: dict[str, np.ndarray], results: dict[str, SimulationResult],
                   road: RoadProfile | None) -> dict[str, Any]:
    """``timeseries.mat``: the CSV's columns, the road and the unit of every variable."""
    variables: dict[str, Any] = {k.replace(".", "_"): v for k, v in cols.items()}
    names = {n for res in results.values() for n in res.output_names}
    units = {"t": "s"}
    for key in cols:
        if key == "t":
            continue
        base = next((n for n in sorted(names, key=len, reverse=True)
                     if key == n or key.endswith("_" + n)), key)
        units[key.replace(".", "_")] = signal_units(base) or "-"
    if road is not None:
        variables["road_t"] = np.asarray(road.t, float)
        units["road_t"] = "s"
        for i in range(road.height.shape[1]):
            variables[f"road_u_r{i + 1}"] = np.asarray(road.height[:, i], float)
            variables[f"road_du_r{i + 1}"] = np.asarray(road.rate[:, i], float)
            units[f"road_u_r{i + 1}"], units[f"road_du_r{i + 1}"] = "m", "m/s"
    variables["units"] = units
    return variables


def write_experiment(out: str | Path, summary: dict[str, Any],
                     results: dict[str, SimulationResult], plot_title: str | None = None,
                     lock: bool = True, road: RoadProfile | None = None) -> Path:
    """Write an experiment's files into one result set.

    ``result.json``, ``timeseries.csv``, ``timeseries.mat`` and, with a
    ``plot_title``, ``responses.png`` go into the folder ``out``, each file
    atomically, then :data:`MANIFEST` (their sizes and digests) last, so a
    reader never takes a mixture of two runs for one. ``timeseries.mat`` holds
    the columns of the CSV (``.`` in a name becomes ``_``), a struct ``units``
    (the unit of every variable, SI) and, with a ``road``, ``road_t`` [s],
    ``road_u_r1`` .. ``road_u_r4`` [m] and ``road_du_r1`` .. ``road_du_r4`` [m/s].

    Parameters
    ----------
    out : str or pathlib.Path
        The folder (created if missing).
    summary : dict
        :func:`experiment_summary`, written as ``result.json``.
    results : dict of str to SimulationResult
        The runs by plant label, as :func:`run_plants` returns them.
    plot_title : str, optional
        Title of ``responses.png``; without it no figure is drawn.
    lock : bool
        Lock the folder while writing (:class:`model.workbench.outputs.FolderLock`,
        default); pass ``False`` when the caller holds the lock.
    road : RoadProfile, optional
        The road of the runs, added to ``timeseries.mat``.

    Returns
    -------
    pathlib.Path
        ``out``.

    Raises
    ------
    ValueError
        If ``out`` is a file, lies under a file, is not writable, or is in use
        by another run.
    """
    if lock:
        with FolderLock(out):
            return write_experiment(out, summary, results, plot_title, lock=False,
                                    road=road)
    out = Path(out)
    cols = _columns(results)
    files = {"result.json": json_bytes(summary), "timeseries.csv": csv_bytes(cols),
             "timeseries.mat": mat_bytes(_mat_variables(cols, results, road))}
    if plot_title is not None:
        from model.plots import plot_responses
        fig = plot_responses(results, title=plot_title)
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=110)
        files["responses.png"] = buf.getvalue()
    write_file_set(out, files, MANIFEST, {"command": summary.get("command")})
    return out


def summary_lines(road: RoadProfile, results: dict[str, SimulationResult],
                  timings: dict[str, dict[str, float]]) -> list[str]:
    """The printed summary of an experiment.

    Parameters
    ----------
    road : RoadProfile
        The road.
    results : dict of str to SimulationResult
        The runs by plant label, as :func:`run_plants` returns them.
    timings : dict of str to dict
        ``{"build_s", "run_s"}`` per plant [s], as :func:`run_plants` returns them.

    Returns
    -------
    list of str
        The road, peak and RMS of :data:`SUMMARY_OUTPUTS` (each row with its SI
        unit, :func:`model.dynamics.output_units`), valve and limit warnings
        and timings per plant.
    """
    lines = [f"road {road.name} {json.dumps(road.settings)}, {road.duration:.3f} s at "
             f"h = {road.dt * 1e3:.4f} ms"]
    lines.append(f"{'output [unit]':18s}" + "".join(f" {lab + ' peak':>14s} {lab + ' rms':>14s}"
                                                    for lab in results))
    for name in SUMMARY_OUTPUTS:
        row = f"{name + ' [' + output_units(name) + ']':18s}"
        for r in results.values():
            m = r.metrics([name])[name]
            row += f" {m['peak']:14.5g} {m['rms']:14.5g}"
        lines.append(row)
    for label, r in results.items():
        flags = r.flags()
        if any(flags[k] for k in ("valve_saturated", "sqrt_clamped")):
            lines.append(f"warning ({label}): fraction of time valve saturated "
                         f"{flags['valve_saturated']:.3f}, sqrt floored "
                         f"{flags['sqrt_clamped']:.3f}")
        if any(flags[k] for k in ("relief_active", "on_stop", "airborne")):
            lines.append(f"limits ({label}): fraction of time relief open "
                         f"{flags['relief_active']:.3f} (peak |P_L|/P_s "
                         f"{flags['pressure_peak_ratio']:.3f}), on a stop {flags['on_stop']:.3f}, "
                         f"a wheel airborne {flags['airborne']:.3f}")
        lines.append(f"{label}: built in {timings[label]['build_s']:.2f} s, ran in "
                     f"{timings[label]['run_s']:.3f} s")
    return lines
