"""Several seeds of one tuning run, in parallel processes, with their summary.

:func:`run_seeds` runs the job of ``python -m tuning.abc`` once per seed,
each into ``OUT/seed_N/`` exactly as ``--seed N --out OUT/seed_N`` would
(the ABCF centres, or with ``controller="lqr"`` the LQR's weights)
(:func:`tuning.job.run_into_folder`; the same centres, costs and evaluation
to the last bit, since the tuning never depends on the number of threads),
``processes`` at a time in worker processes with one simulation thread each
(:func:`model.workbench.processes.run_in_processes`), and then writes the summary set in ``OUT``
(:mod:`tuning.seeds.summary`: ``seeds_summary.json``, ``.csv``, ``.mat``,
``seeds_report.pdf``, then ``seeds_manifest.json``). ``OUT`` is locked for
the whole run (:class:`model.workbench.outputs.FolderLock`) and each seed's folder by
its own run.

With ``resume`` a seed whose folder holds a complete result of these
settings is kept as it is, one with a checkpoint continues from it
(refused, naming the setting, when it is another run's), and the others
start; without it every seed is run. Ctrl-C or SIGTERM stops every worker
at its last checkpoint; ``--resume`` then continues.

Examples
--------
>>> from model.workbench.cli import parse_seeds                 # doctest: +SKIP
>>> from tuning.seeds import run_seeds                          # doctest: +SKIP
>>> from tuning.settings import TuningSettings                  # doctest: +SKIP
>>> run = run_seeds("reports/abc_seeds", TuningSettings(), seeds=parse_seeds("0-4"))
"""

from __future__ import annotations

import hashlib
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Callable, Sequence

from model.compute.batch import DEFAULT_WORKERS
from model.compute.compiled import CompileOptions
from model.workbench.files import jsonable
from model.workbench.reading import read_json_file
from model.workbench.outputs import FolderLock, verify_file_set, write_file_set
from model.workbench.processes import run_in_processes
from model.parameters import Parameters

from tuning.results import MANIFEST_NAME, MAX_RESULT_BYTES, RESULT_NAME, STATUS_OK, read_tuned_result
from tuning.seeds.summary import (SEEDS_MANIFEST_NAME, SEEDS_SET, SeedsResult, seed_folder_name,
                                  seeds_record, summary_files, read_seeds)
from tuning.settings import TuningSettings

__all__ = ["run_seeds", "SeedsRun", "seed_status"]

@dataclass(frozen=True)
class SeedsRun:
    """A finished seeds run.

    Attributes
    ----------
    out : Path
        The seeds run's folder.
    seeds : tuple of int
        Every seed of the run, in the order given.
    ran, kept : tuple of int
        Seeds run (or continued) now, and finished seeds kept (``resume``).
    result : SeedsResult
        The folder read back and checked (:func:`tuning.seeds.summary.read_seeds`).
    files : list of Path
        The summary files written (manifest excluded).
    wall_time : float
        [s] of this call.
    """

    out: Path
    seeds: tuple[int, ...]
    ran: tuple[int, ...]
    kept: tuple[int, ...]
    result: SeedsResult
    files: list
    wall_time: float


def _expected(settings: TuningSettings, parameters: Parameters, seed: int) -> dict[str, Any]:
    return jsonable({"settings": replace(settings, seed=seed).to_dict(),
                     "parameters": parameters.to_flat()})


def seed_status(folder: str | Path, settings: TuningSettings, parameters: Parameters,
                seed: int) -> str:
    """What a seed's folder holds: ``"finished"``, ``"checkpoint"`` or ``"empty"``.

    ``"finished"``: a complete result set (its manifest checked) of exactly
    these settings with this seed and these parameters, with or without a
    finite cost. ``"checkpoint"``: anything else with a checkpoint (the
    resumed run accepts or refuses it). ``"empty"``: nothing to continue.

    Parameters
    ----------
    folder : str or Path
        The seed's folder.
    settings : TuningSettings
        The settings of the seeds run (their ``seed`` replaced).
    parameters : Parameters
        Plant parameters of the training runs.
    seed : int
        The seed.

    Returns
    -------
    str
        ``"finished"``, ``"checkpoint"`` or ``"empty"``.
    """
    folder = Path(folder)
    if (folder / MANIFEST_NAME).is_file() and (folder / RESULT_NAME).is_file():
        try:
            verify_file_set(folder, MANIFEST_NAME)
            data = read_json_file(folder / RESULT_NAME, "result file", MAX_RESULT_BYTES)
        except (ValueError, OSError):
            data = None
        if isinstance(data, dict):
            got = jsonable({"settings": data.get("settings"),
                            "parameters": data.get("parameters")})
            if got == _expected(settings, parameters, seed):
                return "finished"
    if any(folder.glob("checkpoint*.json")):
        return "checkpoint"
    return "empty"


