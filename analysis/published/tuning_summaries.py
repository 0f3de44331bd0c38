"""Summaries of the tuning runs' output folders: single runs, seeds runs (with a composite
cost's terms), the seed-0 readings, online runs, the optimiser study, the bound study and
Pareto fronts.

Each summariser reads the files the commands wrote through the tuning package's readers
(:func:`tuning.results.read_result`, :func:`tuning.seeds.summary.read_seeds`,
:func:`tuning.pareto.files.load_pareto`, or a result set checked against its manifest) and
keeps only what a page quotes (:mod:`analysis.published.summaries`).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Mapping

from model.workbench.outputs import verify_file_set

__all__ = ["RUN_STATS", "READING_STATS", "tuning_run", "seeds_run", "cost_seeds_run",
           "readings", "online_runs", "optimiser_study", "pareto_fronts", "bound_corner_centres",
           "centre_bound"]

def _outputs(improvement: Mapping[str, Any]) -> dict[str, dict[str, float]]:
    return {name: {"ise_reduction": o["ise_reduction"], "peak_reduction": o["peak_reduction"]}
            for name, o in improvement["outputs"].items()}


RUN_STATS = ("abc_evaluations", "closed_loop_simulations", "rejected", "diverged",
             "overpressure", "unstable_designs", "scouts", "final_composite_cost",
             "final_cost_terms", "best_seen_cost", "reported_cost")
"""The counters and costs of a run's ``stats`` a summary keeps (those a run has)."""


def _run_summary(data: Mapping[str, Any]) -> dict[str, Any]:
    stats = data.get("stats", {})
    return {"controller": data.get("controller", "abcf"),
            "outputs": _outputs(data["improvement_over_passive"]),
            "centres_table3_layout": data.get("centres_table3_layout"),
            "final_cost": (data.get("history_best_cost") or [None])[-1],
            "stats": {k: stats[k] for k in RUN_STATS if k in stats}}


