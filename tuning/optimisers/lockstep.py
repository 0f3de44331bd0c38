"""Other optimisers than ABC, driven in lock-step over colonies at a budget of simulations.

:func:`minimize_lockstep` runs one population per colony (K colonies, each a
D-dimensional box) of pymoo's particle swarm (``pso``), differential
evolution (``de``) or CMA-ES (``cmaes``), or uniform random search
(``random``), through the same vectorised lock-step objective as
:func:`tuning.optimisers.colony.minimize_abc`: ``fun(X)`` with X of shape (S, K, D)
returns (S, K) costs, row s being one closed-loop simulation in which colony
k's candidate is ``X[s, k]`` and cost k the only one colony k sees.

The budget is counted in rows (simulations) and met exactly: the last batch
is cut to the rows that are left (those costs enter the best so far; the
cut population is not told to its algorithm, the run ends). Candidates are
clipped to the bounds before they are evaluated (pymoo's PSO and CMA-ES may
step outside), so nothing outside the box is ever simulated. A non-finite
cost (a rejected run) is told to the algorithm as :data:`PENALTY` and kept
as ``inf`` in the best so far. A population whose algorithm stops by its
own criteria (CMA-ES's tolerances) is restarted with the next seed of its
colony. Every random choice comes from ``seed`` (one
:class:`numpy.random.SeedSequence` child per colony and restart), so a seed
repeats its run bit for bit (docs/tuning.md, "Other optimisers").
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from model.workbench.validation import require_choice, require_int

__all__ = ["MAX_TRACE_ROWS", "OPTIMISERS", "PYMOO_OPTIMISERS", "PENALTY", "LockstepResult", "SimulationTrace",
           "minimize_lockstep", "clip_to_bounds"]

OPTIMISERS = ("abc", "pso", "de", "cmaes", "random")
"""Optimisers of ``python -m tuning.abc --optimiser`` (``abc``: :mod:`tuning.optimisers.colony`)."""
PYMOO_OPTIMISERS = ("pso", "de", "cmaes")
"""Those taken from pymoo (:func:`make_algorithm`)."""
PENALTY = 1.0e6
"""Cost told to a pymoo algorithm for a rejected (non-finite) run; the normalised costs
are of order 1, so it ranks below every finite cost without overflowing CMA-ES's update."""


MAX_TRACE_ROWS = 1_000_000
"""Simulations a :class:`SimulationTrace` records at most (40 MB for five colonies)."""


class SimulationTrace:
    """Wraps a lock-step objective and records each colony's best cost after every row.

    Parameters
    ----------
    fun : callable
        ``fun(X) -> (S, K)`` for X of shape (S, K, D), or ``(S,)`` for
        (S, D) when ``n_colonies`` is 1 and ``squeeze`` is True.
    n_colonies : int
        K, the colonies of the objective.
    max_rows : int
        Rows recorded at most (:data:`MAX_TRACE_ROWS`); later simulations are
        passed through unrecorded, so a very long run keeps bounded memory.

    The objective may take (S, D) and return (S,) when K = 1, as
    :func:`tuning.optimisers.colony.minimize_abc` calls a one-colony objective.
    """

    def __init__(self, fun: Callable[[np.ndarray], np.ndarray], n_colonies: int,
                 max_rows: int | None = None) -> None:
        self.fun = fun
        self.K = n_colonies
        self.max_rows = MAX_TRACE_ROWS if max_rows is None else max_rows
        self.best = np.full(n_colonies, np.inf)
        self.rows: list[np.ndarray] = []

    def __call__(self, X: np.ndarray) -> np.ndarray:
        out = np.asarray(self.fun(X), float)
        cost = out.reshape(-1, self.K)
        for row in cost[:max(self.max_rows - len(self.rows), 0)]:
            with np.errstate(invalid="ignore"):
                self.best = np.where(np.isfinite(row) & (row < self.best), row, self.best)
            self.rows.append(self.best.copy())
        return out

    def trace(self) -> np.ndarray:
        """(simulations, K): each colony's best cost after each simulation (``inf`` before
        its first finite cost).

        Returns
        -------
        ndarray, shape (simulations, K)
            The best costs so far.
        """
        return np.array(self.rows, float).reshape(-1, self.K)


