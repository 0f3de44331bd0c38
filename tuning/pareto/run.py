"""Pareto fronts of the ABCF and the LQR: ``python -m tuning.pareto`` (docs/pareto.md).

The paper tunes each controller for one cost. :func:`run_pareto` instead
searches, with pymoo's NSGA-II (:mod:`tuning.pareto.search`), the trade-off
between two or more vehicle-level terms of :data:`tuning.costs.TERM_NAMES`
(e.g. the ISE against the seat's Wk-weighted RMS acceleration), over the same
decision variables as ``python -m tuning.abc``:

``abcf``
    the free output centres of every colony of the main job's structure
    (:meth:`tuning.settings.TuningSettings.main_job`, left/right symmetric: 3 groups x c1..c3,
    9 variables in ``[-500, 500]`` N), mapped to the 5 x 7 centres by
    :func:`tuning.settings.expand_centres`;
``lqr``
    the log10 Bryson values of :data:`tuning.lqr_loop.LQR_TUNED_WEIGHTS`
    within :attr:`tuning.lqr_loop.LQRTuningSettings.bounds`.

Each candidate is scored by :class:`tuning.costs.CompositeCost` on a training
set (:class:`tuning.costs.TrainingSet`: roads and robust draws): every
objective is a term averaged over the five controllers and divided by the
passive vehicle's value in the same scenario, so the passive vehicle is 1 on
every axis (``force`` is over ``A_p P_s``). A rejected candidate (a diverged
run, or an unstable LQR design) has ``inf`` objectives; NSGA-II is told
:data:`tuning.optimisers.lockstep.PENALTY` instead and it is counted.

The budget is counted in simulations: a candidate costs
:attr:`TrainingSet.size` of them, and the run evaluates exactly
``budget / size`` candidates (the last generation cut). With ``out``, a
checkpoint (:data:`CHECKPOINT_NAME`) is written after every generation,
sealed and fingerprinted; ``resume=True`` replays it and continues, to the
same front bit for bit; a checkpoint of other settings is refused naming the
first setting that differs.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Callable, Mapping

import numpy as np

from model.controllers.abcf import TABLE3
from model.compute.batch import DEFAULT_WORKERS
from model.workbench.errors import SettingError
from model.workbench.files import jsonable, write_json
from model.workbench.outputs import seal, unseal
from model.parameters import Parameters
from model.roads.profiles import TRAINING_PERIODS
from model.workbench.validation import require_choice, require_int

from tuning.checkpoint import CheckpointRefused, read_checkpoint_json
from tuning.fingerprint import fingerprint_difference, run_fingerprint
from tuning.costs import TERM_NAMES, CompositeCost, CostWeights, TrainingSet
from tuning.lqr_loop import LQRTuningSettings
from tuning.optimisers.lockstep import PENALTY
from tuning.pareto.search import MIN_POP_SIZE, Archive, minimize_nsga2
from tuning.settings import CONTROLLERS, TuningSettings, check_training, expand_centres
from tuning.tune import make_loop

__all__ = ["ParetoSettings", "ParetoProgress", "ParetoResult", "run_pareto", "default_tuning",
           "decision_bounds", "decision_names", "candidates_of", "paper_terms", "CHECKPOINT_NAME",
           "CHECKPOINT_FORMAT", "DEFAULT_OBJECTIVES", "GROUP_NAMES", "read_pareto_checkpoint",
           "has_checkpoint"]

CHECKPOINT_NAME = "pareto_checkpoint.json"
"""File name of the checkpoint in ``--out``."""
CHECKPOINT_FORMAT = "abcf-suspension/pareto_checkpoint/1"
"""Tag of the checkpoint layout."""
MAX_CHECKPOINT_BYTES = 256 * 1024 ** 2
"""Largest checkpoint read [bytes]."""
DEFAULT_OBJECTIVES = ("ise", "seat_wk")
"""The default trade-off: the paper's ISE against seat comfort."""
GROUP_NAMES = {(0, 1): "front", (2, 3): "rear", (4,): "seat"}
"""Names of the symmetric groups of controllers in decision-variable names."""

