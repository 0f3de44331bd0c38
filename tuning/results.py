"""The result files of ``python -m tuning.abc``: the schema and the reader of ``abc_result.json``.

This module holds the layout of the file (its names, schema, version and
status) and reads it: every reader (the analysis commands, notebooks) goes
through :func:`read_result`. The tuning run writes it with these names
through :func:`tuning.result_writer.write_result_files` (with ``centres.csv``
and ``abc_result.mat``) from a finished job. docs/tuning.md lists the entries.

The file carries ``"schema": "abcf-suspension/abc_result"`` and
``"schema_version"`` (:data:`SCHEMA_VERSION`). A file without them is of the
earlier layout (version 0, the same entries) and is read; a file of another
schema or of a newer version is refused with a one-line message naming it.
Non-finite numbers are written as the strings ``"inf"``, ``"-inf"`` and
``"nan"`` (:func:`model.workbench.files.jsonable`), as everywhere in the project.

The files of a run are one **result set** (:data:`RESULT_SET`): written by
:func:`tuning.result_writer.write_result_files` each atomically, then the manifest
``abc_manifest.json`` (size and SHA-256 of every file, sealed) last
(:func:`model.workbench.outputs.write_file_set`); a manifest marked incomplete is
written first. :func:`read_result` checks the set when the file's folder has
a manifest, so a file of a run killed between its writes, or a file changed
afterwards, is refused; a lone ``abc_result.json`` (no manifest in its
folder, e.g. a copy elsewhere) is read on its own.

``stats`` holds entries a reader may use but never requires: the counts,
``best_seen_cost`` and ``reported_cost`` (the mean over colonies of each
colony's best cost seen, and of the bests simulated together,
:func:`tuning.tune.seen_and_reported`), and those of an optimiser other than
ABC, a composite cost or an LQR run. Adding such an entry leaves
:data:`SCHEMA_VERSION` as it is; files without it are read as before.

A run in which a colony found no finite cost writes ``"status": "no finite
cost"`` with ``centres`` and ``centres_table3_layout`` null (and no CSV,
MAT or PDF); :func:`read_result` refuses it with that reason.

Version 2 adds ``"controller"``: ``"abcf"`` (files of versions 0 and 1 are
such runs) or ``"lqr"`` (``python -m tuning.abc --controller lqr``). An LQR
result has ``centres`` null and holds ``lqr_weights`` (the tuned
:class:`model.controllers.lqr_weights.LQRWeights`), ``lqr_log10_weights``, ``lqr_gain``,
``lqr_state_names``, ``force_bound_N`` and ``lqr_design_model``, with
``bryson_in_this_loop`` (the hand-set weights) in place of
``paper_table3_in_this_loop``; :func:`read_lqr_result` reads it, and
:func:`read_result` refuses it (and the other way round), naming the option
to use.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from model.controllers.abcf import N_CENTRES, N_CONTROLLERS, ClosedLoopSettings
from fuzzy.settings import FuzzySettings
from model.workbench.reading import parse_json
from model.workbench.outputs import check_set_member

__all__ = ["AbcResult", "read_result", "load_abc_result", "RESULT_NAME", "CENTRES_CSV_NAME",
           "RESULT_MAT_NAME", "SCHEMA", "SCHEMA_VERSION", "MANIFEST_NAME", "REPORT_NAME",
           "RESULT_SET", "STATUS_OK", "LqrResult", "read_lqr_result", "result_controller",
           "read_tuned_result", "tuned_controller"]

RESULT_NAME = "abc_result.json"
"""File name of the result in a run's output folder."""
CENTRES_CSV_NAME = "centres.csv"
"""File name of the centres as CSV (one column per controller)."""
RESULT_MAT_NAME = "abc_result.mat"
"""File name of the MATLAB copy (centres in Table 3 layout, history, ISEs)."""
SCHEMA = "abcf-suspension/abc_result"
"""Value of the ``"schema"`` entry of an ``abc_result.json``."""
SCHEMA_VERSION = 2
"""Layout version written; 0 stands for files written before the field existed (2 adds
``controller`` and the LQR entries)."""
REPORT_NAME = "abc_report.pdf"
"""File name of the PDF report (:mod:`tuning.report`)."""
MANIFEST_NAME = "abc_manifest.json"
"""File name of the result set's manifest, written last."""
RESULT_SET = (RESULT_NAME, CENTRES_CSV_NAME, RESULT_MAT_NAME, REPORT_NAME)
"""The files of a run's result set; those a run does not write this time are removed."""
MAX_RESULT_BYTES = 256 * 1024 ** 2
"""Largest ``abc_result.json`` read (256 MiB; a run of 10 000 cycles writes about 2 MB)."""
BOUNDS_SLACK = 1e-9
"""Centres may pass the tuning's bounds by this fraction of the largest bound (rounding in
the structure's mapping and the online training: a few 1e-16 measured); further is refused."""
STATUS_OK = "ok"
"""``"status"`` of a run with tuned centres (files without the entry are such runs)."""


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


