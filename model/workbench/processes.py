"""Running tasks in worker processes that stop cleanly on SIGINT and SIGTERM.

:func:`run_in_processes` is the local counterpart of
:func:`model.workbench.dask.run_tasks`: each task ``function(*args)`` runs in
one of ``processes`` worker processes of a
:class:`concurrent.futures.ProcessPoolExecutor` started by ``spawn`` (no
inherited threads, locks or CasADi state), under
:func:`model.workbench.signals.interrupts_raised`, so that SIGINT raises
``KeyboardInterrupt`` and SIGTERM :class:`~model.workbench.signals.Terminated`
in the task, where a checkpointing run keeps its last checkpoint. The results
are handed over as the tasks end. Whatever ends the wait early (an error,
Ctrl-C, SIGTERM) sends SIGTERM to the workers, waits for them to stop and
cancels the tasks not started. A worker dies with the calling process: on
Linux the kernel sends it SIGKILL when its parent ends (``prctl(PR_SET_PDEATHSIG)``,
set as the worker starts), so even a ``kill -9`` of the caller leaves no
worker running (:func:`parent_death_signal` does the same for a child command started
by :mod:`subprocess`). A task may send messages to the calling
process while it runs (:func:`send_message`; ``on_message``), e.g. its progress.
:mod:`tuning.seeds.run` and :mod:`analysis.sensitivity.run` use it.

Examples
--------
>>> from model.workbench.processes import run_in_processes     # doctest: +SKIP
>>> out = {}
>>> run_in_processes([(n, pow, (n, 2)) for n in range(4)], out.__setitem__, processes=2)
"""

from __future__ import annotations

import multiprocessing
import os
import queue as queue_module
import signal
import sys
import threading
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from typing import Any, Callable, Iterable, Sequence

from model.workbench.errors import DiskFullError, SettingError, prefixed

__all__ = ["run_in_processes", "send_message", "task_failed", "die_with_parent",
           "parent_death_signal"]

_WAIT_S = 0.2
"""Longest wait [s] for a task to end before the calling thread looks again (and can
take a KeyboardInterrupt)."""

_MESSAGES: list = []  # the worker process's message queue (set by _init_worker)

_PR_SET_PDEATHSIG = 1
"""``prctl`` option: the signal this process gets when its parent ends (linux/prctl.h)."""


def _prctl() -> Callable[..., int] | None:
    """libc's ``prctl`` (Linux), or None."""
    if not sys.platform.startswith("linux"):
        return None
    try:
        import ctypes
        return ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):
        return None


def die_with_parent(parent: int, sig: int = signal.SIGKILL) -> bool:
    """Have the kernel send ``sig`` to this process when its parent ends (Linux).

    If the parent has already ended (the process was adopted meanwhile), the
    process ends at once.

    Parameters
    ----------
    parent : int
        The process id of the parent, taken before this process started.
    sig : int
        The signal (default SIGKILL: nothing in the worker can delay it).

    Returns
    -------
    bool
        Whether the kernel took the request (False off Linux or without ``prctl``).
    """
    prctl = _prctl()
    if prctl is None or prctl(_PR_SET_PDEATHSIG, int(sig), 0, 0, 0) != 0:
        return False
    if os.getppid() != parent:  # the parent ended before the request
        os._exit(1)
    return True


def parent_death_signal(sig: int = signal.SIGTERM) -> Callable[[], None] | None:
    """A ``preexec_fn`` for :mod:`subprocess`: the child command gets ``sig`` when the
    calling process ends, even by ``kill -9`` (Linux; the request survives ``exec``).

    SIGTERM by default: a command of the workbench stops at its last checkpoint
    (and its own workers die with it).

    Parameters
    ----------
    sig : int
        The signal the child gets.

    Returns
    -------
    callable or None
        The function to pass as ``preexec_fn`` (None off Linux or without ``prctl``).
    """
    prctl = _prctl()  # loaded here: the child, between fork and exec, only calls it
    if prctl is None:
        return None
    parent = os.getpid()

    def arm() -> None:
        prctl(_PR_SET_PDEATHSIG, int(sig), 0, 0, 0)
        if os.getppid() != parent:
            os._exit(1)

    return arm


def _init_worker(messages: Any, parent: int) -> None:
    die_with_parent(parent)
    _MESSAGES[:] = [messages]


def send_message(message: Any) -> None:
    """Send ``message`` from a task to ``on_message`` of :func:`run_in_processes`.

    Does nothing outside a worker of :func:`run_in_processes`, so a task's
    function can also be called directly.

    Parameters
    ----------
    message : picklable
        What the calling process receives (a progress count ...).
    """
    if _MESSAGES:
        _MESSAGES[0].put(message)


_STOPPED: list = []  # in a worker: a signal has stopped one of its tasks


def _call(function: Callable[..., Any], args: Sequence[Any]) -> Any:
    """``function(*args)`` in a worker, SIGINT and SIGTERM raised as exceptions.

    Once a signal has stopped a task of this worker, the tasks already queued
    to it do not start (the pool's queue holds one or two beyond the running
    task; without this they would run to their end while the caller waits).
    """
    from model.workbench.signals import interrupts_raised
    if _STOPPED:
        raise KeyboardInterrupt("not started: the run was stopped")
    try:
        with interrupts_raised():
            return function(*args)
    except KeyboardInterrupt:
        _STOPPED.append(True)
        raise


