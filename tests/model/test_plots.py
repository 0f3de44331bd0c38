"""Response plots: traces are decimated for drawing only, keeping every extremum."""

import numpy as np

from model.plots import MAX_PLOT_POINTS, decimate_extrema, plot_responses
from model.roads import training_road
from model.simulation import simulate


def _check(y, max_points=MAX_PLOT_POINTS):
    idx = decimate_extrema(y, max_points)
    assert np.all(np.diff(idx) > 0) and idx[0] == 0 and idx[-1] == y.size - 1
    assert idx.size <= max_points + 2
    kept = y[idx]
    assert kept.max() == y.max() and kept.min() == y.min()
    return idx


def test_short_series_are_drawn_whole():
    y = np.sin(np.arange(500.0))
    np.testing.assert_array_equal(decimate_extrema(y), np.arange(500))


def test_every_bucket_keeps_its_extrema():
    rng = np.random.default_rng(1)
    y = rng.normal(size=9001)
    idx = _check(y)
    # each bucket's own minimum and maximum are kept, so the envelope is the series'
    size = -(-y.size // (MAX_PLOT_POINTS // 2))
    for start in range(0, y.size, size):
        seg = y[start:start + size]
        kept = y[idx[(idx >= start) & (idx < start + size)]]
        assert kept.max() == seg.max() and kept.min() == seg.min()


def test_a_single_spike_survives():
    y = np.zeros(100_003)
    y[77_777] = 5.0
    y[12_345] = -2.0
    idx = _check(y)
    assert 77_777 in idx and 12_345 in idx


def test_panels_draw_at_most_max_points_with_the_full_limits():
    road = training_road(3.0)
    res = simulate(road, active=False)
    fig = plot_responses({"passive": res}, ("z_s1", "z_c"), road=road)
    for ax in fig.axes[:2]:
        for line in ax.get_lines():
            assert len(line.get_xdata()) <= MAX_PLOT_POINTS + 2
    z = res.output("z_c") * 1e3
    line = fig.axes[1].get_lines()[0]
    assert line.get_ydata().max() == z.max() and line.get_ydata().min() == z.min()
    assert line.get_xdata()[0] == res.t[0] and line.get_xdata()[-1] == res.t[-1]
