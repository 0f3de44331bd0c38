"""Connecting to a Dask ``distributed`` scheduler (optional extra ``dask[distributed]``).

The parts every Dask path of the workbench shares: importing ``distributed``
with a one-line error when it is missing (:func:`require_distributed`),
reading an address (:func:`parse_address`), checking that a Dask scheduler
answers there within a timeout before a client connects
(:func:`probe_scheduler`), and a connected client with at least one worker
(:func:`connect`, :func:`wait_for_a_worker`), and running tasks on it with
each result handed over as its task ends (:func:`run_tasks`).
:mod:`tuning.distributed`, :mod:`tuning.pareto.distributed`,
:mod:`tuning.studies.optimisers`, :mod:`analysis.sweeps.distributed` and
:mod:`analysis.sensitivity.distributed` use them.

Examples
--------
>>> from model.workbench.dask import connect            # doctest: +SKIP
>>> client = connect("tcp://127.0.0.1:8786", timeout=5.0)
"""

from __future__ import annotations

import argparse
import math
import socket
import struct
import sys
import time
from typing import Any, Callable, Iterable, Sequence

from model.workbench.cli import OptionValueError
from model.workbench.validation import shorten
from model.workbench.errors import SettingError, prefixed

__all__ = ["SCHEDULER_TIMEOUT", "DEFAULT_PORT", "require_distributed", "parse_address",
           "probe_scheduler", "connect", "wait_for_a_worker", "add_scheduler_arguments",
           "task_failure", "run_tasks"]

SCHEDULER_TIMEOUT = 5.0
"""Seconds to wait for a Dask scheduler to accept and to answer (``--scheduler-timeout``)."""

DEFAULT_PORT = 8786
"""Port of a scheduler address given without one (Dask's default)."""

_MAX_FIRST_MESSAGE = 64 * 2**20
"""A Dask scheduler's first message (its handshake) is a few hundred bytes; a
first 8-byte length above this is not the Dask protocol."""


def require_distributed() -> Any:
    """Import ``distributed`` or raise a ValueError that says how to install it.

    Returns
    -------
    module
        The ``distributed`` package.

    Raises
    ------
    ValueError
        When ``distributed`` is not installed.
    """
    try:
        import distributed
    except ImportError:
        raise SettingError("scheduler needs Dask's distributed package, which is not "
                           "installed: pip install 'abcf-suspension[dask]' (or "
                           "'dask[distributed]')", "scheduler") from None
    return distributed


def parse_address(address: str) -> tuple[str, int]:
    """``(host, port)`` of a scheduler address ``[tcp://]HOST[:PORT]``.

    Parameters
    ----------
    address : str
        The address; an IPv6 host in brackets (``tcp://[::1]:8786``), the port
        :data:`DEFAULT_PORT` when none is given.

    Returns
    -------
    host : str
        The host, without brackets.
    port : int
        The port.

    Raises
    ------
    ValueError
        For another protocol, an empty host or a port that is not in 1..65535.
    """
    text = str(address).strip()
    rest = text[len("tcp://"):] if text.startswith("tcp://") else text
    if "://" in rest:
        raise SettingError(f"scheduler {text!r}: only tcp://HOST:PORT addresses are "
                           "supported", "scheduler")
    if rest.startswith("["):  # [IPv6]:port
        host, _, tail = rest[1:].partition("]")
        port_text = tail[1:] if tail.startswith(":") else ""
    else:
        host, sep, port_text = rest.rpartition(":")
        if not sep:
            host, port_text = rest, ""
    bracketed = rest.startswith("[")
    if not host or any(c in host for c in "/ []@?#") or (":" in host and not bracketed):
        raise SettingError(f"scheduler {text!r} is not an address of the form "
                           f"tcp://HOST:PORT (an IPv6 host in brackets: tcp://[::1]:8786)",
                           "scheduler")
    try:
        port = int(port_text) if port_text else DEFAULT_PORT
    except ValueError:
        raise SettingError(f"scheduler {text!r}: the port {port_text!r} is not a number",
                           "scheduler") from None
    if not 1 <= port <= 65535:
        raise SettingError(f"scheduler {text!r}: the port must be in 1..65535, got {port}",
                           "scheduler")
    return host, port


