"""Small summaries of the experiments' output folders: the numbers the pages quote.

Each summariser reads the files the experiment's commands wrote, through the
readers of the package that wrote them (:mod:`.tuning_summaries` for the tuning
runs, :mod:`.analysis_summaries` for comparisons, sweeps and linear plants,
:mod:`.verification_summaries` for the checks of the roads and comfort weightings), and
keeps only what a table or sentence of README.md and ``docs/`` quotes, as plain
JSON (a few kB). Fractions are kept as fractions (0.973, not 97.3 %) with every
digit, so that a rerun can be compared bit for bit; the pages round them. Wall
times go to ``machine``, which no test compares.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable

from analysis.published.analysis_summaries import (comparison, figures_only, linear_plants,
                                                   lqr_facts, model_verification, rest_start,
                                                   sensitivity, single_comparison,
                                                   sweep_pressures, sweeps_over_seeds)
from analysis.published.bench_summaries import benchmark
from analysis.published.checks_summaries import crosscheck, limits_off
from analysis.published.tuning_summaries import (abc_benchmarks, centre_bound, cost_seeds_run,
                                                 online_runs, optimiser_study, pareto_fronts,
                                                 pareto_mixed_fronts, pareto_seed_fronts,
                                                 pareto_three_fronts, readings, seeds_run,
                                                 training_road_ranges, tuning_run)
from analysis.published.verification_summaries import comfort_checks, road_checks

__all__ = ["SUMMARISERS", "summarise"]


SUMMARISERS: dict[str, Callable[[Path, bool], dict[str, Any]]] = {
    "figures_only": figures_only, "tuning_run": tuning_run, "seeds_run": seeds_run, "cost_seeds_run": cost_seeds_run,
    "readings": readings, "comparison": comparison,
    "sweep_pressures": sweep_pressures, "pareto_fronts": pareto_fronts,
    "pareto_seed_fronts": pareto_seed_fronts, "pareto_mixed_fronts": pareto_mixed_fronts,
    "pareto_three_fronts": pareto_three_fronts,
    "online_runs": online_runs, "optimiser_study": optimiser_study,
    "centre_bound": centre_bound, "linear_plants": linear_plants,
    "single_comparison": single_comparison, "sweeps_over_seeds": sweeps_over_seeds,
    "sensitivity": sensitivity,
    "crosscheck": crosscheck, "limits_off": limits_off,
    "road_checks": road_checks, "comfort_checks": comfort_checks,
    "lqr_facts": lqr_facts, "rest_start": rest_start,
    "model_verification": model_verification,
    "training_road_ranges": training_road_ranges, "abc_benchmarks": abc_benchmarks,
    "benchmark": benchmark}
"""Summariser by name (:attr:`analysis.published.experiments.Experiment.summariser`)."""


def summarise(name: str, folder: Path, quick: bool) -> dict[str, Any]:
    """Run the summariser ``name`` on ``folder``.

    Parameters
    ----------
    name : str
        A key of :data:`SUMMARISERS`.
    folder : Path
        The experiment's output folder.
    quick : bool
        Whether it ran in its ``--quick`` form.

    Returns
    -------
    dict
        ``results`` (compared bit for bit by the tests) and ``machine``.
    """
    return SUMMARISERS[name](folder, quick)
