"""One driver over every optimiser, and one result type.

:func:`minimize` runs the ABC (:class:`tuning.optimisers.colony.ABCSolver`) or one of the
other optimisers (:class:`tuning.optimisers.lockstep.LockstepSolver`: pymoo's PSO, DE and
CMA-ES, and random search) over K lock-step colonies of a box-bounded objective
(:class:`tuning.optimisers.problem.Problem`) and returns an :class:`OptimiserResult`, in the
manner of pymoo's ``minimize(problem, algorithm, termination)`` and scipy.optimize's
``OptimizeResult``: the solver owns its state and its one random generator; the driver
starts it (or restores an ABC state), steps it an iteration at a time, calls the callback
after each, and reads the result off the final state.

An iteration is an ABC cycle; for the other optimisers it is the budget of one (docs/tuning.md,
"Other optimisers"), so that every optimiser records its best at the same simulation counts.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Mapping

import numpy as np
from numpy.typing import NDArray

from model.workbench.validation import require_choice, require_int

from tuning.optimisers.colony import DEFAULT_CYCLES, DEFAULT_FOOD_SOURCES, MIN_COLONIES, ABCSolver
from tuning.optimisers.lockstep import OPTIMISERS, LockstepSolver, LockstepState
from tuning.optimisers.problem import Problem, check_bounds
from tuning.optimisers.state import ABCState

__all__ = ["OptimiserResult", "minimize", "ABC_OPTIONS"]

ABC_OPTIONS: tuple[str, ...] = ("limit", "onlooker", "update", "fitness")
"""The ``options`` of ``optimiser="abc"`` (:class:`tuning.optimisers.colony.ABCSolver`); the
other optimisers take none."""


@dataclass(frozen=True, eq=False)
class OptimiserResult:
    """Outcome of :func:`minimize`, whichever the optimiser (as scipy's ``OptimizeResult``).

    For one colony the per-colony fields are scalars and ``x`` has shape (D,); for K
    colonies they carry the colony axis.

    Attributes
    ----------
    optimiser : str
        The optimiser that ran (one of :data:`tuning.optimisers.lockstep.OPTIMISERS`).
    x : ndarray, shape (D,) or (K, D)
        Best point found (per colony), in the objective's units.
    fun : float or ndarray, shape (K,)
        Its cost.  ``inf`` if the colony never received a finite cost.
    history : ndarray, shape (nit + 1,) or (nit + 1, K)
        Best cost so far at the end of iteration 0 (ABC: the initial food sources) and of
        each next iteration.
    nfev : int
        Objective evaluations: candidate sets (one candidate per colony) evaluated, however
        they were batched into calls (ABC: ``pop_size + 2 pop_size nit`` plus one per cycle
        in which a colony scouts; the others: the budget).
    n_calls : int
        Python calls of the objective.
    nit : int
        Iterations completed after iteration 0 (ABC: cycles).
    n_nonfinite : int or ndarray, shape (K,)
        Non-finite costs received (taken as +inf).
    success : bool
        True when every iteration ran (no callback stop) and every colony found a finite
        cost.
    message : str
        Why the run ended.
    state : ABCState or LockstepState
        The final state: for ABC the complete, resumable one (pass it to :func:`minimize` as
        ``state=``, with more ``iterations``, to continue; also its scouts and evaluations per
        colony), for the others the best so far with the restarts of each colony's algorithm.
    """

    optimiser: str
    x: NDArray[np.float64]
    fun: float | NDArray[np.float64]
    history: NDArray[np.float64]
    nfev: int
    n_calls: int
    nit: int
    n_nonfinite: int | NDArray[np.int64]
    success: bool
    message: str
    state: ABCState | LockstepState


def minimize(
    fun: Callable[..., Any],
    bounds: Any,
    optimiser: str = "abc",
    *,
    args: tuple[Any, ...] = (),
    seed: int | np.random.Generator | np.random.SeedSequence | None = None,
    pop_size: int = DEFAULT_FOOD_SOURCES,
    iterations: int = DEFAULT_CYCLES,
    budget: int | None = None,
    n_colonies: int = 1,
    vectorized: bool = False,
    callback: Callable[[Any], bool | None] | None = None,
    state: ABCState | Mapping[str, Any] | None = None,
    options: Mapping[str, Any] | None = None,
) -> OptimiserResult:
    r"""Minimise ``fun`` within box bounds by the ABC or another optimiser.

    Parameters
    ----------
    fun : callable
        Objective.  Its form depends on ``n_colonies`` (K) and ``vectorized``:

        ==============  ===================  ==========================
        ``vectorized``  K = 1                K > 1
        ==============  ===================  ==========================
        False           ``f(x) -> float``,   ``f(X) -> (K,)``,
                        x of shape (D,)      X of shape (K, D)
        True            ``f(X) -> (S,)``,    ``f(X) -> (S, K)``,
                        X of shape (S, D)    X of shape (S, K, D)
        ==============  ===================  ==========================

        With K > 1, row k of X is colony k's candidate and cost k is the only
        one colony k sees.  NaN and +-inf costs are taken as +inf and counted.
        ``fun`` receives copies and must be deterministic for resumed runs to
        repeat uninterrupted ones.
    bounds : array_like or scipy.optimize.Bounds
        ``(D, 2)`` pairs ``(lower, upper)`` shared by all colonies, or
        ``(K, D, 2)``; finite, lower < upper.
    optimiser : {"abc", "pso", "de", "cmaes", "random"}, optional
        The canonical ABC (eqs 13-18, :class:`tuning.optimisers.colony.ABCSolver`,
        docs/abc.md), pymoo's particle swarm, differential evolution or CMA-ES, or uniform
        random search (:class:`tuning.optimisers.lockstep.LockstepSolver`).  Default ABC.
    args : tuple, optional
        Extra arguments passed to ``fun``.
    seed : int, SeedSequence, Generator or None, optional
        The one source of randomness.  ABC: passed to :func:`numpy.random.default_rng`
        (a Generator passed in is used, and advanced, as is).  The others: the root
        :class:`numpy.random.SeedSequence` (an int >= 0, a SeedSequence or None).
        Ignored when ``state`` is given.
    pop_size : int, optional
        ABC: FS, the food sources = employed bees = onlookers (>= 2; default 20, colony
        size 40, Table 2).  PSO and DE: the population; random search: the batch; CMA-ES
        keeps its own.  For all: the evaluations of iteration 0.
    iterations : int, optional
        ABC: MCN, the cycles (>= 0; default 30, Table 2).  The others: ABC's budget of
        as many cycles, ``pop_size (1 + 2 iterations)`` evaluations, unless ``budget``
        is given.
    budget : int, optional
        The other optimisers: evaluations to spend exactly (>= 1); iterations end every
        ``2 pop_size`` evaluations after the first ``pop_size``, the last at the budget.
        Not for ABC, whose scouts add to its ``iterations``' budget.
    n_colonies : int, optional
        K, colonies advanced in lock-step (>= 1).  Default 1.
    vectorized : bool, optional
        If True, ``fun`` takes a stack of S candidate sets (see ``fun``).  Results do not
        depend on this flag, only ``n_calls`` does.
    callback : callable, optional
        ``callback(state) -> bool``, called with the solver's state (an
        :class:`ABCState`, or a :class:`tuning.optimisers.lockstep.LockstepState`) after
        iteration 0 and after every next iteration of a fresh run, after every new
        iteration of a resumed one.  Returning True stops the run.
    state : ABCState or dict, optional
        ABC only: resume from this state (from a callback or ``result.state``, or its
        ``to_dict()``).  The other settings must match those it was made with, except
        ``iterations``, ``vectorized`` and ``callback``.
    options : mapping, optional
        ABC only (:data:`ABC_OPTIONS`): ``limit``, the abandonment limit (default
        ``pop_size * D``, eq. 18; ``math.inf``: no scouts); ``onlooker``
        (``"roulette"``, eq. 16, or ``"karaboga"``); ``update`` (``"sequential"`` or
        ``"batch"``); ``fitness`` (``"standard"``, eq. 13, or a callable).

    Returns
    -------
    OptimiserResult
        Best point and cost per colony, history, counters, message, final state.

    Raises
    ------
    ValueError
        For invalid bounds, settings or state, or an objective returning the wrong shape.

    Examples
    --------
    >>> from tuning.optimisers.benchmarks import sphere
    >>> res = minimize(sphere, [(-5.0, 5.0)] * 3, seed=1, iterations=200)
    >>> res.nfev == 20 + 200 * 40 + int(res.state.n_scouts[0])
    True
    >>> bool(res.fun < 1e-6)
    True
    >>> minimize(sphere, [(-5.0, 5.0)] * 3, "de", seed=1, iterations=200).nfev
    8020
    """
    require_choice("optimiser", optimiser, OPTIMISERS)
    K = require_int("n_colonies", n_colonies, MIN_COLONIES)
    opts = dict(options or {})
    if optimiser == "abc":
        unknown = sorted(set(opts) - set(ABC_OPTIONS))
        if unknown:
            raise ValueError(f"unknown option {unknown[0]!r} of optimiser 'abc'; its options "
                             f"are {', '.join(ABC_OPTIONS)}")
        if budget is not None:
            raise ValueError("budget is for the other optimisers; ABC runs `iterations` "
                             "cycles (pop_size + 2 pop_size per cycle, plus its scouts)")
    elif opts:
        raise ValueError(f"optimiser {optimiser!r} takes no options, got {sorted(opts)}")
    elif state is not None:
        raise ValueError(f"only ABC resumes from a state, not optimiser {optimiser!r}")
    if not callable(fun):
        raise ValueError(f"fun must be callable, got {type(fun).__name__}")
    lo, hi = check_bounds(bounds, K)
    problem = Problem(fun, lo, hi, args=args, vectorized=vectorized)
    solver: ABCSolver | LockstepSolver
    if optimiser == "abc":
        solver = ABCSolver(problem, n_food=pop_size, max_cycles=iterations, **opts)
    else:
        P = require_int("pop_size", pop_size, 1)
        n = require_int("iterations", iterations, 0)
        solver = LockstepSolver(optimiser, problem, pop_size=P,
                                budget=P * (1 + 2 * n) if budget is None else budget)

    stopped = False
    if state is None:
        solver.start(seed)
        stopped = callback is not None and bool(callback(solver.snapshot()))
    else:
        solver.restore(state)
    while not stopped and solver.has_next():
        solver.step()
        stopped = callback is not None and bool(callback(solver.snapshot()))

    final = solver.snapshot()
    finite = bool(np.all(np.isfinite(final.best_f)))

    def per(a: NDArray[Any]) -> Any:
        return a[0].item() if K == 1 else a.copy()

    return OptimiserResult(
        optimiser=optimiser,
        x=final.best_x[0].copy() if K == 1 else np.array(final.best_x),
        fun=per(np.asarray(final.best_f)),
        history=np.array(final.history)[:, 0].copy() if K == 1 else np.array(final.history),
        nfev=int(final.nfev),
        n_calls=int(final.n_calls),
        nit=int(final.cycle),
        n_nonfinite=per(np.asarray(final.n_nonfinite)),
        success=(not stopped) and finite and not solver.has_next(),
        message=solver.message(stopped),
        state=final,
    )