def _recv_some(sock: socket.socket, deadline: float, n: int = 8) -> bytes:
    """Up to ``n`` bytes received before ``deadline`` (fewer if the peer closes)."""
    data = b""
    while len(data) < n:
        left = deadline - time.monotonic()
        if left <= 0:
            break
        sock.settimeout(left)
        try:
            chunk = sock.recv(n - len(data))
        except socket.timeout:
            break
        if not chunk:
            break
        data += chunk
    return data


def probe_scheduler(address: str, timeout: float = SCHEDULER_TIMEOUT) -> str:
    """Check that a Dask scheduler answers at ``address`` before a client connects.

    A Dask server speaks first: on accepting a connection it sends its
    handshake, a message that starts with its length (8 bytes, little
    endian). The probe connects, waits up to ``timeout`` for those bytes and
    checks them, so that a closed port, a server that never answers and a
    server of another protocol (HTTP ...) each give a clear error instead of
    a hang or a MemoryError inside ``distributed``.

    Parameters
    ----------
    address : str
        ``[tcp://]HOST[:PORT]``.
    timeout : float
        Seconds for the connection and for the first answer, each [s].

    Returns
    -------
    str
        The address as ``tcp://HOST:PORT``.

    Raises
    ------
    ValueError
        ``no Dask scheduler at tcp://HOST:PORT: <what was found>``.
    """
    host, port = parse_address(address)
    where = f"tcp://{host}:{port}" if ":" not in host else f"tcp://[{host}]:{port}"
    head = f"no Dask scheduler at {where}"
    try:
        sock = socket.create_connection((host, port), timeout=timeout)
    except socket.timeout:
        raise ValueError(f"{head}: no answer to the connection within {timeout:g} s") from None
    except ConnectionRefusedError:
        raise ValueError(f"{head}: connection refused") from None
    except OSError as exc:
        raise ValueError(f"{head}: {exc.strerror or exc}") from None
    with sock:
        data = _recv_some(sock, time.monotonic() + timeout)
        if not data:
            # Silent: an HTTP (or other request-driven) server waits for a request.
            try:
                sock.sendall(b"GET / HTTP/1.0\r\n\r\n")
                data = _recv_some(sock, time.monotonic() + min(1.0, timeout))
            except OSError:
                data = b""
            if not data:
                raise ValueError(f"{head}: the server accepted the connection but did not "
                                 f"answer within {timeout:g} s")
    if data.startswith(b"HTTP/"):
        raise ValueError(f"{head}: the server speaks HTTP, not the Dask protocol (is this the "
                         f"dashboard's port? the scheduler's is usually {DEFAULT_PORT})")
    if len(data) < 8 or not 0 < struct.unpack("<Q", data[:8])[0] <= _MAX_FIRST_MESSAGE:
        raise ValueError(f"{head}: the server answered, but not in the Dask protocol "
                         f"(first bytes {data[:8]!r})")
    return where


def connect(scheduler: Any, timeout: float = SCHEDULER_TIMEOUT) -> tuple[Any, bool]:
    """A client of ``scheduler`` (an address or an already connected client).

    Parameters
    ----------
    scheduler : str or distributed.Client
        ``[tcp://]HOST[:PORT]``, or a client (returned as it is).
    timeout : float
        Seconds for the probe (:func:`probe_scheduler`) and the connection [s].

    Returns
    -------
    (distributed.Client, bool)
        The client and whether it was made here (the caller then closes it).

    Raises
    ------
    ValueError
        ``distributed`` missing, or no Dask scheduler at the address (one line
        naming it).
    """
    distributed = require_distributed()
    if isinstance(scheduler, distributed.Client):
        return scheduler, False
    address = probe_scheduler(scheduler, timeout)
    try:
        client = distributed.Client(address, timeout=f"{timeout:g}s")
    except (OSError, TimeoutError) as exc:
        raise ValueError(f"no Dask scheduler at {address}: {exc}") from None
    return client, True


