"""Seeds of a tuning run on a Dask ``distributed`` cluster (optional extra ``dask[distributed]``).

``python -m tuning.abc --seeds LIST --scheduler ADDRESS``: each seed is one
Dask task (:func:`seed_task`) that runs exactly the run of ``--seed N``
(:func:`tuning.job.run_into_folder`, one simulation thread) into a
temporary folder on its worker and returns that folder's files as bytes.
The client (:func:`run_on_cluster`, called by :func:`tuning.seeds.run.run_seeds`
with ``OUT`` locked) writes them into ``OUT/seed_N/`` as each task finishes:
the checkpoints first, then the result set through
:func:`model.workbench.outputs.write_file_set` (atomic, manifest last, the same
manifest content as the worker's), with ``seed_N/`` locked meanwhile. So a
seed's files equal those of a local run but for the recorded wall times.

Only picklable settings, parameters and bytes travel; each worker process
compiles (or loads from its own disk cache) the training loop once per
settings and reuses it for every seed it runs (:func:`worker_loop`).
Before any folder is written every worker is asked to build that loop
(:func:`check_worker`): one that cannot compile (no C compiler, a failing
compiler, an unusable cache), and would run CasADi's virtual machine, stops
the run with one line naming its address.

Resume: the client sends the seed folder's ``checkpoint*.json`` with the
task, so a continued seed continues on the worker as it would locally. A
worker that dies while running a seed: Dask runs the seed again on another
worker (``retries`` and the scheduler's allowed failures); when it still
fails, one line names the seed, and the finished seeds are kept for
``--resume``. Checkpoints written on a worker during a task are lost with
it (the seed then starts again from the checkpoint it was sent).
"""

from __future__ import annotations

import hashlib
import json
import os
import socket
import tempfile
import threading
import warnings
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

from model.workbench.errors import SettingError
from model.compute.compiled import CompileOptions, CompilerWarning
from model.workbench.dask import SCHEDULER_TIMEOUT, connect, run_tasks, wait_for_a_worker
from model.workbench.files import atomic_write_bytes
from model.workbench.outputs import LOCK_NAME, FolderLock, unseal, write_file_set
from model.parameters import Parameters

from tuning.results import MANIFEST_NAME, RESULT_SET
from tuning.settings import TuningSettings
from tuning.tune import make_loop

__all__ = ["TASK_RETRIES", "worker_loop", "check_worker", "seed_task", "write_seed_folder",
           "prepare_cluster", "run_on_cluster"]

TASK_RETRIES = 1
"""Times a seed's task is submitted again after it failed (a worker died ...)."""

_LOOPS: dict[bytes, Any] = {}  # this worker process's compiled loops (a per-process cache)
_LOOPS_LOCK = threading.Lock()
_MANIFEST_KEYS = ("complete", "files", "seal", "sha256")


def _loop_key(settings: TuningSettings, parameters: Parameters, compile: Any) -> bytes:
    import pickle
    from dataclasses import replace
    # the loop depends on neither the seed nor the optimiser: one loop serves every run
    return pickle.dumps((replace(settings, seed=0, optimiser="abc"), parameters.to_flat(),
                         compile))


def _where() -> str:
    try:
        from distributed import get_worker
        return f"Dask worker {get_worker().address}"
    except (ImportError, ValueError):
        return f"host {socket.gethostname()} (pid {os.getpid()})"


def worker_loop(settings: TuningSettings, parameters: Parameters,
                compile: CompileOptions | None = None) -> Any:
    """The compiled training loop of ``settings`` in this process, built once.

    The loop does not depend on the seed (the seed only draws the colony's
    candidates), so every seed a worker runs reuses it.

    Parameters
    ----------
    settings : TuningSettings
        The run's settings (the seed does not change the loop).
    parameters : Parameters
        Plant parameters of the training runs.
    compile : CompileOptions, optional
        How the loop is compiled (default :class:`CompileOptions`).

    Returns
    -------
    TrainingLoop or LQRTrainingLoop
        The loop (:func:`tuning.tune.make_loop`, one thread), cached in this process.

    Raises
    ------
    ValueError
        When this process cannot compile it (it would fall back to CasADi's
        virtual machine): one line naming the worker and the compiler's problem.
    """
    key = _loop_key(settings, parameters, compile)
    with _LOOPS_LOCK:
        if key not in _LOOPS:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", CompilerWarning)
                loop = make_loop(settings, parameters, workers=1, compile=compile)
            failed = [str(w.message) for w in caught if issubclass(w.category, CompilerWarning)
                      and "virtual machine" in str(w.message)]
            if failed:
                raise ValueError(f"{_where()} cannot compile the training loop: "
                                 f"{failed[0].split(':')[0]}; install gcc there (or set CC) "
                                 "and rerun; nothing was written")
            _LOOPS[key] = loop
        return _LOOPS[key]


