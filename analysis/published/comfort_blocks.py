"""The blocks of docs/comfort.md: the agreement with ISO 2631-1 Table 3, the Wd entry at
10 Hz, the discretisations compared, the error against the step and the start-up
transient, rendered from the summary of ``python -m model.verification comfort``."""

from __future__ import annotations

import math
from typing import Any, Mapping

from analysis.published.format import Block, Summaries

__all__ = ["COMFORT_BLOCKS", "significant_percent", "DISCRETISATION_LABELS"]

DISCRETISATION_LABELS = {
    "bilinear": "bilinear on the whole system, no pre-warping",
    "bilinear_prewarped": "bilinear per section, each pre-warped at its own `f1`, `f2`, `f4`, "
                          "`f6`",
    "foh": "first-order hold (`lsim` default, linear interpolation)",
    "zoh": "zero-order hold (`lsim(..., interp=False)`)",
    "impulse_invariance": "**impulse invariance + DC correction (used)**"}
"""Row label of each discretisation (:data:`model.verification.comfort.DISCRETISATIONS`)."""

_WEIGHTINGS = ("Wk", "Wd")


def significant_percent(x: float, digits: int = 2) -> str:
    """A fraction as a percentage to ``digits`` significant figures: ``0.00021919`` -> ``"0.022"``.

    Parameters
    ----------
    x : float
        The fraction [-], finite.
    digits : int
        Significant figures.

    Returns
    -------
    str
        The percentage without its sign ``%``; ``"0"`` for zero.
    """
    value = 100.0 * x
    if value == 0.0:
        return "0"
    decimals = max(0, digits - 1 - math.floor(math.log10(abs(value))))
    return f"{value:.{decimals}f}"


def _method_percent(x: float) -> str:
    """Two decimals from 1 % up, else two significant figures: ``3.38``, ``0.022``."""
    return f"{100.0 * x:.2f}" if x >= 0.01 else significant_percent(x)


def _results(summaries: Summaries) -> Mapping[str, Any]:
    return summaries["comfort_checks"]["results"]


def _signed(x: float, decimals: int = 2) -> str:
    return f"{100.0 * x:+.{decimals}f}"


def _table3(summaries: Summaries) -> str:
    rows = ["| | worst deviation | r.m.s. deviation |", "| --- | --- | --- |"]
    for name in _WEIGHTINGS:
        a = _results(summaries)["table3"][name]
        w = a["worst"]
        rows.append(f"| {name} ({a['bands']} bands) | {_signed(w['deviation'])} % "
                    f"({w['frequency_hz']:g} Hz: {w['computed']:.4f} vs {w['table']:g}) | "
                    f"{100.0 * a['rms_deviation']:.2f} % |")
    return "\n".join(rows)


def _wd_10hz(summaries: Summaries) -> str:
    e = _results(summaries)["wd_10hz"]
    return (f"The Annex A filter gives {e['computed']:.4f}, which is "
            f"{100.0 * abs(e['deviation']):.1f} % {'lower' if e['deviation'] < 0 else 'higher'} "
            f"than the printed {e['table']:g}. The table's own neighbours at 8 Hz and 12.5 Hz "
            f"give a log-log midpoint of {e['neighbours']:.4f}.")


def _discretisations(summaries: Summaries) -> str:
    d = _results(summaries)["discretisations"]
    errors = d["errors"]
    rows = [f"| discretisation at dt = {1e3 * d['dt_s']:g} ms | Wk | Wd |", "| --- | --- | --- |"]
    for method, label in DISCRETISATION_LABELS.items():
        cells = [_method_percent(errors[method][n]["error"]) + " %" for n in _WEIGHTINGS]
        if method == "impulse_invariance":
            cells = [f"**{c}**" for c in cells]
        rows.append(f"| {label} | {' | '.join(cells)} |")
    others = {errors[m][n]["frequency_hz"] for m in errors if m != "impulse_invariance"
              for n in _WEIGHTINGS}
    used = [f"{errors['impulse_invariance'][n]['frequency_hz']:.0f} Hz for {n}"
            for n in _WEIGHTINGS]
    peak = (f"at {others.pop():g} Hz" if len(others) == 1
            else f"between {min(others):g} and {max(others):g} Hz")
    return ("\n".join(rows) + f"\n\nThe errors of the four alternatives peak {peak}; that of "
            f"the filter used at {' and '.join(used)}.")


def _dc_leak(summaries: Summaries) -> str:
    leak = _results(summaries)["dc_leak"]
    return (f"Without the correction the DC gain at {1e3 * leak['dt_s']:g} ms would be "
            f"{leak['Wk']:.1e} (Wk) and {leak['Wd']:.1e} (Wd), from the aliasing of the "
            f"partial fractions.")


def _against_dt(summaries: Summaries) -> str:
    r = _results(summaries)
    rows = r["against_dt"]
    bands = [e["band"] for e in rows[0]["errors"]]
    head = " | ".join(f"{n} {lo:g}-{hi:g} Hz" for n in _WEIGHTINGS for lo, hi in bands)
    out = [f"| dt [ms] | {head} |", "| --- " * (1 + 2 * len(bands)) + "|"]
    for row in rows:
        cells = [significant_percent(e[n]) + " %" for n in _WEIGHTINGS for e in row["errors"]]
        out.append(f"| {1e3 * row['dt_s']:g} | {' | '.join(cells)} |")
    low = r["low_frequency"]
    lo, hi = low["band_hz"]
    worst = max(low[n] for n in _WEIGHTINGS)
    return ("\n".join(out) + f"\n\nBelow {hi:g} Hz, down to {lo:g} Hz, the error is at most "
            f"{100.0 * worst:.1e} % at {1e3 * low['dt_s']:g} ms.")


def _startup(summaries: Summaries) -> str:
    s = _results(summaries)["startup"]
    return (f"Start-up transient: the slowest pole, of the 0.4 Hz Butterworth high-pass, decays "
            f"with a time constant of {s['time_constant_s']:.2f} s; after the sine tests' "
            f"{s['settle_time_s']:g} s of settling `exp(-t / tau)` is {s['remaining']:.1e}.")


COMFORT_BLOCKS: tuple[Block, ...] = (
    Block("comfort_table3", ("comfort_checks",), _table3),
    Block("comfort_wd_10hz", ("comfort_checks",), _wd_10hz),
    Block("comfort_dc_leak", ("comfort_checks",), _dc_leak),
    Block("comfort_discretisations", ("comfort_checks",), _discretisations),
    Block("comfort_against_dt", ("comfort_checks",), _against_dt),
    Block("comfort_startup", ("comfort_checks",), _startup),
)
"""The blocks of docs/comfort.md."""