_D = TuningSettings()


def default_tuning(controller: str = "abcf", periods: float = TRAINING_PERIODS,
                   force_bound: float | None = None) -> TuningSettings:
    """The run settings whose decision variables and loop a front uses.

    ABCF: the main job's (:meth:`tuning.settings.TuningSettings.main_job`:
    antisymmetric, left/right symmetric), what ``python -m tuning.abc`` tunes by
    default. LQR: one joint colony over the tuned weights (``force_bound`` [N],
    default the ABCF's 500 N authority).

    Parameters
    ----------
    controller : {"abcf", "lqr"}
        What the front tunes: the ABCF centres or the LQR's weights.
    periods : float
        Training horizon in periods of the square road.
    force_bound : float, optional
        LQR only: saturation of the commanded forces [N].

    Returns
    -------
    TuningSettings
        The settings of the loop and the decision variables.
    """
    require_choice("controller", controller, CONTROLLERS)
    if controller == "lqr":
        lqr = LQRTuningSettings() if force_bound is None \
            else LQRTuningSettings(force_bound=force_bound)
        return TuningSettings(controller="lqr", mode="joint", lqr=lqr, periods=periods)
    if force_bound is not None:
        raise ValueError("force_bound applies to controller 'lqr' (the ABCF's force is "
                         "bounded by its centres)")
    return TuningSettings.main_job(periods=periods)


@dataclass(frozen=True)
class ParetoSettings:
    """Settings of one Pareto front.

    Parameters
    ----------
    controller : {"abcf", "lqr"}
        What the front tunes: the ABCF centres or the LQR's weights.
    objectives : tuple of str
        At least two distinct names of :data:`tuning.costs.TERM_NAMES`.
    budget : int
        Simulations to spend; a multiple of ``training.size`` (each candidate
        costs that many) and at least ``pop_size`` candidates. Default the
        Table 2 budget, 1 220 (61 generations of 20 on the square road).
    pop_size : int
        NSGA-II's population and offspring per generation (default the
        colony's 20 food sources).
    seed : int
        Seed of NSGA-II's random choices.
    training : TrainingSet
        Roads and robust draws each candidate is scored on.
    tuning : TuningSettings, optional
        The loop and decision variables (default :func:`default_tuning`).
    """

    controller: str = "abcf"
    objectives: tuple[str, ...] = DEFAULT_OBJECTIVES
    budget: int = _D.budget
    pop_size: int = _D.n_food
    seed: int = 0
    training: TrainingSet = field(default_factory=TrainingSet)
    tuning: TuningSettings | None = None

    def __post_init__(self) -> None:
        require_choice("controller", self.controller, CONTROLLERS)
        if isinstance(self.objectives, str):
            raise ValueError("objectives must be a sequence of term names, e.g. "
                             "('ise', 'seat_wk')")
        names = tuple(str(n).strip() for n in self.objectives)
        for n in names:
            require_choice("objective", n, TERM_NAMES)
        if len(set(names)) != len(names):
            raise ValueError(f"each objective may be given once, got {', '.join(names)}")
        if len(names) < 2:
            raise ValueError(f"a Pareto front needs at least two objectives, got "
                             f"{', '.join(names) or 'none'} (e.g. ise and seat_wk)")
        object.__setattr__(self, "objectives", names)
        require_int("pop_size", self.pop_size, MIN_POP_SIZE)
        require_int("seed", self.seed, 0)
        require_int("budget", self.budget, 1)
        size = self.training.size
        if self.budget % size:
            raise ValueError(f"budget {self.budget} simulations is not a whole number of "
                             f"candidates of {size} simulations each (roads x plants); give "
                             f"a multiple of {size}")
        if self.budget // size < self.pop_size:
            raise SettingError(f"budget {self.budget} simulations is {self.budget // size} "
                               f"candidates, less than one generation of {self.pop_size} "
                               f"(pop_size)", "pop_size")
        tuning = self.tuning if self.tuning is not None else default_tuning(self.controller)
        if tuning.controller != self.controller:
            raise ValueError(f"tuning settings are for {tuning.controller!r}, not "
                             f"{self.controller!r}")
        check_training(tuning, "offline")  # each candidate on fresh runs from rest
        object.__setattr__(self, "tuning", tuning)

    @property
    def candidates(self) -> int:
        """Candidates the run evaluates: budget / simulations per candidate."""
        return self.budget // self.training.size

    @property
    def objective_columns(self) -> list[int]:
        """Indices of the objectives in :data:`TERM_NAMES`."""
        return [TERM_NAMES.index(n) for n in self.objectives]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form.

        Returns
        -------
        dict
            The settings as JSON values, ``training`` and ``tuning`` as dicts.
        """
        return {"controller": self.controller, "objectives": list(self.objectives),
                "budget": self.budget, "pop_size": self.pop_size, "seed": self.seed,
                "candidates": self.candidates, "training": self.training.to_dict(),
                "algorithm": "NSGA-II (pymoo)", "penalty": PENALTY}


def decision_bounds(tuning: TuningSettings) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) of the decision vector: [N] for ABCF centres, log10 for LQR weights.

    Parameters
    ----------
    tuning : TuningSettings
        The run settings of the front (:attr:`ParetoSettings.tuning`).

    Returns
    -------
    lower, upper : ndarray, shape (D,)
        The bounds.
    """
    if tuning.controller == "lqr":
        b = tuning.lqr.bounds
        return b[:, 0].copy(), b[:, 1].copy()
    dim = len(tuning.groups) * len(tuning.free_centres)
    lo, hi = tuning.bounds
    return np.full(dim, float(lo)), np.full(dim, float(hi))


