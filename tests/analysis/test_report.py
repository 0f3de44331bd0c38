"""analysis.report: a short (--quick) report and its pages; its command line refuses
bad options in one line before any work, writes the PDF with a manifest, and writes
nothing when interrupted (SIGINT, SIGTERM)."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from analysis import report as rep
from analysis import reporting as rp
from analysis.reporting import build as report_build
from analysis.report import main
from analysis.sweeps import SweepSettings
from model.controllers.abcf import TABLE3, format_centres_table
from model.workbench.cli import run_main
from model.workbench.figures import continued_without_head, page_body, page_problems, text_page
from model.workbench.outputs import verify_file_set
from model.workbench.signals import Terminated
from tests.cli import exit_code, message_lines, one_error_line, signal_once_working
from tests.workers import tasks_in_this_process
from tuning.results import read_result

QUICK = SweepSettings.quick(points=2, uncertainty_points=2, monte_carlo=3)


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """The quick report, and the data and pages it was drawn from (kept as
    :func:`analysis.reporting.build.build_report` makes them: nothing built twice)."""
    out = tmp_path_factory.mktemp("report")
    kept = {}
    real = report_build.report_pages

    def keep(data):
        kept["data"], kept["pages"] = data, real(data)
        return kept["pages"]

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(report_build, "report_pages", keep)
        report = rp.build_report(out, None, quick=True, sweep_settings=QUICK,
                                 command="pytest quick report")
    return report, kept["data"], kept["pages"]


@pytest.fixture(scope="module")
def quick_report(built):
    return built[0]


def test_report_pages_and_titles(quick_report):
    pdf = quick_report.path.read_bytes()
    assert quick_report.path.name == rp.REPORT_NAME and pdf[:4] == b"%PDF"
    n_pages = len(re.findall(rb"/Type\s*/Page(?!s)", pdf))
    assert n_pages == len(quick_report.pages)
    expected = ["ABCF active suspension: analysis report", "Fig. 1 analogue: the vehicle model",
                "Fig. 2 analogue: the fuzzy controller", "Fig. 3 analogue: the ABCF scheme",
                "Vehicle and actuator parameters",
                "Linear model: modes at rest", "ABCF tuning summary", "LQR design summary",
                "Time responses on the training square road (Fig. 11 analogue)",
                 "Time responses on the training square road (Fig. 12 analogue)",
                 "Fig. 13 a-d: robustness sweeps", "Fig. 13 a-d relative to passive",
                 "Parametric uncertainty sweeps", "Parametric uncertainty relative to passive",
                 "Monte Carlo over combined uncertainty", "Valve capacity sweeps",
                 "Valve capacity relative to passive"]
    pages = list(quick_report.pages)
    assert pages[:len(expected)] == expected
    rest = pages[len(expected):]
    assert rest[0].startswith("Sweep tables")
    assert any(p.startswith("Comparison tables") for p in rest)
    # page titles are in the PDF's metadata (uncompressed Info dictionary)
    assert b"Fig. 13 a-d: robustness sweeps" in pdf
    assert any("Table 3" in n for n in quick_report.notes)
    assert set(quick_report.sweeps.contenders) == {"passive", "ABCF", "LQR"}


def test_report_reuses_cached_sweeps(quick_report, monkeypatch):
    from analysis import sweeps as sw
    out = quick_report.path.parent

    def refuse(*args, **kwargs):
        raise AssertionError("recomputed a cached sweep")

    monkeypatch.setattr(sw, "evaluate_sweep", refuse)
    result = sw.run_sweeps(
        sw.define_sweeps("all", SweepSettings.quick(points=2, uncertainty_points=2,
                                                   monte_carlo=3)),
        sw.contender_specs([quick_report.sweeps.provenance[n]["kind"]
                            for n in quick_report.sweeps.contenders]),
        cache_dir=out / "sweeps" / "cache")
    assert all(k.cached for d in result.costs.values() for k in d.values())


def test_every_page_fits(built):
    """No text of the report's own pages runs off the page or over another text, gives a
    unit twice or hides a point under a legend, and a table cut over a page break
    continues under its head (the sweep figures are checked by
    tests/analysis/sweeps/test_plots.py); the pages are those the PDF was drawn from."""
    report, data, pages = built
    from analysis import sweeps as sw
    sweep_titles = {t for t, _ in sw.sweep_figures(data.sweeps)}
    assert [t for t, _ in pages] == list(report.pages)
    assert continued_without_head([fig for _, fig in pages]) == []
    for title, fig in pages:
        if title not in sweep_titles:
            assert page_problems(fig) == [], title
    # the Fig. 11 and 12 analogues carry a time axis under every column
    for title, fig in pages:
        if "analogue" in title and "Time responses" in title:
            bottoms = [ax for ax in fig.axes if ax.get_visible() and ax.get_xlabel()]
            assert len(bottoms) == 2, title
            assert all(t.get_text() for ax in bottoms for t in ax.get_xticklabels()), title


def test_the_lqr_page_names_its_rows_and_both_force_limits(built):
    """The gain's rows are states and its columns the commanded forces; the design's own
    saturation is said beside the bound the report's runs clip the commands to."""
    _, data, pages = built
    body = "\n".join(page_body(dict(pages)["LQR design summary"]))
    assert "a row per state, a column per commanded force F_d1..F_d5" in body
    assert f"saturates at A_p P_s = +-{data.lqr.max_force:.0f} N" in body
    assert f"commanded forces are clipped to +-{data.force_bound:g} N" in body
    assert data.force_bound == 500.0


