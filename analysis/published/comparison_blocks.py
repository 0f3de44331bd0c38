"""The blocks of docs/comparison.md: what the measured comparisons find (who wins where, the
spread over seeds, the force used, the literal reading) and how long they ran, each rendered
from the summaries of ``compare_main`` and ``compare_literal``. The tables themselves are the
blocks of :mod:`analysis.published.results_blocks` that docs/results.md quotes too."""

from __future__ import annotations

from typing import Any, Mapping, Sequence

from analysis.published.format import CASES, Block, Summaries, mean_std, percent

__all__ = ["COMPARISON_BLOCKS", "wins", "largest_spread"]

_GROUPS = ("ABCF", "LQR")


def _cases(summaries: Summaries, name: str) -> Mapping[str, Any]:
    cases = summaries[name]["results"]["cases"]
    return {case: cases[case] for case in CASES if case in cases}


def _mean(row: Mapping[str, Any], contender: str, measure: str, part: str = "reduction"
          ) -> float:
    value = row[contender][part][measure]
    return value["mean"] if isinstance(value, Mapping) else value


def _largest_force(summaries: Summaries, name: str) -> float:
    """The largest peak delivered force [N] of any contender (any seed) on any case."""
    peaks = []
    for row in _cases(summaries, name).values():
        for contender in row.values():
            value = contender["values"].get("force peak [N]")
            if value is not None:
                peaks.append(value["max"] if isinstance(value, Mapping) else value)
    return max(peaks)


def wins(summaries: Summaries, name: str, measure: str, contenders: Sequence[str] = _GROUPS,
         part: str = "reduction", larger: bool = True) -> dict[str, list[str]]:
    """The cases on which each contender has the best mean of ``measure``.

    Parameters
    ----------
    summaries : mapping
        Summary by experiment name.
    name : str
        The comparison experiment.
    measure : str
        A label of its ``reduction`` (or ``values``).
    contenders : sequence of str
        The contenders compared.
    part : {"reduction", "values"}
        Reductions against passive or absolute values.
    larger : bool
        Whether the larger value is the better.

    Returns
    -------
    dict
        Contender -> the cases it wins, in the order of :data:`CASES` (a tie goes
        to the first contender).
    """
    out: dict[str, list[str]] = {c: [] for c in contenders}
    for case, row in _cases(summaries, name).items():
        values = [_mean(row, c, measure, part) * (1 if larger else -1) for c in contenders]
        out[contenders[values.index(max(values))]].append(case)
    return out


def largest_spread(summaries: Summaries, name: str, group: str) -> tuple[float, str, str]:
    """The largest std over seeds of a group's reductions, and where.

    Parameters
    ----------
    summaries : mapping
        Summary by experiment name.
    name : str
        The comparison experiment.
    group : str
        ``"ABCF"`` or ``"LQR"``.

    Returns
    -------
    tuple
        (std [-], measure, case).
    """
    return max((stats["std"], measure, case) for case, row in _cases(summaries, name).items()
               for measure, stats in row[group]["reduction"].items())


def _list(cases: Sequence[str]) -> str:
    return ", ".join(cases) if cases else "none"


def _reading(summaries: Summaries) -> str:
    main = _cases(summaries, "compare_main")
    literal = _cases(summaries, "compare_literal")
    n = len(main)
    j = wins(summaries, "compare_main", "J")
    seat = wins(summaries, "compare_main", "seat Wk")
    seat_all = wins(summaries, "compare_main", "seat Wk", ("ABCF", "LQR", "LQR-Bryson"))
    lqr_std, _, lqr_case = max((row["LQR"]["reduction"]["J"]["std"], "J", case)
                               for case, row in main.items())
    lqr_j = main[lqr_case]["LQR"]["reduction"]["J"]
    abcf_std, abcf_measure, abcf_case = largest_spread(summaries, "compare_main", "ABCF")
    peak = _largest_force(summaries, "compare_main")
    rms = wins(summaries, "compare_main", "force RMS [N]", part="values", larger=False)
    lit_seat = [case for case, row in literal.items()
                if row["ABCF"]["reduction"]["seat Wk"]["mean"] < 0]
    lit_j = wins(summaries, "compare_literal", "J")
    roll = literal["square"]["ABCF"]["reduction"]["roll peak"] if "square" in literal else None
    lines = [
        f"- J (mean over the seeds): the tuned LQR has the larger reduction on "
        f"{_list(j['LQR'])}, the structured ABCF on {_list(j['ABCF'])}; seat comfort (Wk): "
        f"the tuned LQR on {_list(seat['LQR'])}, the ABCF on {_list(seat['ABCF'])}.",
        f"- The tuned LQR's J depends most on its seed on {lqr_case} (std "
        f"{percent(lqr_std, 0)} points, {percent(lqr_j['min'], 0)} to "
        f"{percent(lqr_j['max'], 0)} % over the seeds); the structured ABCF's largest std over "
        f"seeds is {percent(abcf_std, 1)} points ({abcf_measure}, {abcf_case}).",
        f"- The hand-weighted Bryson LQR has the best seat comfort of the three on "
        f"{_list(seat_all['LQR-Bryson'])}.",
        f"- Force: the largest peak delivered force of any controller (any seed) on any case is "
        f"{peak:.1f} N; the ABCF's mean RMS force is below the tuned LQR's on "
        f"{len(rms['ABCF'])} of {n} cases ({_list(rms['ABCF'])}).",
        f"- The literal ABCF: roll peak on the square road "
        f"{mean_std(roll, 0) if roll else '-'} %; seat comfort worse than passive on "
        f"{len(lit_seat)} cases of {len(literal)} ({_list(lit_seat)}); the tuned LQR has the "
        f"larger J reduction on {len(lit_j['LQR'])} of {len(literal)} "
        f"({_list(lit_j['LQR'])}).",
    ]
    return "\n".join(lines)


def _force_peak(summaries: Summaries) -> str:
    peak = _largest_force(summaries, "compare_main")
    return (f"In the comparisons of \"Measured\" (the default ±500 N bound) the largest "
            f"delivered peak force of any controller (any seed) on any case is {peak:.1f} N.")


def _seconds(summary: Mapping[str, Any]) -> str:
    """The wall time of an experiment's commands, as recorded in its ``machine``."""
    wall = summary.get("machine", {}).get("experiment_wall_time_s")
    return f"{wall:.0f} s" if isinstance(wall, (int, float)) else "not recorded"


def _timings(summaries: Summaries) -> str:
    main = summaries["compare_main"]
    row = next(iter(main["results"]["cases"].values()))
    seeds = [len(row[g]["seeds"]) for g in _GROUPS]
    contenders = sum(seeds) + 2
    cases = len(main["results"]["cases"])
    return (f"**Timings** (wall time, machine-dependent): the comparison with two seeds folders "
            f"({contenders} contenders, {contenders * cases} simulations, without the PDF) took "
            f"{_seconds(main)}; the literal one {_seconds(summaries['compare_literal'])}.")


COMPARISON_BLOCKS: tuple[Block, ...] = (
    Block("comparison_force_peak", ("compare_main",), _force_peak),
    Block("comparison_reading", ("compare_main", "compare_literal"), _reading),
    Block("comparison_timings", ("compare_main", "compare_literal"), _timings),
)
"""The blocks of docs/comparison.md (besides the comparison tables of
:mod:`analysis.published.results_blocks`)."""
