"""The blocks of README.md and docs/results.md: the main job, the bound, the literal reading,
the LQR, the comparisons, the online training, the optimisers, the Pareto fronts and the
README's findings, each rendered from the summaries of its experiments."""

from __future__ import annotations

import math
from typing import Mapping, Sequence

from analysis.published.format import (CASES, OUTPUT_LABELS, Block, Summaries, comparison_table,
                                       mean_std, min_max, percent)

__all__ = ["RESULTS_BLOCKS", "REAL_RELIEF_GAIN"]

REAL_RELIEF_GAIN = 3e-10
"""Flow gain of a real cross-port relief valve [m^3/(s Pa)] (docs/model.md, "Physical limits")."""

def _seeds_table(summaries: Summaries, name: str) -> str:
    outputs = summaries[name]["results"]["outputs"]
    head = "| measure | " + " | ".join(OUTPUT_LABELS[o] for o in outputs) + " |"
    rows = [head, "|---" * (len(outputs) + 1) + "|"]
    for label, key, show in (("ISE reduction, mean ± std [%]", "ise_reduction", mean_std),
                             ("ISE reduction, min .. max [%]", "ise_reduction", min_max),
                             ("peak reduction, mean ± std [%]", "peak_reduction", mean_std)):
        rows.append(f"| {label} | " + " | ".join(show(o[key]) for o in outputs.values()) + " |")
    return "\n".join(rows)


_MAIN_MEASURES = ("J", "z_s1 peak", "roll peak", "body Wk", "seat Wk", "travel 1 peak",
                  "tyre 1 RMS")
_MIXED_MEASURES = ("J", "z_s1 peak", "roll peak", "body Wk", "seat Wk", "travel 1 RMS",
                   "travel 5 RMS", "tyre 1 RMS")
_THREE = ("ABCF", "LQR", "LQR-Bryson")


def _compare_main(summaries: Summaries) -> str:
    return (comparison_table(summaries, "compare_main", _THREE, _MAIN_MEASURES) + "\n\n"
            + _authority_table(summaries, "compare_main"))


def _compare_literal(summaries: Summaries) -> str:
    return comparison_table(summaries, "compare_literal", _THREE, _MAIN_MEASURES)


def _authority_table(summaries: Summaries, name: str) -> str:
    forces = comparison_table(summaries, name, _THREE, ("force peak [N]", "force RMS [N]"),
                               "values", 1.0, 0)
    valve = comparison_table(summaries, name, _THREE, ("valve peak / x_v,max",), "values",
                              1.0, 2)
    rows = forces.splitlines()[:2]
    rows[0] = rows[0] + " valve peak / x_v,max |"
    rows[1] = rows[1] + "---|"
    rows += [f + v.split("|", 2)[2].lstrip("|") for f, v in zip(forces.splitlines()[2:],
                                                              valve.splitlines()[2:])]
    return "\n".join(rows)


def _compare_mixed(summaries: Summaries) -> str:
    return (comparison_table(summaries, "compare_mixed", _THREE, _MIXED_MEASURES) + "\n\n"
            + _authority_table(summaries, "compare_mixed"))


def _wins(summaries: Summaries, name: str, measure: str) -> tuple[list[str], list[str]]:
    """Cases where the LQR group's mean reduction of ``measure`` beats ABCF's, and the others."""
    lqr, abcf = [], []
    for case, rows in summaries[name]["results"]["cases"].items():
        a, b = rows["ABCF"]["reduction"][measure]["mean"], rows["LQR"]["reduction"][measure]["mean"]
        (lqr if b > a else abcf).append(case)
    return lqr, abcf


def _span(values: Sequence[float]) -> str:
    lo, hi = min(values), max(values)
    return f"{percent(lo)} to {percent(hi)} %"


def _centre_bound(summaries: Summaries) -> str:
    bounds = summaries["centre_bound"]["results"]["bounds"]
    rows = ["| centre bound [N] | untuned, every outer centre on the bound: ISE reduction, "
            "outputs min .. max [%] | tuned (main job), seed mean, outputs min .. max [%] | "
            "outputs below 95 %, untuned / tuned |", "|---|---|---|---|"]
    for bound, entry in bounds.items():
        corner = list(entry["corner"].values())
        tuned = [s["mean"] for s in entry["tuned"].values()]
        rows.append(f"| ±{float(bound):g} | {percent(min(corner))} .. {percent(max(corner))} | "
                    f"{percent(min(tuned))} .. {percent(max(tuned))} | "
                    f"{sum(v < 0.95 for v in corner)} / {sum(v < 0.95 for v in tuned)} "
                    f"of {len(corner)} |")
    return "\n".join(rows)


_TERMS = (("ise", "ISE / passive", ".2g"), ("seat_wk", "seat Wk / passive", ".2g"),
          ("travel", "travel RMS / passive", ".2f"), ("tyre", "tyre RMS / passive", ".2f"),
          ("force", "RMS force / A_p P_s", ".3f"))
