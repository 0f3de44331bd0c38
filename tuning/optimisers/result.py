"""The one result of :func:`tuning.optimisers.driver.minimize`: a ``scipy.optimize.OptimizeResult``.

Kept apart from the driver so that importing the driver (as every tuning command line does
to build its parser) does not load ``scipy.optimize``; the driver imports this module when
it returns.
"""

from __future__ import annotations

from scipy.optimize import OptimizeResult

__all__ = ["OptimiserResult", "CONVERGED", "NOT_CONVERGED", "STOPPED_BY_CALLBACK",
           "NO_FINITE_COST"]

CONVERGED = 0
"""``status`` of a run whose every colony converged (:mod:`tuning.optimisers.convergence`)."""
NOT_CONVERGED = 1
"""``status`` of a run that spent its iterations (or budget) before converging."""
STOPPED_BY_CALLBACK = 2
"""``status`` of a run stopped by its callback."""
NO_FINITE_COST = 3
"""``status`` of a run in which some colony found no finite cost."""


class OptimiserResult(OptimizeResult):
    """Outcome of :func:`tuning.optimisers.driver.minimize`, whichever the optimiser.

    A :class:`scipy.optimize.OptimizeResult` (a dict whose keys are also attributes) with
    scipy's fields ``x``, ``fun``, ``success``, ``status``, ``message``, ``nfev`` and
    ``nit``, and the fields below.  For one colony the per-colony fields are scalars and
    ``x`` has shape (D,); for K colonies they carry the colony axis.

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
        True when every colony converged by the run's
        :class:`tuning.optimisers.convergence.Convergence` test (its best cost fell by at
        most ``ftol``, relative, over the last ``period`` iterations, or reached
        ``target``) and no callback stopped the run.  Running out of iterations is no
        success.
    converged : bool or ndarray of bool, shape (K,)
        Which colonies converged by that test.
    status : int
        :data:`CONVERGED` (0), :data:`NOT_CONVERGED` (1: the iterations or
        budget ran out first), :data:`STOPPED_BY_CALLBACK` (2) or :data:`NO_FINITE_COST`
        (3).
    message : str
        Why the run ended, then (unless a callback stopped it) whether it converged and by
        which criterion.
    reason : str
        Why the run ended, the first sentence of ``message`` alone (the tuning job's
        message, :class:`tuning.tune.TuningResult`).
    state : ABCState or LockstepState
        The final state: for ABC the complete, resumable one (pass it to
        :func:`tuning.optimisers.driver.minimize` as ``state=``, with more ``iterations``,
        to continue; also its scouts and evaluations per colony), for the others the best
        so far with the restarts of each colony's algorithm.
    """
