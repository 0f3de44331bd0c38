"""Where every sweep run starts: the contender's rest state for the run's parameters.

An ABCF vehicle whose ZE centre ``c4`` is not 0 commands a force at zero
error and settles away from the zero state; started at zero, its start-up
transient would be counted in J. So every sweep run starts at the
contender's own equilibrium on a flat road for the run's plant parameters
(the rest state depends on them: the spring rates, the masses, the
actuator). :func:`rest_states` finds it with the sweep's own compiled
runner, for every distinct parameter set of a batch at once: from the zero
state, flat-road runs of one chunk (:data:`model.integrator.CHUNK_STEPS`
steps) each, until no state moves by more than
:data:`analysis.contenders.REST_TOLERANCE` from one chunk's end to the
next, for at most :data:`analysis.contenders.MAX_REST_TIME` of road
(``docs/sweeps.md``, "Start at rest"). A parameter set that does not settle
(a limit cycle, a drift) starts from the zero state and is counted in
:attr:`analysis.sweeps.results.SweepCosts.at_rest`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Sequence

import numpy as np

from model.parameters import Parameters
from model.roads.profile import RoadProfile

from analysis.contenders import MAX_REST_TIME, REST_TOLERANCE

if TYPE_CHECKING:  # pragma: no cover
    from model.compute.batch import BatchCostRunner

__all__ = ["REST_METHOD", "rest_key", "rest_states"]

REST_METHOD = "flat road from zero, one chunk at a time, until no state moves by the tolerance"
"""How the start of a sweep run is found (part of the sweep cache key)."""


def rest_key() -> dict[str, object]:
    """What defines the start of every sweep run (in the cache key).

    Returns
    -------
    dict
        The start (``"rest"``), :data:`REST_METHOD`, the tolerance and the
        longest settling time [s].
    """
    return {"start": "rest", "method": REST_METHOD, "tolerance": REST_TOLERANCE,
            "max_time_s": MAX_REST_TIME}


def rest_states(runner: "BatchCostRunner", parameters: Sequence[Parameters], dt: float
                ) -> tuple[np.ndarray, np.ndarray]:
    """The rest state of the runner's vehicle for each parameter set.

    Parameters
    ----------
    runner : BatchCostRunner
        The contender's compiled runner (its controller at its own theta).
    parameters : sequence of Parameters
        One per run; equal sets are settled once.
    dt : float
        Step of the runs [s] (the rest state of the plant is one of the RK4
        map for every step; the sweep's own step is used).

    Returns
    -------
    states : ndarray, shape (n, nx)
        Rest state of each run (zeros where it did not settle).
    settled : ndarray of bool, shape (n,)
        Whether each run's parameter set settled.
    """
    params = list(parameters)
    keys = [np.asarray(p.to_vector(), float).tobytes() for p in params]
    distinct = list(dict.fromkeys(keys))
    first = {k: params[keys.index(k)] for k in distinct}
    steps = runner.stepper.n_steps
    t = np.arange(steps) * dt
    flat = RoadProfile(t, np.zeros((steps, 4)), np.zeros((steps, 4)), "flat")
    nx = runner.plant.nx
    x = np.zeros((len(distinct), nx))
    settled = np.zeros(len(distinct), bool)
    open_ = np.arange(len(distinct))
    for _ in range(max(1, int(np.ceil(MAX_REST_TIME / (steps * dt))))):
        batch = runner.run(flat, [first[distinct[i]] for i in open_], x0=x[open_])
        new = batch.final_state
        ok = np.all(np.isfinite(new), axis=1)
        moved = np.where(ok, np.max(np.abs(new - x[open_]), axis=1, initial=0.0), np.inf)
        x[open_[ok]] = new[ok]
        done = moved <= REST_TOLERANCE
        settled[open_[done]] = True
        open_ = open_[~done & ok]
        if open_.size == 0:
            break
    x[~settled] = 0.0
    index = {k: i for i, k in enumerate(distinct)}
    rows = [index[k] for k in keys]
    return x[rows], settled[rows]
