"""The blocks of docs/results.md's Pareto section beyond seed 0 on one road: the fronts over
seeds, on the mixed road set (with the LQR's at a larger budget) and with suspension travel as
a third objective, each rendered from the summaries of ``pareto_seeds``, ``pareto_mixed`` (and
``lqr_mixed_seeds``) and ``pareto3``.

Every term is over the passive vehicle's value (``docs/pareto.md``); a front's range of a term
is shown ``lowest .. highest`` over its points.
"""

from __future__ import annotations

from typing import Any, Mapping, Sequence

from analysis.published.format import Block, Summaries

__all__ = ["PARETO_BLOCKS", "TERMS", "seeds_text", "term_range", "composite_point"]

TERMS = (("ise", "ISE / passive", ".2g"), ("seat_wk", "seat Wk / passive", ".2g"),
         ("travel", "travel RMS / passive", ".2f"), ("tyre", "tyre RMS / passive", ".2f"),
         ("force", "RMS force / A_p P_s", ".3f"))
"""The terms of the fronts' tables: name, column label, number format."""

_FORMAT = {name: f for name, _, f in TERMS}
_LABEL = {"ise": "ISE", "seat_wk": "seat Wk", "travel": "travel", "tyre": "tyre",
          "force": "force", "body_wk": "body Wk"}
_CONTROLLERS = (("abcf", "ABCF"), ("lqr", "LQR"))


def seeds_text(seeds: Sequence[str | int]) -> str:
    """Seeds as the pages write them: ``0-4`` for a run of consecutive seeds, else ``0, 2, 7``.

    Parameters
    ----------
    seeds : sequence of str or int
        The seeds.

    Returns
    -------
    str
        The text.
    """
    values = sorted(int(s) for s in seeds)
    if len(values) > 1 and values == list(range(values[0], values[-1] + 1)):
        return f"{values[0]}-{values[-1]}"
    return ", ".join(str(v) for v in values)


def term_range(low: float, high: float, term: str, joint: str = " .. ") -> str:
    """A range of a term in its table format: ``0.031 .. 0.38``.

    Parameters
    ----------
    low, high : float
        The ends [-].
    term : str
        A name of :data:`TERMS` (its format), or another term (two significant digits).
    joint : str
        Between the ends.

    Returns
    -------
    str
        The text.
    """
    f = _FORMAT.get(term, ".2g")
    return f"{low:{f}}{joint}{high:{f}}"


def _bad(front: Mapping[str, Any]) -> int:
    counts = front["counts"]
    return max(counts.get("rejected", 0), counts.get("unstable", 0))


def _front_table(rows: Sequence[tuple[str, Mapping[str, Any]]], paper: Mapping[str, float],
                 budget: bool = False) -> str:
    head = ("| front (seed 0) | points | " + ("simulations | " if budget else "")
            + " | ".join(t[1] for t in TERMS) + " | rejected (unstable designs included) |")
    lines = [head, "|---" * (len(TERMS) + 3 + budget) + "|"]
    for label, front in rows:
        cells = [term_range(*front["terms"][t], t) for t, _, _ in TERMS]
        sims = f"{front['counts']['simulations']} | " if budget else ""
        lines.append(f"| {label} | {front['points']} | {sims}" + " | ".join(cells)
                     + f" | {_bad(front)} |")
    lines.append("| paper's Table 3 | - | " + ("- | " if budget else "")
                 + " | ".join(f"{paper[t]:{f}}" for t, _, f in TERMS) + " | - |")
    return "\n".join(lines)


def _dominance(got: Mapping[str, Any]) -> str:
    fronts, dominated = got["fronts"], got["dominated"]
    return (f"the LQR front dominates {dominated['abcf_by_lqr']} of the "
            f"{fronts['abcf']['points']} ABCF points; the ABCF front dominates "
            f"{dominated['lqr_by_abcf']} of the {fronts['lqr']['points']} LQR points")


def _span_over_seeds(fronts: Mapping[str, Mapping[str, Any]], term: str, end: int) -> str:
    values = [f["terms"][term][end] for f in fronts.values()]
    return f"{min(values):.3g} .. {max(values):.3g}"


