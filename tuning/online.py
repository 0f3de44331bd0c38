"""The paper's online training (eq. 19): one continuing simulation, period by period.

``python -m tuning.abc --training online`` (docs/tuning.md, "Online training").
The same colony as the offline mode (the ABC of :func:`tuning.optimisers.driver.minimize`,
the same settings, budget and seed) proposes centres; but every ABC evaluation is
one *training period* (one period, 3 000 steps, of the 0.3334 Hz square road)
of a single simulation that continues from the state where the previous
period ended. Before period ``k`` the colony's candidate ``x`` is turned into
the adaptation ``p(kT) = x - c(kT - T)`` on the output centres whose sets are
the consequents of rules that fired (strength > 0) at some sample of period
``k - 1`` (``active_set="period"``, the default) or at its last sample, one
integration step before the update (``active_set="sample"``, the paper's
``kT - T`` with ``T`` the sample time; :func:`active_samples`), and 0 on the
others; the controller's centres become, by eq. (19),

    c_m(kT) = c_m(kT - T) + p_m(kT),

the period is simulated with them, and its ISE per controller (divided by the
passive vehicle's ISE over the same period) scores the candidate. The centres
start at zero, as the paper's do.

:func:`active_centres` (the rules active over some samples) and :func:`eq19` are
the two pieces of the paper; :class:`OnlineObjective` is the offline
objective (:class:`tuning.objective.TuningObjective`) with its scoring
(:meth:`~tuning.objective.TuningObjective.score`) replaced by the continuing
simulation; :func:`tune_online` runs it through the offline driver,
:func:`tuning.tune.search_colonies` (checkpoint after every cycle, resume bit
for bit). :func:`tuning.settings.check_training` says which settings the
online training takes.
"""

from __future__ import annotations

import time
from collections import deque
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from model.controllers.abcf import CONTROLLED_POINTS, N_CENTRES, N_CONTROLLERS
from fuzzy.rules import RULE_TABLE
from model.feedback import CONTROLLED_RATES
from model.parameters import Parameters
from model.roads.profiles import training_road
from model.simulation import SimulationError, SimulationResult

from tuning.checkpoint import Checkpoint
from tuning.fingerprint import run_fingerprint
from tuning.closed_loop import TrainingLoop
from tuning.optimisers.state import ABCState
from tuning.settings import (ACTIVE_SETS, STATUS_NO_FINITE_COST, STATUS_OK, TuningSettings,
                             check_training)
from tuning.objective import TuningObjective
from tuning.tune import (TuningResult, controller_history, make_loop, search_colonies,
                         search_stats, seen_and_reported)

__all__ = ["FIGURE_PERIODS", "TRACE_STRIDE", "TRACE_OUTPUTS", "PASSIVE_PERIODS", "OnlineRecord",
           "active_centres", "active_samples", "active_count_stats", "eq19", "OnlineObjective",
           "tune_online"]

FIGURE_PERIODS = 7
"""Training periods shown at each end of the training (the paper's Figs 5-10)."""
TRACE_STRIDE = 5
"""Every this many steps are kept of a recorded period (5 ms: 600 samples a period)."""
TRACE_OUTPUTS = CONTROLLED_POINTS + ("z_c",)
"""Displacements recorded for the Figs 5-10 analogues: P1..P5 and the centre Pc [m]."""
PASSIVE_PERIODS = 16
"""Periods of the passive vehicle simulated from rest; later periods reuse the last one,
since the passive response is periodic to rounding by then (docs/tuning.md)."""


