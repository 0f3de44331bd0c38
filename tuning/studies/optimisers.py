"""ABC against other optimisers at equal budget: convergence over seeds (docs/tuning.md).

:func:`run_study` tunes the same settings with every optimiser of
:data:`tuning.optimisers.lockstep.OPTIMISERS` and every seed on one compiled loop,
each run in lock-step over the colonies and cut at the same number of
closed-loop simulations (ABC's FS + 2 FS x MCN; an ABC run that scouted
spends a few more, and its curve is read at the budget).

A run has two costs, which differ in lock-step because a colony's candidate
is scored beside the other colonies' candidates of the same run: the **best
seen** (the mean over the colonies of each colony's best cost seen in the
runs it took part in) and the **together** cost (the mean over the colonies
of the bests simulated together in one run, the result the job reports,
:func:`tuning.tune.final_costs`). Each has its curve: the best seen after
each simulation, and the together cost of each iteration's bests at the
iteration ends (one extra batch of MCN + 1 simulations per run, not counted
in the budget). :func:`summarise` gives both, their ratio, and the
simulations to a target on each curve. :func:`study_files` makes the
result set: the JSON (every curve), a CSV table, and the convergence plot
(mean and min-max spread over seeds, one line per optimiser and curve).

With ``scheduler`` (``--scheduler ADDRESS``) every (optimiser, seed) run is
one task on a Dask cluster (:func:`run_task`), the way
:mod:`tuning.distributed` runs seeds: each worker compiles the loop once
(:func:`tuning.distributed.worker_loop`) and runs with one thread; the runs
come back as :class:`StudyRun` and are put in the local order, so every
file equals that of the local run but for the recorded wall times.
"""

from __future__ import annotations

import csv
import io
import time
import warnings
from dataclasses import dataclass, replace
from typing import Any, Callable, Sequence

import numpy as np

from model.compute.batch import DEFAULT_WORKERS
from model.compute.compiled import CompileOptions
from model.workbench.dask import SCHEDULER_TIMEOUT
from model.workbench.errors import SettingError
from model.workbench.files import jsonable
from model.workbench.validation import require_choice, require_distinct
from model.parameters import Parameters

from tuning.optimisers.lockstep import OPTIMISERS, iteration_ends
from tuning.objective import TuningObjective
from tuning.settings import TuningSettings
from tuning.evaluation import cost_label
from tuning.tune import colony_columns, final_costs, make_loop, together_costs, tune

__all__ = ["StudyRun", "Study", "run_one", "run_task", "run_study", "summarise", "study_files",
           "TARGET_FACTOR", "TARGET_CURVES", "STUDY_NAME", "STUDY_CSV", "STUDY_PLOT",
           "STUDY_MANIFEST", "STUDY_MEMBERS", "check_study"]

TARGET_FACTOR = 1.05
"""Target of the "simulations to target" entries: this factor times ABC's final mean cost
(best seen, on the best-seen curve; together, on the together curve)."""
TARGET_CURVES = {
    "simulations_to_target": "the best-seen curve: mean over colonies of each colony's best "
                             "cost seen, after every simulation; target TARGET_FACTOR x the "
                             "reference's final mean best seen",
    "simulations_to_target_together": "the together curve: mean over colonies of the cost of "
                                      "the bests simulated together, at the iteration ends "
                                      "(FS + 2 FS c); target TARGET_FACTOR x the reference's "
                                      "final mean together cost"}
"""What each family of "simulations to target" entries of :func:`summarise` reads."""
STUDY_NAME, STUDY_CSV, STUDY_PLOT = "optimisers.json", "optimisers.csv", "convergence.png"
STUDY_MANIFEST = "optimisers_manifest.json"
STUDY_MEMBERS = (STUDY_NAME, STUDY_CSV, STUDY_PLOT)


