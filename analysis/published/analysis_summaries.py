"""Summaries of the analysis commands' output folders: comparisons, sweeps, linear plants and
the sensitivity study.

Each summariser checks the result set against its manifest and keeps only what a page quotes
(:mod:`analysis.published.summaries`).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Mapping, Sequence

from model.workbench.reading import read_json_file
from model.workbench.outputs import verify_file_set

__all__ = ["COMPARISON_MEASURES", "comparison", "figures_only", "sweep_pressures", "sweeps_over_seeds",
           "linear_plants", "SINGLE_COMPARISON_MEASURES", "single_comparison", "sensitivity",
           "lqr_facts", "rest_start", "model_verification"]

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
    data = read_json_file(folder / "comparison.json", "result file", 2**28)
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
    data = read_json_file(folder / "sweeps.json", "result file", 2**28)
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
    data = read_json_file(folder / "sweeps.json", "result file", 2**28)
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


def figures_only(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of a command that only draws figures: the PNG files it wrote.

    Parameters
    ----------
    folder : Path
        Its ``--out``.
    quick : bool
        Unused.

    Returns
    -------
    dict
        ``results["figures"]``: the names of the PNG files (their pixels depend on the
        fonts and the matplotlib version, so they are published, not compared).
    """
    return {"results": {"figures": sorted(p.name for p in folder.glob("*.png"))},
            "machine": {}}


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
    data = read_json_file(folder / "comparison.json", "result file", 2**28)
    cases = {case: {name: _pick(_flatten(metrics), SINGLE_COMPARISON_MEASURES)
                    for name, metrics in rows.items() if "error" not in metrics}
             for case, rows in data["metrics"].items()}
    lqr = next((c["info"] for c in data["contenders"] if c["name"] == "LQR"), {})
    return {"results": {"cases": cases,
                        "lqr": {"weights": lqr.get("weights"),
                                "force_bound_N": lqr.get("force_bound_N")}},
            "machine": {"wall_time_s": data.get("wall_time_s")}}


def _job_stats(folder: Path) -> dict[str, int]:
    from tuning.results import MANIFEST_NAME

    verify_file_set(folder, MANIFEST_NAME)
    stats = read_json_file(folder / "abc_result.json", "result file", 2**28)["stats"]
    return {"simulations": int(stats["closed_loop_simulations"]),
            "diverged": int(stats["diverged"]),
            "unstable": int(stats.get("unstable_designs", 0))}


