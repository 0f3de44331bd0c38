"""The result files of ``python -m tuning.abc``: the schema, writer and reader of ``abc_result.json``.

This module is the one place that knows the layout of the file; the tuning
run writes it through :func:`write_result_files` (with ``centres.csv`` and
``abc_result.mat``) and every reader (the analysis commands, notebooks) goes
through :func:`read_result`. docs/tuning.md lists the entries.

The file carries ``"schema": "abcf-suspension/abc_result"`` and
``"schema_version"`` (:data:`SCHEMA_VERSION`). A file without them is of the
earlier layout (version 0, the same entries) and is read; a file of another
schema or of a newer version is refused with a one-line message naming it.
Non-finite numbers are written as the strings ``"inf"``, ``"-inf"`` and
``"nan"`` (:func:`model.files.jsonable`), as everywhere in the project.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from fuzzy.abcf import CONTROLLED_POINTS, N_CENTRES, N_CONTROLLERS, ClosedLoopSettings
from fuzzy.settings import FuzzySettings
from model.files import package_versions, write_csv, write_json, write_mat

if TYPE_CHECKING:  # the writer takes a job; the reader stays free of the tuning machinery
    from .job import TuningJob

__all__ = ["AbcResult", "read_result", "load_abc_result", "result_record",
           "write_result_files", "RESULT_NAME", "CENTRES_CSV_NAME", "RESULT_MAT_NAME", "SCHEMA",
           "SCHEMA_VERSION"]

RESULT_NAME = "abc_result.json"
"""File name of the result in a run's output folder."""
CENTRES_CSV_NAME = "centres.csv"
"""File name of the centres as CSV (one column per controller)."""
RESULT_MAT_NAME = "abc_result.mat"
"""File name of the MATLAB copy (centres in Table 3 layout, history, ISEs)."""
SCHEMA = "abcf-suspension/abc_result"
"""Value of the ``"schema"`` entry of an ``abc_result.json``."""
SCHEMA_VERSION = 1
"""Layout version written; 0 stands for files written before the field existed."""


@dataclass(frozen=True)
class AbcResult:
    """What an ``abc_result.json`` holds, read and checked.

    Attributes
    ----------
    centres : ndarray, shape (5, 7)
        Tuned output centres [N], controller by controller.
    closed_loop : ClosedLoopSettings
        The closed-loop settings the centres were tuned with.
    command, message : str
        The command line of the run and the optimiser's final message.
    stats : dict
        Run statistics (simulations, rejected candidates, ...).
    improvement, table3 : dict
        The tuned centres' and the paper's Table 3's improvement over
        passive on the training road, as evaluated by the run.
    data : dict
        The whole file as read.
    path : Path or None
        Where it was read from.
    schema_version : int
        Layout version of the file (0: written before the field existed).
    """

    centres: np.ndarray
    closed_loop: ClosedLoopSettings
    command: str = ""
    message: str = ""
    stats: dict = field(default_factory=dict)
    improvement: dict = field(default_factory=dict)
    table3: dict = field(default_factory=dict)
    data: dict = field(default_factory=dict)
    path: Path | None = None
    schema_version: int = SCHEMA_VERSION