def test_abc_summary_reads_the_result_file(tmp_path):
    path = tmp_path / "abc_result.json"
    outputs = {"z_s1": {"ise_reduction": 0.5, "peak_reduction": 0.25}}
    path.write_text(json.dumps({
        "centres_table3_layout": (TABLE3 * 2).T.tolist(), "command": "python -m tuning.abc",
        "message": "done", "stats": {"simulations": 12, "note": "x" * 300},
        "improvement_over_passive": {"outputs": outputs},
        "paper_table3_in_this_loop": {"outputs": outputs}}))
    text = rp.abc_summary(read_result(path), {})
    assert "command: python -m tuning.abc" in text and "message: done" in text
    assert re.search(r"^  simulations +12$", text, re.M)       # a row per statistic
    assert "x" * 300 in text and '"simulations"' not in text    # not cut short, no JSON
    assert format_centres_table(2 * TABLE3, TABLE3) in text
    assert "z_s1 50.0% 25.0% 50.0% 25.0%" in " ".join(text.split())
    np.testing.assert_array_equal(read_result(path).centres, 2 * TABLE3)


def test_parameter_table_has_units_and_marks_overrides():
    from model.parameters import Parameters
    text = rp.parameter_table(Parameters().with_overrides({"k_s1": 21000.0}))
    k_s1 = next(line for line in text.splitlines() if line.split()[1:2] == ["k_s1"])
    assert "N/m" in k_s1 and k_s1.rstrip().endswith("*")
    assert "N s/m" in next(line for line in text.splitlines() if " c_s1 " in line)


SEEDS = (3, 4)


@pytest.fixture(scope="module")
def seeds_report(tmp_path_factory):
    from tuning.seeds.run import run_seeds
    from tuning.settings import TuningSettings
    folder = tmp_path_factory.mktemp("report_seeds") / "run"
    with tasks_in_this_process():
        run_seeds(folder, TuningSettings(n_food=2, cycles=1, periods=0.5), seeds=SEEDS,
                  processes=2, pdf=False)
    out = tmp_path_factory.mktemp("report_seeds_out")
    settings = SweepSettings.quick(points=2, uncertainty_points=2, monte_carlo=2)
    data = rp.collect_report(out, folder, quick=True, sweep_settings=settings,
                             command="pytest seeds report")
    return folder, out, data


def test_report_accepts_a_seeds_folder_and_shows_the_spread(seeds_report):
    from analysis.comparison import seeds_spread
    from analysis.sweeps import seeds_spread as sweeps_spread
    folder, out, data = seeds_report
    names = [f"ABCF s{s}" for s in SEEDS]
    assert [n for n in data.sweeps.contenders if n.startswith("ABCF")] == names
    assert [c.name for c in data.comparison.contenders if "seed" in c.info] == names
    assert data.abc is None and data.seeds.seeds == SEEDS
    assert any(n.startswith(f"ABCF over seeds {list(SEEDS)}") for n in data.notes)
    spread = sweeps_spread(data.sweeps)["fig13b"]["ABCF"]
    J = np.array([data.sweeps.J("fig13b", n) for n in names])
    np.testing.assert_allclose(spread["J"]["mean"], J.mean(axis=0), rtol=1e-12)
    assert seeds_spread(data.comparison)["square"]["seeds"] == list(SEEDS)
    pages = rp.report_pages(data)
    titles = [t for t, _ in pages]
    assert "ABCF tuning summary over the seeds" in titles
    assert "Reductions against passive over the seeds" in titles
    assert any(t.startswith("Comparison over the seeds") for t in titles)
    assert not any(t.startswith("Comparison tables") for t in titles)
    for title, fig in pages:
        if title.startswith(("ABCF tuning summary", "Comparison over")):
            assert page_problems(fig) == [], title
    text = rp.seeds_summary_text(data.seeds)
    assert f"seeds with a result: {list(SEEDS)}" in text and "+-" in text


