"""Sweeps on a Dask ``distributed`` cluster (optional extra ``dask[distributed]``).

The client ships only picklable specifications (:class:`analysis.sweeps.SweepSpec`,
:class:`analysis.sweeps.ContenderSpec` and point indices), never CasADi
objects. Each worker process builds the contender and compiles (or loads
from its disk cache) the generated code itself, once: :func:`worker_runner`
keeps the runners of the process. The points of a sweep are split into
tasks of consecutive indices; each task is one
:meth:`model.compute.batch.BatchCostRunner.run` call on that worker's threads, and
its results are joined in index order, so the numbers equal a local run.

Workers must have this project installed (the same source and package
versions as the client: a mismatch is warned about, since the cache key is
made on the client).

Dependencies point one way: this module uses the specifications, the batch
(:func:`analysis.sweeps.evaluate.evaluate_sweep`) and the code hash of the
cache; :func:`analysis.sweeps.run.run_sweeps` calls it, never the reverse.
"""

from __future__ import annotations

import math
import os
import platform
import socket
import threading
import warnings
from functools import lru_cache
from typing import Any, Callable, Sequence

from model.compute.batch import DEFAULT_WORKERS
from model.workbench.dask import (DEFAULT_PORT, SCHEDULER_TIMEOUT, parse_address,
                                  require_distributed, run_tasks, wait_for_a_worker)
from model.workbench.dask import probe_scheduler as _probe_scheduler
from model.workbench.files import package_versions

from analysis.sweeps.cache import code_fingerprint
from analysis.sweeps.contenders import ContenderSpec
from analysis.sweeps.evaluate import evaluate_sweep
from analysis.sweeps.results import SweepCosts
from analysis.sweeps.spec import SweepSpec

__all__ = ["SCHEDULER_TIMEOUT", "DEFAULT_PORT", "require_distributed", "parse_address",
           "probe_scheduler", "worker_runner", "evaluate_points", "evaluate_on_cluster"]

_BUILD_LOCK = threading.Lock()


@lru_cache(maxsize=16)
def probe_scheduler(address: str, timeout: float = SCHEDULER_TIMEOUT) -> str:
    """:func:`model.workbench.dask.probe_scheduler`, remembered per address and timeout.

    Parameters
    ----------
    address : str
        The scheduler's address.
    timeout : float
        Seconds to wait for an answer [s].

    Returns
    -------
    str
        The address as ``tcp://HOST:PORT``.
    """
    return _probe_scheduler(address, timeout)


def _cached_runner(spec: ContenderSpec, workers: int, compile: Any) -> Any:
    return spec.cost_runner(workers, compile)


def worker_runner(spec: ContenderSpec, workers: int, compile: Any = None) -> Any:
    """The compiled cost runner of a contender, built once per process.

    Parameters
    ----------
    spec : ContenderSpec
        The contender.
    workers : int
        Threads of one batch.
    compile : CompileOptions, optional
        How the runner is compiled (the batch kernel); part of the cache key.

    Returns
    -------
    BatchCostRunner
        The same object for the same arguments within one process.
    """
    with _BUILD_LOCK:  # two tasks of one worker must not build the same runner twice
        return _cached_runner(spec, workers, compile)


def evaluate_points(sweep: SweepSpec, contender: ContenderSpec, indices: Sequence[int],
                    workers: int, compile: Any = None) -> dict[str, Any]:
    """A task: some points of a sweep, on the worker that runs it.

    Parameters
    ----------
    sweep : SweepSpec
        The sweep.
    contender : ContenderSpec
        The contender.
    indices : sequence of int
        The points to run.
    workers : int
        Threads of one batch on the worker.
    compile : CompileOptions, optional
        How the runner is compiled (default :class:`model.compute.compiled.CompileOptions`).

    Returns
    -------
    dict
        ``costs`` (:class:`analysis.sweeps.SweepCosts`), ``versions``,
        ``code`` (the worker's :func:`analysis.sweeps.cache.code_fingerprint`),
        ``libc`` (its C library, whose ``sin``/``exp`` the compiled code calls),
        ``host`` and ``pid``.
    """
    runner = worker_runner(contender, workers, compile)
    return {"costs": evaluate_sweep(sweep, runner, contender.name, indices),
            "versions": package_versions(), "code": code_fingerprint(),
            "libc": " ".join(platform.libc_ver()),
            "host": socket.gethostname(), "pid": os.getpid()}


def _comparable(versions: dict[str, str]) -> dict[str, str]:
    return {k: v for k, v in versions.items() if k != "platform"}


def _chunks(n: int, size: int) -> list[tuple[int, ...]]:
    return [tuple(range(a, min(a + size, n))) for a in range(0, n, size)]


