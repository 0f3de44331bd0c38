"""tuning.abc (``python -m tuning.abc``): output files, PDF pages; every bad input,
output folder, checkpoint or resume refused in one line before any work; a run
without a finite cost keeps the folder's checkpoint; SIGINT, SIGTERM and kill -9
leave a checkpoint that resumes bit for bit."""

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from scipy.io import loadmat

from model.workbench.outputs import FolderLock
from tests.cli import run_in_process
from tuning.abc import main
from tuning.checkpoint import CHECKPOINT_NAME
from tuning.results import RESULT_NAME, read_result
from tuning.settings import TuningSettings

ROOT = Path(__file__).resolve().parents[2]
CLI_SMALL = ["--food-sources", "2", "--cycles", "2", "--horizon", "1.5", "--quiet", "--no-pdf"]


@pytest.fixture
def run(capsys):
    """``run(*args)``: ``python -m tuning.abc ARGS`` in this process (exit code, streams)."""
    return lambda *args: run_in_process(main, args, capsys)


def _lines(stderr):
    """The lines of stderr, without compiler-cache warnings (model.compute.compiled's ``warning:``)."""
    return [ln for ln in stderr.splitlines() if ln.strip() and not ln.startswith("warning:")]


def one_line_error(res, code=2):
    assert res.returncode == code, (res.returncode, res.stderr)
    assert "Traceback" not in res.stderr
    lines = _lines(res.stderr)
    assert len(lines) == 1, res.stderr
    return lines[0]


def test_small_run_writes_everything(tmp_path, capsys):
    out = tmp_path / "abc"
    assert main(["--food-sources", "3", "--cycles", "1", "--horizon", "1.5", "--seed", "4",
                 "--quiet", "--out", str(out)]) == 0
    data = json.loads((out / "abc_result.json").read_text())
    assert len(data["centres_table3_layout"]) == 7 and len(data["centres_table3_layout"][0]) == 5
    assert data["stats"]["closed_loop_simulations"] == 3 + 2 * 3
    assert set(data["improvement_over_passive"]["outputs"]) >= {"z_s1", "z_us5", "z_c"}
    assert "rest_offset" in data["improvement_over_passive"]
    assert data["seed"] == 4 and data["versions"]["casadi"]
    assert len(data["history_best_cost"]) == 2
    assert data["schema"] == "abcf-suspension/abc_result" and data["schema_version"] == 2 and data["controller"] == "abcf"
    assert data["command"].startswith("python -m tuning.abc --food-sources 3")
    assert set(data["wall_time_s"]) == {"build", "tuning_total", "total", "this_process",
                                        "processes"}
    assert data["status"] == "ok" and data["processes"] == 1
    assert (out / "abc_manifest.json").is_file() and (out / "checkpoint.json").is_file()
    pdf = (out / "abc_report.pdf").read_bytes()
    # summary, convergence, first/last cycle, vs passive, output sets, control surface
    assert len(re.findall(rb"/Type\s*/Page[^s]", pdf)) == 6
    assert loadmat(out / "abc_result.mat")["centres"].shape == (7, 5)
    assert (out / "centres.csv").read_text().startswith("centre,controller_1")
    printed = capsys.readouterr().out
    assert "Controller 1" in printed and "ISE red." in printed


@pytest.mark.parametrize("args,message", [
    (["--colony", "41"], "--colony must be an even number"),
    (["--colony", "40", "--food-sources", "10"], "means 20 food sources"),
    (["--bounds", "5", "1"], "--bounds: empty range 5 .. 1 N"),
    (["--food-sources", "1"], "--food-sources must be an integer in [2, 10000], got 1"),
    (["--cycles", "-1"], "--cycles must be an integer in [0, 10000], got -1"),
    (["--limit", "0"], "--limit must be positive"),
    (["--seed", "-1"], "--seed must be an integer >= 0, got -1"),
    (["--workers", "0"], "--workers: '0' is below 1 (expected an integer >= 1)"),
    (["--horizon", "-2"], "--horizon must be positive"),
    (["--set", "nope=1"], "unknown parameter 'nope'"),
    (["--gain-e", "0"], "gain_e must be positive"),
    (["--resume", "--out", "/tmp/definitely-no-checkpoint-here"], "no checkpoint"),
])
def test_bad_input_is_one_clear_line(run, args, message):
    res = run(*args, "--quiet")
    assert res.returncode == 2, res.stderr
    assert message in res.stderr and "Traceback" not in res.stderr