def active_centres(errors: np.ndarray, rates: np.ndarray, gains: np.ndarray) -> np.ndarray:
    """Output sets that are the consequent of a rule firing at some sample.

    A rule "IF e is set i AND de is set j" fires when both memberships are
    positive (for the product and the minimum AND alike), with the inputs
    scaled by the gains and saturated at the ends of the universe, computed
    as the controller computes them (:mod:`fuzzy.controller`).

    Parameters
    ----------
    errors, rates : ndarray, shape (N, 5)
        Controller inputs ``e`` [m] and ``de`` [m/s] of the five controllers.
    gains : ndarray, shape (2, 5)
        ``g_e`` [1/m] and ``g_de`` [s/m] of each controller.

    Returns
    -------
    ndarray of bool, shape (5, 7)
        ``True`` where output centre ``m`` of controller ``i`` belongs to an
        active rule.
    """
    errors, rates = np.atleast_2d(errors), np.atleast_2d(rates)
    half = (N_CENTRES - 1) // 2
    steps = np.arange(N_CENTRES - 1, dtype=float) - half + 1

    def fired(x: np.ndarray, g: float) -> np.ndarray:  # (N, 7): membership > 0
        # the controller's own arithmetic (fuzzy.controller: p = 3 g x, cumulative ramps),
        # so that an input on a set's foot gives exactly 0 there, as in the controller
        p = (float(half) * g) * x
        S = np.clip(steps[None, :] - p[:, None], 0.0, 1.0)
        mu = np.concatenate([S[:, :1], np.diff(S, axis=1), 1.0 - S[:, -1:]], axis=1)
        return mu > 0.0

    table = np.asarray(RULE_TABLE)
    out = np.zeros((N_CONTROLLERS, N_CENTRES), bool)
    for i in range(N_CONTROLLERS):
        fe, fd = fired(errors[:, i], gains[0, i]), fired(rates[:, i], gains[1, i])
        pairs = (fe.astype(np.int64).T @ fd.astype(np.int64)) > 0  # (7, 7): rule fired
        out[i, np.unique(table[pairs])] = True
    return out


def active_samples(steps: int, active_set: str) -> slice:
    """The samples of a training period whose fired rules make the active set of eq. (19).

    Parameters
    ----------
    steps : int
        Samples of the period (its steps; the next period starts after the last).
    active_set : {"period", "sample"}
        Every sample of the period (``period``: ``T`` = the training period),
        or the last one, one integration step before the update (``sample``:
        ``T`` = the sample time).

    Returns
    -------
    slice
        The samples (of ``0 .. steps - 1``) passed to :func:`active_centres`.

    Raises
    ------
    ValueError
        An ``active_set`` not in :data:`tuning.settings.ACTIVE_SETS`, or no samples.
    """
    if active_set not in ACTIVE_SETS:
        raise ValueError(f"active_set must be one of {', '.join(map(repr, ACTIVE_SETS))}, "
                         f"got {active_set!r}")
    if int(steps) < 1:
        raise ValueError(f"a training period has at least one sample, got {steps}")
    return slice(0, int(steps)) if active_set == "period" else slice(int(steps) - 1, int(steps))


def active_count_stats(counts: np.ndarray, active_set: str) -> dict[str, Any]:
    """The centres eq. (19) moved per update, over a run (``stats["active_centres"]``).

    Parameters
    ----------
    counts : ndarray of int, shape (updates,)
        Centres (of 35) moved before each training period
        (:attr:`OnlineRecord.active_count`).
    active_set : {"period", "sample"}
        The reading of the active set the run used.

    Returns
    -------
    dict
        ``active_set``, ``updates``, and the ``mean``, ``min`` and ``max`` count
        (``None`` when no period ran).
    """
    c = np.asarray(counts, int)
    if c.size == 0:
        return {"active_set": active_set, "updates": 0, "mean": None, "min": None, "max": None}
    return {"active_set": active_set, "updates": int(c.size), "mean": float(c.mean()),
            "min": int(c.min()), "max": int(c.max())}


