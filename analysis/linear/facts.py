"""Facts of the LQR design that docs/lqr.md quotes, computed and written as JSON.

:func:`design_facts` gathers, for the default parameters: the linearisation check of
:func:`analysis.linear.checks.bump_agreement`; the stability of the designs (the
Bryson gain on the full 21-state plant with friction, continuous and sampled; the
design on all 21 states, whose force-loop pole is too fast for the sampling); the
gain's structure (the corners' skyhook terms, the seat actuator's spring cancellation
and damper); the closed-loop modes of the design model; and the design variants on the
nonlinear plant over the training road (:func:`design_variants`).
:func:`write_design_facts` writes them (``lqr_facts.json``, :data:`FACTS_SCHEMA_VERSION`);
``python -m analysis.lqr_facts`` is the command line.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from model.controllers.lqr import LQRDesign, closed_loop_poles, design_lqr, lqr_controller
from model.controllers.lqr_weights import LQRWeights
from model.dynamics import build_plant
from model.feedback import CONTROLLED_POINTS
from model.parameters import Parameters
from model.roads.profiles import training_road
from model.simulation import Simulator
from model.workbench.files import write_json
from model.workbench.reading import read_json_file

from analysis.linear.checks import bump_agreement
from analysis.linear.modes import modal_table
from analysis.linear.system import linear_system

__all__ = ["FACTS_FILE", "FACTS_SCHEMA_VERSION", "SAMPLE_TIME", "DESIGN_VARIANTS",
           "wheel_heave_names", "stability", "gain_structure", "closed_loop_modes",
           "design_variants", "design_facts", "write_design_facts", "read_design_facts"]

FACTS_FILE = "lqr_facts.json"
"""The file :func:`write_design_facts` writes."""

FACTS_SCHEMA_VERSION = 1
"""Version of :data:`FACTS_FILE`'s layout."""

SAMPLE_TIME = 1e-3
"""The simulator's step [s]: the law is sampled and held over it."""

DESIGN_VARIANTS: tuple[tuple[str, Mapping[str, Any]], ...] = (
    ("default", {}),
    ("hrovat", {"weights": LQRWeights(heave=None, seat=None, pitch=None, roll=None)}),
    ("heave_seat_0.005", {"weights": LQRWeights(heave=0.005, seat=0.005)}),
    ("force_500", {"weights": LQRWeights(force=500.0)}),
    ("force_2000", {"weights": LQRWeights(force=2000.0)}),
    ("friction", {"friction": True}),
    ("full", {"model": "full"}),
)
"""The designs of :func:`design_variants`: name and the arguments of
:func:`model.controllers.lqr.design_lqr` (the Bryson weights; the Hrovat set only, without
the heave, seat and angle weights; heave and seat at 5 mm; the force at 500 N and 2 kN;
the friction linearised in the design; the design on all 21 states)."""

_CORNERS = 4


def wheel_heave_names(state_names: tuple[str, ...]) -> tuple[str, ...]:
    """The design's states with the tyre deflections read as the wheel heaves.

    Parameters
    ----------
    state_names : tuple of str
        :attr:`model.controllers.lqr.LQRDesign.state_names`.

    Returns
    -------
    tuple of str
        ``tyre_defl<i>`` replaced by ``z_us<i>`` (on a flat road they are equal).
    """
    return tuple(n.replace("tyre_defl", "z_us") for n in state_names)


def _worst(poles: np.ndarray) -> float:
    return float(np.max(poles.real))


def stability(design: LQRDesign, full: LQRDesign, sample_time: float = SAMPLE_TIME
              ) -> dict[str, float]:
    """The stability facts of the reduced design and of the design on all 21 states.

    Parameters
    ----------
    design : LQRDesign
        The design on the reduced model (the default).
    full : LQRDesign
        The design on all 21 states (``model="full"``).
    sample_time : float
        Sample-and-hold period [s].

    Returns
    -------
    dict
        ``design_fastest_pole`` (largest ``|p|`` of the design model's closed loop
        [1/s]), ``force_loop_rate`` (``1/tau_F + beta`` [1/s]), ``full_plant_real_max``
        and ``full_plant_sampled_real_max`` (largest real part of the 21-state plant
        with friction closed by the reduced gain, continuous and sampled [1/s]),
        ``full_design_fastest_pole`` (largest ``|p|`` of the 21-state design [1/s],
        with ``full_design_fastest_real`` its real part) and
        ``full_design_sampled_z_max`` (largest ``|z|`` of that design sampled and held).
    """
    h = design.parameters.hydraulics
    fastest = int(np.argmax(np.abs(full.poles)))
    sampled = closed_loop_poles(full, sample_time=sample_time)
    return {"sample_time_s": float(sample_time),
            "design_fastest_pole": float(np.max(np.abs(design.poles))),
            "force_loop_rate": float(1.0 / h.tau_F + h.beta),
            "full_plant_real_max": _worst(closed_loop_poles(design)),
            "full_plant_sampled_real_max": _worst(closed_loop_poles(design,
                                                                    sample_time=sample_time)),
            "full_design_fastest_pole": float(np.abs(full.poles[fastest])),
            "full_design_fastest_real": float(full.poles[fastest].real),
            "full_design_sampled_z_max": float(math.exp(_worst(sampled) * sample_time))}


