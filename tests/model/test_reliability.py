"""Reliability of the model layer (issue 8): faults answered by one clear line,
a checked compile cache, a virtual-machine fallback, checked and locked output
folders, a memory estimate, capped and named input files (docs/model.md,
Reliability)."""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
needs_gcc = pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc")


def _env(cache: Path | str, **extra: str) -> dict[str, str]:
    env = dict(os.environ, PYTHONPATH=str(ROOT), ABCF_CACHE_DIR=str(cache))
    env.pop("CC", None)
    env.update(extra)
    return env


def run_cli(*args: str, cache: Path | str, timeout: float = 300, **env: str):
    return subprocess.run([sys.executable, "-m", "model.simulate", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=timeout, env=_env(cache, **env))


# A small compiled function, evaluated and compared with the virtual machine;
# prints "ok <compiled?>" (runs in a subprocess: a damaged library loaded by
# the old code crashes the process with a bus error).
_PROBE = textwrap.dedent("""
    import casadi as ca, numpy as np, sys
    from model.compute.compiled import compile_function, CompileOptions
    x = ca.SX.sym("x", 3)
    f = ca.Function(sys.argv[1], [x], [ca.sin(x) * 2 + x ** 2])
    g = compile_function(f)
    v = np.array([0.1, 0.2, 0.3])
    assert np.allclose(np.asarray(g(v)).ravel(), np.asarray(f(v)).ravel())
    print("ok", g is not f)
""")


def probe(cache: Path | str, name: str = "relprobe", **env: str):
    return subprocess.run([sys.executable, "-c", _PROBE, name], cwd=ROOT, capture_output=True,
                          text=True, timeout=300, env=_env(cache, **env))


def _one_warning(res) -> None:
    assert res.returncode == 0, res.stderr
    assert "Traceback" not in res.stderr
    assert res.stderr.count("CompilerWarning") == 1, res.stderr


# ---------------------------------------------------------------- compile cache (item 7)

@needs_gcc
@pytest.mark.parametrize("damage", ["truncate", "empty", "swap", "no-record"])
def test_damaged_cached_library_is_rebuilt(tmp_path, damage):
    res = probe(tmp_path)
    assert res.stdout.split() == ["ok", "True"], res.stderr
    libs = sorted(tmp_path.glob("relprobe_*.so"))
    assert len(libs) == 1
    lib = libs[0]
    assert (tmp_path / (lib.name + ".sha256.json")).is_file()
    good = lib.read_bytes()
    if damage == "truncate":
        os.truncate(lib, 1000)
    elif damage == "empty":
        lib.write_bytes(b"")
    elif damage == "swap":  # another valid library under this name
        assert probe(tmp_path, "relother").returncode == 0
        shutil.copy(next(tmp_path.glob("relother_*.so")), lib)
    else:
        (tmp_path / (lib.name + ".sha256.json")).unlink()
    res = probe(tmp_path)
    _one_warning(res)
    assert "rebuilding" in res.stderr
    assert res.stdout.split() == ["ok", "True"]
    assert lib.read_bytes() == good
    res = probe(tmp_path)  # sound again: loaded without a word
    assert res.returncode == 0 and "Warning" not in res.stderr


@needs_gcc
def test_library_problem_reports_size_and_digest(tmp_path):
    from model.compute.compiled import library_problem
    assert probe(tmp_path).returncode == 0
    lib = next(tmp_path.glob("relprobe_*.so"))
    assert library_problem(lib) is None
    data = bytearray(lib.read_bytes())
    data[-1] ^= 0xFF
    lib.write_bytes(bytes(data))
    assert "SHA-256" in library_problem(lib)
    os.truncate(lib, 1000)
    assert "1000 bytes" in library_problem(lib)


def test_stale_build_folders_are_cleaned_fresh_ones_kept(tmp_path):
    from model.compute.compiled import STALE_BUILD_AGE_S, clean_stale_builds
    old, fresh = tmp_path / "tmpold123", tmp_path / "tmpnew456"
    for d in (old, fresh):
        d.mkdir()
        (d / "x.c").write_text("int x;")
    past = time.time() - STALE_BUILD_AGE_S - 60
    os.utime(old, (past, past))
    keep = tmp_path / "veh_x.so"
    keep.write_bytes(b"lib")
    os.utime(keep, (past, past))
    assert clean_stale_builds(tmp_path) == [old]
    assert not old.exists() and fresh.is_dir() and keep.is_file()


@needs_gcc
def test_killed_build_leftovers_removed_by_next_build(tmp_path):
    from model.compute.compiled import STALE_BUILD_AGE_S
    left = tmp_path / "tmpkilled"
    left.mkdir()
    (left / "relprobe.c").write_text("/* half */")
    past = time.time() - STALE_BUILD_AGE_S - 1
    os.utime(left, (past, past))
    assert probe(tmp_path).returncode == 0
    assert not left.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith("tmp")]


