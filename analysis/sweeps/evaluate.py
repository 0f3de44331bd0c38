"""One batch: the points of a sweep (or some of them) for one contender.

The same function runs on this machine (:mod:`analysis.sweeps.run`) and on a
Dask worker (:mod:`analysis.sweeps.distributed`), so both give the same
numbers.
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING, Sequence

import numpy as np

from model.roads import RoadProfile

from .results import SweepCosts
from .spec import Items, SweepSpec

if TYPE_CHECKING:  # pragma: no cover
    from model.batch import BatchCostRunner

__all__ = ["evaluate_sweep"]


def evaluate_sweep(spec: SweepSpec, runner: "BatchCostRunner", contender: str = "",
                   indices: Sequence[int] | None = None) -> SweepCosts:
    """Run the points of a sweep (or some of them) in one batch.

    Parameters
    ----------
    spec : SweepSpec
    runner : BatchCostRunner
        Integrating :data:`analysis.sweeps.spec.SIGNALS`
        (:meth:`analysis.sweeps.ContenderSpec.cost_runner`).
    contender : str
        Label stored in the result.
    indices : sequence of int, optional
        Points to run (default: all), in this order.

    Returns
    -------
    SweepCosts
        Rejected runs have ``ise = inf`` and a flag; nothing is raised for them.
    """
    idx = list(range(spec.n)) if indices is None else [int(i) for i in indices]
    t0 = time.perf_counter()
    roads: dict[Items, RoadProfile] = {}
    for i in idx:
        key = spec.points[i].road
        if key not in roads:
            roads[key] = spec.road.build(key)
    road_list = [roads[spec.points[i].road] for i in idx]
    params = [spec.parameters(i) for i in idx]
    tx = [spec.points[i].torque_x for i in idx]
    ty = [spec.points[i].torque_y for i in idx]
    batch = runner.run(road_list, params, None, tx, ty)
    n_samples = road_list[0].t.size
    return SweepCosts(
        sweep=spec.name, contender=contender, h=road_list[0].dt,
        ise=np.asarray(batch.ise, float), peak=np.asarray(batch.peak, float),
        pressure_ratio=np.asarray(batch.pressure_ratio, float),
        saturated_fraction=np.asarray(batch.saturated_steps, float) / n_samples,
        clamped_fraction=np.asarray(batch.clamped_steps, float) / n_samples,
        diverged=np.asarray(batch.diverged, bool), overpressure=np.asarray(batch.overpressure, bool),
        wall_time=time.perf_counter() - t0)
