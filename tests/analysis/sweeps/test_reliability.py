"""Reliability of ``python -m analysis.sweeps`` (issue 8): faults a hostile user tries.

Fake servers listen on 127.0.0.1 only, in threads that stop by themselves;
every test is bounded in time.
"""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
import tracemalloc
from contextlib import contextmanager, suppress
from pathlib import Path

import numpy as np
import pytest

from analysis import sweeps as sw
from analysis.sweeps import cli
from analysis.options import ABC_MAX_BYTES
from analysis.sweeps import ContenderSpec, SweepSettings, contender_specs, define_sweeps
from model.workbench.cli import run_main
from model.workbench.outputs import FolderLock

ROOT = Path(__file__).resolve().parents[3]
QUICK = ["--quick", "--sweeps", "fig13a", "--contenders", "passive", "--duration", "1",
         "--quiet"]


# ---------------------------------------------------------------- fake servers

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


def one_error_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: "), err
    assert "Traceback" not in err[0] and "np.float64" not in err[0], err
    return err[0]


# ---------------------------------------------------------------- 1. --scheduler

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


# ---------------------------------------------------------------- 2. folders and lock

@pytest.fixture
def no_simulation(monkeypatch):
    """Fail the test if any sweep is computed."""
    def refuse(*args, **kwargs):
        raise AssertionError("a simulation ran before the input was checked")
    monkeypatch.setattr(cli, "run_sweeps", refuse)
    monkeypatch.setattr(ContenderSpec, "cost_runner", refuse)


def test_bad_output_and_cache_folders_are_refused_before_any_simulation(tmp_path, capsys,
                                                                        no_simulation):
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    for argv, text in (
            (["--out", str(a_file)], f"--out {a_file} is a file, not a folder"),
            (["--out", str(a_file / "sub")], f"lies under {a_file}, which is a file"),
            (["--out", "/proc/nope/out"], "--out /proc/nope/out cannot be created"),
            (["--out", str(tmp_path / "o"), "--cache", str(a_file)],
             f"--cache {a_file} is a file, not a folder")):
        assert run_main(cli.main, QUICK + argv) == 2, argv
        assert text in one_error_line(capsys)


def test_a_second_run_into_a_locked_output_folder_is_refused(tmp_path, capsys, no_simulation):
    out = tmp_path / "out"
    with FolderLock(out):
        assert run_main(cli.main, QUICK + ["--out", str(out)]) == 2
    line = one_error_line(capsys)
    assert f"--out {out} is in use by another run (pid {os.getpid()})" in line


# ---------------------------------------------------------------- 3. sealed cache, result set

def _only_cache_file(out: Path) -> Path:
    (path,) = (out / "cache").glob("*.json")
    return path


def test_an_edited_or_damaged_cache_file_is_recomputed_with_a_warning(tmp_path, capsys):
    out = tmp_path / "out"
    argv = QUICK + ["--out", str(out)]
    assert cli.main(argv) == 0
    first = sw.read_outputs(out)
    capsys.readouterr()
    path = _only_cache_file(out)
    data = json.loads(path.read_text())
    data["costs"]["ise"][0][0] *= 2.0  # valid JSON, one number changed
    path.write_text(json.dumps(data))
    assert cli.main(argv) == 0
    err = capsys.readouterr()
    assert f"warning: cache file {path} was edited or damaged" in err.err
    assert "0 of 1 sweep runs from the cache" in err.out
    again = sw.read_outputs(out)
    assert again["sweeps"]["fig13a"]["J"] == first["sweeps"]["fig13a"]["J"]
    assert again["sweeps"]["fig13a"]["cached"] == {"passive": False}
    # the rewritten file is sealed again: a hit
    assert cli.main(argv) == 0
    assert "1 of 1 sweep runs from the cache" in capsys.readouterr().out
    # damaged (truncated): a warned miss too
    path.write_bytes(path.read_bytes()[:100])
    assert cli.main(argv) == 0
    err = capsys.readouterr()
    assert f"warning: cache file {path} is not JSON" in err.err
    assert sw.read_outputs(out)["sweeps"]["fig13a"]["J"] == first["sweeps"]["fig13a"]["J"]


def test_outputs_are_a_result_set_with_a_manifest_written_last(tmp_path):
    out = tmp_path / "out"
    assert cli.main(QUICK + ["--out", str(out)]) == 0
    manifest = json.loads((out / sw.MANIFEST).read_text())
    assert set(manifest["files"]) == {"sweeps.json", "sweeps.csv", "sweeps.pdf"}
    assert manifest["command"].startswith("python -m analysis.sweeps --quick")
    assert sw.read_outputs(out)["point5"] == "seat"
    # a run killed between two writes leaves a file of another run: detected
    csv = out / "sweeps.csv"
    csv.write_text(csv.read_text().replace("passive", "ABCF", 1))
    with pytest.raises(ValueError, match="sweeps.csv does not belong to the result set"):
        sw.read_outputs(out)
    (out / sw.MANIFEST).unlink()
    with pytest.raises(ValueError, match="holds no complete result set"):
        sw.read_outputs(out)