# ---------------------------------------------------------------- VM fallback (item 8)

def test_failing_compiler_falls_back_with_one_warning(tmp_path):
    bindir = tmp_path / "bin"
    bindir.mkdir()
    gcc = bindir / "gcc"
    gcc.write_text("#!/bin/sh\necho 'gcc: fatal error: broken' >&2\nexit 1\n")
    gcc.chmod(0o755)
    res = probe(tmp_path / "cache", PATH=f"{bindir}:{os.environ['PATH']}")
    _one_warning(res)
    assert "virtual machine" in res.stderr and "broken" in res.stderr
    assert res.stdout.split() == ["ok", "False"]


def test_cc_false_falls_back_with_one_warning(tmp_path):
    res = probe(tmp_path, CC="false")
    _one_warning(res)
    assert "'false' failed" in res.stderr and res.stdout.split() == ["ok", "False"]


@pytest.mark.parametrize("where", ["file", "/sys/x", "/proc/nope"])
def test_unusable_cache_folder_falls_back_with_one_warning(tmp_path, where):
    cache = where
    if where == "file":
        cache = tmp_path / "afile"
        cache.write_text("not a folder")
    res = probe(cache)
    _one_warning(res)
    assert "compile cache" in res.stderr and "unusable" in res.stderr
    assert res.stdout.split() == ["ok", "False"]


def test_fallback_false_keeps_the_compiler_error(tmp_path):
    import casadi as ca
    from model.compute.compiled import CompileOptions, compile_function
    x = ca.SX.sym("x")
    f = ca.Function("relstrict", [x], [2 * x])
    with pytest.raises(RuntimeError, match="compiling generated code failed"):
        compile_function(f, CompileOptions(compiler="false", cache=tmp_path, fallback=False))


def test_simulate_cli_warns_once_in_one_line(tmp_path):
    res = run_cli("--plant", "passive", "--duration", "0.5", "--out", str(tmp_path / "o"),
                  cache=tmp_path / "c", CC="false")
    assert res.returncode == 0, res.stderr
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("warning: compiling generated code failed")


# ---------------------------------------------------------------- options of model.simulate

@pytest.mark.parametrize("args,message", [
    (["--plant", "active", "--controller", "pd", "--gains", "nan", "1"],
     "argument --gains: must be a finite number"),
    (["--plant", "active", "--controller", "pd", "--gains", "1", "inf"],
     "argument --gains: must be a finite number"),
    (["--plant", "active", "--controller", "pd", "--gains", "-1e6", "1"],
     "argument --gains: must be non-negative, got '-1e6'"),
    (["--seed", "-1", "--road", "random"], "argument --seed: must be an integer >= 0"),
    (["--duration", "nan"], "argument --duration: must be a finite number"),
    (["--dt", "0"], "argument --dt: must be positive"),
    (["--dt", "-1e-3"], "argument --dt: must be positive"),
    (["--frequency", "inf"], "argument --frequency: must be a finite number"),
    (["--speed", "-5", "--road", "random"], "argument --speed: must be positive"),
    (["--tx", "nan"], "argument --tx: must be a finite number"),
    (["--ty", "-inf"], "argument --ty: must be a finite number"),
    (["--amplitude", "1e999"], "argument --amplitude: must be a finite number"),
    (["--iso-class", "Z"], "argument --iso-class: ISO 8608 class must be one of"),
    (["--frequency", "1e-300"], "above the limit of"),
    (["--set", "mu=nan"], "must be finite"),
    (["--set", "k_s1=inf"], "must be finite"),
    (["--set", "spring_factor=-1"], "spring_factor must be positive"),
    (["--set", "=1"], "--set expects NAME=VALUE"),
    (["--set", "k_s1=abc"], "--set k_s1: 'abc' is not a number"),
])
def test_bad_numbers_are_refused_naming_the_option(tmp_path, args, message):
    res = run_cli(*args, "--out", str(tmp_path / "o"), cache=tmp_path / "c")
    assert res.returncode == 2, res.stderr
    assert message in res.stderr
    assert "Traceback" not in res.stderr and "np.float64" not in res.stderr
    assert not (tmp_path / "o" / "result.json").exists()


