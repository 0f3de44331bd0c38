"""The blocks of docs/results.md's other readings (seed 0) and of its composite-cost and
comfort-first ABCF sections, each rendered from the summaries of ``readings_seed0``, the
seeds runs and the comparisons ``compare_main``, ``compare_mixed_vs_lqr`` and
``compare_comfort``.

A table of a comparison shows in each cell one mean ± std over the seeds per contender,
the contenders read from two comparisons (a comparison over seeds folders holds one ABCF
and one tuned LQR group): :func:`columns_table`.
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

from analysis.published.experiments import READINGS
from analysis.published.format import (CASES, OUTPUT_LABELS, Block, Summaries, cell, mean_std,
                                       percent)

__all__ = ["READINGS_BLOCKS", "Column", "columns_table", "training_terms", "READING_NOTES"]

Column = tuple[str, str, bool]
"""A contender of a table: (comparison experiment, contender, shown in bold)."""

READING_NOTES: dict[str, str] = {"main": "main job (Table 3 structure)",
                                 "literal": "`--literal` (lockstep, batch)",
                                 "literal_joint": "`--literal --mode joint` (one colony, "
                                                  "D = 35)"}
"""Row label of a reading where its options alone do not say what it is."""

_CORNERS = ("z_s1", "z_s2", "z_s3", "z_s4")
_DISPLACEMENTS = ("z_s1", "z_s2", "z_s3", "z_s4", "z_us5", "z_c")
_COMPOSITE_MEASURES = ("J", "z_s1 peak", "roll peak", "body Wk", "seat Wk", "travel 1 RMS",
                       "travel 5 RMS", "tyre 1 RMS")
_COMFORT_MEASURES = ("J", "body Wk", "seat Wk", "travel 1 RMS", "travel 5 RMS", "tyre 1 RMS")
_TERMS = (("ise", "ISE"), ("seat_wk", "seat Wk"), ("travel", "travel"), ("tyre", "tyre"))
"""The composite cost's terms the training-set sentences quote: key, label."""

_PAPER = ("compare_main", "ABCF", False)
_COMPOSITE = ("compare_mixed_vs_lqr", "ABCF", True)
_TUNED_LQR = ("compare_main", "LQR", False)
_COMPOSITE_PLAIN = ("compare_mixed_vs_lqr", "ABCF", False)
_COMFORT = ("compare_comfort", "ABCF", True)
_COMPOSITE_LQR = ("compare_comfort", "LQR", False)


def _label(folder: str, words: Sequence[str]) -> str:
    return READING_NOTES.get(folder, f"`{' '.join(words)}`")


def _count(n: int) -> str:
    return f"{n:,}".replace(",", " ")


def _wall(value: Any) -> float | None:
    """A run's wall time [s]: the number, or the ``total`` of a run's timings."""
    if isinstance(value, Mapping):
        value = value.get("total")
    return float(value) if isinstance(value, (int, float)) else None


def _seconds(value: Any) -> str:
    wall = _wall(value)
    return f"{wall:.2f}" if wall is not None else "-"


def _readings_table(summaries: Summaries) -> str:
    got = summaries["readings_seed0"]
    runs = got["results"]["runs"]
    wall = got.get("machine", {}).get("wall_time_s", {})
    rows = ["| run | simulations | wall time [s] (machine-dependent) | "
            + " | ".join(OUTPUT_LABELS.values()) + " |", "|---" * (len(OUTPUT_LABELS) + 3) + "|"]
    for folder, words in READINGS:
        if folder not in runs:
            continue
        run = runs[folder]
        sims = run["stats"].get("closed_loop_simulations")
        rows.append(f"| {_label(folder, words)} | {_count(sims) if sims is not None else '-'} | "
                    f"{_seconds(wall.get(folder))} | "
                    + " | ".join(percent(run["outputs"][o]["ise_reduction"])
                                 for o in OUTPUT_LABELS) + " |")
    return "\n".join(rows)


def _ise(run: Mapping[str, Any], output: str) -> float:
    return run["outputs"][output]["ise_reduction"]


def _mean_ise(run: Mapping[str, Any], outputs: Sequence[str]) -> float:
    return sum(_ise(run, o) for o in outputs) / len(outputs)


def _than(a: float, b: float) -> str:
    return "better than" if a > b else "worse than" if a < b else "equal to"


def _roll(run: Mapping[str, Any]) -> str:
    r = _ise(run, "roll")
    if r < 0:
        return f"its roll ISE is {1.0 - r:.1f} times passive's"
    return f"it reduces the roll ISE by {percent(r)} %"


