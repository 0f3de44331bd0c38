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

import math
import signal
import threading
import time
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterator

import numpy as np

from model.controllers.abcf import (CONTROLLED_POINTS, N_CENTRES, N_CONTROLLERS, TABLE3,
                                    ClosedLoopSettings)
from fuzzy.rules import SET_NAMES
from model.compute.batch import DEFAULT_WORKERS
from model.workbench.files import jsonable
from model.controllers.lqr import DEFAULT_FORCE_BOUND
from model.parameters import Parameters
from model.roads.profiles import TRAINING_PERIODS, RoadProfile, time_grid, training_road
from model.workbench.validation import require_choice, require_int, require_positive, require_range

from tuning.closed_loop import TrainingLoop
from tuning.costs import TERM_NAMES, CompositeCost, CostWeights, TrainingSet
from tuning.lqr_loop import LQRTrainingLoop, LQRTuningSettings
from tuning.optimisers.colony import (DEFAULT_CYCLES, DEFAULT_FOOD_SOURCES, MIN_FOOD_SOURCES,
                                      ONLOOKER_SCHEMES, UPDATE_MODES, check_limit, minimize_abc)
from tuning.checkpoint import Checkpoint, read_checkpoint, run_fingerprint, write_checkpoint
from tuning.optimisers.lockstep import OPTIMISERS, SimulationTrace, minimize_lockstep
from tuning.optimisers.state import ABCState

__all__ = ["TuningSettings", "TuningResult", "tune", "STATUS_OK", "STATUS_NO_FINITE_COST", "MODES", "OBJECTIVES", "evaluate_centres",
           "final_costs", "cost_label", "composite_summary", "EVALUATED_OUTPUTS", "SETTLE_TIME", "SYMMETRIC_GROUPS",
           "STRUCTURES", "expand_centres",
           "DEFAULT_BOUNDS", "MAX_FOOD_SOURCES", "MAX_CYCLES", "CONTROLLERS", "make_loop"]

STATUS_OK = "ok"
""":attr:`TuningResult.status` of a run whose every colony found a finite cost."""
STATUS_NO_FINITE_COST = "no finite cost"
""":attr:`TuningResult.status` of a run in which a colony never received a finite cost
(every candidate diverged or was rejected): its centres mean nothing."""

MAX_FOOD_SOURCES = 10_000
"""Largest number of food sources of a tuning run (the population of 5 colonies of 10 000
sources and a batch of 10 000 closed-loop runs stay within memory; the paper uses 20)."""
MAX_CYCLES = 10_000
"""Largest cycle number of a tuning run (the checkpoint holds a best per cycle; the paper
uses 30)."""

CONTROLLERS = ("abcf", "lqr")
"""What ``python -m tuning.abc`` tunes: the ABCF centres, or the LQR's weights
(:mod:`tuning.lqr_loop`; one colony on the mean normalised ISE, as ``joint``)."""
MODES = ("lockstep", "cooperative", "joint")
"""How the five controllers are tuned (see the module docstring and docs/abc.md)."""
OBJECTIVES = ("normalised", "raw")
"""Cost of a controller: ISE / passive ISE, or the raw ISE of eq. 14."""
DEFAULT_BOUNDS = (-DEFAULT_FORCE_BOUND, DEFAULT_FORCE_BOUND)
"""Bounds of every output centre [N] (docs/tuning.md: about 15 % of the actuator's force)."""
SYMMETRIC_GROUPS = ((0, 1), (2, 3), (4,))
"""Controllers (0-based) tuned together with ``symmetric``: front pair, rear pair, seat."""
ZE_CENTRE = SET_NAMES.index("ZE")
"""Index of the centre of the ZE output set (c4), held at 0 by ``fix_c4``."""
STRUCTURES = ("free", "antisymmetric")
"""Structure of each controller's seven centres: all free, or odd about ZE
(``c_{8-k} = -c_k``, ``c4 = 0``: c1..c3 free)."""
EVALUATED_OUTPUTS = CONTROLLED_POINTS + ("z_c", "pitch", "roll")
"""Outputs whose ISE and peak :func:`evaluate_centres` reports."""
SETTLE_TIME = 5.0
"""Time on a flat road after which :func:`evaluate_centres` reads the rest offset [s]."""