def _run_seed(out: str, settings: TuningSettings, parameters: Parameters, resume: bool,
              pdf: bool, command: str, compile: CompileOptions | None) -> str:
    """Run one seed into ``out`` (a task of a worker process); returns its status."""
    from model.workbench.processes import send_message

    from tuning.job import run_into_folder

    seed = settings.seed

    def progress(state, best):
        send_message((seed, int(state.cycle)))

    job, _ = run_into_folder(out, settings, parameters, command=command, workers=1,
                             resume=resume, progress=progress, pdf=pdf, compile=compile)
    return job.result.status


def run_seeds(out: str | Path, settings: TuningSettings | None = None,
              parameters: Parameters | None = None, seeds: Sequence[int] = (0, 1, 2, 3, 4), *,
              processes: int = DEFAULT_WORKERS, resume: bool = False, pdf: bool = True,
              command: str = "", compile: CompileOptions | None = None,
              on_cycle: Callable[[int, int], None] | None = None,
              on_seed: Callable[[int, str], None] | None = None,
              scheduler: Any = None, scheduler_timeout: float = 5.0) -> SeedsRun:
    """Tune ``settings`` with each seed into ``out/seed_N/`` and write the summary in ``out``.

    Parameters
    ----------
    out : path
        The seeds run's folder (locked for the whole run).
    settings : TuningSettings, optional
        Every setting but the seed, which each run replaces.
    parameters : Parameters, optional
        Plant parameters of the training runs (default the paper's).
    seeds : sequence of int
        Non-negative, distinct (:func:`model.workbench.cli.parse_seeds`).
    processes : int
        Seeds run at the same time (worker processes, one simulation thread
        each); at most the number of seeds to run.
    resume : bool
        Keep finished seeds, continue those with a checkpoint (module docstring).
    pdf : bool
        Write each seed's ``abc_report.pdf`` and the ``seeds_report.pdf``.
    command : str
        The command line, recorded in the summary; each seed records it
        with ``[seed N]`` appended.
    compile : CompileOptions, optional
        As for :func:`tuning.job.run_job`.
    on_cycle : callable, optional
        ``on_cycle(seed, cycle)`` after each checkpointed cycle of a seed
        (called from a thread of this process).
    on_seed : callable, optional
        ``on_seed(seed, "ran" | "kept" | status)`` when a seed is done.
    scheduler : str or distributed.Client, optional
        Run each seed as one task on this Dask cluster instead of local
        processes (:mod:`tuning.distributed`; ``processes`` and ``on_cycle``
        are then unused). The scheduler and every worker's compiler are
        checked before anything is written.
    scheduler_timeout : float
        [s] for the scheduler to answer and for a worker to join.

    Returns
    -------
    SeedsRun

    Raises
    ------
    ValueError
        Bad seeds or folder, a folder in use, a refused checkpoint, a seed's
        run failing (one line naming the seed).
    KeyboardInterrupt
        Ctrl-C or SIGTERM: every worker is stopped at its last checkpoint;
        no summary is written.
    """
    t0 = time.perf_counter()
    settings = settings or TuningSettings()
    parameters = parameters or Parameters()
    seeds = tuple(int(s) for s in seeds)
    if not seeds:
        raise ValueError("seeds: none given")
    if len(set(seeds)) != len(seeds) or any(s < 0 for s in seeds):
        raise ValueError(f"seeds must be distinct non-negative integers, got {list(seeds)}")
    if int(processes) < 1:
        raise ValueError(f"processes must be at least 1, got {processes}")
    out = Path(out)
    cluster = None
    if scheduler is not None:  # checked before anything is written
        from tuning.distributed import prepare_cluster
        cluster = prepare_cluster(scheduler, settings, parameters, compile, scheduler_timeout)
    try:
        return _run_seeds_locked(out, settings, parameters, seeds, int(processes), resume, pdf,
                                 command, compile, on_cycle, on_seed,
                                 cluster[0] if cluster else None, t0, scheduler_timeout)
    finally:
        if cluster is not None and cluster[1]:
            cluster[0].close()


