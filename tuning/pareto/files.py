"""``pareto.json`` and ``pareto.csv``: the one writer and the one reader of a Pareto front.

``pareto.json`` (schema :data:`SCHEMA_VERSION`, tag :data:`PARETO_FORMAT`)
holds the run's settings, seed, budget and counts, the passive reference (1
on every term), the paper's operating point (Table 3 centres under the same
cost, or null) and every non-dominated point with its decision vector, its
5 x 7 centres (ABCF) or its LQR weights, its objectives and every term of
:data:`tuning.costs.TERM_NAMES`. ``pareto.csv`` holds the same points, one
row each: decision variables, centres (``centre_<controller>_<k>``, [N]) or
weights (``weight_<name>``, SI units), then the terms.

The two are one result set, as a tuning run's files
(:func:`model.workbench.outputs.write_file_set`): each written atomically, then
:data:`MANIFEST_NAME` with the size and SHA-256 of both, sealed, last.
:func:`load_pareto` reads the JSON back (for overlays, ``python -m tuning.pareto
plot`` and ``pick``) and, when its folder holds the manifest, checks the set
first: a front edited or damaged after its run (a centre, a term) or left half
written is refused in one line. A ``pareto.json`` without a manifest in its
folder (written before the manifest existed, or a copy elsewhere) is read on its
own, as a lone ``abc_result.json`` is; :func:`write_pick` still refuses a point
whose centres or weights lie outside the run's bounds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from model.controllers.abcf import N_CENTRES, N_CONTROLLERS, TABLE3
from model.workbench.errors import SettingError
from model.workbench.validation import shorten
from model.workbench.files import csv_bytes, json_bytes, package_versions
from model.workbench.outputs import check_set_member, write_file_set
from model.workbench.reading import parse_json, require_field

from tuning.checkpoint import read_limited
from tuning.fingerprint import run_id
from tuning.costs import COST_TERMS, TERM_NAMES
from tuning.pareto.run import ParetoResult, candidates_of

__all__ = ["PARETO_FORMAT", "SCHEMA_VERSION", "JSON_NAME", "CSV_NAME", "MANIFEST_NAME",
           "PARETO_SET", "ParetoFile",
           "pareto_record", "write_pareto", "load_pareto", "write_pick"]

PARETO_FORMAT = "abcf-suspension/pareto"
"""Tag of ``pareto.json``."""
SCHEMA_VERSION = 1
"""Version of the layout of ``pareto.json``."""
JSON_NAME, CSV_NAME = "pareto.json", "pareto.csv"
MANIFEST_NAME = "pareto_manifest.json"
"""File name of the manifest of a front's result set, written last."""
PARETO_SET = (JSON_NAME, CSV_NAME)
"""The files of a front's result set."""
MAX_BYTES = 64 * 1024 ** 2
"""Largest ``pareto.json`` read [bytes]."""


def _terms(row: np.ndarray) -> dict[str, float]:
    return {n: float(v) for n, v in zip(TERM_NAMES, row)}


def pareto_record(result: ParetoResult, command: str | None = None) -> dict[str, Any]:
    """The content of ``pareto.json`` for a result (plain JSON values).

    Parameters
    ----------
    result : ParetoResult
        A finished front.
    command : str, optional
        The command line that ran it.

    Returns
    -------
    dict
        The document (docs/pareto.md lists its entries).
    """
    s = result.settings
    tuning = s.tuning
    points = []
    for x, v in zip(result.front_X, result.front_values):
        p: dict[str, Any] = {"x": [float(e) for e in x]}
        if s.controller == "abcf":
            p["centres"] = candidates_of(tuning, x)[0].tolist()
        else:
            w = tuning.lqr.weights(x)
            p["weights"] = {n: float(getattr(w, n)) for n in tuning.lqr.names}
        p["objectives"] = {n: float(v[TERM_NAMES.index(n)]) for n in s.objectives}
        p["terms"] = _terms(v)
        points.append(p)
    versions = package_versions()
    versions["pymoo"] = metadata.version("pymoo")
    return {
        "format": PARETO_FORMAT, "schema_version": SCHEMA_VERSION,
        "controller": s.controller, "objectives": list(s.objectives),
        "terms": list(TERM_NAMES),
        "term_definitions": {n: f"{t.description} / {t.reference}"
                             for n, t in COST_TERMS.items()},
        "decision_names": list(result.decision_names),
        "seed": s.seed, "budget": s.budget, "pop_size": s.pop_size,
        "settings": {"pareto": s.to_dict(), "tuning": tuning.to_dict()},
        "counts": dict(result.counts), "finished": bool(result.finished),
        "passive": {n: 1.0 for n in TERM_NAMES},
        "paper": None if result.paper is None else
        {"centres": np.asarray(TABLE3, float).tolist(), "terms": _terms(result.paper)},
        "front": points,
        "run_id": run_id(result.fingerprint),
        "wall_time_s": float(result.wall_time),
        "command": command,
        "versions": versions,
    }