@dataclass(frozen=True)
class StudyRun:
    """One optimiser and seed.

    Attributes
    ----------
    optimiser : str
        A name of :data:`tuning.optimisers.lockstep.OPTIMISERS`.
    seed : int
        The run's seed.
    curve : ndarray, shape (budget,)
        Mean over colonies of each colony's best cost seen after each
        simulation (``inf`` while a colony has none finite).
    final_together : float
        Mean over colonies of the cost of the run's bests simulated together
        (:func:`tuning.tune.final_costs`), the result the job reports.
    simulations : int
        Simulations the run spent (ABC: the budget plus one per scouting cycle).
    wall_time : float
        [s], of the tuning (the together curve's batch not included)
    restarts : int
        Restarts of the colonies' algorithms, summed (CMA-ES stopped by its own criteria).
    together_curve : ndarray, shape (MCN + 1,), or None
        Mean over colonies of the cost of the bests after each iteration simulated
        together (:func:`tuning.tune.together_costs`), at the iteration ends FS + 2 FS c;
        its last entry is ``final_together``. None: not simulated.
    """

    optimiser: str
    seed: int
    curve: np.ndarray
    final_together: float
    simulations: int
    wall_time: float
    restarts: int = 0
    together_curve: np.ndarray | None = None


@dataclass(frozen=True)
class Study:
    """Every run of :func:`run_study` with the settings they share.

    Parameters
    ----------
    settings : TuningSettings
        The settings every run shares (their ``optimiser`` and ``seed`` replaced).
    runs : tuple of StudyRun
        The runs, optimiser by optimiser, then seed by seed.
    budget : int
        Simulations each run is cut at (ABC's FS + 2 FS x MCN).
    wall_time : float
        Wall time of the whole study [s].
    """

    settings: TuningSettings
    runs: tuple[StudyRun, ...]
    budget: int
    wall_time: float


def run_one(settings: TuningSettings, parameters: Parameters | None, loop: Any,
            workers: int = DEFAULT_WORKERS) -> StudyRun:
    """One run of the study: ``settings.optimiser`` with ``settings.seed`` on ``loop``.

    Parameters
    ----------
    settings : TuningSettings
        The run's settings, with its optimiser and seed.
    parameters : Parameters or None
        Plant parameters of the training runs (None: the paper's).
    loop : TrainingLoop or LQRTrainingLoop
        The compiled loop of these settings.
    workers : int
        Threads for batches of simulations.

    Returns
    -------
    StudyRun
        The run's convergence curves and final costs.
    """
    first = colony_columns(settings)
    t = time.perf_counter()
    r = tune(settings, parameters, loop=loop, workers=workers)
    wall_time = time.perf_counter() - t
    together = together_costs(TuningObjective(loop, settings, workers), r.best_per_cycle)
    return StudyRun(optimiser=settings.optimiser, seed=int(settings.seed),
                    curve=r.trace.mean(axis=1)[:settings.budget],
                    final_together=float(final_costs(r)[first].mean()),
                    simulations=int(r.stats["closed_loop_simulations"]),
                    wall_time=wall_time,
                    restarts=int(sum(r.stats.get("restarts", [0]))),
                    together_curve=together[:, first].mean(axis=1))


def run_task(settings: TuningSettings, parameters: Parameters | None,
             compile: CompileOptions | None = None) -> StudyRun:
    """A Dask task: :func:`run_one` on this worker's loop (built once, one thread).

    Parameters
    ----------
    settings : TuningSettings
        The run's settings, with its optimiser and seed.
    parameters : Parameters or None
        Plant parameters of the training runs (None: the paper's).
    compile : CompileOptions, optional
        How the worker compiles the loop.

    Returns
    -------
    StudyRun
        The run's convergence curve and final costs.
    """
    from tuning.distributed import worker_loop
    params = parameters if parameters is not None else Parameters()
    return run_one(settings, parameters, worker_loop(settings, params, compile), workers=1)


def check_study(optimisers: Sequence[str], seeds: Sequence[int]) -> None:
    """Refuse a study's optimisers or seeds that are unknown, missing or given twice.

    An optimiser or seed given twice would run the same runs twice and count
    them twice in the means.

    Parameters
    ----------
    optimisers : sequence of str
        Of :data:`tuning.optimisers.lockstep.OPTIMISERS`, each once.
    seeds : sequence of int
        Each once.

    Raises
    ------
    SettingError
        One line naming ``optimisers`` or ``seeds``.
    """
    try:
        if not optimisers:
            raise ValueError("optimisers is empty; give at least one of " + ", ".join(OPTIMISERS))
        for name in require_distinct("optimisers", optimisers):
            require_choice("optimisers", name, OPTIMISERS)
    except ValueError as exc:
        raise SettingError(str(exc), "optimisers") from None
    try:
        require_distinct("seeds", seeds)
    except ValueError as exc:
        raise SettingError(str(exc), "seeds") from None