def gain_structure(design: LQRDesign) -> dict[str, Any]:
    """The gain as the page describes it: signed coefficients of ``F_d = -K x``.

    Parameters
    ----------
    design : LQRDesign
        A design on the reduced model.

    Returns
    -------
    dict
        ``state_names``; ``coefficients`` (``-K``, rows ``F_d1..F_d5``, N per
        state unit); ``heave`` and ``heave_rate`` (the ``z_c`` [N/m] and ``dz_c``
        [N s/m] coefficients of the corners 1-4); ``tyre_max`` and ``wheel_rate_max``
        (largest ``|K|`` of the corners on the tyre deflections [N/m] and the wheel
        rates [N s/m]); for the seat actuator: ``seat_body`` (its ``z_c`` coefficient
        [N/m]), ``seat_roll_arm`` and ``seat_pitch_arm`` (its roll and pitch
        coefficients over it [m], against the seat's arms ``seat_arms`` of
        ``z_s5 = z_c + arm_roll roll + arm_pitch pitch``), ``seat_heave`` (``z_us5``
        [N/m]), ``seat_rate`` (``v_us5`` [N s/m]), ``seat_spring`` (``k_s5`` [N/m]).
    """
    names = design.state_names
    C = -np.asarray(design.K, float)
    j = {n: i for i, n in enumerate(names)}
    v = design.parameters.vehicle
    tyre = [j[f"tyre_defl{i}"] for i in range(1, _CORNERS + 1)]
    rates = [j[f"v_us{i}"] for i in range(1, _CORNERS + 1)]
    seat = C[_CORNERS]
    return {"state_names": list(names), "coefficients": C.tolist(),
            "heave": C[:_CORNERS, j["z_c"]].tolist(),
            "heave_rate": C[:_CORNERS, j["dz_c"]].tolist(),
            "tyre_max": float(np.max(np.abs(C[:_CORNERS][:, tyre]))),
            "wheel_rate_max": float(np.max(np.abs(C[:_CORNERS][:, rates]))),
            "seat_body": float(seat[j["z_c"]]),
            "seat_roll_arm": float(seat[j["roll"]] / seat[j["z_c"]]),
            "seat_pitch_arm": float(seat[j["pitch"]] / seat[j["z_c"]]),
            "seat_arms": [float(v.roll_arms[-1]), float(v.pitch_arms[-1])],
            "seat_heave": float(seat[j["z_us5"]]),
            "seat_rate": float(seat[j["v_us5"]]),
            "seat_spring": float(v.k_s[-1])}


def closed_loop_modes(design: LQRDesign) -> list[dict[str, Any]]:
    """The modes of the design model closed by its gain.

    Parameters
    ----------
    design : LQRDesign
        A design.

    Returns
    -------
    list of dict
        :func:`analysis.linear.modes.modal_table` rows of ``A - B K``, the tyre
        deflections read as the wheel heaves (:func:`wheel_heave_names`).
    """
    return modal_table(design.A - design.B @ design.K, wheel_heave_names(design.state_names))


def _measures(res: Any) -> dict[str, float]:
    m = res.metrics()
    forces = [name for name in res.output_names if name.startswith("F_h")]
    return {"ise": float(sum(m[s]["ise"] for s in CONTROLLED_POINTS)),
            "acc_body_rms": float(m["acc_body"]["rms"]),
            "acc_seat_rms": float(m["acc_seat"]["rms"]),
            "force_max": float(max((np.max(np.abs(res.output(f))) for f in forces),
                                   default=0.0)),
            "valve_saturated": float(res.flags().get("valve_saturated", 0.0))}


