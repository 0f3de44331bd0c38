"""NSGA-II in ask/tell form at an exact budget of candidates, replayable bit for bit.

:func:`minimize_nsga2` drives pymoo's NSGA-II (``pymoo.algorithms.moo.nsga2``)
over a box: it asks a generation of candidates, clips them to the bounds,
evaluates them with ``evaluate(X) -> (n, T)`` (T values per candidate, of which
the columns ``objectives`` are minimised), tells the objectives back and
stops after exactly ``budget`` candidates (the last generation is cut to what
is left and told as it is). A non-finite objective (a rejected candidate) is
told to NSGA-II as :data:`PENALTY` on every objective (and kept as ``inf`` in
the archive), so rejected candidates rank behind every finite one; they never
enter the front.

Randomness: NSGA-II's own generator (``numpy.random.default_rng(seed)``,
pymoo 0.6.2's ``Algorithm.random_state``); as a guard against any operator
falling back to NumPy's global state, every ``ask`` and ``tell`` runs with the
global state seeded from ``(seed, generation, phase)`` and the caller's state
restored afterwards. Hence the run is a pure function of its seed and of the
values returned by ``evaluate``.

Resume (:class:`Archive`): given the archive of an interrupted run, the
driver replays it, asking and telling generation by generation with the
archived values instead of evaluating, and checks that each generation asks
for exactly the archived candidates (to the bit); then it continues. So a
resumed run is the uninterrupted run, bit for bit, and a checkpoint needs no
pickled object: the archive (candidates and values) is the state.
"""

from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Callable, Iterator, Sequence

import numpy as np

from model.workbench.errors import SettingError
from model.workbench.validation import require_int

from tuning.optimisers.lockstep import PENALTY, clip_to_bounds

__all__ = ["MIN_POP_SIZE", "Archive", "SearchResult", "minimize_nsga2", "non_dominated"]

MIN_POP_SIZE = 4
"""Smallest NSGA-II population (binary tournaments of two pairs)."""


@dataclass
class Archive:
    """Every candidate evaluated so far, generation by generation.

    Attributes
    ----------
    X : list of ndarray, shape (n_g, D)
        The candidates of each generation (clipped to the bounds).
    values : list of ndarray, shape (n_g, T)
        What ``evaluate`` returned for them (``inf`` for a rejected one).
    """

    X: list = field(default_factory=list)
    values: list = field(default_factory=list)

    @property
    def generations(self) -> int:
        """Generations evaluated."""
        return len(self.X)

    @property
    def size(self) -> int:
        """Candidates evaluated."""
        return int(sum(len(x) for x in self.X))

    def all_X(self, dim: int) -> np.ndarray:
        """(candidates, D) every candidate, in the order evaluated.

        Parameters
        ----------
        dim : int
            D, the shape's second axis when the archive is empty.

        Returns
        -------
        ndarray, shape (candidates, D)
            The candidates.
        """
        return np.concatenate(self.X) if self.X else np.zeros((0, dim))

    def all_values(self, n_values: int) -> np.ndarray:
        """(candidates, T) their values.

        Parameters
        ----------
        n_values : int
            T, the shape's second axis when the archive is empty.

        Returns
        -------
        ndarray, shape (candidates, T)
            The values.
        """
        return np.concatenate(self.values) if self.values else np.zeros((0, n_values))


@dataclass(frozen=True)
class SearchResult:
    """Outcome of :func:`minimize_nsga2`.

    Attributes
    ----------
    archive : Archive
        Every candidate evaluated and its values.
    front : ndarray of int
        Indices (into the archive's rows) of the non-dominated candidates with
        finite objectives, by increasing first objective.
    finished : bool
        True when the budget was spent (False: stopped by the callback).
    replayed : int
        Generations taken from the archive given (resume) rather than evaluated.
    """

    archive: Archive
    front: np.ndarray
    finished: bool
    replayed: int


def non_dominated(F: np.ndarray) -> np.ndarray:
    """Indices of the non-dominated rows of F (minimisation), by increasing first column.

    Rows with a non-finite entry are left out; of rows with identical
    objectives, only the first is kept. A row dominates another when it is
    no worse in every column and better in one.

    Parameters
    ----------
    F : ndarray, shape (n, k)
        Objective values, one row per point.

    Returns
    -------
    ndarray of int
    """
    F = np.asarray(F, float)
    ok = np.flatnonzero(np.all(np.isfinite(F), axis=1))
    keep = []
    for i in ok:
        f = F[i]
        others = F[ok]
        dominated = np.any(np.all(others <= f, axis=1) & np.any(others < f, axis=1))
        duplicate = any(np.array_equal(F[j], f) for j in keep)
        if not dominated and not duplicate:
            keep.append(int(i))
    keep = np.array(keep, int)
    order = np.lexsort(F[keep].T[::-1]) if keep.size else keep
    return keep[order]