def evaluate_on_cluster(tasks: Sequence[tuple[SweepSpec, ContenderSpec]], scheduler: Any, *,
                        workers: int = DEFAULT_WORKERS, points_per_task: int | None = None,
                        progress: Callable[[int], Any] | None = None,
                        done: Callable[[int, SweepCosts], Any] | None = None,
                        timeout: float = SCHEDULER_TIMEOUT,
                        compile: Any = None) -> list[SweepCosts]:
    """Evaluate sweeps on a Dask cluster.

    Parameters
    ----------
    tasks : sequence of (SweepSpec, ContenderSpec)
        The sweeps to evaluate, each for one contender.
    scheduler : str or distributed.Client
        Scheduler address (``tcp://host:8786``) or a connected client.
    workers : int
        Threads of one batch on a worker.
    points_per_task : int, optional
        Points per task (default: a sweep split evenly over the cluster's
        workers).
    progress : callable, optional
        Called with the number of points of each finished task.
    done : callable, optional
        Called as ``done(k, costs)`` as soon as every point of ``tasks[k]``
        is back (the caller caches it, so an interrupted run keeps it).
    timeout : float
        Seconds to wait for the scheduler to accept and to answer [s]
        (:func:`probe_scheduler`, then the client's connection), for a first
        worker, and longest time without a worker while tasks remain
        (:func:`model.workbench.dask.run_tasks`).
    compile : CompileOptions, optional
        How the runner is compiled (default :class:`model.compute.compiled.CompileOptions`).

    Returns
    -------
    list of SweepCosts
        One per task, in order; ``wall_time`` sums the tasks' compute times.

    Raises
    ------
    ValueError
        When ``distributed`` is missing, no Dask scheduler answers at the
        address (:func:`probe_scheduler`), the scheduler has no worker
        within ``timeout``, or a task fails (one line naming its sweep,
        contender and points; the unfinished tasks are cancelled).
    """
    distributed = require_distributed()
    own = not isinstance(scheduler, distributed.Client)
    if own:
        address = probe_scheduler(scheduler, timeout)
        try:
            client = distributed.Client(address, timeout=f"{timeout:g}s")
        except (OSError, TimeoutError) as exc:
            raise ValueError(f"no Dask scheduler at {address}: {exc}") from None
    else:
        client = scheduler
    try:
        # tasks would wait for a worker forever: wait for one, or say there is none
        n_workers = max(1, len(wait_for_a_worker(client, timeout)))
        parts_of, where = [], []
        for k, (sweep, contender) in enumerate(tasks):
            size = points_per_task or math.ceil(sweep.n / n_workers)
            for idx in _chunks(sweep.n, max(1, int(size))):
                parts_of.append((len(where), evaluate_points,
                                 (sweep, contender, idx, workers, compile)))
                where.append(k)
        parts: dict[int, dict] = {}
        missing = [where.count(k) for k in range(len(tasks))]

        def part_done(i: int, got: dict) -> None:
            parts[i] = got
            if progress is not None:
                progress(got["costs"].ise.shape[0])
            missing[where[i]] -= 1
            if done is not None and missing[where[i]] == 0:
                done(where[i], _joined(parts, where, where[i]))

        def what(i: int) -> str:
            sweep, contender = tasks[where[i]]
            idx = parts_of[i][2][2]
            return f"sweep {sweep.name}, {contender.name}, points {idx[0]}..{idx[-1]}"

        run_tasks(client, parts_of, part_done, what=what,
                  kept="the sweeps finished before are kept in the cache, when one is used",
                  timeout=timeout)
    finally:
        if own:
            client.close()
    local_code, local_versions = code_fingerprint(), _comparable(package_versions())
    local_libc = " ".join(platform.libc_ver())
    for p in parts.values():
        if p["code"] != local_code or _comparable(p["versions"]) != local_versions:
            warnings.warn(f"Dask worker {p['host']} (pid {p['pid']}) runs other source or "
                          "package versions than this client; the cache is keyed by the "
                          "client's", stacklevel=2)
            break
        if p.get("libc", local_libc) != local_libc:
            warnings.warn(f"Dask worker {p['host']} (pid {p['pid']}) runs another C library "
                          f"({p['libc']}, here {local_libc}): its sin and exp may differ in "
                          "the last bit, and so may the costs (docs/sweeps.md)", stacklevel=2)
            break
    return [_joined(parts, where, k) for k in range(len(tasks))]


def _joined(parts: dict[int, dict], where: list[int], k: int) -> SweepCosts:
    """The costs of task ``k``: its parts in index order."""
    return SweepCosts.concatenate([parts[i]["costs"] for i in range(len(where))
                                   if where[i] == k])
