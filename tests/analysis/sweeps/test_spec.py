"""Tests of analysis.sweeps.spec: settings, names, the sweeps' points and roads."""

from __future__ import annotations

import numpy as np
import pytest

from analysis import sweeps as sw
from analysis.sweeps import SweepSettings, define_sweeps, select_sweeps
from model.roads.profiles import training_road


def test_unknown_sweep_and_empty_range_raise_clear_errors():
    with pytest.raises(ValueError, match=r"unknown sweep 'fig14'; valid names: fig13a"):
        select_sweeps("fig13a,fig14")
    assert select_sweeps("fig13") == sw.FIG13_SWEEPS
    assert select_sweeps("all") == sw.SWEEP_NAMES
    with pytest.raises(ValueError, match="empty range 0.1 .. 0.01 m"):
        SweepSettings(amplitude_range=(0.1, 0.01))
    with pytest.raises(ValueError, match="torque_range: empty range 10000 .. 10000 N m"):
        SweepSettings(torque_range=(1e4, 1e4))
    with pytest.raises(ValueError, match="points must be an integer >= 1, got 0"):
        SweepSettings(points=0)
    with pytest.raises(ValueError, match="montecarlo: empty range"):
        define_sweeps(["montecarlo"], SweepSettings(monte_carlo=0))
    with pytest.raises(ValueError, match="unknown contender 'pid'"):
        sw.contender_specs(["passive", "pid"])


@pytest.mark.parametrize("changes, text", [
    ({"duration": -1.0}, "duration must be positive, got -1.0 s"),
    ({"fade_in": -0.5}, "fade_in must be non-negative, got -0.5 s"),
    ({"distribution": "cauchy"}, "distribution must be one of 'uniform', 'normal'"),
    ({"point5": "wheel"}, "point5 must be 'seat' (z_us5) or 'body' (z_s5)"),
    ({"factor_range": (0.0, 1.3)}, "factor_range must be positive"),
    ({"mu_range": (-1.0, 200.0)}, "mu_range must be non-negative"),
    ({"seed": 1.5}, "seed must be an integer >= 0, got 1.5"),
])
def test_settings_name_the_bad_value(changes, text):
    with pytest.raises(ValueError, match=text.replace("(", r"\(").replace(")", r"\)")):
        SweepSettings(**changes)


def test_quick_settings_and_explicit_changes():
    q = SweepSettings.quick(points=2)
    assert (q.points, q.uncertainty_points, q.monte_carlo, q.duration, q.training_periods) == \
        (2, 3, 4, 10.0, 1.0)


def test_uncertainty_road_is_the_training_road():
    """The uncertainty sweeps run on model.roads.profiles.training_road's grid, to the bit."""
    (spec,) = define_sweeps(["spring"], SweepSettings(uncertainty_points=3))
    road, ref = spec.road.build(), training_road()
    assert road.dt == ref.dt and np.array_equal(road.t, ref.t)
    assert np.array_equal(road.height, ref.height) and np.array_equal(road.rate, ref.rate)
    assert spec.values == (0.7, 1.0, 1.3)
    assert [dict(p.overrides) for p in spec.points] == [{"spring_factor": v} for v in spec.values]


def test_sweep_points_carry_amplitude_torque_and_overrides():
    s = SweepSettings(points=3)
    a, c, d = define_sweeps(["fig13a", "fig13c", "fig13d"], s, {"k_s1": 21000.0})
    assert [dict(p.road)["amplitude"] for p in a.points] == pytest.approx([0.01, 0.055, 0.1])
    assert [p.torque_x for p in c.points] == [1000.0, 5500.0, 10000.0]
    assert all(p.torque_y == 0.0 for p in c.points)
    assert [p.torque_y for p in d.points] == [1000.0, 5500.0, 10000.0]
    assert a.parameters(0).to_flat()["k_s1"] == 21000.0
    with pytest.raises(ValueError):
        define_sweeps(["fig13a"], s, {"no_such_parameter": 1.0})


def test_monte_carlo_is_seeded_and_inside_the_ranges():
    s = SweepSettings(monte_carlo=5, seed=3, training_periods=0.5)
    (a,) = define_sweeps(["montecarlo"], s)
    (b,) = define_sweeps(["montecarlo"], s)
    (c,) = define_sweeps(["montecarlo"], SweepSettings(monte_carlo=5, seed=4))
    assert a.points == b.points and a.points != c.points
    draws = np.array([[v for _, v in p.overrides] for p in a.points])
    assert np.all((draws[:, :3] >= 0.7) & (draws[:, :3] <= 1.3))
    assert np.all((draws[:, 3] >= 0) & (draws[:, 3] <= 200))
    (n,) = define_sweeps(["montecarlo"], SweepSettings(monte_carlo=200, distribution="normal"))
    normal = np.array([[v for _, v in p.overrides] for p in n.points])
    assert np.all((normal[:, :3] >= 0.7) & (normal[:, :3] <= 1.3))
    assert abs(np.mean(normal[:, 0]) - 1.0) < 0.05 and 0.1 < np.std(normal[:, 0]) < 0.16
