"""model.simulate (``python -m model.simulate``): the files written, every bad input
refused in one line naming the option or file before anything is simulated, the
output folder checked, locked and written as a result set with a manifest last."""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from scipy.io import loadmat

from model.simulate import main
from tests.cli import run_in_process

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def run(capsys):
    """``run(*args)``: ``python -m model.simulate ARGS`` in this process (exit code, streams)."""
    return lambda *args: run_in_process(main, args, capsys)


def test_writes_result_files(tmp_path, capsys):
    out = tmp_path / "sim"
    assert main(["--plant", "both", "--duration", "1.0", "--out", str(out), "--plot"]) == 0
    data = json.loads((out / "result.json").read_text())
    assert set(data["results"]) == {"passive", "active"}
    m = data["results"]["passive"]["metrics"]["z_s1"]
    assert m["peak"] > 0.01 and m["ise"] > 0
    assert data["versions"]["casadi"]
    header = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert header[0] == "t" and "passive_z_s1" in header and "active_F1" in header
    mat = loadmat(out / "timeseries.mat")
    assert mat["passive_z_s1"].shape[0] == len((out / "timeseries.csv").read_text().splitlines()) - 1
    # the road beside the responses, and the unit of every variable (SI: P_L in Pa)
    assert np.array_equal(mat["road_t"].ravel(), mat["t"].ravel())
    assert mat["road_u_r1"].shape == mat["t"].shape and np.max(np.abs(mat["road_u_r1"])) > 0.005
    units = {k: str(mat["units"][k][0, 0][0]) for k in mat["units"].dtype.names}
    assert set(units) >= {k for k in mat if not k.startswith("__") and k != "units"}
    assert (units["t"], units["passive_z_s1"], units["active_F1"], units["road_du_r2"]) == (
        "s", "m", "N", "m/s")
    assert units["active_P_L1"] == "Pa" and units["passive_acc_roll"] == "rad/s^2"
    assert (out / "responses.png").stat().st_size > 10_000
    assert "z_s1" in capsys.readouterr().out


def test_random_road_with_torque(tmp_path):
    out = tmp_path / "r"
    assert main(["--plant", "passive", "--road", "random", "--iso-class", "D", "--speed", "15",
                 "--duration", "1", "--tx", "2000", "--out", str(out)]) == 0
    data = json.loads((out / "result.json").read_text())
    assert data["road"]["settings"]["iso_class"] == "D"
    assert data["results"]["passive"]["metrics"]["roll"]["peak"] > 0


@pytest.mark.parametrize("args,message", [
    (["--set", "k_s9=1"], "unknown parameter 'k_s9'; valid names are"),
    (["--set", "M_s=-3"], "sprung mass M_s must be positive, got -3.0 kg"),
    (["--amplitude", "nan"], "--amplitude: 'nan' is not a finite number (expected a finite number)"),
    (["--iso-class", "Z", "--road", "random"], "class"),
    (["--duration", "-1"], "--duration: '-1' is not a positive finite number"),
    (["--frequency", "1e6"], "error: --frequency 1e+06 Hz is above 100 Hz, the most a time step "
                             "of 0.001 s represents (0.2 of its Nyquist limit 1/(2 h) = 500 Hz"),
    (["--road", "sine", "--frequency", "30", "--dt", "0.01"],
     "--frequency 30 Hz is above 10 Hz, the most a time step of 0.01 s represents"),
    (["--frequency", "1e-300", "--duration", "0.01"],
     "error: --frequency 1e-300 Hz is below 1e-06 Hz (a period longer than 1e+06 s)"),
])
def test_bad_input_is_one_clear_line(run, tmp_path, args, message):
    res = run(*args, "--out", str(tmp_path / "never-written"))
    assert res.returncode == 2
    assert message in res.stderr
    assert "Traceback" not in res.stderr


def test_unknown_road_and_option(run):
    res = run("--road", "cobbles")
    assert res.returncode == 2 and "invalid choice: 'cobbles'" in res.stderr
    res = run("--bogus")
    assert res.returncode == 2 and "unrecognized arguments: --bogus" in res.stderr


def test_help_lists_parameter_names(run):
    res = run("--help")
    assert res.returncode == 0 and "k_s1" in res.stdout and "--iso-class" in res.stdout


