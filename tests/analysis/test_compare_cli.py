"""analysis.compare's command line: every bad option or too large a run refused in one
line before any work; the files written as a result set with the manifest last; an
interrupted comparison (SIGINT, SIGTERM) leaves the previous result set whole; a
comparison in which every run diverged exits 3."""

from __future__ import annotations

import json
import time

import pytest

from analysis import compare as cmp
from analysis.contenders import Contender
from model.workbench.cli import run_main
from model.workbench.outputs import verify_file_set
from model.workbench.signals import Terminated
from tests.cli import exit_code, message_lines, one_error_line, signal_once_working

SMALL = ["--case", "square", "--duration", "0.5", "--no-lqr", "--no-pdf", "--quiet"]


@pytest.fixture
def no_work(monkeypatch):
    """Fail the test if anything is simulated."""
    def refuse(*args, **kwargs):
        raise AssertionError("work was done before the input was checked")
    monkeypatch.setattr(cmp, "compare", refuse)
    monkeypatch.setattr(Contender, "simulator", refuse)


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


@pytest.mark.parametrize("argv, text", [
    (["--duration", "nan"], "--duration: 'nan' is not a positive finite number (expected a finite number > 0)"),
    (["--duration", "inf"], "--duration: 'inf' is not a positive finite number"),
    (["--duration", "-1"], "--duration: '-1' is not a positive finite number"),
    (["--duration", "0.01"], "--duration must be at least 0.1 s, got 0.01 s"),
    (["--torque", "inf"], "--torque: 'inf' is not a positive finite number"),
    (["--torque", "-5e3"], "--torque: '-5e3' is not a positive finite number"),
    (["--seed", "-1"], "--seed: '-1' is below 0 (expected an integer >= 0)"),
    (["--seed", "1.5"], "--seed: '1.5' is not an integer (expected an integer >= 0)"),
    (["--case", "nope"], "--case: invalid choice: 'nope' (expected one of square, bump,"),
    (["--config", ""], "--config must not be empty"),
    (["--bogus"], "unrecognized arguments: --bogus"),
])
def test_every_bad_compare_option_is_one_line_naming_it(argv, text, tmp_path, capsys, no_work):
    assert exit_code(cmp.main, [*argv, "--quiet", "--out", str(tmp_path / "o")]) == 2
    assert text in one_error_line(capsys)
    assert not (tmp_path / "o").exists()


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
    assert run_main(cmp.main, [*SMALL, "--duration", "0.7", "--overwrite",
                               "--out", str(out)]) == code
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"interrupted ({name}): nothing was written"), err
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    verify_file_set(out, cmp.MANIFEST)


@pytest.mark.slow
def test_sigterm_to_a_running_comparison_is_one_line_and_exit_143(tmp_path):
    out = tmp_path / "out"
    assert cmp.main([*SMALL, "--out", str(out)]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir() if p.name != ".lock"}
    rc, err = signal_once_working("analysis.compare",
                                  ["--duration", "120", "--no-pdf", "--overwrite", "--out",
                                   str(out)])
    assert rc == 143, err
    lines = message_lines(err)
    assert len(lines) == 1 and lines[0].startswith("interrupted (SIGTERM)"), lines
    assert {p.name: p.read_bytes() for p in out.iterdir() if p.name != ".lock"} == before


def test_comparison_json_is_the_result_as_before(tmp_path):
    """The result set holds exactly what ``to_dict`` gives (no value changed by the set)."""
    from model.workbench.files import json_bytes

    result = cmp.compare(cmp.default_contenders(lqr=False), cmp.default_cases(0.5, names=["bump"]),
                         keep_results=False)
    cmp.write_comparison(result, tmp_path, "cmd", pdf=False)
    assert (tmp_path / "comparison.json").read_bytes() == json_bytes(result.to_dict("cmd"))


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