# ---------------------------------------------------------------- 4. memory

@pytest.mark.parametrize("argv, sweep", [
    (["--duration", "1e9", "--sweeps", "fig13a"], "fig13a"),
    (["--duration", "1e300", "--sweeps", "fig13c"], "fig13c"),
    (["--monte-carlo", "100000000", "--sweeps", "montecarlo"], "montecarlo"),
    (["--points", "100000000000", "--sweeps", "fig13b"], "fig13b"),
    (["--uncertainty-points", "10000000", "--sweeps", "spring"], "spring"),
])
def test_runs_too_large_for_memory_are_refused_before_allocating(argv, sweep, capsys,
                                                                 no_simulation, tmp_path,
                                                                 monkeypatch):
    monkeypatch.setenv("ABCF_MEMORY_LIMIT_GIB", "4")
    tracemalloc.start()
    try:
        t0 = time.monotonic()
        assert run_main(cli.main, argv + ["--out", str(tmp_path / "o"), "--quiet"]) == 2
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    line = one_error_line(capsys)
    assert f"sweep {sweep} needs about" in line and "above the limit of 4 GiB" in line
    assert peak < 200 * 2**20 and time.monotonic() - t0 < 30.0


def test_the_estimate_bounds_what_a_batch_allocates(passive_runner):
    """The estimate is an upper bound of the NumPy memory a batch really takes."""
    from analysis.sweeps.budget import batch_bytes
    from model.workbench.memory import FALLBACK_MEMORY_LIMIT
    settings = SweepSettings.quick(points=3, duration=5.0)
    for name in ("fig13a", "fig13c"):
        (spec,) = define_sweeps([name], settings)
        (estimate,) = sw.sweep_memory([name], settings)
        sw.spec._build_road.cache_clear()
        tracemalloc.start()
        try:
            sw.evaluate_sweep(spec, passive_runner)
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        assert estimate[1] > peak > 0.2 * estimate[1] / 10, (name, peak, estimate)
    with pytest.raises(ValueError, match="needs about"):
        define_sweeps(["fig13a"], settings, memory_limit=1e5)
    assert batch_bytes(20001, 10, True, True) < FALLBACK_MEMORY_LIMIT


def test_chunked_calls_give_the_same_numbers(passive_runner, monkeypatch):
    (spec,) = define_sweeps(["fig13c"], SweepSettings.quick(points=5, duration=1.0))
    whole = sw.evaluate_sweep(spec, passive_runner)
    monkeypatch.setattr(sw.evaluate, "POINTS_PER_CALL", 2)
    split = sw.evaluate_sweep(spec, passive_runner)
    for k in ("ise", "peak", "pressure_ratio", "saturated_fraction", "diverged"):
        assert np.array_equal(getattr(whole, k), getattr(split, k)), k


# ---------------------------------------------------------------- 5./6. messages