def _csv_columns(result: ParetoResult) -> dict[str, list[float]]:
    s = result.settings
    X, V = result.front_X, result.front_values
    cols: dict[str, list[float]] = {n: X[:, j].tolist() for j, n in
                                    enumerate(result.decision_names)}
    if s.controller == "abcf":
        C = np.array(candidates_of(s.tuning, X)).reshape(-1, N_CONTROLLERS, N_CENTRES)
        for i in range(N_CONTROLLERS):
            for k in range(N_CENTRES):
                cols[f"centre_{i + 1}_{k + 1}"] = C[:, i, k].tolist()
    else:
        for j, n in enumerate(s.tuning.lqr.names):
            cols[f"weight_{n}"] = (10.0 ** X[:, j]).tolist()
    for t, n in enumerate(TERM_NAMES):
        cols[n] = V[:, t].tolist()
    return cols


def write_pareto(folder: str | Path, result: ParetoResult,
                 command: str | None = None) -> list[Path]:
    """Write ``pareto.json`` and ``pareto.csv`` into ``folder`` as one result set; their paths.

    Each file is written atomically, then :data:`MANIFEST_NAME` (their sizes and
    SHA-256, sealed) last (:func:`model.workbench.outputs.write_file_set`).

    Parameters
    ----------
    folder : str or Path
        The output folder.
    result : ParetoResult
        A finished front.
    command : str, optional
        The command line that ran it.

    Returns
    -------
    list of Path
        ``pareto.json`` and ``pareto.csv``.
    """
    folder = Path(folder)
    record = pareto_record(result, command)
    write_file_set(folder, {JSON_NAME: json_bytes(record),
                            CSV_NAME: csv_bytes(_csv_columns(result))}, MANIFEST_NAME,
                   info={"kind": "Pareto front", "run_id": record["run_id"],
                         "seed": record["seed"], "command": command}, members=PARETO_SET)
    return [folder / JSON_NAME, folder / CSV_NAME]


@dataclass(frozen=True)
class ParetoFile:
    """A ``pareto.json`` as read.

    Attributes
    ----------
    path : Path
        The file read.
    controller : str
        ``abcf`` or ``lqr``.
    objectives : tuple of str
        The terms the front trades off.
    seed : int
        The run's seed.
    budget : int
        The run's budget [simulations].
    front : ndarray, shape (n, len(TERM_NAMES))
        Every term of each point of the front.
    paper : ndarray, shape (len(TERM_NAMES),) or None
        Every term of the paper's Table 3 centres (ABCF loop, same training set), or None.
    record : dict
        The whole document.
    """

    path: Path
    controller: str
    objectives: tuple
    seed: int
    budget: int
    front: np.ndarray
    paper: np.ndarray | None
    record: dict

    def column(self, name: str) -> np.ndarray:
        """(n,) one term over the front.

        Parameters
        ----------
        name : str
            A name of :data:`tuning.costs.TERM_NAMES`.

        Returns
        -------
        ndarray, shape (n,)
            The term's value [-] at each point of the front.
        """
        return self.front[:, TERM_NAMES.index(name)]


def _term_row(d: Any, where: str) -> np.ndarray:
    if not isinstance(d, Mapping) or set(d) != set(TERM_NAMES):
        raise ValueError(f"{where} must hold the terms {', '.join(TERM_NAMES)}")
    row = []
    for n in TERM_NAMES:
        v = d[n]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ValueError(f"{where}.{n} must be a finite number, got {v!r}")
        row.append(float(v))
    return np.array(row)


