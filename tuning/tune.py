"""ABC tuning of the output centres of the five fuzzy controllers (docs/tuning.md).

:func:`tune` runs the canonical ABC of :mod:`tuning.optimisers.colony` on the compiled
closed loop of :mod:`tuning.closed_loop` in one of three modes:

``lockstep`` (default)
    five colonies of D = 7 advance together; at each bee index the five
    candidates (one per colony) are simulated together in one closed-loop
    run and each colony judges its candidate by its own controller's ISE:
    the paper's budget of 20 + 30 x 40 = 1 220 simulations.
``cooperative``
    each candidate of colony i is simulated with the other controllers at
    their colonies' best so far: five simulations per evaluation set.
``joint``
    one colony over all 5 x 7 = 35 centres minimising the mean of the five
    normalised ISEs.

With ``symmetric=True`` the left and right controllers share their centres
(three colonies, or 3 x 7 = 21 centres in ``joint``). With
``structure="antisymmetric"`` each controller's centres are odd about ZE,
``c_{8-k} = -c_k`` and ``c4 = 0``: three free centres per controller (the
structure of the paper's Table 3, docs/tuning.md); the two combine.

The cost of controller i is its ISE divided by the passive vehicle's ISE of
the same output on the same road (``objective="normalised"``; ``"raw"``
keeps eq. 14 in m^2 s). Rejected runs (diverged, non-finite, ``|P_L| > P_s``)
cost ``inf`` and are counted. Whatever the mode, the result is the five
bests simulated together.
"""

from __future__ import annotations

import signal
import threading
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterator

import numpy as np

from model.controllers.abcf import CONTROLLED_POINTS, N_CENTRES, N_CONTROLLERS, TABLE3
from model.compute.batch import DEFAULT_WORKERS
from model.workbench.files import jsonable
from model.parameters import Parameters
from model.roads.profiles import RoadProfile, time_grid, training_road

from tuning.closed_loop import TrainingLoop
from tuning.costs import TERM_NAMES, CompositeCost, CostWeights
from tuning.lqr_loop import LQRTrainingLoop
from tuning.optimisers.colony import minimize_abc
from tuning.checkpoint import Checkpoint, read_checkpoint, run_fingerprint, write_checkpoint
from tuning.optimisers.lockstep import SimulationTrace, minimize_lockstep
from tuning.optimisers.state import ABCState
from tuning.settings import (EVALUATED_OUTPUTS, SETTLE_TIME, STATUS_NO_FINITE_COST, STATUS_OK,
                             TuningSettings, check_training, expand_centres)

__all__ = ["TuningResult", "tune", "evaluate_centres", "final_costs", "cost_label",
           "composite_summary", "make_loop", "TuningObjective", "ColonySearch", "search_colonies",
           "cycle_callback", "controller_history", "search_stats"]

def make_loop(settings: "TuningSettings", parameters: Parameters | None = None,
              workers: int = DEFAULT_WORKERS, compile: Any = None
              ) -> TrainingLoop | LQRTrainingLoop:
    """The compiled training loop of a run: ABCF (:class:`TrainingLoop`) or LQR.

    Parameters
    ----------
    settings : TuningSettings
        The run's settings: controller, closed loop (or LQR settings) and horizon.
    parameters : Parameters, optional
        Plant parameters (default the paper's).
    workers : int
        Threads for batches of closed-loop simulations.
    compile : CompileOptions, optional
        How the plant and the batch kernel are compiled.

    Returns
    -------
    TrainingLoop or LQRTrainingLoop
        The loop on the training road of ``settings.periods`` periods.
    """
    road = training_road(settings.periods)
    if settings.controller == "lqr":
        return LQRTrainingLoop(settings.lqr, road, parameters, workers=workers, compile=compile)
    return TrainingLoop(settings.closed_loop, road, parameters, workers=workers, compile=compile)


