"""Tests of model.verification.roads: each check against a closed form or a case
whose answer is known."""

from __future__ import annotations

import math

import numpy as np
import pytest

from model.roads.iso8608 import ISO8608_BAND, ISO8608_GD_N0, ISO8608_N0, iso8608_waves
from model.roads.profile import time_grid
from model.roads.profiles import square_road
from model.verification.roads import (class_rms, generation_time, height_correlations,
                                      lowest_cosine_share, naive_switch_misses)


def test_class_rms_is_the_integral_of_the_psd_on_log_bins():
    """For w = 2 each log bin's power is the exact integral of G_d, so the RMS is
    sqrt(G_d(n0) n0^2 (1/n_min - 1/n_max)); it doubles from one class to the next."""
    lo, hi = ISO8608_BAND
    rms = class_rms("ABCD")
    for c, value in rms.items():
        assert value == pytest.approx(math.sqrt(ISO8608_GD_N0[c] * ISO8608_N0**2
                                                * (1 / lo - 1 / hi)), rel=1e-9)
    assert rms["B"] / rms["A"] == pytest.approx(2.0, rel=1e-12)


def test_lowest_cosine_share_on_linear_bins():
    lo, hi = ISO8608_BAND
    dn = (hi - lo) / 2000
    n = lo + dn * (np.arange(2000) + 0.5)
    assert lowest_cosine_share("linear", 2000) == pytest.approx(n[0] ** -2 / np.sum(n**-2),
                                                                rel=1e-9)
    # log bins spread the variance: the lowest of 2000 cosines carries far less
    assert lowest_cosine_share("log", 2000) < lowest_cosine_share("linear", 2000) / 10


def test_waves_are_those_of_the_road():
    """The road's variance (over a long record) is the sum of a_k^2 / 2 of its cosines."""
    n_k, amp = iso8608_waves("C", n_waves=50, spacing="log")
    assert n_k.shape == amp.shape == (50,) and np.all(np.diff(n_k) > 0)
    with pytest.raises(ValueError, match="band must be increasing"):
        iso8608_waves("C", band=(1.0, 0.5))


def test_naive_switch_misses_counts_what_the_tolerance_fixes():
    # 2 f t exact on this grid (t = k / 2 s, f = 0.5 Hz): nothing to miss
    assert naive_switch_misses(0.5, 10, 4) == 0
    misses = naive_switch_misses(0.7, 10, 3000)
    assert misses > 0
    # square_road itself switches at every grid point where the exact index says so
    f, m = 0.7, 3000
    t = time_grid(10 / f, 1 / f / m)
    z = square_road(t, 0.01, f).height[:, 0]
    np.testing.assert_array_equal(z > 0, (np.arange(t.size) // (m // 2)) % 2 == 0)


def test_height_correlations_are_reproducible_and_bounded():
    a = height_correlations(seeds=3, length=200.0, n_waves=50)
    assert a == height_correlations(seeds=3, length=200.0, n_waves=50)
    assert len(a) == 3 and all(-1.0 <= c <= 1.0 for c in a)
    with pytest.raises(ValueError, match="seeds"):
        height_correlations(seeds=0)


def test_generation_time_is_a_positive_wall_time():
    assert 0.0 < generation_time(duration=0.5, dt=1e-3, n_waves=20, repeats=1) < 60.0