def _fail(path: Path, what: str) -> ValueError:
    return ValueError(f"{path}: {what}")


def _kind(v: Any) -> str:
    return "null" if v is None else type(v).__name__


def _number_table(value: Any) -> bool:
    return (isinstance(value, list) and len(value) == N_CENTRES
            and all(isinstance(r, list) and len(r) == N_CONTROLLERS
                    and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in r)
                    for r in value))


def _check_bounds(path: Path, centres: np.ndarray, bounds: Any) -> None:
    """Refuse centres outside the tuning's bounds (``settings.bounds``; absent: the default)."""
    from tuning.settings import DEFAULT_BOUNDS
    if bounds is None:
        bounds = DEFAULT_BOUNDS
    if not (isinstance(bounds, (list, tuple)) and len(bounds) == 2
            and all(isinstance(b, (int, float)) and not isinstance(b, bool) for b in bounds)
            and bounds[0] < bounds[1]):
        raise _fail(path, f"'settings.bounds' must be two increasing numbers [N], got {bounds!r}")
    lo, hi = float(bounds[0]), float(bounds[1])
    slack = BOUNDS_SLACK * max(abs(lo), abs(hi))
    out = np.argwhere((centres < lo - slack) | (centres > hi + slack))
    if out.size:
        i, k = (int(v) for v in out[0])
        raise _fail(path, f"centre c{k + 1} of controller {i + 1} is {centres[i, k]:g} N, outside "
                          f"the tuning's bounds {lo:g} .. {hi:g} N ({len(out)} centres outside): "
                          "the file was edited or damaged")


def result_controller(path: Path, data: dict) -> str:
    """``"abcf"`` or ``"lqr"``: what a result file's run tuned (absent: ``"abcf"``).

    Parameters
    ----------
    path : Path
        The file, for the message.
    data : dict
        Its parsed JSON.

    Returns
    -------
    str
        ``"abcf"`` or ``"lqr"``.
    """
    controller = data.get("controller", "abcf")
    if controller not in ("abcf", "lqr"):
        raise _fail(path, f"'controller' must be 'abcf' or 'lqr', got {controller!r}")
    return controller


def _load(path: Path) -> dict:
    """The checked JSON object of a result file of a run that found a finite cost."""
    if path.is_dir():
        raise ValueError(f"{path} is a folder; expected an {RESULT_NAME} file")
    if not path.exists():
        raise ValueError(f"{path} does not exist (make one with python -m tuning.abc)")
    from tuning.checkpoint import read_limited
    data = parse_json(read_limited(path, MAX_RESULT_BYTES, "result file"), "result file", path)
    if not isinstance(data, dict):
        raise ValueError(f"{path} is not an abc_result.json: expected a JSON object, got "
                         f"{_kind(data)}")
    _check_schema(path, data)
    check_set_member(path, MANIFEST_NAME, RESULT_SET)
    status = data.get("status", STATUS_OK)
    if status != STATUS_OK:
        raise _fail(path, f"the run has no tuned centres (status {status!r}): every candidate "
                          "of a colony was rejected; rerun with other settings")
    return data


