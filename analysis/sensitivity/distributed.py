"""The sensitivity study's tuning jobs on a Dask ``distributed`` cluster (``--scheduler``).

Each job is one task (:func:`job_task`) that runs, on the worker that takes
it, the same job as a local run (:func:`analysis.sensitivity.outcomes.run_study_job`,
the tuning library's :func:`tuning.job.run_into_folder`) in a temporary
folder named by the job's key, and returns that job folder's files as bytes
with the outcome. The client (:func:`run_on_cluster`, through
:func:`model.workbench.dask.run_tasks`) writes them into ``CACHE/<key>/`` as
each task ends (checkpoints first, the result set's manifest last, each file
atomically), so a job's files equal those of a local run but for the
recorded wall times.

The client sends the job folder's ``checkpoint*.json`` with the task, so a
stopped job resumes on the worker as it would locally. The job (its settings)
and bytes travel; the worker runs it with its own copy of the workbench. The
connection and the worker check are those of :mod:`model.workbench.dask`.

A task that fails on the cluster (its worker died twice ...) is the job's
outcome ``"failed"`` with a one-line error, as a failing local run is; the
other jobs go on. On SIGINT / SIGTERM the tasks not yet started are
cancelled; the jobs already running on workers finish there, but their
files are not written (a rerun runs or resumes them).
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

from model.workbench.dask import (SCHEDULER_TIMEOUT, connect, run_tasks, task_failure,
                                  wait_for_a_worker)
from model.workbench.files import atomic_write_bytes
from model.workbench.outputs import FolderLock
from tuning.results import MANIFEST_NAME

from analysis.sensitivity.outcomes import Outcome, run_study_job
from analysis.sensitivity.study import Job

__all__ = ["TASK_RETRIES", "job_task", "write_job_folder", "run_on_cluster"]

TASK_RETRIES = 1
"""Times a job's task is submitted again after it failed (a worker died ...)."""


def _where() -> str:
    try:
        from distributed import get_worker
        return f"Dask worker {get_worker().address}"
    except (ImportError, ValueError):
        return "this process"


def job_task(job: Job, checkpoints: Mapping[str, bytes], kernel: str = "auto") -> dict[str, Any]:
    """A task: run ``job`` on this worker in a temporary folder.

    Parameters
    ----------
    job : Job
        The tuning job.
    checkpoints : mapping of file name to bytes
        The client's ``checkpoint*.json`` of the job folder (resume).
    kernel : str
        The batch kernel of the run.

    Returns
    -------
    dict
        ``outcome`` (:func:`~analysis.sensitivity.outcomes.run_study_job`'s), ``files``
        (every file of the job folder: name to bytes) and ``where``.
    """
    with tempfile.TemporaryDirectory(prefix="abcf-sensitivity-") as tmp:
        folder = Path(tmp) / job.key
        folder.mkdir()
        for name, data in checkpoints.items():
            (folder / Path(name).name).write_bytes(data)
        outcome = run_study_job(job, folder, kernel)
        files = {p.name: p.read_bytes() for p in sorted(folder.iterdir())
                 if p.is_file() and not p.name.startswith(".")}
    return {"outcome": outcome, "files": files, "where": _where()}


def write_job_folder(folder: Path, files: Mapping[str, bytes]) -> None:
    """Write a job's files from :func:`job_task` into ``folder``.

    Checkpoints first (the folder's other ``checkpoint*.json`` removed, as
    the run promoted or replaced them), then the other files, the result
    set's manifest last; each atomically, with the folder locked (as a local
    run locks it).

    Parameters
    ----------
    folder : Path
        The job folder (``cache_dir / job.key``).
    files : mapping of str to bytes
        ``files`` of :func:`job_task`: file name to content.
    """
    folder.mkdir(parents=True, exist_ok=True)
    checkpoints = {n: d for n, d in files.items()
                   if n.startswith("checkpoint") and n.endswith(".json")}
    with FolderLock(folder):
        for name, data in checkpoints.items():
            atomic_write_bytes(folder / name, data)
        for old in folder.glob("checkpoint*.json"):
            if old.name not in checkpoints:
                old.unlink()
        for name, data in files.items():
            if name not in checkpoints and name != MANIFEST_NAME:
                atomic_write_bytes(folder / name, data)
        if MANIFEST_NAME in files:
            atomic_write_bytes(folder / MANIFEST_NAME, files[MANIFEST_NAME])


def _checkpoints(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.glob("checkpoint*.json"))} \
        if folder.is_dir() else {}


def run_on_cluster(jobs: Sequence[Job], cache_dir: Path, scheduler: Any, *,
                   kernel: str = "auto", timeout: float | None = None, done: int = 0,
                   total: int | None = None,
                   progress: Callable[[int, int], None] | None = None) -> dict[str, Outcome]:
    """Run ``jobs`` as tasks on ``scheduler``'s cluster, writing each job folder as it ends.

    Parameters
    ----------
    jobs : sequence of Job
        The jobs to run (not yet finished in ``cache_dir``).
    cache_dir : Path
        Holds one folder per job key.
    scheduler : str or distributed.Client
        The scheduler's address, or a client connected to it.
    kernel : str
        The batch kernel of every job (not part of the job key).
    timeout : float, optional
        [s] for the scheduler to answer and for a worker to join (default
        :data:`model.workbench.dask.SCHEDULER_TIMEOUT`).
    done, total : int
        Jobs already finished and all jobs, for ``progress(done, total)``.
    progress : callable, optional
        ``progress(done, total)`` after each job.

    Returns
    -------
    dict
        Outcome by job key.

    Raises
    ------
    ValueError
        ``distributed`` missing, no scheduler at the address or no worker
        (one line; nothing was run).
    """
    timeout = SCHEDULER_TIMEOUT if timeout is None else float(timeout)
    total = len(jobs) + done if total is None else total
    client, own = connect(scheduler, timeout)
    outcomes: dict[str, Outcome] = {}

    def write(job: Job, got: dict[str, Any]) -> None:
        folder = cache_dir / job.key
        write_job_folder(folder, got["files"])
        outcomes[job.key] = got["outcome"]

    def failed(job: Job, exc: Exception) -> None:
        outcomes[job.key] = Outcome("failed", error=task_failure(exc))

    try:
        wait_for_a_worker(client, timeout)
        if progress:
            progress(done, total)
        run_tasks(client, [(job, job_task, (job, _checkpoints(cache_dir / job.key), kernel))
                           for job in jobs],
                  write, on_error=failed, retries=TASK_RETRIES, timeout=timeout,
                  progress=None if not progress else lambda n, _: progress(done + n, total))
    finally:
        if own:
            client.close()
    return outcomes