def test_gains_checked_by_the_library(tmp_path):
    from model.experiment import experiment_road, run_plants
    from model.parameters import Parameters
    road = experiment_road("square", duration=0.1)
    with pytest.raises(ValueError, match="--gains KP must be finite"):
        run_plants(road, Parameters(), ("active",), controller="pd", gains=(float("nan"), 1.0))
    with pytest.raises(ValueError, match="--gains KD must be non-negative"):
        run_plants(road, Parameters(), ("active",), controller="pd", gains=(1.0, -1.0))


def test_simulator_refuses_non_finite_controller_parameters(closed_loop_sim):
    from model.roads.profiles import square_road, time_grid
    road = square_road(time_grid(0.1, 1e-3))
    with pytest.raises(ValueError, match=r"theta\[0\] must be finite, got nan"):
        closed_loop_sim.run(road, theta=[float("nan"), 1.0])


# ---------------------------------------------------------------- output folder (item 10)

def _assert_refused_before_simulating(res, message):
    assert res.returncode == 2, res.stderr
    assert message in res.stderr, res.stderr
    assert len(res.stderr.strip().splitlines()) == 1 and "Traceback" not in res.stderr
    assert res.stdout == ""  # nothing was simulated


@pytest.mark.parametrize("kind", ["file", "under-file", "proc"])
def test_bad_out_refused_before_simulating(tmp_path, kind):
    afile = tmp_path / "afile"
    afile.write_text("x")
    out, message = {"file": (afile, "is a file, not a folder"),
                    "under-file": (afile / "sub", "which is a file"),
                    "proc": (Path("/proc/nope/out"), "cannot be created")}[kind]
    res = run_cli("--plant", "passive", "--out", str(out), cache=tmp_path / "c")
    _assert_refused_before_simulating(res, f"error: --out {out}")
    assert message in res.stderr


def test_empty_out_is_refused_not_the_current_folder(tmp_path):
    res = run_cli("--plant", "passive", "--out", "", cache=tmp_path / "c")
    _assert_refused_before_simulating(res, "error: --out is empty")
    assert not (ROOT / "result.json").exists()


def test_out_in_use_by_another_run_is_refused(tmp_path):
    from model.workbench.outputs import FolderLock
    from model.simulate import main
    with FolderLock(tmp_path / "o"):
        with pytest.raises(ValueError, match="is in use by another run"):
            main(["--plant", "passive", "--duration", "0.2", "--out", str(tmp_path / "o")])
    assert not (tmp_path / "o" / "result.json").exists()


def test_result_set_written_with_manifest_last(tmp_path):
    from model.experiment import MANIFEST
    from model.workbench.outputs import verify_file_set
    from model.simulate import main
    out = tmp_path / "o"
    assert main(["--plant", "passive", "--duration", "0.5", "--out", str(out), "--plot"]) == 0
    doc = verify_file_set(out, MANIFEST)
    assert set(doc["files"]) == {"result.json", "timeseries.csv", "timeseries.mat",
                                 "responses.png"}
    assert doc["command"].startswith("python -m model.simulate")
    # a file of another run in the folder is detected
    (out / "timeseries.csv").write_text("t,z\n0,0\n")
    with pytest.raises(ValueError, match="timeseries.csv does not belong"):
        verify_file_set(out, MANIFEST)


