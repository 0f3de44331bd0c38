"""analysis.sweeps.evaluate: a sweep evaluated in chunks gives the same numbers."""

from __future__ import annotations

import numpy as np

from analysis import sweeps as sw
from analysis.sweeps import SweepSettings, define_sweeps


def test_chunked_calls_give_the_same_numbers(passive_runner, monkeypatch):
    (spec,) = define_sweeps(["fig13c"], SweepSettings.quick(points=5, duration=1.0))
    whole = sw.evaluate_sweep(spec, passive_runner)
    monkeypatch.setattr(sw.evaluate, "POINTS_PER_CALL", 2)
    split = sw.evaluate_sweep(spec, passive_runner)
    for k in ("ise", "peak", "pressure_ratio", "saturated_fraction", "diverged"):
        assert np.array_equal(getattr(whole, k), getattr(split, k)), k
