"""Reliability of ``python -m analysis.compare``, ``analysis.report`` and
``analysis.linearize`` (issue 8): the faults a hostile user tries.

Every bad input is one ``error:`` line (exit 2) given before anything is
simulated; the output folder is locked during a run; the files are written as
a result set with a manifest last; SIGINT / SIGTERM leave the previous result
set whole.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from analysis import compare as cmp
from analysis import linearize as lin
from analysis.linear import read_linear_system
from analysis import report as rep
from analysis.reporting import build as report_build
from analysis.contenders import Contender
from model.workbench.signals import Terminated
from model.workbench.cli import run_main
from model.workbench.outputs import FolderLock, verify_file_set
from model.controllers.abcf import TABLE3

ROOT = Path(__file__).resolve().parents[2]
SMALL = ["--case", "square", "--duration", "0.5", "--no-lqr", "--no-pdf", "--quiet"]
QUICK_REPORT = ["--quick", "--quiet"]


def exit_code(main, argv) -> int:
    """:func:`model.workbench.cli.run_main`'s exit code, or argparse's for an option it refuses."""
    try:
        return run_main(main, argv)
    except SystemExit as exc:
        return exc.code


def one_error_line(capsys) -> str:
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert "Traceback" not in err and "np.float64" not in err, err
    return lines[0]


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


# ---------------------------------------------------------------- item 10: folders first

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


def test_report_cache_that_is_a_file_is_refused(tmp_path, a_file, capsys, no_work):
    for argv, text in ((["--cache", str(a_file)], f"--cache {a_file} is a file, not a folder"),
                       (["--cache", ""], "--cache must not be empty")):
        assert run_main(rep.main, [*QUICK_REPORT, "--out", str(tmp_path / "o"), *argv]) == 2
        assert text in one_error_line(capsys)


@pytest.mark.parametrize("at, text", [
    ("{folder}", "operating-point file {folder} is a folder"),
    ("/dev/zero", "operating-point file /dev/zero is not a regular file"),
    ("{bad}", "operating-point file {bad} is not JSON"),
    ("{latin}", "operating-point file {latin} is not UTF-8 text"),
    ("{deep}", "operating-point file {deep} is not an operating point: nested too deeply"),
    ("", "--at must not be empty"),
])
def test_linearize_bad_operating_point_file_names_it(at, text, tmp_path, capsys, no_work):
    files = {"folder": tmp_path / "d", "bad": tmp_path / "bad.json",
             "latin": tmp_path / "latin.json", "deep": tmp_path / "deep.json"}
    files["folder"].mkdir()
    files["bad"].write_text('{"x": [1, 2')
    files["latin"].write_bytes(b'{"z_c": "\xe9"}')
    files["deep"].write_text("[" * 100_000 + "]" * 100_000)
    assert run_main(lin.main, ["--at", at.format(**files), "--out", str(tmp_path / "o")]) == 2
    assert text.format(**files) in one_error_line(capsys)


def test_linearize_a_non_finite_model_is_one_line(tmp_path, capsys):
    at = tmp_path / "far.json"
    at.write_text(json.dumps({"z_c": 1e300}))
    assert run_main(lin.main, ["--at", str(at), "--out", str(tmp_path / "o")]) == 2
    assert "the linearised model is not finite at this operating point" in one_error_line(capsys)


# ---------------------------------------------------------------- items 3/4: lock, result set

@pytest.mark.parametrize("command", COMMANDS)
def test_a_second_run_into_a_locked_output_folder_is_refused(command, tmp_path, capsys,
                                                             no_work):
    main, base = COMMANDS[command]
    out = tmp_path / "out"
    with FolderLock(out):
        assert run_main(main, [*base, "--out", str(out)]) == 2
    assert f"--out {out} is in use by another run (pid {os.getpid()})" in one_error_line(capsys)


def test_compare_writes_a_result_set_with_the_manifest_last(tmp_path):
    out = tmp_path / "out"
    assert cmp.main([*SMALL[:-2], "--quiet", "--out", str(out)]) == 0  # with the PDF
    doc = verify_file_set(out, cmp.MANIFEST)
    assert list(doc["files"]) == ["comparison.csv", "comparison.pdf", "comparison.json"]
    assert doc["command"].startswith("python -m analysis.compare")
    assert json.loads((out / "comparison.json").read_text())["command"] == doc["command"]
    (out / "comparison.csv").write_text("case,contender\n")  # a file of another run
    with pytest.raises(ValueError, match="comparison.csv does not belong to the result set"):
        verify_file_set(out, cmp.MANIFEST)


def test_linearize_writes_a_result_set(tmp_path):
    out = tmp_path / "out"
    assert lin.main(["--format", "json", "--out", str(out)]) == 0
    doc = verify_file_set(out, lin.MANIFEST)
    assert list(doc["files"]) == ["linear_model.json"]
    sys_ = read_linear_system(out / "linear_model.json")
    assert sys_.nstates == 16


def test_report_writes_the_pdf_and_its_manifest(tmp_path, monkeypatch):
    """The report's pages are replaced by one page: the test is about the files."""
    from model.workbench.figures import text_page

    data = object()
    monkeypatch.setattr(report_build, "collect_report", lambda *a, **k: _FakeData())
    monkeypatch.setattr(report_build, "report_pages", lambda d: [("t", text_page("t", "x"))])
    assert rep.main([*QUICK_REPORT, "--out", str(tmp_path)]) == 0
    doc = verify_file_set(tmp_path, rep.MANIFEST)
    assert list(doc["files"]) == [rep.REPORT_NAME] and data