def test_result_files_unchanged_for_good_input(tmp_path):
    """The same bytes as the individual writers produce (good input unchanged)."""
    from model.workbench.files import write_csv, write_json
    from model.simulate import main
    out = tmp_path / "o"
    assert main(["--plant", "passive", "--duration", "0.3", "--out", str(out)]) == 0
    data = json.loads((out / "result.json").read_text())
    write_json(tmp_path / "again.json", data)
    assert (tmp_path / "again.json").read_bytes() == (out / "result.json").read_bytes()
    rows = np.loadtxt(out / "timeseries.csv", delimiter=",", skiprows=1)
    header = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    write_csv(tmp_path / "again.csv", dict(zip(header, rows.T)))
    assert (tmp_path / "again.csv").read_bytes() == (out / "timeseries.csv").read_bytes()


# ---------------------------------------------------------------- config files

@pytest.mark.parametrize("kind,message", [
    ("folder", "is a folder, not a file"),
    ("zero", "larger than 1024 KiB"),
    ("latin1", "is not UTF-8 text"),
    ("corrupt", "is not valid TOML"),
    ("unknown", "unknown parameter 'k_s9'"),
    ("string", "k_s1 must be a number"),
])
def test_bad_config_file_is_one_line_naming_it(tmp_path, kind, message):
    path = {"folder": tmp_path, "zero": Path("/dev/zero")}.get(kind, tmp_path / "p.toml")
    content = {"latin1": b"k_s1 = 1 # \xe9\n", "corrupt": b"k_s1 = [\n", "unknown": b"k_s9 = 1\n",
               "string": b'k_s1 = "x"\n'}.get(kind)
    if content is not None:
        path.write_bytes(content)
    res = run_cli("--plant", "passive", "--config", str(path), "--out", str(tmp_path / "o"),
                  cache=tmp_path / "c", timeout=60)
    _assert_refused_before_simulating(res, f"error: config file {path}")
    assert message in res.stderr


def test_config_with_byte_order_mark_is_read(tmp_path):
    from model.parameters import load_toml
    path = tmp_path / "p.toml"
    path.write_bytes("\ufeffk_s1 = 21000\n".encode())
    assert load_toml(path) == {"k_s1": 21000.0}


def test_config_read_is_capped(tmp_path):
    from model.parameters import MAX_CONFIG_BYTES, read_text_file
    path = tmp_path / "big.toml"
    path.write_bytes(b"#" * (MAX_CONFIG_BYTES + 1))
    with pytest.raises(ValueError, match="larger than"):
        read_text_file(path, "config file")
    path.write_bytes(b"#" * MAX_CONFIG_BYTES)
    assert len(read_text_file(path, "config file")) == MAX_CONFIG_BYTES


# ---------------------------------------------------------------- memory (item 12)

@pytest.mark.parametrize("args", [["--duration", "1e9"], ["--dt", "1e-12"],
                                  ["--duration", "1e300", "--dt", "1e-300"]])
def test_huge_runs_refused_before_allocating(tmp_path, args):
    t0 = time.perf_counter()
    res = run_cli("--plant", "both", *args, "--out", str(tmp_path / "o"), cache=tmp_path / "c",
                  timeout=60)
    assert time.perf_counter() - t0 < 30
    _assert_refused_before_simulating(res, "error: ")
    assert "needs about" in res.stderr or "too many steps" in res.stderr


def test_memory_estimate_says_how_much(monkeypatch):
    from model.workbench.memory import (MEMORY_LIMIT_ENV, check_memory, default_memory_limit,
                                        memory_limit)
    monkeypatch.delenv(MEMORY_LIMIT_ENV, raising=False)
    assert memory_limit() == default_memory_limit() > 2**28
    monkeypatch.setenv(MEMORY_LIMIT_ENV, "4")
    assert check_memory("x", 1000, 10) == 80_000
    with pytest.raises(ValueError, match=r"needs about 7.45 GiB \(100,000,000 samples x 10 "
                                         r"values x 8 bytes\), above the limit of 4 GiB"):
        check_memory("this run", 100_000_000, 10)
    monkeypatch.setenv(MEMORY_LIMIT_ENV, "16")
    assert memory_limit() == 16 * 2**30
    assert check_memory("this run", 100_000_000, 10) > 0
    monkeypatch.setenv(MEMORY_LIMIT_ENV, "-1")
    with pytest.raises(ValueError, match=MEMORY_LIMIT_ENV):
        memory_limit()


