"""Road profiles in CSV files: one writer and one reader (docs/roads.md, CSV files)."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import Any

import numpy as np

from model.workbench.files import atomic_write_bytes
from model.workbench.reading import check_nesting, read_text_file
from model.roads.profile import RoadProfile, check_time_grid

__all__ = ["load_road_csv", "save_road_csv"]

_MAX_BYTES = 2**30
"""Largest road CSV file read (1 GiB: a road of an hour at 1 kHz with its rates)."""

_CSV_HEIGHTS = ("z1", "z2", "z3", "z4")
_CSV_RATES = ("dz1", "dz2", "dz3", "dz4")


def save_road_csv(road: RoadProfile, path: str | Path) -> Path:
    """Write a road to a CSV file readable by :func:`load_road_csv`.

    Columns ``t, z1..z4, dz1..dz4`` (time [s], heights [m], rates [m/s]) with
    17 significant digits, so that a round trip is exact; two ``#`` comment
    lines record the road's name and settings (JSON). The file is written
    atomically (a temporary file renamed into place).

    Parameters
    ----------
    road : RoadProfile
        The road to write.
    path : str or Path
        Output file.

    Returns
    -------
    Path
        The path written.
    """
    if not isinstance(road, RoadProfile):
        raise ValueError(f"road must be a RoadProfile, got {type(road).__name__}")
    path = Path(path)
    data = np.column_stack([road.t, road.height, road.rate])
    header = (f"name: {road.name}\nsettings: {json.dumps(road.settings)}\n"
              + ",".join(("t",) + _CSV_HEIGHTS + _CSV_RATES))
    buf = io.StringIO()
    np.savetxt(buf, data, delimiter=",", fmt="%.17g", header=header, comments="# ")
    # np.savetxt prefixes the column line with "# " too; rewrite it as a plain header.
    lines = buf.getvalue().splitlines()
    lines[2] = lines[2][2:]
    return atomic_write_bytes(path, ("\n".join(lines) + "\n").encode())


def load_road_csv(path: str | Path) -> RoadProfile:
    """Read a road from a CSV file.

    The file has a header line naming the columns ``t, z1, z2, z3, z4`` and
    optionally ``dz1..dz4`` (time [s], heights under wheels 1..4 [m], rates
    [m/s]); other columns are ignored, lines starting with ``#`` are comments.
    Without a header line the columns are taken in that order (5 or 9
    columns). Rates absent from the file are computed with ``numpy.gradient``
    (second-order central differences).

    Parameters
    ----------
    path : str or Path
        CSV file.

    Returns
    -------
    RoadProfile
        Named ``"csv"``, settings ``{"path", "rates"}`` (``rates`` is
        ``"file"`` or ``"gradient"``), plus ``source_name`` and
        ``source_settings`` if the file carries the comment lines written by
        :func:`save_road_csv`.

    Raises
    ------
    ValueError
        If the file is missing, a folder, not UTF-8 text (a byte-order mark
        is accepted), not readable as CSV (a field over the csv module's
        131 072 characters), a column is missing, a value is not a number,
        or any value is NaN or infinite (the message names the file, the
        column, the line and the time), or if the time grid is not uniform.
    """
    path = Path(path)
    text = read_text_file(path, "road CSV file", _MAX_BYTES)
    try:
        return _read_road_csv(path, text)
    except csv.Error as exc:
        raise ValueError(f"road CSV {str(path)!r} is not a readable CSV file: {exc}") from None
    except UnicodeDecodeError as exc:
        raise ValueError(f"road CSV {str(path)!r} is not UTF-8 text: {exc.reason} "
                         f"({exc.object[exc.start:exc.start + 1]!r})") from None
    except OSError as exc:
        raise ValueError(f"road CSV {str(path)!r} cannot be read: {exc.strerror or exc}") from None


def _read_road_csv(path: Path, text: str) -> RoadProfile:
    meta: dict[str, Any] = {}
    rows: list[tuple[int, list[str]]] = []
    header: list[str] | None = None
    # read_text_file drops a byte-order mark (spreadsheet exports)
    with io.StringIO(text, newline="") as fh:
        for lineno, row in enumerate(csv.reader(fh), 1):
            if not row or not "".join(row).strip():
                continue
            first = row[0].strip()
            if first.startswith("#"):
                text = ",".join(row).lstrip("#").strip()
                key, _, value = text.partition(":")
                if key.strip() == "name":
                    meta["source_name"] = value.strip()
                elif key.strip() == "settings":
                    check_nesting(value, "road CSV file", path)  # deeper: one line, no crash
                    try:
                        meta["source_settings"] = json.loads(value)
                    except ValueError:
                        pass
                continue
            cells = [c.strip() for c in row]
            if header is None and not rows:
                try:
                    [float(c) for c in cells]
                except ValueError:
                    header = [c.lower() for c in cells]
                    continue
            rows.append((lineno, cells))
    if header is None:
        if rows and len(rows[0][1]) in (5, 9):
            header = ["t", *_CSV_HEIGHTS, *(_CSV_RATES if len(rows[0][1]) == 9 else ())]
        else:
            ncol = len(rows[0][1]) if rows else 0
            raise ValueError(f"road CSV {str(path)!r}: without a header line expected 5 columns "
                             f"(t, z1..z4) or 9 (t, z1..z4, dz1..dz4), got {ncol}")
    missing = [c for c in ("t",) + _CSV_HEIGHTS if c not in header]
    if missing:
        raise ValueError(f"road CSV {str(path)!r}: missing column(s) {', '.join(missing)}; "
                         f"found {', '.join(header)}")
    rate_cols = [c for c in _CSV_RATES if c in header]
    if rate_cols and len(rate_cols) != 4:
        raise ValueError(f"road CSV {str(path)!r}: give all of dz1..dz4 or none, "
                         f"found {', '.join(rate_cols)}")
    wanted = ["t", *_CSV_HEIGHTS, *rate_cols]
    index = [header.index(c) for c in wanted]
    if len(rows) < 2:
        raise ValueError(f"road CSV {str(path)!r}: needs at least 2 data lines, got {len(rows)}")
    data = np.empty((len(rows), len(wanted)))
    for r, (lineno, cells) in enumerate(rows):
        if len(cells) < len(header):
            raise ValueError(f"road CSV {str(path)!r} line {lineno}: expected {len(header)} "
                             f"columns, got {len(cells)}")
        for c, i in enumerate(index):
            try:
                data[r, c] = float(cells[i])
            except ValueError:
                raise ValueError(f"road CSV {str(path)!r} line {lineno}, column {wanted[c]}: "
                                 f"not a number: {cells[i]!r}") from None
    bad = np.argwhere(~np.isfinite(data))
    if bad.size:
        r, c = (int(v) for v in bad[0])
        at = f"t = {data[r, 0]:.6g} s, " if c > 0 and np.isfinite(data[r, 0]) else ""
        raise ValueError(f"road CSV {str(path)!r}: column {wanted[c]} has {data[r, c]} at "
                         f"{at}line {rows[r][0]}")
    t, _ = check_time_grid(data[:, 0], f"time column t of road CSV {str(path)!r}")
    height = data[:, 1:5]
    if rate_cols:
        rate = data[:, 5:9]
    else:
        rate = np.gradient(height, t, axis=0)
    settings = {"path": str(path), "rates": "file" if rate_cols else "gradient", **meta}
    return RoadProfile(t, height, rate, "csv", settings)