def _readings_notes(summaries: Summaries) -> str:
    runs = summaries["readings_seed0"]["results"]["runs"]
    lines = []
    if "main" in runs and "limits_off" in runs:
        main, off = runs["main"], runs["limits_off"]
        moved = max(abs(_ise(main, o) - _ise(off, o)) for o in main["outputs"])
        pressure = main["stats"].get("final_pressure_ratio")
        lines.append(
            f"- With the limits off (relief valve, end stops, tyre lift-off) the main job's ISE "
            f"reductions move by at most {100.0 * moved:.2f} points"
            + (f"; with them on, its final run's load pressure peaks at {pressure:.2f} `P_s`"
               if pressure is not None else "") + ".")
    literal = {f: runs[f] for f, _ in READINGS if f.startswith("literal") and f in runs}
    if "literal" in literal:
        base = literal["literal"]
        corners = {f: _mean_ise(r, _CORNERS) for f, r in literal.items()}
        best = max(corners, key=corners.get)
        parts = [f"of the literal runs, `{' '.join(dict(READINGS)[best])}` has the best mean ISE "
                 f"reduction of the four corners ({percent(corners[best])} %)"]
        if "literal_cooperative" in literal:
            coop = literal["literal_cooperative"]
            ratio = (coop["stats"]["closed_loop_simulations"]
                     / base["stats"]["closed_loop_simulations"])
            parts.append(f"cooperative tuning costs {ratio:.0f} times the simulations of the "
                         f"lockstep run, and {_roll(coop)}")
        for folder, what in (("literal_joint", "one colony over all 35 centres (`--mode joint`)"),
                             ("literal_sequential", "the sequential (original) update")):
            if folder in literal:
                parts.append(f"{what} is {_than(corners[folder], corners['literal'])} the "
                             f"lockstep batch run on the corners' mean "
                             f"({percent(corners[folder])} against "
                             f"{percent(corners['literal'])} %)")
        lines.append("- " + "; ".join(parts)[0].upper() + "; ".join(parts)[1:]
                     + ". The sequential update evaluates one candidate at a time and cannot "
                     "use a second core.")
        if "literal_raw" in literal:
            raw = literal["literal_raw"]
            cells = ", ".join(f"{OUTPUT_LABELS[o]} {percent(_ise(raw, o))} against "
                              f"{percent(_ise(base, o))} %" for o in ("z_s1", "z_s2", "z_us5"))
            better = [o for o in ("z_s1", "z_s2", "z_us5") if _ise(raw, o) > _ise(base, o)]
            lines.append(
                f"- `--objective raw` (eq. 14 unscaled: the fitness `1/(1+f)` is close to 1 for "
                f"every source, so the onlooker choice is practically uniform) against the "
                f"normalised objective on the front corners and the seat: {cells}; better on "
                f"{', '.join(OUTPUT_LABELS[o] for o in better) or 'none of them'}.")
        if "literal_valve" in literal:
            valve = literal["literal_valve"]
            stats = valve["stats"]
            shown = [_ise(valve, o) for o in _DISPLACEMENTS]
            pressure = stats.get("final_pressure_ratio")
            lines.append(
                f"- `--actuator valve` (the controller output times 1e-5 m/N is the valve "
                f"opening): with the relief valve the runs are kept "
                f"({stats.get('rejected', 0)} of "
                f"{_count(stats.get('closed_loop_simulations', 0))} simulations rejected, "
                f"{_count(stats.get('overpressure', 0))} with the load pressure above `P_s`)"
                + (f"; the final run's load pressure peaks at {pressure:.2f} `P_s`"
                   if pressure is not None else "")
                + f"; the centres ABC finds reduce the displacement ISE by {percent(min(shown))} "
                f"to {percent(max(shown))} % while {_roll(valve)}"
                + ("; these numbers lean on the relief valve." if stats.get("overpressure")
                   else "."))
    return "\n".join(lines)


