"""One tuning job, as ``python -m tuning.abc`` runs it, callable from a notebook.

:func:`run_job` compiles the training loop, tunes the centres
(:func:`tuning.tune.tune`) and evaluates, in the same loop, the tuned centres
and the paper's Table 3 (:func:`tuning.evaluation.evaluate_centres`). The
:class:`TuningJob` it returns is what the result files
(:func:`tuning.result_writer.write_result_files`), the summary text
(:func:`summary_text`) and the PDF report (:func:`tuning.report.report_pages`)
are made from.

Examples
--------
>>> import tuning                                                  # doctest: +SKIP
>>> job = tuning.run_job(tuning.TuningSettings.main_job(cycles=5))  # doctest: +SKIP
>>> print(tuning.summary_text(job))                                # doctest: +SKIP
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path
from typing import Callable

import numpy as np

from model.controllers.abcf import TABLE3
from model.compute.batch import DEFAULT_WORKERS
from model.compute.compiled import CompileOptions
from model.parameters import Parameters
from model.roads.profiles import TRAINING_FREQUENCY, TRAINING_STEPS_PER_PERIOD
from model.workbench.errors import DiskFullError
from model.workbench.memory import check_bytes, memory_limit
from model.workbench.outputs import FolderLock
from model.simulation import SimulationError

from tuning.checkpoint import CHECKPOINT_NAME, plan_checkpoint, promote_checkpoint
from tuning.fingerprint import run_fingerprint
from tuning.closed_loop import TrainingLoop
from tuning.online import tune_online
from tuning.optimisers.state import ABCState
from tuning.outcome import TuningJob, job_wall_time, summary_text
from tuning.result_writer import write_result_files
from tuning.settings import STATUS_OK, TuningSettings, check_training
from tuning.evaluation import evaluate_centres
from tuning.tune import make_loop, tune

__all__ = ["run_job", "run_into_folder", "check_job", "training_memory", "check_training_memory",
           "MAX_TRAINING_MEMORY"]

MAX_TRAINING_MEMORY = 2 * 1024 ** 3
"""Largest memory [bytes] a tuning job may need by :func:`training_memory` (2 GiB):
about a 340 s horizon, unless ``$ABCF_MEMORY_LIMIT_GIB`` sets another limit
(:func:`model.workbench.memory.memory_limit`). A longer ``--horizon`` is refused
before anything is allocated."""
_BYTES_PER_STEP = 6 * 1000 + 72
"""Memory per road step [bytes]: the road (9 doubles) and up to six full closed-loop
trajectories at once (states and outputs, about 1 kB each) for the evaluation and report."""


def training_memory(periods: float, steps_per_period: int = TRAINING_STEPS_PER_PERIOD) -> float:
    """Estimated peak memory [bytes] of a tuning job with this horizon [periods].

    Parameters
    ----------
    periods : float
        Training horizon [periods of the square road].
    steps_per_period : int
        Integration steps per period of the road.

    Returns
    -------
    float
        The estimated peak memory [bytes].
    """
    return float(periods) * steps_per_period * _BYTES_PER_STEP


def check_training_memory(periods: float, option: str = "training horizon",
                          frequency: float = TRAINING_FREQUENCY) -> None:
    """Refuse a horizon whose job would need more than the memory limit.

    The limit is ``$ABCF_MEMORY_LIMIT_GIB`` GiB when that is set, else
    :data:`MAX_TRAINING_MEMORY` (:func:`model.workbench.memory.memory_limit`).

    Parameters
    ----------
    periods : float
        Horizon in periods of the training road.
    option : str
        Name used in the message.
    frequency : float
        Periods per second [Hz], to state the horizon in seconds.

    Raises
    ------
    ValueError
    """
    limit = memory_limit(MAX_TRAINING_MEMORY)
    longest = limit / training_memory(1.0) / frequency
    check_bytes(f"{option} {periods / frequency:g} s", training_memory(periods),
                f"a horizon up to {longest:.0f} s", limit)


def check_job(settings: TuningSettings, training: str = "offline", *,
              resume: bool = False) -> None:
    """Refuse a job that cannot run, before anything is compiled or written.

    Parameters
    ----------
    settings : TuningSettings
        Already checked on their own when made (:class:`TuningSettings`).
    training : {"offline", "online"}
        Every candidate on a fresh run, or the paper's online training (eq. 19).
    resume : bool
        Whether the run continues from a checkpoint.

    Raises
    ------
    ValueError
        A horizon needing more than the memory limit (:func:`check_training_memory`), or what
        :func:`tuning.settings.check_training` refuses.
    """
    check_training_memory(settings.periods)
    check_training(settings, training, resume=resume)


def run_job(settings: TuningSettings | None = None, parameters: Parameters | None = None, *,
            workers: int = DEFAULT_WORKERS, checkpoint: str | Path | None = None,
            resume: bool = False,
            progress: Callable[[ABCState, np.ndarray], None] | None = None,
            start: float | None = None, loop: TrainingLoop | None = None,
            folder: str | Path | None = None,
            compile: CompileOptions | None = None, training: str = "offline") -> TuningJob:
    """Tune the centres on the training road and evaluate them against Table 3.

    Parameters
    ----------
    settings : TuningSettings, optional
        The run's settings (default :class:`TuningSettings`'s defaults).
    parameters : Parameters, optional
        Plant parameters of the training runs (default the paper's).
    workers : int
        Threads for batches of closed-loop simulations.
    checkpoint, resume, progress
        As for :func:`tuning.tune.tune`.
    folder : path, optional
        The run's output folder: the checkpoint is chosen there by
        :func:`tuning.checkpoint.plan_checkpoint` (``checkpoint`` is then
        ignored): ``checkpoint.json``, or ``checkpoint-<run id>.json`` when
        the folder already holds another run's.
    start : float, optional
        ``time.perf_counter()`` at which the job's clock starts (default: now).
    loop : TrainingLoop, optional
        An already compiled loop of these settings, road and parameters
        (default: one is built).
    compile : CompileOptions, optional
        How the loop is compiled when it is built here (the batch kernel:
        ``kernel="auto"|"simd"|"scalar"``, all giving the same results to
        the last bit).
    training : {"offline", "online"}
        Every candidate on a fresh run (:func:`tuning.tune.tune`), or the
        paper's online training, eq. 19 (:func:`tuning.online.tune_online`).

    Returns
    -------
    TuningJob
        With ``tuned`` None when a colony found no finite cost
        (``result.status``), and ``table3`` None when the paper's centres
        cannot be simulated in this loop either.
    """
    t0 = time.perf_counter() if start is None else start
    settings = settings or TuningSettings()
    parameters = parameters or Parameters()
    check_job(settings, training, resume=resume)
    if loop is None:
        loop = make_loop(settings, parameters, workers=workers, compile=compile)
    t_build = time.perf_counter() - t0
    fingerprint = run_fingerprint(settings, loop, training=training)
    resume_from = None
    if folder is not None:
        resume_from, checkpoint = plan_checkpoint(folder, fingerprint, resume, settings.cycles)
    online = None
    if training == "online":
        result, online = tune_online(settings, parameters, checkpoint=checkpoint,
                                     resume=resume and folder is None, progress=progress,
                                     loop=loop, fingerprint=fingerprint, resume_from=resume_from)
    else:
        result = tune(settings, parameters, workers=workers, checkpoint=checkpoint,
                      resume=resume and folder is None, progress=progress, loop=loop,
                      fingerprint=fingerprint, resume_from=resume_from)
    t_tune = time.perf_counter() - t0
    lqr = settings.controller == "lqr"
    best = result.best_per_cycle[-1] if lqr else result.centres
    tuned = evaluate_centres(loop, best) if result.status == STATUS_OK else None
    try:
        table3 = evaluate_centres(loop, _bryson() if lqr else TABLE3)
    except SimulationError:
        if tuned is not None:
            raise
        table3 = None
    return TuningJob(settings=settings, parameters=parameters, result=result,
                     tuned=tuned, table3=table3, loop=loop,
                     build_time=t_build, tuning_time=t_tune, start=t0, online=online)


def _bryson():
    """The hand-set Bryson weights of docs/lqr.md: the LQR run's reference."""
    from model.controllers.lqr_weights import LQRWeights
    return LQRWeights()


def _report_bytes(out: Path, job: TuningJob) -> bytes:
    """The PDF report's content (rendered through a temporary file in ``out``)."""
    from tuning.report import write_report  # matplotlib only when needed
    fd, tmp = tempfile.mkstemp(dir=out, prefix=".abc_report.pdf.", suffix=".tmp")
    os.close(fd)
    try:
        return write_report(tmp, job, summary_text(job)).read_bytes()
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def run_into_folder(out: str | Path, settings: TuningSettings | None = None,
                    parameters: Parameters | None = None, *, command: str = "",
                    workers: int = DEFAULT_WORKERS, resume: bool = False,
                    progress: Callable[[ABCState, np.ndarray], None] | None = None,
                    start: float | None = None, pdf: bool = True,
                    on_tuned: Callable[[], None] | None = None,
                    loop: TrainingLoop | None = None,
                    compile: CompileOptions | None = None,
                    training: str = "offline") -> tuple[TuningJob, list[Path]]:
    """Run a job into an output folder as ``python -m tuning.abc`` does.

    ``out`` is checked and locked for the whole run
    (:class:`model.workbench.outputs.FolderLock`: a second run is refused); the
    checkpoint is chosen there (:func:`tuning.checkpoint.plan_checkpoint`);
    the result set is written with its manifest
    (:func:`tuning.result_writer.write_result_files`), with the PDF report when
    ``pdf`` and the run found finite costs; then, for such a run, its
    checkpoint becomes the folder's ``checkpoint.json``. A run in which a
    colony found no finite cost writes its set (``"status": "no finite
    cost"``) and leaves ``checkpoint.json`` as it was.

    Parameters
    ----------
    out : path
        The output folder (made if missing).
    settings, parameters, workers, resume, progress, start, loop, compile, training
        As for :func:`run_job`.
    command : str
        The command line, recorded in the result.
    pdf : bool
        Write ``abc_report.pdf``.
    on_tuned : callable, optional
        Called once the tuning and evaluation are done (e.g. to close a
        progress bar).

    Returns
    -------
    (TuningJob, list of Path)
        The job and the files of the result set written.

    Raises
    ------
    ValueError
        Bad ``out``, a folder in use, a refused checkpoint, or an OSError
        while running (folder removed ...), in one line.
    model.workbench.errors.DiskFullError
        A file that did not fit on the disk, in one line naming it (every
        file is written atomically: none is partial).
    KeyboardInterrupt
        Ctrl-C (or SIGTERM turned into it): the checkpoint of the last cycle
        is kept; nothing of the folder's earlier set was replaced.
    """
    if not str(out).strip():
        raise ValueError("the output folder must be named, got an empty string")
    check_job(settings or TuningSettings(), training, resume=resume)
    out = Path(out)
    if resume and not out.is_dir():
        raise ValueError(f"cannot resume: no checkpoint at {out / CHECKPOINT_NAME}"
                         + (f" ({out} is not a folder)" if out.exists() else ""))
    t0 = time.perf_counter() if start is None else start
    with FolderLock(out):  # checks out: a file, under a file, not creatable, not writable
        return _run_locked(out, settings, parameters, workers=workers, resume=resume,
                           progress=progress, start=t0, loop=loop, command=command, pdf=pdf,
                           on_tuned=on_tuned, compile=compile, training=training)


def _run_locked(out, settings, parameters, *, workers, resume, progress, start, loop, command,
                pdf, on_tuned, compile, training="offline"):
    """The body of :func:`run_into_folder`, with ``out`` checked and locked."""
    t0 = start
    try:
        job = run_job(settings, parameters, workers=workers, folder=out, resume=resume,
                      progress=progress, start=t0, loop=loop, compile=compile,
                      training=training)
        if on_tuned is not None:
            on_tuned()
        ok = job.result.status == STATUS_OK
        report = _report_bytes(out, job) if pdf and ok else None
        files = write_result_files(out, job, command, job_wall_time(job), report=report)
        if ok:  # a run without a finite cost leaves the folder's checkpoint.json as it was
            promote_checkpoint(job.result.checkpoint)
    except DiskFullError as exc:  # named by the writer; seeds and studies stop on it
        raise exc.prefixed(f"the run into {out} failed: ", "; free some space and rerun, or "
                           "resume the run") from None
    except OSError as exc:  # folder removed or made read-only meanwhile ...
        where = f" ({exc.filename})" if getattr(exc, "filename", None) else ""
        raise ValueError(f"the run into {out} failed: {exc.strerror or exc}{where}; every file "
                         "is written atomically, so none is partial: fix the cause and rerun, "
                         "or resume the run") from None
    return job, files
