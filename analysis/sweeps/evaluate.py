"""One batch: the points of a sweep (or some of them) for one contender.

The same function runs on this machine (:mod:`analysis.sweeps.run`) and on a
Dask worker (:mod:`analysis.sweeps.distributed`), so both give the same
numbers. The points go to the runner
:data:`analysis.sweeps.budget.POINTS_PER_CALL` at a time (each
run is independent, so the numbers do not depend on it): a SIGINT or SIGTERM
stops a long sweep within one call, and a call holds the disturbance blocks
of at most that many points. Every run starts at the contender's rest state
for its parameters (:func:`analysis.sweeps.rest.rest_states`), or, on request, from the
zero state (:mod:`analysis.sweeps.start` compares the two).
"""

from __future__ import annotations

import dataclasses
import time
from typing import TYPE_CHECKING, Sequence

import numpy as np

from model.roads.profile import RoadProfile

from analysis.sweeps.budget import POINTS_PER_CALL
from analysis.sweeps.rest import rest_states
from analysis.sweeps.results import SweepCosts
from analysis.sweeps.spec import Items, SweepSpec

if TYPE_CHECKING:  # pragma: no cover
    from model.compute.batch import BatchCostRunner

__all__ = ["evaluate_sweep"]


def evaluate_sweep(spec: SweepSpec, runner: "BatchCostRunner", contender: str = "",
                   indices: Sequence[int] | None = None, start_at_rest: bool = True
                   ) -> SweepCosts:
    """Run the points of a sweep (or some of them) in one batch.

    Parameters
    ----------
    spec : SweepSpec
        The sweep.
    runner : BatchCostRunner
        Integrating :data:`analysis.sweeps.spec.SIGNALS`
        (:meth:`analysis.sweeps.ContenderSpec.cost_runner`).
    contender : str
        Label stored in the result.
    indices : sequence of int, optional
        Points to run (default: all), in this order.
    start_at_rest : bool
        Start every run at the contender's rest state for its parameters (default);
        False starts it from the zero state (every run then counts as at rest).

    Returns
    -------
    SweepCosts
        Diverged runs have ``ise = inf`` and a flag; nothing is raised for them.
    """
    idx = list(range(spec.n)) if indices is None else [int(i) for i in indices]
    if not idx:
        raise ValueError(f"sweep {spec.name}: no point to evaluate")
    t0 = time.perf_counter()
    parts = [_evaluate_call(spec, runner, contender, idx[a:a + POINTS_PER_CALL], start_at_rest)
             for a in range(0, len(idx), POINTS_PER_CALL)]
    out = parts[0] if len(parts) == 1 else SweepCosts.concatenate(parts)
    return dataclasses.replace(out, wall_time=time.perf_counter() - t0)


def _evaluate_call(spec: SweepSpec, runner: "BatchCostRunner", contender: str,
                   idx: Sequence[int], start_at_rest: bool = True) -> SweepCosts:
    """One runner call: the points ``idx`` of a sweep."""
    roads: dict[Items, RoadProfile] = {}
    for i in idx:
        key = spec.points[i].road
        if key not in roads:
            roads[key] = spec.road.build(key)
    road_list = [roads[spec.points[i].road] for i in idx]
    params = [spec.parameters(i) for i in idx]
    tx = [spec.points[i].torque_x for i in idx]
    ty = [spec.points[i].torque_y for i in idx]
    if start_at_rest:
        x0, settled = rest_states(runner, params, road_list[0].dt)
    else:
        x0, settled = None, np.ones(len(idx), bool)
    batch = runner.run(road_list, params, None, tx, ty, x0=x0)
    n_samples = road_list[0].t.size
    return SweepCosts(
        sweep=spec.name, contender=contender, h=road_list[0].dt,
        ise=np.asarray(batch.ise, float), peak=np.asarray(batch.peak, float),
        pressure_ratio=np.asarray(batch.pressure_ratio, float),
        saturated_fraction=np.asarray(batch.saturated_steps, float) / n_samples,
        clamped_fraction=np.asarray(batch.clamped_steps, float) / n_samples,
        diverged=np.asarray(batch.diverged, bool),
        relief_fraction=np.asarray(batch.relief_steps, float) / n_samples,
        stop_fraction=np.asarray(batch.stop_steps, float) / n_samples,
        airborne_fraction=np.asarray(batch.airborne_steps, float) / n_samples,
        at_rest=settled)