@contextmanager
def _global_state(seed: int, generation: int, phase: int) -> Iterator[None]:
    """NumPy's global random state seeded from ``(seed, generation, phase)``; restored after."""
    saved = np.random.get_state()
    np.random.seed(np.random.SeedSequence([seed, generation, phase]).generate_state(1)[0])
    try:
        yield
    finally:
        np.random.set_state(saved)


def _algorithm(lo: np.ndarray, hi: np.ndarray, n_obj: int, pop_size: int, seed: int):
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.problem import Problem
    alg = NSGA2(pop_size=pop_size, eliminate_duplicates=True)
    problem = Problem(n_var=lo.size, n_obj=n_obj, xl=lo, xu=hi)
    with _global_state(seed, 0, 0):
        alg.setup(problem, termination=("n_gen", 10 ** 9), seed=seed, verbose=False)
    return alg, problem


def minimize_nsga2(evaluate: Callable[[np.ndarray], np.ndarray], lower: np.ndarray,
                   upper: np.ndarray, objectives: Sequence[int], *, budget: int,
                   pop_size: int, seed: int, archive: Archive | None = None,
                   callback: Callable[[Archive, bool], bool | None] | None = None
                   ) -> SearchResult:
    """Minimise the ``objectives`` columns of ``evaluate`` by NSGA-II at exactly ``budget``.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(X) -> (n, T)`` for candidates X of shape (n, D) within the
        bounds; ``inf`` (or NaN) marks a rejected candidate.
    lower, upper : ndarray, shape (D,)
        Bounds (finite, lower < upper).
    objectives : sequence of int
        Columns of the values minimised (at least two).
    budget : int
        Candidates evaluated in all, >= ``pop_size``.
    pop_size : int
        NSGA-II's population and offspring per generation, >= :data:`MIN_POP_SIZE`.
    seed : int
        Seed of NSGA-II's random choices.
    archive : Archive, optional
        The archive of an interrupted run of the same settings: replayed
        (checked candidate by candidate), then continued.
    callback : callable, optional
        ``callback(archive, replaying)`` after each generation; a true
        return value stops the run (the archive then ends at that generation).

    Returns
    -------
    SearchResult

    Raises
    ------
    ValueError
        Bad arguments, or an archive that this seed does not reproduce.
    """
    from pymoo.core.evaluator import Evaluator
    from pymoo.problems.static import StaticProblem

    pop_size = require_int("pop_size", pop_size, MIN_POP_SIZE)
    budget = require_int("budget", budget, 1)
    if budget < pop_size:
        raise ValueError(f"a budget of {budget} candidates is less than one generation "
                         f"(population {pop_size})")
    seed = require_int("seed", seed, 0)
    lo, hi = np.asarray(lower, float).ravel(), np.asarray(upper, float).ravel()
    if lo.shape != hi.shape or not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))
                                    and np.all(lo < hi)):
        raise ValueError("bounds must be finite with lower < upper, one pair per variable")
    cols = [int(c) for c in objectives]
    if len(cols) < 2:
        raise ValueError(f"a Pareto front needs at least two objectives, got {len(cols)}")
    old = archive if archive is not None else Archive()
    if old.size > budget:
        raise ValueError(f"the checkpoint holds {old.size} candidates, more than the budget "
                         f"of {budget}")
    alg, problem = _algorithm(lo, hi, len(cols), pop_size, seed)
    out = Archive()
    finished = False
    while True:
        used = out.size
        if used >= budget:
            finished = True
            break
        g = out.generations
        with _global_state(seed, g, 1):
            pop = alg.ask()
        X = clip_to_bounds(np.asarray(pop.get("X"), float), lo, hi)
        n = min(len(X), budget - used)
        X, pop = X[:n], pop[:n]
        replaying = g < old.generations
        if replaying:
            if not np.array_equal(old.X[g], X):
                raise SettingError(f"resume: generation {g} asks for other candidates than "
                                   f"the checkpoint holds (another pymoo or NumPy?); rerun "
                                   f"with resume=False", "resume")
            V = np.asarray(old.values[g], float)
        else:
            V = np.asarray(evaluate(X), float)
            if V.ndim != 2 or V.shape[0] != n:
                raise ValueError(f"evaluate returned shape {V.shape} for {n} candidates")
        F = V[:, cols]
        told = np.where(np.all(np.isfinite(F), axis=1)[:, None], F, PENALTY)
        pop.set("X", X)
        Evaluator().eval(StaticProblem(problem, F=told), pop)
        with _global_state(seed, g, 2):
            alg.tell(infills=pop)
        out.X.append(X.copy())
        out.values.append(V.copy())
        if callback is not None and callback(out, replaying) and out.size < budget:
            break
    F_all = out.all_values(max(cols) + 1)[:, cols]
    return SearchResult(archive=out, front=non_dominated(F_all), finished=finished,
                        replayed=min(old.generations, out.generations))
