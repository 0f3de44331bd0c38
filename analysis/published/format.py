"""Formatting the published numbers: percentages, spreads, comparison tables, provenance.

The building blocks of the rendered Markdown (:mod:`analysis.published.blocks`):
fractions are shown as percentages with one decimal, or rounded to whole percent
in the wide comparison tables, as the pages always showed them; every block ends
with a line saying which commands made its numbers, at which commit and on which
date (:func:`provenance`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Mapping, Sequence

__all__ = ["Block", "Summaries", "percent", "mean_std", "min_max", "provenance", "cell",
           "comparison_table", "OUTPUT_LABELS", "CASES"]

Summaries = Mapping[str, Mapping[str, Any]]

OUTPUT_LABELS = {"z_s1": "z_s1", "z_s2": "z_s2", "z_s3": "z_s3", "z_s4": "z_s4",
                 "z_us5": "seat z_us5", "z_c": "centre z_c", "pitch": "pitch", "roll": "roll"}
"""Column label of each evaluated output."""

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
        commands = list(s["commands"])
        shown = "; ".join(f"`{c}`" for c in commands[:2])
        if len(commands) > 2:
            shown += f" and {len(commands) - 2} more commands of the same kind (listed in the file)"
        parts.append(f"`docs/data/{name}.json`{quick}: {shown}")
    first = summaries[names[0]]
    return (f"<sub>Rendered by `python -m analysis.published` from {'; '.join(parts)} "
            f"(commit {first['commit']}, {first['date']}).</sub>")


def cell(entry: Mapping[str, Any] | None, label: str, part: str = "reduction",
         scale: float = 100.0, digits: int = 0) -> str:
    """One contender's entry of a comparison table: ``mean ± std`` over seeds, or one value.

    Parameters
    ----------
    entry : mapping or None
        The contender's row of a comparison summary (``reduction`` and ``values``).
    label : str
        The measure.
    part : {"reduction", "values"}
        Reductions (fractions, shown in %) or values in their unit.
    scale : float
        100 for fractions shown as %, 1 for values in their unit.
    digits : int
        Decimals shown.

    Returns
    -------
    str
        The text, ``"-"`` when the contender or the measure is missing.
    """
    if entry is None or label not in entry[part]:
        return "-"
    value = entry[part][label]
    if isinstance(value, Mapping):
        return mean_std(value, digits, scale)
    return percent(value, digits) if scale == 100.0 else f"{value:.{digits}f}"


def comparison_table(summaries: Summaries, name: str, contenders: Sequence[str],
                     measures: Sequence[str], part: str = "reduction", scale: float = 100.0,
                     digits: int = 0) -> str:
    """A Markdown table of a comparison: a row per case, ``A / B / C`` per measure.

    Parameters
    ----------
    summaries : mapping
        Summary by experiment name.
    name : str
        The comparison experiment.
    contenders : sequence of str
        The contenders shown in each cell, in order.
    measures : sequence of str
        The columns (labels of :data:`analysis.published.analysis_summaries.COMPARISON_MEASURES`
        or of the absolute values).
    part, scale, digits
        As for :func:`cell`.

    Returns
    -------
    str
        The table.
    """
    cases = summaries[name]["results"]["cases"]
    rows = ["| case | " + " | ".join(measures) + " |", "|---" * (len(measures) + 1) + "|"]
    for case in CASES:
        if case not in cases:
            continue
        cells = [" / ".join(cell(cases[case].get(c), m, part, scale, digits)
                            for c in contenders) for m in measures]
        rows.append(f"| {case} | " + " | ".join(cells) + " |")
    return "\n".join(rows)
