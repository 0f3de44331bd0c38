"""The ``analysis.compare``, ``analysis.report`` and ``analysis.linearize`` commands
refuse what they cannot write or read before any work, in one ``error:`` line exit 2:
a bad or locked output folder, a folder in place of an output file, a damaged ABCF
result file, a pipe given as a file."""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

import pytest

from analysis import compare as cmp
from analysis import linearize as lin
from analysis import report as rep
from analysis.contenders import Contender
from model.controllers.abcf import TABLE3
from model.workbench.cli import run_main
from model.workbench.outputs import FolderLock
from tests.cli import one_error_line

SMALL = ["--case", "square", "--duration", "0.5", "--no-lqr", "--no-pdf", "--quiet"]
QUICK_REPORT = ["--quick", "--quiet"]


@pytest.fixture
def no_work(monkeypatch):
    """Fail the test if anything is simulated or linearised."""
    def refuse(*args, **kwargs):
        raise AssertionError("work was done before the input was checked")
    monkeypatch.setattr(cmp, "compare", refuse)
    monkeypatch.setattr(Contender, "simulator", refuse)
    monkeypatch.setattr(rep, "build_report", refuse)
    monkeypatch.setattr(lin, "export_linear_system", refuse)


@pytest.fixture
def a_file(tmp_path) -> Path:
    path = tmp_path / "a_file"
    path.write_text("x")
    return path


COMMANDS = {"compare": (cmp.main, SMALL), "report": (rep.main, QUICK_REPORT),
            "linearize": (lin.main, [])}


@pytest.mark.parametrize("command", COMMANDS)
def test_a_bad_output_folder_is_refused_before_any_work(command, tmp_path, a_file, capsys,
                                                        no_work):
    main, base = COMMANDS[command]
    for out, text in ((str(a_file), f"--out {a_file} is a file, not a folder"),
                      (str(a_file / "sub"), f"lies under {a_file}, which is a file"),
                      ("/proc/nope/out", "--out /proc/nope/out cannot be created"),
                      ("", "--out must not be empty")):
        assert run_main(main, [*base, "--out", out]) == 2, out
        assert text in one_error_line(capsys)


@pytest.mark.parametrize("command", COMMANDS)
def test_a_folder_in_place_of_an_output_file_is_refused(command, tmp_path, capsys, no_work):
    main, base = COMMANDS[command]
    name = {"compare": "comparison.json", "report": rep.REPORT_NAME,
            "linearize": "linear_model.npz"}[command]
    (tmp_path / "o" / name).mkdir(parents=True)
    assert run_main(main, [*base, "--out", str(tmp_path / "o")]) == 2
    assert f"{name} there is a folder" in one_error_line(capsys)


@pytest.mark.parametrize("command", COMMANDS)
def test_a_second_run_into_a_locked_output_folder_is_refused(command, tmp_path, capsys,
                                                             no_work):
    main, base = COMMANDS[command]
    out = tmp_path / "out"
    with FolderLock(out):
        assert run_main(main, [*base, "--out", str(out)]) == 2
    assert f"--out {out} is in use by another run (pid {os.getpid()})" in one_error_line(capsys)


@pytest.fixture
def abc_files(tmp_path) -> dict[str, Path]:
    good = {"centres_table3_layout": TABLE3.T.tolist(), "settings": {"closed_loop": {}}}
    files = {}
    for name, content in (("settings_list", json.dumps({**good, "settings": [1]})),
                          ("settings_null", json.dumps({**good, "settings": None})),
                          ("a_list", "[1, 2]"),
                          ("truncated", json.dumps(good)[:40]),
                          ("centres_null", json.dumps({**good, "centres_table3_layout": None})),
                          ("centres_nan", json.dumps({**good, "centres_table3_layout":
                                                      [[float("nan")] * 5] * 7})),
                          ("out_of_bounds", json.dumps({**good, "centres_table3_layout":
                                                        [[1e9] * 5] * 7})),
                          ("lqr", json.dumps({"controller": "lqr", "lqr_weights": {},
                                              "force_bound_N": 500.0}))):
        files[name] = tmp_path / f"{name}.json"
        files[name].write_text(content)
    files["latin1"] = tmp_path / "latin1.json"
    files["latin1"].write_bytes(b"\xff\xfe{}")
    files["folder"] = tmp_path / "folder"
    files["folder"].mkdir()
    files["device"] = Path("/dev/zero")
    files["empty"] = Path("")
    return files


