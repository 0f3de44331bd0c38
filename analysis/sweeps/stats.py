"""Statistics and plain-text tables of a sweep result.

The functions read a :class:`analysis.sweeps.results.SweepsResult` through
its ``costs``, ``J`` and ``spec``; the cost J is the paper's eq. (20) summed
over the samples [m^2] (``docs/sweeps.md``).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from analysis.sweeps.spec import MONTE_CARLO, POINT5_SIGNALS

__all__ = ["PERCENTILES", "SPREAD_STATISTICS", "monte_carlo_stats", "seed_groups",
           "seeds_spread", "format_summary"]

PERCENTILES = (5, 25, 50, 75, 95)
"""Percentiles of J reported for the Monte Carlo draws [%]."""
SPREAD_STATISTICS = ("mean", "std", "min", "max")
"""Statistics over the seeds of a contender, per sweep point (sample std, ``ddof = 1``,
0 for one seed; as ``seeds_summary.json`` and ``analysis.compare``)."""


def _stats(x: np.ndarray) -> dict[str, float]:
    x = x[np.isfinite(x)]
    if x.size == 0:
        return {"n": 0}
    out = {"n": int(x.size), "mean": float(np.mean(x)),
           "std": float(np.std(x, ddof=1)) if x.size > 1 else 0.0,
           "min": float(np.min(x)), "max": float(np.max(x))}
    out.update({f"p{p}": float(np.percentile(x, p)) for p in PERCENTILES})
    return out


def monte_carlo_stats(result: Any, sweep: str = MONTE_CARLO) -> dict[str, Any]:
    """Spread of J over the Monte Carlo samples, per contender.

    Parameters
    ----------
    result : analysis.sweeps.results.SweepsResult
        From :func:`analysis.sweeps.run.run_sweeps`.
    sweep : str
        The Monte Carlo sweep's name.

    Returns
    -------
    dict
        Contender -> ``{"J": stats, "rejected": count, "ratio_to_passive":
        stats, "beats_passive": fraction}``; stats have ``n``, ``mean``,
        ``std`` (ddof 1), ``min``, ``max`` and ``p5..p95`` over the finite
        values [m^2 for J, - for ratios]. The ratios pair each sample with the
        passive vehicle on the same draw.
    """
    costs = result.costs[sweep]
    out: dict[str, Any] = {}
    passive = result.J(sweep, "passive") if "passive" in costs else None
    for name in costs:
        J = result.J(sweep, name)
        entry: dict[str, Any] = {"J": _stats(J), "rejected": int(costs[name].rejected.sum())}
        if passive is not None and name != "passive":
            ratio = J / passive
            entry["ratio_to_passive"] = _stats(ratio)
            entry["beats_passive"] = float(np.mean(ratio < 1.0))
        out[name] = entry
    return out


def seed_groups(result: Any) -> dict[str, list[str]]:
    """The contenders over seeds, by group.

    Parameters
    ----------
    result : analysis.sweeps.results.SweepsResult
        From :func:`analysis.sweeps.run.run_sweeps`.

    Returns
    -------
    dict of str to list of str
        Group (``"ABCF"``, ``"LQR"``, from the provenance's ``group``) -> its
        seed contenders' names, in legend order.
    """
    out: dict[str, list[str]] = {}
    for name in result.contenders:
        group = result.provenance.get(name, {}).get("group")
        if group:
            out.setdefault(group, []).append(name)
    return out


def _point_stats(values: np.ndarray, use: np.ndarray) -> dict[str, list[float]]:
    """Per point (column) statistics of ``values`` (seeds, points) over the rows ``use``."""
    out: dict[str, list[float]] = {k: [] for k in (*SPREAD_STATISTICS, "n")}
    for j in range(values.shape[1]):
        v = values[use[:, j], j]
        out["n"].append(int(v.size))
        if v.size == 0:
            for k in SPREAD_STATISTICS:
                out[k].append(math.nan)
            continue
        out["mean"].append(float(np.mean(v)))
        out["std"].append(float(np.std(v, ddof=1)) if v.size > 1 else 0.0)
        out["min"].append(float(np.min(v)))
        out["max"].append(float(np.max(v)))
    return out


def seeds_spread(result: Any) -> dict[str, dict[str, Any]]:
    """J and J / J_passive of every contender over seeds, point by point, per sweep.

    A seed's run counts at a point when it did not diverge and started at
    rest (:attr:`analysis.sweeps.results.SweepCosts.at_rest`); the others are
    listed per point.

    Parameters
    ----------
    result : analysis.sweeps.results.SweepsResult
        From :func:`analysis.sweeps.run.run_sweeps`.

    Returns
    -------
    dict
        ``[sweep][group]`` -> ``{"contenders", "seeds", "J", "ratio_to_passive",
        "left_out"}``: ``J`` and ``ratio_to_passive`` hold lists over the
        points of :data:`SPREAD_STATISTICS` and ``n`` (seeds counted) [m^2
        for J, - for ratios; ``nan`` where no seed counts];
        ``ratio_to_passive`` only with a passive contender; ``left_out``:
        per point, the seeds that did not count.
    """
    groups = seed_groups(result)
    out: dict[str, dict[str, Any]] = {}
    for spec in result.specs:
        costs = result.costs[spec.name]
        passive = result.J(spec.name, "passive") if "passive" in costs else None
        entry: dict[str, Any] = {}
        for group, names in groups.items():
            names = [n for n in names if n in costs]
            if not names:
                continue
            seeds = [result.provenance[n].get("seed") for n in names]
            J = np.array([result.J(spec.name, n) for n in names])
            at_rest = np.array([costs[n].at_rest for n in names])
            use = np.isfinite(J) & at_rest
            e: dict[str, Any] = {"contenders": names, "seeds": seeds,
                                 "J": _point_stats(J, use)}
            if passive is not None:
                ratio = J / passive
                e["ratio_to_passive"] = _point_stats(ratio, use & np.isfinite(ratio))
            e["left_out"] = [[seeds[i] for i in range(len(names)) if not use[i, j]]
                             for j in range(J.shape[1])]
            entry[group] = e
        out[spec.name] = entry
    return out


def _fmt(v: float) -> str:
    return "rejected" if not np.isfinite(v) else f"{v:.4g}"


def _columns(result: Any) -> list[tuple[str, list[str]]]:
    """(column label, contenders) of the tables: a contender over seeds is one column."""
    groups = seed_groups(result)
    member = {n: g for g, names in groups.items() for n in names}
    out: list[tuple[str, list[str]]] = []
    for n in result.contenders:
        if n not in member:
            out.append((n, [n]))
        elif n == groups[member[n]][0]:
            out.append((f"{member[n]} ({len(groups[member[n]])} seeds)", groups[member[n]]))
    return out


def _cell(values: np.ndarray, use: np.ndarray, width: int) -> str:
    """One value, or ``mean +- std`` over the seeds that count."""
    if values.size == 1:
        return f"{_fmt(values[0]):>{width}s}"
    v = values[use]
    if v.size == 0:
        return f"{'rejected':>{width}s}"
    std = float(np.std(v, ddof=1)) if v.size > 1 else 0.0
    return f"{_fmt(float(np.mean(v))) + ' +- ' + _fmt(std):>{width}s}"


def _sweep_table(result: Any, name: str) -> list[str]:
    """Lines of one sweep: J per point and contender, then the ratios to passive
    (a contender over seeds: mean +- std over its seeds that did not diverge and
    started at rest, :func:`seeds_spread`)."""
    s = result.spec(name)
    cols = _columns(result)
    width = {label: (24 if len(members) > 1 else 12) for label, members in cols}
    names = result.contenders
    head = f"{s.axis + ' [' + s.unit + ']':>28s}" + "".join(
        f"{label:>{width[label]}s}" for label, _ in cols)
    if "passive" in names:
        head += "".join(f"{label.split(' (')[0] + '/pas':>{width[label]}s}"
                        for label, _ in cols if label != "passive")
    lines = ["", s.title, head]
    costs = result.costs[s.name]
    Js = {label: np.array([result.J(s.name, n) for n in members]) for label, members in cols}
    ok = {label: np.array([np.isfinite(result.J(s.name, n)) & costs[n].at_rest
                           for n in members]) for label, members in cols}
    for i, v in enumerate(s.values):
        row = f"{v:28.4g}" + "".join(
            _cell(Js[label][:, i], ok[label][:, i], width[label]) for label, _ in cols)
        if "passive" in names:
            p = Js["passive"][0, i]
            row += "".join(_cell(Js[label][:, i] / p, ok[label][:, i], width[label])
                           for label, _ in cols if label != "passive")
        lines.append(row)
    return lines


def _monte_carlo_table(result: Any) -> list[str]:
    """Lines of the Monte Carlo statistics (mean, spread, ratio to passive)."""
    lines = ["", result.spec(MONTE_CARLO).title,
             f"{'':10s}{'mean':>10s}{'std':>10s}{'p5':>10s}{'p50':>10s}{'p95':>10s}"
             f"{'rejected':>10s}{'ratio mean':>12s}{'beats pas.':>12s}"]
    for n, e in monte_carlo_stats(result).items():
        j = e["J"]
        r = e.get("ratio_to_passive", {})
        lines.append(f"{n:10s}" + "".join(f"{_fmt(j.get(k, math.nan)):>10s}"
                                          for k in ("mean", "std", "p5", "p50", "p95"))
                     + f"{e['rejected']:>10d}"
                     + (f"{_fmt(r.get('mean', math.nan)):>12s}"
                        f"{100 * e['beats_passive']:>11.0f}%" if r else ""))
    return lines


def format_summary(result: Any) -> str:
    """Plain-text tables: J per sweep point and contender, ratios to passive.

    Parameters
    ----------
    result : analysis.sweeps.results.SweepsResult
        From :func:`analysis.sweeps.run.run_sweeps`.

    Returns
    -------
    str
        J [m^2] per point and contender (a contender over seeds as mean +- std),
        the ratios to passive [-] and the Monte Carlo statistics.
    """
    lines = [f"Cost J = 0.5 sum_k sum_i z_i^2 [m^2] (eq. 20 per sample; point 5 = "
             f"{POINT5_SIGNALS[result.point5]}); 'rejected' = diverged"]
    for s in result.specs:
        if s.name != MONTE_CARLO:
            lines += _sweep_table(result, s.name)
    if any(s.name == MONTE_CARLO for s in result.specs):
        lines += _monte_carlo_table(result)
    return "\n".join(lines)