"""The terms of the Pareto table: name, column label, number format."""


def _pareto(summaries: Summaries) -> str:
    rows = ["| front (seed 0) | points | " + " | ".join(t[1] for t in _TERMS)
            + " | rejected (unstable designs included) |", "|---" * (len(_TERMS) + 3) + "|"]
    paper = []
    for name, road in (("pareto_square", "square road"), ("pareto_iso_c", "ISO C")):
        got = summaries[name]["results"]
        for controller, label in (("abcf", "ABCF"), ("lqr", "LQR")):
            front = got["fronts"][controller]
            cells = [f"{front['terms'][t][0]:{f}} .. {front['terms'][t][1]:{f}}"
                     for t, _, f in _TERMS]
            counts = front["counts"]
            bad = max(counts.get("rejected", 0), counts.get("unstable", 0))
            rows.append(f"| {label}, {road} | {front['points']} | " + " | ".join(cells)
                        + f" | {bad} |")
        paper.append(got["paper"])
    rows.append("| paper's Table 3, square / ISO C | - | " + " | ".join(
        " / ".join(f"{p[t]:{f}}" for p in paper) for t, _, f in _TERMS) + " | - |")
    lines = ["\n".join(rows), ""]
    for name, road in (("pareto_square", "square road"), ("pareto_iso_c", "ISO C road")):
        got = summaries[name]["results"]
        lines.append(f"- {road}: the LQR front dominates {got['dominated']['abcf_by_lqr']} of "
                     f"the {got['fronts']['abcf']['points']} ABCF points; the ABCF front "
                     f"dominates {got['dominated']['lqr_by_abcf']} of the "
                     f"{got['fronts']['lqr']['points']} LQR points.")
    return "\n".join(lines)


def _online(summaries: Summaries) -> str:
    period, sample = (summaries[n]["results"] for n in ("online_period", "online_sample"))
    offline = summaries["main_seeds"]["results"]["outputs"]
    rows = ["| output | offline (main job) | online, previous period's active set | online, "
            "last sample's active set (`--active-set sample`) |", "|---|---|---|---|"]
    for name, label in OUTPUT_LABELS.items():
        rows.append(f"| {label} | " + " | ".join(
            mean_std(r[name]["ise_reduction"]) for r in (offline, period["outputs"],
                                                         sample["outputs"])) + " |")
    moved = [(r["active_centres"], r["active_centres_range"]) for r in (period, sample)]
    rows.append("| centres moved per update, mean (range), of 35 | - | "
                + " | ".join(f"{m['mean']:.1f} ({lo}-{hi})" for m, (lo, hi) in moved) + " |")
    return "\n".join(rows)


_OPTIMISER_NAMES = {"abc": "ABC", "pso": "PSO", "de": "DE", "cmaes": "CMA-ES",
                    "random": "random search"}


def _optimisers(summaries: Summaries) -> str:
    parts = []
    for name, setting in (("optimisers_main", "the main job's setting"),
                          ("optimisers_literal", "the literal setting (`--literal`)")):
        got = summaries[name]["results"]
        rows = [f"{setting[0].upper()}{setting[1:]}, {got['budget']} simulations per run, "
                f"targets 1.05 x ABC's final mean: best seen {got['target']:.4g}, simulated "
                f"together {got['target_together']:.4g}.", "",
                "| optimiser | best seen, mean ± std | simulated together, mean ± std | "
                "together / seen | simulations to the target, best seen (seeds reaching it) | "
                "simulations to the target, together (seeds reaching it) |",
                "|---|---|---|---|---|---|"]
        for key, o in got["optimisers"].items():
            n = len(o["seeds"])
            seen, together = o["simulations_to_target_mean_curve"], \
                o["simulations_to_target_together_mean_curve"]
            rows.append(
                f"| {_OPTIMISER_NAMES.get(key, key)} | {_cost(o['final_best'])} | "
                f"{_cost(o['final_together'])} | {o['together_over_best']:.2f} | "
                f"{seen if seen is not None else 'never'} ({o['seeds_reaching_target']}/{n}) | "
                f"{together if together is not None else 'never'} "
                f"({o['seeds_reaching_target_together']}/{n}) |")
        parts.append("\n".join(rows))
    return "\n\n".join(parts)


def _cost(stats: Mapping[str, float]) -> str:
    return f"{stats['mean']:.5f} ± {stats['std']:.5f}"