@pytest.mark.parametrize("argv, text", [
    (["--seed", "-1"], "--seed must be an integer >= 0, got -1"),
    (["--road-seed", "-1"], "--road-seed must be an integer >= 0, got -1"),
    (["--points", "0"], "--points must be an integer >= 1, got 0"),
    (["--uncertainty-points", "0"], "--uncertainty-points must be an integer >= 1"),
    (["--monte-carlo", "-3"], "--monte-carlo must be an integer >= 0, got -3"),
    (["--duration", "nan"], "--duration must be finite, got nan s"),
    (["--duration", "inf"], "--duration must be finite, got inf s"),
    (["--duration", "-1"], "--duration must be positive, got -1.0 s"),
    (["--duration", "1e-5"], "--duration must be at least the step dt = 0.001 s"),
    (["--speed", "nan"], "--speed must be finite"),
    (["--speed", "-inf"], "--speed must be finite"),
    (["--amplitudes", "nan", "0.1"], "--amplitudes low must be finite, got nan m"),
    (["--amplitudes", "0.1", "inf"], "--amplitudes high must be finite"),
    (["--amplitudes", "0.1", "0.01"], "--amplitudes: empty range 0.1 .. 0.01 m"),
    (["--torques", "1e3", "1e3"], "--torques: empty range 1000 .. 1000 N m"),
    (["--factors", "-1e3", "1"], "--factors must be positive, got -1000 .. 1"),
    (["--mu", "-5", "5"], "--mu must be non-negative, got -5 .. 5 N"),
    (["--mu", "nan", "5"], "--mu low must be finite"),
    (["--iso-class", "Z"], "--iso-class must be one of A, B"),
    (["--workers", "0"], "argument --workers: must be an integer >= 1, got '0'"),
    (["--scheduler-timeout", "0"], "--scheduler-timeout must be positive"),
    (["--scheduler-timeout", "nan"], "--scheduler-timeout must be finite"),
    (["--points", "nan"], "argument --points: invalid int value: 'nan'"),
    (["--points", "1e3"], "argument --points: invalid int value: '1e3'"),
    (["--distribution", "cauchy"], "argument --distribution: invalid choice: 'cauchy'"),
    (["--torques", "1"], "argument --torques: expected 2 arguments"),
    (["--sweeps", ","], "no sweep selected"),
    (["--out", ""], "--out must not be empty"),
    (["--cache", " "], "--cache must not be empty"),
    (["--abc", ""], "--abc must not be empty"),
    (["--config", ""], "--config must not be empty"),
    (["--scheduler", ""], "--scheduler must not be empty"),
    (["--sweeps", "fig13e"], "unknown sweep 'fig13e'"),
    (["--contenders", ","], "no contender selected"),
    (["--contenders", "pid"], "unknown contender 'pid'"),
    (["--set", "k_s1=nan"], "k_s1 must be finite"),
    (["--set", "nope=1"], "unknown parameter 'nope'"),
])
def test_every_bad_option_value_is_one_line_naming_the_option(argv, text, capsys,
                                                              no_simulation, tmp_path):
    try:
        rc = run_main(cli.main, ["--out", str(tmp_path / "o"), "--quiet"] + argv)
    except SystemExit as exc:  # argparse's own errors
        rc = exc.code
    err = capsys.readouterr().err.strip().splitlines()
    err = [e for e in err if not e.startswith("note: ")]
    assert rc == 2 and len(err) == 1 and err[0].startswith("error: "), err
    assert text in err[0] and "np.float64" not in err[0], err


def test_negative_numbers_in_any_notation_are_values():
    for argv, field, value in ((["--torques", "-1e3", "1e3"], "torque_range", (-1e3, 1e3)),
                               (["--torques", "-.5", "-1E-1"], "torque_range", (-0.5, -0.1)),
                               (["--amplitudes", "-0.1", "0.1"], "amplitude_range",
                                (-0.1, 0.1))):
        args = cli.build_parser().parse_args(argv)
        assert getattr(cli.settings_from_args(args, argv), field) == value


@pytest.fixture
def abc_files(tmp_path):
    good = [[1.0] * 5] * 7
    files = {"truncated.json": b'{"centres_table3_layout": [[1, 2',
             "binary.json": b"\xff\xfe\x00garbage",
             "list.json": b"[1, 2, 3]",
             "settings_null.json": json.dumps({"centres_table3_layout": good,
                                               "settings": None}).encode(),
             "closed_loop_int.json": json.dumps({"centres_table3_layout": good,
                                                 "settings": {"closed_loop": 5}}).encode(),
             "nan.json": json.dumps({"centres_table3_layout": [[float("nan")] * 5] * 7}).encode(),
             "gain_nan.json": json.dumps({"centres_table3_layout": good, "settings": {
                 "closed_loop": {"gain_e": float("nan")}}}).encode(),
             "stats_list.json": json.dumps({"centres_table3_layout": good,
                                            "stats": [1, 2]}).encode()}
    for name, data in files.items():
        (tmp_path / name).write_bytes(data)
    return tmp_path


@pytest.mark.parametrize("name", ["truncated.json", "binary.json", "list.json",
                                  "closed_loop_int.json", "nan.json", "gain_nan.json",
                                  "stats_list.json"])
def test_a_corrupt_abc_file_is_one_line_naming_the_file(name, abc_files, capsys, no_simulation):
    path = abc_files / name
    assert run_main(cli.main, ["--abc", str(path), "--out", str(abc_files / "o")]) == 2
    assert str(path) in one_error_line(capsys)


def test_abc_file_with_null_settings_is_refused_naming_the_file(abc_files):
    # centres tuned with unknown closed-loop settings must not be run with the defaults
    path = abc_files / "settings_null.json"
    with pytest.raises(ValueError, match=f"{path}: 'settings' must be an object, got null"):
        contender_specs(["abcf"], path)


