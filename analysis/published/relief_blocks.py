"""The blocks of docs/model.md's open relief: the integrations compared side by side, their
peaks and cost, rendered from the summary of ``python -m bench.relief_study``."""

from __future__ import annotations

import re
from typing import Any, Mapping

from analysis.published.format import Block, Summaries
from analysis.published.model_blocks import scientific
from analysis.published.performance_blocks import machine_heading

__all__ = ["RELIEF_BLOCKS", "SCHEME_LABELS", "MODEL_SCHEME", "FORMER_SCHEME",
           "ENERGY_TOLERANCE"]

_SOURCE = "relief_study"

SCHEME_LABELS = {
    "rk4": "classical RK4",
    "rk4-small-gain": "classical RK4, former gain {small} (another relief)",
    "exp-rk4": "**RK4, exponential stages (`phi_1`; the model)**",
    "be-rk4": "RK4, backward-Euler stages (`1/(1 - z)`)",
    "cn-rk4": "RK4, Crank-Nicolson stages (`1/(1 - z/2)`)",
    "substep-8": "RK4, 8 explicit Euler sub-steps of the pressures in each stage (motion frozen)",
    "clamp": "RK4 without relief flow, then `|P_L|` clamped at `P_cr` (an ideal relief)",
    "rk4/14": "classical RK4 at h/14"}
"""Row label of each scheme of ``bench.relief_study``, in the table's order."""

MODEL_SCHEME = "exp-rk4"
"""The model's own step."""

FORMER_SCHEME = "rk4-small-gain"
"""Classical RK4 with the former numerical-limit gain: the cost reference."""

ENERGY_TOLERANCE = 1e-9
"""Largest rise of the energy in one step [-, of the initial energy] still read as "never
rises" (the tolerance of ``tests/model/test_limits.py``'s energy test)."""


def _results(summaries: Summaries) -> Mapping[str, Any]:
    return summaries[_SOURCE]["results"]


def _pair(summaries: Summaries, value: Any, sep: str = " / ") -> str:
    names = list(_results(summaries)["contenders"])
    return sep.join(value(_results(summaries)["contenders"][n]) for n in names)


def _signed(x: float | None, digits: int) -> str:
    """A signed percentage; one more decimal below 0.01 %, no sign on a rounded zero."""
    if x is None:
        return "-"
    text = f"{x:+.{digits + 1 if abs(x) < 0.01 else digits}f}"
    return (text[1:] if float(text) == 0.0 else text) + " %"


def _diverged_at(row: Mapping[str, Any]) -> str:
    found = re.search(r"diverged at t = ([0-9.]+) s", row.get("error", ""))
    return f"diverges at {float(found.group(1)) * 1e3:.0f} ms" if found else "diverges"


def _peak(row: Mapping[str, Any]) -> str:
    if row.get("peak_h1ms") is None:
        return "-"
    return f"{row['peak_h1ms']:.3f} ({row['peak_h0.5ms']:.3f})"


def _vs_cvodes(row: Mapping[str, Any]) -> str:
    v = row.get("vs_cvodes")
    return _signed(v["J_window_error_percent"], 3) if isinstance(v, dict) else "-"


def _energy(x: float | str) -> str:
    if isinstance(x, str):
        return "diverges"
    if x <= ENERGY_TOLERANCE:
        return "never rises"
    return f"rises by {scientific(x, 1)} in one step"


def _limit_run(row: Mapping[str, Any]) -> str:
    r = row.get("h1ms")
    if not isinstance(r, dict):
        return "diverges"
    return (f"{scientific(r['position_error_m'], 1)} m, "
            f"{100 * r['pressure_rms_error_over_peak']:.2g} %")


def _cost(summaries: Summaries, name: str) -> str:
    rows = _results(summaries)["contenders"].values()
    if any(row[name].get("J_h1ms") is None for row in rows):
        return "-"
    walls = summaries[_SOURCE]["machine"]["timings"]["schemes"]
    ratios = sorted(walls[c][name]["cost_ratio"] for c in walls if name in walls[c])
    if not ratios:
        return "-"
    low, high = ratios[0], ratios[-1]
    return f"{low:.1f}" if f"{low:.1f}" == f"{high:.1f}" else f"{low:.1f} to {high:.1f}"


