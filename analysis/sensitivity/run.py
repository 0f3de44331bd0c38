"""Running the sensitivity study's tuning jobs: in worker processes, or on Dask.

:func:`run_jobs` reads back every job already finished in the cache folder,
then runs the others, each by the tuning library's job function
(:func:`analysis.sensitivity.outcomes.run_study_job`, which calls
:func:`tuning.job.run_into_folder`), several at
once in worker processes with one simulation thread each
(:func:`model.workbench.processes.run_in_processes`), or as one task each on a
Dask cluster (:mod:`analysis.sensitivity.distributed`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable, Iterable

from model.workbench.processes import run_in_processes

from analysis.sensitivity.distributed import run_on_cluster
from analysis.sensitivity.outcomes import Outcome, one_line, read_outcome, run_study_job
from analysis.sensitivity.study import Job

__all__ = ["run_jobs"]


def run_jobs(jobs: Iterable[Job], cache_dir: Path, workers: int = 1,
             progress: Callable[[int, int], None] | None = None, *, kernel: str = "auto",
             scheduler: Any = None, scheduler_timeout: float | None = None
             ) -> dict[str, Outcome]:
    """Run the jobs not yet finished in ``cache_dir``, ``workers`` at a time.

    Parameters
    ----------
    jobs : iterable of Job
        The jobs of the study (:func:`~analysis.sensitivity.study.plan_jobs`).
    cache_dir : Path
        Holds one folder per job key.
    workers : int
        Worker processes at once (each with one simulation thread).
    progress : callable, optional
        ``progress(done, total)`` after each job.
    kernel : {"auto", "simd", "scalar"}
        The batch kernel of every job (not part of the job key).
    scheduler : str or distributed.Client, optional
        Run each job as one task on this Dask cluster
        (:mod:`analysis.sensitivity.distributed`); ``workers`` is then unused.
    scheduler_timeout : float, optional
        [s] for the scheduler to answer and for a worker to join.

    Returns
    -------
    dict
        Outcome by job key. A job that fails is an outcome ``"failed"``
        with its message; the others go on.

    Raises
    ------
    KeyboardInterrupt
        SIGINT / SIGTERM: every worker process got SIGTERM and stopped, each
        running job at its last checkpoint (the next call resumes them).
    """
    unique = {j.key: j for j in jobs}
    outcomes: dict[str, Outcome] = {}
    todo = []
    for key, job in unique.items():
        done = read_outcome(cache_dir / key)
        if done is not None:
            outcomes[key] = done
        else:
            todo.append(job)
    total, count = len(unique), len(outcomes)
    if scheduler is not None:
        outcomes.update(run_on_cluster(todo, cache_dir, scheduler, kernel=kernel,
                                       timeout=scheduler_timeout, done=count, total=total,
                                       progress=progress))
        return outcomes
    if progress:
        progress(count, total)

    def finished(job: Job, outcome: Outcome) -> None:
        outcomes[job.key] = outcome

    def failed(job: Job, exc: Exception) -> None:  # the worker died (out of memory ...)
        outcomes[job.key] = Outcome("failed", error=f"the run failed ({one_line(exc)})")

    run_in_processes([(job, run_study_job, (job, cache_dir / job.key, kernel)) for job in todo],
                     finished, processes=max(1, int(workers)), on_error=failed,
                     progress=None if not progress else lambda n, _: progress(count + n, total))
    return outcomes
