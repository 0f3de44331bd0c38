"""One driver over every optimiser, and one result type.

:func:`minimize` runs the ABC (:class:`tuning.optimisers.colony.ABCSolver`) or one of the
other optimisers (:class:`tuning.optimisers.lockstep.LockstepSolver`: pymoo's PSO, DE and
CMA-ES, and random search) over K lock-step colonies of a box-bounded objective
(:class:`tuning.optimisers.problem.Problem`) and returns a
:class:`tuning.optimisers.result.OptimiserResult`, a ``scipy.optimize.OptimizeResult``, in the
manner of pymoo's ``minimize(problem, algorithm, termination)``: the solver owns its state and its one random generator; the driver
starts it (or restores an ABC state), steps it an iteration at a time, calls the callback
after each, and reads the result off the final state.  ``success`` means convergence by a
stated test (:mod:`tuning.optimisers.convergence`), never merely that the iterations ran out.

An iteration is an ABC cycle; for the other optimisers it is the budget of one (docs/tuning.md,
"Other optimisers"), so that every optimiser records its best at the same simulation counts.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Callable, Mapping

import numpy as np
from numpy.typing import NDArray

from model.workbench.validation import require_choice, require_int

from tuning.optimisers.convergence import Convergence, converged, verdict
from tuning.optimisers.colony import DEFAULT_CYCLES, DEFAULT_FOOD_SOURCES, MIN_COLONIES, ABCSolver
from tuning.optimisers.lockstep import OPTIMISERS, LockstepSolver, LockstepState
from tuning.optimisers.problem import Problem, check_bounds
from tuning.optimisers.state import ABCState

if TYPE_CHECKING:
    from tuning.optimisers.result import OptimiserResult

__all__ = ["minimize", "ABC_OPTIONS"]

ABC_OPTIONS: tuple[str, ...] = ("limit", "onlooker", "update", "fitness")
"""The ``options`` of ``optimiser="abc"`` (:class:`tuning.optimisers.colony.ABCSolver`); the
other optimisers take none."""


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
    convergence: Convergence | None = None,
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
    convergence : Convergence, optional
        What ``success`` means (:mod:`tuning.optimisers.convergence`): by default a colony
        has converged when its best cost fell by at most ``ftol = 1e-8`` (relative) over
        the last ``period = 20`` iterations; ``Convergence(target=...)`` asks for a cost
        at most the target instead, ``Convergence(stop=True)`` ends the run once every
        colony has converged (default: every iteration runs, and the test only judges).

    Returns
    -------
    OptimiserResult
        A :class:`scipy.optimize.OptimizeResult`: best point and cost per colony, history,
        counters, ``success`` (converged by ``convergence``; running out of iterations is
        no success), ``status``, ``message`` (why it ended and whether it converged),
        final state.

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
    >>> bool(res.fun < 1e-6), res.success
    (True, True)
    >>> short = minimize(sphere, [(-5.0, 5.0)] * 3, seed=1, iterations=5)
    >>> short.success, short.message.split(".")[0]
    (False, 'Maximum number of cycles reached (5)')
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
    test = Convergence() if convergence is None else convergence
    if not isinstance(test, Convergence):
        raise ValueError(f"convergence must be a tuning.optimisers.convergence.Convergence, "
                         f"got {type(test).__name__}")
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

    def done(snapshot: Any) -> bool:
        return test.stop and bool(np.all(converged(snapshot.history, test)))

    stopped = early = False
    if state is None:
        solver.start(seed)
        first = solver.snapshot()
        stopped = callback is not None and bool(callback(first))
        early = not stopped and done(first)
    else:
        solver.restore(state)
        early = done(solver.snapshot())
    while not (stopped or early) and solver.has_next():
        solver.step()
        snapshot = solver.snapshot()
        stopped = callback is not None and bool(callback(snapshot))
        early = not stopped and done(snapshot)
    return _result(optimiser, solver, K, test, stopped, early)


def _result(optimiser: str, solver: ABCSolver | LockstepSolver, K: int, test: Convergence,
            stopped: bool, early: bool) -> OptimiserResult:
    """The result of a finished run, read off the solver's final state."""
    from tuning.optimisers.result import (CONVERGED, NO_FINITE_COST, NOT_CONVERGED,
                                          STOPPED_BY_CALLBACK, OptimiserResult)

    final = solver.snapshot()
    finite = bool(np.all(np.isfinite(final.best_f)))
    ok = converged(final.history, test)
    unit = "cycles" if optimiser == "abc" else "iterations"
    if early:
        reason = (f"Stopped after {unit[:-1]} {final.cycle}, once "
                  f"{'every colony' if K > 1 else 'the colony'} had converged.")
    else:
        reason = solver.message(stopped)
    message = reason if stopped else f"{reason} {verdict(final.history, test, unit)}"
    success = (not stopped) and finite and bool(ok.all())
    status = (STOPPED_BY_CALLBACK if stopped else NO_FINITE_COST if not finite
              else CONVERGED if success else NOT_CONVERGED)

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
        success=success,
        converged=bool(ok[0]) if K == 1 else ok,
        status=status,
        message=message,
        reason=reason,
        state=final,
    )
