"""The blocks of docs/tuning.md: the ranges of the controlled points on the training road
(what the input gains are chosen against) and the wall time of the published five-seed run,
rendered from the summaries of the ``training_road_ranges`` and ``main_seeds`` experiments
(:func:`analysis.published.tuning_summaries.training_road_ranges`,
:func:`analysis.published.tuning_summaries.seeds_run`)."""

from __future__ import annotations

from analysis.published.format import Block, Summaries

__all__ = ["TUNING_BLOCKS", "SEAT_POINT", "FRONT_POINTS"]

SEAT_POINT = "z_us5"
"""The seat's controlled point; the others are the body points."""

FRONT_POINTS = ("z_s1", "z_s2")
"""The front body points (front left, front right)."""


def _sci(x: float) -> str:
    mantissa, exponent = f"{x:.1e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def _ranges(summaries: Summaries) -> str:
    r = summaries["training_road_ranges"]["results"]
    passive, tuned = r["passive"], r["tuned"]
    body = [p for p in passive if p != SEAT_POINT]
    peak = max(passive[p]["peak_m"] for p in body)
    front = max(passive[p]["rate_peak_m_s"] for p in FRONT_POINTS)
    rear = max(passive[p]["rate_peak_m_s"] for p in body if p not in FRONT_POINTS)
    ises = [passive[p]["ise_m2s"] for p in passive]
    tuned_peak = max(tuned[p]["peak_m"] for p in body)
    return (f"On the training road (three periods of the 1 cm square wave) the passive body "
            f"points z_s1..z_s4 peak at {100 * peak:.1f} cm and the seat z_us5 at "
            f"{100 * passive[SEAT_POINT]['peak_m']:.1f} cm; with the main job's tuned centres "
            f"the body points stay within {100 * tuned_peak:.1f} cm and the seat within "
            f"{100 * tuned[SEAT_POINT]['peak_m']:.1f} cm. The passive body points' rates peak "
            f"at {front:.2f} m/s at the front (z_s1, z_s2) and {rear:.2f} m/s at the rear, "
            f"the seat's at {passive[SEAT_POINT]['rate_peak_m_s']:.2f} m/s. The passive ISE of "
            f"the five controlled points is {_sci(min(ises))} to {_sci(max(ises))} m^2 s, so "
            f"that "
            f"`1/(1+f)` of the raw ISE is above {1.0 / (1.0 + max(ises)):.4f} for every "
            f"candidate no worse than the passive vehicle.")


def _seeds_wall_time(summaries: Summaries) -> str:
    s = summaries["main_seeds"]
    wall = s["machine"]["experiment_wall_time_s"]
    seeds = s["results"]["seeds"]
    return (f"Measured on the published run of the main job over seeds {seeds[0]}-{seeds[-1]} "
            f"(default budget and workers): {wall:.0f} s for the whole "
            f"command (wall time, machine-dependent: {s['versions']['platform']}, "
            f"{s['date']}).")


TUNING_BLOCKS: tuple[Block, ...] = (
    Block("training_road_ranges", ("training_road_ranges",), _ranges),
    Block("main_seeds_wall_time", ("main_seeds",), _seeds_wall_time),
)
"""The blocks of docs/tuning.md."""
