"""The tuning report: every page fits the page, built without pyplot."""

import sys

import numpy as np
import pytest

from model.workbench.figures import overflowing_text, page_problems
from tuning.job import run_job
from tuning.report import plot_convergence, report_pages, write_report
from tuning.settings import TuningSettings
from tuning.tune import final_costs


@pytest.fixture(scope="module")
def job(short_loop):
    return run_job(TuningSettings(n_food=2, cycles=1, periods=0.5), loop=short_loop)


@pytest.fixture(scope="module")
def pages(job):
    return report_pages(job)


def test_every_page_fits(pages):
    assert len(pages) == 6
    for k, fig in enumerate(pages, 1):
        assert page_problems(fig) == [], f"page {k}"


def test_equal_colonies_stay_visible_and_output_sets_apart(job, pages):
    """A colony whose curve equals an earlier one's (left and right of the main job) is
    drawn dashed over it and says so; the output sets are drawn one row each."""
    history = np.repeat(job.result.history, [2, 0, 2, 0, 1], axis=1)   # 1 = 2, 3 = 4
    fig = plot_convergence(history, "ISE / passive ISE", history[-1])
    lines = {ln.get_label(): ln for ln in fig.axes[0].get_lines()}
    assert [lines[f"controller {i} (P{i})"].get_linestyle() for i in (1, 3, 5)] == ["-"] * 3
    assert [lines[f"controller {i} (P{i}) = {i - 1}"].get_linestyle() for i in (2, 4)] == [
        "--"] * 2
    assert page_problems(fig) == []
    out = pages[4].axes[1]
    rows = [ln.get_ydata() for ln in out.get_lines() if len(ln.get_ydata()) == 3]
    assert [r[0] for r in rows] == list(range(7))        # each set on its own baseline
    assert out.get_legend() is None
    assert [t.get_text().split()[0] for t in out.get_yticklabels()] == [
        "NB", "NM", "NS", "ZE", "PS", "PM", "PB"]


def test_long_status_line_is_wrapped_not_clipped(job):
    fig = report_pages(job, summary="x " * 400)[0]
    assert overflowing_text(fig) == []


def test_convergence_shows_the_reported_result(job):
    final = final_costs(job.result)
    np.testing.assert_allclose(final, job.result.ise / job.result.passive_ise)
    fig = plot_convergence(job.result.history, "ISE / passive ISE", final)
    _, side = fig.axes
    shown = np.concatenate([c.get_offsets()[:, 1] for c in side.collections])
    np.testing.assert_array_equal(np.sort(shown),
                                  np.sort(np.concatenate([job.result.history[-1], final])))
    assert "five bests simulated together" in fig.get_suptitle()
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "reported: the five bests simulated together" in labels


def test_responses_page_has_passive_and_road(pages):
    fig = pages[2]
    labels = {t.get_text() for t in fig.legends[0].get_texts()}
    assert {"passive", "road height", "best after last cycle"} <= labels


def test_report_pdf_has_every_page(job, tmp_path):
    import re
    path = write_report(tmp_path / "abc_report.pdf", job)
    assert len(re.findall(rb"/Type\s*/Page[^s]", path.read_bytes())) == 6


@pytest.mark.slow
def test_report_module_does_not_import_pyplot():
    import subprocess
    code = ("import sys, tuning.report, tuning.abc, fuzzy.plots; "
            "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot imported'")
    subprocess.run([sys.executable, "-c", code], check=True)