def read_result(path: str | Path) -> AbcResult:
    """Read and check an ``abc_result.json``.

    Files without ``schema``/``schema_version`` (written before they existed)
    are read as version 0, which has the same entries. When the file's folder
    holds a result-set manifest (:data:`MANIFEST_NAME`), the set is checked
    first; a lone file is read as it is.

    Parameters
    ----------
    path : str or Path
        The ``abc_result.json``.

    Returns
    -------
    AbcResult
        The centres, settings and records of the run.

    Raises
    ------
    ValueError
        When the file is missing, a folder, unreadable, not UTF-8 JSON, not an
        abc_result of this project, of a newer schema version than this
        reader, part of an incomplete or mixed result set, of a run without a
        finite cost, has centres that are NaN, infinite or outside the run's
        bounds (``settings.bounds``, the default +-500 N when absent), or has
        an entry of a wrong type or value (the message names the file and the
        entry).
    """
    path = Path(path)
    data = _load(path)
    if result_controller(path, data) != "abcf":
        raise _fail(path, "is a tuned LQR result (\"controller\": \"lqr\"), not ABCF centres: "
                          "read it with tuning.results.read_lqr_result")
    if "centres_table3_layout" not in data:
        raise ValueError(f"{path} is not an abc_result.json: no 'centres_table3_layout' entry")
    if not _number_table(data["centres_table3_layout"]):
        raise _fail(path, f"'centres_table3_layout' must be {N_CENTRES} rows of "
                          f"{N_CONTROLLERS} numbers")
    centres = np.asarray(data["centres_table3_layout"], dtype=float).T
    if not np.all(np.isfinite(centres)):
        raise _fail(path, "centres contain NaN or inf")
    for key, typ, name in (("command", str, "a string"), ("message", str, "a string"),
                           ("stats", dict, "an object"), ("settings", dict, "an object"),
                           ("improvement_over_passive", dict, "an object"),
                           ("paper_table3_in_this_loop", dict, "an object")):
        if key in data and not isinstance(data[key], typ):
            raise _fail(path, f"'{key}' must be {name}, got {_kind(data[key])}")
    _check_bounds(path, centres, data.get("settings", {}).get("bounds"))
    cl = data.get("settings", {}).get("closed_loop", {})
    if not isinstance(cl, dict):
        raise _fail(path, f"'settings.closed_loop' must be an object, got {_kind(cl)}")
    fz = cl.get("fuzzy", {})
    if not isinstance(fz, dict):
        raise _fail(path, f"'settings.closed_loop.fuzzy' must be an object, got {_kind(fz)}")
    try:
        settings = ClosedLoopSettings(
            fuzzy=FuzzySettings(**fz), **{k: v for k, v in cl.items() if k != "fuzzy"})
    except (TypeError, ValueError) as exc:
        raise _fail(path, f"unexpected closed-loop settings: {exc}") from None
    return AbcResult(centres=centres, closed_loop=settings,
                     command=data.get("command", ""), message=data.get("message", ""),
                     stats=dict(data.get("stats", {})),
                     improvement=dict(data.get("improvement_over_passive", {})),
                     table3=dict(data.get("paper_table3_in_this_loop", {})),
                     data=data, path=path, schema_version=int(data.get("schema_version", 0)))


def load_abc_result(path: str | Path) -> tuple[np.ndarray, ClosedLoopSettings]:
    """Centres (5, 7) [N] and closed-loop settings from an ``abc_result.json``.

    A shortcut for ``r = read_result(path); r.centres, r.closed_loop``.

    Parameters
    ----------
    path : str or Path
        The ``abc_result.json``.

    Returns
    -------
    centres : ndarray, shape (5, 7)
        The tuned output centres [N].
    closed_loop : ClosedLoopSettings
        The closed-loop settings they were tuned with.
    """
    r = read_result(path)
    return r.centres, r.closed_loop


@dataclass(frozen=True)
class LqrResult:
    """What the ``abc_result.json`` of an LQR tuning run holds, read and checked.

    Attributes
    ----------
    weights : dict
        The tuned largest acceptable values, as :meth:`model.controllers.lqr_weights.LQRWeights.to_dict`
        (``LQRWeights(**weights)`` rebuilds them).
    force_bound : float
        Saturation of the commanded forces in the training runs [N].
    design_model : str
        ``"reduced"`` or ``"full"`` (:func:`model.controllers.lqr.design_model`).
    gain : ndarray, shape (5, n)
        The tuned gain as written (the analysis re-designs it from ``weights``
        and the parameters it compares with).
    command, message : str
        The command line that ran the tuning, and why it stopped.
    stats, improvement, bryson : dict
        Run statistics; the tuned and the Bryson weights' improvement over
        passive on the training road.
    data : dict
        The whole document.
    path : Path or None
        The file read (None when not read from a file).
    schema_version : int
        Layout version of the file.
    """

    weights: dict
    force_bound: float
    design_model: str = "reduced"
    gain: np.ndarray | None = None
    command: str = ""
    message: str = ""
    stats: dict = field(default_factory=dict)
    improvement: dict = field(default_factory=dict)
    bryson: dict = field(default_factory=dict)
    data: dict = field(default_factory=dict)
    path: Path | None = None
    schema_version: int = SCHEMA_VERSION