def run_study(settings: TuningSettings | None, seeds: Sequence[int],
              optimisers: Sequence[str] = OPTIMISERS, parameters: Parameters | None = None, *,
              workers: int = DEFAULT_WORKERS,
              progress: Callable[[str, int], None] | None = None,
              compile: CompileOptions | None = None, scheduler: Any = None,
              scheduler_timeout: float = SCHEDULER_TIMEOUT) -> Study:
    """Run every optimiser with every seed on ``settings`` (its ``optimiser`` and ``seed``
    replaced), on one compiled loop.

    Parameters
    ----------
    settings : TuningSettings or None
        None: the main job's, :meth:`TuningSettings.main_job`.
    seeds : sequence of int
        The seeds, each run by every optimiser.
    optimisers : sequence of str
        Of :data:`tuning.optimisers.lockstep.OPTIMISERS`, each once (:func:`check_study`).
    parameters : Parameters, optional
        Plant parameters of the training runs (default the paper's).
    workers : int
        Threads for batches of simulations (local runs only).
    progress : callable, optional
        ``progress(optimiser, seed)`` after each run (on a cluster: as each ends).
    compile : CompileOptions, optional
        How the loop is compiled (``--kernel``: every kernel gives the same
        results to the last bit).
    scheduler : str or distributed.Client, optional
        Run each (optimiser, seed) as one task on this Dask cluster; the
        scheduler and every worker's compiler are checked first.
    scheduler_timeout : float
        [s] for the scheduler to answer and for a worker to join.

    Returns
    -------
    Study
        Runs in the order optimiser, then seed, wherever they ran.
    """
    check_study(optimisers, seeds)
    t0 = time.perf_counter()
    settings = TuningSettings.main_job() if settings is None else settings
    pairs = [(name, int(seed)) for name in optimisers for seed in seeds]
    if scheduler is None:
        loop = make_loop(settings, parameters, workers=workers, compile=compile)
        runs = []
        for name, seed in pairs:
            runs.append(run_one(replace(settings, optimiser=name, seed=seed), parameters, loop,
                                workers))
            if progress is not None:
                progress(name, seed)
    else:
        runs = _run_on_cluster(settings, pairs, parameters, progress, compile, scheduler,
                               scheduler_timeout)
    return Study(settings=settings, runs=tuple(runs), budget=settings.budget,
                 wall_time=time.perf_counter() - t0)


def _run_on_cluster(settings: TuningSettings, pairs: Sequence[tuple[str, int]],
                    parameters: Parameters | None,
                    progress: Callable[[str, int], None] | None,
                    compile: CompileOptions | None, scheduler: Any,
                    timeout: float) -> list[StudyRun]:
    from model.workbench.dask import run_tasks
    from tuning.distributed import TASK_RETRIES, prepare_cluster
    params = parameters if parameters is not None else Parameters()
    client, own = prepare_cluster(scheduler, settings, params, compile, timeout)
    try:
        tasks = [((n, s), run_task, (replace(settings, optimiser=n, seed=s), parameters, compile))
                 for n, s in pairs]
        got: dict[tuple[str, int], StudyRun] = {}

        def keep(pair: tuple[str, int], run: StudyRun) -> None:
            got[pair] = run
            if progress is not None:
                progress(*pair)

        run_tasks(client, tasks, keep, what=lambda p: f"{p[0]} seed {p[1]}",
                  kept="nothing was written: rerun", retries=TASK_RETRIES, timeout=timeout)
    finally:
        if own:
            client.close()
    return [got[p] for p in pairs]


def _stats(x: np.ndarray) -> dict[str, float]:
    x = np.asarray(x, float)
    return {"mean": float(x.mean()), "std": float(x.std(ddof=1)) if x.size > 1 else 0.0,
            "min": float(x.min()), "max": float(x.max())}


