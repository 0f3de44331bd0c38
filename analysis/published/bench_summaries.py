"""The summary of a benchmark (``python -m bench.<name> --json``): counts and timings apart.

A benchmark writes ``{"results": ..., "machine": ...}`` itself (:mod:`bench._timing`):
operation counts, steps and checks that do not depend on the machine in ``results``,
every wall time with the machine's description, load average, repeats and date in
``machine``, which no test compares.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

__all__ = ["BENCH_FILE", "benchmark"]

BENCH_FILE = "bench.json"
"""The file a benchmark experiment's command writes (``--json {out}/bench.json``)."""


def benchmark(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of one benchmark run.

    Parameters
    ----------
    folder : Path
        The experiment's output folder, holding :data:`BENCH_FILE`.
    quick : bool
        Unused (the quick form writes the same keys from fewer repeats).

    Returns
    -------
    dict
        ``results`` and ``machine`` as the benchmark wrote them.

    Raises
    ------
    ValueError
        When the file is not a benchmark's record.
    """
    data = json.loads((Path(folder) / BENCH_FILE).read_text())
    if not (isinstance(data, dict) and isinstance(data.get("results"), dict)
            and isinstance(data.get("machine"), dict) and "timings" in data["machine"]):
        raise ValueError(f"{Path(folder) / BENCH_FILE} is not a benchmark's record")
    return {"results": data["results"], "machine": data["machine"]}
