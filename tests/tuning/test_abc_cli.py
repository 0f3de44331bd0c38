"""python -m tuning.abc: output files, PDF pages, clear errors."""

import json
import re
import subprocess
import sys

import pytest
from scipy.io import loadmat

from tuning.abc import main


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


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "tuning.abc", *args], capture_output=True,
                          text=True, timeout=300)


@pytest.mark.parametrize("args,message", [
    (["--colony", "41"], "--colony must be an even number"),
    (["--colony", "40", "--food-sources", "10"], "means 20 food sources"),
    (["--bounds", "5", "1"], "--bounds: empty range 5 .. 1 N"),
    (["--food-sources", "1"], "--food-sources must be an integer in [2, 10000], got 1"),
    (["--cycles", "-1"], "--cycles must be an integer in [0, 10000], got -1"),
    (["--limit", "0"], "--limit must be positive"),
    (["--seed", "-1"], "--seed must be an integer >= 0, got -1"),
    (["--workers", "0"], "argument --workers: must be an integer >= 1, got '0'"),
    (["--horizon", "-2"], "--horizon must be positive"),
    (["--set", "nope=1"], "unknown parameter 'nope'"),
    (["--gain-e", "0"], "gain_e must be positive"),
    (["--resume", "--out", "/tmp/definitely-no-checkpoint-here"], "no checkpoint"),
])
def test_bad_input_is_one_clear_line(args, message):
    res = run_cli(*args, "--quiet")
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


def test_unknown_mode_and_help():
    res = run_cli("--mode", "swarm")
    assert res.returncode == 2 and "invalid choice: 'swarm'" in res.stderr
    res = run_cli("--help")
    assert res.returncode == 0 and "--resume" in res.stdout and "--fix-c4" in res.stdout
