"""The ABC on the standard test functions: its accuracy over seeds and how often its scout fires.

:func:`run_benchmarks` measures what docs/abc.md reports of the canonical ABC
(:class:`tuning.optimisers.colony.ABCSolver`, through
:func:`tuning.optimisers.driver.minimize`):

- **accuracy** (:data:`ACCURACY_CASES`): the best cost after a fixed number of
  cycles on the sphere, Rosenbrock, Rastrigin, Griewank and Ackley functions
  (:mod:`tuning.optimisers.benchmarks`), for every seed, with sequential and
  batch updates, and a few longer runs (:data:`LONG_CASES`);
- **scouts** (:data:`SCOUT_CASES`): at the paper's setting (FS = 20, D = 7, the
  default limit FS x D = 140, 30 cycles, sequential) how many runs send a scout
  and the largest trial counter at the end of any cycle, with both onlooker
  schemes, and the sphere with the roulette over more seeds.

:mod:`tuning.optimisers.benchmark_files` writes the result as
``abc_benchmarks.json`` and reads it back; ``python -m tuning.optimisers.benchmark_cli``
is the command line.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Callable, Mapping

import numpy as np
from numpy.typing import ArrayLike, NDArray

from model.workbench.validation import require_int

from tuning.optimisers.benchmark_files import BENCHMARKS_SCHEMA, BENCHMARKS_VERSION
from tuning.optimisers.benchmarks import ackley, griewank, rastrigin, rosenbrock, sphere
from tuning.optimisers.driver import minimize

__all__ = ["BenchmarkCase", "BenchmarkSettings", "ACCURACY_CASES", "LONG_CASES",
           "SCOUT_CASES", "SCOUT_DIMENSION", "SCOUT_CYCLES", "BENCHMARK_FOOD_SOURCES",
           "ise_like", "final_costs", "scout_counts", "run_benchmarks"]

BENCHMARK_FOOD_SOURCES = 20
"""Food sources FS of every run (the paper's Table 2)."""

SCOUT_DIMENSION = 7
"""Dimension of the scout runs: one controller's seven centres."""

SCOUT_CYCLES = 30
"""Cycles of the scout runs (the paper's MCN)."""


def ise_like(x: ArrayLike) -> NDArray[np.float64] | float:
    r"""A sphere of the size of the normalised ISE: :math:`0.05 + \sum_j (x_j/500)^2`.

    On the box +-500 its costs run from 0.05 to 0.05 + D, as the normalised
    ISE of the tuning job runs from a few per cent to a few times the passive value.

    Parameters
    ----------
    x : array_like, shape (..., D)
        Points [N, as centres], one per row of the last axis.

    Returns
    -------
    ndarray or float
        The value at each point [-] (a float for one point).
    """
    value = 0.05 + np.asarray(sphere(np.asarray(x, dtype=float) / 500.0))
    return float(value) if np.ndim(value) == 0 else value


@dataclass(frozen=True)
class BenchmarkCase:
    """One test function on its box.

    Attributes
    ----------
    name : str
        Its name in the output.
    function : callable
        ``f(x[..., D]) -> cost`` (:mod:`tuning.optimisers.benchmarks`).
    dimension : int
        D.
    half_width : float
        The box is ``[-half_width, half_width]`` on every axis.
    cycles : int
        ABC cycles of a run (MCN).
    tolerance : float
        The cost that seed 0 must reach in ``tests/tuning/optimisers/test_colony.py``
        (0 when no test asserts one).
    """

    name: str
    function: Callable[[ArrayLike], Any]
    dimension: int
    half_width: float
    cycles: int
    tolerance: float = 0.0

    @property
    def evaluations(self) -> int:
        """Evaluations of a run without scouts, FS + 2 FS MCN."""
        return BENCHMARK_FOOD_SOURCES * (1 + 2 * self.cycles)


ACCURACY_CASES = (BenchmarkCase("sphere", sphere, 5, 100.0, 150, 1e-7),
                  BenchmarkCase("rosenbrock", rosenbrock, 2, 5.0, 200, 0.1),
                  BenchmarkCase("rastrigin", rastrigin, 5, 5.12, 150, 1e-3),
                  BenchmarkCase("griewank", griewank, 5, 600.0, 200, 0.05),
                  BenchmarkCase("ackley", ackley, 5, 32.768, 200, 1e-5))
"""The accuracy runs: function, D, box, cycles and the test's tolerance."""

LONG_CASES = (BenchmarkCase("sphere", sphere, 5, 100.0, 500),
              BenchmarkCase("rastrigin", rastrigin, 5, 5.12, 500),
              BenchmarkCase("griewank", griewank, 5, 600.0, 500))
"""The longer runs: do the sphere, Rastrigin and Griewank improve with 500 cycles?"""

SCOUT_CASES = (BenchmarkCase("sphere", sphere, SCOUT_DIMENSION, 100.0, SCOUT_CYCLES),
               BenchmarkCase("rastrigin", rastrigin, SCOUT_DIMENSION, 5.12, SCOUT_CYCLES),
               BenchmarkCase("griewank", griewank, SCOUT_DIMENSION, 600.0, SCOUT_CYCLES),
               BenchmarkCase("ackley", ackley, SCOUT_DIMENSION, 32.768, SCOUT_CYCLES),
               BenchmarkCase("ise_like", ise_like, SCOUT_DIMENSION, 500.0, SCOUT_CYCLES))
"""The scout runs, at the paper's setting: D = 7, 30 cycles, the default limit."""


@dataclass(frozen=True)
class BenchmarkSettings:
    """How many seeds each part of :func:`run_benchmarks` runs.

    Parameters
    ----------
    seeds : int
        Seeds 0 .. seeds - 1 of every accuracy case, with each update rule.
    long_seeds : int
        Seeds of the longer runs (:data:`LONG_CASES`).
    scout_seeds : int
        Seeds of every scout case with each onlooker scheme.
    rare_scout_seeds : int
        Seeds of the sphere with the roulette, the case that comes nearest to a scout.
    """

    seeds: int = 40
    long_seeds: int = 10
    scout_seeds: int = 100
    rare_scout_seeds: int = 1000

    def __post_init__(self) -> None:
        for name in ("seeds", "long_seeds", "scout_seeds", "rare_scout_seeds"):
            require_int(name, getattr(self, name), low=1)

    @classmethod
    def quick(cls) -> "BenchmarkSettings":
        """One seed each: the whole chain in seconds.

        Returns
        -------
        BenchmarkSettings
            The quick settings.
        """
        return cls(seeds=1, long_seeds=1, scout_seeds=1, rare_scout_seeds=1)


def final_costs(case: BenchmarkCase, seeds: int, update: str = "sequential") -> list[float]:
    """The best cost of ABC on ``case`` for each seed.

    Parameters
    ----------
    case : BenchmarkCase
        The function, its box and the cycles.
    seeds : int
        Seeds 0 .. seeds - 1.
    update : {"sequential", "batch"}
        The ABC's update rule (batch runs are vectorised; that changes only the calls).

    Returns
    -------
    list of float
        The best cost [-] of each seed, in seed order.
    """
    bounds = [(-case.half_width, case.half_width)] * case.dimension
    return [float(minimize(case.function, bounds, "abc", seed=seed,
                           pop_size=BENCHMARK_FOOD_SOURCES, iterations=case.cycles,
                           vectorized=update == "batch", options={"update": update}).fun)
            for seed in range(seeds)]


def scout_counts(case: BenchmarkCase, seeds: int, onlooker: str = "roulette"
                 ) -> dict[str, list[int]]:
    """Scouts and the largest trial counter of each run on ``case``, default limit.

    Parameters
    ----------
    case : BenchmarkCase
        The function, its box and the cycles.
    seeds : int
        Seeds 0 .. seeds - 1.
    onlooker : {"roulette", "karaboga"}
        The onlookers' choice of sources (eq. 16 or the reference code's).

    Returns
    -------
    dict
        ``scouts``: the scouts of each run; ``peak``: the largest trial counter of
        any source at the end of any cycle of each run.
    """
    bounds = [(-case.half_width, case.half_width)] * case.dimension
    scouts, peaks = [], []
    for seed in range(seeds):
        peak = [0]

        def watch(state: Any) -> None:
            peak[0] = max(peak[0], int(np.max(state.trials)))

        result = minimize(case.function, bounds, "abc", seed=seed,
                          pop_size=BENCHMARK_FOOD_SOURCES, iterations=case.cycles,
                          callback=watch, options={"onlooker": onlooker})
        scouts.append(int(np.sum(result.state.n_scouts)))
        peaks.append(peak[0])
    return {"scouts": scouts, "peak": peaks}


def _case_settings(case: BenchmarkCase) -> dict[str, Any]:
    return {"dimension": case.dimension, "half_width": case.half_width,
            "cycles": case.cycles, "evaluations": case.evaluations,
            "tolerance": case.tolerance}


def run_benchmarks(settings: BenchmarkSettings | None = None,
                   progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Every run of docs/abc.md's "Accuracy on test functions" and its scout table.

    Parameters
    ----------
    settings : BenchmarkSettings, optional
        The seeds of each part (default :class:`BenchmarkSettings`).
    progress : callable, optional
        ``progress(label)`` after each group of runs.

    Returns
    -------
    dict
        ``schema``, ``schema_version``, ``settings`` (seeds, FS, the scout runs' D
        and cycles), ``accuracy`` (by update rule and case: its settings and the
        final cost of each seed), ``long_runs`` (by case), ``scouts`` (by onlooker
        scheme and case: scouts and peak counter of each seed), ``rare_scouts``
        (the sphere with the roulette over more seeds) and ``wall_time_s`` [s].
    """
    s = settings if settings is not None else BenchmarkSettings()
    start = time.perf_counter()
    tell = progress or (lambda label: None)
    accuracy: dict[str, dict[str, Any]] = {}
    for update in ("sequential", "batch"):
        accuracy[update] = {}
        for case in ACCURACY_CASES:
            accuracy[update][case.name] = {**_case_settings(case),
                                           "costs": final_costs(case, s.seeds, update)}
            tell(f"accuracy {update} {case.name}")
    long_runs = {}
    for case in LONG_CASES:
        long_runs[case.name] = {**_case_settings(case), "costs": final_costs(case, s.long_seeds)}
        tell(f"long {case.name}")
    scouts: dict[str, dict[str, Any]] = {}
    for onlooker in ("roulette", "karaboga"):
        scouts[onlooker] = {}
        for case in SCOUT_CASES:
            scouts[onlooker][case.name] = {**_case_settings(case),
                                           **scout_counts(case, s.scout_seeds, onlooker)}
            tell(f"scouts {onlooker} {case.name}")
    rare = scout_counts(SCOUT_CASES[0], s.rare_scout_seeds, "roulette")
    tell("rare scouts")
    return {"schema": BENCHMARKS_SCHEMA, "schema_version": BENCHMARKS_VERSION,
            "settings": {**asdict(s), "food_sources": BENCHMARK_FOOD_SOURCES,
                         "scout_dimension": SCOUT_DIMENSION, "scout_cycles": SCOUT_CYCLES},
            "accuracy": accuracy, "long_runs": long_runs, "scouts": scouts,
            "rare_scouts": {"case": SCOUT_CASES[0].name, "onlooker": "roulette",
                            "scouts": rare["scouts"]},
            "wall_time_s": time.perf_counter() - start}
