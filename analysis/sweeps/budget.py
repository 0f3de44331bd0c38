"""What a sweep run needs in memory, estimated before anything is allocated.

A run's memory grows with the samples of its roads (duration / step) times
the roads and disturbance blocks a batch holds at once, plus a little per
point (specifications, cache-key text, results, table rows). A request such
as ``--duration 1e9`` or ``--monte-carlo 100000000`` is refused with one line
that says how much it needs, instead of allocating until the machine fails.
The constants below are deliberately generous upper bounds of what
:mod:`model.roads` and :meth:`model.compute.batch.BatchCostRunner.run` allocate.
"""

from __future__ import annotations

from typing import Iterable

from model.workbench.memory import check_bytes

__all__ = ["POINTS_PER_CALL", "ROADS_KEPT", "ROAD_BYTES_PER_SAMPLE",
           "BLOCK_BYTES_PER_SAMPLE", "POINT_BYTES", "batch_bytes", "check_memory"]

POINTS_PER_CALL = 32
"""Points per :meth:`model.compute.batch.BatchCostRunner.run` call
(:func:`analysis.sweeps.evaluate_sweep`): a call holds at most this many
roads and disturbance blocks, and a SIGINT or SIGTERM stops a sweep within
one call."""

ROADS_KEPT = 8
"""Road profiles :class:`analysis.sweeps.RoadSpec` keeps for reuse (``lru_cache``)."""

ROAD_BYTES_PER_SAMPLE = 8 * 9 * 3
"""One road profile per sample [bytes]: time, four heights and four rates
(float64), times 3 for the generator's temporaries and copies."""

BLOCK_BYTES_PER_SAMPLE = 8 * 11 * 3
"""One disturbance block of a batch per sample [bytes]: 11 rows (float64),
stacked, padded and transposed (3 copies)."""

POINT_BYTES = 4096
"""Per point of a sweep [bytes]: its specification, its share of the cache
key, result arrays, CSV rows and plot data."""


def batch_bytes(n_samples: float, n_points: int, own_road: bool, own_block: bool) -> float:
    """Estimated peak memory of one sweep's batch [bytes].

    Parameters
    ----------
    n_samples : float
        Samples of each road (duration / step + 1).
    n_points : int
        Points of the sweep.
    own_road : bool
        Each point has its own road (else all share one).
    own_block : bool
        Each point has its own disturbance block (its own road or torque;
        else one block is shared).

    Returns
    -------
    float
        The estimate [bytes].
    """
    per_call = min(int(n_points), POINTS_PER_CALL)
    roads = (per_call if own_road else 1) + ROADS_KEPT
    blocks = per_call if own_block else 1
    return (float(n_samples) * (roads * ROAD_BYTES_PER_SAMPLE + blocks * BLOCK_BYTES_PER_SAMPLE)
            + float(n_points) * POINT_BYTES)


def check_memory(needs: Iterable[tuple[str, float]], limit: float | None = None) -> float:
    """Refuse a run whose largest batch would need more than ``limit`` bytes.

    Parameters
    ----------
    needs : iterable of (str, float)
        Sweep name and estimated bytes of its batch (:func:`batch_bytes`).
        Batches run one after the other, so the largest one counts.
    limit : float
        Bytes (default :func:`model.workbench.memory.memory_limit`: half the machine's
        memory, or ``$ABCF_MEMORY_LIMIT_GIB``, the limit every command uses).

    Returns
    -------
    float
        The largest need [bytes].

    Raises
    ------
    ValueError
        Naming the sweep, what it needs and the limit
        (:func:`model.workbench.memory.check_bytes`).
    """
    worst_name, worst = "", 0.0
    for name, n in needs:
        if n > worst:
            worst_name, worst = name, float(n)
    return check_bytes(f"sweep {worst_name}", worst,
                       "use a shorter duration, fewer points, uncertainty_points or "
                       "monte_carlo, or fewer sweeps", limit,
                       settings=("duration", "points", "uncertainty_points", "monte_carlo"))
