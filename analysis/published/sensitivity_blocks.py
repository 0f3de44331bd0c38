"""The blocks of docs/sensitivity.md: what the study ran, the ISE reduction of both
re-tuned controllers at every value of every setting with the verdict, the range each
setting spans, and the sentences the page's reading quotes, each rendered from the
summary of the ``sensitivity`` experiment (:func:`analysis.published.analysis_summaries.sensitivity`).

The study's reductions are percentages [%] and its differences percentage points [pp],
shown with one decimal as the study's own tables show them.
"""

from __future__ import annotations

import math
import re
from collections import Counter
from typing import Any, Mapping, Sequence

from analysis.published.format import Block, Summaries

__all__ = ["SENSITIVITY_BLOCKS", "SPREAD_PP", "ARTEFACT_SETTING", "value_text", "pp",
           "seeds_text"]

SPREAD_PP = 0.2
"""[pp] Standard deviation over seeds below which the findings call a value's spread small;
the values at or above it are listed."""

ARTEFACT_SETTING = "tau_F"
"""The setting whose smallest value the page discusses as a numerical artefact (the
force loop faster than the integrator's step can follow): its diverged candidates are
rendered against the nominal value's."""

_NAMES = {"abcf": "ABCF", "lqr": "LQR"}


def _results(summaries: Summaries) -> Mapping[str, Any]:
    return summaries["sensitivity"]["results"]


def pp(x: float | None, digits: int = 1) -> str:
    """A reduction [%] or difference [pp] with ``digits`` decimals, ``"-"`` when missing.

    Parameters
    ----------
    x : float or None
        The number [% or pp].
    digits : int
        Decimals shown.

    Returns
    -------
    str
        The text; a value that rounds to zero is shown without a sign.
    """
    if x is None or not math.isfinite(x):
        return "-"
    text = f"{x:.{digits}f}"
    return text[1:] if text.startswith("-") and float(text) == 0.0 else text


def value_text(settings: Mapping[str, Any], parameter: str, value: float) -> str:
    """A setting's value in the unit of its label: ``0.00075`` of ``x_v_max`` -> ``"0.75 mm"``.

    Parameters
    ----------
    settings : mapping
        ``results["settings"]`` of the summary.
    parameter : str
        The setting.
    value : float
        Its value [SI units].

    Returns
    -------
    str
        The value (``:g`` after the label's scale) and the unit between the label's brackets.
    """
    setting = settings["settings"][parameter]
    unit = re.search(r"\[(.*)\]", setting["label"])
    shown = f"{value * setting['scale']:.6g}"
    return f"{shown} {unit.group(1)}" if unit else shown


def seeds_text(seeds: Sequence[int]) -> str:
    """Seeds as the command line writes them: ``[0, 1, 2]`` -> ``"0-2"``.

    Parameters
    ----------
    seeds : sequence of int
        The seeds.

    Returns
    -------
    str
        ``low-high`` for a run of consecutive seeds, else a comma-separated list.
    """
    seeds = sorted(seeds)
    if len(seeds) > 1 and seeds == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}-{seeds[-1]}"
    return ",".join(str(s) for s in seeds)


def _row(results: Mapping[str, Any], parameter: str, value: float,
         controller: str) -> Mapping[str, Any] | None:
    for r in results["rows"]:
        if r["parameter"] == parameter and r["value"] == value and r["controller"] == controller:
            return r
    return None


def _mean(row: Mapping[str, Any] | None) -> float | None:
    mean = None if row is None else row["objective"].get("mean")
    return mean if mean is not None and math.isfinite(mean) else None


def _mean_std(row: Mapping[str, Any] | None) -> str:
    if _mean(row) is None:
        return "-"
    return f"{pp(row['objective']['mean'])} ± {pp(row['objective']['std'])}"


def _verdicts(results: Mapping[str, Any]) -> list[Mapping[str, Any]]:
    return [v for v in results["verdicts"] if v["parameter"] in results["settings"]["values"]]