@dataclass(frozen=True)
class TuningResult:
    """Outcome of :func:`tune`.

    Attributes
    ----------
    centres : ndarray, shape (5, 7)
        Tuned output centres [N], controller by controller.
    ise : ndarray, shape (5,)
        ISE of each controller's error with the five bests together [m^2 s].
    passive_ise : ndarray, shape (5,)
        ISE of each controlled output of the passive vehicle [m^2 s].
    history : ndarray, shape (cycles + 1, 5)
        Best cost per cycle per controller as ABC saw it (lockstep and
        cooperative: each colony's; joint: the mean, repeated).
    best_per_cycle : ndarray, shape (cycles + 1, 5, 7)
        Best centres after initialisation and after each cycle.
    stats : dict
        Evaluation, scout, divergence and over-pressure counts.
    wall_time : float
        [s], the tuning in every process that ran it (a resumed run adds
        this process's time to the checkpoint's).
    settings : TuningSettings
        The settings the run tuned with.
    message : str
        Why the search stopped.
    status : str
        :data:`STATUS_OK` or :data:`STATUS_NO_FINITE_COST`.
    processes : int
        Processes that ran the tuning (1 + the number of resumes).
    checkpoint : Path or None
        The checkpoint file this run wrote.
    controller : str
        ``"abcf"`` or ``"lqr"``.
    weights : LQRWeights or None
        LQR runs: the tuned weights (``centres`` is then None and
        ``best_per_cycle`` holds the best decision vectors, log10 values).
    gain : ndarray or None
        LQR runs: the tuned gain ``K`` [N per state unit].
    trace : ndarray or None
        (simulations, colonies): each colony's best cost seen after each
        closed-loop simulation of the search (``inf`` before its first
        finite cost); not written to the result files. A resumed ABC run
        holds this process's simulations only; at most
        :data:`tuning.optimisers.lockstep.MAX_TRACE_ROWS` rows.
    """

    centres: np.ndarray
    ise: np.ndarray
    passive_ise: np.ndarray
    history: np.ndarray
    best_per_cycle: np.ndarray
    stats: dict
    wall_time: float
    settings: TuningSettings
    message: str
    status: str = STATUS_OK
    processes: int = 1
    checkpoint: Path | None = None
    controller: str = "abcf"
    weights: Any = None
    gain: np.ndarray | None = None
    trace: np.ndarray | None = None


