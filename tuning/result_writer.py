"""The writer of ``abc_result.json`` and its result set, from a finished tuning job.

:func:`write_result_files` writes what ``python -m tuning.abc`` leaves in its
folder (``abc_result.json``, ``centres.csv``, ``abc_result.mat``, the PDF
report, then the manifest) with the names, schema and version of
:mod:`tuning.results`, which reads them back; :func:`result_record` is the
content of ``abc_result.json``. :func:`write_point_result` writes one chosen
design (a Pareto point) as a result set the same readers take.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from model.controllers.abcf import CONTROLLED_POINTS, N_CENTRES, N_CONTROLLERS
from model.controllers.lqr import PLANT_STATE_NAMES, gain_on_plant_states
from model.dynamics import signal_units
from model.workbench.files import csv_bytes, jsonable, mat_bytes, package_versions
from model.workbench.outputs import write_file_set

from tuning.controllers import ControllerSet, controllers_mat_variables
from tuning.results import (CENTRES_CSV_NAME, MANIFEST_NAME, REPORT_NAME, RESULT_MAT_NAME,
                            RESULT_NAME, RESULT_SET, SCHEMA, SCHEMA_VERSION, STATUS_OK)

if TYPE_CHECKING:  # the writer takes a job; the reader (tuning.results) knows nothing of it
    from tuning.outcome import TuningJob

__all__ = ["result_record", "write_result_files", "write_point_result"]


def result_record(job: "TuningJob", command: str = "",
                  wall_time: dict[str, float] | None = None) -> dict[str, Any]:
    """The content of ``abc_result.json`` for a finished job.

    Parameters
    ----------
    job : TuningJob
        From :func:`tuning.job.run_job`.
    command : str
        The command line that ran the job.
    wall_time : dict, optional
        ``{"build": s, "tuning_total": s, "total": s}`` [s]; default the
        job's build and tuning times.

    Returns
    -------
    dict
        The entries in the order written: ``schema``, ``schema_version``, ``status``,
        ``command``, ``centres`` (by controller and centre name),
        ``centres_table3_layout`` (7 rows of 5), ``history_best_cost``,
        ``objective``, ``passive_ise``, ``tuned_ise``,
        ``improvement_over_passive``, ``paper_table3_in_this_loop``,
        ``stats``, ``message``, ``settings``, ``parameters``, ``seed``,
        ``versions``, ``wall_time_s``; an online training (:mod:`tuning.online`)
        adds ``settings.training = "online"`` and ``online`` (the periods'
        costs and the displacement traces of the first and last periods).
    """
    result, settings = job.result, job.settings
    if wall_time is None:
        wall_time = {"build": job.build_time, "tuning_total": job.tuning_time}
    status = getattr(result, "status", STATUS_OK)
    controller = getattr(settings, "controller", "abcf")
    ok = status == STATUS_OK
    abcf = ok and controller == "abcf"
    record = {
        "schema": SCHEMA,
        "schema_version": SCHEMA_VERSION,
        "status": status,
        "command": command,
        "centres": _centres_by_controller(result.centres) if abcf else None,
        "centres_table3_layout": result.centres.T.tolist() if abcf else None,
        "history_best_cost": result.history.tolist(),
        "objective": settings.objective,
        "passive_ise": dict(zip(CONTROLLED_POINTS, result.passive_ise.tolist())),
        "tuned_ise": dict(zip(CONTROLLED_POINTS, result.ise.tolist())),
        "improvement_over_passive": job.tuned,
        ("bryson_in_this_loop" if controller == "lqr" else "paper_table3_in_this_loop"):
            job.table3,
        "stats": result.stats,
        "message": result.message,
        "settings": settings.to_dict(),
        "parameters": job.parameters.to_flat(),
        "seed": settings.seed,
        "versions": package_versions(),
        "wall_time_s": dict(wall_time),
        "processes": int(getattr(result, "processes", 1)),
        "controller": controller,
    }
    if controller == "lqr":
        record.update(_lqr_entries(job, ok))
    online = getattr(job, "online", None)
    if online is not None:  # the online training (eq. 19): its mode, periods and traces
        record["settings"]["training"] = "online"
        record["online"] = online.to_dict()
    return record


def _lqr_entries(job: "TuningJob", ok: bool) -> dict[str, Any]:
    """The LQR entries of a result (weights, their log10 values, gain, force bound)."""
    result, st = job.result, job.settings.lqr
    gain = result.gain if ok else None
    return {
        "lqr_weights": result.weights.to_dict() if ok and result.weights is not None else None,
        "lqr_log10_weights": (dict(zip(st.names, np.asarray(result.best_per_cycle[-1],
                                                            float).tolist())) if ok else None),
        "lqr_gain": None if gain is None else np.asarray(gain).tolist(),
        "lqr_state_names": list(job.loop.designer.state_names),
        "lqr_design_model": st.model,
        "force_bound_N": st.force_bound,
    }


def _settings_json(record: dict[str, Any]) -> str:
    """The run's settings as the JSON text of ``abc_result.json``'s ``settings``."""
    return json.dumps(jsonable(record["settings"]), allow_nan=False)


def _lqr_mat(job: "TuningJob", record: dict[str, Any]) -> dict[str, Any]:
    """The LQR's ``.mat`` variables beside ``K``: state names and units, the gain in the linear
    model's state order, the force bound, the law and the settings."""
    cell = lambda names: np.array(list(names), dtype=object).reshape(-1, 1)  # noqa: E731
    names = list(record["lqr_state_names"])
    bound = float(record["force_bound_N"])
    max_force = float(job.parameters.hydraulics.max_force)
    return {
        "K_state_names": cell(names),
        "K_state_units": cell(signal_units(n) for n in names),
        "K_input_names": cell(f"F_d{i + 1}" for i in range(N_CONTROLLERS)),
        "K_linear": gain_on_plant_states(np.asarray(job.result.gain, float), names),
        "linear_state_names": cell(PLANT_STATE_NAMES),
        "linear_state_units": cell(signal_units(n) for n in PLANT_STATE_NAMES),
        "force_bound_N": bound, "max_force_N": max_force,
        "law": ("F_d = min(max(-K x, -F_max), F_max) [N], F_max = min(force_bound_N, "
                "max_force_N), x the states K_state_names (units K_state_units; tyre_defl_i = "
                "z_us_i - u_r_i, v_us_i = dz_us_i; pressures p_L in MPa); on a flat road "
                "F_d = -K_linear x_lin with x_lin the linear model's states "
                "(linear_state_names, python -m analysis.linearize), so the closed loop is "
                "A - B*K_linear"),
        "sign_convention": ("F_d,i is the desired force of actuator i [N]; a positive force "
                            "pushes the body up and the wheel (or the seat) down "
                            "(docs/model.md); the LQR commands all five directly, with no "
                            "sign flip at the seat"),
        "settings_json": _settings_json(record),
    }


