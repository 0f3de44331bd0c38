"""The files of a sensitivity study: ``sensitivity.json``, ``.csv``, ``.mat`` and ``.pdf``.

One result set (:func:`model.workbench.outputs.write_file_set`): the files first, then
the manifest :data:`MANIFEST` with their sizes and digests.
"""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from model.workbench.figures import pdf_bytes
from model.workbench.files import json_bytes, jsonable, mat_bytes
from model.workbench.outputs import write_file_set

from analysis.sensitivity.plots import sensitivity_pages
from analysis.sensitivity.outcomes import Outcome
from analysis.sensitivity.study import Job
from analysis.sensitivity.summary import Summary

__all__ = ["OUTPUT_NAMES", "MANIFEST", "summary_columns", "write_outputs"]

OUTPUT_NAMES = {"json": "sensitivity.json", "csv": "sensitivity.csv",
                "mat": "sensitivity.mat", "pdf": "sensitivity.pdf"}
"""The files of a study."""

MANIFEST = "sensitivity.manifest.json"
"""The manifest of the result set, written last."""

_STATS = ("mean", "std", "min", "max")


def summary_columns(summary: Summary) -> dict[str, list]:
    """Flat columns, one row per (parameter, value, controller): ``objective_mean`` ...
    and ``<point>_mean`` ... [%], ``n_ok`` (seeds with a result).

    Parameters
    ----------
    summary : Summary
        From :func:`analysis.sensitivity.summary.summarise`.

    Returns
    -------
    dict of str to list
        Column name to its values, rows in the order of ``summary.rows``.
    """
    points = sorted({k for r in summary.rows for k in r
                     if k not in ("parameter", "value", "controller", "seeds", "failed",
                                  "objective")})
    cols: dict[str, list] = {"parameter": [], "value": [], "controller": [], "n_seeds": [],
                             "n_ok": []}
    for key in ("objective", *points):
        for s in _STATS:
            cols[f"{key}_{s}"] = []
    for r in summary.rows:
        cols["parameter"].append(r["parameter"])
        cols["value"].append(r["value"])
        cols["controller"].append(r["controller"])
        cols["n_seeds"].append(len(r["seeds"]))
        cols["n_ok"].append(len(r["seeds"]) - len(r["failed"]))
        for key in ("objective", *points):
            for s in _STATS:
                cols[f"{key}_{s}"].append(r.get(key, {}).get(s, math.nan))
    return cols


def _csv(cols: Mapping[str, list]) -> bytes:
    """CSV of mixed text and number columns (numbers at ``repr`` precision)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols)
    for row in zip(*cols.values()):
        w.writerow([v if isinstance(v, str) else repr(float(v)) for v in row])
    return buf.getvalue().encode()


def write_outputs(out: str | Path, summary: Summary, jobs: Sequence[Job],
                  outcomes: Mapping[str, Outcome], settings: Mapping[str, Any], command: str,
                  pdf: bool = True) -> dict[str, Path]:
    """Write the study's result set into ``out``; returns the paths by kind.

    Parameters
    ----------
    out : str or Path
        Output folder.
    summary : Summary
        From :func:`analysis.sensitivity.summary.summarise`.
    jobs : sequence of Job
        Every job of the study, listed in the JSON with its status.
    outcomes : mapping of str to Outcome
        Outcome by job key.
    settings : mapping
        The study's settings, recorded in the JSON.
    command : str
        The command line, recorded in the JSON and the manifest.
    pdf : bool
        Also write ``sensitivity.pdf``.

    Returns
    -------
    dict of str to Path
        The files written by kind (``json``, ``csv``, ``mat``, ``pdf``);
        the manifest, :data:`MANIFEST`, is written last.
    """
    out = Path(out)
    doc = {"schema": "abcf-suspension/sensitivity", "schema_version": 1, "command": command,
           "settings": dict(settings), "rows": summary.rows, "verdicts": summary.verdicts,
           "jobs": [{"controller": j.controller, "parameter": j.parameter, "value": j.value,
                     "seed": j.seed, "arguments": list(j.arguments), "key": j.key,
                     "status": outcomes[j.key].status, "error": outcomes[j.key].error}
                    for j in jobs]}
    cols = summary_columns(summary)
    files = {OUTPUT_NAMES["json"]: json_bytes(jsonable(doc)),
             OUTPUT_NAMES["csv"]: _csv(cols),
             OUTPUT_NAMES["mat"]: mat_bytes({k: np.asarray(v, dtype=object if k in (
                 "parameter", "controller") else float) for k, v in cols.items()})}
    if pdf:
        files[OUTPUT_NAMES["pdf"]] = pdf_bytes(sensitivity_pages(summary),
                                               {"Title": "Sensitivity study"})
    write_file_set(out, files, MANIFEST, {"command": command},
                   members=OUTPUT_NAMES.values())
    return {k: out / v for k, v in OUTPUT_NAMES.items() if v in files}