def test_help_defaults_come_from_the_settings():
    """The parser reads its defaults and choices from the dataclasses, not retyped values."""
    from model.controllers.abcf import ClosedLoopSettings
    from tuning.abc import build_parser
    from tuning.settings import TuningSettings

    args = build_parser().parse_args([])
    d, cl = TuningSettings(), ClosedLoopSettings()
    assert (args.cycles, args.seed, args.mode, args.update, args.onlooker, args.objective) == (
        d.cycles, d.seed, d.mode, d.update, d.onlooker, d.objective)
    assert tuple(args.bounds) == d.bounds and args.limit == d.limit
    assert (args.gain_e, args.gain_de, args.valve_gain, args.actuator) == (
        cl.gain_e, cl.gain_de, cl.valve_gain, cl.actuator)
    from dataclasses import replace

    from tuning.abc import settings_from_args
    # the main job: Table 3's structure (antisymmetric, left/right equal) unless --literal
    assert settings_from_args(args) == TuningSettings.main_job()
    assert TuningSettings.main_job() == replace(d, structure="antisymmetric", symmetric=True)
    assert settings_from_args(build_parser().parse_args(["--literal"])) == d \
        == TuningSettings.literal()
    assert settings_from_args(build_parser().parse_args(
        ["--structure", "free", "--no-symmetric"])) == d
    lqr = settings_from_args(build_parser().parse_args(["--controller", "lqr"]))
    assert (lqr.structure, lqr.symmetric) == ("free", False)


@pytest.mark.parametrize("argv, words", [
    (["--literal", "--symmetric"], "--literal means"),
    (["--literal", "--structure", "antisymmetric"], "--literal means"),
    (["--bounds", "-100", "500"], "needs bounds symmetric about 0"),
    (["--controller", "lqr", "--structure", "antisymmetric"], "structure is an ABCF setting"),
    (["--controller", "lqr", "--symmetric"], "symmetric are ABCF settings"),
])
def test_structure_options_that_contradict_are_refused(argv, words):
    from tuning.abc import build_parser, settings_from_args
    with pytest.raises(ValueError, match=words):
        settings_from_args(build_parser().parse_args(argv))


def test_unknown_mode_and_help(run):
    res = run("--mode", "swarm")
    assert res.returncode == 2 and "invalid choice: 'swarm'" in res.stderr
    res = run("--help")
    assert res.returncode == 0 and "--resume" in res.stdout and "--fix-c4" in res.stdout