def _is_table3_layout(value: Any) -> bool:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return False
    return arr.shape == (N_CENTRES, N_CONTROLLERS)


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
        The entries in the order written: ``schema``, ``schema_version``,
        ``command``, ``centres`` (by controller and centre name),
        ``centres_table3_layout`` (7 rows of 5), ``history_best_cost``,
        ``objective``, ``passive_ise``, ``tuned_ise``,
        ``improvement_over_passive``, ``paper_table3_in_this_loop``,
        ``stats``, ``message``, ``settings``, ``parameters``, ``seed``,
        ``versions``, ``wall_time_s``.
    """
    result, settings = job.result, job.settings
    if wall_time is None:
        wall_time = {"build": job.build_time, "tuning_total": job.tuning_time}
    return {
        "schema": SCHEMA,
        "schema_version": SCHEMA_VERSION,
        "command": command,
        "centres": {f"controller_{i + 1}": {f"c{k + 1}": float(result.centres[i, k])
                                            for k in range(N_CENTRES)}
                    for i in range(N_CONTROLLERS)},
        "centres_table3_layout": result.centres.T.tolist(),
        "history_best_cost": result.history.tolist(),
        "objective": settings.objective,
        "passive_ise": dict(zip(CONTROLLED_POINTS, result.passive_ise.tolist())),
        "tuned_ise": dict(zip(CONTROLLED_POINTS, result.ise.tolist())),
        "improvement_over_passive": job.tuned,
        "paper_table3_in_this_loop": job.table3,
        "stats": result.stats,
        "message": result.message,
        "settings": settings.to_dict(),
        "parameters": job.parameters.to_flat(),
        "seed": settings.seed,
        "versions": package_versions(),
        "wall_time_s": dict(wall_time),
    }


def write_result_files(out: str | Path, job: "TuningJob", command: str = "",
                       wall_time: dict[str, float] | None = None) -> list[Path]:
    """Write ``abc_result.json``, ``centres.csv`` and ``abc_result.mat`` into ``out``.

    Each file is written atomically; ``out`` is created. The arguments are
    those of :func:`result_record`.

    Returns
    -------
    list of Path
        The files written, in the order above.
    """
    out = Path(out)
    result = job.result
    cols: dict[str, Any] = {"centre": np.arange(1, N_CENTRES + 1)}
    cols.update({f"controller_{i + 1}": result.centres[i] for i in range(N_CONTROLLERS)})
    csv = write_csv(out / CENTRES_CSV_NAME, cols)
    mat = write_mat(out / RESULT_MAT_NAME, {"centres": result.centres.T,
                                            "history": result.history,
                                            "passive_ise": result.passive_ise,
                                            "tuned_ise": result.ise})
    js = write_json(out / RESULT_NAME, result_record(job, command, wall_time))
    return [js, csv, mat]


def _check_schema(path: Path, data: dict) -> None:
    schema = data.get("schema", SCHEMA)
    if schema != SCHEMA:
        raise ValueError(f"{path} is not an abc_result.json: schema {schema!r}, "
                         f"expected {SCHEMA!r}")
    version = data.get("schema_version", 0)
    if isinstance(version, bool) or not isinstance(version, int) or version < 0:
        raise ValueError(f"{path}: schema_version must be a non-negative integer, "
                         f"got {version!r}")
    if version > SCHEMA_VERSION:
        raise ValueError(f"{path} has schema_version {version}, newer than this program "
                         f"reads ({SCHEMA_VERSION}); update abcf-suspension")


def read_result(path: str | Path) -> AbcResult:
    """Read and check an ``abc_result.json``.

    Files without ``schema``/``schema_version`` (written before they existed)
    are read as version 0, which has the same entries.

    Raises
    ------
    ValueError
        When the file is missing, a folder, not JSON, not an abc_result of
        this project, of a newer schema version than this reader, or has a
        wrong entry (the message names the file and the entry).
    """
    path = Path(path)
    if path.is_dir():
        raise ValueError(f"{path} is a folder; expected an {RESULT_NAME} file")
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise ValueError(f"{path} does not exist (make one with python -m tuning.abc)") from None
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path} is not JSON: {exc}") from None
    if isinstance(data, dict):
        _check_schema(path, data)
    if not isinstance(data, dict) or "centres_table3_layout" not in data:
        raise ValueError(f"{path} is not an abc_result.json: no 'centres_table3_layout' entry")
    if not _is_table3_layout(data["centres_table3_layout"]):
        raise ValueError(f"{path}: 'centres_table3_layout' must be {N_CENTRES} rows of "
                         f"{N_CONTROLLERS} numbers")
    centres = np.asarray(data["centres_table3_layout"], dtype=float).T
    if not np.all(np.isfinite(centres)):
        raise ValueError(f"{path}: centres contain NaN or inf")
    cl = (data.get("settings") or {}).get("closed_loop") or {}
    try:
        settings = ClosedLoopSettings(
            fuzzy=FuzzySettings(**cl.get("fuzzy", {})),
            **{k: v for k, v in cl.items() if k != "fuzzy"})
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{path}: unexpected closed-loop settings: {exc}") from None
    return AbcResult(centres=centres, closed_loop=settings,
                     command=str(data.get("command", "")), message=str(data.get("message", "")),
                     stats=dict(data.get("stats") or {}),
                     improvement=dict(data.get("improvement_over_passive") or {}),
                     table3=dict(data.get("paper_table3_in_this_loop") or {}),
                     data=data, path=path, schema_version=int(data.get("schema_version", 0)))


def load_abc_result(path: str | Path) -> tuple[np.ndarray, ClosedLoopSettings]:
    """Centres (5, 7) [N] and closed-loop settings from an ``abc_result.json``.

    A shortcut for ``r = read_result(path); r.centres, r.closed_loop``.
    """
    r = read_result(path)
    return r.centres, r.closed_loop