class TuningObjective:
    """Maps ABC candidates to closed-loop costs, counting what happens.

    Colony ``g`` tunes the controllers of group ``g`` (one controller each, or
    the left/right pairs with ``symmetric``) and is judged by the mean
    normalised ISE of its group. :meth:`search_space` gives the function ABC
    minimises in the settings' mode; :meth:`score` is how a set of centres is
    costed (:class:`tuning.online.OnlineObjective` replaces it by the next
    training period); :meth:`state` and :meth:`restore` are its part of a
    checkpoint.

    Parameters
    ----------
    loop : TrainingLoop or LQRTrainingLoop
        The compiled training loop.
    settings : TuningSettings
        The run's settings.
    workers : int
        Threads for the batches of a composite cost.
    """

    def __init__(self, loop: TrainingLoop, settings: TuningSettings,
                 workers: int = DEFAULT_WORKERS) -> None:
        self.loop = loop
        self.s = settings
        self.groups = settings.groups
        self.passive = loop.passive_ise()
        self.composite = (CompositeCost(loop, settings.cost, settings.training, workers)
                          if settings.composite else None)
        self.scale = self.passive if settings.objective == "normalised" else np.ones(N_CONTROLLERS)
        self.counts = {"simulations": 0, "rejected": 0, "diverged": 0, "overpressure": 0}
        # cooperative mode: the colonies' best so far, as this objective has seen them
        self.coop_best = np.zeros((N_CONTROLLERS, N_CENTRES))
        self.coop_cost = np.full(len(self.groups), np.inf)
        self.unstable = 0

    def full(self, free: np.ndarray) -> np.ndarray:
        """(S, groups, n_free) free centres -> (S, 5, 7) centres.

        Parameters
        ----------
        free : ndarray, shape (S, groups, n_free)
            Free centres [N] of each group.

        Returns
        -------
        ndarray, shape (S, 5, 7)
            All the centres [N] (:func:`tuning.settings.expand_centres`).
        """
        return expand_centres(self.s, free)

    def search_space(self) -> tuple[Callable[[np.ndarray], np.ndarray], np.ndarray, int]:
        """What ABC minimises in the settings' mode.

        Returns
        -------
        fun : callable
            ``lockstep``/``cooperative`` (K colonies, (S, K, D) -> (S, K)), ``joint`` or the
            LQR's (one colony, (S, D) -> (S,)).
        bounds : ndarray, shape (D, 2)
            Of a centre [N] (LQR: of a log10 weight).
        n_colonies : int
            K, the number of colonies.
        """
        s = self.s
        lo, hi = s.bounds
        n_free, n_groups = len(s.free_centres), len(self.groups)
        if s.controller == "lqr":
            return self.lqr, s.lqr.bounds, 1
        if s.mode == "joint":
            return self.joint, np.tile([lo, hi], (n_groups * n_free, 1)), 1
        return ((self.lockstep if s.mode == "lockstep" else self.cooperative),
                np.tile([lo, hi], (n_free, 1)), n_groups)

    def best_centres(self, state: Any) -> np.ndarray:
        """The 5 x 7 centres [N] of a search state's best (LQR: its decision vector).

        Parameters
        ----------
        state : ABCState
            Or any object with ``best_x`` in the layout of :meth:`search_space`.

        Returns
        -------
        ndarray
            The centres, shape (5, 7) [N]; for the LQR the decision vector [log10 of the SI unit].
        """
        if self.s.controller == "lqr":
            return np.asarray(state.best_x, float).reshape(-1).copy()
        if self.s.mode == "joint":
            return self.full(state.best_x.reshape(1, len(self.groups), -1))[0]
        return self.full(state.best_x[None])[0]

    def _group_mean(self, cost: np.ndarray) -> np.ndarray:
        """(..., 5) costs per controller -> (..., groups) mean per group."""
        return np.stack([cost[..., list(m)].mean(axis=-1) for m in self.groups], axis=-1)

    def _score_composite(self, candidates: np.ndarray) -> np.ndarray:
        """(n, 5) composite costs (:class:`tuning.costs.CompositeCost`), counted."""
        cost, batch = self.composite.costs(list(candidates))
        # as on the paper's path, an unstable LQR design counts as simulated and diverged
        # (in every scenario): a candidate costs training.size simulations of the budget
        self.counts["simulations"] += batch.rejected.size
        self.counts["rejected"] += int(batch.rejected.sum())
        self.counts["diverged"] += int(batch.rejected.sum())
        self.unstable += int(batch.unstable.sum())
        return cost

    def score(self, centres: np.ndarray) -> np.ndarray:
        """Costs (S, 5) of S sets of 5 x 7 centres [N], counted (the one place a subclass
        changes how a candidate is simulated).

        Parameters
        ----------
        centres : ndarray, shape (S, 5, 7)
            Output centres [N] of the five controllers, one set per row.

        Returns
        -------
        ndarray, shape (S, 5)
            Each controller's cost: its ISE over the passive vehicle's (or raw [m^2 s]), or the
            composite cost; ``inf`` for a rejected run.
        """
        if self.composite is not None:
            return self._score_composite(centres)
        batch = self.loop.costs(centres)
        self.counts["simulations"] += centres.shape[0]
        self.counts["rejected"] += int(batch.rejected.sum())
        self.counts["diverged"] += int(batch.diverged.sum())
        self.counts["overpressure"] += int(batch.overpressure.sum())
        return batch.ise / self.scale

    def lockstep(self, X: np.ndarray) -> np.ndarray:
        """``lockstep``: row s's candidates of every colony simulated together.

        Parameters
        ----------
        X : ndarray, shape (S, K, n_free)
            Free centres [N] of each colony's candidate, row by row.

        Returns
        -------
        ndarray, shape (S, K)
            Each colony's cost: the mean over its controllers.
        """
        return self._group_mean(self.score(self.full(X)))

    def cooperative(self, X: np.ndarray) -> np.ndarray:
        """``cooperative``: each candidate simulated with the other colonies at their best.

        A candidate better than its colony's best so far becomes that best.

        Parameters
        ----------
        X : ndarray, shape (S, K, n_free)
            Free centres [N] of each colony's candidate, row by row.

        Returns
        -------
        ndarray, shape (S, K)
            Each colony's cost: the mean over its controllers.
        """
        S, G = X.shape[0], len(self.groups)
        cand = self.full(X)
        sets = np.repeat(self.coop_best[None, None], S * G, axis=0).reshape(
            S, G, N_CONTROLLERS, N_CENTRES)
        for g, members in enumerate(self.groups):
            sets[:, g, list(members)] = cand[:, list(members)]
        cost = self.score(sets.reshape(-1, N_CONTROLLERS, N_CENTRES)).reshape(
            S, G, N_CONTROLLERS)
        own = np.stack([cost[:, g, list(m)].mean(axis=-1) for g, m in enumerate(self.groups)],
                       axis=-1)
        for s in range(S):
            for g, members in enumerate(self.groups):
                if own[s, g] < self.coop_cost[g]:
                    self.coop_cost[g] = own[s, g]
                    self.coop_best[list(members)] = cand[s, list(members)]
        return own

    def joint(self, X: np.ndarray) -> np.ndarray:
        """``joint``: one colony over the free centres of every group.

        Parameters
        ----------
        X : ndarray, shape (S, groups x n_free)
            Free centres [N], group after group.

        Returns
        -------
        ndarray, shape (S,)
            The mean cost over the five controllers.
        """
        cand = self.full(X.reshape(X.shape[0], len(self.groups), -1))
        return self.score(cand).mean(axis=1)

    def lqr(self, X: np.ndarray) -> np.ndarray:
        """LQR candidates (log10 weights): mean normalised ISE; unstable designs cost inf
        and count as diverged simulations.

        Parameters
        ----------
        X : ndarray, shape (S, D)
            Decision vectors [log10 of the SI unit].

        Returns
        -------
        ndarray, shape (S,)
            The mean cost over the five controlled points.
        """
        if self.composite is not None:
            return self._score_composite(X).mean(axis=1)
        out = self.loop.costs(X)
        batch = out.batch
        self.counts["simulations"] += X.shape[0]
        self.counts["rejected"] += int(batch.rejected.sum())
        self.counts["diverged"] += int(batch.diverged.sum())
        self.counts["overpressure"] += int(batch.overpressure.sum())
        self.unstable += int(out.unstable.sum())
        return (batch.ise / self.scale).mean(axis=1)

    def state(self) -> dict:
        """The objective's part of a checkpoint.

        Returns
        -------
        dict
            ``counts``, the cooperative mode's bests ``coop_best`` [N] and ``coop_cost``, and
            the count of unstable LQR designs.
        """
        return {"counts": dict(self.counts), "coop_best": self.coop_best.tolist(),
                "coop_cost": jsonable(self.coop_cost), "unstable": int(self.unstable)}

    def restore(self, data: dict) -> None:
        """Continue from a checkpoint's objective state.

        Parameters
        ----------
        data : dict
            What :meth:`state` returned.
        """
        self.unstable = int(data.get("unstable", 0))
        self.counts = {k: int(v) for k, v in data["counts"].items()}
        self.coop_best = np.array(data["coop_best"], float)
        # +inf is written "inf" (model.workbench.files.jsonable); None is read as +inf too
        self.coop_cost = np.array([np.inf if c is None else float(c) for c in data["coop_cost"]])