def _run_seeds_locked(out, settings, parameters, seeds, processes, resume, pdf, command, compile,
                      on_cycle, on_seed, client, t0, timeout=None) -> SeedsRun:
    with FolderLock(out):
        status = {s: (seed_status(out / seed_folder_name(s), settings, parameters, s)
                      if resume else "empty") for s in seeds}
        kept = tuple(s for s in seeds if status[s] == "finished")
        todo = [s for s in seeds if status[s] != "finished"]
        for s in kept:
            if on_seed is not None:
                on_seed(s, "kept")
        if todo and client is not None:
            _run_on_cluster(client, out, settings, parameters, todo, status, pdf, command,
                            compile, on_seed, timeout)
        elif todo:
            _run_parallel(out, settings, parameters, todo, status, min(int(processes), len(todo)),
                          pdf, command, compile, on_cycle, on_seed)
        files = _write_summary(out, seeds, command, pdf)
    return SeedsRun(out=out, seeds=seeds, ran=tuple(todo), kept=kept, result=read_seeds(out),
                    files=files, wall_time=time.perf_counter() - t0)


def _run_on_cluster(client, out, settings, parameters, todo, status, pdf, command, compile,
                    on_seed, timeout=None) -> None:
    from tuning.distributed import run_on_cluster

    checkpoints = {s: {p.name: p.read_bytes()
                       for p in sorted((out / seed_folder_name(s)).glob("checkpoint*.json"))
                       if p.is_file()}
                   for s in todo}

    def done(s: int, st: str) -> None:
        if on_seed is not None:
            on_seed(s, "ran" if st == STATUS_OK else st)

    run_on_cluster(client, out, settings, parameters, todo, checkpoints,
                   {s: status[s] == "checkpoint" for s in todo}, pdf, command, compile,
                   seed_folder_name, done,
                   **({} if timeout is None else {"timeout": float(timeout)}))


def _run_parallel(out, settings, parameters, todo, status, n_proc, pdf, command, compile,
                  on_cycle, on_seed) -> None:
    def done(s: int, st: str) -> None:
        if on_seed is not None:
            on_seed(s, "ran" if st == STATUS_OK else st)

    run_in_processes([(s, _run_seed, (str(out / seed_folder_name(s)), replace(settings, seed=s),
                                      parameters, status[s] == "checkpoint", pdf,
                                      f"{command} [seed {s}]".strip(), compile))
                      for s in todo],
                     done, processes=n_proc, what=lambda s: f"seed {s}",
                     kept="finished seeds are kept: continue with resume=True",
                     on_message=None if on_cycle is None else lambda m: on_cycle(*m))


def _write_summary(out: Path, seeds: Sequence[int], command: str, pdf: bool) -> list[Path]:
    """Read each seed's result and write the summary set in ``out``."""
    results, failed, digests, controllers = {}, [], {}, set()
    for s in seeds:
        folder = out / seed_folder_name(s)
        data = read_json_file(folder / RESULT_NAME, "result file", MAX_RESULT_BYTES)
        controllers.add(data.get("controller", "abcf") if isinstance(data, dict) else "abcf")
        if data.get("status", STATUS_OK) != STATUS_OK:
            verify_file_set(folder, MANIFEST_NAME)
            failed.append(s)
            continue
        results[s] = read_tuned_result(folder / RESULT_NAME)  # ABCF centres or a tuned LQR
        digests[s] = hashlib.sha256((folder / RESULT_NAME).read_bytes()).hexdigest()
    if len(controllers) > 1:
        raise ValueError(f"{out}: the seed folders hold results of {sorted(controllers)}; "
                         "a seeds run tunes one controller")
    record = seeds_record(results, failed, command, digests, controllers.pop())
    report = None
    if pdf and results:
        from tuning.seeds.report import seeds_report_bytes
        report = seeds_report_bytes(record, results)
    files = summary_files(record, results, report)
    write_file_set(out, files, SEEDS_MANIFEST_NAME,
                   {"command": command, "seeds": list(seeds)}, members=SEEDS_SET)
    return [out / name for name in files]
