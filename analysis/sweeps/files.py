"""The files of a sweep run: ``sweeps.json``, ``sweeps.csv`` and ``sweeps.pdf``.

Each is written atomically; floats keep ``repr`` precision and ``inf`` (a
rejected run) is the string "inf" in the JSON (:func:`model.files.jsonable`)
and ``inf`` in the CSV. Column and field meanings: ``docs/sweeps.md``,
"Outputs".
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

from model.figures import write_pdf
from model.files import atomic_write_bytes, write_json

from .plots import sweep_figures
from .results import SweepsResult
from .spec import UNCERTAIN_PARAMETERS

__all__ = ["CSV_COLUMNS", "PDF_METADATA", "csv_bytes", "write_outputs"]

CSV_COLUMNS = ("sweep", "axis", "unit", "index", "value", "contender", "J", "J_seat_point5",
               "J_body_point5", "rejected", "diverged", "overpressure", "pressure_ratio",
               "saturated_fraction", "torque_x", "torque_y", "amplitude", *UNCERTAIN_PARAMETERS)
"""Header of ``sweeps.csv``: one row per sweep x point x contender."""

PDF_METADATA = {"Title": "Robustness sweeps (Fig. 13 analogue)"}
"""Document information of ``sweeps.pdf``."""


def csv_bytes(result: SweepsResult) -> bytes:
    """The content of ``sweeps.csv`` (:data:`CSV_COLUMNS`)."""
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
                            int(k.diverged[i]), int(k.overpressure[i]),
                            repr(float(k.pressure_ratio[i])),
                            repr(float(k.saturated_fraction[i])), pt.torque_x, pt.torque_y, amp,
                            *[repr(flat[n]) for n in UNCERTAIN_PARAMETERS]])
    return buf.getvalue().encode()


def write_outputs(result: SweepsResult, out_dir: str | Path,
                  command: str | None = None) -> dict[str, Path]:
    """Write ``sweeps.json``, ``sweeps.csv`` and ``sweeps.pdf`` atomically.

    Parameters
    ----------
    result : SweepsResult
    out_dir : path
    command : str, optional
        Command line recorded in the JSON.

    Returns
    -------
    dict
        ``{"json": path, "csv": path, "pdf": path}``.
    """
    out = Path(out_dir)
    data = result.to_dict()
    if command:
        data["command"] = command
    return {"json": write_json(out / "sweeps.json", data),
            "csv": atomic_write_bytes(out / "sweeps.csv", csv_bytes(result)),
            "pdf": write_pdf(out / "sweeps.pdf", [fig for _, fig in sweep_figures(result)],
                             PDF_METADATA)}
