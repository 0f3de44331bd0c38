"""analysis.sweeps.distributed on a LocalCluster (loopback, in-process workers); a
``--scheduler`` that is not a Dask scheduler (fake servers on 127.0.0.1 only, in
threads that stop by themselves) is one line within seconds."""

from __future__ import annotations

import socket
import sys
import threading
import time
from contextlib import contextmanager, suppress

import numpy as np
import pytest

from analysis import sweeps as sw
from analysis.sweeps import SweepSettings, contender_specs, define_sweeps, run_sweeps
from model.workbench.cli import run_main
from analysis.sweeps import cli
from tests.cli import one_error_line

QUICK = ["--quick", "--sweeps", "fig13a", "--contenders", "passive", "--duration", "1",
         "--quiet"]


def test_dask_local_cluster_equals_local_run():
    distributed = pytest.importorskip("distributed")
    from analysis.sweeps.distributed import evaluate_on_cluster
    specs = define_sweeps(["fig13a", "fig13c", "damper"],
                          SweepSettings.quick(points=3, uncertainty_points=3, duration=2.0,
                                              training_periods=0.5))
    contenders = contender_specs(["passive", "abcf"])
    local = run_sweeps(specs, contenders)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        remote = run_sweeps(specs, contenders, scheduler=client, workers=1)
        split = evaluate_on_cluster([(specs[0], contenders[1])], client, workers=1,
                                    points_per_task=1)[0]
    for s in specs:
        for c in local.contenders:
            a, b = local.costs[s.name][c], remote.costs[s.name][c]
            for k in ("ise", "peak", "pressure_ratio", "saturated_fraction", "diverged",
                      "relief_fraction", "stop_fraction", "airborne_fraction"):
                assert np.array_equal(getattr(a, k), getattr(b, k)), (s.name, c, k)
    assert np.array_equal(split.ise, local.costs["fig13a"]["ABCF"].ise)


def test_scheduler_without_distributed_gives_clear_error(monkeypatch):
    from analysis.sweeps.distributed import require_distributed
    monkeypatch.setitem(sys.modules, "distributed", None)
    with pytest.raises(ValueError, match=r"pip install 'abcf-suspension\[dask\]'"):
        require_distributed()


@contextmanager
def fake_server(behaviour: str, lifetime: float = 15.0):
    """A TCP server on 127.0.0.1 (a free port) that, for each connection,
    ``"silent"``: accepts and never answers; ``"http"``: answers a request
    with ``HTTP/1.1 400``; ``"http-first"``: sends ``HTTP/1.1 400`` at once;
    ``"garbage"``: sends bytes that are not a Dask frame. Stops when the block
    ends or after ``lifetime`` seconds, whichever comes first."""
    srv = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    srv.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    srv.bind(("127.0.0.1", 0))
    srv.listen(8)
    srv.settimeout(0.1)
    stop = threading.Event()
    deadline = time.monotonic() + lifetime

    def answer(conn):
        conn.settimeout(0.1)
        with conn, suppress(OSError):
            if behaviour == "http-first":
                conn.sendall(b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n")
            elif behaviour == "garbage":
                conn.sendall(b"\xff" * 16)
            while not stop.is_set() and time.monotonic() < deadline:
                try:
                    data = conn.recv(1024)
                except socket.timeout:
                    continue
                except OSError:  # the client closed first
                    return
                if not data:
                    return
                if behaviour == "http":
                    conn.sendall(b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n")
                    return

    def serve():
        handlers = []
        while not stop.is_set() and time.monotonic() < deadline:
            try:
                conn, _ = srv.accept()
            except socket.timeout:
                continue
            except OSError:
                break
            h = threading.Thread(target=answer, args=(conn,), daemon=True)
            h.start()
            handlers.append(h)
        srv.close()
        for h in handlers:
            h.join(1.0)

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    try:
        yield f"tcp://127.0.0.1:{srv.getsockname()[1]}"
    finally:
        stop.set()
        thread.join(5.0)


def closed_port() -> int:
    """A port of 127.0.0.1 that nothing listens on."""
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


@pytest.mark.parametrize("behaviour, text", [
    ("silent", "the server accepted the connection but did not answer within 0.5 s"),
    ("http", "the server speaks HTTP, not the Dask protocol"),
    ("http-first", "the server speaks HTTP, not the Dask protocol"),
    ("garbage", "the server answered, but not in the Dask protocol"),
])
def test_scheduler_that_is_not_dask_is_one_line_within_seconds(behaviour, text, tmp_path,
                                                               capsys):
    pytest.importorskip("distributed")
    with fake_server(behaviour) as address:
        t0 = time.monotonic()
        rc = run_main(cli.main, QUICK + ["--scheduler", address, "--scheduler-timeout", "0.5",
                                        "--out", str(tmp_path / "out")])
        elapsed = time.monotonic() - t0
    line = one_error_line(capsys)
    assert rc == 2 and f"no Dask scheduler at {address}: {text}" in line, line
    assert elapsed < 5.0, elapsed


def test_scheduler_on_a_closed_port_is_connection_refused(tmp_path, capsys):
    pytest.importorskip("distributed")
    address = f"tcp://127.0.0.1:{closed_port()}"
    t0 = time.monotonic()
    assert run_main(cli.main, QUICK + ["--scheduler", address, "--out",
                                      str(tmp_path / "out")]) == 2
    assert time.monotonic() - t0 < 5.0
    assert f"no Dask scheduler at {address}: connection refused" in one_error_line(capsys)


@pytest.mark.parametrize("address, text", [
    ("tls://127.0.0.1:8786", "only tcp://HOST:PORT"),
    ("tcp://127.0.0.1:http", "is not a number"),
    ("tcp://127.0.0.1:0", "must be in 1..65535"),
    ("tcp://:8786", "is not an address"),
    ("nonsense::::", "is not an address"),
    ("tcp://host/path:8786", "is not an address"),
])
def test_scheduler_address_that_cannot_be_parsed(address, text):
    from analysis.sweeps.distributed import probe_scheduler
    with pytest.raises(ValueError, match=text):
        probe_scheduler(address, 0.5)


def test_probe_accepts_a_real_scheduler_and_sweeps_run_there():
    distributed = pytest.importorskip("distributed")
    from analysis.sweeps.distributed import probe_scheduler
    specs = define_sweeps(["fig13a"], SweepSettings.quick(points=2, duration=1.0))
    contenders = contender_specs(["passive"])
    local = sw.run_sweeps(specs, contenders)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  protocol="tcp", host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        address = cluster.scheduler_address
        assert address.startswith("tcp://127.0.0.1:")
        assert probe_scheduler(address, 2.0) == address
        remote = sw.run_sweeps(specs, contenders, scheduler=address, workers=1,
                               scheduler_timeout=5.0)
    assert np.array_equal(local.costs["fig13a"]["passive"].ise,
                          remote.costs["fig13a"]["passive"].ise)


def test_a_scheduler_without_workers_is_an_error_not_a_wait():
    distributed = pytest.importorskip("distributed")
    specs = define_sweeps(["fig13a"], SweepSettings.quick(points=2, duration=1.0))
    with distributed.LocalCluster(n_workers=0, processes=False, protocol="tcp",
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        t0 = time.monotonic()
        with pytest.raises(ValueError, match="has no worker .none joined within 1 s."):
            sw.run_sweeps(specs, contender_specs(["passive"]),
                          scheduler=cluster.scheduler_address, scheduler_timeout=1.0)
        assert time.monotonic() - t0 < 10.0