@dataclass(frozen=True)
class LockstepResult:
    """Outcome of :func:`minimize_lockstep`.

    Attributes
    ----------
    best_x : ndarray, shape (K, D)
        Each colony's best candidate (within the bounds).
    best_f : ndarray, shape (K,)
        Its cost (``inf`` if the colony never had a finite cost).
    nfev : int
        Simulations (rows) evaluated: the budget.
    n_calls : int
        Objective calls.
    n_nonfinite : ndarray, shape (K,)
        Non-finite costs per colony.
    restarts : ndarray, shape (K,)
        Restarts of each colony's algorithm (stopped by its own criteria).
    checkpoints : tuple of (ndarray (K, D), ndarray (K,))
        Best candidates and costs after each simulation count in ``at``.
    message : str
        Why the run stopped.
    """

    best_x: np.ndarray
    best_f: np.ndarray
    nfev: int
    n_calls: int
    n_nonfinite: np.ndarray
    restarts: np.ndarray
    checkpoints: tuple
    message: str


def clip_to_bounds(X: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Candidates clipped into ``[lo, hi]`` (broadcast over the leading axes).

    Parameters
    ----------
    X : ndarray, shape (..., K, D)
        Candidates.
    lo, hi : ndarray, shape (K, D)
        Lower and upper bounds.

    Returns
    -------
    ndarray
        ``X`` clipped, a new array.
    """
    return np.minimum(np.maximum(X, lo), hi)


def make_algorithm(name: str, pop_size: int) -> Any:
    """The pymoo algorithm ``name`` with this workbench's settings (docs/tuning.md).

    ``pso``: pymoo's PSO (adaptive inertia and coefficients, w = 0.9, c1 = c2
    = 2 to start, Latin hypercube start) with ``pop_size`` particles.
    ``de``: DE/rand/1/bin, ``pop_size`` vectors, F = 0.5 (pymoo's default),
    CR = 0.9 (Storn and Price 1997's recommendation for non-separable
    problems; pymoo's default is 0.2), and pymoo's polynomial mutation
    after the crossover (probability 0.1, eta 20).
    ``cmaes``: pymoo's wrapper of ``cma`` with its default population
    4 + 3 ln D, sigma 0.1 of the box (normalised), no early stop on
    tolerances (a stop restarts it anyway).

    Parameters
    ----------
    name : {"pso", "de", "cmaes"}
        The algorithm.
    pop_size : int
        Population of PSO and DE (CMA-ES: its own).

    Returns
    -------
    pymoo.core.algorithm.Algorithm
        The algorithm, not yet set up.
    """
    require_choice("optimiser", name, PYMOO_OPTIMISERS)
    if name == "pso":
        from pymoo.algorithms.soo.nonconvex.pso import PSO
        return PSO(pop_size=pop_size)
    if name == "de":
        from pymoo.algorithms.soo.nonconvex.de import DE
        return DE(pop_size=pop_size, variant="DE/rand/1/bin", CR=0.9)
    from pymoo.algorithms.soo.nonconvex.cmaes import CMAES
    return CMAES(tolfun=0.0, tolx=0.0)


class _Population:
    """One colony's pymoo algorithm in ask/tell form, restarted when it stops."""

    def __init__(self, name: str, pop_size: int, lo: np.ndarray, hi: np.ndarray,
                 seeds: np.random.SeedSequence) -> None:
        self.name, self.pop_size, self.lo, self.hi = name, pop_size, lo, hi
        self.seeds = seeds
        self.restarts = -1
        self._start()

    def _start(self) -> None:
        from pymoo.core.problem import Problem
        from pymoo.termination import get_termination
        self.restarts += 1
        seed = int(self.seeds.spawn(1)[0].generate_state(1)[0])
        self.alg = make_algorithm(self.name, self.pop_size)
        problem = Problem(n_var=self.lo.size, n_obj=1, xl=self.lo, xu=self.hi)
        self.alg.setup(problem, termination=get_termination("n_eval", 10 ** 12), seed=seed,
                       verbose=False)

    def ask(self) -> Any:
        if not self.alg.has_next():
            self._start()
        self.pop = self.alg.ask()
        return clip_to_bounds(np.asarray(self.pop.get("X"), float), self.lo, self.hi)

    def tell(self, cost: np.ndarray) -> None:
        told = np.where(np.isfinite(cost), cost, PENALTY)
        self.pop.set("F", told[:, None])
        self.alg.tell(infills=self.pop)


def minimize_lockstep(name: str, fun: Callable[[np.ndarray], np.ndarray], lower: np.ndarray,
                      upper: np.ndarray, *, budget: int, seed: int, pop_size: int,
                      at: tuple[int, ...] = (),
                      progress: Callable[[int, np.ndarray], None] | None = None
                      ) -> LockstepResult:
    """Minimise K lock-step colonies with ``name`` at exactly ``budget`` simulations.

    Parameters
    ----------
    name : {"pso", "de", "cmaes", "random"}
        The optimiser: pymoo's PSO, DE, CMA-ES, or uniform random search.
    fun : callable
        ``fun(X) -> (S, K)`` for X of shape (S, K, D).
    lower, upper : ndarray, shape (K, D)
        Bounds (finite, lower < upper).
    budget : int
        Simulations (rows of X) to spend, >= 1.
    seed : int
        Seed of every random choice (one child per colony and restart).
    pop_size : int
        Population of PSO and DE, and batch of random search (CMA-ES: its own).
    at : tuple of int
        Simulation counts after which the best so far is recorded
        (``checkpoints``; counts beyond the budget are recorded at the end).
    progress : callable, optional
        ``progress(simulations, best_f)`` after each batch.

    Returns
    -------
    LockstepResult
    """
    require_choice("optimiser", name, PYMOO_OPTIMISERS + ("random",))
    require_int("budget", budget, 1)
    require_int("seed", seed, 0)
    require_int("pop_size", pop_size, 1)
    lo, hi = np.asarray(lower, float), np.asarray(upper, float)
    K, D = lo.shape
    root = np.random.SeedSequence(seed)
    if name == "random":
        rng = np.random.default_rng(root)
        pops = None
    else:
        pops = [_Population(name, pop_size, lo[k], hi[k], child)
                for k, child in enumerate(root.spawn(K))]
    best_x, best_f = lo.copy(), np.full(K, np.inf)
    nonfinite = np.zeros(K, int)
    marks = sorted(set(int(a) for a in at))
    checkpoints: list[tuple[np.ndarray, np.ndarray]] = []
    used = calls = 0
    while used < budget:
        if pops is None:
            X = lo + (hi - lo) * rng.random((min(pop_size, budget - used), K, D))
        else:
            asked = [p.ask() for p in pops]
            S = max(len(a) for a in asked)
            # a colony with fewer candidates repeats its last one (its extra costs unused)
            X = np.stack([np.concatenate([a, np.repeat(a[-1:], S - len(a), axis=0)])
                          for a in asked], axis=1)[:budget - used]
        cost = np.asarray(fun(X), float).reshape(X.shape[0], K)
        calls += 1
        for s in range(X.shape[0]):
            ok = np.isfinite(cost[s])
            nonfinite += ~ok
            better = ok & (cost[s] < best_f)
            best_f = np.where(better, cost[s], best_f)
            best_x[better] = X[s, better]
            used += 1
            while marks and marks[0] <= used:
                marks.pop(0)
                checkpoints.append((best_x.copy(), best_f.copy()))
        if pops is not None and used < budget:  # a cut last batch is not told
            for k, p in enumerate(pops):
                p.tell(cost[:len(asked[k]), k])
        if progress is not None:
            progress(used, best_f)
    for _ in marks:  # marks beyond the budget: the final best
        checkpoints.append((best_x.copy(), best_f.copy()))
    restarts = np.zeros(K, int) if pops is None else np.array([p.restarts for p in pops])
    return LockstepResult(best_x=best_x, best_f=best_f, nfev=used, n_calls=calls,
                          n_nonfinite=nonfinite, restarts=restarts,
                          checkpoints=tuple(checkpoints),
                          message=f"Budget of {budget} simulations spent ({name}).")
