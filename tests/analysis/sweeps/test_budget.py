"""analysis.sweeps.budget: the memory estimate of a sweep bounds what a batch allocates."""

from __future__ import annotations

import tracemalloc

import pytest

from analysis import sweeps as sw
from analysis.sweeps import SweepSettings, define_sweeps


def test_the_estimate_bounds_what_a_batch_allocates(passive_runner):
    """The estimate is an upper bound of the NumPy memory a batch really takes."""
    from analysis.sweeps.budget import batch_bytes
    from model.workbench.memory import FALLBACK_MEMORY_LIMIT
    settings = SweepSettings.quick(points=3, duration=5.0)
    for name in ("fig13a", "fig13c"):
        (spec,) = define_sweeps([name], settings)
        (estimate,) = sw.sweep_memory([name], settings)
        sw.spec._build_road.cache_clear()
        tracemalloc.start()
        try:
            sw.evaluate_sweep(spec, passive_runner)
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        assert estimate[1] > peak > 0.2 * estimate[1] / 10, (name, peak, estimate)
    with pytest.raises(ValueError, match="needs about"):
        define_sweeps(["fig13a"], settings, memory_limit=1e5)
    assert batch_bytes(20001, 10, True, True) < FALLBACK_MEMORY_LIMIT