@dataclass(frozen=True)
class TuningSettings:
    """Settings of one tuning run (defaults: the paper's Table 2 and docs/tuning.md).

    Parameters
    ----------
    mode : {"lockstep", "cooperative", "joint"}
    n_food : int
        Food sources FS = employed = onlookers (colony 40 -> 20).
    cycles : int
        MCN (30).
    limit : float or None
        Abandonment limit; ``None`` = onlookers x D (eq. 18).
    seed : int
    onlooker : {"roulette", "karaboga"}
    update : {"batch", "sequential"}
        ``batch``: a phase's 20 candidates are built from the population at
        the phase start and simulated together on all workers; ``sequential``
        is the original one-by-one update (no parallelism).
    bounds : (float, float)
        Lower and upper bound of every centre [N].
    fix_c4 : bool
        Keep the centre of ZE at 0 (no static force bias).
    objective : {"normalised", "raw"}
    periods : float
        Training horizon in periods of the square road (3 = 9.0 s).
    symmetric : bool
        Tie the left and right controllers: 1 = 2 (front) and 3 = 4 (rear), so
        three colonies (front pair, rear pair, seat) tune 3 x 7 centres, each
        judged by the mean normalised ISE of its controllers. Not in the
        paper; it removes the left/right asymmetry that makes the body roll.
    closed_loop : ClosedLoopSettings
    structure : {"free", "antisymmetric"}
        ``"free"``: ABC moves each controller's seven centres (c4 only with
        ``fix_c4`` False). ``"antisymmetric"``: ABC moves c1, c2, c3; then
        c7 = -c1, c6 = -c2, c5 = -c3 and c4 = 0 exactly, the structure of the
        paper's Table 3 (left/right equal and odd to 0.2 %). Needs bounds
        symmetric about 0. Not in the paper as a constraint (docs/tuning.md).
    controller : {"abcf", "lqr"}
        What is tuned: the ABCF output centres, or the weights of the LQR
        (``lqr``; requires ``mode="joint"``, the force actuator, and neither
        ``fix_c4`` nor ``symmetric``; ``bounds`` do not apply).
    lqr : LQRTuningSettings
        The LQR's decision variables, their bounds and its force bound.
    optimiser : {"abc", "pso", "de", "cmaes", "random"}
        ABC (:mod:`tuning.optimisers.colony`), or another optimiser of
        :mod:`tuning.optimisers.lockstep` at ABC's budget of ``n_food + 2 n_food
        cycles`` simulations, one population of ``n_food`` per colony (not in
        the paper; docs/tuning.md, "Other optimisers"). Only ABC is
        checkpointed and resumable.
    cost : CostWeights
        The cost of a candidate: the paper's ISE (default) or a weighted sum of
        the terms of :data:`tuning.costs.COST_TERMS`, each over the passive
        vehicle's value (docs/tuning.md, "Composite costs"; needs ``objective``
        ``"normalised"``).
    training : TrainingSet
        The roads and plants every candidate is scored on (default the square
        road, nominal plant); a candidate costs ``training.size`` simulations.
    """

    mode: str = "lockstep"
    n_food: int = DEFAULT_FOOD_SOURCES
    cycles: int = DEFAULT_CYCLES
    limit: float | None = None
    seed: int = 0
    onlooker: str = "roulette"
    update: str = "batch"
    bounds: tuple[float, float] = DEFAULT_BOUNDS
    fix_c4: bool = False
    objective: str = "normalised"
    periods: float = TRAINING_PERIODS
    symmetric: bool = False
    closed_loop: ClosedLoopSettings = field(default_factory=ClosedLoopSettings)
    controller: str = "abcf"
    lqr: LQRTuningSettings = field(default_factory=LQRTuningSettings)
    structure: str = "free"
    optimiser: str = "abc"
    cost: CostWeights = field(default_factory=CostWeights)
    training: TrainingSet = field(default_factory=TrainingSet)

    def __post_init__(self) -> None:
        if not isinstance(self.cost, CostWeights) or not isinstance(self.training, TrainingSet):
            raise ValueError("cost must be a tuning.costs.CostWeights and training a "
                             "tuning.costs.TrainingSet")
        if self.composite and self.objective != "normalised":
            raise ValueError("a composite cost or training set is normalised by the passive "
                             "vehicle term by term: it needs objective 'normalised', got "
                             f"{self.objective!r}")
        require_choice("optimiser", self.optimiser, OPTIMISERS)
        require_choice("mode", self.mode, MODES)
        require_choice("controller", self.controller, CONTROLLERS)
        require_choice("structure", self.structure, STRUCTURES)
        if self.controller == "lqr":
            if self.mode != "joint":
                raise ValueError(f"the LQR is tuned as one colony on the mean normalised ISE "
                                 f"(mode 'joint'), got mode {self.mode!r}")
            if self.fix_c4 or self.symmetric:
                raise ValueError("fix_c4 and symmetric are ABCF settings; the LQR has none")
            if self.closed_loop.actuator != "force":
                raise ValueError("the LQR drives the force actuator; got actuator "
                                 f"{self.closed_loop.actuator!r}")
        require_choice("objective", self.objective, OBJECTIVES)
        require_choice("onlooker", self.onlooker, ONLOOKER_SCHEMES)
        require_choice("update", self.update, UPDATE_MODES)
        require_int("n_food", self.n_food, MIN_FOOD_SOURCES, MAX_FOOD_SOURCES)
        require_int("cycles", self.cycles, 0, MAX_CYCLES)
        require_int("seed", self.seed, 0)
        if self.limit is not None:
            check_limit(self.limit)
        lo, hi = require_range("bounds", self.bounds, "N")
        if not math.isfinite(float(hi) - float(lo)):
            raise ValueError(f"bounds too wide: {hi:g} - ({lo:g}) N overflows")
        object.__setattr__(self, "bounds", (lo, hi))
        if self.fix_c4 and not lo <= 0.0 <= hi:
            raise ValueError(f"fix_c4 needs bounds that contain 0, got {lo:g} .. {hi:g} N")
        require_positive("periods", self.periods)
        if self.structure == "antisymmetric" and lo != -hi:
            raise ValueError(f"structure 'antisymmetric' (c7 = -c1 ...) needs bounds symmetric "
                             f"about 0, got {lo:g} .. {hi:g} N")

    @property
    def groups(self) -> tuple[tuple[int, ...], ...]:
        """Controllers (0-based) tuned by each colony."""
        return SYMMETRIC_GROUPS if self.symmetric else tuple((k,) for k in range(N_CONTROLLERS))

    @property
    def free_centres(self) -> np.ndarray:
        """Indices (0-based) of the centres that ABC moves."""
        if self.structure == "antisymmetric":
            return np.arange(ZE_CENTRE)
        return np.array([k for k in range(N_CENTRES) if not (self.fix_c4 and k == ZE_CENTRE)])

    @property
    def mirrored_centres(self) -> np.ndarray:
        """Indices (0-based) set to minus the free centres (antisymmetric: c7, c6, c5), or none."""
        if self.structure == "antisymmetric":
            return N_CENTRES - 1 - self.free_centres
        return np.array([], dtype=int)

    def free_dim(self) -> int:
        """Dimension of the decision vector of one colony (LQR: its tuned weights)."""
        return len(self.lqr.log_bounds) if self.controller == "lqr" else len(self.free_centres)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (the ``lqr`` entry only for an LQR run, so an ABCF run's
        fingerprint is that of earlier versions plus ``controller``)."""
        d = asdict(self)
        d["closed_loop"]["fuzzy"] = asdict(self.closed_loop.fuzzy)
        if self.controller == "lqr":
            d["lqr"] = {"force_bound": self.lqr.force_bound, "model": self.lqr.model,
                        "log_bounds": [list(r) for r in self.lqr.log_bounds]}
        else:
            del d["lqr"]
        if self.optimiser == "abc":  # ABC runs keep the fingerprints of earlier versions
            del d["optimiser"]
        del d["cost"], d["training"]
        if self.cost != CostWeights():
            d["cost"] = self.cost.text
        if self.training != TrainingSet():
            d["training_set"] = self.training.to_dict()
        return d

    @property
    def composite(self) -> bool:
        """True when candidates are scored by :class:`tuning.costs.CompositeCost` (any cost
        or training set other than the paper's ISE on the square road)."""
        return self.cost != CostWeights() or self.training != TrainingSet()

    @property
    def budget(self) -> int:
        """Candidates of a run without scouts: FS + 2 FS x MCN (ABC adds one per cycle
        in which a colony scouts; the other optimisers spend exactly this); each costs
        ``training.size`` simulations."""
        return self.n_food * (1 + 2 * self.cycles)


def expand_centres(settings: TuningSettings, free: np.ndarray) -> np.ndarray:
    """The 5 x 7 centres [N] of free centres, in the settings' structure.

    Parameters
    ----------
    settings : TuningSettings
        Its groups (``symmetric``) and structure (free centres, mirrored ones).
    free : ndarray, shape (S, groups, n_free) or (S, groups * n_free)
        The decision vectors ABC moves (:meth:`TuningSettings.free_dim` per group).

    Returns
    -------
    ndarray, shape (S, 5, 7)
        Centres of the free ones; the others 0 (``fix_c4``) or mirrored
        (``antisymmetric``: ``c_{8-k} = -c_k``, ``c4 = 0``).
    """
    groups, idx, mirror = settings.groups, settings.free_centres, settings.mirrored_centres
    free = np.asarray(free, float).reshape(-1, len(groups), len(idx))
    out = np.zeros((free.shape[0], N_CONTROLLERS, N_CENTRES))
    for g, members in enumerate(groups):
        for k in members:
            out[:, k, idx] = free[:, g]
            if mirror.size:
                out[:, k, mirror] = -free[:, g]
    return out


def make_loop(settings: "TuningSettings", parameters: Parameters | None = None,
              workers: int = DEFAULT_WORKERS, compile: Any = None
              ) -> TrainingLoop | LQRTrainingLoop:
    """The compiled training loop of a run: ABCF (:class:`TrainingLoop`) or LQR."""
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
    message : str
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


class _Objective:
    """Maps ABC candidates to closed-loop costs, counting what happens.

    Colony ``g`` tunes the controllers of group ``g`` (one controller each, or
    the left/right pairs with ``symmetric``) and is judged by the mean
    normalised ISE of its group.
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
        """(S, groups, n_free) free centres -> (S, 5, 7) centres."""
        return expand_centres(self.s, free)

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

    def _score(self, centres: np.ndarray) -> np.ndarray:
        if self.composite is not None:
            return self._score_composite(centres)
        batch = self.loop.costs(centres)
        self.counts["simulations"] += centres.shape[0]
        self.counts["rejected"] += int(batch.rejected.sum())
        self.counts["diverged"] += int(batch.diverged.sum())
        self.counts["overpressure"] += int(batch.overpressure.sum())
        return batch.ise / self.scale

    def lockstep(self, X: np.ndarray) -> np.ndarray:
        return self._group_mean(self._score(self.full(X)))

    def cooperative(self, X: np.ndarray) -> np.ndarray:
        S, G = X.shape[0], len(self.groups)
        cand = self.full(X)
        sets = np.repeat(self.coop_best[None, None], S * G, axis=0).reshape(
            S, G, N_CONTROLLERS, N_CENTRES)
        for g, members in enumerate(self.groups):
            sets[:, g, list(members)] = cand[:, list(members)]
        cost = self._score(sets.reshape(-1, N_CONTROLLERS, N_CENTRES)).reshape(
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
        cand = self.full(X.reshape(X.shape[0], len(self.groups), -1))
        return self._score(cand).mean(axis=1)

    def lqr(self, X: np.ndarray) -> np.ndarray:
        """LQR candidates (log10 weights): mean normalised ISE; unstable designs cost inf
        and count as diverged simulations."""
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
        return {"counts": dict(self.counts), "coop_best": self.coop_best.tolist(),
                "coop_cost": jsonable(self.coop_cost), "unstable": int(self.unstable)}

    def restore(self, data: dict) -> None:
        self.unstable = int(data.get("unstable", 0))
        self.counts = {k: int(v) for k, v in data["counts"].items()}
        self.coop_best = np.array(data["coop_best"], float)
        # +inf is "inf" (model.workbench.files.jsonable); checkpoints of earlier versions wrote None
        self.coop_cost = np.array([np.inf if c is None else float(c) for c in data["coop_cost"]])


def _best_centres(obj: _Objective, state: ABCState, mode: str) -> np.ndarray:
    if obj.s.controller == "lqr":
        return np.asarray(state.best_x, float).reshape(-1).copy()
    if mode == "joint":
        return obj.full(state.best_x.reshape(1, len(obj.groups), -1))[0]
    return obj.full(state.best_x[None])[0]


def cycle_callback(obj: _Objective, mode: str, ck: Path | None, fingerprint: Any,
                   best_per_cycle: list, elapsed_before: float, t_start: float,
                   processes: int, progress: Callable | None, K: int
                   ) -> Callable[[ABCState], bool]:
    """The ABC callback of a tuning run (offline and online): after each cycle, record its
    best centres, write the checkpoint and report progress.

    The checkpoint and the progress report of a cycle go together: a Ctrl-C or SIGTERM
    arriving in between is delivered after both, so what the command says about the last
    checkpoint is always true.
    """
    def callback(st: ABCState) -> bool:
        best_per_cycle.append(_best_centres(obj, st, mode))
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
    t_start = time.perf_counter()
    if loop is None:
        loop = make_loop(s, parameters, workers=workers)
    if fingerprint is None:
        fingerprint = run_fingerprint(s, loop)
    obj = _Objective(loop, s, workers)
    n_free = len(s.free_centres)
    lo, hi = s.bounds
    n_groups = len(s.groups)
    if s.controller == "lqr":
        bounds = s.lqr.bounds
        fun, K = obj.lqr, 1
    elif s.mode == "joint":
        bounds = np.tile([lo, hi], (n_groups * n_free, 1))
        fun, K = obj.joint, 1
    else:
        bounds = np.tile([lo, hi], (n_free, 1))
        fun, K = (obj.lockstep if s.mode == "lockstep" else obj.cooperative), n_groups

    best_per_cycle: list[np.ndarray] = []
    elapsed_before = 0.0
    processes = 1
    state = None
    ck = Path(checkpoint) if checkpoint else None
    trace = SimulationTrace(fun, K)
    if s.optimiser != "abc":
        if resume or resume_from is not None:
            raise ValueError(f"--resume: only ABC runs are checkpointed; --optimiser "
                             f"{s.optimiser} keeps no state to continue from (rerun)")
        res = _minimize_other(s, trace, bounds, K, progress)
        per_cycle = [_best_centres(obj, b, s.mode) for b in res.best_per_cycle]
        # no checkpoint is written: ck names the file that tuning.job may promote (absent)
        return _result(s, obj, loop, res, per_cycle, trace, 0.0, t_start, 1, ck)
    if resume and resume_from is None:
        if ck is None:
            raise ValueError("--resume: no checkpoint given")
        resume_from = read_checkpoint(ck, fingerprint, s.cycles)
    if resume_from is not None:
        if resume_from.fingerprint != fingerprint:  # an already read one: check it too
            read_checkpoint(resume_from.path, fingerprint, s.cycles)
        state = resume_from.state
        obj.restore(resume_from.objective)
        best_per_cycle = [np.array(b) for b in resume_from.best_per_cycle]
        elapsed_before = resume_from.elapsed
        processes = resume_from.processes + 1

    callback = cycle_callback(obj, s.mode, ck, fingerprint, best_per_cycle,
                              elapsed_before, t_start, processes, progress, K)
    res = minimize_abc(trace, bounds, seed=s.seed, n_food=s.n_food, max_cycles=s.cycles,
                       limit=s.limit, onlooker=s.onlooker, update=s.update, vectorized=True,
                       n_colonies=K, callback=callback, state=state)
    return _result(s, obj, loop, res, best_per_cycle, trace, elapsed_before, t_start, processes,
                   ck)


def _result(s: TuningSettings, obj: _Objective, loop: Any, res: Any, best_per_cycle: list,
            trace: SimulationTrace, elapsed_before: float, t_start: float, processes: int,
            ck: Path | None) -> TuningResult:
    """The :class:`TuningResult` of a finished search ``res`` (ABC or another optimiser)."""
    centres = _best_centres(obj, res.state, s.mode)
    status = STATUS_OK if np.all(np.isfinite(res.state.best_f)) else STATUS_NO_FINITE_COST
    weights = gain = None
    if s.controller == "lqr":
        final = loop.costs(centres[None]).batch
        weights = s.lqr.weights(centres)
        design = loop.design(centres)
        gain = None if design is None else design.K
    else:
        final = loop.costs(centres)
    history = np.asarray(res.history, float).reshape(len(res.history), -1)
    if history.shape[1] == 1:
        history = np.repeat(history, N_CONTROLLERS, axis=1)
    elif history.shape[1] != N_CONTROLLERS:  # one column per group -> per controller
        group_of = {k: g for g, members in enumerate(s.groups) for k in members}
        history = history[:, [group_of[k] for k in range(N_CONTROLLERS)]]
    stats = {"abc_evaluations": int(res.nfev), "objective_calls": int(res.n_calls),
             "closed_loop_simulations": obj.counts["simulations"],
             "rejected": obj.counts["rejected"], "diverged": obj.counts["diverged"],
             "overpressure": obj.counts["overpressure"],
             "scouts": np.atleast_1d(res.n_scouts).tolist(),
             "nonfinite_costs": np.atleast_1d(res.n_nonfinite).tolist(),
             "final_pressure_ratio": float(final.pressure_ratio[0]),
             "final_saturated_steps": int(final.saturated_steps[0]),
             "final_clamped_steps": int(final.clamped_steps[0])}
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
    if status != STATUS_OK:
        stats["colonies_without_finite_cost"] = [
            int(k) + 1 for k in np.flatnonzero(~np.isfinite(res.state.best_f))]
    return TuningResult(centres=None if s.controller == "lqr" else centres, ise=final.ise[0],
                        passive_ise=obj.passive, history=history,
                        best_per_cycle=np.array(best_per_cycle), stats=stats,
                        wall_time=elapsed_before + time.perf_counter() - t_start, settings=s,
                        message=res.message, status=status, processes=processes,
                        checkpoint=ck, controller=s.controller, weights=weights, gain=gain,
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
    training set (vehicle level: mean of the five controllers), for ``stats``."""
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
    """Axis label of a cost of this objective (and composite cost, if not the paper's)."""
    if cost is not None and cost != CostWeights():
        return f"composite cost ({cost.text}) / passive"
    return "ISE / passive ISE" if objective == "normalised" else "ISE [m^2 s]"


def evaluate_centres(loop: TrainingLoop, centres: np.ndarray, settle: float = SETTLE_TIME
                     ) -> dict[str, Any]:
    """Closed-loop figures of one set of centres on the training road.

    Returns ISE and peak of each controlled output with the ratio to
    passive, and the rest offset: where the corners settle on a flat road
    after ``settle`` seconds [m] (a free ``c4`` can build in a static bias).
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