def wait_for_a_worker(client: Any, timeout: float = SCHEDULER_TIMEOUT) -> list[str]:
    """The addresses of the scheduler's workers, waiting up to ``timeout`` for one.

    Parameters
    ----------
    client : distributed.Client
        A connected client (:func:`connect`).
    timeout : float
        Longest wait for a first worker [s].

    Returns
    -------
    list of str
        The workers' addresses, sorted.

    Raises
    ------
    ValueError
        When no worker joins within ``timeout`` (tasks would wait forever).
    """
    workers = sorted(client.scheduler_info().get("workers", {}))
    if not workers:
        try:
            client.wait_for_workers(1, timeout=timeout)
        except (TimeoutError, OSError):
            raise ValueError(f"the Dask scheduler at {client.scheduler.address} has no "
                             f"worker (none joined within {timeout:g} s): start one with "
                             f"dask worker ADDRESS --nthreads 1") from None
        workers = sorted(client.scheduler_info().get("workers", {}))
    return workers


def task_failure(exc: BaseException) -> str:
    """The one line saying that a task failed on the cluster (a worker died, ran out of memory ...).

    Parameters
    ----------
    exc : BaseException
        What the task's future raised (``KilledWorker`` ...).

    Returns
    -------
    str
        ``the run on the Dask cluster failed (TYPE: first line of the message)``.
    """
    first = (str(exc).splitlines() or [""])[0]
    return f"the run on the Dask cluster failed ({type(exc).__name__}: {first})"


_POLL = 0.5
"""Seconds between two looks at the cluster's workers while tasks run [s]."""


def _report_to_stderr(line: str) -> None:
    print(line, file=sys.stderr, flush=True)


def _workers(client: Any) -> set[str] | None:
    """The addresses of the cluster's workers, ``None`` when the scheduler cannot be asked."""
    try:
        return set(client.nthreads())
    except Exception:  # the scheduler gone, a client without the call: nothing to watch
        return None


