"""Other optimisers than ABC at ABC's budget of simulations, in lock-step over colonies.

:class:`LockstepSolver` is the back end of :func:`tuning.optimisers.driver.minimize` for
pymoo's particle swarm (``pso``), differential evolution (``de``) and CMA-ES (``cmaes``),
and uniform random search (``random``): one population per colony (K colonies, each a
D-dimensional box), through the same lock-step :class:`tuning.optimisers.problem.Problem`
as the ABC (:class:`tuning.optimisers.colony.ABCSolver`): each stack of candidate sets is
one closed-loop simulation per row, colony k's candidate being ``X[s, k]`` and cost k the
only one colony k sees.

The budget is counted in rows (simulations) and met exactly: the last batch
is cut to the rows that are left (those costs enter the best so far; the
cut population is not told to its algorithm, the run ends). An iteration is
the budget of an ABC cycle: the first ends after ``pop_size`` simulations (ABC's initial
food sources), each next one ``2 pop_size`` later (its employed bees and onlookers), the
last at the budget; the best so far is recorded at exactly these simulation counts.
Candidates are clipped to the bounds before they are evaluated (pymoo's PSO and CMA-ES may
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

from tuning.optimisers.problem import Problem

__all__ = ["MAX_TRACE_ROWS", "OPTIMISERS", "PYMOO_OPTIMISERS", "PENALTY", "LockstepSolver",
           "LockstepState", "SimulationTrace", "clip_to_bounds", "iteration_ends"]

OPTIMISERS = ("abc", "pso", "de", "cmaes", "random")
"""Optimisers of :func:`tuning.optimisers.driver.minimize` and ``python -m tuning.abc
--optimiser`` (``abc``: :mod:`tuning.optimisers.colony`)."""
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
    :class:`tuning.optimisers.problem.Problem` calls a one-colony vectorised objective.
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


@dataclass(frozen=True, eq=False)
class LockstepState:
    """The best so far of a :class:`LockstepSolver` at the end of an iteration.

    Attributes
    ----------
    best_x : ndarray, shape (K, D)
        Each colony's best candidate (within the bounds).
    best_f : ndarray, shape (K,)
        Its cost (``inf`` if the colony never had a finite cost).
    cycle : int
        Iterations completed (0: the first ``pop_size`` simulations), each the budget of an
        ABC cycle.
    nfev : int
        Simulations (rows) evaluated so far.
    n_calls : int
        Objective calls so far.
    n_nonfinite : ndarray of int, shape (K,)
        Non-finite costs per colony so far.
    history : ndarray, shape (cycle + 1, K)
        Best cost at the end of each iteration.
    restarts : ndarray of int, shape (K,)
        Restarts of each colony's algorithm (stopped by its own criteria).
    """

    best_x: np.ndarray
    best_f: np.ndarray
    cycle: int
    nfev: int
    n_calls: int
    n_nonfinite: np.ndarray
    history: np.ndarray
    restarts: np.ndarray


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


def iteration_ends(pop_size: int, budget: int) -> tuple[int, ...]:
    """Simulation counts at which the iterations of a :class:`LockstepSolver` end.

    Parameters
    ----------
    pop_size : int
        Simulations of the first iteration; each next one has twice as many.
    budget : int
        Simulations of the run; the last iteration ends there.

    Returns
    -------
    tuple of int
        ``pop_size (1 + 2 i)`` below ``budget``, then ``budget``.
    """
    ends = tuple(range(pop_size, budget, 2 * pop_size))
    return ends + (budget,)


class LockstepSolver:
    """K lock-step colonies of a pymoo optimiser, or random search, at a budget of simulations.

    Made by :func:`tuning.optimisers.driver.minimize` (``optimiser`` one of ``"pso"``,
    ``"de"``, ``"cmaes"``, ``"random"``), which starts it and calls :meth:`step` until
    :meth:`has_next` is False.

    Parameters
    ----------
    name : {"pso", "de", "cmaes", "random"}
        The optimiser: pymoo's PSO, DE, CMA-ES (:func:`make_algorithm`), or uniform random
        search.
    problem : Problem
        The objective and the bounds of the K colonies.
    budget : int
        Simulations (rows of candidate sets) to spend, >= 1.
    pop_size : int
        Population of PSO and DE, batch of random search (CMA-ES: its own), and the
        simulations of the first iteration (:func:`iteration_ends`).

    Raises
    ------
    ValueError
        For an invalid setting.
    """

    def __init__(self, name: str, problem: Problem, *, budget: int, pop_size: int) -> None:
        require_choice("optimiser", name, PYMOO_OPTIMISERS + ("random",))
        self.name = name
        self.budget = require_int("budget", budget, 1)
        self.pop_size = require_int("pop_size", pop_size, 1)
        self.problem = problem
        self.lo, self.hi = problem.lower, problem.upper
        self.K, self.D = self.lo.shape
        self.ends = iteration_ends(self.pop_size, self.budget)

    def start(self, seed: int | np.random.SeedSequence | None) -> None:
        """Seed the populations and run the first iteration.

        Parameters
        ----------
        seed : int, SeedSequence or None
            Root of every random choice (one :class:`numpy.random.SeedSequence` child per
            colony and restart); an int must be >= 0, None draws fresh entropy.
        """
        if isinstance(seed, np.random.Generator):
            raise ValueError(f"seed of optimiser {self.name!r} must be an int, a "
                             "SeedSequence or None, got a Generator")
        if seed is not None and not isinstance(seed, np.random.SeedSequence):
            require_int("seed", seed, 0)
        root = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
        K = self.K
        if self.name == "random":
            self.rng = np.random.default_rng(root)
            self.pops = None
        else:
            self.pops = [_Population(self.name, self.pop_size, self.lo[k], self.hi[k], child)
                         for k, child in enumerate(root.spawn(K))]
        self.best_x, self.best_f = self.lo.copy(), np.full(K, np.inf)
        self.n_nonfinite = np.zeros(K, int)
        self.records: list[tuple[np.ndarray, np.ndarray]] = []
        self.used = 0
        self.problem.nfev = self.problem.n_calls = 0
        self.cycle = -1
        self.step()

    def has_next(self) -> bool:
        """Whether an iteration is left (the budget is not spent).

        Returns
        -------
        bool
            True while :meth:`step` has an iteration to run.
        """
        return self.cycle + 1 < len(self.ends)

    def step(self) -> None:
        """Run batches until the next iteration ends (a batch may end several)."""
        while len(self.records) <= self.cycle + 1:
            self._batch()
        self.cycle += 1

    def _batch(self) -> None:
        K, D, lo, hi, left = self.K, self.D, self.lo, self.hi, self.budget - self.used
        if self.pops is None:
            X = lo + (hi - lo) * self.rng.random((min(self.pop_size, left), K, D))
        else:
            asked = [p.ask() for p in self.pops]
            S = max(len(a) for a in asked)
            # a colony with fewer candidates repeats its last one (its extra costs unused)
            X = np.stack([np.concatenate([a, np.repeat(a[-1:], S - len(a), axis=0)])
                          for a in asked], axis=1)[:left]
        cost, bad = self.problem.evaluate(X)
        for s in range(X.shape[0]):
            self.n_nonfinite += bad[s]
            better = ~bad[s] & (cost[s] < self.best_f)
            self.best_f = np.where(better, cost[s], self.best_f)
            self.best_x[better] = X[s, better]
            self.used += 1
            if len(self.records) < len(self.ends) and self.ends[len(self.records)] == self.used:
                self.records.append((self.best_x.copy(), self.best_f.copy()))
        if self.pops is not None and self.used < self.budget:  # a cut last batch is not told
            for k, p in enumerate(self.pops):
                p.tell(cost[:len(asked[k]), k])

    def snapshot(self) -> LockstepState:
        """The best so far at the end of the last iteration.

        Returns
        -------
        LockstepState
            A copy.
        """
        x, f = self.records[self.cycle]
        restarts = (np.zeros(self.K, int) if self.pops is None
                    else np.array([p.restarts for p in self.pops]))
        return LockstepState(best_x=x.copy(), best_f=f.copy(), cycle=self.cycle,
                             nfev=self.problem.nfev, n_calls=self.problem.n_calls,
                             n_nonfinite=self.n_nonfinite.copy(),
                             history=np.array([r[1] for r in self.records[:self.cycle + 1]]),
                             restarts=restarts)

    def message(self, stopped: bool) -> str:
        """Why the run ended.

        Parameters
        ----------
        stopped : bool
            Whether the callback stopped it.

        Returns
        -------
        str
            The message.
        """
        if stopped:
            return (f"Stopped by the callback after iteration {self.cycle} ({self.used} of "
                    f"{self.budget} simulations, {self.name}).")
        return f"Budget of {self.budget} simulations spent ({self.name})."