def _over_seeds(summaries: Summaries) -> str:
    got = summaries["pareto_seeds"]["results"]
    rows = ["| fronts (square road) | seeds | points per front | ISE / passive, lowest | "
            "ISE / passive, highest | seat Wk / passive, lowest | seat Wk / passive, highest "
            "| rejected per seed (unstable designs included) |", "|---|---|---|---|---|---|---|---|"]
    for controller, label in _CONTROLLERS:
        fronts = got["seeds"][controller]
        points = [f["points"] for f in fronts.values()]
        bad = [_bad(f) for f in fronts.values()]
        rows.append(f"| {label} | {seeds_text(fronts)} | {min(points)} .. {max(points)} | "
                    + " | ".join(_span_over_seeds(fronts, t, end) for t in ("ise", "seat_wk")
                                 for end in (0, 1))
                    + f" | {min(bad)} .. {max(bad)} |")
    d = got["dominated"]
    lqr_seeds = _seeds_words(got["seeds"]["lqr"])
    abcf_seeds = _seeds_words(got["seeds"]["abcf"])
    if d["abcf_by_every_lqr"] == d["abcf_points"]:
        verdict = (f"**Every point of every ABCF front ({d['abcf_points']} points, {abcf_seeds}) "
                   f"is dominated by the front of every LQR seed** ({lqr_seeds})")
    else:
        verdict = (f"**{d['abcf_by_every_lqr']} of the {d['abcf_points']} points of the ABCF "
                   f"fronts ({abcf_seeds}) are dominated by the front of every LQR seed** "
                   f"({lqr_seeds})")
    reverse = ("no point of any LQR front is dominated by an ABCF front"
               if d["lqr_by_any_abcf"] == 0 else
               f"{d['lqr_by_any_abcf']} of the {d['lqr_points']} LQR points are dominated by "
               f"the front of some ABCF seed")
    columns = ("Each cell is the range over the seeds of a front's lowest or highest value "
               "(three significant digits).")
    return ("\n".join(rows) + f"\n\n{columns} {verdict}; {reverse}."
            + _walls(summaries["pareto_seeds"], "per seed"))


def _seeds_words(seeds: Sequence[str | int]) -> str:
    return f"seed{'s' if len(seeds) != 1 else ''} {seeds_text(seeds)}"


def _walls(summary: Mapping[str, Any], what: str) -> str:
    """A sentence of the fronts' wall times [s], or nothing when the summary has none."""
    walls = summary.get("machine", {}).get("wall_time_s") or {}
    labels = {"abcf": "ABCF", "lqr": "LQR", "lqr_long": "LQR at the larger budget"}
    parts = []
    for key, value in walls.items():
        values = list(value.values()) if isinstance(value, Mapping) else [value]
        values = [v for v in values if isinstance(v, (int, float))]
        if values:
            lo, hi = min(values), max(values)
            parts.append(f"{labels.get(key, key)} {lo:.0f}" + (f" to {hi:.0f}" if f"{lo:.0f}"
                                                                 != f"{hi:.0f}" else "") + " s")
    return f"\n\nWall time {what} (machine-dependent): {', '.join(parts)}." if parts else ""


def composite_point(summary: Mapping[str, Any], objectives: Sequence[str]
                    ) -> list[float] | None:
    """The mean over the seeds of a composite-cost tuning's final terms.

    Parameters
    ----------
    summary : mapping
        The ``results`` of a ``cost_seeds_run`` or ``seeds_run`` summary whose
        seeds recorded ``final_cost_terms``.
    objectives : sequence of str
        The terms wanted, in order.

    Returns
    -------
    list of float or None
        The mean of each term over the seeds [-]; None when a seed lacks them.
    """
    terms = [entry["stats"].get("final_cost_terms") for entry in summary["per_seed"].values()]
    if not terms or any(t is None or any(o not in t for o in objectives) for t in terms):
        return None
    return [sum(t[o] for t in terms) / len(terms) for o in objectives]


def _dominating(points: Sequence[Sequence[float]], target: Sequence[float]) -> int:
    return sum(all(p <= t for p, t in zip(point, target))
               and any(p < t for p, t in zip(point, target)) for point in points)


def _mixed(summaries: Summaries) -> str:
    got = summaries["pareto_mixed"]["results"]
    budgets = got["budgets"]
    ratio = budgets["lqr_long"] / budgets["lqr"]
    long_label = f"LQR, {ratio:g} x the budget"
    table = _front_table((("ABCF", got["fronts"]["abcf"]), ("LQR", got["fronts"]["lqr"]),
                          (long_label, got["long"])), got["paper"], budget=True)
    paper = got["paper"]
    seat = ("worse than passive" if paper["seat_wk"] > 1.0 else "better than passive")
    lines = [table, "",
             f"- On the set ({', '.join(got['fronts']['abcf']['roads'])}; each term averaged "
             f"over the roads), at the same budget, {_dominance(got)}.",
             f"- The paper's Table 3 scores ISE {paper['ise']:.3g} and seat Wk "
             f"{paper['seat_wk']:.3g} of passive on this set: {seat} in seat comfort averaged "
             f"over the roads."]
    objectives = got["fronts"]["lqr"]["objectives"]
    tuned = summaries["lqr_mixed_seeds"]["results"]
    point = composite_point(tuned, objectives)
    if point is not None:
        by = _dominating(got["lqr_points"]["lqr"], point)
        beats = sum(all(t <= p for t, p in zip(point, q)) and any(t < p for t, p in zip(point, q))
                    for q in got["lqr_points"]["lqr"])
        where = (f"no point of the LQR front at {budgets['lqr']} simulations dominates it, and "
                 f"it dominates {beats} of that front's {len(got['lqr_points']['lqr'])} points"
                 if by == 0 else
                 f"{by} of the LQR front's {len(got['lqr_points']['lqr'])} points dominate it")
        values = ", ".join(f"{_LABEL.get(o, o)} {v:.2g}" for o, v in zip(objectives, point))
        verdict = ("**At this budget the LQR front is not converged**: "
                   if by == 0 and beats else "")
        lines.append(f"- {verdict}the LQR tuned by ABC by the composite cost on the same set "
                     f"(`lqr_mixed_seeds`, mean of its {len(tuned['per_seed'])} seeds' final "
                     f"terms: {values}): {where}.")
    long, d = got["long"], got["long_dominates"]
    lines.append(
        f"- With {ratio:g} times the budget (`--budget {budgets['lqr_long']}`) the LQR front "
        f"reaches ISE {term_range(*long['terms']['ise'], 'ise', ' to ')} and seat Wk "
        f"{term_range(*long['terms']['seat_wk'], 'seat_wk', ' to ')}; it dominates "
        f"{d['lqr']} of the {got['fronts']['lqr']['points']} points of the front at "
        f"{budgets['lqr']} simulations, which dominates {d['long_by_lqr']} of its "
        f"{long['points']}.")
    return "\n".join(lines) + _walls(summaries["pareto_mixed"], "per front")


