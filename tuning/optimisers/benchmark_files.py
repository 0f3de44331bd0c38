"""The file of the ABC benchmarks, ``abc_benchmarks.json``: its schema, writer and reader.

What :func:`tuning.optimisers.benchmark_study.run_benchmarks` returns, as plain JSON; the
reader needs nothing of the optimiser (it is what :mod:`analysis.published` reads).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping

from model.workbench.files import write_json
from model.workbench.reading import read_json_file

__all__ = ["BENCHMARKS_FILE", "BENCHMARKS_SCHEMA", "BENCHMARKS_VERSION", "write_benchmarks",
           "read_benchmarks"]

BENCHMARKS_FILE = "abc_benchmarks.json"
"""The file :func:`write_benchmarks` writes in its folder."""

BENCHMARKS_SCHEMA = "abc_benchmarks"
"""The ``schema`` tag of that file."""

BENCHMARKS_VERSION = 1
"""Its ``schema_version``."""


def write_benchmarks(folder: str | Path, data: Mapping[str, Any]) -> Path:
    """Write :func:`tuning.optimisers.benchmark_study.run_benchmarks`' result as ``folder/abc_benchmarks.json``.

    Parameters
    ----------
    folder : str or Path
        The output folder (created if missing).
    data : mapping
        The result of :func:`~tuning.optimisers.benchmark_study.run_benchmarks`.

    Returns
    -------
    Path
        The file written.
    """
    return write_json(Path(folder) / BENCHMARKS_FILE, dict(data))


def read_benchmarks(path: str | Path) -> dict[str, Any]:
    """Read an ``abc_benchmarks.json`` (or the folder that holds one).

    Parameters
    ----------
    path : str or Path
        The file or its folder.

    Returns
    -------
    dict
        Its content.

    Raises
    ------
    ValueError
        When it is not an ``abc_benchmarks`` file of this version.
    """
    path = Path(path)
    if path.is_dir():
        path = path / BENCHMARKS_FILE
    data = read_json_file(path, "benchmarks file", 2**28)
    if not isinstance(data, dict) or data.get("schema") != BENCHMARKS_SCHEMA:
        raise ValueError(f"{path} is not an {BENCHMARKS_SCHEMA} file")
    if data.get("schema_version") != BENCHMARKS_VERSION:
        raise ValueError(f"{path} has schema version {data.get('schema_version')!r}; this "
                         f"reader reads version {BENCHMARKS_VERSION}")
    return data