def cycle_callback(obj: TuningObjective, ck: Path | None, fingerprint: Any,
                   best_per_cycle: list, elapsed_before: float, t_start: float,
                   processes: int, progress: Callable | None, K: int
                   ) -> Callable[[ABCState], bool]:
    """The ABC callback of a tuning run (offline and online): after each cycle, record its
    best centres, write the checkpoint and report progress.

    The checkpoint and the progress report of a cycle go together: a Ctrl-C or SIGTERM
    arriving in between is delivered after both, so what the command says about the last
    checkpoint is always true.

    Parameters
    ----------
    obj : TuningObjective
        The run's objective (its counters and state go into the checkpoint).
    ck : Path or None
        The checkpoint file written after each cycle (none: not written).
    fingerprint : dict
        :func:`tuning.checkpoint.run_fingerprint` of the run.
    best_per_cycle : list
        Appended to: :meth:`TuningObjective.best_centres` after each cycle.
    elapsed_before : float
        Tuning time [s] of the processes that ran the run before this one.
    t_start : float
        ``time.perf_counter()`` at which this process's tuning started.
    processes : int
        Processes that ran the run, this one included.
    progress : callable or None
        ``progress(state, best_costs)``, best costs of shape (K,).
    K : int
        Number of colonies.

    Returns
    -------
    callable
        ``callback(state) -> False`` (the run never stops through it).
    """
    def callback(st: ABCState) -> bool:
        best_per_cycle.append(obj.best_centres(st))
        with _signals_deferred():
            if ck is not None:
                write_checkpoint(ck, fingerprint, st, obj.state(), best_per_cycle,
                                 elapsed_before + time.perf_counter() - t_start, processes)
            if progress is not None:
                progress(st, np.broadcast_to(st.best_f, (K,)))
        return False
    return callback


