"""The optimisers behind one driver: the Artificial Bee Colony and, at its budget, pymoo's PSO,
DE and CMA-ES, and random search.

Every name of :data:`__all__` is loaded from its module on first access
(:func:`model.workbench.lazy_exports`)::

    from tuning import optimisers
    result = optimisers.minimize(optimisers.sphere, [(-5.0, 5.0)] * 2, "abc", pop_size=5,
                                 iterations=20, seed=0)

The driver
    :func:`minimize` runs any of :data:`OPTIMISERS` and returns an :class:`OptimiserResult`,
    a ``scipy.optimize.OptimizeResult`` (:mod:`tuning.optimisers.driver`,
    :mod:`tuning.optimisers.result`) whose ``success`` is convergence by a
    :class:`Convergence` test (:mod:`tuning.optimisers.convergence`); the objective and bounds it hands the solvers are a
    :class:`Problem` (:func:`check_bounds`).
The ABC
    :class:`ABCSolver` (eqs 13-18) with its fitness :func:`abc_fitness` and onlooker
    probabilities :func:`onlooker_probabilities`; its resumable state :class:`ABCState`
    (:mod:`tuning.optimisers.state`).
Other optimisers
    :class:`LockstepSolver` runs pymoo's PSO, DE, CMA-ES or random search in lock-step over
    colonies at a budget of simulations (:class:`LockstepState`); :class:`SimulationTrace`
    records the best cost after every simulation.
Test functions
    :func:`sphere`, :func:`shifted_sphere`, :func:`rosenbrock`, :func:`rastrigin`,
    :func:`griewank`, :func:`ackley`; the ABC's accuracy on them over seeds and how often its
    scout fires (:func:`run_benchmarks`: :mod:`tuning.optimisers.benchmark_study`, ``python -m
    tuning.optimisers.benchmark_cli``), written as ``abc_benchmarks.json``
    (:func:`write_benchmarks`, :func:`read_benchmarks`: :mod:`tuning.optimisers.benchmark_files`).

The command ``python -m tuning.optimisers`` (:mod:`tuning.optimisers.cli`) runs the optimiser
comparison of :mod:`tuning.studies.optimisers`.
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "tuning.optimisers.driver": ("minimize", "ABC_OPTIONS"),
    "tuning.optimisers.result": (
        "OptimiserResult", "CONVERGED", "NOT_CONVERGED", "STOPPED_BY_CALLBACK",
        "NO_FINITE_COST"),
    "tuning.optimisers.convergence": ("Convergence", "converged", "verdict"),
    "tuning.optimisers.problem": ("Problem", "check_bounds"),
    "tuning.optimisers.colony": (
        "ABCSolver", "abc_fitness", "onlooker_probabilities", "ONLOOKER_SCHEMES",
        "UPDATE_MODES", "FITNESS_NAMES", "DEFAULT_FOOD_SOURCES", "DEFAULT_CYCLES",
        "MIN_FOOD_SOURCES", "MIN_COLONIES", "check_limit"),
    "tuning.optimisers.state": (
        "ABCState", "STATE_FORMAT", "INF_TEXT", "readonly_copy", "plain_copy"),
    "tuning.optimisers.lockstep": (
        "MAX_TRACE_ROWS", "OPTIMISERS", "PYMOO_OPTIMISERS", "PENALTY", "LockstepSolver",
        "LockstepState", "SimulationTrace", "clip_to_bounds", "iteration_ends"),
    "tuning.optimisers.benchmarks": (
        "sphere", "shifted_sphere", "rosenbrock", "rastrigin", "griewank", "ackley"),
    "tuning.optimisers.benchmark_study": (
        "BenchmarkCase", "BenchmarkSettings", "ACCURACY_CASES", "LONG_CASES", "SCOUT_CASES",
        "SCOUT_DIMENSION", "SCOUT_CYCLES", "BENCHMARK_FOOD_SOURCES", "ise_like",
        "final_costs", "scout_counts", "run_benchmarks"),
    "tuning.optimisers.benchmark_files": (
        "BENCHMARKS_FILE", "BENCHMARKS_SCHEMA", "BENCHMARKS_VERSION", "write_benchmarks",
        "read_benchmarks"),
})
