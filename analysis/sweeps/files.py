"""The files of a sweep run: ``sweeps.json``, ``sweeps.csv`` and ``sweeps.pdf`` (and
``sweeps_spread.csv`` with contenders over seeds).

They are one result set (:func:`model.workbench.outputs.write_file_set`): each file is
written atomically, then the manifest :data:`MANIFEST` (the size and SHA-256
of each) last, so :func:`read_outputs` tells a complete set from one a killed
run left half old, half new. Floats keep ``repr`` precision and ``inf`` (a
rejected run) is the string "inf" in the JSON (:func:`model.workbench.files.jsonable`)
and ``inf`` in the CSV. Column and field meanings: ``docs/sweeps.md``,
"Outputs".
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import Any, Iterable

from model.workbench.figures import pdf_bytes
from model.workbench.files import jsonable
from model.workbench.reading import read_json_file
from model.workbench.outputs import verify_file_set, write_file_set

from analysis.sweeps.plots import sweep_figures
from analysis.sweeps.results import SweepsResult
from analysis.sweeps.spec import UNCERTAIN_PARAMETERS
from analysis.sweeps.stats import seed_groups, seeds_spread

__all__ = ["CSV_COLUMNS", "SPREAD_COLUMNS", "SPREAD_CSV", "PDF_METADATA", "OUTPUT_NAMES",
           "MANIFEST", "csv_bytes", "spread_csv_bytes", "write_outputs", "read_outputs"]

OUTPUT_NAMES = {"json": "sweeps.json", "csv": "sweeps.csv", "pdf": "sweeps.pdf"}
"""The files of a run, in the order they are written."""

MANIFEST = "sweeps.manifest.json"
"""The manifest of the result set, written after the files."""

CSV_COLUMNS = ("sweep", "axis", "unit", "index", "value", "contender", "J", "J_seat_point5",
               "J_body_point5", "rejected", "diverged", "pressure_ratio",
               "saturated_fraction", "relief_fraction", "stop_fraction", "airborne_fraction",
               "at_rest",
               "torque_x", "torque_y", "amplitude", *UNCERTAIN_PARAMETERS)
"""Header of ``sweeps.csv``: one row per sweep x point x contender."""

SPREAD_CSV = "sweeps_spread.csv"
"""Written (in the same result set) when contenders come over seeds."""

SPREAD_COLUMNS = ("sweep", "axis", "unit", "index", "value", "contender", "quantity", "n",
                  "mean", "std", "min", "max", "left_out_seeds")
"""Header of :data:`SPREAD_CSV`: one row per sweep x point x contender over seeds x
quantity (``J`` [m^2], ``ratio_to_passive`` [-]), the statistics over its seeds
(:func:`analysis.sweeps.stats.seeds_spread`)."""

PDF_METADATA = {"Title": "Robustness sweeps (Fig. 13 analogue)"}
"""Document information of ``sweeps.pdf``."""


def csv_bytes(result: SweepsResult) -> bytes:
    """The content of ``sweeps.csv`` (:data:`CSV_COLUMNS`).

    Parameters
    ----------
    result : SweepsResult
        From :func:`analysis.sweeps.run.run_sweeps`.

    Returns
    -------
    bytes
    """
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    for s in result.specs:
        for c, k in result.costs[s.name].items():
            J, Js, Jb = k.J(result.point5), k.J("seat"), k.J("body")
            for i, v in enumerate(s.values):
                flat = s.parameters(i).to_flat()
                pt = s.points[i]
                amp = dict(s.road.kwargs, **dict(pt.road)).get("amplitude", "")
                w.writerow([s.name, s.axis, s.unit, i, repr(float(v)), c, repr(float(J[i])),
                            repr(float(Js[i])), repr(float(Jb[i])), int(k.rejected[i]),
                            int(k.diverged[i]), repr(float(k.pressure_ratio[i])),
                            repr(float(k.saturated_fraction[i])),
                            repr(float(k.relief_fraction[i])), repr(float(k.stop_fraction[i])),
                            repr(float(k.airborne_fraction[i])), int(k.at_rest[i]),
                            pt.torque_x, pt.torque_y, amp,
                            *[repr(flat[n]) for n in UNCERTAIN_PARAMETERS]])
    return buf.getvalue().encode()


def spread_csv_bytes(result: SweepsResult) -> bytes:
    """The content of :data:`SPREAD_CSV` (:data:`SPREAD_COLUMNS`).

    Parameters
    ----------
    result : SweepsResult
        From :func:`analysis.sweeps.run.run_sweeps`.

    Returns
    -------
    bytes
    """
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(SPREAD_COLUMNS)
    spread = seeds_spread(result)
    for s in result.specs:
        for group, e in spread[s.name].items():
            for quantity in ("J", "ratio_to_passive"):
                if quantity not in e:
                    continue
                st = e[quantity]
                for i, v in enumerate(s.values):
                    w.writerow([s.name, s.axis, s.unit, i, repr(float(v)), group, quantity,
                                st["n"][i], *[repr(float(st[k][i]))
                                              for k in ("mean", "std", "min", "max")],
                                " ".join(str(x) for x in e["left_out"][i])])
    return buf.getvalue().encode()


def write_outputs(result: SweepsResult, out_dir: str | Path,
                  command: str | None = None) -> dict[str, Path]:
    """Write ``sweeps.json``, ``sweeps.csv``, ``sweeps.pdf`` and, last, :data:`MANIFEST`.

    Parameters
    ----------
    result : SweepsResult
        From :func:`analysis.sweeps.run.run_sweeps`.
    out_dir : path
        Output folder.
    command : str, optional
        Command line recorded in the JSON.

    Returns
    -------
    dict
        ``{"json": path, "csv": path, "pdf": path, "manifest": path}`` and, with
        contenders over seeds, ``"spread_csv"``.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    data = result.to_dict()
    if command:
        data["command"] = command
    text = json.dumps(jsonable(data), indent=2, allow_nan=False) + "\n"
    files = {OUTPUT_NAMES["json"]: text.encode(), OUTPUT_NAMES["csv"]: csv_bytes(result),
             OUTPUT_NAMES["pdf"]: pdf_bytes([fig for _, fig in sweep_figures(result)],
                                             PDF_METADATA)}
    extra = {}
    if seed_groups(result):
        files[SPREAD_CSV] = spread_csv_bytes(result)
        extra["spread_csv"] = out / SPREAD_CSV
    manifest = write_file_set(out, files, MANIFEST, {"command": command or ""})
    return {**{k: out / name for k, name in OUTPUT_NAMES.items()}, **extra,
            "manifest": manifest}


def read_outputs(out_dir: str | Path) -> dict[str, Any]:
    """The content of ``sweeps.json`` of a complete result set.

    Parameters
    ----------
    out_dir : str or Path
        The folder of a result set.

    Returns
    -------
    dict
        The parsed JSON.

    Raises
    ------
    ValueError
        If the manifest is missing or damaged, or a file is missing or is not
        the one the manifest records (an interrupted write or a changed file).
    """
    out = Path(out_dir)
    verify_file_set(out, MANIFEST)
    return read_json_file(out / OUTPUT_NAMES["json"], "sweeps file", 2**28)