@contextmanager
def _signals_deferred() -> Iterator[None]:
    """Hold SIGINT and SIGTERM back while the block runs (main thread only).

    A signal that arrives meanwhile is recorded and raised again when the
    block ends, so its usual handler (``KeyboardInterrupt``,
    :class:`model.workbench.cli.Terminated`) acts after the block. Python handlers are
    swapped rather than the thread's signal mask, since the process's other
    threads (the batch pool) could receive a masked signal.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pending: list[int] = []
    previous = {sig: signal.signal(sig, lambda signum, frame: pending.append(signum))
                for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, signal.SIG_DFL if handler is None else handler)
        if pending:
            signal.raise_signal(pending[0])


def tune(settings: TuningSettings | None = None, parameters: Parameters | None = None, *,
         workers: int = DEFAULT_WORKERS, checkpoint: str | Path | None = None, resume: bool = False,
         progress: Callable[[ABCState, np.ndarray], None] | None = None,
         loop: TrainingLoop | None = None, fingerprint: dict | None = None,
         resume_from: Checkpoint | None = None) -> TuningResult:
    """Tune the 5 x 7 output centres by ABC on the training road.

    Parameters
    ----------
    settings : TuningSettings, optional
        The run's settings (default :class:`TuningSettings`'s defaults).
    parameters : Parameters, optional
        Plant parameters of the training runs.
    workers : int
        Threads for batches of closed-loop simulations.
    checkpoint : path, optional
        JSON file written atomically after every cycle (ABC state, counters,
        per-cycle bests, elapsed time), fingerprinted and sealed
        (:mod:`tuning.checkpoint`).
    resume : bool
        Continue from ``checkpoint``; the result equals that of an
        uninterrupted run with the same settings and seed. A checkpoint of
        another run (any setting, parameter, the road or the compiled code
        differs), edited or damaged is refused (:class:`ValueError` naming
        the file and the setting or entry).
    progress : callable, optional
        ``progress(state, best_costs)`` after initialisation and every cycle.
    loop : TrainingLoop, optional
        Reuse an already compiled closed loop (its settings must match).
    fingerprint : dict, optional
        :func:`tuning.checkpoint.run_fingerprint` of this run (default:
        computed from ``settings``, ``parameters`` and ``loop``).
    resume_from : Checkpoint, optional
        An already read and checked checkpoint to continue from (instead of
        reading ``checkpoint`` with ``resume``).

    Returns
    -------
    TuningResult
    """
    s = settings or TuningSettings()
    check_training(s, "offline", resume=resume or resume_from is not None)
    t_start = time.perf_counter()
    if loop is None:
        loop = make_loop(s, parameters, workers=workers)
    if fingerprint is None:
        fingerprint = run_fingerprint(s, loop)
    obj = TuningObjective(loop, s, workers)
    fun, bounds, K = obj.search_space()
    trace = SimulationTrace(fun, K)
    if s.optimiser != "abc":
        res = _minimize_other(s, trace, bounds, K, progress)
        per_cycle = [obj.best_centres(b) for b in res.best_per_cycle]
        # no checkpoint is written: the path names the file that tuning.job may promote (absent)
        search = ColonySearch(res, per_cycle, 0.0, 1, Path(checkpoint) if checkpoint else None)
    else:
        search = search_colonies(obj, trace, bounds, K, checkpoint=checkpoint, resume=resume,
                                 resume_from=resume_from, fingerprint=fingerprint,
                                 progress=progress, t_start=t_start)
    return _result(s, obj, loop, search, trace, t_start)


@dataclass(frozen=True)
class ColonySearch:
    """A finished search of a :class:`TuningObjective`, with what its result records.

    Attributes
    ----------
    result : ABCResult
        Of :func:`tuning.optimisers.colony.minimize_abc` (or a result of another
        optimiser with the same fields).
    best_per_cycle : list of ndarray
        :meth:`TuningObjective.best_centres` after initialisation and after each
        cycle, those of a resumed checkpoint first.
    elapsed_before : float
        Tuning time [s] of the processes that ran the run before this one.
    processes : int
        Processes that ran the run, this one included.
    checkpoint : Path or None
        The checkpoint file written after each cycle.
    """

    result: Any
    best_per_cycle: list
    elapsed_before: float
    processes: int
    checkpoint: Path | None


def search_colonies(obj: TuningObjective, fun: Callable[[np.ndarray], np.ndarray],
                    bounds: np.ndarray, n_colonies: int, *,
                    checkpoint: str | Path | None = None, resume: bool = False,
                    resume_from: Checkpoint | None = None, fingerprint: dict | None = None,
                    progress: Callable[[ABCState, np.ndarray], None] | None = None,
                    t_start: float | None = None) -> ColonySearch:
    """Run the ABC colonies of a tuning run, checkpointed after every cycle and resumable.

    The driver of both trainings: :func:`tune` (every candidate on a fresh
    run) and :func:`tuning.online.tune_online` (each candidate on the next
    training period) differ only in ``obj`` and ``fun``.

    Parameters
    ----------
    obj : TuningObjective
        Its settings give ABC's (seed, food sources, cycles, limit, onlooker,
        update); restored from the checkpoint when the run is resumed.
    fun, bounds, n_colonies
        :meth:`TuningObjective.search_space` (``fun`` possibly wrapped, e.g. by
        :class:`tuning.optimisers.lockstep.SimulationTrace`).
    checkpoint, resume, resume_from, fingerprint, progress
        As for :func:`tune`; ``fingerprint`` is required with a checkpoint.
    t_start : float, optional
        ``time.perf_counter()`` at which this process's tuning started (default: now).

    Returns
    -------
    ColonySearch

    Raises
    ------
    ValueError
        ``resume`` without a checkpoint file, or a checkpoint refused by
        :func:`tuning.checkpoint.read_checkpoint`.
    """
    s = obj.s
    t_start = time.perf_counter() if t_start is None else t_start
    ck = Path(checkpoint) if checkpoint else None
    best_per_cycle: list[np.ndarray] = []
    elapsed_before, processes, state = 0.0, 1, None
    if resume and resume_from is None:
        if ck is None:
            raise ValueError("cannot resume: no checkpoint file given")
        resume_from = read_checkpoint(ck, fingerprint, s.cycles)
    if resume_from is not None:
        if resume_from.fingerprint != fingerprint:  # an already read one: check it too
            read_checkpoint(resume_from.path, fingerprint, s.cycles)
        state = resume_from.state
        obj.restore(resume_from.objective)
        best_per_cycle = [np.array(b) for b in resume_from.best_per_cycle]
        elapsed_before, processes = resume_from.elapsed, resume_from.processes + 1
    callback = cycle_callback(obj, ck, fingerprint, best_per_cycle, elapsed_before, t_start,
                              processes, progress, n_colonies)
    res = minimize_abc(fun, bounds, seed=s.seed, n_food=s.n_food, max_cycles=s.cycles,
                       limit=s.limit, onlooker=s.onlooker, update=s.update, vectorized=True,
                       n_colonies=n_colonies, callback=callback, state=state)
    return ColonySearch(res, best_per_cycle, elapsed_before, processes, ck)


def controller_history(history: Any, settings: TuningSettings) -> np.ndarray:
    """A search's best cost per cycle, one column per controller.

    Parameters
    ----------
    history : array_like, shape (cycles + 1,) or (cycles + 1, colonies)
        The optimiser's history (one colony, or one column per group).
    settings : TuningSettings
        Its groups map a colony's column to its controllers.

    Returns
    -------
    ndarray, shape (cycles + 1, 5)
    """
    history = np.asarray(history, float).reshape(len(history), -1)
    if history.shape[1] == 1:
        return np.repeat(history, N_CONTROLLERS, axis=1)
    if history.shape[1] != N_CONTROLLERS:  # one column per group -> per controller
        group_of = {k: g for g, members in enumerate(settings.groups) for k in members}
        return history[:, [group_of[k] for k in range(N_CONTROLLERS)]]
    return history


def search_stats(obj: TuningObjective, res: Any, final: Any,
                 training_periods: int | None = None) -> dict[str, Any]:
    """The counts of a finished search, for :attr:`TuningResult.stats`.

    Parameters
    ----------
    obj : TuningObjective
        Its simulation, rejection, divergence and over-pressure counts.
    res : ABCResult
        Evaluations, objective calls, scouts and non-finite costs per colony,
        and the best costs (which colonies found none finite).
    final : BatchCosts
        The reported result's run: its pressure ratio and saturated and
        clamped steps.
    training_periods : int, optional
        The online training's periods (recorded after the simulations).

    Returns
    -------
    dict
    """
    stats = {"abc_evaluations": int(res.nfev), "objective_calls": int(res.n_calls),
             "closed_loop_simulations": obj.counts["simulations"]}
    if training_periods is not None:
        stats["training_periods"] = int(training_periods)
    stats.update({"rejected": obj.counts["rejected"], "diverged": obj.counts["diverged"],
                  "overpressure": obj.counts["overpressure"],
                  "scouts": np.atleast_1d(res.n_scouts).tolist(),
                  "nonfinite_costs": np.atleast_1d(res.n_nonfinite).tolist(),
                  "final_pressure_ratio": float(final.pressure_ratio[0]),
                  "final_saturated_steps": int(final.saturated_steps[0]),
                  "final_clamped_steps": int(final.clamped_steps[0])})
    if not np.all(np.isfinite(res.state.best_f)):
        stats["colonies_without_finite_cost"] = [
            int(k) + 1 for k in np.flatnonzero(~np.isfinite(res.state.best_f))]
    return stats


def _result(s: TuningSettings, obj: TuningObjective, loop: Any, search: ColonySearch,
            trace: SimulationTrace, t_start: float) -> TuningResult:
    """The :class:`TuningResult` of a finished search (ABC or another optimiser)."""
    res = search.result
    centres = obj.best_centres(res.state)
    status = STATUS_OK if np.all(np.isfinite(res.state.best_f)) else STATUS_NO_FINITE_COST
    weights = gain = None
    if s.controller == "lqr":
        final = loop.costs(centres[None]).batch
        weights = s.lqr.weights(centres)
        design = loop.design(centres)
        gain = None if design is None else design.K
    else:
        final = loop.costs(centres)
    stats = search_stats(obj, res, final)
    without = stats.pop("colonies_without_finite_cost", None)  # written last
    if s.controller == "lqr" or obj.composite is not None:
        stats["unstable_designs"] = int(obj.unstable)
    if obj.composite is not None:
        stats.update(composite_summary(obj.composite, centres))
        if s.controller == "abcf":  # the paper's centres on the same set, for reference
            ref = composite_summary(obj.composite, np.asarray(TABLE3, float))
            stats["table3_composite_cost"] = ref["final_composite_cost"]
            stats["table3_cost_terms"] = ref["final_cost_terms"]
    if s.optimiser != "abc":
        stats["optimiser"] = s.optimiser
        stats["restarts"] = np.atleast_1d(res.restarts).tolist()
    if without is not None:
        stats["colonies_without_finite_cost"] = without
    return TuningResult(centres=None if s.controller == "lqr" else centres, ise=final.ise[0],
                        passive_ise=obj.passive, history=controller_history(res.history, s),
                        best_per_cycle=np.array(search.best_per_cycle), stats=stats,
                        wall_time=search.elapsed_before + time.perf_counter() - t_start,
                        settings=s, message=res.message, status=status,
                        processes=search.processes, checkpoint=search.checkpoint,
                        controller=s.controller, weights=weights, gain=gain,
                        trace=trace.trace())


@dataclass(frozen=True)
class _OtherRun:
    """A finished run of :func:`tuning.optimisers.lockstep.minimize_lockstep` in the form
    :func:`_result` reads from an ABC result."""

    state: Any
    history: np.ndarray
    best_per_cycle: list
    nfev: int
    n_calls: int
    n_scouts: np.ndarray
    n_nonfinite: np.ndarray
    message: str
    restarts: np.ndarray


@dataclass(frozen=True)
class _Best:
    """Best candidates and costs (the fields of :class:`ABCState` that :func:`_result` reads),
    with the cycle reached for the progress report."""

    best_x: np.ndarray
    best_f: np.ndarray
    cycle: int = 0


def _minimize_other(s: TuningSettings, fun: Callable, bounds: np.ndarray, K: int,
                    progress: Callable | None) -> _OtherRun:
    """Run ``s.optimiser`` on the lock-step objective at the budget ``s.budget``; the history
    and per-cycle bests are read at the simulation counts at which ABC ends its cycles."""
    b = np.asarray(bounds, float)
    lo, hi = np.broadcast_to(b[..., 0], (K, b.shape[-2])), np.broadcast_to(b[..., 1], (K, b.shape[-2]))
    call = fun if K > 1 else (lambda X: fun(X[:, 0]))  # one colony: fun takes (S, D)
    marks = tuple(s.n_food * (1 + 2 * c) for c in range(s.cycles + 1))
    def report(used: int, best_f: np.ndarray) -> None:
        cycle = sum(m <= used for m in marks) - 1
        progress(_Best(best_x=np.empty(0), best_f=best_f, cycle=max(cycle, 0)),
                 np.broadcast_to(best_f, (K,)))
    res = minimize_lockstep(s.optimiser, call, lo, hi, budget=s.budget, seed=s.seed,
                            pop_size=s.n_food, at=marks,
                            progress=report if progress is not None else None)
    best = _Best(best_x=res.best_x, best_f=res.best_f)
    per_cycle = [_Best(best_x=x, best_f=f) for x, f in res.checkpoints]
    return _OtherRun(state=best, history=np.array([f for _, f in res.checkpoints]),
                     best_per_cycle=per_cycle, nfev=res.nfev, n_calls=res.n_calls,
                     n_scouts=np.zeros(K, int), n_nonfinite=res.n_nonfinite,
                     message=res.message, restarts=res.restarts)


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


def final_costs(result: TuningResult) -> np.ndarray:
    """The reported result's cost per controller, in the layout of ``result.history``.

    The costs ABC would give the five bests simulated together: ISE / passive
    ISE (or the raw ISE), averaged over each colony's controllers (``joint``:
    over all five), one entry per controller. They differ from the last row
    of the history, where each colony's best was scored with the other
    colonies' candidates of the same moment.

    Parameters
    ----------
    result : TuningResult
        A finished run.

    Returns
    -------
    ndarray, shape (5,)
        The costs, one per controller.
    """
    s = result.settings
    if "final_composite_cost" in result.stats:  # a composite cost (tuning.costs)
        cost = np.array(result.stats["final_composite_cost"], float)
    else:
        cost = result.ise / (result.passive_ise if s.objective == "normalised" else 1.0)
    groups = (tuple(range(N_CONTROLLERS)),) if s.mode == "joint" else s.groups
    out = np.empty(N_CONTROLLERS)
    for members in groups:
        out[list(members)] = cost[list(members)].mean()
    return out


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

