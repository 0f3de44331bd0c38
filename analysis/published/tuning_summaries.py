"""Summaries of the tuning runs' output folders: single runs, seeds runs (with a composite
cost's terms), the seed-0 readings, online runs, the optimiser study, the bound study,
Pareto fronts (one seed, over seeds, on the mixed road set, with a third objective), the
controlled points' ranges on the training road and the ABC on the test functions.

Each summariser reads the files the commands wrote through the tuning package's readers
(:func:`tuning.results.read_result`, :func:`tuning.seeds.summary.read_seeds`,
:func:`tuning.pareto.files.load_pareto`, :func:`tuning.optimisers.benchmark_files.read_benchmarks`,
or a result set checked against its manifest) and keeps only what a page quotes (:mod:`analysis.published.summaries`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping

from model.workbench.reading import read_json_file
from model.workbench.outputs import verify_file_set

__all__ = ["RUN_STATS", "READING_STATS", "tuning_run", "seeds_run", "cost_seeds_run",
           "readings", "online_runs", "optimiser_study", "pareto_fronts",
           "pareto_seed_fronts", "pareto_mixed_fronts", "pareto_three_fronts",
           "bound_corner_centres", "centre_bound",
           "BODY_POINTS", "CONTROLLED_RATES", "training_road_ranges", "abc_benchmarks"]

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
    data = read_json_file(folder / "optimisers.json", "result file", 2**28)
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


def _front(doc: Mapping[str, Any]) -> tuple[dict[str, Any], list[list[float]]]:
    """The summary of one ``pareto.json`` document and its points' objectives."""
    points = doc["front"]
    summary = {
        "objectives": list(doc["objectives"]), "points": len(points),
        "terms": {t: [min(p["terms"][t] for p in points), max(p["terms"][t] for p in points)]
                  for t in doc["terms"]},
        "counts": {k: doc["counts"][k] for k in ("candidates", "simulations", "rejected",
                                                 "unstable") if k in doc["counts"]},
        "roads": doc["settings"]["pareto"]["training"]["roads"]}
    return summary, [[p["objectives"][o] for o in doc["objectives"]] for p in points]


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
        fronts[controller], objectives[controller] = _front(doc)
        paper = doc["paper"]["terms"]
        wall[controller] = doc.get("wall_time_s")
    dominated = {"abcf_by_lqr": _dominated(objectives["abcf"], objectives["lqr"]),
                 "lqr_by_abcf": _dominated(objectives["lqr"], objectives["abcf"])}
    return {"results": {"fronts": fronts, "paper": paper, "dominated": dominated},
            "machine": {"wall_time_s": wall}}


