"""Sweeps on a Dask ``distributed`` cluster (optional extra ``dask[distributed]``).

The client ships only picklable specifications (:class:`analysis.sweeps.SweepSpec`,
:class:`analysis.sweeps.ContenderSpec` and point indices), never CasADi
objects. Each worker process builds the contender and compiles (or loads
from its disk cache) the generated code itself, once: :func:`worker_runner`
keeps the runners of the process. The points of a sweep are split into
tasks of consecutive indices; each task is one
:meth:`model.batch.BatchCostRunner.run` call on that worker's threads, and
its results are joined in index order, so the numbers equal a local run.

Workers must have this project installed (the same source and package
versions as the client: a mismatch is warned about, since the cache key is
made on the client).

Dependencies point one way: this module uses the specifications, the batch
(:func:`analysis.sweeps.evaluate.evaluate_sweep`) and the code hash of the
cache; :func:`analysis.sweeps.run.run_sweeps` calls it, never the reverse.
"""

from __future__ import annotations

import math
import os
import socket
import struct
import threading
import time
import warnings
from functools import lru_cache
from typing import Any, Callable, Sequence

from model.cli import DEFAULT_WORKERS
from model.files import package_versions

from .cache import code_fingerprint
from .contenders import ContenderSpec
from .evaluate import evaluate_sweep
from .results import SweepCosts
from .spec import SweepSpec

__all__ = ["SCHEDULER_TIMEOUT", "DEFAULT_PORT", "require_distributed", "parse_address",
           "probe_scheduler", "worker_runner", "evaluate_points", "evaluate_on_cluster"]

SCHEDULER_TIMEOUT = 5.0
"""Seconds to wait for a Dask scheduler to accept and to answer (``--scheduler-timeout``)."""

DEFAULT_PORT = 8786
"""Port of a scheduler address given without one (Dask's default)."""

_MAX_FIRST_MESSAGE = 64 * 2**20
"""A Dask scheduler's first message (its handshake) is a few hundred bytes; a
first 8-byte length above this is not the Dask protocol."""

_BUILD_LOCK = threading.Lock()


def require_distributed() -> Any:
    """Import ``distributed`` or raise a ValueError that says how to install it."""
    try:
        import distributed
    except ImportError:
        raise ValueError("--scheduler needs Dask's distributed package, which is not installed: "
                         "pip install 'abcf-suspension[dask]' (or 'dask[distributed]')") from None
    return distributed


def parse_address(address: str) -> tuple[str, int]:
    """``(host, port)`` of a scheduler address ``[tcp://]HOST[:PORT]``.

    Raises
    ------
    ValueError
        For another protocol, an empty host or a port that is not in 1..65535.
    """
    text = str(address).strip()
    rest = text[len("tcp://"):] if text.startswith("tcp://") else text
    if "://" in rest:
        raise ValueError(f"--scheduler {text!r}: only tcp://HOST:PORT addresses are supported")
    if rest.startswith("["):  # [IPv6]:port
        host, _, tail = rest[1:].partition("]")
        port_text = tail[1:] if tail.startswith(":") else ""
    else:
        host, sep, port_text = rest.rpartition(":")
        if not sep:
            host, port_text = rest, ""
    bracketed = rest.startswith("[")
    if not host or any(c in host for c in "/ []@?#") or (":" in host and not bracketed):
        raise ValueError(f"--scheduler {text!r} is not an address of the form tcp://HOST:PORT "
                         f"(an IPv6 host in brackets: tcp://[::1]:8786)")
    try:
        port = int(port_text) if port_text else DEFAULT_PORT
    except ValueError:
        raise ValueError(f"--scheduler {text!r}: the port {port_text!r} is not a number") from None
    if not 1 <= port <= 65535:
        raise ValueError(f"--scheduler {text!r}: the port must be in 1..65535, got {port}")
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
        Seconds for the connection and for the first answer, each.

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


@lru_cache(maxsize=16)
def _cached_runner(spec: ContenderSpec, workers: int, compile: Any) -> Any:
    return spec.cost_runner(workers, compile)


def worker_runner(spec: ContenderSpec, workers: int, compile: Any = None) -> Any:
    """The compiled cost runner of a contender, built once per process.

    Parameters
    ----------
    spec : ContenderSpec
    workers : int
        Threads of one batch.
    compile : CompileOptions, optional
        How the runner is compiled (the batch kernel); part of the cache key.
    """
    with _BUILD_LOCK:  # two tasks of one worker must not build the same runner twice
        return _cached_runner(spec, workers, compile)