def eq19(centres: np.ndarray, target: np.ndarray, active: np.ndarray
         ) -> tuple[np.ndarray, np.ndarray]:
    """Eq. (19): ``c(kT) = c(kT - T) + p(kT)`` with ``p`` nonzero only on active centres.

    Parameters
    ----------
    centres : ndarray, shape (5, 7)
        ``c(kT - T)`` [N].
    target : ndarray, shape (5, 7)
        The colony's candidate [N]: ``p = target - c`` on the active centres.
    active : ndarray of bool, shape (5, 7)
        :func:`active_centres` of the previous period (its samples :func:`active_samples`).

    Returns
    -------
    (ndarray, ndarray)
        ``c(kT)`` and ``p(kT)`` [N]; inactive centres are unchanged bit for bit.
    """
    p = np.where(active, np.asarray(target, float) - centres, 0.0)
    return centres + p, p


@dataclass(frozen=True)
class OnlineRecord:
    """What an online training leaves for its result file and figures.

    Attributes
    ----------
    periods : int
        Training periods simulated (= closed-loop simulations).
    period_cost : ndarray, shape (periods, 5)
        Each period's cost per controller (ISE / passive ISE of the period, or raw).
    active_count : ndarray, shape (periods,)
        Output centres (of 35) moved by eq. (19) before each period (the
        settings' ``active_set``).
    first, last : list of (int, ndarray of shape (n, 6))
        Period index and the displacements :data:`TRACE_OUTPUTS` [m] of the
        first and the last :data:`FIGURE_PERIODS` periods, every
        :data:`TRACE_STRIDE` steps.
    passive_first, passive_last : ndarray, shape (FIGURE_PERIODS, n, 6)
        The passive vehicle over the same periods [m].
    road : ndarray, shape (n,)
        The road height of a period [m] (the same every period), and ``t`` its
        time within the period [s].
    t : ndarray, shape (n,)
        Time within the period of each sample of ``road`` and the traces [s].
    final_centres_applied : ndarray, shape (5, 7)
        The controller's centres after the last period, before the colony's
        best was applied to the active rules (the result's centres).
    """

    periods: int
    period_cost: np.ndarray
    active_count: np.ndarray
    first: list
    last: list
    passive_first: np.ndarray
    passive_last: np.ndarray
    road: np.ndarray
    t: np.ndarray
    final_centres_applied: np.ndarray

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (the ``online`` entry of ``abc_result.json``).

        Returns
        -------
        dict
            Every attribute as JSON values.
        """
        return {"periods": self.periods, "trace_stride": TRACE_STRIDE,
                "trace_outputs": list(TRACE_OUTPUTS), "t": self.t.tolist(),
                "road": self.road.tolist(),
                "period_cost": self.period_cost.tolist(),
                "active_centres": self.active_count.tolist(),
                "first_periods": [k for k, _ in self.first],
                "first": [tr.T.tolist() for _, tr in self.first],
                "last_periods": [k for k, _ in self.last],
                "last": [tr.T.tolist() for _, tr in self.last],
                "passive_first": np.transpose(self.passive_first, (0, 2, 1)).tolist(),
                "passive_last": np.transpose(self.passive_last, (0, 2, 1)).tolist(),
                "final_centres_applied": self.final_centres_applied.tolist()}


class OnlineObjective(TuningObjective):
    """The offline objective with each candidate scored on the next training period.

    The candidates of one call are simulated one after another, each period
    starting from the state where the previous one ended, with centres moved
    by :func:`eq19`. A period that diverges costs inf and is rolled back (the
    next period starts again from its initial state and centres). The active
    set of the next update is that of the samples :func:`active_samples` of the
    period (``settings.active_set``).

    Parameters
    ----------
    loop : TrainingLoop
        The compiled ABCF closed loop.
    settings : TuningSettings
        The run's settings (checked for the online training).
    """

    def __init__(self, loop: TrainingLoop, settings: TuningSettings) -> None:
        super().__init__(loop, settings)
        self.period_road = training_road(1.0)
        self.n = self.period_road.t.size - 1  # steps of a period; the last sample starts the next
        names = loop.simulator.plant.output_names
        self._z = [names.index(n) for n in CONTROLLED_POINTS]
        self._v = [names.index(n) for n in CONTROLLED_RATES]
        self._trace = [names.index(n) for n in TRACE_OUTPUTS]
        self.x = np.zeros(loop.simulator.plant.nx)
        self.c = np.zeros((N_CONTROLLERS, N_CENTRES))
        self.active = active_centres(np.zeros((1, N_CONTROLLERS)), np.zeros((1, N_CONTROLLERS)),
                                     loop.settings.gains())  # at rest before the first period
        self.k = 0
        self.period_cost: list[list[float]] = []
        self.active_count: list[int] = []
        self.first: list[tuple[int, np.ndarray]] = []
        self.last: deque = deque(maxlen=FIGURE_PERIODS)
        self._passive_ise, self._passive_traces = self._passive()

    def _passive(self) -> tuple[np.ndarray, np.ndarray]:
        """ISE (PASSIVE_PERIODS, 5) and traces of the passive vehicle period by period."""
        from model.simulation import Simulator
        sim = Simulator(active=False, compile=self.loop.compile_options)
        x, ise, traces = None, [], []
        for _ in range(PASSIVE_PERIODS):
            res = sim.run(self.period_road, self.loop.parameters, x0=x)
            x = res.states[-1]
            ise.append(self._ise(res))
            traces.append(self._traces(res))
        return np.array(ise), np.array(traces)

    def _ise(self, res: SimulationResult) -> np.ndarray:
        z = res.outputs[:self.n][:, self._z]
        return np.sum(z ** 2, axis=0) * res.dt

    def _traces(self, res: SimulationResult) -> np.ndarray:
        return res.outputs[:self.n:TRACE_STRIDE][:, self._trace].copy()

    def passive_period(self, k: int) -> np.ndarray:
        """ISE per controller of the passive vehicle over period ``k`` [m^2 s].

        Parameters
        ----------
        k : int
            The period (0-based); beyond the periods computed, the last one's.

        Returns
        -------
        ndarray, shape (5,)
            The ISE of each controlled output [m^2 s].
        """
        return self._passive_ise[min(k, PASSIVE_PERIODS - 1)]

    def passive_traces(self, periods: list[int]) -> np.ndarray:
        """The passive displacements of these periods, shape (len, n, 6) [m].

        Parameters
        ----------
        periods : list of int
            The periods (0-based).

        Returns
        -------
        ndarray, shape (len(periods), n, 6)
            The displacements :data:`TRACE_OUTPUTS` [m], every :data:`TRACE_STRIDE` steps.
        """
        return np.array([self._passive_traces[min(k, PASSIVE_PERIODS - 1)] for k in periods])

    def score(self, centres: np.ndarray) -> np.ndarray:
        """Costs (S, 5) of S candidates, each on the next training period in turn.

        Parameters
        ----------
        centres : ndarray, shape (S, 5, 7)
            The candidates' target centres [N].

        Returns
        -------
        ndarray, shape (S, 5)
            Each period's cost per controller (``inf`` for a diverged period).
        """
        out = np.empty((centres.shape[0], N_CONTROLLERS))
        for s in range(centres.shape[0]):
            out[s] = self.period(centres[s])
        return out

    def period(self, target: np.ndarray) -> np.ndarray:
        """Simulate the next training period with eq. (19) towards ``target``; its cost.

        Parameters
        ----------
        target : ndarray, shape (5, 7)
            The candidate's centres [N], applied to the active rules by eq. (19).

        Returns
        -------
        ndarray, shape (5,)
            The period's ISE per controller, over the passive vehicle's of the same period with
            ``objective="normalised"`` (``inf`` when the period diverged).
        """
        c_new, _ = eq19(self.c, target, self.active)
        self.counts["simulations"] += 1
        self.active_count.append(int(self.active.sum()))
        try:
            res = self.loop.simulate(c_new, road=self.period_road, x0=self.x)
        except SimulationError:
            self.counts["rejected"] += 1
            self.counts["diverged"] += 1
            cost = np.full(N_CONTROLLERS, np.inf)
            self._record(cost, None)
            return cost
        if res.flags().get("pressure_peak_ratio", 0.0) > 1.0:
            self.counts["overpressure"] += 1
        z = res.outputs[:self.n][:, self._z]
        v = res.outputs[:self.n][:, self._v]
        ise = self._ise(res)
        scale = self.passive_period(self.k) if self.s.objective == "normalised" else 1.0
        cost = ise / scale
        self.x = res.states[-1].copy()
        self.c = c_new
        fired = active_samples(self.n, self.s.active_set)
        self.active = active_centres(-z[fired], -v[fired],  # the controller's e, de
                                     self.loop.settings.gains())
        self._record(cost, self._traces(res))
        return cost

    def _record(self, cost: np.ndarray, traces: np.ndarray | None) -> None:
        if traces is None:  # a rolled-back period: nothing of it is drawn
            traces = np.full((len(range(0, self.n, TRACE_STRIDE)), len(TRACE_OUTPUTS)), np.nan)
        self.period_cost.append(cost.tolist())
        if len(self.first) < FIGURE_PERIODS:
            self.first.append((self.k, traces))
        self.last.append((self.k, traces))
        self.k += 1

    # checkpoint ---------------------------------------------------------
    def state(self) -> dict:
        """The objective's part of a checkpoint: the offline one and the continuing run.

        Returns
        -------
        dict
            :meth:`TuningObjective.state` with ``online``: the plant state ``x``, the applied
            centres ``c`` [N], the active rules, the period index ``k`` and the recorded
            period costs and traces.
        """
        d = super().state()
        d["online"] = {"x": self.x.tolist(), "c": self.c.tolist(),
                       "active": self.active.astype(int).tolist(), "k": self.k,
                       "period_cost": self.period_cost, "active_count": self.active_count,
                       "first": [[k, tr.tolist()] for k, tr in self.first],
                       "last": [[k, tr.tolist()] for k, tr in self.last]}
        return d

    def restore(self, data: dict) -> None:
        """Continue from a checkpoint's objective state.

        Parameters
        ----------
        data : dict
            What :meth:`state` returned.

        Raises
        ------
        ValueError
            When ``data`` holds no online-training state.
        """
        super().restore(data)
        on = data.get("online")
        if not isinstance(on, dict):
            raise ValueError("the checkpoint has no online-training state")
        self.x = np.array(on["x"], float)
        self.c = np.array(on["c"], float).reshape(N_CONTROLLERS, N_CENTRES)
        self.active = np.array(on["active"], bool).reshape(N_CONTROLLERS, N_CENTRES)
        self.k = int(on["k"])
        self.period_cost = [[float(v) for v in row] for row in on["period_cost"]]
        self.active_count = [int(v) for v in on["active_count"]]
        self.first = [(int(k), np.array(tr, float)) for k, tr in on["first"]]
        self.last = deque(((int(k), np.array(tr, float)) for k, tr in on["last"]),
                          maxlen=FIGURE_PERIODS)

    def record(self, final_applied: np.ndarray) -> OnlineRecord:
        """The :class:`OnlineRecord` of the training so far.

        Parameters
        ----------
        final_applied : ndarray, shape (5, 7)
            The controller's centres after the last period [N].

        Returns
        -------
        OnlineRecord
            The periods, their costs and the traces for the figures.
        """
        first, last = list(self.first), list(self.last)
        return OnlineRecord(
            periods=self.k, period_cost=np.array(self.period_cost, float).reshape(-1, N_CONTROLLERS),
            active_count=np.array(self.active_count, int), first=first, last=last,
            passive_first=self.passive_traces([k for k, _ in first]),
            passive_last=self.passive_traces([k for k, _ in last]),
            road=self.period_road.height[:self.n:TRACE_STRIDE, 0].copy(),
            t=self.period_road.t[:self.n:TRACE_STRIDE].copy(),
            final_centres_applied=final_applied)


def tune_online(settings: TuningSettings | None = None, parameters: Parameters | None = None,
                *, workers: int = 1, checkpoint: str | Path | None = None,
                progress: Callable[[ABCState, np.ndarray], None] | None = None,
                loop: TrainingLoop | None = None, fingerprint: dict | None = None,
                resume_from: Checkpoint | None = None, resume: bool = False
                ) -> tuple[TuningResult, OnlineRecord]:
    """Tune the centres by the online training; arguments as :func:`tuning.tune.tune`.

    The budget is the offline one (``n_food`` initial sources, then ``2 n_food``
    evaluations a cycle), each evaluation one training period. The result's
    centres are the colony's best applied by eq. (19) to the centres active
    in the last period (``record.final_centres_applied`` are those before it).
    ``stats["active_centres"]`` summarises the centres moved per update
    (:func:`active_count_stats`).

    Parameters
    ----------
    settings : TuningSettings, optional
        The run's settings (checked by :func:`tuning.settings.check_training`).
    parameters : Parameters, optional
        Plant parameters of the training runs.
    workers : int
        Threads of the loop when it is built here (the periods run one after another).
    checkpoint : path, optional
        JSON file written after every cycle (:mod:`tuning.checkpoint`).
    progress : callable, optional
        ``progress(state, best_costs)`` after initialisation and every cycle.
    loop : TrainingLoop, optional
        An already compiled loop of these settings.
    fingerprint : dict, optional
        :func:`tuning.fingerprint.run_fingerprint` of this run (default computed,
        ``training="online"``).
    resume_from : Checkpoint, optional
        An already read and checked checkpoint to continue from.
    resume : bool
        Continue from ``checkpoint``.

    Raises
    ------
    ValueError
        Settings the online training does not take
        (:func:`tuning.settings.check_training`), or a refused checkpoint.

    Returns
    -------
    (TuningResult, OnlineRecord)
    """
    s = settings or TuningSettings()
    check_training(s, "online", resume=resume or resume_from is not None)
    t_start = time.perf_counter()
    if loop is None:
        loop = make_loop(s, parameters, workers=workers)
    if fingerprint is None:
        fingerprint = run_fingerprint(s, loop, training="online")
    obj = OnlineObjective(loop, s)
    fun, bounds, K = obj.search_space()
    search = search_colonies(obj, fun, bounds, K, checkpoint=checkpoint, resume=resume,
                             resume_from=resume_from, fingerprint=fingerprint,
                             progress=progress, t_start=t_start)
    res = search.result
    applied = obj.c.copy()
    centres, _ = eq19(applied, obj.best_centres(res.state), obj.active)
    status = STATUS_OK if np.all(np.isfinite(res.state.best_f)) else STATUS_NO_FINITE_COST
    final = loop.costs(centres)
    stats = search_stats(obj, res, final, training_periods=obj.k)
    stats["active_centres"] = active_count_stats(np.array(obj.active_count, int), s.active_set)
    without = stats.pop("colonies_without_finite_cost", None)  # written last
    stats.update(seen_and_reported(s, res.state.best_f, final.ise[0], obj.passive, stats))
    if without is not None:
        stats["colonies_without_finite_cost"] = without
    result = TuningResult(centres=centres, ise=final.ise[0], passive_ise=obj.passive,
                          history=controller_history(res.history, s),
                          best_per_cycle=np.array(search.best_per_cycle), stats=stats,
                          wall_time=search.elapsed_before + time.perf_counter() - t_start,
                          settings=s, message=res.reason + " (online training, eq. 19)",
                          status=status, processes=search.processes,
                          checkpoint=search.checkpoint, controller="abcf")
    return result, obj.record(applied)