class _FakeData:
    command = "python -m analysis.report --quick"
    notes = ()
    sweeps = None


# ---------------------------------------------------------------- item 12: memory

@pytest.mark.parametrize("argv", [["--duration", "1e9"], ["--duration", "1e300"],
                                  ["--duration", "3000"],
                                  ["--case", "iso_c", "--duration", "1e6", "--no-pdf"]])
def test_a_comparison_too_large_for_memory_is_refused_before_allocating(argv, tmp_path, capsys,
                                                                        monkeypatch, no_work):
    monkeypatch.setenv("ABCF_MEMORY_LIMIT_GIB", "4")
    t0 = time.monotonic()
    assert run_main(cmp.main, [*argv, "--quiet", "--out", str(tmp_path / "o")]) == 2
    line = one_error_line(capsys)
    assert "this comparison needs about" in line and "above the limit of 4 GiB" in line
    assert time.monotonic() - t0 < 10.0
    assert not (tmp_path / "o").exists()


def test_the_estimate_bounds_the_arrays_a_comparison_holds():
    cases = cmp.default_cases(1.0, names=["square", "iso_c"])
    result = cmp.compare(cmp.default_contenders(), cases)
    held = sum(c.road.t.nbytes * 9 + 2 * c.road.t.nbytes for c in cases)
    for row in result.results.values():
        for run in row.values():
            held += sum(v.nbytes for v in vars(run).values() if hasattr(v, "nbytes"))
    assert cmp.comparison_memory(1.0, ["square", "iso_c"]) >= held


# ---------------------------------------------------------------- messages

@pytest.mark.parametrize("argv, text", [
    (["--duration", "nan"], "argument --duration: must be a finite number, got 'nan'"),
    (["--duration", "inf"], "argument --duration: must be a finite number"),
    (["--duration", "-1"], "argument --duration: must be positive, got '-1'"),
    (["--duration", "0.01"], "--duration must be at least 0.1 s, got 0.01 s"),
    (["--torque", "inf"], "argument --torque: must be a finite number"),
    (["--torque", "-5e3"], "argument --torque: must be positive, got '-5e3'"),
    (["--seed", "-1"], "argument --seed: must be an integer >= 0, got '-1'"),
    (["--seed", "1.5"], "argument --seed: expected an integer, got '1.5'"),
    (["--case", "nope"], "argument --case: invalid choice: 'nope'"),
    (["--config", ""], "--config must not be empty"),
    (["--bogus"], "unrecognized arguments: --bogus"),
])
def test_every_bad_compare_option_is_one_line_naming_it(argv, text, tmp_path, capsys, no_work):
    assert exit_code(cmp.main, [*argv, "--quiet", "--out", str(tmp_path / "o")]) == 2
    assert text in one_error_line(capsys)
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("argv, text", [
    (["--workers", "0"], "argument --workers: must be an integer >= 1, got '0'"),
    (["--contenders", "passive,bogus"], "unknown contender 'bogus'"),
    (["--contenders", ","], "no contender selected"),
])
def test_every_bad_report_option_is_one_line_naming_it(argv, text, tmp_path, capsys, no_work):
    assert exit_code(rep.main, [*QUICK_REPORT, *argv, "--out", str(tmp_path / "o")]) == 2
    assert text in one_error_line(capsys)