def test_report_cli_accepts_a_seeds_folder(seeds_report, capsys):
    folder, out, _ = seeds_report
    code = main(["--abc", str(folder), "--quick", "--out", str(out), "--quiet",
                    "--contenders", "passive,abcf"])
    assert code == 0
    assert (out / rp.REPORT_NAME).read_bytes()[:4] == b"%PDF"
    assert f"ABCF over seeds {list(SEEDS)}" in capsys.readouterr().err


# ---------------------------------------------------------------- the command line

QUICK_REPORT = ["--quick", "--quiet"]


@pytest.fixture
def no_work(monkeypatch):
    """Fail the test if the report is built."""
    def refuse(*args, **kwargs):
        raise AssertionError("work was done before the input was checked")
    monkeypatch.setattr(rep, "build_report", refuse)


def test_report_cache_that_is_a_file_is_refused(tmp_path, capsys, no_work):
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    for argv, text in ((["--cache", str(a_file)], f"--cache {a_file} is a file, not a folder"),
                       (["--cache", ""], "--cache must not be empty")):
        assert run_main(rep.main, [*QUICK_REPORT, "--out", str(tmp_path / "o"), *argv]) == 2
        assert text in one_error_line(capsys)


def test_report_writes_the_pdf_and_its_manifest(tmp_path, monkeypatch):
    """The report's pages are replaced by one page: the test is about the files."""
    data = object()
    monkeypatch.setattr(report_build, "collect_report", lambda *a, **k: _FakeData())
    monkeypatch.setattr(report_build, "report_pages", lambda d: [("t", text_page("t", "x"))])
    assert rep.main([*QUICK_REPORT, "--out", str(tmp_path)]) == 0
    doc = verify_file_set(tmp_path, rp.MANIFEST)
    assert list(doc["files"]) == [rp.REPORT_NAME] and data


class _FakeData:
    command = "python -m analysis.report --quick"
    notes = ()
    sweeps = None


@pytest.mark.parametrize("argv, text", [
    (["--workers", "0"], "--workers: '0' is below 1 (expected an integer >= 1)"),
    (["--contenders", "passive,bogus"], "unknown contender 'bogus'"),
    (["--contenders", ","], "no contender selected"),
])
def test_every_bad_report_option_is_one_line_naming_it(argv, text, tmp_path, capsys, no_work):
    assert exit_code(rep.main, [*QUICK_REPORT, *argv, "--out", str(tmp_path / "o")]) == 2
    assert text in one_error_line(capsys)


@pytest.mark.parametrize("exc, code, name", [(KeyboardInterrupt, 130, "SIGINT"),
                                             (Terminated, 143, "SIGTERM")])
def test_an_interrupted_report_is_one_line_and_writes_nothing(exc, code, name, tmp_path,
                                                              capsys, monkeypatch):
    (tmp_path / rp.REPORT_NAME).write_bytes(b"%PDF earlier")

    def interrupted(*args, **kwargs):
        raise exc()
    monkeypatch.setattr(report_build, "collect_report", interrupted)
    assert run_main(rep.main, [*QUICK_REPORT, "--out", str(tmp_path)]) == code
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"interrupted ({name}): the report was not "
                                               "written"), err
    assert (tmp_path / rp.REPORT_NAME).read_bytes() == b"%PDF earlier"


@pytest.mark.slow
def test_sigterm_to_a_running_report_is_one_line_and_writes_no_report(tmp_path):
    out = tmp_path / "out"
    rc, err = signal_once_working("analysis.report",
                                  ["--quick", "--no-cache", "--out", str(out)])
    assert rc == 143, err
    lines = message_lines(err)
    assert len(lines) == 1 and lines[0].startswith("interrupted (SIGTERM): the report was not "
                                                   "written"), lines
    assert not (out / rp.REPORT_NAME).exists() and not (out / rp.MANIFEST).exists()