@pytest.mark.slow
def test_python_m_tuning_abc_help():
    """Smoke test of the entry point."""
    res = subprocess.run([sys.executable, "-m", "tuning.abc", "--help"], capture_output=True,
                         text=True, timeout=120, cwd=ROOT,
                         env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert res.returncode == 0 and "--resume" in res.stdout


def test_resume_with_other_vehicle_parameters_is_refused_naming_them(run, tmp_path):
    out = tmp_path / "x"
    assert run(*CLI_SMALL, "--out", str(out)).returncode == 0
    line = one_line_error(run(*CLI_SMALL, "--out", str(out), "--resume",
                                  "--set", "k_s1=40000"))
    assert "--resume refused: k_s1 is 40000.0 here but 19960.0 in the checkpoint" in line
    assert str(out / CHECKPOINT_NAME) in line
    config = tmp_path / "p.toml"
    config.write_text("M_s = 1500.0\n")
    line = one_line_error(run(*CLI_SMALL, "--out", str(out), "--resume",
                                  "--config", str(config)))
    assert "M_s is 1500.0 here but" in line


def test_checkpoint_that_is_a_folder_cli(run, tmp_path):
    out = tmp_path / "run"
    (out / CHECKPOINT_NAME).mkdir(parents=True)
    line = one_line_error(run(*CLI_SMALL, "--out", str(out), "--resume"))
    assert f"checkpoint {out / CHECKPOINT_NAME} is a folder" in line
    (out / CHECKPOINT_NAME).rmdir()
    (out / CHECKPOINT_NAME).write_text("[]")
    line = one_line_error(run(*CLI_SMALL, "--out", str(out), "--resume"))
    assert "expected a JSON object, got list" in line and str(out) in line


def test_second_run_into_a_locked_folder_is_refused(run, tmp_path):
    out = tmp_path / "busy"
    with FolderLock(out):
        line = one_line_error(run(*CLI_SMALL, "--out", str(out)))
    assert "is in use by another run" in line and str(os.getpid()) in line
    assert not (out / RESULT_NAME).exists() and not (out / CHECKPOINT_NAME).exists()


def test_run_without_a_finite_cost_says_so_and_keeps_the_earlier_run(run, tmp_path):
    out = tmp_path / "x"
    assert run(*CLI_SMALL, "--out", str(out)).returncode == 0
    before = (out / CHECKPOINT_NAME).read_bytes()
    res = run(*CLI_SMALL, "--set", "sigma=1e16", "--out", str(out))
    line = one_line_error(res, code=3)
    assert "no finite cost" in line and "Traceback" not in res.stdout
    data = json.loads((out / RESULT_NAME).read_text())
    assert data["status"] == "no finite cost" and data["centres_table3_layout"] is None
    assert data["stats"]["diverged"] == data["stats"]["closed_loop_simulations"] == 10
    assert not (out / "centres.csv").exists()  # no stale centres beside the new result
    with pytest.raises(ValueError, match="no tuned centres"):
        read_result(out / RESULT_NAME)
    assert (out / CHECKPOINT_NAME).read_bytes() == before  # the earlier run can resume
    assert run(*CLI_SMALL, "--out", str(out), "--resume").returncode == 0
    assert read_result(out / RESULT_NAME).centres.shape == (5, 7)


def test_bad_output_folders_are_one_line(run, tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    assert "is a file, not a folder" in one_line_error(run(*CLI_SMALL, "--out", str(f)))
    assert "which is a file" in one_line_error(run(*CLI_SMALL, "--out", str(f / "sub")))
    assert "cannot be created" in one_line_error(run(*CLI_SMALL, "--out", "/proc/nope/x"))
    assert "--out must name a folder" in one_line_error(run(*CLI_SMALL, "--out", ""))


@pytest.mark.parametrize("args,message", [
    (["--horizon", "1e7"], "--horizon 1e+07 s needs about"),
    (["--horizon", "inf"], "--horizon must be finite"),
    (["--horizon", "nan"], "--horizon must be finite"),
    (["--horizon", "1e-9"], "--horizon must be at least two steps"),
    (["--cycles", "100000000000"], "--cycles must be an integer in [0, 10000]"),
    (["--food-sources", "1000000000"], "--food-sources must be an integer in [2, 10000]"),
    (["--colony", "3"], "--colony must be an integer in [4, 20000], got 3"),
    (["--limit", "nan"], "--limit must be positive"),
    (["--limit", "-1"], "--limit must be positive"),
    (["--bounds", "nan", "1"], "--bounds low must be finite"),
    (["--bounds", "0", "inf"], "--bounds high must be finite"),
    (["--gain-e", "nan"], "gain_e must be finite"),
    (["--gain-de", "inf"], "gain_de must be finite"),
    (["--valve-gain", "-1"], "valve_gain must be positive"),
    (["--seed", "-1"], "--seed must be an integer >= 0, got -1"),
    (["--set", "k_s1=nan"], "k_s1 must be finite"),
    (["--out", ""], "--out must name a folder"),
])
def test_bad_numbers_are_refused_before_any_work(tmp_path, args, message):
    argv = ["--out", str(tmp_path / "o"), *args]
    with pytest.raises(ValueError) as info:
        main(argv)
    assert message in str(info.value) and "np.float64" not in str(info.value)
    assert not (tmp_path / "o").exists()  # nothing made


def test_lock_file_that_is_a_folder_is_one_line(run, tmp_path):
    out = tmp_path / "o"
    (out / ".lock").mkdir(parents=True)
    line = one_line_error(run(*CLI_SMALL, "--out", str(out)))
    assert f"--out {out} cannot be locked: Is a directory" in line


def test_bounds_whose_width_overflows_are_refused(tmp_path):
    from tuning.abc import build_parser, settings_from_args
    from tuning.optimisers.driver import minimize
    with pytest.raises(ValueError, match="bounds too wide"):
        TuningSettings(bounds=(-1e308, 1e308))
    with pytest.raises(ValueError, match="bounds too wide: upper - lower"):
        minimize(_sphere, [(-1e308, 1e308)], iterations=1, pop_size=3)
    args = build_parser().parse_args(["--out", str(tmp_path)])
    args.bounds = [-1e308, 1e308]  # argparse takes -1e308 once model.workbench.cli reads it as a number
    with pytest.raises(ValueError, match="--bounds too wide"):
        settings_from_args(args)



INTERRUPTED = ["--food-sources", "2", "--cycles", "60", "--horizon", "3", "--quiet", "--no-pdf",
               "--seed", "2"]


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    """The result of the run that the interrupt tests interrupt, run whole."""
    out = tmp_path_factory.mktemp("whole")
    assert main([*INTERRUPTED, "--out", str(out)]) == 0
    return json.loads((out / RESULT_NAME).read_text())


def _interrupt(out, sig):
    """Start ``python -m tuning.abc`` into ``out`` and send ``sig`` as soon as it has written
    its first checkpoint; its exit code and standard error."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen([sys.executable, "-m", "tuning.abc", *INTERRUPTED, "--out", str(out)],
                            cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    try:
        ck = out / CHECKPOINT_NAME
        deadline = time.monotonic() + 240
        while not ck.exists():
            assert proc.poll() is None, ("the run ended before its first checkpoint",
                                         proc.communicate())
            assert time.monotonic() < deadline, "no checkpoint written within 240 s"
            time.sleep(0.01)
        proc.send_signal(sig)  # at once: the run is at cycle 0 or 1 of 60
        _, err = proc.communicate(timeout=240)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return proc.returncode, err


@pytest.mark.slow
@pytest.mark.parametrize("sig,code", [(signal.SIGINT, 130), (signal.SIGTERM, 143),
                                      (signal.SIGKILL, -9)])
def test_interrupt_checkpoints_says_one_line_and_resumes_bit_for_bit(run, uninterrupted,
                                                                     tmp_path, sig, code):
    """A signal at the first checkpoint stops the run (the message names the cycle, none
    after kill -9); ``--resume`` then gives the uninterrupted run's result."""
    out = tmp_path / "run"
    rc, err = _interrupt(out, sig)
    assert rc == code, err
    cycle = json.loads((out / CHECKPOINT_NAME).read_text())["abc_state"]["cycle"]
    assert cycle < 60, err
    if sig != signal.SIGKILL:
        lines = _lines(err)
        assert lines == [f"interrupted at cycle {cycle}; continue with --resume"], err
    assert not (out / RESULT_NAME).exists()
    assert run(*INTERRUPTED, "--out", str(out), "--resume").returncode == 0
    resumed = json.loads((out / RESULT_NAME).read_text())
    assert resumed["processes"] == 2
    assert resumed["wall_time_s"]["total"] > resumed["wall_time_s"]["this_process"]
    assert resumed["centres_table3_layout"] == uninterrupted["centres_table3_layout"]
    assert resumed["history_best_cost"] == uninterrupted["history_best_cost"]
    assert resumed["stats"] == uninterrupted["stats"]


def _sphere(x):
    return (np.asarray(x) ** 2).sum(axis=-1)


@pytest.mark.parametrize("argv,line", [
    (["--colony", "nan"], "error: --colony: 'nan' is not an integer (expected an integer, "
                          "such as 12)"),
    (["--cycles", "1e11"], "error: --cycles: '1e11' is not an integer"),
    (["--seed", "1.5"], "error: --seed: '1.5' is not an integer"),
    (["--workers", "0"], "error: --workers: '0' is below 1 (expected an integer >= 1)"),
    (["--controller", "pid"], "error: --controller: invalid choice: 'pid' "
                              "(expected one of abcf, lqr)"),
    (["--bounds", "1"], "error: --bounds: wrong number of values (expected 2 values)"),
    (["--scheduler-timeout", "nan"], "error: --scheduler-timeout: 'nan' is not a positive "
                                     "finite number"),
    (["--out"], "error: --out: no value given (expected one value)"),
])
def test_option_errors_are_one_line_without_usage(capsys, argv, line):
    from tests.cli import option_error
    assert option_error(main, argv, capsys).startswith(line)


@pytest.mark.parametrize("module,argv,line", [
    ("tuning.export", ["--format", "xls"], "error: --format: invalid choice: 'xls' "
                                           "(expected one of fis, c, json)"),
    ("tuning.export", ["--num-points", "1.5"], "error: --num-points: '1.5' is not an integer"),
    ("tuning.optimisers.cli", ["--cycles", "nan"], "error: --cycles: 'nan' is not an integer"),
    ("tuning.optimisers.cli", ["--workers", "0"], "error: --workers: '0' is below 1"),
    ("tuning.optimisers.cli", ["--scheduler-timeout", "0"],
     "error: --scheduler-timeout: '0' is not a positive finite number (expected a positive "
     "number of seconds)"),
    ("tuning.optimisers.benchmark_cli", ["--seeds", "x"], "error: --seeds: 'x' is not an "
                                                         "integer"),
    ("tuning.optimisers.cli", ["--optimisers", "abc,pso,abc"],
     "error: --optimisers gives 'abc' twice; give each once, got ('abc', 'pso', 'abc')"),
    ("tuning.optimisers.cli", ["--out", ""], "error: --out is empty: give a folder"),
    ("tuning.optimisers.benchmark_cli", ["--quick", "--out", ""],
     "error: --out is empty: give a folder"),
])
def test_other_tuning_commands_option_errors_are_one_line(capsys, module, argv, line):
    import importlib
    from tests.cli import option_error
    assert option_error(importlib.import_module(module).main, argv, capsys).startswith(line)
