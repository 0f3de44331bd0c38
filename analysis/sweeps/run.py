"""Running sweeps: the cache first, then the pending batches here or on Dask.

All points of one sweep for one contender go to one
:meth:`model.compute.batch.BatchCostRunner.run` call (threads over the points), or,
given a Dask scheduler, to the cluster (:mod:`analysis.sweeps.distributed`).
Results are cached per sweep and contender (:mod:`analysis.sweeps.cache`), each
as soon as it is finished, so an interrupted run keeps what it finished and a
rerun resumes from there. A
diverged run gets ``J = inf`` and a flag (the physical limits are counted, not rejected);
it never stops a sweep.
"""

from __future__ import annotations

import time
import warnings
from pathlib import Path
from typing import Any, Callable, Sequence

from model.compute.batch import DEFAULT_WORKERS
from model.compute.compiled import CompileOptions
from model.workbench.files import package_versions
from model.workbench.progress import progress_bar
from model.workbench.validation import require_int

from analysis.sweeps.cache import (CacheWarning, cache_key, cache_path, code_fingerprint,
                                   load_cached, store)
from analysis.sweeps.contenders import ContenderSpec
from analysis.sweeps.distributed import SCHEDULER_TIMEOUT, evaluate_on_cluster
from analysis.sweeps.evaluate import evaluate_sweep
from analysis.sweeps.results import SweepCosts, SweepsResult
from analysis.sweeps.spec import SweepSettings, SweepSpec, check_point5

__all__ = ["run_sweeps"]


def run_sweeps(specs: Sequence[SweepSpec], contenders: Sequence[ContenderSpec], *,
               cache_dir: str | Path | None = None, use_cache: bool = True,
               workers: int = DEFAULT_WORKERS, scheduler: Any = None, progress: bool = False,
               point5: str = "seat", settings: SweepSettings | None = None,
               notes: Sequence[str] = (),
               scheduler_timeout: float = SCHEDULER_TIMEOUT,
               compile: CompileOptions | None = None) -> SweepsResult:
    """Evaluate sweeps for contenders, reading and writing the cache.

    Parameters
    ----------
    specs : sequence of SweepSpec
        From :func:`analysis.sweeps.define_sweeps`.
    contenders : sequence of ContenderSpec
        From :func:`analysis.sweeps.contender_specs`.
    cache_dir : path, optional
        Folder of cached results (none: no cache).
    use_cache : bool
        Read cached results (``False``: recompute; new results are still written).
    workers : int
        Threads of one batch (:class:`model.compute.batch.BatchCostRunner`), on this
        machine or on each Dask worker.
    scheduler : str or distributed.Client, optional
        Address of a Dask scheduler (or a client): run the points there
        (:func:`analysis.sweeps.distributed.evaluate_on_cluster`).
    progress : bool
        Show a tqdm bar of the points.
    point5 : {"seat", "body"}
        The fifth point of eq. (20): the seat or the body under it.
    settings : SweepSettings, optional
        Recorded in the result.
    notes : sequence of str
        Recorded in the result.
    scheduler_timeout : float
        Seconds to wait for the scheduler to accept and to answer.
    compile : CompileOptions, optional
        How the runners are compiled (the batch kernel, ``--kernel``: every
        kernel gives the same results to the last bit, so it is not part of
        the cache key).

    Returns
    -------
    SweepsResult
    """
    check_point5(point5)
    if not specs:
        raise ValueError("no sweep to run")
    if not contenders:
        raise ValueError("no contender to compare")
    require_int("workers", workers, 1)
    t0 = time.perf_counter()
    versions, code = package_versions(), code_fingerprint()
    folder = Path(cache_dir) if cache_dir is not None else None
    costs: dict[str, dict[str, SweepCosts]] = {s.name: {} for s in specs}
    pending: list[tuple[SweepSpec, ContenderSpec, str]] = []
    for c in contenders:
        for s in specs:
            key = cache_key(s, c, versions, code)
            hit = load_cached(cache_path(folder, s, c, key), s, key) if (
                folder is not None and use_cache) else None
            if hit is not None:
                costs[s.name][c.name] = hit
            else:
                pending.append((s, c, key))
    if pending:
        def finished(k: int, result: SweepCosts) -> None:
            s, c, key = pending[k]
            costs[s.name][c.name] = result
            if folder is not None:  # at once: an interrupted run keeps it
                path = cache_path(folder, s, c, key)
                try:
                    store(path, key, s, c, result, versions, code)
                except OSError as exc:  # a full disk, a folder in the way: not fatal
                    warnings.warn(f"cache file {path} cannot be written "
                                  f"({exc.strerror or exc}); this sweep is not cached",
                                  CacheWarning, stacklevel=2)

        _evaluate([(s, c) for s, c, _ in pending], workers, scheduler, progress, finished,
                  scheduler_timeout, compile)
    names = tuple(c.name for c in contenders)
    costs = {s: {n: costs[s][n] for n in names} for s in costs}
    return SweepsResult(
        specs=tuple(specs), contenders=names,
        provenance={c.name: c.provenance() for c in contenders}, costs=costs,
        settings={**(settings.to_dict() if settings else {}), "workers": workers,
                  "scheduler": None if scheduler is None else str(scheduler),
                  "cache": None if folder is None else str(folder), "code": code},
        versions=versions, notes=tuple(notes), wall_time=time.perf_counter() - t0,
        point5=point5)


Done = Callable[[int, SweepCosts], Any]


def _evaluate(tasks: Sequence[tuple[SweepSpec, ContenderSpec]], workers: int, scheduler: Any,
              progress: bool, done: Done, timeout: float, compile: Any = None) -> None:
    """Evaluate tasks with a progress bar, on Dask when a scheduler is given;
    ``done(k, costs)`` is called as each task finishes."""
    bar = progress_bar(sum(s.n for s, _ in tasks), "sweeps", "run", quiet=not progress)
    try:
        if scheduler is not None:
            evaluate_on_cluster(tasks, scheduler, workers=workers, progress=bar.update,
                                done=done, timeout=timeout, compile=compile)
        else:
            _evaluate_locally(tasks, workers, bar, done, compile)
    finally:
        bar.close()


def _evaluate_locally(tasks: Sequence[tuple[SweepSpec, ContenderSpec]], workers: int,
                      bar: Any, done: Done, compile: Any = None) -> None:
    """Evaluate tasks on this machine, one compiled runner per contender."""
    runners: dict[ContenderSpec, Any] = {}
    for k, (s, c) in enumerate(tasks):
        if c not in runners:
            runners[c] = c.cost_runner(workers, compile)
        done(k, evaluate_sweep(s, runners[c], c.name))
        bar.update(s.n)
