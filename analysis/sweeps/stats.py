"""Statistics and plain-text tables of a sweep result.

The functions read a :class:`analysis.sweeps.results.SweepsResult` through
its ``costs``, ``J`` and ``spec``; the cost J is the paper's eq. (20) summed
over the samples [m^2] (``docs/sweeps.md``).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from .spec import MONTE_CARLO, POINT5_SIGNALS

if TYPE_CHECKING:  # pragma: no cover
    from .results import SweepsResult

__all__ = ["PERCENTILES", "monte_carlo_stats", "format_summary"]

PERCENTILES = (5, 25, 50, 75, 95)
"""Percentiles of J reported for the Monte Carlo draws [%]."""


def _stats(x: np.ndarray) -> dict[str, float]:
    x = x[np.isfinite(x)]
    if x.size == 0:
        return {"n": 0}
    out = {"n": int(x.size), "mean": float(np.mean(x)),
           "std": float(np.std(x, ddof=1)) if x.size > 1 else 0.0,
           "min": float(np.min(x)), "max": float(np.max(x))}
    out.update({f"p{p}": float(np.percentile(x, p)) for p in PERCENTILES})
    return out


def monte_carlo_stats(result: "SweepsResult", sweep: str = MONTE_CARLO) -> dict[str, Any]:
    """Spread of J over the Monte Carlo samples, per contender.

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


def _fmt(v: float) -> str:
    return "rejected" if not np.isfinite(v) else f"{v:.4g}"


def _sweep_table(result: "SweepsResult", name: str) -> list[str]:
    """Lines of one sweep: J per point and contender, then the ratios to passive."""
    s = result.spec(name)
    names = result.contenders
    head = f"{s.axis + ' [' + s.unit + ']':>28s}" + "".join(f"{n:>12s}" for n in names)
    if "passive" in names:
        head += "".join(f"{n + '/pas':>12s}" for n in names if n != "passive")
    lines = ["", s.title, head]
    Js = {n: result.J(s.name, n) for n in names}
    for i, v in enumerate(s.values):
        row = f"{v:28.4g}" + "".join(f"{_fmt(Js[n][i]):>12s}" for n in names)
        if "passive" in names:
            row += "".join(f"{_fmt(Js[n][i] / Js['passive'][i]):>12s}"
                           for n in names if n != "passive")
        lines.append(row)
    return lines


def _monte_carlo_table(result: "SweepsResult") -> list[str]:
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


def format_summary(result: "SweepsResult") -> str:
    """Plain-text tables: J per sweep point and contender, ratios to passive."""
    lines = [f"Cost J = 0.5 sum_k sum_i z_i^2 [m^2] (eq. 20 per sample; point 5 = "
             f"{POINT5_SIGNALS[result.point5]}); 'rejected' = diverged"]
    for s in result.specs:
        if s.name != MONTE_CARLO:
            lines += _sweep_table(result, s.name)
    if any(s.name == MONTE_CARLO for s in result.specs):
        lines += _monte_carlo_table(result)
    return "\n".join(lines)
