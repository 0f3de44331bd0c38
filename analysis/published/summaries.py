"""Small summaries of the experiments' output folders: the numbers the pages quote.

Each summariser reads the files the experiment's commands wrote, through the
readers of the package that wrote them (:func:`tuning.results.read_result`,
:func:`tuning.seeds.summary.read_seeds`, ``comparison.json`` checked against its
manifest), and keeps only what a table or sentence of README.md and ``docs/``
quotes, as plain JSON (a few kB). Fractions are kept as fractions (0.973, not
97.3 %) with every digit, so that a rerun can be compared bit for bit; the
pages round them. Wall times go to ``machine``, which no test compares.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

from model.workbench.outputs import verify_file_set

__all__ = ["SUMMARISERS", "COMPARISON_MEASURES", "summarise", "tuning_run", "seeds_run",
           "comparison", "online_runs", "optimiser_study", "sweep_pressures", "sweeps_over_seeds",
           "pareto_fronts",
           "centre_bound", "bound_corner_centres",
           "linear_plants", "single_comparison", "SINGLE_COMPARISON_MEASURES"]

COMPARISON_MEASURES: dict[str, str] = {
    "J": "cost.J_eq20_m2",
    "z_s1 peak": "displacement.z_s1.peak_m",
    "roll peak": "displacement.roll.peak_rad",
    "body Wk": "acceleration.body.wk_rms_m_s2",
    "seat Wk": "acceleration.seat.wk_rms_m_s2",
    "travel 1 peak": "suspension_travel.defl1.peak_m",
    "travel 1 RMS": "suspension_travel.defl1.rms_m",
    "travel 5 RMS": "suspension_travel.defl5.rms_m",
    "tyre 1 RMS": "tyre_load.tyre_load1.rms_ratio",
}
"""Measures of a comparison whose reduction against passive a page quotes: label -> key
of ``comparison.json``."""

_COMPARISON_VALUES: dict[str, str] = {
    "force peak [N]": "authority.force.peak_N",
    "force RMS [N]": "authority.force.rms_N",
    "valve peak / x_v,max": "authority.valve.peak_ratio",
    "|P_L| peak / P_s": "actuator.all.pressure_peak_ratio",
    "relief open": "actuator.all.relief_active_fraction",
}
"""Absolute measures of a comparison a page quotes: label -> key."""

_GROUPS = {"abcf_over_seeds": "ABCF", "lqr_over_seeds": "LQR"}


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


def _pick(stats: Mapping[str, Any], keys: Mapping[str, str]) -> dict[str, Any]:
    return {label: stats[key] for label, key in keys.items() if key in stats}


def comparison(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of a ``python -m analysis.compare`` run over seeds folders.

    Parameters
    ----------
    folder : Path
        Its ``--out`` (``comparison.json`` with its manifest).
    quick : bool
        Unused.

    Returns
    -------
    dict
        ``results["cases"][case][contender]``: ``reduction`` (against passive,
        fractions) of :data:`COMPARISON_MEASURES` and ``values`` (forces [N],
        valve and pressure ratios, relief-open fraction), each a statistics dict
        over the seeds for a seeds group (``"ABCF"``, ``"LQR"``) and a number
        for a single contender (``"LQR-Bryson"``); ``results["relief"]``: the
        relief valve's switch and gain [m^3/(s Pa)] the runs used; ``machine``:
        the wall time [s].
    """
    verify_file_set(folder, "comparison.manifest.json")
    data = json.loads((folder / "comparison.json").read_text())
    cases: dict[str, dict[str, Any]] = {}
    for case, single in data["reduction_vs_passive"].items():
        rows: dict[str, Any] = {}
        for json_key, label in _GROUPS.items():
            group = data.get(json_key, {}).get(case)
            if group:
                rows[label] = {"seeds": group["seeds"], "diverged": group["diverged"],
                               "reduction": _pick(group["reduction_vs_passive"],
                                                  COMPARISON_MEASURES),
                               "values": _pick(group["values"], _COMPARISON_VALUES)}
        for name, reduction in single.items():
            if " s" in name:            # a seed member: its group holds it
                continue
            flat = _flatten(data["metrics"][case][name])
            rows[name] = {"reduction": _pick(reduction, COMPARISON_MEASURES),
                          "values": _pick(flat, _COMPARISON_VALUES)}
        cases[case] = rows
    parameters = data["settings"]["parameters"]
    relief = {k: parameters[k] for k in ("relief_on", "relief_gain") if k in parameters}
    return {"results": {"cases": cases, "relief": relief},
            "machine": {"wall_time_s": data.get("wall_time_s")}}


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


