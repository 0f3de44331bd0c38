"""The python -m model.simulate command: files written, clear errors."""

import json
import subprocess
import sys

import numpy as np
import pytest
from scipy.io import loadmat

from model.simulate import main


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "model.simulate", *args],
                          capture_output=True, text=True, timeout=300)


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
    (["--amplitude", "nan"], "argument --amplitude: must be a finite number"),
    (["--iso-class", "Z", "--road", "random"], "class"),
    (["--duration", "-1"], "argument --duration: must be positive"),
])
def test_bad_input_is_one_clear_line(args, message):
    res = run_cli(*args, "--out", "/tmp/never-written")
    assert res.returncode == 2
    assert message in res.stderr
    assert "Traceback" not in res.stderr


def test_unknown_road_and_option():
    res = run_cli("--road", "cobbles")
    assert res.returncode == 2 and "invalid choice: 'cobbles'" in res.stderr
    res = run_cli("--bogus")
    assert res.returncode == 2 and "unrecognized arguments: --bogus" in res.stderr


def test_help_lists_parameter_names():
    res = run_cli("--help")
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
    with pytest.raises(ValueError, match="--frequency must be positive"):
        experiment_road("sine", frequency=-1.0)