def columns_table(summaries: Summaries, columns: Sequence[Column], measures: Sequence[str],
                  part: str = "reduction", scale: float = 100.0, digits: int = 0) -> str:
    """A table of comparisons: a row per case, one ``A / B / C`` cell per measure.

    Parameters
    ----------
    summaries : mapping
        Summary by experiment name.
    columns : sequence of Column
        The contenders of each cell, in order: (comparison, contender, bold).
    measures : sequence of str
        The measures (labels of a comparison summary's ``reduction`` or ``values``).
    part, scale, digits
        As for :func:`analysis.published.format.cell`.

    Returns
    -------
    str
        The Markdown table, over the cases every comparison has.
    """
    cases = [c for c in CASES
             if all(c in summaries[name]["results"]["cases"] for name, _, _ in columns)]
    rows = ["| case | " + " | ".join(measures) + " |", "|---" * (len(measures) + 1) + "|"]
    for case in cases:
        cells = []
        for measure in measures:
            texts = []
            for name, contender, bold in columns:
                text = cell(summaries[name]["results"]["cases"][case].get(contender), measure,
                            part, scale, digits)
                texts.append(f"**{text}**" if bold and text != "-" else text)
            cells.append(" / ".join(texts))
        rows.append(f"| {case} | " + " | ".join(cells) + " |")
    return "\n".join(rows)


def training_terms(summary: Mapping[str, Any]) -> dict[str, dict[str, float]]:
    """Mean and sample std over the seeds of each final cost term of a seeds summary.

    Parameters
    ----------
    summary : mapping
        The summary of a seeds run with a composite cost (``per_seed`` with
        ``stats["final_cost_terms"]``, each term over the passive vehicle's).

    Returns
    -------
    dict
        Term -> ``{"mean", "std"}`` [-] (std 0 for one seed); empty when the
        runs have no terms.
    """
    per_seed = [s["stats"].get("final_cost_terms") for s in
                summary["results"]["per_seed"].values()]
    per_seed = [t for t in per_seed if t]
    if not per_seed:
        return {}
    out = {}
    for term in per_seed[0]:
        values = [t[term] for t in per_seed]
        mean = sum(values) / len(values)
        std = (math.sqrt(sum((v - mean) ** 2 for v in values) / (len(values) - 1))
               if len(values) > 1 else 0.0)
        out[term] = {"mean": mean, "std": std}
    return out


def _terms_text(terms: Mapping[str, Mapping[str, float]], keys: Sequence[tuple[str, str]]
                ) -> str:
    return ", ".join(f"{label} {mean_std(terms[k], 3, 1.0)}" for k, label in keys if k in terms)


def _seeds_count(summary: Mapping[str, Any]) -> str:
    n = len(summary["results"]["seeds"])
    return f"{n} seed{'s' if n != 1 else ''}"


def _mean(summaries: Summaries, column: Column, case: str, measure: str,
          part: str = "reduction") -> float:
    name, contender, _ = column
    value = summaries[name]["results"]["cases"][case][contender][part][measure]
    return value["mean"] if isinstance(value, Mapping) else value


def _shared_cases(summaries: Summaries, names: Sequence[str]) -> list[str]:
    return [c for c in CASES if all(c in summaries[n]["results"]["cases"] for n in names)]


def _composite_tables(summaries: Summaries) -> str:
    seeds = summaries["abc_mixed_seeds"]
    per_seed = seeds["results"]["per_seed"].values()
    sims = sorted({s["stats"].get("closed_loop_simulations") for s in per_seed} - {None})
    evals = sorted({s["stats"].get("abc_evaluations") for s in per_seed} - {None})
    wall = [w for w in map(_wall, seeds.get("machine", {}).get("wall_time_s", {}).values())
            if w is not None]
    head = (f"Simulations per seed: {' to '.join(_count(n) for n in sims)} "
            f"({' to '.join(_count(n) for n in evals)} candidates, each on every road of the "
            f"set)" + (f"; {min(wall):.0f} to {max(wall):.0f} s per seed (wall time, "
                       f"machine-dependent)" if wall else "")
            + f". Reduction against passive [%], mean ± std over {_seeds_count(seeds)}, "
            f"**paper-cost ABCF / composite ABCF (bold) / tuned LQR** (`travel 5` is the "
            f"seat's suspension, `travel 1` the front-left corner's):")
    columns = (_PAPER, _COMPOSITE, _TUNED_LQR)
    force = columns_table(summaries, [(n, c, False) for n, c, _ in columns], ("force RMS [N]",),
                          "values", 1.0, 0)
    force = force.replace("| force RMS [N] |", "| force RMS (all 5) [N], paper-cost ABCF / "
                                                "composite ABCF / tuned LQR |", 1)
    return "\n\n".join([head, columns_table(summaries, columns, _COMPOSITE_MEASURES), force])