def check_worker(settings: TuningSettings, parameters: Parameters,
                 compile: CompileOptions | None = None) -> str | None:
    """A task: build the loop on this worker; ``None``, or the one-line problem.

    Parameters
    ----------
    settings : TuningSettings
        The run's settings (the seed does not change the loop).
    parameters : Parameters
        Plant parameters of the training runs.
    compile : CompileOptions, optional
        How the loop is compiled (default :class:`CompileOptions`).

    Returns
    -------
    str or None
        None when the loop compiles, else the problem in one line.
    """
    try:
        worker_loop(settings, parameters, compile)
    except ValueError as exc:
        return str(exc)
    return None


def _folder_files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())
            if p.is_file() and p.name != LOCK_NAME and not p.name.startswith(".")}


def seed_task(settings: TuningSettings, parameters: Parameters, checkpoints: Mapping[str, bytes],
              resume: bool, pdf: bool, command: str,
              compile: CompileOptions | None = None) -> dict[str, Any]:
    """A task: one seed's run on the worker that runs it.

    Parameters
    ----------
    settings : TuningSettings
        With the seed of this run.
    parameters : Parameters
        Plant parameters of the training runs.
    checkpoints : mapping of file name to bytes
        The client's ``checkpoint*.json`` of this seed's folder.
    resume, pdf, command, compile
        As for :func:`tuning.job.run_into_folder`.

    Returns
    -------
    dict
        ``seed``, ``status``, ``files`` (every file of the run's folder:
        name to bytes) and ``where`` (the worker).
    """
    from tuning.job import run_into_folder

    loop = worker_loop(settings, parameters, compile)
    with tempfile.TemporaryDirectory(prefix=f"abcf-seed{settings.seed}-") as tmp:
        folder = Path(tmp) / f"seed_{settings.seed}"
        folder.mkdir()
        for name, data in checkpoints.items():
            (folder / Path(name).name).write_bytes(data)
        job, _ = run_into_folder(folder, settings, parameters, command=command, workers=1,
                                 resume=resume, pdf=pdf, loop=loop, compile=compile)
        files = _folder_files(folder)
    return {"seed": settings.seed, "status": job.result.status, "files": files,
            "where": _where()}


def write_seed_folder(folder: str | Path, files: Mapping[str, bytes]) -> list[Path]:
    """Write a seed's files, returned by :func:`seed_task`, into ``folder`` (locked).

    Its checkpoints first (each atomically; the folder's other
    ``checkpoint*.json`` removed, as the worker's run promoted or replaced
    them), then the result set by :func:`model.workbench.outputs.write_file_set` with
    the worker's manifest entries, the complete manifest last.

    Parameters
    ----------
    folder : str or Path
        The seed's folder.
    files : mapping of str to bytes
        The ``files`` of :func:`seed_task`'s result.

    Returns
    -------
    list of Path
        The result set's files (manifest excluded).
    """
    folder = Path(folder)
    files = dict(files)
    manifest = json.loads(files.pop(MANIFEST_NAME).decode("utf-8"))
    manifest = unseal(manifest, f"{folder / MANIFEST_NAME} (from the worker)")
    entries = manifest.get("files", {})
    members = {n: files.pop(n) for n in entries if n in files}  # the worker's order
    for name, entry in entries.items():
        data = members.get(name)
        if data is None or hashlib.sha256(data).hexdigest() != entry.get("sha256"):
            raise SettingError(f"{folder}: the worker's {name} does not match its manifest; "
                               "nothing of this seed was written: rerun with resume=True",
                               "resume")
    with FolderLock(folder):
        for name, data in files.items():
            if name.startswith("checkpoint") and name.endswith(".json"):
                atomic_write_bytes(folder / name, data)
        for old in folder.glob("checkpoint*.json"):
            if old.name not in files:
                old.unlink()
        info = {k: v for k, v in manifest.items() if k not in _MANIFEST_KEYS}
        write_file_set(folder, members, MANIFEST_NAME, info, members=RESULT_SET)
    return [folder / n for n in members]


