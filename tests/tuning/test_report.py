"""The tuning report: every page fits the page, built without pyplot."""

import sys

import numpy as np
import pytest

from model.workbench.figures import overflowing_text
from tuning.job import run_job
from tuning.report import plot_convergence, report_pages, write_report
from tuning.settings import TuningSettings
from tuning.tune import final_costs


@pytest.fixture(scope="module")
def job(short_loop):
    return run_job(TuningSettings(n_food=2, cycles=1, periods=0.5), loop=short_loop)


def test_every_page_fits(job):
    pages = report_pages(job)
    assert len(pages) == 6
    for k, fig in enumerate(pages, 1):
        assert overflowing_text(fig) == [], f"page {k}"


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


def test_responses_page_has_passive_and_road(job):
    fig = report_pages(job)[2]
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
