"""Running the published experiments (or reading them from their cache) into summaries.

:func:`regenerate` runs every experiment not yet in the cache, each after those
it reads: its commands are the workbench's own command lines, run as
``python -m ...`` in the repository, one after another on this machine or, with
a Dask scheduler, each experiment as one task (the workers must see the same
file system: a cluster on this machine, or a shared folder). A finished
experiment's folder holds ``published_done.json`` with its key; the folder of
an experiment stopped half-way is emptied and run again.
"""

from __future__ import annotations

import datetime
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, Callable, Sequence

from model.workbench.errors import RunError
from model.workbench.files import atomic_write_bytes, package_versions, write_json
from model.workbench.processes import parent_death_signal

from analysis.published.experiments import (ROOT, Experiment, code_fingerprint, expand,
                                            experiment_key, in_order)
from analysis.published.summaries import summarise

__all__ = ["DONE_NAME", "DEFAULT_CACHE", "ExperimentFailed", "run_commands", "regenerate",
           "display_folder", "source_commit"]

DONE_NAME = "published_done.json"
"""File written last in a finished experiment's folder: its key and wall time."""

DEFAULT_CACHE = Path("reports") / "published"
"""Where the experiments' output folders are kept (below the repository root)."""


class ExperimentFailed(RunError, ValueError):
    """A command of an experiment ended with an error (the message names both); a
    ValueError too, so that a task on a Dask cluster reports it as it is."""


def display_folder(name: str) -> str:
    """The output folder of experiment ``name`` as the published commands show it.

    Parameters
    ----------
    name : str
        The experiment.

    Returns
    -------
    str
        ``reports/published/<name>``: the commands a page quotes run as written
        from the repository root.
    """
    return f"{DEFAULT_CACHE.as_posix()}/{name}"


def run_commands(commands: Sequence[Sequence[str]], cwd: str) -> float:
    """Run ``python -m`` commands one after another.

    Parameters
    ----------
    commands : sequence of sequence of str
        Each command's words after ``python -m``.
    cwd : str
        The folder they run in (the repository root).

    Returns
    -------
    float
        Their wall time [s].

    Raises
    ------
    ExperimentFailed
        When one exits with an error: the command and the last line it wrote
        to standard error.
    """
    start = time.perf_counter()
    for words in commands:
        proc = subprocess.run([sys.executable, "-m", *words], cwd=cwd, text=True,
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                              preexec_fn=parent_death_signal())  # no orphan on kill -9
        if proc.returncode != 0:
            lines = [ln for ln in proc.stderr.splitlines() if ln.strip()]
            raise ExperimentFailed(f"python -m {' '.join(words)} failed (exit code "
                                   f"{proc.returncode}): {lines[-1] if lines else 'no message'}")
    return time.perf_counter() - start


def source_commit(root: Path = ROOT) -> str:
    """The commit of the working tree, with ``+changes`` when tracked files differ from it.

    Parameters
    ----------
    root : Path
        The repository.

    Returns
    -------
    str
        The short commit hash, ``"unknown"`` outside a git checkout.
    """
    try:
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=root, text=True,
                              capture_output=True, timeout=30)
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               cwd=root, text=True, capture_output=True, timeout=30)
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    if head.returncode != 0:
        return "unknown"
    return head.stdout.strip() + ("+changes" if dirty.stdout.strip() else "")


def _finished(folder: Path, key: str) -> dict[str, Any] | None:
    from model.workbench.reading import read_json_file

    try:
        done = read_json_file(folder / DONE_NAME, "record", 2**28)
    except (OSError, ValueError):
        return None
    return done if isinstance(done, dict) and done.get("key") == key else None