def test_experiment_memory_counts_every_plant(monkeypatch):
    from model.experiment import experiment_memory
    from model.workbench.memory import MEMORY_LIMIT_ENV
    one = experiment_memory(100_000, ("passive",))
    both = experiment_memory(100_000, ("passive", "active"))
    assert both > 2 * one > 0
    monkeypatch.setenv(MEMORY_LIMIT_ENV, str(1.5 * both / 2**30 / 100))
    with pytest.raises(ValueError, match="this run needs about"):
        experiment_memory(100 * 100_000, ("passive", "active"))


def test_simulator_checks_memory_before_allocating(monkeypatch, passive_sim):
    from model.workbench.memory import MEMORY_LIMIT_ENV
    from model.roads.profiles import square_road, time_grid
    road = square_road(time_grid(10.0, 1e-3))
    monkeypatch.setenv(MEMORY_LIMIT_ENV, "0.001")
    with pytest.raises(ValueError, match="this simulation needs about"):
        passive_sim.run(road)


# ---------------------------------------------------------------- road CSV files (item 13)

def test_road_csv_with_huge_header_field_names_the_file(tmp_path):
    from model.roads.profiles import load_road_csv
    path = tmp_path / "road.csv"
    path.write_text("t," + "z" * 140_000 + "\n0,0\n")
    with pytest.raises(ValueError, match=r"road CSV '.*road.csv' is not a readable CSV file"):
        load_road_csv(path)


def test_road_csv_with_byte_order_mark_is_read(tmp_path):
    from model.roads.profiles import load_road_csv, save_road_csv, square_road, time_grid
    road = square_road(time_grid(1.0, 1e-2))
    path = save_road_csv(road, tmp_path / "road.csv")
    bom = tmp_path / "bom.csv"
    bom.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())
    got = load_road_csv(bom)
    np.testing.assert_array_equal(got.height, road.height)
    # and without the comment lines (the BOM before the header itself)
    lines = path.read_text().splitlines()[2:]
    bom.write_bytes(b"\xef\xbb\xbf" + ("\n".join(lines) + "\n").encode())
    np.testing.assert_array_equal(load_road_csv(bom).t, road.t)


@pytest.mark.parametrize("kind,message", [
    ("latin1", "is not UTF-8 text"),
    ("folder", "is a folder, not a file"),
    ("empty", "expected 5 columns"),
])
def test_bad_road_csv_names_the_file(tmp_path, kind, message):
    from model.roads.profiles import load_road_csv
    path = tmp_path / "road.csv"
    if kind == "folder":
        path.mkdir()
    elif kind == "latin1":
        path.write_bytes(b"t,z1,z2,z3,z4\n0,0,0,0,0\n1,0,0,0,\xe9\n")
    else:
        path.write_bytes(b"")
    try:
        load_road_csv(path)
    except ValueError as exc:
        assert str(path) in str(exc) and message in str(exc)
    else:
        pytest.fail("accepted")


def test_time_grid_messages_show_plain_numbers():
    from model.roads.profile import check_time_grid
    with pytest.raises(ValueError) as info:
        check_time_grid(np.array([0.0, 0.2, 0.1]))
    assert "np.float64" not in str(info.value) and "0.2" in str(info.value)
    with pytest.raises(ValueError) as info:
        check_time_grid(np.array([0.0, 0.1, 0.3, 0.4]))
    assert "np.float64" not in str(info.value)


def test_range_messages_show_plain_numbers():
    from model.workbench.validation import require_range
    with pytest.raises(ValueError) as info:
        require_range("bounds", (np.float64(1.0), np.float64(2.0), np.float64(3.0)))
    assert "np.float64" not in str(info.value) and "(1.0, 2.0, 3.0)" in str(info.value)


# ---------------------------------------------------------------- shared CLI helpers

