"""The blocks of docs/comparison.md's and docs/sweeps.md's "Start at rest": an ABCF whose ZE
centres are not 0, its rest offset, its start-up from the zero state and what the start
changes in the sweeps' J, rendered from the summary ``rest_start``
(:func:`analysis.published.analysis_summaries.rest_start`)."""

from __future__ import annotations

from typing import Any, Mapping

from analysis.published.format import Block, Summaries, percent

__all__ = ["REST_BLOCKS", "SWEEP_LABELS"]

_NAME = "rest_start"

SWEEP_LABELS = {"fig13a": "Fig. 13a", "fig13b": "Fig. 13b", "fig13c": "Fig. 13c",
                "fig13d": "Fig. 13d", "spring": "the spring sweep"}
"""How the pages name a sweep of ``start_effect.json``."""


def _results(summaries: Summaries) -> Mapping[str, Any]:
    return summaries[_NAME]["results"]


def _mm(x: float) -> str:
    return f"{x * 1e3:.2f}"


def _signed(x: float) -> str:
    return f"{'+' if x >= 0 else '-'}{percent(abs(x), 2)}"


def _comparison_rest(summaries: Summaries) -> str:
    r = _results(summaries)
    rest, zero = r["rest"], r["zero"]
    p = rest["peak_m"]
    c4 = ", ".join(f"{c:.1f}" for c in r["c4"])
    front, rear = max(p["z_s1"], p["z_s2"]), max(p["z_s3"], p["z_s4"])
    return (f"An ABCF whose ZE centres are not 0 (seed 0 of `python -m tuning.abc --structure "
            f"free`: `c4` = {c4} N for the controllers 1-5) rests off zero by {_mm(front)} mm at "
            f"the front corners, {_mm(rear)} mm at the rear and {_mm(p['z_us5'])} mm at the "
            f"seat. Over the first {rest['duration_s']:g} s of `roll_torque` (before its torque "
            f"step), started from the zero state its largest actuator force is "
            f"{zero['force_peak_N']:.0f} N and its peak seat acceleration "
            f"{zero['seat_acc_peak_m_s2']:.2f} m/s^2; from its rest, {rest['force_peak_N']:.0f} N "
            f"(its constant force at zero error) and {rest['seat_acc_peak_m_s2']:.2f} m/s^2.")


def _sweeps_rest(summaries: Summaries) -> str:
    r = _results(summaries)
    offset = max(r["rest"]["peak_m"].values())
    parts = [f"{_signed(s['min'])} to {_signed(s['max'])} % on {SWEEP_LABELS.get(n, n)}"
             for n, s in r["sweeps"].items()]
    settled = all(s["all_at_rest"] for s in r["sweeps"].values())
    return (f"The ABCF of seed 0 of `python -m tuning.abc --structure free` (its ZE centres "
            f"not 0) rests up to {_mm(offset)} mm off zero. With the default sweep settings, J "
            f"from its rest differs from J from the zero state by " + ", ".join(parts)
            + f" ({'every point settled' if settled else 'not every point settled'}).")


REST_BLOCKS: tuple[Block, ...] = (
    Block("comparison_rest_start", (_NAME,), _comparison_rest),
    Block("sweeps_rest_start", (_NAME,), _sweeps_rest),
)
"""The blocks of the "Start at rest" sections of docs/comparison.md and docs/sweeps.md."""