def load_pareto(path: str | Path) -> ParetoFile:
    """Read and check a ``pareto.json`` (a folder means its ``pareto.json``).

    Parameters
    ----------
    path : str or Path
        A ``pareto.json`` or its folder.

    Returns
    -------
    ParetoFile
        The front as read.

    Raises
    ------
    ValueError
        One line naming the file and what is wrong: among others, a file that
        differs from its folder's manifest (:data:`MANIFEST_NAME`: edited or
        damaged after its run, or a run interrupted while writing it).
    """
    path = Path(path)
    if path.is_dir():
        path = path / JSON_NAME
    check_set_member(path, MANIFEST_NAME, PARETO_SET, f"Pareto file {path}")
    doc = parse_json(read_limited(path, MAX_BYTES, "Pareto file"), "Pareto file", path)
    if not isinstance(doc, dict) or doc.get("format") != PARETO_FORMAT:
        raise ValueError(f"{path} is not a pareto.json (format {PARETO_FORMAT!r})")
    if doc.get("schema_version") != SCHEMA_VERSION:
        raise ValueError(f"{path}: schema_version {doc.get('schema_version')!r}, this version "
                         f"reads {SCHEMA_VERSION}")
    what = "Pareto file"
    controller = require_field(doc, "controller", str, what, path)
    if controller not in ("abcf", "lqr"):
        raise ValueError(f"{what} {path}: field 'controller' must be 'abcf' or 'lqr', got "
                         f"{shorten(repr(controller))}")
    seed = require_field(doc, "seed", int, what, path) if "seed" in doc else 0
    budget = require_field(doc, "budget", int, what, path) if "budget" in doc else 0
    settings = require_field(doc, "settings", dict, what, path)
    if "tuning" in settings:  # needed by write_pick only
        require_field(settings, "tuning", dict, what, f"{path} settings")
    pareto = require_field(settings, "pareto", dict, what, f"{path} settings") \
        if "pareto" in settings else {}
    training = require_field(pareto, "training", dict, what, f"{path} settings.pareto") \
        if "training" in pareto else {}
    roads = require_field(training, "roads", list, what, f"{path} settings.pareto.training") \
        if "roads" in training else []
    if not all(isinstance(r, str) for r in roads):
        raise ValueError(f"{what} {path} settings.pareto.training: field 'roads' must be a "
                         f"list of names")
    objectives = doc.get("objectives")
    if not (isinstance(objectives, list) and len(objectives) >= 2
            and all(o in TERM_NAMES for o in objectives)):
        raise ValueError(f"{path}: objectives must name at least two of {', '.join(TERM_NAMES)}")
    front = doc.get("front")
    if not isinstance(front, list):
        raise ValueError(f"{path}: front must be a list of points")
    rows = [_term_row(p.get("terms") if isinstance(p, dict) else None, f"{path}: front[{i}]")
            for i, p in enumerate(front)]
    paper = doc.get("paper")
    ref = None if paper is None else _term_row(paper.get("terms") if isinstance(paper, dict)
                                               else None, f"{path}: paper")
    return ParetoFile(path=path, controller=controller,
                      objectives=tuple(objectives), seed=seed, budget=budget,
                      front=np.array(rows, float).reshape(-1, len(TERM_NAMES)), paper=ref,
                      record=doc)


def _check_point_centres(path: Path, index: int, centres: np.ndarray, bounds: Any) -> None:
    """Refuse a point's centres that are not finite or lie outside the run's bounds."""
    from tuning.results import BOUNDS_SLACK
    if not np.all(np.isfinite(centres)):
        raise ValueError(f"Pareto file {path}: point {index} has centres that are NaN or "
                         "infinite: the file was edited or damaged")
    if not (isinstance(bounds, list) and len(bounds) == 2
            and all(isinstance(b, (int, float)) and not isinstance(b, bool) for b in bounds)):
        raise ValueError(f"Pareto file {path} settings.tuning: field 'bounds' must be two "
                         f"numbers [N], got {shorten(repr(bounds))}")
    lo, hi = float(bounds[0]), float(bounds[1])
    slack = BOUNDS_SLACK * max(abs(lo), abs(hi))
    out = np.argwhere((centres < lo - slack) | (centres > hi + slack))
    if out.size:
        i, k = (int(v) for v in out[0])
        raise ValueError(f"Pareto file {path}: point {index} has centre c{k + 1} of controller "
                         f"{i + 1} = {centres[i, k]:g} N, outside the run's bounds {lo:g} .. "
                         f"{hi:g} N: the file was edited or damaged")