@pytest.fixture
def abc_files(tmp_path) -> dict[str, Path]:
    good = {"centres_table3_layout": TABLE3.T.tolist(), "settings": {"closed_loop": {}}}
    files = {}
    for name, content in (("settings_list", json.dumps({**good, "settings": [1]})),
                          ("settings_null", json.dumps({**good, "settings": None})),
                          ("a_list", "[1, 2]"),
                          ("truncated", json.dumps(good)[:40]),
                          ("centres_null", json.dumps({**good, "centres_table3_layout": None}))):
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
                                  "centres_null",
                                  "latin1", "folder", "device", "empty"])
def test_a_bad_abc_file_is_one_line_naming_it(command, name, abc_files, tmp_path, capsys,
                                              no_work):
    main, base = COMMANDS[command]
    path = abc_files[name]
    arg = "" if name == "empty" else str(path)
    assert run_main(main, [*base, "--abc", arg, "--out", str(tmp_path / "o")]) == 2
    line = one_error_line(capsys)
    assert (arg in line) if arg else "--abc must not be empty" in line
    assert not (tmp_path / "o").exists()


# ---------------------------------------------------------------- SIGINT / SIGTERM

@pytest.mark.parametrize("exc, code, name", [(KeyboardInterrupt, 130, "SIGINT"),
                                             (Terminated, 143, "SIGTERM")])
def test_an_interrupted_comparison_leaves_the_previous_result_set_whole(exc, code, name,
                                                                        tmp_path, capsys,
                                                                        monkeypatch):
    out = tmp_path / "out"
    assert cmp.main([*SMALL, "--out", str(out)]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    capsys.readouterr()

    def interrupted(*args, **kwargs):
        raise exc()
    monkeypatch.setattr(cmp, "compare", interrupted)
    assert run_main(cmp.main, [*SMALL, "--duration", "0.7", "--out", str(out)]) == code
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"interrupted ({name}): nothing was written"), err
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    verify_file_set(out, cmp.MANIFEST)