def prepare_cluster(scheduler: Any, settings: TuningSettings, parameters: Parameters,
                    compile: CompileOptions | None = None,
                    timeout: float = SCHEDULER_TIMEOUT) -> tuple[Any, bool]:
    """Connect, wait for a worker, and check that every worker compiles the loop.

    Parameters
    ----------
    scheduler : str or distributed.Client
        The scheduler's address (``tcp://HOST:8786``), or a client.
    settings : TuningSettings
        The run's settings (the seed does not change the loop).
    parameters : Parameters
        Plant parameters of the training runs.
    compile : CompileOptions, optional
        How the loop is compiled (default :class:`CompileOptions`).
    timeout : float
        Seconds [s] for the scheduler to answer and for a worker to join.

    Returns
    -------
    (distributed.Client, bool)
        The client and whether it was made here (close it then).

    Raises
    ------
    ValueError
        No ``distributed``, no scheduler at the address, no worker, or a
        worker that cannot compile (each one line naming the address).
    """
    client, own = connect(scheduler, timeout)
    try:
        workers = wait_for_a_worker(client, timeout)
        checks = [client.submit(check_worker, settings, parameters, compile, workers=[w],
                                allow_other_workers=False, pure=False) for w in workers]
        for problem in client.gather(checks):
            if problem is not None:
                raise ValueError(problem)
    except BaseException:
        if own:
            client.close()
        raise
    return client, own


def run_on_cluster(client: Any, out: Path, settings: TuningSettings, parameters: Parameters,
                   todo: Sequence[int], checkpoints: Mapping[int, Mapping[str, bytes]],
                   resume: Mapping[int, bool], pdf: bool, command: str,
                   compile: CompileOptions | None,
                   folder_name: Callable[[int], str],
                   on_seed: Callable[[int, str], None] | None = None,
                   timeout: float = SCHEDULER_TIMEOUT) -> None:
    """Run the seeds ``todo`` on ``client``'s cluster, writing each seed's folder as it ends.

    Parameters
    ----------
    client : distributed.Client
        The cluster's client (:func:`prepare_cluster`).
    out : Path
        The seeds run's folder.
    settings : TuningSettings
        The settings of every seed's run (their ``seed`` replaced).
    parameters : Parameters
        Plant parameters of the training runs.
    todo : sequence of int
        The seeds to run.
    checkpoints : mapping of int to mapping
        Per seed, its folder's ``checkpoint*.json`` (file name to bytes).
    resume : mapping of int to bool
        Per seed, whether it continues from its checkpoint.
    pdf : bool
        Write each seed's PDF report.
    command : str
        The command line, recorded in each result (with the seed).
    compile : CompileOptions or None
        How each worker compiles the loop.
    folder_name : callable
        ``folder_name(seed)``: the seed's folder in ``out``.
    on_seed : callable, optional
        ``on_seed(seed, status)``, called as each seed's folder is written.
    timeout : float
        Longest time the cluster may be without a worker [s] (:func:`model.workbench.dask.run_tasks`).

    Raises
    ------
    ValueError
        A seed's run failing, or its worker dying again after the retries
        (one line naming the seed; the finished seeds are written).
    KeyboardInterrupt
        The unfinished tasks are cancelled; finished seeds are written.
    """
    from dataclasses import replace

    tasks = [(s, seed_task, (replace(settings, seed=s), parameters, dict(checkpoints.get(s, {})),
                             bool(resume.get(s, False)), pdf, f"{command} [seed {s}]".strip(),
                             compile)) for s in todo]

    def write(s: int, got: dict[str, Any]) -> None:
        write_seed_folder(out / folder_name(s), got["files"])
        if on_seed is not None:
            on_seed(s, got["status"])

    run_tasks(client, tasks, write, what=lambda s: f"seed {s}",
              kept="finished seeds are kept: continue with resume=True", retries=TASK_RETRIES,
              timeout=timeout)