def evaluate_points(sweep: SweepSpec, contender: ContenderSpec, indices: Sequence[int],
                    workers: int, compile: Any = None) -> dict[str, Any]:
    """A task: some points of a sweep, on the worker that runs it.

    Returns
    -------
    dict
        ``costs`` (:class:`analysis.sweeps.SweepCosts`), ``versions``,
        ``code`` (the worker's :func:`analysis.sweeps.cache.code_fingerprint`),
        ``host`` and ``pid``.
    """
    runner = worker_runner(contender, workers, compile)
    return {"costs": evaluate_sweep(sweep, runner, contender.name, indices),
            "versions": package_versions(), "code": code_fingerprint(),
            "host": socket.gethostname(), "pid": os.getpid()}


def _comparable(versions: dict[str, str]) -> dict[str, str]:
    return {k: v for k, v in versions.items() if k != "platform"}


def _chunks(n: int, size: int) -> list[tuple[int, ...]]:
    return [tuple(range(a, min(a + size, n))) for a in range(0, n, size)]


def evaluate_on_cluster(tasks: Sequence[tuple[SweepSpec, ContenderSpec]], scheduler: Any, *,
                        workers: int = DEFAULT_WORKERS, points_per_task: int | None = None,
                        progress: Callable[[int], Any] | None = None,
                        done: Callable[[int, SweepCosts], Any] | None = None,
                        timeout: float = SCHEDULER_TIMEOUT,
                        compile: Any = None) -> list[SweepCosts]:
    """Evaluate sweeps on a Dask cluster.

    Parameters
    ----------
    tasks : sequence of (SweepSpec, ContenderSpec)
    scheduler : str or distributed.Client
        Scheduler address (``tcp://host:8786``) or a connected client.
    workers : int
        Threads of one batch on a worker.
    points_per_task : int, optional
        Points per task (default: a sweep split evenly over the cluster's
        workers).
    progress : callable, optional
        Called with the number of points of each finished task.
    done : callable, optional
        Called as ``done(k, costs)`` as soon as every point of ``tasks[k]``
        is back (the caller caches it, so an interrupted run keeps it).
    timeout : float
        Seconds to wait for the scheduler to accept and to answer
        (:func:`probe_scheduler`, then the client's connection).

    Returns
    -------
    list of SweepCosts
        One per task, in order; ``wall_time`` sums the tasks' compute times.

    Raises
    ------
    ValueError
        When ``distributed`` is missing, no Dask scheduler answers at the
        address (:func:`probe_scheduler`), or the scheduler has no worker
        within ``timeout``.
    """
    distributed = require_distributed()
    own = not isinstance(scheduler, distributed.Client)
    if own:
        address = probe_scheduler(scheduler, timeout)
        try:
            client = distributed.Client(address, timeout=f"{timeout:g}s")
        except (OSError, TimeoutError) as exc:
            raise ValueError(f"no Dask scheduler at {address}: {exc}") from None
    else:
        client = scheduler
    try:
        n_workers = len(client.scheduler_info().get("workers", {}))
        if n_workers == 0:  # tasks would wait for a worker forever
            try:
                client.wait_for_workers(1, timeout=timeout)
            except (TimeoutError, OSError):
                raise ValueError(f"the Dask scheduler at {client.scheduler.address} has no "
                                 f"worker (none joined within {timeout:g} s): start one with "
                                 f"dask worker ADDRESS --nthreads 1") from None
            n_workers = max(1, len(client.scheduler_info().get("workers", {})))
        futures, where = [], []
        for k, (sweep, contender) in enumerate(tasks):
            size = points_per_task or math.ceil(sweep.n / n_workers)
            for idx in _chunks(sweep.n, max(1, int(size))):
                futures.append(client.submit(evaluate_points, sweep, contender, idx, workers,
                                             compile, pure=False))
                where.append(k)
        index = {f.key: i for i, f in enumerate(futures)}
        parts: dict[int, dict] = {}
        missing = [where.count(k) for k in range(len(tasks))]
        for fut in distributed.as_completed(futures):
            i = index[fut.key]
            parts[i] = fut.result()
            if progress is not None:
                progress(parts[i]["costs"].ise.shape[0])
            missing[where[i]] -= 1
            if done is not None and missing[where[i]] == 0:
                done(where[i], _joined(parts, where, where[i]))
    finally:
        if own:
            client.close()
    local_code, local_versions = code_fingerprint(), _comparable(package_versions())
    for p in parts.values():
        if p["code"] != local_code or _comparable(p["versions"]) != local_versions:
            warnings.warn(f"Dask worker {p['host']} (pid {p['pid']}) runs other source or "
                          "package versions than this client; the cache is keyed by the "
                          "client's", stacklevel=2)
            break
    return [_joined(parts, where, k) for k in range(len(tasks))]


def _joined(parts: dict[int, dict], where: list[int], k: int) -> SweepCosts:
    """The costs of task ``k``: its parts in index order."""
    return SweepCosts.concatenate([parts[i]["costs"] for i in range(len(where))
                                   if where[i] == k])