def sensitivity(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of a ``python -m analysis.sensitivity`` run.

    Parameters
    ----------
    folder : Path
        Its ``--out`` (``sensitivity.json`` with its manifest, and the jobs' result
        sets in ``jobs/<key>/``, each checked against its manifest).
    quick : bool
        Unused.

    Returns
    -------
    dict
        ``results["settings"]``: the settings varied, their values [SI units], the
        seeds, the controllers and per setting its axis ``label`` (with its unit),
        ``nominal`` value [SI units], ``scale`` (SI to the label's unit) and whether
        it applies to the ``lqr``; ``results["rows"]``: per (setting, value,
        controller) the seeds, the seeds without a result (seed -> why), the
        statistics over seeds (``mean``, ``std`` ddof 1, ``min``, ``max``) of the
        reduction of the tuning objective over passive [%], and ``runs``: lists
        over the seeds with a result (``seed``) of their run's closed-loop
        ``simulations``, ``diverged`` candidates and ``unstable`` LQR designs
        (counted among the diverged);
        ``results["verdicts"]``: per (setting, value) the ``winner`` (``abcf``,
        ``lqr`` or ``tie``) and the ``difference`` ABCF - LQR of the mean
        reductions [percentage points]; ``results["jobs"]``: the number of
        distinct tuning runs and of those that gave no result; ``machine``: each
        distinct run's tuning wall time [s], summed.
    """
    from analysis.sensitivity.study import PARAMETERS

    verify_file_set(folder, "sensitivity.manifest.json")
    data = read_json_file(folder / "sensitivity.json", "result file", 2**28)
    stats: dict[str, dict[str, int]] = {}
    for job in data["jobs"]:
        if job["status"] == "ok" and job["key"] not in stats:
            stats[job["key"]] = _job_stats(folder / "jobs" / job["key"])
    runs: dict[tuple, list[dict[str, int]]] = {}
    for job in data["jobs"]:
        if job["key"] in stats:
            runs.setdefault((job["parameter"], job["value"], job["controller"]), []).append(
                {"seed": job["seed"], **stats[job["key"]]})
    rows = []
    for r in data["rows"]:
        done = sorted(runs.get((r["parameter"], r["value"], r["controller"]), []),
                      key=lambda run: run["seed"])
        rows.append({"parameter": r["parameter"], "value": r["value"],
                     "controller": r["controller"], "seeds": r["seeds"], "failed": r["failed"],
                     "objective": r["objective"],
                     "runs": {k: [run[k] for run in done]
                              for k in ("seed", "simulations", "diverged", "unstable")}})
    keys = {job["key"]: job["status"] for job in data["jobs"]}
    settings = {k: data["settings"][k] for k in ("parameters", "values", "seeds", "controllers")}
    settings["settings"] = {name: {"label": PARAMETERS[name].label,
                                   "nominal": PARAMETERS[name].nominal,
                                   "scale": PARAMETERS[name].scale,
                                   "lqr": PARAMETERS[name].lqr is not None}
                            for name in settings["parameters"]}
    wall = 0.0
    for key in stats:
        times = read_json_file(folder / "jobs" / key / "abc_result.json", "result file",
                               2**28)["wall_time_s"]
        wall += float(times.get("total", 0.0)) if isinstance(times, Mapping) else 0.0
    return {"results": {"settings": settings, "rows": rows, "verdicts": data["verdicts"],
                        "jobs": {"distinct": len(keys),
                                 "without_result": sum(1 for v in keys.values() if v != "ok")}},
            "machine": {"tuning_wall_time_s": wall}}


_FIRST_ROW_STATES = ("z_c", "pitch", "roll", "dz_c", "dpitch")
"""The states whose ``F_d1`` coefficients docs/lqr.md writes out."""


def lqr_facts(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of ``python -m analysis.lqr_facts``: the linearisation check and design facts.

    Parameters
    ----------
    folder : Path
        Its ``--out`` (``lqr_facts.json``, :mod:`analysis.linear.facts`).
    quick : bool
        Unused.

    Returns
    -------
    dict
        ``results``: ``bump``, ``stability``, ``passive_seat_hz`` and ``variants`` as
        the file holds them; ``gain`` without the whole matrix, its first row reduced
        to ``first_row`` (the ``F_d1`` coefficients of the body states, by name);
        ``closed_loop_modes`` (``eigenvalue``, ``frequency_hz``, ``damping``,
        ``dominant``, ``share`` of each mode).
    """
    from analysis.linear.facts import read_design_facts

    facts = read_design_facts(folder)
    gain = dict(facts["gain"])
    names, rows = gain.pop("state_names"), gain.pop("coefficients")
    gain["first_row"] = {n: rows[0][names.index(n)] for n in _FIRST_ROW_STATES}
    modes = [{k: m[k] for k in ("eigenvalue", "frequency_hz", "damping", "dominant", "share")}
             for m in facts["closed_loop_modes"]]
    return {"results": {"bump": facts["bump"], "stability": facts["stability"], "gain": gain,
                        "closed_loop_modes": modes, "passive_seat_hz": facts["passive_seat_hz"],
                        "variants": facts["variants"]}}


_REST_POINTS = ("z_s1", "z_s2", "z_s3", "z_s4", "z_us5")
"""The controlled points whose rest offset docs/comparison.md quotes."""


def _abcf_start(folder: Path) -> dict[str, Any]:
    from analysis.comparison.files import MANIFEST

    verify_file_set(folder, MANIFEST)
    data = read_json_file(folder / "comparison.json", "result file", 2**28)
    cases = list(data["metrics"].values())
    row = cases[0]["ABCF"]
    info = next(c["info"] for c in data["contenders"] if c["name"] == "ABCF")
    return {"c4": [float(c[3]) for c in info["centres"]],
            "peak_m": {o: row["displacement"][o]["peak_m"] for o in _REST_POINTS},
            "force_peak_N": row["authority"]["force"]["peak_N"],
            "seat_acc_peak_m_s2": row["acceleration"]["seat"]["peak_m_s2"],
            "duration_s": data["settings"]["cases"][0]["duration_s"]}


def rest_start(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of the rest_start experiment: rest offset, start-up and the sweeps' start.

    Parameters
    ----------
    folder : Path
        Holds ``abcf_free`` (``python -m tuning.abc``), ``compare_rest`` and
        ``compare_zero`` (``python -m analysis.compare`` of the roll-torque case up to its
        torque step, from rest and from zero) and ``start_effect``
        (``python -m analysis.start_effect``).
    quick : bool
        Unused.

    Returns
    -------
    dict
        ``results``: ``c4`` (the ZE centre of each of the five controllers [N], as the
        comparison ran them); ``rest`` and ``zero`` (per start: the controlled points' peak
        ``|z|`` [m], which at rest is the rest offset, the largest actuator force [N], the
        peak seat acceleration [m/s^2] and the duration [s]); ``sweeps`` (per sweep of
        ``start_effect.json``: the smallest and largest ``J_rest / J_zero - 1``, the number of points and whether
        every point settled).
    """
    from analysis.sweeps.start import read_start_effect

    rest, zero = _abcf_start(folder / "compare_rest"), _abcf_start(folder / "compare_zero")
    effect = read_start_effect(folder / "start_effect")
    sweeps = {}
    for name, s in effect["sweeps"].items():
        rel = [float(r) for r in s["relative"]]
        sweeps[name] = {"min": min(rel), "max": max(rel), "points": len(rel),
                        "all_at_rest": all(s["at_rest"])}
    return {"results": {"c4": rest.pop("c4"), "rest": rest, "zero": {
        k: v for k, v in zero.items() if k != "c4"}, "sweeps": sweeps}}


def model_verification(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of a ``python -m model.verification plant`` run: the figures docs/model.md quotes.

    Parameters
    ----------
    folder : Path
        Its ``--out`` (``verification.json``).
    quick : bool
        Unused.

    Returns
    -------
    dict
        ``results``: the figures of :func:`model.verification.plant.verification_figures`,
        every part, as the command wrote them (fractions and SI units); ``machine``: empty.
    """
    from model.verification.plant import read_verification

    return {"results": read_verification(folder)["figures"], "machine": {}}