def pareto_seed_fronts(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of the fronts of ``python -m tuning.pareto --seeds``, ABCF and the LQR.

    Parameters
    ----------
    folder : Path
        Holds ``abcf/`` and ``lqr/``, each the ``--out`` of a ``--seeds`` run
        (``seed_N/pareto.json``).
    quick : bool
        Unused.

    Returns
    -------
    dict
        ``results["seeds"][controller][N]``: the front of seed N as
        :func:`pareto_fronts` summarises one; ``results["dominated"]``:
        ``abcf_points`` (ABCF points over every seed), ``abcf_by_every_lqr``
        (those that the front of every LQR seed dominates),
        ``lqr_points`` and ``lqr_by_any_abcf`` (LQR points over every seed that
        some ABCF seed's front dominates), and ``abcf_by_lqr[N][M]`` (points of
        ABCF seed N that LQR seed M's front dominates); ``machine``: wall times
        [s].
    """
    from tuning.pareto.files import load_pareto

    seeds: dict[str, dict[str, Any]] = {}
    objectives: dict[str, dict[str, list[list[float]]]] = {}
    wall: dict[str, dict[str, Any]] = {}
    for controller in ("abcf", "lqr"):
        seeds[controller], objectives[controller], wall[controller] = {}, {}, {}
        for sub in sorted((folder / controller).glob("seed_*"), key=lambda p: int(p.name[5:])):
            doc = load_pareto(sub).record
            seeds[controller][sub.name[5:]], objectives[controller][sub.name[5:]] = _front(doc)
            wall[controller][sub.name[5:]] = doc.get("wall_time_s")
    abcf, lqr = objectives["abcf"], objectives["lqr"]
    dominated = {
        "abcf_points": sum(len(p) for p in abcf.values()),
        "abcf_by_every_lqr": sum(all(_dominated([point], by) for by in lqr.values())
                                 for points in abcf.values() for point in points),
        "lqr_points": sum(len(p) for p in lqr.values()),
        "lqr_by_any_abcf": sum(any(_dominated([point], by) for by in abcf.values())
                               for points in lqr.values() for point in points),
        "abcf_by_lqr": {n: {m: _dominated(points, by) for m, by in lqr.items()}
                        for n, points in abcf.items()}}
    return {"results": {"seeds": seeds, "dominated": dominated},
            "machine": {"wall_time_s": wall}}


def pareto_mixed_fronts(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of the fronts on the mixed road set, and of the LQR's at a larger budget.

    Parameters
    ----------
    folder : Path
        Holds ``abcf/`` and ``lqr/`` (the fronts at the same budget) and
        ``lqr_long/`` (the LQR's front at a larger budget).
    quick : bool
        Unused.

    Returns
    -------
    dict
        That of :func:`pareto_fronts` for ``abcf/`` and ``lqr/``, with
        ``results["budgets"]`` (each front's budget [simulations]),
        ``results["long"]`` (the ``lqr_long/`` front summarised alike) and
        ``results["long_dominates"]``: how many points of the LQR front at the
        smaller budget the larger budget's front dominates (``lqr``), and the
        reverse (``long_by_lqr``); ``results["lqr_points"]``: the objectives of
        every point of both LQR fronts (``lqr``, ``lqr_long``), in the fronts'
        order of objectives.
    """
    from tuning.pareto.files import load_pareto

    summary = pareto_fronts(folder, quick)
    docs = {c: load_pareto(folder / c).record for c in ("abcf", "lqr", "lqr_long")}
    long, long_points = _front(docs["lqr_long"])
    _, lqr_points = _front(docs["lqr"])
    results = summary["results"]
    results["budgets"] = {c: int(d["budget"]) for c, d in docs.items()}
    results["long"] = long
    results["long_dominates"] = {"lqr": _dominated(lqr_points, long_points),
                                 "long_by_lqr": _dominated(long_points, lqr_points)}
    results["lqr_points"] = {"lqr": lqr_points, "lqr_long": long_points}
    summary["machine"]["wall_time_s"]["lqr_long"] = docs["lqr_long"].get("wall_time_s")
    return summary


def _dominates_point(points: list[list[float]], target: list[float]) -> int:
    return sum(all(p <= t for p, t in zip(point, target))
               and any(p < t for p, t in zip(point, target)) for point in points)


def pareto_three_fronts(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of the fronts with suspension travel as a third objective.

    Parameters
    ----------
    folder : Path
        Holds ``abcf/`` and ``lqr/``, each the ``--out`` of a front of
        ``ise,seat_wk,travel``.
    quick : bool
        Unused.

    Returns
    -------
    dict
        That of :func:`pareto_fronts`, with ``results["undominated_abcf"]``
        (the ABCF points no LQR point dominates: how many, and the range of
        every objective over them, None when there are none),
        ``results["within_passive_travel"][controller]`` (over the points with
        travel at most the passive vehicle's: how many, and the lowest of
        every objective, None when there are none) and
        ``results["dominate_paper"][controller]`` (how many points of the front
        dominate the paper's Table 3 point in the objectives).
    """
    from tuning.pareto.files import load_pareto

    summary = pareto_fronts(folder, quick)
    results = summary["results"]
    docs = {c: load_pareto(folder / c).record for c in ("abcf", "lqr")}
    objectives = docs["abcf"]["objectives"]
    points = {c: _front(d)[1] for c, d in docs.items()}
    free = [p for p in points["abcf"] if not _dominated([p], points["lqr"])]
    results["undominated_abcf"] = {
        "points": len(free),
        "ranges": {o: [min(p[i] for p in free), max(p[i] for p in free)] if free else None
                   for i, o in enumerate(objectives)}}
    travel = objectives.index("travel")
    results["within_passive_travel"] = {}
    for c, pts in points.items():
        inside = [p for p in pts if p[travel] <= 1.0]
        results["within_passive_travel"][c] = {
            "points": len(inside),
            "best": {o: min(p[i] for p in inside) if inside else None
                     for i, o in enumerate(objectives)}}
    paper = [results["paper"][o] for o in objectives]
    results["dominate_paper"] = {c: _dominates_point(pts, paper) for c, pts in points.items()}
    return summary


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


BODY_POINTS = ("z_s1", "z_s2", "z_s3", "z_s4")
"""The body points the corner controllers hold (the seat's is ``z_us5``)."""

CONTROLLED_RATES = {"z_s1": "v_s1", "z_s2": "v_s2", "z_s3": "v_s3", "z_s4": "v_s4",
                    "z_us5": "v_us5"}
"""The rate of each controlled point, as ``python -m model.simulate`` names its outputs."""


def training_road_ranges(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of the passive vehicle and the main job's ABCF on the training road.

    Parameters
    ----------
    folder : Path
        Holds ``passive/result.json`` (``python -m model.simulate --plant passive``)
        and ``main_job/abc_result.json`` (``python -m tuning.abc``).
    quick : bool
        Unused.

    Returns
    -------
    dict
        ``results``: ``passive``, by controlled point, its peak [m], its rate's
        peak [m/s] and its ISE [m^2 s]; ``tuned``, by controlled point, its peak
        [m] with the tuned centres; ``machine``: the tuning run's wall time [s].
    """
    from tuning.results import read_result

    simulated = read_json_file(folder / "passive" / "result.json", "result file", 2**28)
    metrics = simulated["results"]["passive"]["metrics"]
    passive = {point: {"peak_m": metrics[point]["peak"], "ise_m2s": metrics[point]["ise"],
                       "rate_peak_m_s": metrics[rate]["peak"]}
               for point, rate in CONTROLLED_RATES.items()}
    data = read_result(folder / "main_job" / "abc_result.json").data
    outputs = data["improvement_over_passive"]["outputs"]
    tuned = {point: {"peak_m": outputs[point]["peak"]} for point in CONTROLLED_RATES}
    return {"results": {"passive": passive, "tuned": tuned},
            "machine": {"wall_time_s": data.get("wall_time_s")}}


def abc_benchmarks(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of ``python -m tuning.optimisers.benchmark_cli``: the ABC on the test functions.

    Parameters
    ----------
    folder : Path
        Its ``--out`` (``abc_benchmarks.json``).
    quick : bool
        Unused (the file says how many seeds it ran).

    Returns
    -------
    dict
        ``results``: ``settings`` (the seeds of each part, FS, the scout runs' D
        and cycles); ``accuracy`` by update rule and function: its D, box, cycles,
        evaluations, the test's tolerance and the ``median`` and ``worst`` final
        cost over the seeds; ``long_runs`` by function: cycles, ``median`` and
        ``best``; ``scouts`` by onlooker scheme and function: the box, the
        ``runs``, the fraction ``with_scout`` and the ``peak_median`` and
        ``peak_max`` trial counter; ``rare_scouts``: ``runs``, ``with_scout``
        (a count) and ``most_scouts`` of one run; ``machine``: the wall time [s].
    """
    import numpy as np

    from tuning.optimisers.benchmark_files import read_benchmarks

    data = read_benchmarks(folder)
    kept = ("dimension", "half_width", "cycles", "evaluations", "tolerance")
    accuracy = {update: {name: {**{k: case[k] for k in kept},
                                "median": float(np.median(case["costs"])),
                                "worst": float(np.max(case["costs"]))}
                         for name, case in cases.items()}
                for update, cases in data["accuracy"].items()}
    long_runs = {name: {"cycles": case["cycles"], "median": float(np.median(case["costs"])),
                        "best": float(np.min(case["costs"]))}
                 for name, case in data["long_runs"].items()}
    scouts = {onlooker: {name: {"half_width": case["half_width"], "runs": len(case["scouts"]),
                                "with_scout": float(np.mean(np.asarray(case["scouts"]) > 0)),
                                "peak_median": float(np.median(case["peak"])),
                                "peak_max": int(np.max(case["peak"]))}
                         for name, case in cases.items()}
              for onlooker, cases in data["scouts"].items()}
    rare = data["rare_scouts"]["scouts"]
    return {"results": {"settings": data["settings"], "accuracy": accuracy,
                        "long_runs": long_runs, "scouts": scouts,
                        "rare_scouts": {"runs": len(rare),
                                        "with_scout": int(sum(1 for n in rare if n > 0)),
                                        "most_scouts": int(max(rare))}},
            "machine": {"wall_time_s": data["wall_time_s"]}}
