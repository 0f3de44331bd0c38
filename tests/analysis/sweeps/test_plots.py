"""Tests of the pages of sweeps.pdf (analysis.sweeps.plots)."""

from __future__ import annotations

import numpy as np
import pytest

from analysis import sweeps as sw
from analysis.sweeps import SweepSettings, define_sweeps
from model.workbench.figures import CONTENDER_COLOURS, page_problems

NAMES = ("passive", "ABCF", "LQR")


def _result() -> sw.SweepsResult:
    """Every sweep with 2 points (--quick-style), made-up costs, some runs rejected."""
    specs = define_sweeps("all", SweepSettings.quick(points=2, uncertainty_points=2,
                                                     monte_carlo=2))
    rng = np.random.default_rng(0)
    costs = {}
    for s in specs:
        costs[s.name] = {}
        for k, c in enumerate(NAMES):
            ise = rng.uniform(1e-4, 1e-3, (s.n, len(sw.SIGNALS))) / (1 + k)
            z = np.zeros(s.n)
            diverged = np.zeros(s.n, bool)
            if s.name in ("fig13b", "spring") and c != "passive":
                diverged[-1] = True  # a diverged run: J = inf
            costs[s.name][c] = sw.SweepCosts(s.name, c, s.road.dt, ise, ise, z, z, z, diverged)
    return sw.SweepsResult(specs, NAMES, {}, costs)


@pytest.fixture(scope="module")
def pages():
    return sw.sweep_figures(_result())


def test_every_page_of_sweeps_pdf_fits(pages):
    assert [t for t, _ in pages] == [
        "Fig. 13 a-d: robustness sweeps", "Fig. 13 a-d relative to passive",
        "Parametric uncertainty sweeps", "Parametric uncertainty relative to passive",
        "Monte Carlo over combined uncertainty", "Valve capacity sweeps",
        "Valve capacity relative to passive"]
    for title, fig in pages:
        assert page_problems(fig) == [], title


def test_legends_sit_beside_their_panels_in_the_contenders_colours(pages):
    """No panel's legend lies over the panel (it could cover a point), and every contender
    has the colour it has in every figure of the workbench."""
    from matplotlib.colors import to_hex
    for title, fig in pages:
        renderer = fig.canvas.get_renderer()
        for ax in fig.axes:
            legend = ax.get_legend()
            if legend is not None:
                assert not legend.get_window_extent(renderer).overlaps(ax.bbox), title
            for line in ax.get_lines():
                if line.get_label() in NAMES:
                    assert to_hex(line.get_color()) == to_hex(
                        CONTENDER_COLOURS[line.get_label()]), title


def _panel(fig, title):
    (ax,) = [a for a in fig.axes if a.get_title() == title]
    return ax


def test_rejected_runs_have_no_cost_and_sit_in_their_own_strip(pages):
    """A rejected run is an x in a strip labelled 'rejected', never a point on the J axes."""
    result = _result()
    fig = pages[0][1]
    spec = result.spec("fig13b")
    ax = _panel(fig, spec.title)
    for line in ax.get_lines():
        if line.get_label() in ("ABCF", "LQR"):
            assert np.array_equal(line.get_xdata(), [spec.values[0]])  # the finite point only
            assert np.all(np.isfinite(line.get_ydata()))
    strips = [a for a in fig.axes if a.get_ylabel() == "rejected"]
    assert len(strips) == 1 and strips[0].get_shared_x_axes().joined(strips[0], ax)
    marks = [line for line in strips[0].get_lines() if line.get_marker() == "x"]
    assert sorted(np.concatenate([m.get_xdata() for m in marks]).tolist()) == \
        [spec.values[1]] * 2
    assert [t.get_text() for t in strips[0].get_yticklabels()] == ["ABCF", "LQR"]
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "ABCF: 1 of 2 rejected (diverged)" in legend
    # a panel without rejections has no strip and its own x label
    a = _panel(fig, result.spec("fig13a").title)
    assert a.get_xlabel() == "road amplitude [m]"
    assert len(strips) == 1