def _findings(summaries: Summaries) -> str:
    mixed = summaries["compare_mixed"]["results"]
    lqr_j, abcf_j = _wins(summaries, "compare_mixed", "J")
    lqr_seat, abcf_seat = _wins(summaries, "compare_mixed", "seat Wk")
    cases = mixed["cases"]
    n = len(cases)
    table = comparison_table(summaries, "compare_mixed", ("ABCF", "LQR"),
                              ("J", "seat Wk", "travel 5 RMS"))
    bounds = summaries["centre_bound"]["results"]["bounds"]
    at = {b: list(e["corner"].values()) for b, e in bounds.items()}
    tuned500 = [s["mean"] for s in bounds["500"]["tuned"].values()] if "500" in bounds else []
    sweep = summaries["fig13b_mixed"]["results"]["sweeps"]["fig13b"]
    pressure = {c: max(sweep["contenders"][c]["pressure_peak"]) for c in ("ABCF", "LQR")}
    relief_open = {c: max(sweep["contenders"][c]["relief_open"]) for c in ("ABCF", "LQR")}
    amplitude = max(sweep["values"])
    relief = mixed.get("relief", {})
    seeds = len(cases[CASES[0]]["ABCF"]["seeds"])
    seeds_text = f"{seeds} seed{'s' if seeds != 1 else ''}"
    lines = [
        f"**What it finds.** Both controllers tuned alike: the same ABC, budget and composite "
        f"cost on the mixed road set (square, ISO 8608 class C, bump), {seeds_text}, "
        f"commanded forces within the same ±500 N. Reduction against the passive vehicle "
        f"[%], mean ± std over the seeds, **ABCF / LQR** (J: eq. 20's displacement cost; "
        f"seat Wk: ISO 2631 weighted seat acceleration; travel 5: the seat suspension's RMS "
        f"stroke, negative when it moves more than the passive seat):",
        "", table, "",
        f"- **The LQR has the larger J reduction on {len(lqr_j)} cases of {n}** "
        f"({', '.join(lqr_j) or 'none'}; ABCF on {', '.join(abcf_j) or 'none'}) "
        f"**and the better seat comfort on {len(lqr_seat)} of {n}** "
        f"({', '.join(lqr_seat) or 'none'}; ABCF on {', '.join(abcf_seat) or 'none'}).",
        "- **What the LQR is given**: it feeds back the full state, tyre deflections included "
        "(they need the road height under each wheel), exactly and without delay; each fuzzy "
        "controller sees only its own point's displacement error and rate. The comparison "
        "measures information as much as control laws.",
    ]
    if at:
        lines.append(
            f"- **The paper's \"95 %\" is set by the assumed centre bound, not by the tuning**: "
            f"the main job drives the outer centres to the ±500 N bound, and the untuned "
            f"controller with every outer centre on it reduces the ISE of every output by "
            f"{_span(at.get('500', tuned500))} (tuned: {_span(tuned500) if tuned500 else '-'}). "
            f"At ±250 N the same corner gives {_span(at['250']) if '250' in at else '-'}, at "
            f"±1 000 N {_span(at['1000']) if '1000' in at else '-'}:")
        lines += ["", _centre_bound(summaries), ""]
    lines.append(
        f"- **The relief valve is set by the integrator**: its gain "
        f"({relief.get('relief_gain', float('nan')):.2g} m^3/(s Pa), "
        f"{'on' if relief.get('relief_on', 1) else 'off'}) is the largest RK4 at 1 ms keeps "
        f"stable, about {REAL_RELIEF_GAIN / relief.get('relief_gain', math.nan):.0f} times "
        f"below the {REAL_RELIEF_GAIN:.0e} m^3/(s Pa) of a real cross-port relief "
        f"(docs/model.md). On the square road of Fig. 13b up to {amplitude * 100:g} cm the "
        f"load pressure peaks at {pressure['ABCF']:.2f} P_s (ABCF) and {pressure['LQR']:.2f} "
        f"P_s (LQR), the reliefs open for up to {percent(relief_open['ABCF'], 2)} % and "
        f"{percent(relief_open['LQR'], 2)} % of the run: in a model with one load pressure, "
        f"|P_L| > P_s means a chamber below zero absolute pressure, so every large-amplitude "
        f"point is a simulation of a non-physical actuator.")
    return "\n".join(lines)


RESULTS_BLOCKS: tuple[Block, ...] = (
    Block("main_seeds_table", ("main_seeds",), lambda s: _seeds_table(s, "main_seeds")),
    Block("literal_seeds_table", ("literal_seeds",), lambda s: _seeds_table(s, "literal_seeds")),
    Block("lqr_seeds_table", ("lqr_seeds",), lambda s: _seeds_table(s, "lqr_seeds")),
    Block("compare_main_tables", ("compare_main",), _compare_main),
    Block("compare_literal_table", ("compare_literal",), _compare_literal),
    Block("compare_mixed_tables", ("compare_mixed",), _compare_mixed),
    Block("online_table", ("main_seeds", "online_period", "online_sample"), _online),
    Block("optimisers_table", ("optimisers_main", "optimisers_literal"), _optimisers),
    Block("pareto_table", ("pareto_square", "pareto_iso_c"), _pareto),
    Block("centre_bound_table", ("centre_bound",), _centre_bound),
    Block("readme_findings", ("compare_mixed", "centre_bound", "fig13b_mixed"), _findings),
)
"""The blocks of README.md and docs/results.md."""