def _run(summaries: Summaries) -> str:
    results = _results(summaries)
    settings = results["settings"]
    names = settings["parameters"]
    counts = sorted({len(settings["values"][p]) for p in names})
    values = (f"{counts[0]} values each" if len(counts) == 1
              else "values " + ", ".join(f"{p}: {len(settings['values'][p])}" for p in names))
    sims = sorted({n for r in results["rows"] for n in r["runs"]["simulations"]})
    each = " to ".join(str(n) for n in (sims[0], sims[-1]) if sims) if len(sims) > 1 else (
        str(sims[0]) if sims else "-")
    jobs = results["jobs"]
    missing = (f"{jobs['without_result']} of them without a result"
               if jobs["without_result"] else "every one with a result")
    wall = summaries["sensitivity"].get("machine", {}).get("experiment_wall_time_s")
    took = (f"; {wall / 60.0:.0f} min in all (wall time, machine-dependent)"
            if isinstance(wall, (int, float)) and math.isfinite(wall) else "")
    controllers = " and ".join(_NAMES.get(c, c) for c in settings["controllers"])
    seeds = settings["seeds"]
    return (f"{len(names)} settings ({', '.join(f'`{p}`' for p in names)}), {values}, "
            f"{'seeds' if len(seeds) > 1 else 'seed'} {seeds_text(seeds)}, {controllers} "
            f"re-tuned at every value, {each} closed-loop simulations per tuning run: "
            f"{jobs['distinct']} distinct tuning runs ({missing}){took}.")


def _table(summaries: Summaries) -> str:
    results = _results(summaries)
    settings = results["settings"]
    lines = ["| setting | value | ABCF [%] | tuned LQR [%] | ABCF - LQR [pp] | verdict |",
             "|---|---|---|---|---|---|"]
    for v in _verdicts(results):
        p, x = v["parameter"], v["value"]
        lines.append(f"| `{p}` | {value_text(settings, p, x)} | "
                     f"{_mean_std(_row(results, p, x, 'abcf'))} | "
                     f"{_mean_std(_row(results, p, x, 'lqr'))} | {pp(v['difference'])} | "
                     f"{v['winner']} |")
    return "\n".join(lines)


def _span(results: Mapping[str, Any], parameter: str, controller: str) -> str:
    settings = results["settings"]
    got = [(m, x) for x in settings["values"][parameter]
           if (m := _mean(_row(results, parameter, x, controller))) is not None]
    if not got:
        return "-"
    low, high = min(got), max(got)
    if pp(low[0]) == pp(high[0]):
        return f"{pp(low[0])} at every value"
    return (f"{pp(low[0])} ({value_text(settings, parameter, low[1])}) to {pp(high[0])} "
            f"({value_text(settings, parameter, high[1])})")


def _ranges(summaries: Summaries) -> str:
    results = _results(summaries)
    lines = ["| setting | ABCF [%], lowest to highest | tuned LQR [%], lowest to highest "
             "| ABCF - LQR [pp] |", "|---|---|---|---|"]
    for p in results["settings"]["parameters"]:
        diffs = [v["difference"] for v in _verdicts(results)
                 if v["parameter"] == p and v["difference"] is not None
                 and math.isfinite(v["difference"])]
        gap = f"{pp(min(diffs))} to {pp(max(diffs))}" if diffs else "-"
        applies = "" if results["settings"]["settings"][p]["lqr"] else " (not an LQR setting)"
        lines.append(f"| `{p}` | {_span(results, p, 'abcf')} | {_span(results, p, 'lqr')}"
                     f"{applies} | {gap} |")
    return "\n".join(lines)


