"""ABC tuning of the output centres of the five fuzzy controllers (docs/tuning.md).

:func:`tune` runs the canonical ABC of :mod:`tuning.optimisers.colony` (or, at its budget,
another optimiser; both through :func:`tuning.optimisers.driver.minimize`) on the compiled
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
from typing import TYPE_CHECKING, Any, Callable, Iterator

import numpy as np

from model.controllers.abcf import N_CONTROLLERS, TABLE3
from model.compute.batch import DEFAULT_WORKERS
from model.parameters import Parameters
from model.roads.profiles import training_road

from tuning.closed_loop import TrainingLoop
from tuning.lqr_loop import LQRTrainingLoop
from tuning.checkpoint import Checkpoint, read_checkpoint, write_checkpoint
from tuning.fingerprint import run_fingerprint
from tuning.optimisers.driver import minimize
from tuning.optimisers.lockstep import SimulationTrace
from tuning.optimisers.state import ABCState
from tuning.evaluation import composite_summary
from tuning.objective import TuningObjective
from tuning.settings import STATUS_NO_FINITE_COST, STATUS_OK, TuningSettings, check_training

if TYPE_CHECKING:
    from tuning.optimisers.result import OptimiserResult

__all__ = ["TuningResult", "tune", "final_costs", "make_loop", "ColonySearch", "search_colonies",
           "cycle_callback", "controller_history", "search_stats", "colony_columns",
           "together_costs", "seen_and_reported"]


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


def cycle_callback(obj: TuningObjective, ck: Path | None, fingerprint: Any,
                   best_per_cycle: list, elapsed_before: float, t_start: float,
                   processes: int, progress: Callable | None, K: int
                   ) -> Callable[[Any], bool]:
    """The optimiser's callback of a tuning run (offline and online): after each cycle, record
    its best centres, write the checkpoint and report progress.

    The checkpoint and the progress report of a cycle go together: a Ctrl-C or SIGTERM
    arriving in between is delivered after both, so what the command says about the last
    checkpoint is always true.

    Parameters
    ----------
    obj : TuningObjective
        The run's objective (its counters and state go into the checkpoint).
    ck : Path or None
        The checkpoint file written after each cycle (none: not written; ABC states only).
    fingerprint : dict
        :func:`tuning.fingerprint.run_fingerprint` of the run.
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
    def callback(st: Any) -> bool:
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
        :func:`tuning.fingerprint.run_fingerprint` of this run (default:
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
    search = search_colonies(obj, trace, bounds, K, checkpoint=checkpoint, resume=resume,
                             resume_from=resume_from, fingerprint=fingerprint,
                             progress=progress, t_start=t_start)
    return _result(s, obj, loop, search, trace, t_start)


@dataclass(frozen=True)
class ColonySearch:
    """A finished search of a :class:`TuningObjective`, with what its result records.

    Attributes
    ----------
    result : OptimiserResult
        Of :func:`tuning.optimisers.driver.minimize`.
    best_per_cycle : list of ndarray
        :meth:`TuningObjective.best_centres` after initialisation and after each
        cycle, those of a resumed checkpoint first.
    elapsed_before : float
        Tuning time [s] of the processes that ran the run before this one.
    processes : int
        Processes that ran the run, this one included.
    checkpoint : Path or None
        The checkpoint file written after each cycle (ABC), or the file that
        :mod:`tuning.job` may promote, not written (the other optimisers).
    """

    result: OptimiserResult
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
    """Run the optimiser's colonies of a tuning run; ABC's are checkpointed after every cycle
    and resumable.

    The one search of both trainings and of every optimiser: :func:`tune` (every candidate
    on a fresh run) and :func:`tuning.online.tune_online` (each candidate on the next
    training period, ABC only) differ only in ``obj`` and ``fun``.

    Parameters
    ----------
    obj : TuningObjective
        Its settings give the optimiser's (optimiser, seed, food sources = population,
        cycles; ABC's limit, onlooker, update); restored from the checkpoint when the run
        is resumed.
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
    abc = s.optimiser == "abc"
    callback = cycle_callback(obj, ck if abc else None, fingerprint, best_per_cycle,
                              elapsed_before, t_start, processes, progress, n_colonies)
    options = {"limit": s.limit, "onlooker": s.onlooker, "update": s.update} if abc else None
    res = minimize(fun, bounds, s.optimiser, seed=s.seed, pop_size=s.n_food,
                   iterations=s.cycles, n_colonies=n_colonies, vectorized=True,
                   callback=callback, state=state, options=options)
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
    res : OptimiserResult
        Evaluations, objective calls, ABC's scouts and non-finite costs per colony,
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
    best_f = np.asarray(res.state.best_f)
    scouts = res.state.n_scouts if res.optimiser == "abc" else np.zeros(best_f.size, int)
    stats = {"abc_evaluations": int(res.nfev), "objective_calls": int(res.n_calls),
             "closed_loop_simulations": obj.counts["simulations"]}
    if training_periods is not None:
        stats["training_periods"] = int(training_periods)
    stats.update({"rejected": obj.counts["rejected"], "diverged": obj.counts["diverged"],
                  "overpressure": obj.counts["overpressure"],
                  "scouts": scouts.tolist(),
                  "nonfinite_costs": np.atleast_1d(res.n_nonfinite).tolist(),
                  "final_pressure_ratio": float(final.pressure_ratio[0]),
                  "final_saturated_steps": int(final.saturated_steps[0]),
                  "final_clamped_steps": int(final.clamped_steps[0])})
    if not np.all(np.isfinite(best_f)):
        stats["colonies_without_finite_cost"] = [
            int(k) + 1 for k in np.flatnonzero(~np.isfinite(best_f))]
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
    stats.update(seen_and_reported(s, res.state.best_f, final.ise[0], obj.passive, stats))
    if s.optimiser != "abc":
        stats["optimiser"] = s.optimiser
        stats["restarts"] = res.state.restarts.tolist()
    if without is not None:
        stats["colonies_without_finite_cost"] = without
    return TuningResult(centres=None if s.controller == "lqr" else centres, ise=final.ise[0],
                        passive_ise=obj.passive, history=controller_history(res.history, s),
                        best_per_cycle=np.array(search.best_per_cycle), stats=stats,
                        wall_time=search.elapsed_before + time.perf_counter() - t_start,
                        settings=s, message=res.reason, status=status,
                        processes=search.processes, checkpoint=search.checkpoint,
                        controller=s.controller, weights=weights, gain=gain,
                        trace=trace.trace())


def colony_columns(settings: TuningSettings) -> list[int]:
    """One controller (0-based) of each colony: the columns of a per-controller cost, in the
    layout of ``history`` and :func:`final_costs`, that hold the colonies' costs.

    Parameters
    ----------
    settings : TuningSettings
        A run's settings (``joint`` and the LQR: one colony).

    Returns
    -------
    list of int
        The first controller of each colony, colony by colony.
    """
    if settings.mode == "joint" or settings.controller == "lqr":
        return [0]
    return [members[0] for members in settings.groups]


def _per_controller(cost: np.ndarray, settings: TuningSettings) -> np.ndarray:
    """(..., 5) costs per controller -> (..., 5) their mean over each colony's controllers."""
    groups = (tuple(range(N_CONTROLLERS)),) if settings.mode == "joint" else settings.groups
    out = np.empty(np.shape(cost))
    for members in groups:
        out[..., list(members)] = cost[..., list(members)].mean(axis=-1, keepdims=True)
    return out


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
    return _reported_costs(result.settings, result.ise, result.passive_ise, result.stats)


def _reported_costs(s: TuningSettings, ise: np.ndarray, passive: np.ndarray,
                    stats: dict) -> np.ndarray:
    """:func:`final_costs` from the final run's ISE [m^2 s], the passive ISE and the stats."""
    if "final_composite_cost" in stats:  # a composite cost (tuning.costs)
        cost = np.array(stats["final_composite_cost"], float)
    else:
        cost = np.asarray(ise, float) / (passive if s.objective == "normalised" else 1.0)
    return _per_controller(cost, s)


def together_costs(obj: TuningObjective, candidates: np.ndarray) -> np.ndarray:
    """Costs of S sets of centres, each set's five controllers simulated together in one
    run, in the layout of :func:`final_costs` (counted by ``obj``).

    The last of :attr:`TuningResult.best_per_cycle` costs what :func:`final_costs` gives;
    the earlier ones are the reported result the run would have had, had it stopped at
    that cycle.

    Parameters
    ----------
    obj : TuningObjective
        The objective of the run's settings (a fresh one: its counts grow by S simulations).
    candidates : ndarray, shape (S, 5, 7) or, LQR, (S, D)
        Centres [N] (:attr:`TuningResult.best_per_cycle`), or LQR decision vectors.

    Returns
    -------
    ndarray, shape (S, 5)
        Each controller's cost, the mean over its colony's controllers (``inf``: a rejected
        run).
    """
    candidates = np.asarray(candidates, float)
    if obj.s.controller == "lqr":
        return np.repeat(obj.lqr(candidates)[:, None], N_CONTROLLERS, axis=1)
    return _per_controller(obj.score(candidates), obj.s)


def seen_and_reported(settings: TuningSettings, best_f: Any, ise: np.ndarray,
                      passive: np.ndarray, stats: dict) -> dict[str, float]:
    """The two costs of a run, for its stats: ``best_seen_cost``, the mean over colonies of
    each colony's best cost seen during the search (in lock-step, its candidate scored with
    the other colonies' candidates of the same run), and ``reported_cost``, the mean over
    colonies of the bests simulated together (:func:`final_costs`).

    Parameters
    ----------
    settings : TuningSettings
        The run's settings.
    best_f : array_like, shape (colonies,)
        Each colony's best cost seen (the optimiser's ``state.best_f``).
    ise : ndarray, shape (5,)
        ISE of each controller's error in the final run, the bests together [m^2 s].
    passive : ndarray, shape (5,)
        The passive vehicle's ISE of each controlled output [m^2 s].
    stats : dict
        The run's stats so far (a composite cost's ``final_composite_cost`` is its
        reported cost).

    Returns
    -------
    dict
        ``{"best_seen_cost": float, "reported_cost": float}`` (``inf`` when a colony has no
        finite cost).
    """
    reported = _reported_costs(settings, ise, passive, stats)
    return {"best_seen_cost": float(np.mean(np.asarray(best_f, float))),
            "reported_cost": float(np.mean(reported[colony_columns(settings)]))}
