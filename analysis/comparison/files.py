"""The result set of a comparison: ``comparison.csv``, ``comparison.pdf``, ``comparison.json``.

:func:`write_comparison` stages the files, renames them into place and
writes ``comparison.manifest.json`` last
(:func:`model.workbench.outputs.write_file_set`).
"""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import Any

from model.workbench.figures import pdf_bytes
from model.workbench.files import json_bytes
from model.workbench.outputs import write_file_set

from analysis.comparison.pages import PDF_TITLE, comparison_pages
from analysis.comparison.run import ComparisonResult
from analysis.comparison.spread import spread_rows

__all__ = ["OUTPUT_NAMES", "MANIFEST", "csv_bytes", "write_comparison"]

OUTPUT_NAMES = {"csv": "comparison.csv", "pdf": "comparison.pdf", "json": "comparison.json"}
"""Files of a comparison's result set, in the order they are written."""


MANIFEST = "comparison.manifest.json"
"""Manifest of the result set, written last (:func:`model.workbench.outputs.write_file_set`)."""


def csv_bytes(rows: list[dict[str, Any]]) -> bytes:
    """The content of ``comparison.csv``: one line per row, a column per key.

    Parameters
    ----------
    rows : list of dict
        :meth:`ComparisonResult.rows` and
        :func:`analysis.comparison.spread.spread_rows`.

    Returns
    -------
    bytes
        UTF-8 CSV with a header line; the columns in order of first appearance,
        ``error`` last; floats written with ``repr`` (every digit), a missing
        value empty.
    """
    columns = list(dict.fromkeys(k for r in rows for k in r if k != "error")) + ["error"]
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(columns)
    for r in rows:
        writer.writerow([repr(r[c]) if isinstance(r.get(c), float) else r.get(c, "")
                         for c in columns])
    return buf.getvalue().encode()


def write_comparison(result: ComparisonResult, out: str | Path, command: str | None = None,
                     pdf: bool = True) -> dict[str, Path]:
    """Write ``comparison.csv``, ``comparison.pdf`` and ``comparison.json`` as one result set.

    The files are staged, renamed into place, then ``comparison.manifest.json``
    with the size and SHA-256 of each is written last
    (:func:`model.workbench.outputs.write_file_set`); a ``comparison.pdf`` of an earlier
    run is removed when ``pdf`` is False. :func:`model.workbench.outputs.verify_file_set`
    tells a complete set from a mixture of two runs (one killed while writing).

    Parameters
    ----------
    result : ComparisonResult
        From :func:`analysis.comparison.run.compare`.
    out : str or Path
        Output folder (created).
    command : str, optional
        The command line, recorded in the JSON.
    pdf : bool
        Also write the PDF report.

    Returns
    -------
    dict of str to Path
        ``{"csv": ..., "pdf": ..., "json": ...}`` of the files written (the
        manifest is not listed).
    """
    out = Path(out)
    contents = {OUTPUT_NAMES["csv"]: csv_bytes(result.rows() + spread_rows(result))}
    if pdf:
        contents[OUTPUT_NAMES["pdf"]] = pdf_bytes(comparison_pages(result),
                                                  {"Title": PDF_TITLE})
    contents[OUTPUT_NAMES["json"]] = json_bytes(result.to_dict(command))
    write_file_set(out, contents, MANIFEST, {"command": command},
                   members=OUTPUT_NAMES.values())
    return {kind: out / OUTPUT_NAMES[kind] for kind in ("csv", "pdf", "json")
            if OUTPUT_NAMES[kind] in contents}
