"""``python -m analysis.sweeps`` (analysis.sweeps.cli): the files written; every bad
option, folder, ABCF file or config refused in one line before any simulation; a
locked output folder refused; a signal stops the run in one line and the cache
resumes it."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
import tracemalloc
from pathlib import Path

import pytest

from analysis import sweeps as sw
from analysis.options import ABC_MAX_BYTES
from analysis.sweeps import cli
from analysis.sweeps import ContenderSpec, SweepSettings
from model.workbench.cli import run_main
from model.workbench.outputs import FolderLock
from tests.cli import one_error_line

ROOT = Path(__file__).resolve().parents[3]


def test_cli_errors_are_one_line_and_exit_2(capsys):
    for argv, text in ((["--sweeps", "fig13e"], "unknown sweep 'fig13e'"),
                       (["--sweeps", "fig13a", "--amplitudes", "0.1", "0.1"], "empty range"),
                       (["--abc", "/nonexistent/abc_result.json"], "does not exist")):
        assert run_main(cli.main, argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("error: ") and text in err[0], err


def test_cli_writes_json_csv_pdf(tmp_path, capsys):
    out = tmp_path / "out"
    assert cli.main(["--quick", "--sweeps", "fig13a,friction", "--contenders", "passive",
                    "--duration", "2", "--out", str(out), "--quiet"]) == 0
    assert "Table 3" not in capsys.readouterr().err  # no ABCF, no note
    data = json.loads((out / "sweeps.json").read_text())
    assert set(data["sweeps"]) == {"fig13a", "friction"}
    assert data["sweeps"]["fig13a"]["values"] == pytest.approx([0.01, 0.055, 0.1])
    assert data["settings"]["duration"] == 2.0 and data["point5"] == "seat"
    assert data["command"].startswith("python -m analysis.sweeps --quick")
    assert (out / "sweeps.pdf").read_bytes()[:4] == b"%PDF"
    assert len((out / "sweeps.csv").read_text().splitlines()) == 1 + 3 + 3
    assert list((out / "cache").glob("*.json"))


def test_parser_defaults_come_from_the_settings():
    d = SweepSettings()
    args = cli.build_parser().parse_args([])
    assert (args.points, args.uncertainty_points, args.monte_carlo, args.duration) == \
        (d.points, d.uncertainty_points, d.monte_carlo, d.duration)
    assert tuple(args.amplitudes) == d.amplitude_range and tuple(args.mu) == d.mu_range
    assert cli.settings_from_args(args, []) == d
    argv = ["--quick", "--points", "5"]
    q = cli.settings_from_args(cli.build_parser().parse_args(argv), argv)
    assert q == SweepSettings.quick(points=5)


@pytest.mark.slow
def test_python_dash_m_runs_the_package():
    """``python -m analysis.sweeps --help`` is the package's __main__."""
    run = subprocess.run([sys.executable, "-m", "analysis.sweeps", "--help"], cwd=ROOT,
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith("usage: python -m analysis.sweeps")
    assert "--scheduler ADDRESS" in run.stdout and "vehicle parameters:" in run.stdout


def test_kernel_option_gives_the_same_sweep_to_the_bit(tmp_path):
    """``--kernel scalar`` and ``--kernel auto`` (SIMD where the CPU has it) agree exactly."""
    import json

    from analysis.sweeps.cli import main
    base = ["--quick", "--sweeps", "fig13a", "--contenders", "passive,abcf", "--quiet",
            "--no-cache"]
    out = {}
    for kernel in ("scalar", "auto"):
        assert main(base + ["--kernel", kernel, "--out", str(tmp_path / kernel)]) == 0
        out[kernel] = json.loads((tmp_path / kernel / "sweeps.json").read_text())["sweeps"]
    assert out["scalar"]["fig13a"]["J"] == out["auto"]["fig13a"]["J"]


QUICK = ["--quick", "--sweeps", "fig13a", "--contenders", "passive", "--duration", "1",
         "--quiet"]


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


def test_a_folder_in_place_of_an_output_file_is_refused_before_any_simulation(tmp_path, capsys,
                                                                              no_simulation):
    out = tmp_path / "out"
    (out / "sweeps.json").mkdir(parents=True)
    assert run_main(cli.main, QUICK + ["--out", str(out)]) == 2
    assert "sweeps.json there is a folder" in one_error_line(capsys)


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
    (["--workers", "0"], "--workers: '0' is below 1 (expected an integer >= 1)"),
    (["--scheduler-timeout", "0"], "--scheduler-timeout must be positive"),
    (["--scheduler-timeout", "nan"], "--scheduler-timeout must be finite"),
    (["--points", "nan"], "--points: 'nan' is not an integer (expected an integer"),
    (["--points", "1e3"], "--points: '1e3' is not an integer"),
    (["--distribution", "cauchy"], "--distribution: invalid choice: 'cauchy' (expected one of uniform, normal)"),
    (["--torques", "1"], "--torques: wrong number of values (expected 2 values)"),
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
                                            "stats": [1, 2]}).encode(),
             "lqr.json": json.dumps({"controller": "lqr", "lqr_weights": {},
                                     "force_bound_N": 500.0}).encode(),
             "out_of_bounds.json": json.dumps({"centres_table3_layout": [[1e9] * 5] * 7,
                                               "settings": {"bounds": [-500, 500]}}).encode()}
    for name, data in files.items():
        (tmp_path / name).write_bytes(data)
    return tmp_path


@pytest.mark.parametrize("name", ["truncated.json", "binary.json", "list.json",
                                  "closed_loop_int.json", "nan.json", "gain_nan.json",
                                  "stats_list.json", "lqr.json", "out_of_bounds.json"])
def test_a_corrupt_abc_file_is_one_line_naming_the_file(name, abc_files, capsys, no_simulation):
    path = abc_files / name
    assert run_main(cli.main, ["--abc", str(path), "--out", str(abc_files / "o")]) == 2
    line = one_error_line(capsys)
    assert str(path) in line
    assert {"nan.json": "centres contain NaN or inf",
            "lqr.json": "is a tuned LQR result",
            "out_of_bounds.json": "centre c1 of controller 1 is 1e+09 N, outside the tuning's "
                                  "bounds -500 .. 500 N"}.get(name, "") in line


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


@pytest.mark.slow
@pytest.mark.parametrize("sig, code, name", [(signal.SIGTERM, 143, "SIGTERM"),
                                             (signal.SIGINT, 130, "SIGINT"),
                                             (signal.SIGKILL, -9, None)])
def test_a_signal_stops_the_sweep_with_one_line_and_the_cache_resumes(sig, code, name,
                                                                      tmp_path, capsys):
    """The signal is sent once the four short sweeps are in the cache, while the long
    Monte Carlo sweep runs; the same command then takes the four from the cache."""
    out = tmp_path / "out"
    uncertainty = ["--contenders", "passive", "--uncertainty-points", "3"]
    long = ["--sweeps", "spring,damper,actuator,friction,montecarlo", "--monte-carlo", "20000",
            *uncertainty]
    proc = _start(long, out)
    try:
        _wait_for_files(out / "cache", 4, proc)  # the four short sweeps are done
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
    capsys.readouterr()
    assert cli.main(["--sweeps", "spring,damper,actuator,friction", *uncertainty,
                    "--out", str(out), "--quiet"]) == 0
    assert "4 of 4 sweep runs from the cache" in capsys.readouterr().out