def _composite_training(summaries: Summaries) -> str:
    terms = training_terms(summaries["abc_mixed_seeds"])
    paper = summaries["abc_comfort_seeds"]["results"].get("table3_cost_terms") or {}
    text = (f"Over the training set the composite ABCF scores (terms over passive, mean ± std "
            f"over {_seeds_count(summaries['abc_mixed_seeds'])}) {_terms_text(terms, _TERMS)}")
    if paper:
        text += ("; the paper's Table 3 centres on the same set "
                 + ", ".join(f"{label} {paper[k]:.3f}" for k, label in _TERMS if k in paper))
    return text + "."


def _points(values: Sequence[float]) -> str:
    lo, hi = min(values), max(values)
    return (f"{100.0 * lo:.0f}" if round(100 * lo) == round(100 * hi)
            else f"{100.0 * lo:.0f} to {100.0 * hi:.0f}")


def _change(values: Sequence[float], noun: str) -> str:
    """How a measure moved over the cases: ``"gives up 1 to 3 points of J"``."""
    if max(values) <= 0:
        return f"gives up {_points([-v for v in values])} points of {noun}"
    if min(values) >= 0:
        return f"gains {_points(values)} points of {noun}"
    return f"changes {noun} by {_points(values)} points"


def _pairs(summaries: Summaries, cases: Sequence[str], a: Column, b: Column, measure: str,
           part: str = "reduction", unit: str = "%") -> str:
    """``"case A against B unit"`` for each case: the means of two contenders."""
    def show(column: Column, case: str) -> str:
        value = _mean(summaries, column, case, measure, part)
        return percent(value, 0) if part == "reduction" else f"{value:.0f}"

    return ", ".join(f"{case} {show(a, case)} against {show(b, case)} {unit}" for case in cases)


def _composite_reading(summaries: Summaries) -> str:
    cases = _shared_cases(summaries, ("compare_main", "compare_mixed_vs_lqr"))
    paper, comp, lqr = _PAPER, _COMPOSITE, _TUNED_LQR

    def diff(measure: str, part: str = "reduction") -> dict[str, float]:
        return {c: _mean(summaries, comp, c, measure, part)
                - _mean(summaries, paper, c, measure, part) for c in cases}

    seat_travel = diff("travel 5 RMS")
    corner = diff("travel 1 RMS")
    seat = diff("seat Wk")
    j = diff("J")
    tyre = diff("tyre 1 RMS")
    force = diff("force RMS [N]", "values")
    less_travel = [c for c in cases if seat_travel[c] > 0]
    better_seat = [c for c in cases if seat[c] > 0]
    worse_seat = [c for c in cases if seat[c] < 0]
    less_force = [c for c in cases if force[c] < 0]

    def ahead(column: Column) -> list[str]:
        return [c for c in cases if _mean(summaries, column, c, "J")
                > _mean(summaries, lqr, c, "J")]

    def spread(column: Column, measure: str) -> float:
        name, contender, _ = column
        return max(summaries[name]["results"]["cases"][c][contender]["reduction"][measure]["std"]
                   for c in cases)

    comp_ahead, paper_ahead = ahead(comp), ahead(paper)
    lines = [
        f"- **Seat travel** (`travel 5 RMS`, composite against paper-cost): "
        f"{_pairs(summaries, cases, comp, paper, 'travel 5 RMS')}; less seat stroke on "
        f"{len(less_travel)} of {len(cases)} cases ({', '.join(less_travel) or 'none'}). "
        f"Corner travel (`travel 1 RMS`) moves by at most "
        f"{100.0 * max(abs(v) for v in corner.values()):.0f} points.",
        f"- **Seat comfort** (seat Wk): better on {', '.join(better_seat) or 'no case'}, worse "
        f"on {', '.join(worse_seat) or 'no case'} "
        f"({_pairs(summaries, cases, comp, paper, 'seat Wk')}).",
        f"- **Displacement**: against the paper-cost ABCF the composite one "
        f"{_change(list(j.values()), 'J')}; it is ahead of the tuned LQR "
        f"on {', '.join(comp_ahead) or 'no case'}, "
        + ("as the paper-cost ABCF is." if comp_ahead == paper_ahead else
           f"the paper-cost ABCF on {', '.join(paper_ahead) or 'no case'}."),
        f"- **Force and spread**: less RMS force than the paper-cost ABCF on {len(less_force)} of "
        f"{len(cases)} cases "
        f"({_pairs(summaries, cases, comp, paper, 'force RMS [N]', 'values', 'N')}); "
        f"the largest std over seeds of the seat travel reduction is "
        f"{percent(spread(comp, 'travel 5 RMS'), 0)} points (paper-cost "
        f"{percent(spread(paper, 'travel 5 RMS'), 0)}).",
        f"- **Tyre load** (`tyre 1 RMS`): moves by at most "
        f"{100.0 * max(abs(v) for v in tyre.values()):.0f} points.",
    ]
    return "\n".join(lines)