@pytest.mark.parametrize("command", ["compare", "report"])
@pytest.mark.parametrize("name", ["settings_list", "settings_null", "a_list", "truncated",
                                  "centres_null", "centres_nan", "out_of_bounds", "lqr",
                                  "latin1", "folder", "device", "empty"])
def test_a_bad_abc_file_is_one_line_naming_it(command, name, abc_files, tmp_path, capsys,
                                              no_work):
    main, base = COMMANDS[command]
    path = abc_files[name]
    arg = "" if name == "empty" else str(path)
    assert run_main(main, [*base, "--abc", arg, "--out", str(tmp_path / "o")]) == 2
    line = one_error_line(capsys)
    assert (arg in line) if arg else "--abc must not be empty" in line
    assert {"centres_nan": "centres contain NaN or inf", "lqr": "is a tuned LQR result",
            "out_of_bounds": "is 1e+09 N, outside the tuning's bounds -500 .. 500 N"
            }.get(name, "") in line
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("command", COMMANDS)
def test_a_config_or_input_that_is_a_pipe_is_refused_not_waited_on(command, tmp_path, capsys,
                                                                   no_work):
    main, base = COMMANDS[command]
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    options = [["--config", str(fifo)]] + ([["--at", str(fifo)]] if command == "linearize"
                                           else [["--abc", str(fifo)]])
    for option in options:
        assert run_main(main, [*base, *option, "--out", str(tmp_path / "o")]) == 2, option
        line = one_error_line(capsys)
        assert re.search(r"is not a regular file \(a (device or a )?pipe\??\)", line), line
        assert str(fifo) in line


@pytest.mark.parametrize("module,argv,line", [
    ("analysis.compare", ["--duration", "nan"], "error: --duration: 'nan' is not a positive "
                                                "finite number (expected a finite number > 0)"),
    ("analysis.compare", ["--seed", "1.5"], "error: --seed: '1.5' is not an integer"),
    ("analysis.compare", ["--case", "nope"], "error: --case: invalid choice: 'nope'"),
    ("analysis.report", ["--workers", "0"], "error: --workers: '0' is below 1"),
    ("analysis.linearize", ["--plant", "nosuch"], "error: --plant: invalid choice: 'nosuch'"),
    ("analysis.start_effect", ["--points", "0"], "error: --points: '0' is below 1"),
    ("analysis.crosscheck", ["--nosuch"], "error: unrecognized arguments: --nosuch "
                                          "(see python -m analysis.crosscheck --help)"),
    ("analysis.lqr_facts", ["--out"], "error: --out: no value given (expected one value)"),
    ("analysis.sensitivity.cli", ["--cycles", "nan"], "error: --cycles: 'nan' is not an "
                                                      "integer (expected an integer >= 1)"),
    ("analysis.sensitivity.cli", ["--scheduler-timeout", "nan"],
     "error: --scheduler-timeout: 'nan' is not a positive finite number"),
    ("analysis.sweeps.cli", ["--points", "1e3"], "error: --points: '1e3' is not an integer"),
    ("analysis.sweeps.cli", ["--distribution", "cauchy"], "error: --distribution: invalid "
                                                          "choice: 'cauchy'"),
    ("analysis.diagrams.cli", ["--dpi", "1.5"], "error: --dpi: '1.5' is not an integer"),
    ("analysis.diagrams.cli", ["--out", ""], "error: --out is empty: give a folder"),
    ("analysis.sensitivity.cli", ["--factors", "1,1"],
     "error: --factors gives 1.0 twice; give each once, got (1.0, 1.0)"),
    ("analysis.sensitivity.cli", ["--quick", "--factors", "0.5,1,0.5"], "error: --factors gives "
                                                                        "0.5 twice"),
    ("analysis.sensitivity.cli", ["--parameters", "mu", "--values", "mu=5,10,5"],
     "error: --values mu gives 5.0 twice; give each once, got (5.0, 10.0, 5.0)"),
    ("analysis.sensitivity.cli", ["--parameters", "mu,mu"],
     "error: --parameters gives 'mu' twice; give each once, got ('mu', 'mu')"),
    ("analysis.sensitivity.cli", ["--cache", ""], "error: --cache must not be empty"),
    ("analysis.sensitivity.cli", ["--food-sources", "1"],
     "error: --food-sources must be an integer in [2, 10000], got 1"),
    ("analysis.published.cli", ["--only"], "error: --only: no value given"),
])
def test_option_errors_are_one_line_without_usage(capsys, module, argv, line):
    import importlib
    from tests.cli import option_error
    assert option_error(importlib.import_module(module).main, argv, capsys).startswith(line)