def test_experiment_road_defaults_come_from_the_library():
    """The command's road defaults are the generators' and the integrator's, not retyped."""
    from model.experiment import default_amplitude, default_frequency, experiment_road
    from model.integrator import DEFAULT_STEP
    from model.roads.profiles import TRAINING_FREQUENCY, TRAINING_PERIODS, aligned_step
    assert default_frequency("square") == TRAINING_FREQUENCY
    assert default_frequency("sine") == 0.1 and default_frequency("bump") is None
    assert default_amplitude("bump") == 0.05 and default_amplitude("square") == 0.01
    road = experiment_road("square")
    assert road.dt == pytest.approx(aligned_step(TRAINING_FREQUENCY, DEFAULT_STEP), rel=1e-12)
    assert road.duration == pytest.approx(TRAINING_PERIODS / TRAINING_FREQUENCY, abs=road.dt)
    # a whole number of steps per half period: every switch falls on a grid point
    half = 0.5 / TRAINING_FREQUENCY
    assert half / road.dt == pytest.approx(round(half / road.dt), abs=1e-9)
    assert experiment_road("bump").dt == DEFAULT_STEP
    with pytest.raises(ValueError, match="^frequency must be positive"):
        experiment_road("sine", frequency=-1.0)


@pytest.mark.parametrize("args,message", [
    (["--plant", "active", "--controller", "pd", "--gains", "nan", "1"],
     "--gains: 'nan' is not a non-negative finite number (expected a finite number >= 0)"),
    (["--plant", "active", "--controller", "pd", "--gains", "1", "inf"],
     "--gains: 'inf' is not a non-negative finite number"),
    (["--plant", "active", "--controller", "pd", "--gains", "-1e6", "1"],
     "--gains: '-1e6' is not a non-negative finite number"),
    (["--seed", "-1", "--road", "random"], "--seed: '-1' is below 0 (expected an integer >= 0)"),
    (["--duration", "nan"], "--duration: 'nan' is not a positive finite number"),
    (["--dt", "0"], "--dt: '0' is not a positive finite number (expected a finite number > 0)"),
    (["--dt", "-1e-3"], "--dt: '-1e-3' is not a positive finite number"),
    (["--frequency", "inf"], "--frequency: 'inf' is not a positive finite number"),
    (["--speed", "-5", "--road", "random"], "--speed: '-5' is not a positive finite number"),
    (["--tx", "nan"], "--tx: 'nan' is not a finite number"),
    (["--ty", "-inf"], "--ty: '-inf' is not a finite number"),
    (["--amplitude", "1e999"], "--amplitude: '1e999' is not a finite number"),
    (["--iso-class", "Z"], "--iso-class: 'Z' is not an ISO 8608 class (expected one of the letters A..H"),
    (["--frequency", "1e-300"], "--frequency 1e-300 Hz is below 1e-06 Hz"),
    (["--set", "mu=nan"], "must be finite"),
    (["--set", "k_s1=inf"], "must be finite"),
    (["--set", "spring_factor=-1"], "spring_factor must be positive"),
    (["--set", "=1"], "--set expects NAME=VALUE"),
    (["--set", "k_s1=abc"], "--set k_s1: 'abc' is not a number"),
])
def test_bad_numbers_are_refused_naming_the_option(run, tmp_path, args, message):
    res = run(*args, "--out", str(tmp_path / "o"))
    assert res.returncode == 2, res.stderr
    assert message in res.stderr
    assert "Traceback" not in res.stderr and "np.float64" not in res.stderr
    assert not (tmp_path / "o" / "result.json").exists()


def _assert_refused_before_simulating(res, message):
    assert res.returncode == 2, res.stderr
    assert message in res.stderr, res.stderr
    assert len(res.stderr.strip().splitlines()) == 1 and "Traceback" not in res.stderr
    assert res.stdout == ""  # nothing was simulated


@pytest.mark.parametrize("kind", ["file", "under-file", "proc"])
def test_bad_out_refused_before_simulating(run, tmp_path, kind):
    afile = tmp_path / "afile"
    afile.write_text("x")
    out, message = {"file": (afile, "is a file, not a folder"),
                    "under-file": (afile / "sub", "which is a file"),
                    "proc": (Path("/proc/nope/out"), "cannot be created")}[kind]
    res = run("--plant", "passive", "--out", str(out))
    _assert_refused_before_simulating(res, f"error: --out {out}")
    assert message in res.stderr


