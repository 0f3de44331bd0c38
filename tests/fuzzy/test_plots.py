"""Figures return a Figure, write only when asked."""

import numpy as np
import pytest
from matplotlib.figure import Figure

from fuzzy.plots import output_display_half_width, plot_control_surface, plot_memberships
from fuzzy.settings import FuzzySettings

TABLE_3 = [0.0, -30.1142, -220.6008, -0.0382, 220.4156, 29.7895, 0.0]


def test_memberships_figure(tmp_path):
    fig = plot_memberships(TABLE_3)
    assert isinstance(fig, Figure) and len(fig.axes) == 2
    assert len(fig.axes[0].lines) == 7
    assert len([ln for ln in fig.axes[1].lines if len(ln.get_xdata()) == 3]) == 7
    path = tmp_path / "mf.png"
    plot_memberships(path=path)
    assert path.stat().st_size > 0


@pytest.mark.parametrize("kind", ["surface", "contour"])
def test_control_surface_figure(tmp_path, kind):
    path = tmp_path / f"surface_{kind}.png"
    fig = plot_control_surface(TABLE_3, gains=(25.0, 4.0), n=21, kind=kind, path=path)
    assert isinstance(fig, Figure)
    assert path.stat().st_size > 0


def test_plot_arguments_validated():
    with pytest.raises(ValueError, match="kind"):
        plot_control_surface(TABLE_3, kind="wireframe")
    with pytest.raises(ValueError, match="gains"):
        plot_control_surface(TABLE_3, gains=(1.0, 0.0))
    with pytest.raises(ValueError, match="7 entries"):
        plot_memberships([1.0, 2.0])
    plot_control_surface(TABLE_3, settings=FuzzySettings("min", "min", "mom"), n=5)


def test_display_width():
    assert output_display_half_width(np.linspace(-3, 3, 7)) == pytest.approx(1.0)
    assert output_display_half_width(np.zeros(7)) == 1.0


def test_no_legend_covers_a_set_and_output_sets_never_overlap():
    """The input legend lies wholly above membership 1; the output sets are one row each,
    so sets whose centres cross or coincide (tuned centres) stay apart, and the row's
    label names the set and its centre."""
    crossing = [-329.3, -500.0, -459.0, 0.0, 459.0, 500.0, 329.3]
    fig = plot_memberships(crossing)
    fig.draw_without_rendering()
    ax_in, ax_out = fig.axes
    box = ax_in.get_legend().get_window_extent()
    assert box.y0 > ax_in.transData.transform((0.0, 1.0))[1]
    tops = [max(ln.get_ydata()) for ln in ax_out.get_lines() if len(ln.get_ydata()) == 3]
    bottoms = [min(ln.get_ydata()) for ln in ax_out.get_lines() if len(ln.get_ydata()) == 3]
    assert all(t < b for t, b in zip(tops, bottoms[1:]))      # a row ends below the next
    assert [t.get_text() for t in ax_out.get_yticklabels()][:2] == ["NB (-329.3 N)",
                                                                    "NM (-500 N)"]