def _ratio(a: Any, b: Any) -> Any:
    """``a / b`` elementwise (NaN where both are infinite or zero)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.divide(np.asarray(a, float), np.asarray(b, float))


def _to_target(curves: np.ndarray, target: float, at: np.ndarray) -> dict[str, Any]:
    """Simulations (``at``, per curve point) at which the mean curve and each curve first
    reach ``target``: of the mean curve, per seed, their median and the seeds reaching it."""
    def first(curve: np.ndarray) -> int | None:
        hit = np.flatnonzero(curve <= target)
        return int(at[hit[0]]) if hit.size else None
    per_seed = [first(c) for c in curves]
    reached = [k for k in per_seed if k is not None]
    return {"mean_curve": first(curves.mean(axis=0)), "per_seed": per_seed,
            "median": float(np.median(reached)) if reached else None, "reached": len(reached)}


def summarise(study: Study) -> dict[str, Any]:
    """Per optimiser: the final best cost seen (at the budget) and the cost of the bests
    simulated together, mean/std/min/max over seeds, and their ratio; simulations to reach
    ``TARGET_FACTOR`` x ABC's final mean on each curve (:data:`TARGET_CURVES`: of the mean
    curve, and per seed: median of those that reach it).

    The ``simulations_to_target*`` entries read the best-seen curve (``target``), the
    ``simulations_to_target_together*`` ones the together curve (``target_together``; None
    when a run has no together curve).

    Parameters
    ----------
    study : Study
        A finished study.

    Returns
    -------
    dict
        Per optimiser, its statistics (JSON values), with the targets and
        :data:`TARGET_CURVES`.
    """
    names = list(dict.fromkeys(r.optimiser for r in study.runs))
    by = {n: [r for r in study.runs if r.optimiser == n] for n in names}
    ref = by.get("abc") or by[names[0]]
    target = TARGET_FACTOR * float(np.mean([r.curve[-1] for r in ref]))
    with_together = all(r.together_curve is not None for r in study.runs)
    target_together = (TARGET_FACTOR * float(np.mean([r.final_together for r in ref]))
                       if with_together else None)
    ends = np.array(iteration_ends(study.settings.n_food, study.budget))
    out: dict[str, Any] = {"target": target, "target_together": target_together,
                           "target_reference": ref[0].optimiser,
                           "target_curves": dict(TARGET_CURVES),
                           "iteration_ends": ends.tolist(), "optimisers": {}}
    for n, runs in by.items():
        curves = np.array([r.curve for r in runs])
        seen = _to_target(curves, target, np.arange(1, curves.shape[1] + 1))
        final_best = curves[:, -1]
        final_together = np.array([r.final_together for r in runs])
        o = {"seeds": [r.seed for r in runs],
             "final_best": _stats(final_best),
             "final_together": _stats(final_together),
             "together_over_best": float(_ratio(final_together.mean(), final_best.mean())),
             "together_over_best_per_seed": _stats(_ratio(final_together, final_best)),
             "simulations_to_target_mean_curve": seen["mean_curve"],
             "simulations_to_target_per_seed": seen["per_seed"],
             "simulations_to_target_median": seen["median"],
             "seeds_reaching_target": seen["reached"]}
        together = (_to_target(np.array([r.together_curve for r in runs]), target_together,
                               ends) if with_together
                    else {"mean_curve": None, "per_seed": [None] * len(runs), "median": None,
                          "reached": 0})
        o.update({"simulations_to_target_together_mean_curve": together["mean_curve"],
                  "simulations_to_target_together_per_seed": together["per_seed"],
                  "simulations_to_target_together_median": together["median"],
                  "seeds_reaching_target_together": together["reached"],
                  "simulations_spent": [r.simulations for r in runs],
                  "restarts": [r.restarts for r in runs],
                  "wall_time_s": float(sum(r.wall_time for r in runs))})
        out["optimisers"][n] = o
    return out


def _blank(x: Any) -> Any:
    return "" if x is None else (repr(x) if isinstance(x, float) else x)


def _csv(summary: dict[str, Any]) -> bytes:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["optimiser", "final_best_mean", "final_best_std", "final_best_min",
                "final_best_max", "final_together_mean", "final_together_std",
                "simulations_to_target_mean_curve", "simulations_to_target_median",
                "seeds_reaching_target", "n_seeds", "target",
                "final_together_min", "final_together_max", "together_over_best",
                "simulations_to_target_together_mean_curve",
                "simulations_to_target_together_median", "seeds_reaching_target_together",
                "target_together"])
    for n, o in summary["optimisers"].items():
        fb, ft = o["final_best"], o["final_together"]
        w.writerow([n, repr(fb["mean"]), repr(fb["std"]), repr(fb["min"]), repr(fb["max"]),
                    repr(ft["mean"]), repr(ft["std"]),
                    _blank(o["simulations_to_target_mean_curve"]),
                    _blank(o["simulations_to_target_median"]),
                    o["seeds_reaching_target"], len(o["seeds"]), repr(summary["target"]),
                    repr(ft["min"]), repr(ft["max"]), repr(o["together_over_best"]),
                    _blank(o["simulations_to_target_together_mean_curve"]),
                    _blank(o["simulations_to_target_together_median"]),
                    o["seeds_reaching_target_together"], _blank(summary["target_together"])])
    return buf.getvalue().encode()


def _plot(study: Study, summary: dict[str, Any]) -> bytes:
    from matplotlib.figure import Figure
    fig = Figure(figsize=(7.5, 4.5))
    ax = fig.subplots()
    sims = np.arange(1, study.budget + 1)
    for i, n in enumerate(summary["optimisers"]):
        c = np.array([r.curve for r in study.runs if r.optimiser == n])
        c = np.where(np.isfinite(c), c, np.nan)
        with warnings.catch_warnings():  # all-NaN columns (no finite cost yet) stay NaN
            warnings.simplefilter("ignore", RuntimeWarning)
            mean, lo, hi = np.nanmean(c, 0), np.nanmin(c, 0), np.nanmax(c, 0)
        ax.plot(sims, mean, color=f"C{i}", lw=1.4, label=f"{n} best seen (mean of {len(c)} seeds)")
        ax.fill_between(sims, lo, hi, color=f"C{i}", alpha=0.15, lw=0)
        runs = [r for r in study.runs if r.optimiser == n]
        if summary["target_together"] is not None:
            t = np.array([r.together_curve for r in runs])
            t = np.where(np.isfinite(t), t, np.nan)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                ax.plot(summary["iteration_ends"], np.nanmean(t, 0), color=f"C{i}", lw=1.0,
                        ls="--", label=f"{n} together")
    ax.axhline(summary["target"], color="k", ls=":", lw=0.8,
               label=f"{TARGET_FACTOR:g} x {summary['target_reference']} final mean seen")
    ax.set_yscale("log")
    ax.set_xlabel("closed-loop simulations")
    ax.set_ylabel(cost_label(study.settings.objective) + ", mean over colonies")
    ax.set_title("Best seen (solid, band: min-max over seeds) and bests together (dashed)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    buf = io.BytesIO()
    fig.tight_layout()
    fig.savefig(buf, format="png", dpi=120, metadata={"Software": None})
    return buf.getvalue()


def study_files(study: Study) -> tuple[dict[str, bytes], dict[str, Any]]:
    """The files of the result set (name -> bytes) and the summary.

    Parameters
    ----------
    study : Study
        A finished study.

    Returns
    -------
    files : dict of str to bytes
        The study's JSON, CSV and plot.
    summary : dict
        :func:`summarise` of the study.
    """
    import json
    summary = summarise(study)
    settings = study.settings.to_dict()
    settings.pop("optimiser", None)
    settings.pop("seed", None)
    doc = {"schema": "abcf-suspension/optimiser_study", "version": 1,
           "budget_simulations": study.budget, "settings": settings, "summary": summary,
           "wall_time_s": study.wall_time,
           "runs": [{"optimiser": r.optimiser, "seed": r.seed,
                     "final_together": r.final_together, "simulations": r.simulations,
                     "wall_time_s": r.wall_time, "restarts": r.restarts,
                     "curve": r.curve.tolist(),
                     "together_curve": (None if r.together_curve is None
                                        else r.together_curve.tolist())}
                    for r in study.runs]}
    files = {STUDY_NAME: json.dumps(jsonable(doc), indent=1).encode(),
             STUDY_CSV: _csv(summary), STUDY_PLOT: _plot(study, summary)}
    return files, summary
