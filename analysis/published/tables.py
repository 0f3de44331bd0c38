"""The Markdown blocks the pages quote, rendered from the experiments' summaries.

Each block of :data:`BLOCKS` names the experiments it reads and renders a
Markdown table (or a few sentences whose numbers come from the summaries),
ending with a line that says which command made the numbers, at which commit
and on which date. Fractions are shown as percentages with one decimal, or
rounded to whole percent in the wide comparison tables, as the pages always
showed them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Mapping, Sequence

__all__ = ["Block", "BLOCKS", "find_block", "percent", "mean_std", "min_max", "provenance",
           "OUTPUT_LABELS", "CASES", "REAL_RELIEF_GAIN"]

Summaries = Mapping[str, Mapping[str, Any]]

OUTPUT_LABELS = {"z_s1": "z_s1", "z_s2": "z_s2", "z_s3": "z_s3", "z_s4": "z_s4",
                 "z_us5": "seat z_us5", "z_c": "centre z_c", "pitch": "pitch", "roll": "roll"}
"""Column label of each evaluated output."""

REAL_RELIEF_GAIN = 3e-10
"""Flow gain of a real cross-port relief valve [m^3/(s Pa)] (docs/model.md, "Physical limits")."""

CASES = ("square", "bump", "iso_c", "roll_torque", "pitch_torque")
"""The comparison cases, in the order of the tables."""


@dataclass(frozen=True)
class Block:
    """A rendered block of a page.

    Attributes
    ----------
    name : str
        Its name in the page's markers (``<!-- published: NAME -->``).
    needs : tuple of str
        The experiments whose summaries it reads.
    render : callable
        ``render(summaries) -> str``: the Markdown, without the provenance line.
    """

    name: str
    needs: tuple[str, ...]
    render: Callable[[Summaries], str]


def percent(x: float, digits: int = 1) -> str:
    """A fraction as a percentage: ``0.9731`` -> ``"97.3"``.

    Parameters
    ----------
    x : float
        The fraction [-].
    digits : int
        Decimals shown.

    Returns
    -------
    str
        The percentage, ``"-"`` for a missing or non-finite value; a value that
        rounds to zero is shown without a sign.
    """
    if x is None or not math.isfinite(x):
        return "-"
    text = f"{100.0 * x:.{digits}f}"
    return text[1:] if text.startswith("-") and float(text) == 0.0 else text


def mean_std(stats: Mapping[str, float], digits: int = 1, scale: float = 100.0) -> str:
    """``"mean ± std"`` of a statistics dict, as percentages by default.

    Parameters
    ----------
    stats : mapping
        With ``mean`` and ``std``.
    digits : int
        Decimals shown.
    scale : float
        100 for fractions shown as %, 1 for values shown in their unit.

    Returns
    -------
    str
        For example ``"97.3 ± 0.0"``.
    """
    if scale == 100.0:
        return f"{percent(stats['mean'], digits)} ± {percent(stats['std'], digits)}"
    return f"{stats['mean']:.{digits}f} ± {stats['std']:.{digits}f}"


def min_max(stats: Mapping[str, float], digits: int = 1) -> str:
    """``"min .. max"`` of a statistics dict of fractions, as percentages.

    Parameters
    ----------
    stats : mapping
        With ``min`` and ``max``.
    digits : int
        Decimals shown.

    Returns
    -------
    str
        For example ``"97.2 .. 97.3"``.
    """
    return f"{percent(stats['min'], digits)} .. {percent(stats['max'], digits)}"


def provenance(summaries: Summaries, names: Sequence[str]) -> str:
    """The line under a block: which commands made its numbers, where and when.

    Parameters
    ----------
    summaries : mapping
        Summary by experiment name.
    names : sequence of str
        The experiments the block read.

    Returns
    -------
    str
        One Markdown line.
    """
    parts = []
    for name in names:
        s = summaries[name]
        quick = " (--quick)" if s.get("quick") else ""
        parts.append(f"`docs/data/{name}.json`{quick}: "
                     + "; ".join(f"`{c}`" for c in s["commands"]))
    first = summaries[names[0]]
    return (f"<sub>Rendered by `python -m analysis.published` from {'; '.join(parts)} "
            f"(commit {first['commit']}, {first['date']}).</sub>")


def _seeds_table(summaries: Summaries, name: str) -> str:
    outputs = summaries[name]["results"]["outputs"]
    head = "| measure | " + " | ".join(OUTPUT_LABELS[o] for o in outputs) + " |"
    rows = [head, "|---" * (len(outputs) + 1) + "|"]
    for label, key, show in (("ISE reduction, mean ± std [%]", "ise_reduction", mean_std),
                             ("ISE reduction, min .. max [%]", "ise_reduction", min_max),
                             ("peak reduction, mean ± std [%]", "peak_reduction", mean_std)):
        rows.append(f"| {label} | " + " | ".join(show(o[key]) for o in outputs.values()) + " |")
    return "\n".join(rows)


def _cell(entry: Mapping[str, Any] | None, label: str, part: str = "reduction",
          scale: float = 100.0, digits: int = 0) -> str:
    if entry is None or label not in entry[part]:
        return "-"
    value = entry[part][label]
    if isinstance(value, Mapping):
        return mean_std(value, digits, scale)
    return percent(value, digits) if scale == 100.0 else f"{value:.{digits}f}"


def _comparison_table(summaries: Summaries, name: str, contenders: Sequence[str],
                      measures: Sequence[str], part: str = "reduction", scale: float = 100.0,
                      digits: int = 0) -> str:
    cases = summaries[name]["results"]["cases"]
    rows = ["| case | " + " | ".join(measures) + " |", "|---" * (len(measures) + 1) + "|"]
    for case in CASES:
        if case not in cases:
            continue
        cells = [" / ".join(_cell(cases[case].get(c), m, part, scale, digits)
                            for c in contenders) for m in measures]
        rows.append(f"| {case} | " + " | ".join(cells) + " |")
    return "\n".join(rows)


_MAIN_MEASURES = ("J", "z_s1 peak", "roll peak", "body Wk", "seat Wk", "travel 1 peak",
                  "tyre 1 RMS")
_MIXED_MEASURES = ("J", "z_s1 peak", "roll peak", "body Wk", "seat Wk", "travel 1 RMS",
                   "travel 5 RMS", "tyre 1 RMS")
_THREE = ("ABCF", "LQR", "LQR-Bryson")


def _compare_main(summaries: Summaries) -> str:
    return (_comparison_table(summaries, "compare_main", _THREE, _MAIN_MEASURES) + "\n\n"
            + _authority_table(summaries, "compare_main"))


def _compare_literal(summaries: Summaries) -> str:
    return _comparison_table(summaries, "compare_literal", _THREE, _MAIN_MEASURES)


def _authority_table(summaries: Summaries, name: str) -> str:
    forces = _comparison_table(summaries, name, _THREE, ("force peak [N]", "force RMS [N]"),
                               "values", 1.0, 0)
    valve = _comparison_table(summaries, name, _THREE, ("valve peak / x_v,max",), "values",
                              1.0, 2)
    rows = forces.splitlines()[:2]
    rows[0] = rows[0] + " valve peak / x_v,max |"
    rows[1] = rows[1] + "---|"
    rows += [f + v.split("|", 2)[2].lstrip("|") for f, v in zip(forces.splitlines()[2:],
                                                              valve.splitlines()[2:])]
    return "\n".join(rows)


def _compare_mixed(summaries: Summaries) -> str:
    return (_comparison_table(summaries, "compare_mixed", _THREE, _MIXED_MEASURES) + "\n\n"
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
            + " | rejected or unstable |", "|---" * (len(_TERMS) + 3) + "|"]
    paper = []
    for name, road in (("pareto_square", "square road"), ("pareto_iso_c", "ISO C")):
        got = summaries[name]["results"]
        for controller, label in (("abcf", "ABCF"), ("lqr", "LQR")):
            front = got["fronts"][controller]
            cells = [f"{front['terms'][t][0]:{f}} .. {front['terms'][t][1]:{f}}"
                     for t, _, f in _TERMS]
            counts = front["counts"]
            bad = counts.get("rejected", 0) + counts.get("unstable", 0)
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
    table = _comparison_table(summaries, "compare_mixed", ("ABCF", "LQR"),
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
        f"[%], mean ± std over the seeds, **ABCF / LQR**:",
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


BLOCKS: tuple[Block, ...] = (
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
"""Every block a page may quote."""


def find_block(name: str) -> Block:
    """The block called ``name``.

    Parameters
    ----------
    name : str
        A name of :data:`BLOCKS`.

    Returns
    -------
    Block
        It.

    Raises
    ------
    ValueError
        For an unknown name.
    """
    for block in BLOCKS:
        if block.name == name:
            return block
    raise ValueError(f"unknown block {name!r}; the blocks are "
                     f"{', '.join(b.name for b in BLOCKS)}")