def design_variants(parameters: Parameters | None = None) -> dict[str, dict[str, float]]:
    """The designs of :data:`DESIGN_VARIANTS` and the passive vehicle on the training road.

    Parameters
    ----------
    parameters : Parameters, optional
        Plant and design parameters (default: the paper's).

    Returns
    -------
    dict
        By name (``passive``, the names of :data:`DESIGN_VARIANTS` and ``wheel_heaves``: the
        default gain fed the absolute wheel heaves instead of the tyre deflections):
        ``ise`` (eq. 20's ISE of the five controlled points summed [m^2 s]),
        ``acc_body_rms`` and ``acc_seat_rms`` [m/s^2], ``force_max`` (largest
        ``|F_h|`` of the five actuators [N]) and ``valve_saturated`` (fraction of the
        time any valve is at its limit). Each run starts at the zero state (the rest
        of the passive vehicle and of the LQR) on :func:`model.roads.profiles.training_road`,
        commands limited at ``A_p P_s`` only.
    """
    parameters = parameters or Parameters()
    road = training_road()
    out = {"passive": _measures(Simulator(active=False).run(road, parameters))}
    default = design_lqr(parameters)
    sim = Simulator(active=True, controller=lqr_controller(default))
    for name, kwargs in DESIGN_VARIANTS:
        design = design_lqr(parameters, **kwargs)
        if design.K.shape == default.K.shape:
            res = sim.run(road, parameters, theta=design.K.ravel())
        else:
            res = Simulator(active=True, controller=lqr_controller(design)).run(road, parameters)
        out[name] = _measures(res)
    heaves = replace(default, state_names=wheel_heave_names(default.state_names))
    out["wheel_heaves"] = _measures(
        Simulator(active=True, controller=lqr_controller(heaves)).run(road, parameters))
    return out


def design_facts(parameters: Parameters | None = None) -> dict[str, Any]:
    """Every fact of :mod:`analysis.linear.facts` for one parameter set.

    Parameters
    ----------
    parameters : Parameters, optional
        Plant and design parameters (default: the paper's).

    Returns
    -------
    dict
        ``schema_version``, ``bump`` (:func:`analysis.linear.checks.bump_agreement`),
        ``stability`` (:func:`stability`), ``gain`` (:func:`gain_structure`),
        ``closed_loop_modes`` (:func:`closed_loop_modes`), ``passive_seat_hz`` (the
        passive plant's mode dominated by the seat at rest [Hz]) and ``variants``
        (:func:`design_variants`).
    """
    parameters = parameters or Parameters()
    design = design_lqr(parameters)
    full = design_lqr(parameters, model="full")
    passive = modal_table(linear_system(build_plant(active=False), parameters))
    seat = [m["frequency_hz"] for m in passive if m["dominant"] == "z_us5"]
    return {"schema_version": FACTS_SCHEMA_VERSION,
            "bump": bump_agreement(parameters=parameters),
            "stability": stability(design, full),
            "gain": gain_structure(design),
            "closed_loop_modes": closed_loop_modes(design),
            "passive_seat_hz": float(seat[0]) if seat else math.nan,
            "variants": design_variants(parameters)}


def write_design_facts(facts: Mapping[str, Any], out: str | Path) -> Path:
    """Write :func:`design_facts` as ``<out>/lqr_facts.json``, atomically.

    Parameters
    ----------
    facts : mapping
        What :func:`design_facts` returned.
    out : str or Path
        The output folder (created if missing).

    Returns
    -------
    Path
        The file written.
    """
    return write_json(Path(out) / FACTS_FILE, dict(facts))


def read_design_facts(path: str | Path) -> dict[str, Any]:
    """Read a file written by :func:`write_design_facts`.

    Parameters
    ----------
    path : str or Path
        The file, or the folder holding :data:`FACTS_FILE`.

    Returns
    -------
    dict
        Its content.

    Raises
    ------
    ValueError
        When it is not JSON of :data:`FACTS_SCHEMA_VERSION`.
    """
    path = Path(path)
    if path.is_dir():
        path = path / FACTS_FILE
    data = read_json_file(path, "LQR facts file", 2**28)
    if not isinstance(data, dict) or data.get("schema_version") != FACTS_SCHEMA_VERSION:
        raise ValueError(f"{path} is not an LQR facts file of schema version "
                         f"{FACTS_SCHEMA_VERSION}")
    return data