def _pump(messages: Any, on_message: Callable[[Any], None] | None,
          stop: threading.Event) -> None:
    while not stop.is_set():
        try:
            message = messages.get(timeout=0.1)
        except queue_module.Empty:
            continue
        except (EOFError, OSError):
            return
        if on_message is not None:
            on_message(message)


def _stop_workers(pool: ProcessPoolExecutor) -> None:
    """SIGTERM to this pool's worker processes (a checkpointing task stops at its last
    checkpoint), then the pool shut down with the tasks not started cancelled."""
    for p in list((getattr(pool, "_processes", None) or {}).values()):
        if p.is_alive():
            p.terminate()
    pool.shutdown(wait=True, cancel_futures=True)


def task_failed(label: Any, exc: Exception, *, what: Callable[[Any], str],
                kept: str, on_error: Callable[[Any, Exception], None] | None) -> None:
    """Hand over the failure of one task of :func:`run_in_processes`.

    Parameters
    ----------
    label : any
        The task's label.
    exc : Exception
        What the task raised.
    what, kept, on_error
        As for :func:`run_in_processes`.

    Raises
    ------
    model.workbench.errors.DiskFullError
        A full disk (``what(label): message``), with or without ``on_error``:
        every other task would meet the same disk.
    ValueError
        Without ``on_error``: the task's ValueError (``what(label): message``),
        or another exception as one line (``what(label): the run failed (TYPE:
        message); kept``).
    """
    if isinstance(exc, DiskFullError):
        raise exc.prefixed(f"{what(label)}: ") from None
    if on_error is not None:
        on_error(label, exc)
    elif isinstance(exc, ValueError):
        raise prefixed(exc, f"{what(label)}: ") from None
    else:
        raise SettingError(f"{what(label)}: the run failed ({type(exc).__name__}: {exc}); "
                           f"{kept}", "resume") from None


def run_in_processes(tasks: Iterable[tuple[Any, Callable[..., Any], Sequence[Any]]],
                     on_result: Callable[[Any, Any], None], *, processes: int,
                     what: Callable[[Any], str] = str,
                     kept: str = "finished runs are kept: continue with resume=True",
                     on_error: Callable[[Any, Exception], None] | None = None,
                     on_message: Callable[[Any], None] | None = None,
                     progress: Callable[[int, int], None] | None = None) -> None:
    """Run ``tasks`` in ``processes`` worker processes and hand over each result as it ends.

    Parameters
    ----------
    tasks : iterable of (label, function, args)
        What each task runs, ``function(*args)`` (both picklable: a module-level
        function), and the label that names it.
    on_result : callable
        ``on_result(label, value)``, in the order the tasks finish.
    processes : int
        Worker processes (at least 1; no more are started than there are tasks).
    what : callable
        ``what(label)``: how an error names the task (``"seed 3"``).
    kept : str
        The end of the error of a task that failed otherwise than by a
        ValueError: what is kept and what to do.
    on_error : callable, optional
        ``on_error(label, exc)`` for a task that raised an ``Exception``; the
        other tasks go on. Without it the first failing task stops the run
        (see Raises); a full disk stops it in any case.
    on_message : callable, optional
        ``on_message(message)`` for each :func:`send_message` of a task (called from
        a thread of this process).
    progress : callable, optional
        ``progress(finished, total)`` after each task's ``on_result`` or
        ``on_error``, counting this call's tasks.

    Raises
    ------
    ValueError
        Without ``on_error``: a task raising ValueError (``what(label): message``)
        or failing otherwise (``what(label): the run failed (TYPE: message); kept``),
        one line.
    model.workbench.errors.DiskFullError
        A task found the disk full (``what(label): message``), with or without
        ``on_error``: every worker was stopped.
    KeyboardInterrupt
        Ctrl-C or SIGTERM (:class:`~model.workbench.signals.Terminated`), here or
        in a task: every worker got SIGTERM and has stopped.
    """
    tasks = list(tasks)
    if int(processes) < 1:
        raise ValueError(f"processes must be at least 1, got {processes}")
    if not tasks:
        return
    ctx = multiprocessing.get_context("spawn")  # no inherited threads, locks or CasADi state
    messages = ctx.Queue()
    stop = threading.Event()
    pump = threading.Thread(target=_pump, args=(messages, on_message, stop), daemon=True)
    pump.start()
    pool = ProcessPoolExecutor(max_workers=min(int(processes), len(tasks)), mp_context=ctx,
                               initializer=_init_worker, initargs=(messages, os.getpid()))
    try:
        futures = {pool.submit(_call, function, tuple(args)): label
                   for label, function, args in tasks}
        pending, finished = set(futures), 0
        while pending:
            done, pending = wait(pending, timeout=_WAIT_S, return_when=FIRST_COMPLETED)
            for future in done:
                label = futures[future]
                try:
                    got = future.result()
                except KeyboardInterrupt:
                    raise
                except Exception as exc:  # a ValueError, a worker killed, out of memory ...
                    task_failed(label, exc, what=what, kept=kept, on_error=on_error)
                else:
                    on_result(label, got)
                finished += 1
                if progress is not None:
                    progress(finished, len(futures))
    except BaseException:
        _stop_workers(pool)
        raise
    finally:
        pool.shutdown(wait=True)
        stop.set()
        pump.join(timeout=2.0)
        messages.close()
