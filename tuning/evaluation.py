"""Evaluating centres in the training loop: the closed-loop outputs of tuned or paper
centres, their composite-cost terms, and the label of the cost a run minimised
(docs/tuning.md).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from model.controllers.abcf import CONTROLLED_POINTS
from model.workbench.files import jsonable
from model.roads.profile import RoadProfile, time_grid

from tuning.closed_loop import TrainingLoop
from tuning.costs import TERM_NAMES, CompositeCost, CostWeights
from tuning.settings import EVALUATED_OUTPUTS, SETTLE_TIME

__all__ = ["evaluate_centres", "composite_summary", "cost_label"]


def composite_summary(composite: CompositeCost, candidate: np.ndarray) -> dict[str, Any]:
    """The composite cost of the reported result, per controller, and every term over the
    training set (vehicle level: mean of the five controllers), for ``stats``.

    Parameters
    ----------
    composite : CompositeCost
        The run's composite cost.
    candidate : ndarray
        The reported result: centres (5, 7) [N] or an LQR decision vector.

    Returns
    -------
    dict
        ``final_composite_cost`` (per controller), ``final_cost_terms`` (by term) and
        ``training_simulations_per_candidate``.
    """
    cost, batch = composite.costs([candidate])
    terms = composite.objectives(batch, TERM_NAMES)[0]
    return {"final_composite_cost": jsonable(cost[0]),
            "final_cost_terms": {n: float(v) for n, v in zip(TERM_NAMES, terms)},
            "training_simulations_per_candidate": composite.training.size}


def cost_label(objective: str, cost: CostWeights | None = None) -> str:
    """Axis label of a cost of this objective (and composite cost, if not the paper's).

    Parameters
    ----------
    objective : {"normalised", "raw"}
        The run's objective.
    cost : CostWeights, optional
        The run's composite cost.

    Returns
    -------
    str
        The label.
    """
    if cost is not None and cost != CostWeights():
        return f"composite cost ({cost.text}) / passive"
    return "ISE / passive ISE" if objective == "normalised" else "ISE [m^2 s]"


def evaluate_centres(loop: TrainingLoop, centres: np.ndarray, settle: float = SETTLE_TIME
                     ) -> dict[str, Any]:
    """Closed-loop figures of one set of centres on the training road.

    Returns ISE and peak of each controlled output with the ratio to
    passive, and the rest offset: where the corners settle on a flat road
    after ``settle`` seconds [m] (a free ``c4`` can build in a static bias).

    Parameters
    ----------
    loop : TrainingLoop
        The compiled closed loop (its training road and parameters).
    centres : ndarray, shape (5, 7)
        Output centres [N]; for an LQR loop its decision vector.
    settle : float
        Time on the flat road before the rest offset is read [s].

    Returns
    -------
    dict
        ``outputs`` (per output of :data:`EVALUATED_OUTPUTS`: ``ise``, ``peak`` and ``rms`` in
        the output's unit, m or rad for pitch and roll (ISE: its square times s), the passive
        vehicle's and the reductions [-]), ``rest_offset`` [m] per controlled point and the
        run's ``flags``.
    """
    res = loop.simulate(centres)
    passive = loop.passive_response()
    out: dict[str, Any] = {"outputs": {}}
    for name in EVALUATED_OUTPUTS:
        a, p = res.metrics([name])[name], passive.metrics([name])[name]
        out["outputs"][name] = {
            "ise": a["ise"], "passive_ise": p["ise"], "ise_reduction": 1 - a["ise"] / p["ise"],
            "peak": a["peak"], "passive_peak": p["peak"],
            "peak_reduction": 1 - a["peak"] / p["peak"],
            "rms": a["rms"], "passive_rms": p["rms"]}
    flat = _flat_road(loop.road.dt, settle)
    rest = loop.simulate(centres, road=flat)
    out["rest_offset"] = {n: float(rest.output(n)[-1]) for n in CONTROLLED_POINTS}
    out["flags"] = res.flags()
    return out


def _flat_road(dt: float, duration: float) -> RoadProfile:
    t = time_grid(duration, dt)
    return RoadProfile(t, np.zeros((t.size, 4)), np.zeros((t.size, 4)), "flat")
