"""Running the sensitivity study's tuning jobs: here, several processes at once, or on Dask.

:func:`run_jobs` reads back every job already finished in the cache folder,
then runs the others, each as ``python -m tuning.abc`` in its own process
(:func:`analysis.sensitivity.study.job_command`), or as one task each on a
Dask cluster (:mod:`analysis.sensitivity.distributed`).
"""

from __future__ import annotations

import signal
import subprocess
import threading
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path
from typing import Any, Callable, Iterable

from analysis.sensitivity.distributed import run_on_cluster
from analysis.sensitivity.study import (Job, Outcome, environment, job_command, job_outcome,
                                        read_outcome)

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
        Tuning processes at once (each with one thread).
    progress : callable, optional
        ``progress(done, total)`` after each job.
    kernel : {"auto", "simd", "scalar"}
        ``--kernel`` of every run (not part of the job key).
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

    Notes
    -----
    On SIGINT / SIGTERM (``KeyboardInterrupt`` in the main thread) the
    running jobs get SIGTERM, so each writes its checkpoint, and the
    interrupt is raised again once they have stopped.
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
    running: set[subprocess.Popen] = set()
    lock = threading.Lock()
    stopping = threading.Event()

    def run(job: Job) -> Outcome:
        folder = cache_dir / job.key
        folder.mkdir(parents=True, exist_ok=True)
        cmd = job_command(job, any(folder.glob("checkpoint*.json")), kernel)
        with lock:
            if stopping.is_set():
                return Outcome("failed", error="stopped")
            proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                    text=True, env=environment(), start_new_session=True,
                                    cwd=cache_dir)
            running.add(proc)
        try:
            _, err = proc.communicate()
        finally:
            with lock:
                running.discard(proc)
        return job_outcome(folder, proc.returncode, err)

    pool = ThreadPoolExecutor(max_workers=max(1, int(workers)))
    try:
        futures = {pool.submit(run, job): job for job in todo}
        for future in as_completed(futures):
            outcomes[futures[future].key] = future.result()
            count += 1
            if progress:
                progress(count, total)
    except KeyboardInterrupt:
        stopping.set()
        with lock:
            for proc in running:
                proc.send_signal(signal.SIGTERM)
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
    return outcomes