def read_lqr_result(path: str | Path) -> LqrResult:
    """Read and check the ``abc_result.json`` of ``python -m tuning.abc --controller lqr``.

    Parameters
    ----------
    path : str or Path
        The ``abc_result.json``.

    Returns
    -------
    LqrResult
        The weights, force bound and records of the run.

    Raises
    ------
    ValueError
        The errors of :func:`read_result` (missing, not JSON, newer schema,
        incomplete set, no finite cost), an ABCF result (:func:`read_result`), or
        an entry of a wrong type or value, naming the file and the entry.
    """
    from model.controllers.lqr import DESIGN_MODELS
    from model.controllers.lqr_weights import LQRWeights

    path = Path(path)
    data = _load(path)
    if result_controller(path, data) != "lqr":
        raise _fail(path, "holds ABCF centres, not a tuned LQR (no \"controller\": \"lqr\"): "
                          "read it with tuning.results.read_result, or tune the LQR "
                          "(python -m tuning.abc --controller lqr)")
    w = data.get("lqr_weights")
    if not isinstance(w, dict):
        raise _fail(path, f"'lqr_weights' must be an object, got {_kind(w)}")
    try:
        LQRWeights(**w)
    except (TypeError, ValueError) as exc:
        raise _fail(path, f"'lqr_weights' are not LQR weights: {exc}") from None
    fb = data.get("force_bound_N")
    if not (isinstance(fb, (int, float)) and not isinstance(fb, bool) and np.isfinite(fb)
            and fb > 0):
        raise _fail(path, f"'force_bound_N' must be a positive number of newtons, got {fb!r}")
    model = data.get("lqr_design_model", "reduced")
    if model not in DESIGN_MODELS:
        raise _fail(path, f"'lqr_design_model' must be one of {DESIGN_MODELS}, got {model!r}")
    gain = data.get("lqr_gain")
    try:
        gain = None if gain is None else np.asarray(gain, dtype=float)
    except (TypeError, ValueError):
        raise _fail(path, "'lqr_gain' must be rows of numbers") from None
    for key in ("stats", "improvement_over_passive", "bryson_in_this_loop"):
        if key in data and not isinstance(data[key], dict):
            raise _fail(path, f"'{key}' must be an object, got {_kind(data[key])}")
    return LqrResult(weights=dict(w), force_bound=float(fb), design_model=model, gain=gain,
                     command=str(data.get("command", "")), message=str(data.get("message", "")),
                     stats=dict(data.get("stats", {})),
                     improvement=dict(data.get("improvement_over_passive") or {}),
                     bryson=dict(data.get("bryson_in_this_loop") or {}), data=data, path=path,
                     schema_version=int(data.get("schema_version", 0)))




def tuned_controller(result: "AbcResult | LqrResult") -> str:
    """``"abcf"`` for an :class:`AbcResult`, ``"lqr"`` for an :class:`LqrResult`.

    Parameters
    ----------
    result : AbcResult or LqrResult
        A result as read.

    Returns
    -------
    str
        ``"abcf"`` or ``"lqr"``.
    """
    if isinstance(result, LqrResult):
        return "lqr"
    if isinstance(result, AbcResult):
        return "abcf"
    raise TypeError(f"not a tuning result: {type(result).__name__}")


def read_tuned_result(path: str | Path) -> "AbcResult | LqrResult":
    """Read an ``abc_result.json`` of either controller: :func:`read_result` or :func:`read_lqr_result`.

    The file's ``"controller"`` entry (absent: ``"abcf"``) chooses the
    reader; every check of that reader applies.

    Parameters
    ----------
    path : str or Path
        The ``abc_result.json``.

    Returns
    -------
    AbcResult or LqrResult
        The result as its reader gives it.

    Raises
    ------
    ValueError
        The reader's one-line messages, naming the file.
    """
    path = Path(path)
    data = _load(path)
    return read_lqr_result(path) if result_controller(path, data) == "lqr" else read_result(path)