def _comfort_tables(summaries: Summaries) -> str:
    seeds = _seeds_count(summaries["abc_comfort_seeds"]) if "abc_comfort_seeds" in summaries \
        else "the seeds"
    head = (f"Reduction against passive [%], mean ± std over {seeds}, **composite ABCF of above "
            f"/ comfort-first ABCF (bold) / composite tuned LQR**:")
    return head + "\n\n" + columns_table(summaries, (_COMPOSITE_PLAIN, _COMFORT, _COMPOSITE_LQR),
                                         _COMFORT_MEASURES)


def _comfort_reading(summaries: Summaries) -> str:
    cases = _shared_cases(summaries, ("compare_mixed_vs_lqr", "compare_comfort"))
    comfort = training_terms(summaries["abc_comfort_seeds"])
    composite = training_terms(summaries["abc_mixed_seeds"])
    lqr = training_terms(summaries["lqr_mixed_seeds"])
    seat = {c: _mean(summaries, _COMFORT, c, "seat Wk")
            - _mean(summaries, _COMPOSITE_PLAIN, c, "seat Wk") for c in cases}
    j = {c: _mean(summaries, _COMFORT, c, "J") - _mean(summaries, _COMPOSITE_PLAIN, c, "J")
         for c in cases}
    gap = {c: _mean(summaries, _COMPOSITE_LQR, c, "seat Wk")
           - _mean(summaries, _COMFORT, c, "seat Wk") for c in cases}
    behind = [c for c in cases if gap[c] > 0]
    leads = [c for c in cases if gap[c] <= 0]
    parts = []
    if comfort:
        parts.append(
            f"Over the training set it scores {_terms_text(comfort, _TERMS[:1] + _TERMS[1:3])} "
            f"(terms over passive, mean ± std over {_seeds_count(summaries['abc_comfort_seeds'])})"
            + (f"; seat Wk of the composite ABCF {composite['seat_wk']['mean']:.3f}"
               if "seat_wk" in composite else "")
            + (f", of the composite LQR {lqr['seat_wk']['mean']:.3f}" if "seat_wk" in lqr else "")
            + ".")
    improved = [c for c in cases if seat[c] > 0]
    parts.append(
        f"Against the composite ABCF, it {_change(list(seat.values()), 'seat Wk')} (better on "
        f"{len(improved)} of {len(cases)} cases) and {_change(list(j.values()), 'J')}; seat "
        f"travel: {_pairs(summaries, cases, _COMFORT, _COMPOSITE_PLAIN, 'travel 5 RMS')}.")
    parts.append(
        f"It stays behind the composite LQR's seat Wk on {len(behind)} of {len(cases)} cases"
        + (f" (by {_points([gap[c] for c in behind])} points)" if behind else "")
        + (f" and keeps the lead on {', '.join(leads)} "
           f"({_pairs(summaries, leads, _COMFORT, _COMPOSITE_LQR, 'seat Wk')})" if leads else "")
        + ".")
    return " ".join(parts)


READINGS_BLOCKS: tuple[Block, ...] = (
    Block("readings_table", ("readings_seed0",), _readings_table),
    Block("readings_notes", ("readings_seed0",), _readings_notes),
    Block("composite_tables", ("compare_main", "compare_mixed_vs_lqr", "abc_mixed_seeds"),
          _composite_tables),
    Block("composite_training", ("abc_mixed_seeds", "abc_comfort_seeds"), _composite_training),
    Block("composite_reading", ("compare_main", "compare_mixed_vs_lqr"), _composite_reading),
    Block("comfort_tables", ("compare_mixed_vs_lqr", "compare_comfort", "abc_comfort_seeds"),
          _comfort_tables),
    Block("comfort_reading", ("compare_mixed_vs_lqr", "compare_comfort", "abc_mixed_seeds",
                              "lqr_mixed_seeds", "abc_comfort_seeds"), _comfort_reading),
)
"""The blocks of docs/results.md's other readings, composite-cost and comfort-first
sections."""