def decision_names(tuning: TuningSettings) -> tuple[str, ...]:
    """Names of the decision variables (``front_c1`` ... or ``log10_heave`` ...).

    Parameters
    ----------
    tuning : TuningSettings
        The run settings of the front (:attr:`ParetoSettings.tuning`).

    Returns
    -------
    tuple of str
        One name per decision variable.
    """
    if tuning.controller == "lqr":
        return tuple(f"log10_{n}" for n in tuning.lqr.names)
    out = []
    for members in tuning.groups:
        group = GROUP_NAMES.get(tuple(members), "ctrl" + "_".join(str(m + 1) for m in members))
        out.extend(f"{group}_c{k + 1}" for k in tuning.free_centres)
    return tuple(out)


def candidates_of(tuning: TuningSettings, X: np.ndarray) -> list:
    """Decision vectors -> what the loop's ``theta`` takes: (5, 7) centres or log10 vectors.

    Parameters
    ----------
    tuning : TuningSettings
        The run settings of the front (:attr:`ParetoSettings.tuning`).
    X : ndarray, shape (n, D)
        Decision vectors.

    Returns
    -------
    list
        One candidate per row: the (5, 7) centres [N] (ABCF) or the log10 vector (LQR).
    """
    X = np.atleast_2d(np.asarray(X, float))
    if tuning.controller == "lqr":
        return [x.copy() for x in X]
    return list(expand_centres(tuning, X))


@dataclass(frozen=True)
class ParetoProgress:
    """What the callback of :func:`run_pareto` is told after each generation.

    Parameters
    ----------
    generation : int
        Generations done.
    candidates : int
        Candidates evaluated so far.
    simulations : int
        Simulations budgeted so far (candidates x training-set size).
    front_size : int
        Points of the current non-dominated front.
    rejected : int
        Candidates rejected so far (``inf`` objectives).
    replaying : bool
        Whether the generation was replayed from a checkpoint.
    """

    generation: int
    candidates: int
    simulations: int
    front_size: int
    rejected: int
    replaying: bool