def test_parser_accepts_negative_numbers_in_scientific_notation():
    from model.workbench.cli import ArgumentParser
    p = ArgumentParser()
    p.add_argument("--bounds", type=float, nargs=2)
    p.add_argument("--x", type=float)
    args = p.parse_args(["--bounds", "-1e6", "1e6", "--x", "-2.5E-3"])
    assert args.bounds == [-1e6, 1e6] and args.x == -2.5e-3
    assert p.parse_args(["--x", "-inf"]).x == float("-inf")
    with pytest.raises(SystemExit):  # an option is still an option
        p.parse_args(["--bounds", "-1e6", "--x"])


def test_every_cli_using_the_shared_groups_gets_negative_numbers():
    from model.workbench.cli import add_output_argument
    from model.options import add_parameter_arguments
    for add in (add_parameter_arguments, lambda p: add_output_argument(p, "out")):
        p = argparse.ArgumentParser()
        p.add_argument("--bounds", type=float, nargs=2)
        add(p)
        assert p.parse_args(["--bounds", "-1e6", "-1e-3"]).bounds == [-1e6, -1e-3]


def test_run_main_os_and_memory_errors_are_one_line(capsys):
    from model.workbench.cli import run_main

    def directory(argv):
        raise IsADirectoryError(21, "Is a directory", "/tmp/x")

    def memory(argv):
        raise MemoryError()

    assert run_main(directory, []) == 2
    assert capsys.readouterr().err == "error: Is a directory: /tmp/x\n"
    assert run_main(memory, []) == 2
    assert capsys.readouterr().err.startswith("error: out of memory")


_SIGTERM_SCRIPT = textwrap.dedent("""
    import sys, time
    from model.workbench.cli import run_main
    def main(argv):
        try:
            print("ready", flush=True)
            time.sleep(60)
        except KeyboardInterrupt:
            print("checkpointed", flush=True)
            raise
        return 0
    raise SystemExit(run_main(main))
""")


def test_sigterm_is_an_interrupt_then_exit_143(tmp_path):
    proc = subprocess.Popen([sys.executable, "-c", _SIGTERM_SCRIPT], cwd=ROOT, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            env=_env(tmp_path))
    assert proc.stdout.readline().strip() == "ready"
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 143
    assert out.strip() == "checkpointed" and err == "terminated\n"


def test_run_main_restores_the_sigterm_handler():
    from model.workbench.signals import Terminated
    from model.workbench.cli import run_main
    before = signal.getsignal(signal.SIGTERM)
    assert run_main(lambda argv: 0, []) == 0
    assert signal.getsignal(signal.SIGTERM) == before
    assert issubclass(Terminated, KeyboardInterrupt)


@needs_gcc
def test_concurrent_builds_of_one_library_both_succeed(tmp_path):
    procs = [subprocess.Popen([sys.executable, "-c", _PROBE, "relconc"], cwd=ROOT, text=True,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=_env(tmp_path))
             for _ in range(2)]
    for p in procs:
        out, err = p.communicate(timeout=300)
        assert p.returncode == 0 and out.split() == ["ok", "True"], err
        assert "Warning" not in err
    from model.compute.compiled import library_problem
    lib = next(tmp_path.glob("relconc_*.so"))
    assert library_problem(lib) is None
    assert not [p for p in tmp_path.iterdir() if p.name.startswith("tmp")]


@needs_gcc
def test_two_builds_give_the_same_bytes(tmp_path):
    """Why concurrent builds are safe: record and library of either build agree."""
    for d in ("a", "b"):
        assert probe(tmp_path / d, "reldet").returncode == 0
    a, b = (next((tmp_path / d).glob("reldet_*.so")) for d in ("a", "b"))
    assert a.name == b.name and a.read_bytes() == b.read_bytes()


def test_a_config_that_is_a_pipe_is_refused_without_waiting(tmp_path):
    import os

    from model.parameters import load_toml
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    with pytest.raises(ValueError, match="is a pipe or a socket, not a file"):
        load_toml(fifo)  # open() would block until a writer came


def test_workers_zero_is_refused_when_parsed():
    import argparse

    from model.options import add_workers_argument
    p = argparse.ArgumentParser()
    add_workers_argument(p)
    assert p.parse_args(["--workers", "3"]).workers == 3
    with pytest.raises(SystemExit):
        p.parse_args(["--workers", "0"])