def _centres_by_controller(centres: np.ndarray) -> dict[str, dict[str, float]]:
    """(5, 7) centres [N] as ``{"controller_i": {"ck": value}}``."""
    return {f"controller_{i + 1}": {f"c{k + 1}": float(centres[i, k]) for k in range(N_CENTRES)}
            for i in range(N_CONTROLLERS)}


def _centres_csv(centres: np.ndarray) -> bytes:
    """``centres.csv``: one row per centre, one column per controller."""
    cols: dict[str, Any] = {"centre": np.arange(1, N_CENTRES + 1)}
    cols.update({f"controller_{i + 1}": centres[i] for i in range(N_CONTROLLERS)})
    return csv_bytes(cols)


def write_result_files(out: str | Path, job: "TuningJob", command: str = "",
                       wall_time: dict[str, float] | None = None,
                       report: bytes | None = None) -> list[Path]:
    """Write the result set into ``out``: ``abc_result.json``, ``centres.csv``,
    ``abc_result.mat``, ``abc_report.pdf`` (when ``report`` is given), then
    the manifest.

    Written by :func:`model.workbench.outputs.write_file_set`: every new file under a
    temporary name first (a full disk or any error stops there, the earlier
    set intact), a manifest marked incomplete, the renames, members of
    :data:`tuning.results.RESULT_SET` not written this time removed (the PDF without
    ``report``; CSV, MAT and PDF of a run without a finite cost), and the
    complete manifest last. A reader therefore sees the whole earlier set,
    the whole new one, or (killed during the renames) is told the set is
    incomplete. The arguments are those of :func:`result_record`;
    ``report`` is the PDF's content.

    Parameters
    ----------
    out : str or Path
        The output folder (made if missing).
    job : TuningJob
        A finished job (:func:`tuning.job.run_job`).
    command : str
        The command line that ran the job.
    wall_time : dict, optional
        Wall times [s], as for :func:`result_record`.
    report : bytes, optional
        The content of ``abc_report.pdf``.

    Returns
    -------
    list of Path
        The files written, in the order above (manifest excluded).
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    result = job.result
    record = result_record(job, command, wall_time)
    files: dict[str, bytes] = {
        RESULT_NAME: (json.dumps(jsonable(record), indent=2, allow_nan=False) + "\n").encode()}
    if record["status"] == STATUS_OK and record["controller"] == "lqr":
        files[RESULT_MAT_NAME] = mat_bytes({"K": np.asarray(result.gain, float),
                                             "log10_weights": result.best_per_cycle[-1],
                                             "history": result.history,
                                             "best_per_cycle": result.best_per_cycle,
                                             "passive_ise": result.passive_ise,
                                             "tuned_ise": result.ise,
                                             **_lqr_mat(job, record)})
        if report is not None:
            files[REPORT_NAME] = report
    elif record["status"] == STATUS_OK:
        files[CENTRES_CSV_NAME] = _centres_csv(result.centres)
        cs = ControllerSet(result.centres, job.settings.closed_loop.gains(),
                           job.settings.closed_loop)
        files[RESULT_MAT_NAME] = mat_bytes({"centres": result.centres.T,
                                             "history": result.history,
                                             "passive_ise": result.passive_ise,
                                             "tuned_ise": result.ise,
                                             **controllers_mat_variables(cs),
                                             "settings_json": _settings_json(record)})
        if report is not None:
            files[REPORT_NAME] = report
    info = {"command": command, "seed": job.settings.seed, "status": record["status"],
            "controller": record["controller"]}
    write_file_set(out, files, MANIFEST_NAME, info, members=RESULT_SET)
    return [out / name for name in files]


def write_point_result(out: str | Path, controller: str, settings: dict[str, Any],
                       source: dict[str, Any], centres: np.ndarray | None = None,
                       lqr: dict[str, Any] | None = None, command: str = "") -> list[Path]:
    """Write one chosen design (e.g. a Pareto point) as a result set the readers take.

    The ``abc_result.json`` holds what :func:`tuning.results.read_result` (ABCF) or
    :func:`tuning.results.read_lqr_result` (LQR) read: the centres, or the LQR weights, force
    bound and design model, the tuning settings, and ``source`` (where the
    design comes from, e.g. the Pareto file, the point's index and its terms);
    no history or training statistics, since no tuning run made it. Written as
    :func:`write_result_files` writes a run's set (with ``centres.csv`` for
    ABCF), the manifest last.

    Parameters
    ----------
    out : str or Path
        The output folder (made if missing).
    controller : {"abcf", "lqr"}
        What the design is: ABCF centres or LQR weights.
    settings : dict
        The tuning settings of the design (``TuningSettings.to_dict()``).
    source : dict
        JSON-ready description of the design's origin.
    centres : ndarray, shape (5, 7), optional
        ABCF output centres [N].
    lqr : dict, optional
        ``{"weights": {name: value}, "force_bound_N": float, "design_model": str}``.
    command : str
        The command line, recorded in the result.

    Returns
    -------
    list of Path
        The files written (manifest excluded).
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    record: dict[str, Any] = {"schema": SCHEMA, "schema_version": SCHEMA_VERSION,
                              "status": STATUS_OK, "command": command,
                              "controller": controller, "source": source,
                              "message": f"a chosen design ({source.get('kind', 'design')}), "
                                         f"not a tuning run", "settings": settings,
                              "seed": settings.get("seed"), "versions": package_versions()}
    files: dict[str, bytes] = {}
    if controller == "abcf":
        c = np.asarray(centres, float)
        if c.shape != (N_CONTROLLERS, N_CENTRES) or not np.all(np.isfinite(c)):
            raise ValueError(f"centres must be finite, shape ({N_CONTROLLERS}, {N_CENTRES})")
        record["centres"] = _centres_by_controller(c)
        record["centres_table3_layout"] = c.T.tolist()
        files[CENTRES_CSV_NAME] = _centres_csv(c)
    elif controller == "lqr" and lqr is not None:
        record.update({"lqr_weights": dict(lqr["weights"]),
                       "force_bound_N": float(lqr["force_bound_N"]),
                       "lqr_design_model": lqr.get("design_model", "reduced")})
    else:
        raise ValueError(f"controller must be 'abcf' (with centres) or 'lqr' (with lqr), "
                         f"got {controller!r}")
    files[RESULT_NAME] = (json.dumps(jsonable(record), indent=2, allow_nan=False)
                          + "\n").encode()
    write_file_set(out, files, MANIFEST_NAME, {"command": command, "status": STATUS_OK,
                                               "controller": controller}, members=RESULT_SET)
    return [out / name for name in files]
