"""What the sensitivity study says: the spread over seeds of each point's reduction, and
the ABCF-against-LQR verdict at each value (:func:`summarise`)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np

from analysis.sensitivity.outcomes import Outcome
from analysis.sensitivity.study import Job

__all__ = ["Summary", "summarise"]


@dataclass(frozen=True)
class Summary:
    """The study's numbers: for each parameter, value and controller, the
    spread over seeds of the objective's and each point's ISE reduction.

    Attributes
    ----------
    rows : list of dict
        One per (parameter, value, controller): ``parameter``, ``value``,
        ``controller``, ``seeds``, ``failed`` (seeds without a result, and
        why), and for ``objective`` and each point ``mean``, ``std``,
        ``min``, ``max`` [%].
    verdicts : list of dict
        One per (parameter, value) with both controllers: ``winner``
        (``"abcf"``, ``"lqr"`` or ``"tie"``: the means differ by less than
        the larger standard deviation) and ``difference`` (ABCF minus LQR,
        percentage points).
    """

    rows: list[dict[str, Any]]
    verdicts: list[dict[str, Any]]


def _spread(values: Sequence[float]) -> dict[str, float]:
    a = np.asarray([v for v in values if math.isfinite(v)], float)
    if a.size == 0:
        return {"mean": math.nan, "std": math.nan, "min": math.nan, "max": math.nan}
    return {"mean": float(a.mean()), "std": float(a.std(ddof=1)) if a.size > 1 else 0.0,
            "min": float(a.min()), "max": float(a.max())}


def summarise(jobs: Sequence[Job], outcomes: Mapping[str, Outcome]) -> Summary:
    """Group the outcomes by (parameter, value, controller) over the seeds.

    Parameters
    ----------
    jobs : sequence of Job
        Every job of the study.
    outcomes : mapping of str to Outcome
        Outcome by job key.

    Returns
    -------
    Summary
        The rows and verdicts.
    """
    groups: dict[tuple[str, float, str], list[Job]] = {}
    for job in jobs:
        groups.setdefault((job.parameter, job.value, job.controller), []).append(job)
    rows = []
    for (parameter, value, controller), members in groups.items():
        got = [outcomes[j.key] for j in members]
        ok = [o for o in got if o.status == "ok"]
        points = sorted({p for o in ok for p in o.reduction})
        row: dict[str, Any] = {
            "parameter": parameter, "value": value, "controller": controller,
            "seeds": [j.seed for j in members],
            "failed": {str(j.seed): (o.error or o.status) for j, o in zip(members, got)
                       if o.status != "ok"},
            "objective": _spread([o.objective for o in ok])}
        row.update({p: _spread([o.reduction[p] for o in ok]) for p in points})
        rows.append(row)
    verdicts = []
    by_point = {(r["parameter"], r["value"], r["controller"]): r for r in rows}
    for (parameter, value, controller), row in by_point.items():
        other = by_point.get((parameter, value, "lqr"))
        if controller != "abcf" or other is None:
            continue
        a, b = row["objective"], other["objective"]
        diff = a["mean"] - b["mean"]
        if not math.isfinite(diff):
            winner = "none"
        elif abs(diff) < max(a["std"], b["std"]):
            winner = "tie"
        else:
            winner = "abcf" if diff > 0 else "lqr"
        verdicts.append({"parameter": parameter, "value": value, "winner": winner,
                         "difference": diff})
    return Summary(rows, verdicts)