@dataclass(frozen=True)
class ParetoResult:
    """Outcome of :func:`run_pareto`.

    Attributes
    ----------
    settings : ParetoSettings
        The front's settings.
    X : ndarray, shape (candidates, D)
        Every candidate evaluated, in order.
    values : ndarray, shape (candidates, len(TERM_NAMES))
        Every term of each (normalised, over the training set; ``inf`` rejected).
    front : ndarray of int
        Rows of the non-dominated candidates, by increasing first objective.
    decision_names : tuple of str
        One name per column of ``X`` (:func:`decision_names`).
    counts : dict
        ``candidates``, ``simulations`` (budgeted: candidates x size),
        ``simulations_run`` (unstable LQR designs are not simulated),
        ``rejected`` (candidates with inf objectives), ``unstable``,
        ``generations``, ``processes``.
    paper : ndarray, shape (len(TERM_NAMES),) or None
        The terms of the paper's Table 3 centres (ABCF loop, same training set).
    finished : bool
        False when a callback stopped the run before the budget was spent.
    wall_time : float
        [s] of the search in every process that ran it.
    fingerprint : dict
        Everything that changes the front (settings, loop, code), as in the checkpoint.
    """

    settings: ParetoSettings
    X: np.ndarray
    values: np.ndarray
    front: np.ndarray
    decision_names: tuple
    counts: dict
    paper: np.ndarray | None
    finished: bool
    wall_time: float
    fingerprint: dict

    @property
    def front_X(self) -> np.ndarray:
        """(n, D) decision vectors of the front."""
        return self.X[self.front]

    @property
    def front_values(self) -> np.ndarray:
        """(n, len(TERM_NAMES)) every term of the front's points."""
        return self.values[self.front]

    @property
    def front_objectives(self) -> np.ndarray:
        """(n, k) the objectives of the front's points."""
        return self.front_values[:, self.settings.objective_columns]


def _cost(tuning: TuningSettings, parameters: Parameters | None, training: TrainingSet,
          workers: int, compile: Any) -> tuple[Any, CompositeCost]:
    loop = make_loop(tuning, parameters, workers, compile)
    return loop, CompositeCost(loop, CostWeights(), training, workers)


def paper_terms(cost: CompositeCost) -> np.ndarray:
    """Every term (len(TERM_NAMES),) of the paper's Table 3 centres under an ABCF ``cost``.

    Parameters
    ----------
    cost : CompositeCost
        A composite cost of an ABCF loop.

    Returns
    -------
    ndarray, shape (len(TERM_NAMES),)
        The normalised terms [-] over the cost's training set.
    """
    return cost.objectives(cost.terms([np.asarray(TABLE3, float)]), TERM_NAMES)[0]


def _fingerprint(settings: ParetoSettings, loop: Any) -> dict[str, Any]:
    from importlib import metadata
    pareto = settings.to_dict()
    return jsonable({"pareto": pareto,
                     "run": run_fingerprint(replace(settings.tuning, seed=0), loop),
                     "versions": {"pymoo": metadata.version("pymoo")}})


def _write_checkpoint(path: Path, fingerprint: Mapping[str, Any], archive: Archive,
                      counts: Mapping[str, int], elapsed: float, processes: int) -> None:
    doc = {"format": CHECKPOINT_FORMAT, "run": dict(fingerprint),
           "generations": [{"X": x, "values": v} for x, v in zip(archive.X, archive.values)],
           "counts": dict(counts), "elapsed": float(elapsed), "processes": int(processes)}
    write_json(path, seal(jsonable(doc)))


def _floats(rows: Any, where: str, shape1: int) -> np.ndarray:
    def leaf(v: Any) -> float:
        if v == "inf":
            return float("inf")
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ValueError(f"{where} holds {v!r}, not a number")
        return float(v)
    if not isinstance(rows, list) or not all(isinstance(r, list) and len(r) == shape1
                                             for r in rows):
        raise ValueError(f"{where} must be a list of rows of {shape1} numbers")
    return np.array([[leaf(v) for v in r] for r in rows], float).reshape(-1, shape1)