def test_empty_out_is_refused_not_the_current_folder(run, tmp_path):
    res = run("--plant", "passive", "--out", "")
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


@pytest.mark.parametrize("kind,message", [
    ("folder", "is a folder, not a file"),
    ("zero", "is not a regular file (a device)"),
    ("latin1", "is not UTF-8 text"),
    ("corrupt", "is not valid TOML"),
    ("unknown", "unknown parameter 'k_s9'"),
    ("string", "k_s1 must be a number"),
])
def test_bad_config_file_is_one_line_naming_it(run, tmp_path, kind, message):
    path = {"folder": tmp_path, "zero": Path("/dev/zero")}.get(kind, tmp_path / "p.toml")
    content = {"latin1": b"k_s1 = 1 # \xe9\n", "corrupt": b"k_s1 = [\n", "unknown": b"k_s9 = 1\n",
               "string": b'k_s1 = "x"\n'}.get(kind)
    if content is not None:
        path.write_bytes(content)
    res = run("--plant", "passive", "--config", str(path), "--out", str(tmp_path / "o"))
    _assert_refused_before_simulating(res, f"error: config file {path}")
    assert message in res.stderr


def test_empty_config_is_refused_not_ignored(run, tmp_path):
    res = run("--plant", "passive", "--config", "", "--out", str(tmp_path / "o"))
    _assert_refused_before_simulating(res, "error: --config must not be empty")


@pytest.mark.parametrize("args", [["--duration", "1e9"], ["--dt", "1e-12"],
                                  ["--duration", "1e300", "--dt", "1e-300"]])
def test_huge_runs_refused_before_allocating(run, tmp_path, args):
    t0 = time.perf_counter()
    res = run("--plant", "both", *args, "--out", str(tmp_path / "o"))
    assert time.perf_counter() - t0 < 30
    _assert_refused_before_simulating(res, "error: ")
    assert "needs about" in res.stderr or "too many steps" in res.stderr


@pytest.mark.slow
def test_python_m_model_simulate_warns_once_in_one_line(tmp_path):
    """Smoke test of the entry point: with a failing compiler, one ``warning:`` line."""
    env = dict(os.environ, PYTHONPATH=str(ROOT), ABCF_CACHE_DIR=str(tmp_path / "c"), CC="false")
    res = subprocess.run([sys.executable, "-m", "model.simulate", "--plant", "passive",
                          "--duration", "0.5", "--out", str(tmp_path / "o")], cwd=ROOT,
                         capture_output=True, text=True, timeout=300, env=env)
    assert res.returncode == 0, res.stderr
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("warning: compiling generated code failed")
    assert (tmp_path / "o" / "result.json").is_file()


@pytest.mark.parametrize("argv,line", [
    (["--duration", "nan"], "error: --duration: 'nan' is not a positive finite number "
                            "(expected a finite number > 0)"),
    (["--plant", "nosuch"], "error: --plant: invalid choice: 'nosuch' "
                            "(expected one of passive, active, both)"),
    (["--seed", "1.5"], "error: --seed: '1.5' is not an integer (expected an integer >= 0)"),
    (["--dt"], "error: --dt: no value given (expected one value)"),
    (["--tx", "1", "--nosuch"], "error: unrecognized arguments: --nosuch "
                                "(see python -m model.simulate --help)"),
])
def test_option_errors_are_one_line_without_usage(capsys, argv, line):
    from tests.cli import option_error
    assert option_error(main, argv, capsys) == line


@pytest.mark.parametrize("argv,line", [
    (["nosuch"], "error: SUBJECT: invalid choice: 'nosuch' (expected one of roads, comfort, "
                 "plant)"),
    ([], "error: SUBJECT: not given (required) (see python -m model.verification --help)"),
    (["plant", "--part", "nosuch"], "error: --part: invalid choice: 'nosuch' (expected one of "),
    (["roads", "--out"], "error: --out: no value given (expected one value)"),
    (["roads", "--out", ""], "error: --out is empty: give a folder"),
    (["comfort", "--out", ""], "error: --out is empty: give a folder"),
])
def test_verification_option_errors_are_one_line(capsys, argv, line):
    from model.verification.cli import main as verification
    from tests.cli import option_error
    assert option_error(verification, argv, capsys).startswith(line)