def _schemes(summaries: Summaries) -> str:
    r = _results(summaries)
    contenders = r["contenders"]
    first = next(iter(contenders.values()))
    names = [n for n in SCHEME_LABELS if n in first]
    rows = ["| scheme | at 1 ms | peak `|P_L|/P_s`, h (h/2) | J, h against h/2 | J against "
            f"CVODES, 0-{r['reference']['window_s']:g} s | every-limit run against CVODES at "
            "1 ms: positions, pressures (RMS over peak) | energy test | cost per step "
            "(simulator, wall time, machine-dependent) |", "|---|---|---|---|---|---|---|---|"]
    for name in names:
        label = SCHEME_LABELS[name].format(small=scientific(r["small_gain"], 1))
        row = first[name]
        stable = "stable" if row.get("J_h1ms") is not None else _diverged_at(row)
        limit = r["every_limit"][name]
        rows.append(
            f"| {label} | {stable} | {_pair(summaries, lambda c: _peak(c[name]))} | "
            f"{_pair(summaries, lambda c: _signed(c[name].get('J_h_vs_h2_percent'), 3))} | "
            + ("- | - | " if name == FORMER_SCHEME else
               f"{_pair(summaries, lambda c: _vs_cvodes(c[name]))} | {_limit_run(limit)} | ")
            + f"{_energy(limit['energy_max_rise_over_E0'])} | {_cost(summaries, name)} |")
    road = r["road"]
    pairs = " / ".join(contenders)
    return ("\n".join(rows) + f"\n\nRoad: square, {road['amplitude_m'] * 1e2:g} cm, "
            f"{road['frequency_Hz']:g} Hz, {road['duration_s']:g} s at "
            f"{road['h_s'] * 1e3:g} ms; relief gain {scientific(r['realistic_gain'], 1)} "
            f"(`sigma K_r h` = {r['sigma_K_h']:.1f}); pairs are {pairs}. Cost per step: over "
            f"classical RK4 at the former gain, medians of {r['repeats']} interleaved repeats "
            + machine_heading(summaries[_SOURCE], f"each contender's ratio").replace(
                "(wall times, ", "(") + ".")


def _peaks(summaries: Summaries) -> str:
    r = _results(summaries)
    c = r["contenders"]
    names = list(c)

    def peaks(scheme: str) -> str:
        return " and ".join(f"{c[n][scheme]['peak_h1ms']:.2f} for the {n}" for n in names)

    return (f"On the square road of Fig. 13b at {r['road']['amplitude_m'] * 1e2:g} cm the peak "
            f"`|P_L|/P_s` at {r['road']['h_s'] * 1e3:g} ms is {peaks(MODEL_SCHEME)}, against "
            f"{peaks(FORMER_SCHEME)} with the former gain {scientific(r['small_gain'], 1)}.")


def _cvodes(summaries: Summaries) -> str:
    r = _results(summaries)
    c = r["contenders"]
    ref = " / ".join(f"{c[n]['cvodes']['peak_window']:.3f}" for n in c)
    mine = " / ".join(f"{c[n][MODEL_SCHEME]['vs_cvodes']['peak_window']:.3f}" for n in c)
    return (f"CVODES gives peaks of {ref} `P_s` over its {r['reference']['window_s']:g} s "
            f"(the model: {mine}; the {r['road']['duration_s']:g} s peaks of the table come "
            f"from the jumps after {r['reference']['window_s']:g} s).")


def _timing(summaries: Summaries) -> str:
    s = summaries[_SOURCE]
    t = s["machine"]["timings"]["model_against_classical"]
    n = s["machine"]["repeats"]["model_against_classical"]
    kernels = s["results"]["timing"]["kernel"]
    names = list(t)

    def cell(name: str, path: str) -> str:
        e = t[name][path]
        old, new = list(e["us_per_step"].values())
        return f"{old:.3g}, {new:.3g}, {e['ratio']:.2f}"

    rows = [machine_heading(s, f"medians of {n} interleaved repeats"), "",
            "| path | " + " | ".join(f"{c}: today, model [us/step], ratio" for c in names) + " |",
            "|---" * (len(names) + 1) + "|",
            "| compiled simulator (CasADi's C, one run, states only) | "
            + " | ".join(cell(c, "simulator") for c in names) + " |",
            f"| batched cost runs (the lane kernel of tuning and the sweeps, "
            f"{'/'.join(sorted(set(kernels.values())))}, 8 runs) | "
            + " | ".join(cell(c, "cost_batch") for c in names) + " |"]
    return "\n".join(rows)


RELIEF_BLOCKS: tuple[Block, ...] = (
    Block("relief_schemes", (_SOURCE,), _schemes),
    Block("relief_peaks", (_SOURCE,), _peaks),
    Block("relief_cvodes", (_SOURCE,), _cvodes),
    Block("relief_timing", (_SOURCE,), _timing),
)
"""The blocks of docs/model.md's open relief."""