def sweep_pressures(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of a ``python -m analysis.sweeps`` run: load pressures and the relief valve.

    Parameters
    ----------
    folder : Path
        Its ``--out`` (``sweeps.json`` with its manifest).
    quick : bool
        Unused.

    Returns
    -------
    dict
        ``results["sweeps"][sweep]``: the swept ``values`` and, per contender
        (the seeds of a group pooled: ``"ABCF"``, ``"LQR"``), the largest
        ``|P_L| / P_s`` at each value over its seeds, and the largest fraction of
        the run with a relief valve open.
    """
    verify_file_set(folder, "sweeps.manifest.json")
    data = json.loads((folder / "sweeps.json").read_text())
    sweeps: dict[str, Any] = {}
    for name, sweep in data["sweeps"].items():
        groups: dict[str, dict[str, list[float]]] = {}
        for contender, run in sweep["runs"].items():
            label = contender.split(" s")[0]
            entry = groups.setdefault(label, {"pressure_peak": [], "relief_open": []})
            for key, column in (("pressure_peak", "pressure_ratio"),
                                ("relief_open", "relief_fraction")):
                values = [float(v) for v in run[column]]
                entry[key] = ([max(a, b) for a, b in zip(entry[key], values)]
                              if entry[key] else values)
        sweeps[name] = {"values": sweep["values"], "unit": sweep["unit"], "contenders": groups}
    return {"results": {"sweeps": sweeps}, "machine": {"wall_time_s": data.get("wall_time_s")}}


def _number(value: Any) -> float | None:
    """A float of ``sweeps.json`` (``"inf"``, ``"nan"`` as strings), None when not finite."""
    x = float(value)
    return x if math.isfinite(x) else None


_SPREAD_KEPT = {"ABCF": ("mean", "std", "min", "max"), "LQR": ("mean", "std")}
"""Statistics over the seeds a summary keeps per point, by group (those the pages quote)."""


def _point5_range(sweep: Mapping[str, Any], names: Sequence[str]) -> list[float] | None:
    """[min, max] of J with the body point z_s5 over J with the seat z_us5, over ``names``
    and the points (finite runs only)."""
    ratios = [float(b) / float(s) for n in names
              for b, s in zip(sweep["J_body_point5"][n], sweep["J_seat_point5"][n])
              if math.isfinite(float(b)) and math.isfinite(float(s)) and float(s) > 0]
    return [min(ratios), max(ratios)] if ratios else None


def _nominal_objective(provenance: Mapping[str, Any], h: float) -> float | None:
    """The tuning run's own cost at nominal, ``0.5 * sum(tuned_ise) / h`` [m^2], of the
    ``seed_N/abc_result.json`` a seed contender was read from (its provenance's
    ``source`` is ``"seed N of FOLDER"``; None when it cannot be read)."""
    from tuning.results import read_result

    prefix = f"seed {provenance.get('seed')} of "
    source = str(provenance.get("source") or "")
    path = Path(source[len(prefix):]) / f"seed_{provenance.get('seed')}" / "abc_result.json"
    if not source.startswith(prefix) or not path.is_file():
        return None
    data = read_result(path).data
    return 0.5 * sum(data["tuned_ise"].values()) / h


def sweeps_over_seeds(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of ``python -m analysis.sweeps --abc SEEDS --lqr LQR_SEEDS``: every sweep.

    Parameters
    ----------
    folder : Path
        Its ``--out`` (``sweeps.json`` with its manifest).
    quick : bool
        Unused (the run's settings say how many points it has).

    Returns
    -------
    dict
        ``results``: the contenders, the seed groups and their seeds, the
        number of sweep x contender batches and of rejected runs; per sweep
        (``sweeps[name]``) its title, axis, unit, ``values``, the passive
        ``J`` [m^2] at each, ``ratio[label]`` (J / J_passive [-]: per point
        ``mean``, ``std`` and, for ABCF, ``min`` and ``max`` over the seeds of
        a group; a list for a single contender), ``left_out`` (runs of a group
        not counted), ``rejected`` per label, ``point5`` ([min, max] of J with
        the body point over J with the seat, per label), the largest
        ``pressure_peak`` (``|P_L| / P_s``) and ``relief_open`` fraction per
        label, the largest fraction of the run with a wheel in the air
        (``airborne``) per label, and on the uncertainty sweeps the index of the
        nominal point;
        ``monte_carlo``: the draws and per contender the paired ratio's
        ``mean``, ``p5``, ``p50``, ``p95``, ``beats_passive`` and ``rejected``;
        ``nominal``: per seed of ABCF its J at the nominal point of the
        uncertainty sweeps and its tuning run's own cost; ``machine``: the wall
        time [s].
    """
    verify_file_set(folder, "sweeps.manifest.json")
    data = json.loads((folder / "sweeps.json").read_text())
    groups: dict[str, list[str]] = data.get("seed_groups", {})
    member = {n: g for g, names in groups.items() for n in names}
    singles = [n for n in data["contenders"] if n != "passive" and n not in member]
    labels = {**{g: names for g, names in groups.items()}, **{n: [n] for n in singles}}
    spread = data.get("seeds_spread", {})
    sweeps: dict[str, Any] = {}
    rejected_runs = 0
    for name, sweep in data["sweeps"].items():
        rejected_runs += sum(bool(r) for flags in sweep["rejected"].values() for r in flags)
        if name == "montecarlo":
            continue
        passive = [float(v) for v in sweep["J"]["passive"]]
        ratio: dict[str, Any] = {}
        left_out: dict[str, int] = {}
        for group in groups:
            entry = spread[name][group]
            ratio[group] = {k: [_number(v) for v in entry["ratio_to_passive"][k]]
                            for k in _SPREAD_KEPT.get(group, ("mean", "std"))}
            left_out[group] = sum(len(seeds) for seeds in entry["left_out"])
        for single in singles:
            ratio[single] = [_number(float(j) / p) for j, p in zip(sweep["J"][single], passive)]
        runs = sweep["runs"]
        entry = {"title": sweep["title"], "axis": sweep["axis"], "unit": sweep["unit"],
                 "values": sweep["values"], "passive_J": passive, "ratio": ratio,
                 "left_out": left_out,
                 "rejected": {label: sum(bool(r) for n in names for r in sweep["rejected"][n])
                              for label, names in {"passive": ["passive"], **labels}.items()},
                 "point5": {label: _point5_range(sweep, names)
                            for label, names in {"passive": ["passive"], **labels}.items()},
                 "pressure_peak": {label: max(float(v) for n in names
                                              for v in runs[n]["pressure_ratio"])
                                   for label, names in labels.items()},
                 "relief_open": {label: max(float(v) for n in names
                                            for v in runs[n]["relief_fraction"])
                                 for label, names in labels.items()},
                 "airborne": {label: max(float(v) for n in names
                                         for v in runs[n]["airborne_fraction"])
                              for label, names in {"passive": ["passive"], **labels}.items()}}
        if 1.0 in sweep["values"] and name in ("spring", "damper", "actuator"):
            entry["nominal_index"] = sweep["values"].index(1.0)
        sweeps[name] = entry
    results: dict[str, Any] = {
        "contenders": list(data["contenders"]),
        "groups": {g: [data["provenance"][n].get("seed") for n in names]
                   for g, names in groups.items()},
        "singles": singles, "batches": sum(len(s["J"]) for s in data["sweeps"].values()),
        "rejected_runs": rejected_runs, "sweeps": sweeps}
    if "monte_carlo" in data:
        mc = data["monte_carlo"]
        results["monte_carlo"] = {
            "draws": mc["passive"]["J"]["n"] + mc["passive"]["rejected"],
            "passive_J_mean": mc["passive"]["J"]["mean"],
            "contenders": {n: {**{k: e["ratio_to_passive"][k] for k in ("mean", "p5", "p50", "p95")},
                               "beats_passive": e["beats_passive"], "rejected": e["rejected"]}
                           for n, e in mc.items() if n != "passive"}}
    if "spring" in sweeps and "nominal_index" in sweeps["spring"]:
        i = sweeps["spring"]["nominal_index"]
        spring = data["sweeps"]["spring"]["J"]
        results["nominal"] = {
            "passive_J": float(spring["passive"][i]),
            "seeds": {n: {"J": float(spring[n][i]),
                          "tuning_cost": _nominal_objective(
                              data["provenance"][n],
                              float(data["sweeps"]["spring"]["runs"][n]["h"]))}
                      for n in groups.get("ABCF", [])}}
    return {"results": results, "machine": {"wall_time_s": data.get("wall_time_s")}}


def _flatten(tree: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in tree.items():
        if isinstance(value, Mapping):
            out.update(_flatten(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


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


def linear_plants(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of ``python -m analysis.linearize`` runs: each plant's size and modes.

    Parameters
    ----------
    folder : Path
        Holds one ``--out`` per plant (:data:`analysis.published.experiments.LINEAR_PLANTS`),
        each ``linear_model.json`` with its manifest.
    quick : bool
        Unused.

    Returns
    -------
    dict
        ``results["plants"][plant]``: ``states``, ``inputs``, ``outputs`` (counts)
        and ``modes``, the rows of :func:`analysis.linear.modes.modal_table` of
        the model the command wrote (``eigenvalue`` ``[real, imag]`` [1/s],
        ``frequency_hz``, ``damping``, ``dominant``, ``share``), the modal table
        the command prints.
    """
    from analysis.linear.files import FILE_STEM, MANIFEST, read_linear_system
    from analysis.linear.modes import modal_table

    plants: dict[str, Any] = {}
    for sub in sorted(p for p in folder.iterdir() if (p / MANIFEST).is_file()):
        verify_file_set(sub, MANIFEST)
        sys = read_linear_system(sub / f"{FILE_STEM}.json")
        modes = [{k: row[k] for k in ("eigenvalue", "frequency_hz", "damping", "dominant",
                                      "share")} for row in modal_table(sys)]
        plants[sub.name] = {"states": int(sys.nstates), "inputs": int(sys.ninputs),
                            "outputs": int(sys.noutputs), "modes": modes}
    return {"results": {"plants": plants}}


SINGLE_COMPARISON_MEASURES: dict[str, str] = {
    **{f"{o} ISE [m^2 s]": f"displacement.{o}.ise_m2s" for o in
       ("z_s1", "z_s2", "z_s3", "z_s4", "z_us5")},
    **{f"{o} peak [m]": f"displacement.{o}.peak_m" for o in
       ("z_s1", "z_s2", "z_s3", "z_s4", "z_us5")},
    "J": "cost.J_eq20_m2",
    "body acc RMS": "acceleration.body.rms_m_s2",
    "body acc Wk RMS": "acceleration.body.wk_rms_m_s2",
    "seat acc RMS": "acceleration.seat.rms_m_s2",
    "seat acc Wk RMS": "acceleration.seat.wk_rms_m_s2",
    **{f"travel {i} peak [m]": f"suspension_travel.defl{i}.peak_m" for i in range(1, 5)},
    **{f"tyre {i} peak ratio": f"tyre_load.tyre_load{i}.peak_ratio" for i in range(1, 5)},
    **{f"F{i} peak [N]": f"actuator.F{i}.peak_N" for i in range(1, 6)},
    **{f"F{i} peak / A_p P_s": f"actuator.F{i}.peak_ratio" for i in range(1, 6)},
    "valve saturated": "actuator.all.valve_saturated_fraction",
    "sqrt floor": "actuator.all.sqrt_clamped_fraction",
    "relief open": "actuator.all.relief_active_fraction",
}
"""Measures of one comparison run (single contenders, no seeds) a page quotes: label -> key
of ``comparison.json``'s metrics."""


def single_comparison(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of a ``python -m analysis.compare`` run of single contenders.

    Parameters
    ----------
    folder : Path
        Its ``--out`` (``comparison.json`` with its manifest).
    quick : bool
        Unused.

    Returns
    -------
    dict
        ``results["cases"][case][contender]``: the values of
        :data:`SINGLE_COMPARISON_MEASURES` (SI units, fractions as fractions;
        the actuator's only for an active contender); ``results["lqr"]``: the
        LQR contender's weights, design model and force limit as the run
        recorded them; ``machine``: the wall time [s].
    """
    verify_file_set(folder, "comparison.manifest.json")
    data = json.loads((folder / "comparison.json").read_text())
    cases = {case: {name: _pick(_flatten(metrics), SINGLE_COMPARISON_MEASURES)
                    for name, metrics in rows.items() if "error" not in metrics}
             for case, rows in data["metrics"].items()}
    lqr = next((c["info"] for c in data["contenders"] if c["name"] == "LQR"), {})
    return {"results": {"cases": cases,
                        "lqr": {"weights": lqr.get("weights"),
                                "force_bound_N": lqr.get("force_bound_N")}},
            "machine": {"wall_time_s": data.get("wall_time_s")}}


SUMMARISERS: dict[str, Callable[[Path, bool], dict[str, Any]]] = {
    "tuning_run": tuning_run, "seeds_run": seeds_run, "comparison": comparison,
    "sweep_pressures": sweep_pressures, "pareto_fronts": pareto_fronts,
    "online_runs": online_runs, "optimiser_study": optimiser_study,
    "centre_bound": centre_bound, "linear_plants": linear_plants,
    "single_comparison": single_comparison, "sweeps_over_seeds": sweeps_over_seeds}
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