def _check_point_weights(path: Path, index: int, weights: Mapping, lqr: Any) -> None:
    """Refuse a point's LQR weights that are not positive numbers within the run's bounds."""
    rows = lqr.get("log_bounds") if isinstance(lqr, Mapping) else None
    bounds = {r[0]: (r[1], r[2]) for r in rows or ()
              if isinstance(r, list) and len(r) == 3 and isinstance(r[0], str)
              and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in r[1:])}
    for name, w in weights.items():
        if isinstance(w, bool) or not isinstance(w, (int, float)) or not (math.isfinite(w)
                                                                          and w > 0):
            raise ValueError(f"Pareto file {path}: point {index} has LQR weight {name} = "
                             f"{shorten(repr(w))}, not a positive number: the file was edited "
                             "or damaged")
        lo, hi = bounds.get(name, (-math.inf, math.inf))
        if not lo - 1e-9 <= math.log10(w) <= hi + 1e-9:
            raise ValueError(f"Pareto file {path}: point {index} has LQR weight {name} = "
                             f"{w:g}, outside the run's bounds {10.0 ** lo:g} .. "
                             f"{10.0 ** hi:g}: the file was edited or damaged")


def write_pick(path: str | Path, out: str | Path, index: int | None = None,
               minimum: str | None = None, command: str = "") -> tuple[int, list[Path]]:
    """Write one point of a front as a result set (``abc_result.json``) that
    ``analysis.compare --abc`` / ``--abc-also`` (ABCF) or ``--lqr`` (LQR) take.

    Parameters
    ----------
    path : str or Path
        A ``pareto.json`` (or its folder).
    out : str or Path
        Folder of the result set (:func:`tuning.result_writer.write_point_result`).
    index : int, optional
        The point's row in ``pareto.json``'s ``front`` (and in ``pareto.csv``), from 0.
    minimum : str, optional
        Instead of ``index``: the point with the smallest value of this term.
    command : str
        The command line, recorded in the result set.

    Returns
    -------
    (int, list of Path)
        The index picked and the files written.
    """
    from tuning.result_writer import write_point_result

    pf = load_pareto(path)
    front = pf.record["front"]
    if (index is None) == (minimum is None):
        raise SettingError("give index or minimum (one of them)", "index", "minimum")
    if not front:
        raise ValueError(f"Pareto file {pf.path}: the front holds no point (every candidate "
                         "was rejected); there is nothing to pick")
    if minimum is not None:
        if minimum not in TERM_NAMES:
            raise SettingError(f"minimum must be one of {', '.join(TERM_NAMES)}, got "
                               f"{minimum!r}", "minimum")
        index = int(np.argmin(pf.column(minimum)))
    if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index < len(front):
        raise SettingError(f"index must be an integer in 0..{len(front) - 1} (the rows of "
                           f"{pf.path.name}'s front), got {index!r}", "index")
    point = front[index]
    tuning = require_field(pf.record["settings"], "tuning", dict, "Pareto file",
                           f"{pf.path} settings")
    source = {"kind": "Pareto point", "pareto": str(pf.path), "index": index,
              "run_id": pf.record.get("run_id"), "x": point.get("x"),
              "objectives": point.get("objectives"), "terms": point.get("terms"),
              "pareto_settings": pf.record["settings"].get("pareto")}
    if pf.controller == "abcf":
        try:
            c = np.asarray(point.get("centres"), float)
        except (TypeError, ValueError):
            c = np.zeros(0)
        if c.shape != (N_CONTROLLERS, N_CENTRES):
            raise ValueError(f"{pf.path}: point {index} has no 5 x 7 'centres'")
        _check_point_centres(pf.path, index, c, tuning.get("bounds"))
        files = write_point_result(out, "abcf", tuning, source, centres=c, command=command)
    else:
        weights, lqr = point.get("weights"), tuning.get("lqr") or {}
        if not isinstance(weights, Mapping):
            raise ValueError(f"{pf.path}: point {index} has no LQR 'weights'")
        _check_point_weights(pf.path, index, weights, lqr)
        files = write_point_result(out, "lqr", tuning, source, lqr={
            "weights": dict(weights), "force_bound_N": lqr.get("force_bound"),
            "design_model": lqr.get("model", "reduced")}, command=command)
    return index, files
