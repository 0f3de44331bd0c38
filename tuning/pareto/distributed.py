"""Seeds of ``python -m tuning.pareto`` on a Dask cluster (``--seeds LIST --scheduler ADDRESS``).

Each seed is one Dask task (:func:`seed_task`): exactly the run of ``--seed
N`` (:func:`tuning.pareto.run.run_pareto`, one simulation thread) in a temporary
folder of its worker, returning the result and the checkpoint's bytes. The
client (:func:`run_seeds_distributed`) writes, as each task ends,
``OUT/seed_N/pareto_checkpoint.json``, ``pareto.json`` and ``pareto.csv``
(:func:`tuning.pareto.files.write_pareto`), so a seed's front equals that of
a local run. ``--resume`` sends the seed folder's checkpoint with the task.
Only picklable settings, parameters and bytes travel (the pattern of
:mod:`tuning.distributed`).
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any, Callable, Sequence

from model.compute.compiled import CompileOptions
from model.workbench.dask import (SCHEDULER_TIMEOUT, connect, require_distributed, run_tasks,
                                  wait_for_a_worker)
from model.workbench.files import atomic_write_bytes
from model.parameters import Parameters

from tuning.pareto.run import CHECKPOINT_NAME, ParetoResult, ParetoSettings, run_pareto
from tuning.pareto.files import write_pareto

__all__ = ["seed_task", "run_seeds_distributed", "TASK_RETRIES"]

TASK_RETRIES = 1
"""Times a seed's task is submitted again after it failed (a worker died ...)."""


def seed_task(settings: ParetoSettings, parameters: Parameters | None,
              compile: CompileOptions | None, checkpoint: bytes | None) -> dict[str, Any]:
    """Run one seed on this worker; ``{"result": ParetoResult, "checkpoint": bytes}``.

    ``checkpoint``: the bytes of the seed's checkpoint to resume from, or None.

    Parameters
    ----------
    settings : ParetoSettings
        The seed's settings.
    parameters : Parameters or None
        Plant parameters of the training runs (None: the paper's).
    compile : CompileOptions or None
        How the loop is compiled on the worker.
    checkpoint : bytes or None
        The seed's checkpoint to resume from, or None.

    Returns
    -------
    dict
        ``result`` (the :class:`ParetoResult`) and ``checkpoint`` (the bytes of its last
        checkpoint).
    """
    with tempfile.TemporaryDirectory(prefix="pareto_seed_") as tmp:
        folder = Path(tmp)
        if checkpoint is not None:
            atomic_write_bytes(folder / CHECKPOINT_NAME, checkpoint)
        result = run_pareto(settings, parameters, out=folder, workers=1, compile=compile,
                            resume=checkpoint is not None)
        return {"result": result, "checkpoint": (folder / CHECKPOINT_NAME).read_bytes()}


def run_seeds_distributed(scheduler: Any, runs: Sequence[ParetoSettings], out: str | Path,
                          parameters: Parameters | None = None, *, resume: bool = False,
                          compile: CompileOptions | None = None, command: str | None = None,
                          timeout: float = SCHEDULER_TIMEOUT,
                          on_seed: Callable[[ParetoResult], None] | None = None
                          ) -> list[ParetoResult]:
    """Run each settings (one per seed) as a task of ``scheduler``'s cluster.

    Parameters
    ----------
    scheduler : str or distributed.Client
        ``tcp://HOST:PORT`` or a connected client.
    runs : sequence of ParetoSettings
        One per seed (different seeds).
    out : str or Path
        Each seed's files go into ``out/seed_N``.
    resume : bool
        Send each seed folder's checkpoint (when it has one) and continue it.
    timeout : float
        Seconds for the scheduler to answer and a worker to join [s].
    on_seed : callable, optional
        Called with each seed's result once its folder is written.
    parameters : Parameters or None
        Plant parameters of the training runs (None: the paper's).
    compile : CompileOptions, optional
        How each worker compiles the loop.
    command : str, optional
        The command line, recorded in each ``pareto.json`` (with the seed).

    Returns
    -------
    list of ParetoResult
        In the order of ``runs``.

    Raises
    ------
    ValueError
        No scheduler or worker, or a seed's run failing (one line naming the seed).
    """
    require_distributed()
    out = Path(out)
    seeds = [r.seed for r in runs]
    if len(set(seeds)) != len(seeds):
        raise ValueError(f"each seed once, got {seeds}")
    client, owned = connect(scheduler, timeout)
    try:
        wait_for_a_worker(client, timeout)
        tasks = []
        for r in runs:
            ck = out / f"seed_{r.seed}" / CHECKPOINT_NAME
            data = ck.read_bytes() if resume and ck.is_file() else None
            tasks.append((r.seed, seed_task, (r, parameters, compile, data)))
        done: dict[int, ParetoResult] = {}

        def write(s: int, got: dict) -> None:
            folder = out / f"seed_{s}"
            atomic_write_bytes(folder / CHECKPOINT_NAME, got["checkpoint"])
            write_pareto(folder, got["result"], f"{command or ''} [seed {s}]".strip())
            done[s] = got["result"]
            if on_seed is not None:
                on_seed(got["result"])

        run_tasks(client, tasks, write, what=lambda s: f"seed {s}",
                  kept="finished seeds are kept", retries=TASK_RETRIES, timeout=timeout)
        return [done[s] for s in seeds]
    finally:
        if owned:
            client.close()