def has_checkpoint(folder: str | Path) -> bool:
    """Whether ``folder`` holds something at :data:`CHECKPOINT_NAME` for a resume to read.

    A seed of a seeds run with nothing there (killed before its first
    generation, or never started) starts afresh on ``resume``; anything there,
    even damaged or not a file, is left to :func:`read_pareto_checkpoint`,
    which refuses it in one line.

    Parameters
    ----------
    folder : str or Path
        A front's folder.

    Returns
    -------
    bool
        True when a file, link or folder is at the checkpoint's name.
    """
    return os.path.lexists(Path(folder) / CHECKPOINT_NAME)


def read_pareto_checkpoint(path: str | Path, fingerprint: Mapping[str, Any] | None,
                           lower: np.ndarray, upper: np.ndarray
                           ) -> tuple[Archive, dict, float, int]:
    """Read, unseal and validate a checkpoint: (archive, counts, elapsed [s], processes).

    Parameters
    ----------
    path : str or Path
        The checkpoint file.
    fingerprint : mapping or None
        The resuming run's fingerprint; a checkpoint of another run is refused.
    lower, upper : ndarray, shape (D,)
        The bounds of the decision vector; a candidate outside is refused.

    Returns
    -------
    archive : Archive
        The candidates and values of the generations done.
    counts : dict
        The run's counters.
    elapsed : float
        Wall time of the processes that ran it so far [s].
    processes : int
        Number of processes that ran it so far.

    Raises
    ------
    ValueError
        One line naming the file, the bad entry, or the first setting that
        differs from ``fingerprint``.
    """
    path = Path(path)
    data = read_checkpoint_json(path, MAX_CHECKPOINT_BYTES)
    body = unseal(data, f"checkpoint {path}")
    if body.get("format") != CHECKPOINT_FORMAT:
        raise ValueError(f"checkpoint {path}: format must be {CHECKPOINT_FORMAT!r}, got "
                         f"{body.get('format')!r}")
    if fingerprint is not None:
        diff = fingerprint_difference(fingerprint, body.get("run") or {})
        if diff is not None:
            raise CheckpointRefused(diff, path)
    gens = body.get("generations")
    if not isinstance(gens, list):
        raise ValueError(f"checkpoint {path}: generations must be a list")
    archive = Archive()
    for g, gen in enumerate(gens):
        where = f"checkpoint {path}: generations[{g}]"
        if not isinstance(gen, dict):
            raise ValueError(f"{where} must be an object")
        X = _floats(gen.get("X"), f"{where}.X", lower.size)
        V = _floats(gen.get("values"), f"{where}.values", len(TERM_NAMES))
        if len(X) != len(V) or not len(X):
            raise ValueError(f"{where}: X and values need the same, positive, number of rows")
        if not (np.all(np.isfinite(X)) and np.all(X >= lower) and np.all(X <= upper)):
            raise ValueError(f"{where}.X is outside the run's bounds")
        archive.X.append(X)
        archive.values.append(V)
    counts = body.get("counts")
    if not isinstance(counts, dict) or not all(
            isinstance(counts.get(k), int) and counts[k] >= 0 for k in ("simulations_run",
                                                                        "unstable")):
        raise ValueError(f"checkpoint {path}: counts must hold non-negative integers "
                         f"simulations_run and unstable")
    elapsed, processes = body.get("elapsed"), body.get("processes")
    if not isinstance(elapsed, (int, float)) or not elapsed >= 0 \
            or not isinstance(processes, int) or processes < 1:
        raise ValueError(f"checkpoint {path}: elapsed and processes must be non-negative")
    return archive, {k: int(counts[k]) for k in ("simulations_run", "unstable")}, \
        float(elapsed), int(processes)


