"""The optimisers: the Artificial Bee Colony and the pymoo ones (PSO, DE, CMA-ES) at equal budget.

Every name of :data:`__all__` is loaded from its module on first access
(:func:`model.workbench.lazy_exports`)::

    from tuning import optimisers
    result = optimisers.minimize_abc(optimisers.sphere, [(-5.0, 5.0)] * 2, n_food=5,
                                     max_cycles=20, seed=0)

The ABC
    :func:`minimize_abc` (eqs 13-18) with its fitness :func:`abc_fitness` and onlooker
    probabilities :func:`onlooker_probabilities`; its state and result, :class:`ABCState` and
    :class:`ABCResult` (:mod:`tuning.optimisers.state`).
Other optimisers
    :func:`minimize_lockstep` runs pymoo's PSO, DE, CMA-ES or random search (:data:`OPTIMISERS`)
    in lock-step over colonies at a budget of simulations (:class:`LockstepResult`).
Test functions
    :func:`sphere`, :func:`shifted_sphere`, :func:`rosenbrock`, :func:`rastrigin`,
    :func:`griewank`, :func:`ackley`.

The command ``python -m tuning.optimisers`` (:mod:`tuning.optimisers.cli`) runs the optimiser
comparison of :mod:`tuning.studies.optimisers`.
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "tuning.optimisers.colony": (
        "abc_fitness", "minimize_abc", "onlooker_probabilities", "ONLOOKER_SCHEMES",
        "UPDATE_MODES", "FITNESS_NAMES", "DEFAULT_FOOD_SOURCES", "DEFAULT_CYCLES",
        "MIN_FOOD_SOURCES", "MIN_COLONIES", "check_limit"),
    "tuning.optimisers.state": (
        "ABCState", "ABCResult", "STATE_FORMAT", "INF_TEXT", "readonly_copy", "plain_copy"),
    "tuning.optimisers.lockstep": (
        "MAX_TRACE_ROWS", "OPTIMISERS", "PYMOO_OPTIMISERS", "PENALTY", "LockstepResult",
        "SimulationTrace", "minimize_lockstep", "clip_to_bounds"),
    "tuning.optimisers.benchmarks": (
        "sphere", "shifted_sphere", "rosenbrock", "rastrigin", "griewank", "ackley"),
})