@pytest.mark.parametrize("kind", ["folder", "dev_zero", "missing", "binary", "huge", "fifo"])
def test_config_that_is_not_a_small_toml_file_is_one_line(kind, tmp_path, capsys, no_simulation):
    path = {"folder": tmp_path, "dev_zero": Path("/dev/zero"),
            "missing": tmp_path / "missing.toml", "binary": tmp_path / "b.toml",
            "huge": tmp_path / "huge.toml", "fifo": tmp_path / "fifo"}[kind]
    if kind == "binary":
        path.write_bytes(b"k_s1 = \xff\n")
    elif kind == "huge":
        path.write_text("# padding\n" * 200_000)
    elif kind == "fifo":
        os.mkfifo(path)
    t0 = time.monotonic()
    assert run_main(cli.main, QUICK + ["--config", str(path), "--out", str(tmp_path / "o")]) == 2
    assert time.monotonic() - t0 < 10.0
    line = one_error_line(capsys)
    assert f"--config {path}" in line, line


# ---------------------------------------------------------------- 5. SIGINT / SIGTERM

def _start(argv, out):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.Popen([sys.executable, "-m", "analysis.sweeps", *argv, "--out", str(out),
                             "--quiet"], cwd=ROOT, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def _wait_for_files(folder: Path, n: int, proc: subprocess.Popen, limit: float = 120.0) -> None:
    t0 = time.monotonic()
    while len(list(folder.glob("*.json"))) < n:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() - t0 < limit, "no cache file written in time"
        time.sleep(0.05)


@pytest.mark.parametrize("sig, code, name", [(signal.SIGTERM, 143, "SIGTERM"),
                                             (signal.SIGINT, 130, "SIGINT"),
                                             (signal.SIGKILL, -9, None)])
def test_a_signal_stops_the_sweep_with_one_line_and_the_cache_resumes(sig, code, name,
                                                                      tmp_path):
    out = tmp_path / "out"
    uncertainty = ["--contenders", "passive", "--uncertainty-points", "3"]
    long = ["--sweeps", "spring,damper,actuator,friction,montecarlo", "--monte-carlo", "20000",
            *uncertainty]
    proc = _start(long, out)
    try:
        _wait_for_files(out / "cache", 4, proc)  # the four short sweeps are done
        time.sleep(0.3)                          # inside the long Monte Carlo batch
        t0 = time.monotonic()
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert time.monotonic() - t0 < 20.0
    assert proc.returncode == code, err
    lines = [e for e in err.strip().splitlines()]
    if name is None:  # kill -9: no word, but nothing finished is lost
        assert lines == [], lines
    else:
        assert len(lines) == 1 and lines[0].startswith(f"interrupted ({name})"), lines
        assert "run the same command again to resume" in lines[0]
    assert len(list((out / "cache").glob("*.json"))) == 4
    assert not (out / sw.MANIFEST).exists()
    # the same sweeps again come from the cache
    again = _start(["--sweeps", "spring,damper,actuator,friction", *uncertainty], out)
    text, err = again.communicate(timeout=120)
    assert again.returncode == 0, err
    assert "4 of 4 sweep runs from the cache" in text


# ---------------------------------------------------------------- 6. more faults

def test_a_folder_in_place_of_an_output_file_is_refused_before_any_simulation(tmp_path, capsys,
                                                                              no_simulation):
    out = tmp_path / "out"
    (out / "sweeps.json").mkdir(parents=True)
    assert run_main(cli.main, QUICK + ["--out", str(out)]) == 2
    assert "sweeps.json there is a folder" in one_error_line(capsys)


def test_a_cache_file_that_cannot_be_written_is_a_warning_not_a_failure(tmp_path, capsys):
    out = tmp_path / "out"
    assert cli.main(QUICK + ["--out", str(out)]) == 0
    path = _only_cache_file(out)
    path.unlink()
    path.mkdir()  # a folder where the cache file goes: it cannot be read or written
    capsys.readouterr()
    assert cli.main(QUICK + ["--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert f"warning: cache file {path} cannot be read" in err
    assert f"warning: cache file {path} cannot be written" in err
    assert sw.read_outputs(out)["sweeps"]["fig13a"]["cached"] == {"passive": False}


@pytest.mark.parametrize("kind", ["dev_zero", "fifo", "huge"])
def test_an_abc_file_that_is_not_a_regular_small_file_is_refused_at_once(kind, tmp_path, capsys,
                                                                         no_simulation):
    path = {"dev_zero": Path("/dev/zero"), "fifo": tmp_path / "fifo",
            "huge": tmp_path / "huge.json"}[kind]
    if kind == "fifo":
        os.mkfifo(path)
    elif kind == "huge":
        with open(path, "wb") as fh:
            fh.truncate(ABC_MAX_BYTES + 1)  # sparse: no disk used
    t0 = time.monotonic()
    assert run_main(cli.main, ["--abc", str(path), "--out", str(tmp_path / "o")]) == 2
    assert time.monotonic() - t0 < 10.0
    assert f"--abc {path}" in one_error_line(capsys)