def run_pareto(settings: ParetoSettings, parameters: Parameters | None = None, *,
               out: str | Path | None = None, workers: int = DEFAULT_WORKERS,
               compile: Any = None, resume: bool = False,
               callback: Callable[[ParetoProgress], bool | None] | None = None,
               paper: bool = True) -> ParetoResult:
    """Search the Pareto front of ``settings`` by NSGA-II.

    Parameters
    ----------
    settings : ParetoSettings
        The front's settings.
    parameters : Parameters, optional
        Plant parameters (default the nominal vehicle).
    out : str or Path, optional
        Folder of the checkpoint (:data:`CHECKPOINT_NAME`, written after
        every generation); None: no checkpoint.
    workers : int
        Threads for the simulations of a generation.
    compile : CompileOptions, optional
        Kernel and arithmetic of the compiled loops.
    resume : bool
        Continue from the checkpoint in ``out`` (refused when its settings differ).
    callback : callable, optional
        ``callback(ParetoProgress)`` after each generation; True stops the run.
    paper : bool
        Also evaluate the paper's Table 3 centres (one candidate, not counted
        in the budget).

    Returns
    -------
    ParetoResult
    """
    t0 = time.perf_counter()
    require_int("workers", workers, 1)
    tuning = settings.tuning
    loop, cost = _cost(tuning, parameters, settings.training, workers, compile)
    lo, hi = decision_bounds(tuning)
    fingerprint = _fingerprint(settings, loop)
    path = Path(out) / CHECKPOINT_NAME if out is not None else None
    old, counts, elapsed, processes = None, {"simulations_run": 0, "unstable": 0}, 0.0, 1
    if resume:
        if path is None:
            raise ValueError("resume needs the folder of the checkpoint (out)")
        old, counts, elapsed, processes = read_pareto_checkpoint(path, fingerprint, lo, hi)
        processes += 1
    n_terms = len(TERM_NAMES)

    def evaluate(X: np.ndarray) -> np.ndarray:
        batch = cost.terms(candidates_of(tuning, X))
        counts["simulations_run"] += int(batch.simulations)
        counts["unstable"] += int(batch.unstable.sum())
        return cost.objectives(batch, TERM_NAMES)

    cols = settings.objective_columns

    def each(archive: Archive, replaying: bool) -> bool | None:
        if path is not None and not replaying:
            _write_checkpoint(path, fingerprint, archive, counts,
                              elapsed + time.perf_counter() - t0, processes)
        if callback is None:
            return None
        from tuning.pareto.search import non_dominated
        V = archive.all_values(n_terms)
        rejected = int((~np.all(np.isfinite(V[:, cols]), axis=1)).sum())
        return callback(ParetoProgress(archive.generations, archive.size,
                                       archive.size * settings.training.size,
                                       len(non_dominated(V[:, cols])), rejected, replaying))

    res = minimize_nsga2(evaluate, lo, hi, cols, budget=settings.candidates,
                         pop_size=settings.pop_size, seed=settings.seed, archive=old,
                         callback=each)
    X, V = res.archive.all_X(lo.size), res.archive.all_values(n_terms)
    ref = None
    if paper and res.finished:
        if tuning.controller == "abcf":
            ref = paper_terms(cost)
        else:
            ref = paper_terms(_cost(replace(default_tuning("abcf"), periods=tuning.periods),
                                    parameters, settings.training, workers, compile)[1])
    rejected = int((~np.all(np.isfinite(V[:, cols]), axis=1)).sum())
    counts = {"candidates": int(len(X)), "simulations": int(len(X)) * settings.training.size,
              "simulations_run": counts["simulations_run"], "rejected": rejected,
              "unstable": counts["unstable"], "generations": res.archive.generations,
              "replayed_generations": res.replayed, "processes": processes}
    return ParetoResult(settings=settings, X=X, values=V, front=res.front,
                        decision_names=decision_names(tuning), counts=counts, paper=ref,
                        finished=res.finished, wall_time=elapsed + time.perf_counter() - t0,
                        fingerprint=fingerprint)