def _sigterm_once_locked(command: str, args: list[str], out: Path) -> tuple[int, str]:
    """Run ``python -m analysis.COMMAND``, send SIGTERM 0.2 s after it holds ``out``'s
    lock, and return its exit code and standard error (with the times seen, so that a
    run which finished before the signal says so)."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.Popen([sys.executable, "-m", f"analysis.{command}", *args,
                             "--out", str(out)], cwd=ROOT, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        t0 = time.monotonic()
        lock = out / ".lock"
        while not lock.exists() or lock.read_text().strip() != str(proc.pid):
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() - t0 < 60, f"analysis.{command} did not start"
            time.sleep(0.05)
        t_lock = time.monotonic()
        time.sleep(0.2)
        finished_before = proc.poll() is not None
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
        if proc.returncode != 143:
            err += (f"\n[test: lock seen {t_lock - t0:.2f} s after start, exit "
                    f"{time.monotonic() - t_lock:.2f} s after that; finished before the "
                    f"signal: {finished_before}]")
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return proc.returncode, err


def test_sigterm_to_a_running_comparison_is_one_line_and_exit_143(tmp_path):
    out = tmp_path / "out"
    assert cmp.main([*SMALL, "--out", str(out)]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir() if p.name != ".lock"}
    rc, err = _sigterm_once_locked("compare", ["--duration", "120", "--no-pdf", "--quiet"], out)
    assert rc == 143, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("interrupted (SIGTERM)"), lines
    assert {p.name: p.read_bytes() for p in out.iterdir() if p.name != ".lock"} == before


# ---------------------------------------------------------------- published numbers

def test_comparison_json_is_the_result_as_before(tmp_path):
    """The result set holds exactly what ``to_dict`` gives (no value changed by the set)."""
    from model.workbench.files import json_bytes

    result = cmp.compare(cmp.default_contenders(lqr=False), cmp.default_cases(0.5, names=["bump"]),
                         keep_results=False)
    cmp.write_comparison(result, tmp_path, "cmd", pdf=False)
    assert (tmp_path / "comparison.json").read_bytes() == json_bytes(result.to_dict("cmd"))


# ---------------------------------------------------------------- more faults

def test_a_comparison_in_which_every_run_diverged_says_so_and_exits_3(tmp_path, capsys,
                                                                      monkeypatch):
    from model.simulation import SimulationError, Simulator

    def diverge(self, *args, **kwargs):
        raise SimulationError("simulation diverged at t = 0.0010 s: state z_c = 2 (test)",
                              0.001, "z_c")
    monkeypatch.setattr(Simulator, "run", diverge)
    assert run_main(cmp.main, [*SMALL, "--out", str(tmp_path)]) == cmp.EXIT_NOTHING_MEASURED
    assert "error: every run diverged" in capsys.readouterr().err
    data = json.loads((tmp_path / "comparison.json").read_text())
    assert all("diverged" in m["error"] for m in data["metrics"]["square"].values())
    verify_file_set(tmp_path, cmp.MANIFEST)


def test_no_pdf_removes_the_pdf_of_an_earlier_run_from_the_set(tmp_path):
    assert cmp.main([*SMALL[:-2], "--quiet", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "comparison.pdf").exists()
    assert cmp.main([*SMALL, "--out", str(tmp_path)]) == 0
    assert not (tmp_path / "comparison.pdf").exists()
    assert list(verify_file_set(tmp_path, cmp.MANIFEST)["files"]) == ["comparison.csv",
                                                                      "comparison.json"]


def test_linearize_in_another_format_replaces_the_earlier_model_file(tmp_path):
    assert lin.main(["--format", "npz", "--out", str(tmp_path)]) == 0
    assert lin.main(["--format", "mat", "--out", str(tmp_path)]) == 0
    assert not (tmp_path / "linear_model.npz").exists()
    assert list(verify_file_set(tmp_path, lin.MANIFEST)["files"]) == ["linear_model.mat"]


@pytest.mark.parametrize("exc, code, name", [(KeyboardInterrupt, 130, "SIGINT"),
                                             (Terminated, 143, "SIGTERM")])
def test_an_interrupted_report_is_one_line_and_writes_nothing(exc, code, name, tmp_path,
                                                              capsys, monkeypatch):
    (tmp_path / rep.REPORT_NAME).write_bytes(b"%PDF earlier")

    def interrupted(*args, **kwargs):
        raise exc()
    monkeypatch.setattr(report_build, "collect_report", interrupted)
    assert run_main(rep.main, [*QUICK_REPORT, "--out", str(tmp_path)]) == code
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"interrupted ({name}): the report was not "
                                               "written"), err
    assert (tmp_path / rep.REPORT_NAME).read_bytes() == b"%PDF earlier"


@pytest.mark.parametrize("command, extra", [("compare", SMALL), ("report", QUICK_REPORT),
                                            ("linearize", [])])
def test_a_config_or_input_that_is_a_pipe_is_refused_not_waited_on(command, extra, tmp_path):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    options = [["--config", str(fifo)]] + ([["--at", str(fifo)]] if command == "linearize"
                                           else [["--abc", str(fifo)]])
    for option in options:
        res = subprocess.run([sys.executable, "-m", f"analysis.{command}", *extra, *option,
                              "--out", str(tmp_path / "o")], cwd=ROOT, env=env,
                             capture_output=True, text=True, timeout=60)
        assert res.returncode == 2, res.stderr
        assert "is not a regular file (a device or a pipe?)" in res.stderr, res.stderr
        assert str(fifo) in res.stderr and "Traceback" not in res.stderr


def test_sigterm_to_a_running_report_is_one_line_and_writes_no_report(tmp_path):
    out = tmp_path / "out"
    rc, err = _sigterm_once_locked("report", ["--quick", "--quiet", "--no-cache"], out)
    assert rc == 143, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("interrupted (SIGTERM): the report was not "
                                                   "written"), lines
    assert not (out / rep.REPORT_NAME).exists() and not (out / rep.MANIFEST).exists()
