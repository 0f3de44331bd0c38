"""One job of the sensitivity study run, and what it ended with (:class:`Outcome`).

:func:`run_study_job` runs a job of :mod:`analysis.sensitivity.study` in this
process through the tuning library (:func:`tuning.job.run_into_folder`);
:func:`read_outcome` reads a finished job folder back.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from model.workbench.errors import DiskFullError
from model.compute.compiled import CompileOptions


from analysis.sensitivity.study import Job

__all__ = ["Outcome", "read_outcome", "one_line", "run_study_job"]


@dataclass(frozen=True)
class Outcome:
    """What one tuning run gave.

    Attributes
    ----------
    status : str
        ``"ok"``, ``"no finite cost"`` or ``"failed"``.
    reduction : dict of str to float
        ISE reduction over passive of each controlled point [%]; empty
        unless ``ok``.
    objective : float
        Reduction of the mean normalised ISE (the tuning objective) [%];
        NaN unless ``ok``.
    error : str
        Why a run failed (one line), or the message of a run without a finite cost.
    """

    status: str
    reduction: dict[str, float] = field(default_factory=dict)
    objective: float = math.nan
    error: str = ""


def read_outcome(folder: Path) -> Outcome | None:
    """The outcome of a finished job folder, or None when it holds no finished run.

    Parameters
    ----------
    folder : Path
        A job folder.

    Returns
    -------
    Outcome or None
        From its ``abc_result.json`` (its result set's manifest checked): the ISE
        reductions [%], or the status ``"no finite cost"`` with its one line.
    """
    from model.workbench.outputs import verify_file_set
    from model.workbench.reading import read_json_file
    from tuning.results import (MANIFEST_NAME, MAX_RESULT_BYTES, STATUS_OK, read_lqr_result,
                                read_result)

    path = folder / "abc_result.json"
    if not path.is_file():
        return None
    try:
        raw = read_json_file(path, "result file", MAX_RESULT_BYTES)
        status = raw.get("status", STATUS_OK)
        if status != STATUS_OK:   # a finished run without a finite cost: its set, checked
            verify_file_set(folder, MANIFEST_NAME)
            colony = (raw.get("stats") or {}).get("colonies_without_finite_cost")
            return Outcome(str(status), error=f"no finite cost: every candidate of colony "
                                              f"{colony if colony is not None else '?'} was "
                                              "rejected (diverged or |P_L| > P_s)")
        lqr = raw.get("controller") == "lqr"
        data = (read_lqr_result(path) if lqr else read_result(path)).data
    except (OSError, ValueError, AttributeError):
        return None   # not a finished, complete result set: run (or resume) the job
    passive, tuned = data["passive_ise"], data["tuned_ise"]
    ratio = {k: float(tuned[k]) / float(passive[k]) for k in passive}
    return Outcome("ok", {k: 100.0 * (1.0 - r) for k, r in ratio.items()},
                   100.0 * (1.0 - float(np.mean(list(ratio.values())))))


def one_line(exc: BaseException) -> str:
    """The one line an outcome ``"failed"`` gives for ``exc``.

    Parameters
    ----------
    exc : BaseException
        What the job raised.

    Returns
    -------
    str
        The first line of a ValueError's message (the refusals of the library),
        else ``TYPE: first line``.
    """
    first = (str(exc).splitlines() or [""])[0]
    return first if isinstance(exc, ValueError) else f"{type(exc).__name__}: {first}"


def run_study_job(job: Job, folder: str | Path, kernel: str = "auto") -> Outcome:
    """Run ``job`` into ``folder`` in this process, or continue it from the folder's checkpoint.

    The job runs as ``python -m tuning.abc`` would run :meth:`Job.command`
    (:func:`tuning.job.run_into_folder`: one simulation thread, no PDF; the
    command recorded is that one).

    Parameters
    ----------
    job : Job
        The tuning job.
    folder : str or Path
        Its job folder (made if missing); a ``checkpoint*.json`` there is resumed.
    kernel : {"auto", "simd", "scalar"}
        The batch kernel (not part of the job's key: the same results to the last bit).

    Returns
    -------
    Outcome
        The folder's outcome (:func:`~analysis.sensitivity.outcomes.read_outcome`), also
        for a run without a finite cost; ``"failed"`` with a one-line error for a
        job that raised (a non-physical value ...).

    Raises
    ------
    KeyboardInterrupt
        SIGINT, or SIGTERM as :class:`model.workbench.signals.Terminated`: the
        job's checkpoint of its last cycle is kept.
    model.workbench.errors.DiskFullError
        A file did not fit on the disk (the study stops: every job would meet it).
    """
    from tuning.job import run_into_folder

    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        resume = any(folder.glob("checkpoint*.json"))
        run_into_folder(folder, job.settings, job.parameters(),
                        command=job.command(resume, kernel), workers=1, resume=resume,
                        pdf=False, compile=CompileOptions(kernel=kernel))
    except DiskFullError:  # not this job's outcome: every job would meet the same disk
        raise
    except Exception as exc:  # a value refused, a run that failed: this job's outcome
        return Outcome("failed", error=one_line(exc))
    got = read_outcome(folder)
    return got if got is not None else Outcome("failed", error=f"no result in {folder}")