def tuning_run(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of one ``python -m tuning.abc`` run.

    Parameters
    ----------
    folder : Path
        Its ``--out``.
    quick : bool
        Unused (the run's own settings say how it ran).

    Returns
    -------
    dict
        ``results``: the controller, the reductions of every output (ISE and
        peak, fractions), the centres in Table 3's layout [N], the final cost
        and the run's counters (``stats``: simulations, rejected, unstable ...);
        ``machine``: the wall time [s].
    """
    from tuning.results import read_result

    data = read_result(folder / "abc_result.json").data
    return {"results": _run_summary(data), "machine": {"wall_time_s": data.get("wall_time_s")}}


def seeds_run(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of a ``python -m tuning.abc --seeds`` run.

    Parameters
    ----------
    folder : Path
        Its ``--out`` (``seeds_summary.json`` and ``seed_N/``).
    quick : bool
        Unused.

    Returns
    -------
    dict
        ``results``: the seeds, the statistics over them of every output's
        ISE and peak reduction (``mean``, ``std``, ``min``, ``max``), of the
        centres in Table 3's layout, the paper's Table 3 in the same loop, and
        per seed its final cost and counters; ``machine``: wall times [s].
    """
    from tuning.seeds.summary import read_seeds

    seeds = read_seeds(folder)
    summary = seeds.summary
    per_seed = {str(seed): _run_summary(result.data) for seed, result in
                sorted(seeds.results.items())}
    for entry in per_seed.values():
        entry.pop("outputs")
    results = {"controller": seeds.controller, "seeds": list(seeds.seeds),
               "failed_seeds": list(seeds.failed_seeds),
               "outputs": {name: {k: o[k] for k in ("ise_reduction", "peak_reduction")}
                           for name, o in summary["outputs"].items()},
               "centres_table3_layout": summary.get("centres_table3_layout"),
               "table3_in_this_loop": summary.get("paper_table3_in_this_loop"),
               "per_seed": per_seed}
    wall = {str(seed): r.data.get("wall_time_s") for seed, r in sorted(seeds.results.items())}
    return {"results": results, "machine": {"wall_time_s": wall}}


def cost_seeds_run(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of a ``python -m tuning.abc --seeds --cost ...`` run, with Table 3's terms.

    Parameters
    ----------
    folder : Path
        Its ``--out`` (``seeds_summary.json`` and ``seed_N/``).
    quick : bool
        Unused.

    Returns
    -------
    dict
        That of :func:`seeds_run`, and ``results["table3_cost_terms"]``: the
        cost's terms (each over the passive vehicle's [-]) of the paper's
        Table 3 centres on the same training set, as the run of the first seed
        recorded them (None for a run without a composite cost).
    """
    from tuning.seeds.summary import read_seeds

    summary = seeds_run(folder, quick)
    seeds = read_seeds(folder)
    first = seeds.results[min(seeds.results)].data if seeds.results else {}
    summary["results"]["table3_cost_terms"] = first.get("stats", {}).get("table3_cost_terms")
    return summary


READING_STATS = ("abc_evaluations", "closed_loop_simulations", "rejected", "diverged",
                 "overpressure", "unstable_designs", "final_pressure_ratio",
                 "final_saturated_steps", "final_clamped_steps")
"""The counters of a run's ``stats`` the summary of the readings keeps (those a run has)."""


def readings(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of single ``python -m tuning.abc`` runs, one subfolder each.

    Parameters
    ----------
    folder : Path
        Holds one ``--out`` per run (the folders of
        :data:`analysis.published.experiments.READINGS`), each with its
        ``abc_result.json``.
    quick : bool
        Unused.

    Returns
    -------
    dict
        ``results["runs"][folder]``: every output's ISE and peak reduction
        against passive (fractions) and the counters of :data:`READING_STATS`
        (simulations, rejected ...; ``final_pressure_ratio`` is the final run's
        largest ``|P_L| / P_s``); ``machine``: each run's wall time [s].
    """
    from tuning.results import read_result

    runs: dict[str, Any] = {}
    wall: dict[str, Any] = {}
    for sub in sorted(p for p in folder.iterdir() if (p / "abc_result.json").is_file()):
        data = read_result(sub / "abc_result.json").data
        stats = data.get("stats", {})
        runs[sub.name] = {"outputs": _outputs(data["improvement_over_passive"]),
                          "stats": {k: stats[k] for k in READING_STATS if k in stats}}
        wall[sub.name] = data.get("wall_time_s")
    return {"results": {"runs": runs}, "machine": {"wall_time_s": wall}}


def online_runs(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of online tunings, one ``seed_N/`` folder each.

    Parameters
    ----------
    folder : Path
        Holds ``seed_N/``, the ``--out`` of ``python -m tuning.abc --training
        online --seed N``.
    quick : bool
        Unused.

    Returns
    -------
    dict
        ``results``: the seeds, the statistics over them of every output's ISE
        and peak reduction, and of the mean number of centres eq. 19 moved per
        update (``active_centres``); ``machine``: wall times [s].
    """
    from tuning.results import read_result
    from tuning.seeds.summary import statistics

    runs = {int(p.name[5:]): read_result(p / "abc_result.json").data
            for p in folder.glob("seed_*")}
    seeds = sorted(runs)
    outputs = {name: {key: statistics([runs[s]["improvement_over_passive"]["outputs"][name][key]
                                       for s in seeds])
                      for key in ("ise_reduction", "peak_reduction")}
               for name in runs[seeds[0]]["improvement_over_passive"]["outputs"]}
    active = [runs[s]["stats"]["active_centres"] for s in seeds]
    results = {"seeds": seeds, "outputs": outputs, "active_set": active[0]["active_set"],
               "active_centres": statistics([a["mean"] for a in active]),
               "active_centres_range": [min(a["min"] for a in active),
                                        max(a["max"] for a in active)]}
    return {"results": results,
            "machine": {"wall_time_s": {str(s): runs[s].get("wall_time_s") for s in seeds}}}


def optimiser_study(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of ``python -m tuning.optimisers``: each optimiser's costs and speed.

    Parameters
    ----------
    folder : Path
        Its ``--out`` (``optimisers.json`` with its manifest).
    quick : bool
        Unused.

    Returns
    -------
    dict
        ``results``: the budget, the targets (best seen and simulated together)
        and, per optimiser, the statistics over the seeds of its final best-seen
        cost (``final_best``) and of its bests simulated together
        (``final_together``), their ratio, and the simulations the mean curve of
        each needs to reach its target (None: never) with the seeds that reach it;
        ``machine``: wall times [s].
    """
    verify_file_set(folder, "optimisers_manifest.json")
    data = json.loads((folder / "optimisers.json").read_text())
    summary = data["summary"]
    keep = ("seeds", "final_best", "final_together", "together_over_best",
            "simulations_to_target_mean_curve", "seeds_reaching_target",
            "simulations_to_target_together_mean_curve", "seeds_reaching_target_together")
    optimisers = {name: {k: o.get(k) for k in keep} for name, o in summary["optimisers"].items()}
    results = {"budget": data["budget_simulations"], "target": summary["target"],
               "target_together": summary.get("target_together"),
               "target_reference": summary.get("target_reference"), "optimisers": optimisers}
    wall = {name: o.get("wall_time_s") for name, o in summary["optimisers"].items()}
    return {"results": results, "machine": {"wall_time_s": wall}}


def _dominated(points: list[list[float]], by: list[list[float]]) -> int:
    """How many of ``points`` some point of ``by`` dominates (no worse in every objective,
    better in one; all minimised)."""
    return sum(any(all(b <= p for b, p in zip(q, point)) and any(b < p for b, p in zip(q, point))
                   for q in by) for point in points)


def pareto_fronts(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of the ABCF and LQR fronts of ``python -m tuning.pareto``.

    Parameters
    ----------
    folder : Path
        Holds ``abcf/`` and ``lqr/``, each the ``--out`` of one front.
    quick : bool
        Unused.

    Returns
    -------
    dict
        ``results["fronts"][controller]``: the objectives, the number of points,
        the range ``[min, max]`` of every term over the front (each over the
        passive vehicle's), the counts (candidates, simulations, rejected,
        unstable); ``results["paper"]``: the terms of Table 3's centres;
        ``results["dominated"]``: how many points of each front the other
        front dominates in the objectives.
    """
    from tuning.pareto.files import load_pareto

    fronts, objectives, paper = {}, {}, {}
    wall = {}
    for controller in ("abcf", "lqr"):
        doc = load_pareto(folder / controller).record
        points = doc["front"]
        terms = doc["terms"]
        objectives[controller] = [[p["objectives"][o] for o in doc["objectives"]] for p in points]
        fronts[controller] = {
            "objectives": list(doc["objectives"]), "points": len(points),
            "terms": {t: [min(p["terms"][t] for p in points), max(p["terms"][t] for p in points)]
                      for t in terms},
            "counts": {k: doc["counts"][k] for k in ("candidates", "simulations", "rejected",
                                                     "unstable") if k in doc["counts"]},
            "roads": doc["settings"]["pareto"]["training"]["roads"]}
        paper = doc["paper"]["terms"]
        wall[controller] = doc.get("wall_time_s")
    dominated = {"abcf_by_lqr": _dominated(objectives["abcf"], objectives["lqr"]),
                 "lqr_by_abcf": _dominated(objectives["lqr"], objectives["abcf"])}
    return {"results": {"fronts": fronts, "paper": paper, "dominated": dominated},
            "machine": {"wall_time_s": wall}}


def bound_corner_centres(bound: float) -> list[list[float]]:
    """The untuned controller on the bound: every outer centre at +-``bound``.

    Parameters
    ----------
    bound : float
        The centre bound [N].

    Returns
    -------
    list of list of float, shape (5, 7)
        Each controller's centres ``(-B, -B, -B, 0, B, B, B)`` [N]: the
        corner of the search box the main job's tuning drives to.
    """
    b = float(bound)
    return [[-b, -b, -b, 0.0, b, b, b] for _ in range(5)]


def centre_bound(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of the bound study: tuned at each bound, and the untuned corner.

    Parameters
    ----------
    folder : Path
        Holds ``bound_<B>/``, a seeds run of the main job at ``--bounds -B B``.
    quick : bool
        Unused.

    Returns
    -------
    dict
        ``results["bounds"][B]``: ``tuned`` (statistics over the seeds of
        each output's ISE reduction) and ``corner`` (each output's ISE
        reduction with :func:`bound_corner_centres`, simulated here in the
        main job's closed loop).
    """
    import numpy as np

    from tuning.evaluation import evaluate_centres
    from tuning.settings import TuningSettings
    from tuning.tune import make_loop
    from tuning.seeds.summary import read_seeds

    loop = make_loop(TuningSettings.main_job(), workers=1)
    bounds: dict[str, Any] = {}
    wall: dict[str, Any] = {}
    for sub in sorted(folder.glob("bound_*"), key=lambda p: float(p.name[6:])):
        bound = float(sub.name[6:])
        seeds = read_seeds(sub)
        corner = evaluate_centres(loop, np.asarray(bound_corner_centres(bound)))
        bounds[f"{bound:g}"] = {
            "tuned": {name: o["ise_reduction"] for name, o in seeds.summary["outputs"].items()},
            "corner": {name: o["ise_reduction"] for name, o in corner["outputs"].items()},
            "seeds": list(seeds.seeds)}
        wall[f"{bound:g}"] = {str(s): r.data.get("wall_time_s") for s, r in seeds.results.items()}
    return {"results": {"bounds": bounds}, "machine": {"wall_time_s": wall}}