def _three(summaries: Summaries) -> str:
    got = summaries["pareto3"]["results"]
    fronts = got["fronts"]
    objectives = fronts["abcf"]["objectives"]
    table = _front_table((("ABCF, square road", fronts["abcf"]),
                          ("LQR, square road", fronts["lqr"])), got["paper"])
    travel = {c: fronts[c]["terms"]["travel"] for c, _ in _CONTROLLERS}
    below = [label for c, label in _CONTROLLERS if travel[c][0] < 1.0]
    reach = ("both fronts reach below passive travel" if len(below) == 2 else
             f"only the {below[0]} front reaches below passive travel" if below else
             "neither front reaches below passive travel")
    lines = [table, "",
             f"- Objectives {', '.join(f'`{o}`' for o in objectives)}: {reach} (travel "
             f"{term_range(*travel['abcf'], 'travel', ' to ')} of passive for ABCF, "
             f"{term_range(*travel['lqr'], 'travel', ' to ')} for the LQR)."]
    free = got["undominated_abcf"]
    spans = ", ".join(f"{_LABEL.get(o, o)} {term_range(*r, o, ' to ')}"
                      for o, r in free["ranges"].items() if r is not None)
    lines.append(f"- {free['points']} of the {fronts['abcf']['points']} ABCF points are "
                 f"dominated by no LQR point" + (f" (they span {spans} of passive)"
                                                 if free["points"] else "")
                 + f"; the ABCF front dominates {got['dominated']['lqr_by_abcf']} of the "
                 f"{fronts['lqr']['points']} LQR points.")
    inside = got["within_passive_travel"]
    shown = [o for o in objectives if o != "travel"]
    counts = (f"travel <= 1: {inside['abcf']['points']} ABCF and {inside['lqr']['points']} LQR "
              f"points")
    if all(inside[c]["points"] for c, _ in _CONTROLLERS):
        best = ", ".join(f"the best {_LABEL.get(o, o)} {inside['abcf']['best'][o]:.2g} for ABCF "
                         f"and {inside['lqr']['best'][o]:.2g} for the LQR" for o in shown)
    else:
        best = "; ".join(
            f"no {label} point" if not inside[c]["points"] else
            f"the {label}'s best " + ", ".join(f"{_LABEL.get(o, o)} {inside[c]['best'][o]:.2g}"
                                               for o in shown)
            for c, label in _CONTROLLERS)
    lines.append(f"- Within the passive vehicle's travel ({counts}): {best}.")
    paper = got["dominate_paper"]
    both = ("**both fronts dominate it**" if paper["abcf"] and paper["lqr"] else
            "only the ABCF front dominates it" if paper["abcf"] else
            "only the LQR front dominates it" if paper["lqr"] else "neither front dominates it")
    lines.append(f"- The paper's Table 3 point: {paper['abcf']} ABCF and {paper['lqr']} LQR "
                 f"points dominate it in all {len(objectives)} objectives; {both}.")
    return "\n".join(lines) + _walls(summaries["pareto3"], "per front")


PARETO_BLOCKS: tuple[Block, ...] = (
    Block("pareto_over_seeds", ("pareto_seeds",), _over_seeds),
    Block("pareto_mixed_set", ("pareto_mixed", "lqr_mixed_seeds"), _mixed),
    Block("pareto_three_objectives", ("pareto3",), _three),
)
"""The blocks of docs/results.md's Pareto section over seeds, on the mixed road set and with
travel as a third objective."""
