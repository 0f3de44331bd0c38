"""The measures of each seeds group of a comparison summarised over its seeds.

For every measure of every case, each seeds group's value and its reduction
against the reference vehicle are summarised over its seeds
(:func:`seeds_spread`: mean, sample standard deviation, min and max, as in
``seeds_summary.json``). ``comparison.json`` holds them as ``abcf_over_seeds``
and ``lqr_over_seeds`` (:func:`spread_entry`), ``comparison.csv`` as rows of
statistics (:func:`spread_rows`); the tables, the reduction chart and the
pages show them (:mod:`analysis.comparison.tables`,
:mod:`analysis.comparison.figures`, :mod:`analysis.comparison.pages`).
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from analysis.comparison.seeds import (ABCF_GROUP, SeedsGroup, find_group, seed_contender_names,
                                       seeds_groups)

__all__ = ["STATISTICS", "seeds_spread", "group_spreads", "spread_entry", "spread_rows"]

STATISTICS = ("mean", "std", "min", "max")
"""The statistics over the seeds (sample std, ``ddof = 1``; 0 for one seed)."""


def _stats(values: Sequence[float]) -> dict[str, float]:
    a = np.asarray(values, float)
    std = float(a.std(ddof=1)) if a.size > 1 else 0.0
    return {"mean": float(a.mean()), "std": std, "min": float(a.min()), "max": float(a.max())}


def seeds_spread(result: Any, group: SeedsGroup | str = ABCF_GROUP
                 ) -> dict[str, dict[str, Any]]:
    """Every measure of a group's seeds, and its reduction, over the seeds, per case.

    Parameters
    ----------
    result : ComparisonResult
        With seed contenders (:func:`seeds_contenders`, :func:`lqr_seeds_contenders`).
    group : SeedsGroup or str
        ``ABCF_GROUP`` (default) or ``LQR_GROUP`` (or their labels).

    Returns
    -------
    dict
        ``[case]["values"][key]`` and ``[case]["reduction_vs_passive"][key]``
        -> ``{"mean", "std", "min", "max"}`` over the seeds whose run of that
        case did not diverge; ``[case]["seeds"]``: those seeds;
        ``[case]["diverged"]``: the others.
    """
    names = seed_contender_names(result, find_group(group))
    seed_of = {c.name: c.info["seed"] for c in result.contenders if c.name in names}
    red = result.reductions()
    out: dict[str, dict[str, Any]] = {}
    for case in result.metrics:
        ok = [n for n in names if "error" not in result.metrics[case][n]]
        flats = [result.flat(case, n) for n in ok]
        keys = list(dict.fromkeys(k for f in flats for k in f))
        values = {k: _stats([f[k] for f in flats]) for k in keys if all(k in f for f in flats)}
        reds = [red.get(case, {}).get(n, {}) for n in ok]
        rkeys = list(dict.fromkeys(k for r in reds for k in r))
        reduction = {k: _stats([r[k] for r in reds]) for k in rkeys
                     if reds and all(k in r for r in reds)}
        out[case] = {"seeds": [seed_of[n] for n in ok],
                     "diverged": [seed_of[n] for n in names if n not in ok],
                     "values": values if ok else {}, "reduction_vs_passive": reduction}
    return out


def group_spreads(result: Any) -> dict[str, dict[str, dict[str, Any]]]:
    """:func:`seeds_spread` of every seeds group present.

    Parameters
    ----------
    result : ComparisonResult
        From :func:`analysis.comparison.run.compare`.

    Returns
    -------
    dict
        Group label (``"ABCF"``, ``"LQR"``) -> its :func:`seeds_spread`;
        empty without seed contenders.
    """
    return {g.label: seeds_spread(result, g) for g in seeds_groups(result)}


def spread_entry(result: Any) -> dict[str, Any]:
    """The entries of ``comparison.json`` with each seeds group's statistics.

    Parameters
    ----------
    result : ComparisonResult
        From :func:`analysis.comparison.run.compare`.

    Returns
    -------
    dict
        ``{"abcf_over_seeds": ..., "lqr_over_seeds": ...}`` (each a
        :func:`seeds_spread`) of the groups present; ``{}`` without seeds.
    """
    return {g.json_key: seeds_spread(result, g) for g in seeds_groups(result)}


def spread_rows(result: Any) -> list[dict[str, Any]]:
    """Rows of ``comparison.csv`` with each group's statistics over its seeds.

    Per case, group and statistic two rows: ``contender`` ``"<label> <stat> over seeds"``
    with the measures' statistic, and ``"<label> reduction_vs_passive <stat> over seeds"``
    with the reductions' (fractions), in the columns of the measures.

    Parameters
    ----------
    result : ComparisonResult
        From :func:`analysis.comparison.run.compare`.

    Returns
    -------
    list of dict
        ``case``, ``contender``, the flattened measures (SI units, as the
        measures' rows) and ``error`` (the seeds counted and those that
        diverged); empty without seeds.
    """
    rows: list[dict[str, Any]] = []
    for label, spread in group_spreads(result).items():
        for case in result.cases:
            sp = spread[case.name]
            for what, table in (("", sp["values"]), ("reduction_vs_passive ",
                                                     sp["reduction_vs_passive"])):
                for stat in STATISTICS:
                    rows.append({"case": case.name,
                                 "contender": f"{label} {what}{stat} over seeds",
                                 **{k: st[stat] for k, st in table.items()},
                                 "error": f"seeds {sp['seeds']}"
                                          + (f"; diverged {sp['diverged']}" if sp["diverged"]
                                             else "")})
    return rows