def run_tasks(client: Any, tasks: Iterable[tuple[Any, Callable[..., Any], Sequence[Any]]],
              on_result: Callable[[Any, Any], None], *,
              what: Callable[[Any], str] = str,
              kept: str = "finished runs are kept: continue with resume=True",
              on_error: Callable[[Any, Exception], None] | None = None,
              progress: Callable[[int, int], None] | None = None,
              retries: int = 0, timeout: float = SCHEDULER_TIMEOUT,
              report: Callable[[str], None] | None = None) -> None:
    """Submit ``tasks`` to ``client``'s cluster and hand over each result as its task ends.

    Each task is submitted as ``function(*args)`` (``pure=False``: every task
    runs, even with equal arguments), then the results are taken as the tasks
    finish (those found finished together in the order of ``tasks``). Whatever
    ends the wait early (an error, ``KeyboardInterrupt``, SIGTERM as
    :class:`model.workbench.signals.Terminated`, every worker gone) cancels the
    tasks not yet finished; the results already handed over are the caller's
    to keep.

    While tasks run, the cluster's workers are looked at every
    :data:`_POLL` seconds: a worker that leaves is reported in one line (the
    scheduler runs its tasks again on the others), and when none is left and
    none joins within ``timeout`` seconds the run stops with a one-line error
    saying how many tasks finished (instead of waiting for ever).

    Parameters
    ----------
    client : distributed.Client
        A connected client (:func:`connect`) with a worker (:func:`wait_for_a_worker`).
    tasks : iterable of (label, function, args)
        What each task runs, and the label that names it (a seed, a job, a part
        of a sweep).
    on_result : callable
        ``on_result(label, value)``, in the order the tasks finish.
    what : callable
        ``what(label)``: how an error names the task (``"seed 3"``).
    kept : str
        The end of the error of a task that failed on the cluster: what is
        kept and what to do (``"finished seeds are kept: continue with resume=True"``; a
        command names ``--resume``, :func:`model.workbench.cli.flags_in_errors`).
    on_error : callable, optional
        ``on_error(label, exc)`` for a task that raised (any ``Exception``);
        the other tasks go on. Without it the first failing task stops the
        run (see Raises).
    progress : callable, optional
        ``progress(finished, total)`` after each task's ``on_result`` or
        ``on_error``, counting this call's tasks.
    retries : int
        Times a failed task is submitted again (a worker died ...).
    timeout : float
        Longest time the cluster may be without a worker while tasks remain [s]
        (``--scheduler-timeout``, the wait for a first worker of :func:`wait_for_a_worker`).
    report : callable, optional
        ``report(line)`` for a worker that leaves or joins (default: the line
        on standard error).

    Raises
    ------
    ValueError
        Without ``on_error``: a task raising ValueError (``what(label): message``)
        or failing otherwise (``what(label): the run on the Dask cluster failed
        (TYPE: message); kept``), one line. With or without it: every worker
        gone for ``timeout`` seconds (``every Dask worker left ...: N of M tasks
        finished; kept``).
    KeyboardInterrupt
        The unfinished tasks are cancelled.
    """
    distributed = require_distributed()
    say = report or _report_to_stderr
    futures: dict[Any, Any] = {}
    try:
        for label, function, args in tasks:
            futures[client.submit(function, *args, pure=False, retries=retries)] = label
        order = {fut: k for k, fut in enumerate(futures)}
        total, finished = len(futures), 0
        pending = set(futures)
        known = _workers(client)
        alone_since: float | None = None
        looked = time.monotonic()
        while pending:
            try:
                done, pending = distributed.wait(list(pending), timeout=_POLL,
                                                 return_when="FIRST_COMPLETED")
                pending = set(pending)
            except TimeoutError:
                done = set()
            for fut in sorted(done, key=order.__getitem__):
                label = futures[fut]
                try:
                    got = fut.result()
                except KeyboardInterrupt:
                    raise
                except Exception as exc:  # KilledWorker, a worker out of memory ...
                    if on_error is not None:
                        on_error(label, exc)
                    elif isinstance(exc, ValueError):
                        raise prefixed(exc, f"{what(label)}: ") from None
                    else:
                        raise SettingError(f"{what(label)}: {task_failure(exc)}; {kept}",
                                           "resume") from None
                else:
                    on_result(label, got)
                finished += 1
                if progress is not None:
                    progress(finished, total)
            if not pending or known is None or time.monotonic() - looked < _POLL:
                continue
            looked = time.monotonic()
            now = _workers(client)
            if now is None:
                continue
            left = len(now)
            for worker in sorted(known - now):
                say(f"Dask worker {worker} left the cluster ({left} left); its unfinished "
                    f"tasks run again on the others" if left else
                    f"Dask worker {worker} left the cluster, the last one")
            for worker in sorted(now - known):
                say(f"Dask worker {worker} joined the cluster ({left} now)")
            known = now
            if now:
                alone_since = None
            elif alone_since is None:
                alone_since = looked
                say(f"no Dask worker is left: waiting up to {timeout:g} s for one to join "
                    f"({finished} of {total} tasks finished)")
            elif looked - alone_since >= timeout:
                raise SettingError(f"every Dask worker left the cluster and none joined within "
                                   f"{timeout:g} s: {finished} of {total} tasks finished; {kept}",
                                   "resume")
    finally:
        client.cancel([f for f in futures if not f.done()])


def _timeout(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise OptionValueError(f"{shorten(repr(text))} is not a number",
                               "a positive number of seconds") from None
    if not (math.isfinite(value) and value > 0):
        raise OptionValueError(f"{shorten(repr(text))} is not a positive finite number",
                               "a positive number of seconds")
    return value


def add_scheduler_arguments(parser: argparse.ArgumentParser | argparse._ArgumentGroup,
                            what: str = "each run") -> None:
    """Add ``--scheduler ADDRESS`` and ``--scheduler-timeout S`` to a parser.

    Parameters
    ----------
    parser : argparse.ArgumentParser or argument group
        Where the options go.
    what : str
        What one task of the cluster is, for the help text ("each seed").
    """
    parser.add_argument("--scheduler", metavar="ADDRESS", default=None,
                        help=f"run {what} as one task on the Dask cluster of this scheduler "
                             "(tcp://HOST:8786) instead of locally, with the same results; "
                             "needs 'dask[distributed]'")
    parser.add_argument("--scheduler-timeout", type=_timeout, default=SCHEDULER_TIMEOUT,
                        metavar="S",
                        help="seconds for the scheduler to answer and for a worker to join")
