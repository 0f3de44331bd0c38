"""Timing helpers shared by the benchmark scripts: medians, the machine, the JSON record."""

from __future__ import annotations

import datetime
import os
import platform
import subprocess
import time
from pathlib import Path
from typing import Any, Callable, Mapping

import numpy as np

from model.workbench.files import write_json

__all__ = ["median_time", "machine_description", "Record"]


def median_time(fn: Callable[[], object], repeats: int, warmup: bool = False) -> float:
    """Median wall time of ``fn()`` over ``repeats`` calls [s], after one
    untimed call when ``warmup`` is true."""
    if warmup:
        fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return " ".join(line.split(":", 1)[1].split())
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _memory_gib() -> float | None:
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal:"):
                return round(int(line.split()[1]) / 2**20, 1)
    except (OSError, ValueError):
        pass
    return None


def _gcc_version() -> str:
    try:
        proc = subprocess.run(["gcc", "-dumpfullversion"], capture_output=True, text=True,
                              timeout=30)
    except (OSError, subprocess.SubprocessError):
        return "none"
    return proc.stdout.strip() or "none"


def machine_description() -> dict[str, Any]:
    """What the wall times depend on: the CPU, its cores and vector sets, memory, versions.

    Returns
    -------
    dict
        ``description`` (one line), ``cpu``, ``cores``, ``memory_gib``,
        ``vector_sets``, ``machine``, ``python``, ``casadi``, ``gcc``.
    """
    import casadi as ca

    from model.compute.cpu import vector_isas
    cores, memory = os.cpu_count(), _memory_gib()
    sets = [i.name for i in vector_isas()]
    info = {"cpu": _cpu_model(), "cores": cores, "memory_gib": memory, "vector_sets": sets,
            "machine": platform.machine(), "python": platform.python_version(),
            "casadi": ca.__version__, "gcc": _gcc_version()}
    info["description"] = (f"{cores} cores ({info['cpu']}, {info['machine']}"
                           f"{', ' + '/'.join(sets) if sets else ''}), "
                           f"{memory:g} GiB, Python {info['python']}, CasADi {info['casadi']}, "
                           f"gcc {info['gcc']}")
    return info


class Record:
    """The JSON record of one benchmark run: started when made, written by :meth:`write`.

    Parameters
    ----------
    command : str
        The command as run (``python -m bench.bench_model ...``).
    """

    def __init__(self, command: str) -> None:
        self.command = command
        self.started = datetime.datetime.now(datetime.timezone.utc)
        self.load_before = [round(x, 2) for x in os.getloadavg()]

    def write(self, path: str | Path | None, results: Mapping[str, Any],
              timings: Mapping[str, Any], repeats: Mapping[str, int]) -> None:
        """Write ``{"results": results, "machine": {...}}`` to ``path`` atomically.

        Parameters
        ----------
        path : str or Path or None
            The file (``--json``); None writes nothing.
        results : mapping
            What does not depend on the machine (counts, checks).
        timings : mapping
            Every wall time [s], by name.
        repeats : mapping
            The number of repeats of each median, by name.
        """
        if path is None:
            return
        machine = {**machine_description(), "command": self.command,
                   "date": self.started.date().isoformat(),
                   "started_utc": self.started.isoformat(timespec="seconds"),
                   "load_average_before": self.load_before,
                   "load_average_after": [round(x, 2) for x in os.getloadavg()],
                   "repeats": dict(repeats), "timings": dict(timings)}
        write_json(path, {"results": dict(results), "machine": machine})