def regenerate(names: Sequence[str] | None = None, *, quick: bool = False,
               cache: Path | str | None = None, data: Path | str | None = None,
               figures: Path | str | None = None, scheduler: Any = None,
               scheduler_timeout: float | None = None,
               progress: Callable[[int, int], None] | None = None) -> dict[str, dict[str, Any]]:
    """Run (or read back) the experiments and write their summaries.

    Parameters
    ----------
    names : sequence of str, optional
        The experiments wanted (default all); those they read are run too.
    quick : bool
        Their ``--quick`` form: one seed, three ABC cycles (kept apart in the
        cache, never published).
    cache : Path or str, optional
        Folder of the output folders (default ``reports/published`` of the
        repository).
    data : Path or str, optional
        Where the summaries are written, one ``<name>.json`` each; None writes
        none.
    figures : Path or str, optional
        The folder the experiments' figure paths (``docs/figures/...``) are
        relative to (the repository root to publish them); None copies none.
    scheduler : str or distributed.Client, optional
        Run each experiment as one task on this Dask cluster.
    scheduler_timeout : float, optional
        [s] for the scheduler to answer and for a worker to join.
    progress : callable, optional
        ``progress(done, total)`` after each experiment.

    Returns
    -------
    dict
        Summary by experiment name: ``experiment``, ``title``, ``commands``
        (as a reader types them), ``key``, ``quick``, ``code``, ``commit``,
        ``date``, ``versions``, ``results`` and ``machine`` (wall times: the only
        part that depends on the machine).
    """
    experiments = in_order(names)
    cache_dir = Path(cache) if cache is not None else ROOT / DEFAULT_CACHE
    form = cache_dir / ("quick" if quick else "full")
    code, versions = code_fingerprint(), package_versions()
    keys: dict[str, str] = {}
    folders: dict[str, Path] = {}
    for e in experiments:
        keys[e.name] = experiment_key(e, quick, {n: keys[n] for n in e.needs}, code, versions)
        folders[e.name] = form / f"{e.name}-{keys[e.name]}"
    walls: dict[str, float] = {}
    todo = [e for e in experiments if _finished(folders[e.name], keys[e.name]) is None]
    done_count = len(experiments) - len(todo)
    if progress:
        progress(done_count, len(experiments))

    def finish(e: Experiment, wall: float) -> None:
        nonlocal done_count
        walls[e.name] = wall
        write_json(folders[e.name] / DONE_NAME, {"key": keys[e.name], "wall_time_s": wall})
        done_count += 1
        if progress:
            progress(done_count, len(experiments))

    def commands(e: Experiment) -> list[list[str]]:
        folder = folders[e.name]
        if folder.exists():
            shutil.rmtree(folder)
        folder.mkdir(parents=True)
        return expand(e, str(folder), {n: str(folders[n]) for n in e.needs}, quick)

    if scheduler is None:
        for e in todo:
            finish(e, run_commands(commands(e), str(ROOT)))
    else:
        _run_on_cluster(todo, commands, finish, scheduler, scheduler_timeout)
    out: dict[str, dict[str, Any]] = {}
    commit, date = source_commit(), datetime.datetime.now(datetime.timezone.utc).date()
    for e in experiments:
        got = summarise(e.summariser, folders[e.name], quick)
        done = _finished(folders[e.name], keys[e.name]) or {}
        shown = expand(e, display_folder(e.name), {n: display_folder(n) for n in e.needs}, quick)
        out[e.name] = {
            "experiment": e.name, "title": e.title,
            "commands": ["python -m " + " ".join(words) for words in shown],
            "key": keys[e.name], "quick": quick, "code": code, "commit": commit,
            "date": date.isoformat(), "versions": versions, "results": got["results"],
            "machine": {**got.get("machine", {}),
                        "experiment_wall_time_s": walls.get(e.name, done.get("wall_time_s"))}}
        if data is not None:
            write_json(Path(data) / f"{e.name}.json", out[e.name])
        for source, target in e.figures if figures is not None else ():
            atomic_write_bytes(Path(figures) / target, (folders[e.name] / source).read_bytes())
    return out


def _run_on_cluster(todo: Sequence[Experiment], commands: Callable[[Experiment], list],
                    finish: Callable[[Experiment, float], None], scheduler: Any,
                    timeout: float | None) -> None:
    from model.workbench.dask import SCHEDULER_TIMEOUT, connect, run_tasks, wait_for_a_worker

    wait = SCHEDULER_TIMEOUT if timeout is None else timeout
    client, owned = connect(scheduler, wait)
    try:
        wait_for_a_worker(client, wait)
        left = list(todo)
        while left:
            ready = [e for e in left if not any(n in {x.name for x in left} for n in e.needs)]
            run_tasks(client, [(e, run_commands, (commands(e), str(ROOT))) for e in ready],
                      lambda e, wall: finish(e, wall), what=lambda e: f"experiment {e.name}",
                      kept="finished experiments are kept and read back when run again",
                      timeout=wait)
            left = [e for e in left if e not in ready]
    finally:
        if owned:
            client.close()

