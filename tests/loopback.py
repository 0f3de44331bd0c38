"""Loopback-only helpers for the Dask tests: a free port and a LocalCluster on 127.0.0.1."""

from __future__ import annotations

import socket
from contextlib import contextmanager
from typing import Any, Iterator


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on (at the time of the call)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@contextmanager
def local_cluster(n_workers: int = 2, processes: bool = False) -> Iterator[tuple[Any, Any]]:
    """``(cluster, client)`` of a Dask LocalCluster bound to 127.0.0.1 (dashboard on a free
    loopback port), one thread per worker."""
    import distributed

    with distributed.LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=processes,
                                  protocol="tcp", host="127.0.0.1",
                                  dashboard_address="127.0.0.1:0") as c, \
            distributed.Client(c) as client:
        yield c, client