def _verdict_sentence(results: Mapping[str, Any]) -> str:
    verdicts = _verdicts(results)
    count = Counter(v["winner"] for v in verdicts)
    diffs = [v["difference"] for v in verdicts
             if v["difference"] is not None and math.isfinite(v["difference"])]
    n, k = len(verdicts), len(results["settings"]["parameters"])
    if count["lqr"] == n and diffs:
        return (f"The tuned LQR has the larger mean reduction at every one of the {n} values "
                f"of the {k} settings, by {pp(-max(diffs))} to {pp(-min(diffs))} percentage "
                "points; no tie.")
    if count["abcf"] == n and diffs:
        return (f"ABCF has the larger mean reduction at every one of the {n} values of the "
                f"{k} settings, by {pp(min(diffs))} to {pp(max(diffs))} percentage points.")
    spread = (f"; ABCF - LQR ranges from {pp(min(diffs))} to {pp(max(diffs))} percentage "
              "points" if diffs else "")
    return (f"Of the {n} values of the {k} settings, the tuned LQR wins at {count['lqr']}, "
            f"ABCF at {count['abcf']}, and {count['tie']} are ties (the means closer than the "
            f"larger standard deviation over seeds){spread}.")


def _spread_sentence(results: Mapping[str, Any]) -> str:
    settings = results["settings"]
    parts = []
    for c in settings["controllers"]:
        rows = [r for r in results["rows"] if r["controller"] == c and _mean(r) is not None]
        wide = [r for r in rows if r["objective"]["std"] >= SPREAD_PP]
        listed = ", ".join(f"`{r['parameter']}` {value_text(settings, r['parameter'], r['value'])}"
                           f" ({pp(r['objective']['std'])})" for r in wide)
        parts.append(f"{_NAMES.get(c, c)} at every one of its {len(rows)} values" if not wide
                     else f"{_NAMES.get(c, c)} at {len(rows) - len(wide)} of its {len(rows)} "
                          f"values, not at {listed}")
    return (f"The standard deviation over seeds of the objective's reduction is below "
            f"{SPREAD_PP:g} percentage points for " + "; for ".join(parts) + ".")


def _diverged(row: Mapping[str, Any] | None, unstable: bool) -> str:
    if row is None or not row["runs"]["diverged"]:
        return "-"
    text = ", ".join(str(n) for n in row["runs"]["diverged"])
    if unstable:
        text += " (of them unstable designs: " + ", ".join(
            str(n) for n in row["runs"]["unstable"]) + ")"
    return text


def _artefact_sentence(results: Mapping[str, Any]) -> str:
    settings = results["settings"]
    if ARTEFACT_SETTING not in settings["values"]:
        return ""
    p = ARTEFACT_SETTING
    low, nominal = min(settings["values"][p]), settings["settings"][p]["nominal"]
    rows = {(x, c): _row(results, p, x, c) for x in (low, nominal) for c in ("abcf", "lqr")}
    sims = sorted({n for r in rows.values() if r for n in r["runs"]["simulations"]})
    of = f" of {sims[0]}" if len(sims) == 1 else ""
    return (f"At `{p}` = {value_text(settings, p, low)}: ABCF "
            f"{_mean_std(rows[low, 'abcf'])} %, LQR {_mean_std(rows[low, 'lqr'])} %; "
            f"candidates that diverged in each seed's tuning run{of}: ABCF "
            f"{_diverged(rows[low, 'abcf'], False)}, LQR {_diverged(rows[low, 'lqr'], True)}; "
            f"at the nominal {value_text(settings, p, nominal)}: ABCF "
            f"{_diverged(rows[nominal, 'abcf'], False)}, LQR "
            f"{_diverged(rows[nominal, 'lqr'], True)}.")


def _verdict(summaries: Summaries) -> str:
    return _verdict_sentence(_results(summaries))


def _spread(summaries: Summaries) -> str:
    return _spread_sentence(_results(summaries))


def _artefact(summaries: Summaries) -> str:
    return _artefact_sentence(_results(summaries))


SENSITIVITY_BLOCKS: tuple[Block, ...] = (
    Block("sensitivity_run", ("sensitivity",), _run),
    Block("sensitivity_table", ("sensitivity",), _table),
    Block("sensitivity_verdict", ("sensitivity",), _verdict),
    Block("sensitivity_ranges", ("sensitivity",), _ranges),
    Block("sensitivity_artefact", ("sensitivity",), _artefact),
    Block("sensitivity_spread", ("sensitivity",), _spread),
)
"""The blocks of docs/sensitivity.md."""
