"""What the analysis report shows, run or read from the sweep cache: :func:`collect_report`.

The time responses of every contender on the training square road (the
paper's Figs 11 and 12), the robustness and uncertainty sweeps
(:mod:`analysis.sweeps`), the comparison (:mod:`analysis.comparison`), the
linear model's modes and the LQR design, collected in a :class:`ReportData`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

from model.compute.batch import DEFAULT_WORKERS
from model.controllers import lqr as lqr_module
from model.evaluation.cases import default_cases
from model.parameters import Parameters
from model.roads.profiles import TRAINING_PERIODS, training_road
from model.roads.profile import RoadProfile
from model.simulation import SimulationError, SimulationResult
from tuning.results import AbcResult, read_result
from tuning.result_kinds import is_seeds_folder

from analysis import sweeps as sw
from analysis.comparison.run import compare
from analysis.contenders import rest_state
from analysis.options import CONTENDER_KINDS, DEFAULT_FORCE_BOUND
from analysis.reporting.texts import modal_text

__all__ = ["QUICK_PERIODS", "QUICK_CASE_DURATION", "ReportData", "collect_report"]

QUICK_PERIODS = 1.0
"""Periods of the training road in a quick report (a full report: three)."""


QUICK_CASE_DURATION = 2.0
"""Simulated time of every comparison case in a quick report [s]."""


@dataclass(frozen=True, eq=False)
class ReportData:
    """Everything the pages of the report show, computed by :func:`collect_report`.

    Attributes
    ----------
    command : str
        Shown on the title page.
    quick : bool
        Short runs and few points.
    parameters : Parameters
        The vehicle's parameters of every run.
    abc : AbcResult or None
        The tuning result, or None for the paper's Table 3 centres.
    road : RoadProfile
        The training square road of the time responses.
    responses : dict of str to SimulationResult
        Each contender's run on ``road``.
    modal : str
        The modal tables of the passive and the open-loop active vehicle.
    lqr : LQRDesign or None
        The LQR design, when LQR is a contender.
    sweeps : analysis.sweeps.SweepsResult
        The robustness and uncertainty sweeps.
    comparison : analysis.comparison.ComparisonResult
        Without time histories.
    notes : tuple of str
        Remarks the command line prints (the seeds simulated ...).
    seeds : tuning.seeds.summary.SeedsResult, optional
        The seeds folder given as ``--abc`` (then ``abc`` is None).
    force_bound : float, optional
        The equal bound of every controller's commanded forces [N] (None: none).
    """

    command: str
    quick: bool
    parameters: Parameters
    abc: AbcResult | None
    road: RoadProfile
    responses: dict[str, SimulationResult]
    modal: str
    lqr: Any
    sweeps: Any
    comparison: Any
    notes: tuple[str, ...]
    seeds: Any = None
    force_bound: float | None = None


def collect_report(out_dir: str | Path = "reports", abc: str | Path | None = None, *,
                   quick: bool = False, parameters: Parameters | None = None,
                   cache_dir: str | Path | None = None, use_cache: bool = True,
                   workers: int = DEFAULT_WORKERS, command: str | None = None,
                   progress: bool = False, contenders: Sequence[str] = CONTENDER_KINDS,
                   sweep_settings: "sw.SweepSettings | None" = None,
                   lqr: str | Path | None = None,
                   force_bound: float | None = DEFAULT_FORCE_BOUND) -> ReportData:
    """Run (or read from the sweep cache) everything the report shows.

    Parameters
    ----------
    out_dir, abc, quick, parameters, cache_dir, use_cache, workers, command, progress, \
contenders, sweep_settings, lqr, force_bound : see :func:`analysis.reporting.build.build_report`
        The same arguments (``force_bound`` in newtons).

    Returns
    -------
    ReportData
    """
    parameters = parameters or Parameters()
    out = Path(out_dir)
    notes: list[str] = []
    kinds = [k.strip().lower() for k in contenders if k.strip()]
    specs_c = sw.contender_specs(kinds, abc, parameters, lqr=lqr,
                                 force_bound=force_bound)  # checks the --abc file first
    seeded = is_seeds_folder(abc)
    result = read_result(abc) if abc is not None and not seeded else None
    seeds = None
    if seeded:
        from tuning.seeds.summary import read_seeds as load_seeds
        seeds = load_seeds(abc)
        notes.append(f"ABCF over seeds {list(seeds.seeds)} of {abc}: every seed simulated, "
                     "swept and compared; shown as mean and spread")
        if seeds.failed_seeds:
            notes.append(f"seeds {list(seeds.failed_seeds)} of {abc} found no finite cost "
                         "and are left out")
    if abc is None and "abcf" in kinds:
        notes.append("no --abc file: ABCF uses the paper's Table 3 centres")
    settings = sweep_settings or (sw.SweepSettings.quick() if quick else sw.SweepSettings())
    specs = sw.define_sweeps("all", settings, sw.parameter_overrides(parameters))
    sweeps = sw.run_sweeps(specs, specs_c,
                           cache_dir=Path(cache_dir) if cache_dir else out / "sweeps" / "cache",
                           use_cache=use_cache, workers=workers, progress=progress,
                           point5=settings.point5, settings=settings, notes=notes)
    built = [c.build() for c in specs_c]
    road = training_road(periods=QUICK_PERIODS if quick else TRAINING_PERIODS)
    responses = {}
    for c in built:
        try:
            sim = c.simulator()
            responses[c.name] = sim.run(road, parameters,
                                        x0=rest_state(c, parameters, simulator=sim))
        except SimulationError as exc:
            notes.append(f"{c.name} diverged on the training road: {exc}")
        except ValueError as exc:  # no rest state (a limit cycle): not run
            notes.append(f"{c.name} is not shown on the training road: {exc}")
    comparison = compare(built, default_cases(duration=QUICK_CASE_DURATION if quick
                                                  else None),
                             parameters, keep_results=False)
    cmd = command or f"analysis.reporting.build_report(out_dir={str(out)!r}, abc={abc!r}, " \
                     f"quick={quick})"
    lqr_spec = next((c for c in specs_c if c.name == "LQR"), None)
    design = None if lqr_spec is None else lqr_module.design_lqr(
        parameters, None if lqr_spec.lqr_weights is None else dict(lqr_spec.lqr_weights),
        model=lqr_spec.lqr_model)
    return ReportData(command=cmd, quick=quick, parameters=parameters, abc=result, road=road,
                      responses=responses, modal=modal_text(parameters), lqr=design,
                      sweeps=sweeps, comparison=comparison, notes=tuple(notes), seeds=seeds,
                      force_bound=force_bound)
