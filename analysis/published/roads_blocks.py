"""The blocks of docs/roads.md: the square wave's switch points without a tolerance, the
ISO 8608 road's variance, spread and RMS per class, its generation time and its PSD check,
rendered from the summary of ``python -m model.verification roads``."""

from __future__ import annotations

from typing import Any, Mapping

from analysis.published.format import Block, Summaries, percent

__all__ = ["ROADS_BLOCKS"]


def _count(n: int) -> str:
    """An integer with a space between thousands, as the pages write them: ``2 000``."""
    return f"{n:,}".replace(",", " ")


def _results(summaries: Summaries) -> Mapping[str, Any]:
    return summaries["road_checks"]["results"]


def _switch_misses(summaries: Summaries) -> str:
    m = _results(summaries)["naive_switch_misses"]
    return (f"Without the tolerance, `floor(2 f t)` leaves {m['misses']} of the switch points "
            f"of {m['periods']} periods at {m['frequency_hz']:g} Hz (`dt = T/"
            f"{m['per_period']}`) on the old value (`test_naive_floor_would_miss_switches` "
            f"asserts that some are).")


def _iso_facts(summaries: Summaries) -> str:
    r = _results(summaries)
    share, spread = r["lowest_cosine_share"], r["correlation_spread"]
    rms = r["class_rms_m"]
    machine = summaries["road_checks"].get("machine", {})
    wall = machine.get("generation_time_s")
    lines = [
        f"* With {share['spacing']} bins and {_count(share['n_waves'])} cosines the lowest "
        f"cosine carries {percent(share['share'], 0)} % of the variance. Left/right sample "
        f"correlations of the heights over {spread['length_m'] / 1e3:g} km, {spread['seeds']} "
        f"seeds and {spread['n_waves']} cosines: standard deviation {spread['linear']:.2f} with "
        f"linear bins, {spread['log']:.2f} with log bins.",
        f"* RMS per track (log bins, 2 000 cosines): "
        f"{', '.join(f'{1e3 * rms[c]:.1f}' for c in sorted(rms))} mm for classes "
        f"{min(rms)}..{max(rms)}."]
    if isinstance(wall, (int, float)):
        lines.append(f"* Generating {machine['duration_s']:g} s at {1e3 * machine['dt_s']:g} ms "
                     f"with {_count(machine['n_waves'])} cosines (four wheels) took {wall:.2g} s "
                     f"(wall time, machine-dependent; the fastest of three, "
                     f"{summaries['road_checks']['date']}).")
    return "\n".join(lines)


def _psd_check(summaries: Summaries) -> str:
    p = _results(summaries)["psd"]
    roads = p["roads"]
    described = " and ".join(f"class {x['iso_class']} ({x['spacing']} bins)" for x in roads)

    def span(key: str, digits: int = 2) -> str:
        return (f"{min(x[key][0] for x in roads):.{digits}f} to "
                f"{max(x[key][1] for x in roads):.{digits}f}")

    rates = sorted(x["rate_correlation"] for x in roads)
    heights = _results(summaries)["height_correlation"]
    n_lo, n_hi = p["band"]
    waves = sorted({x["n_waves"] for x in roads})
    return (f"Check (`tests/model/roads/test_profiles.py`, measured by `python -m "
            f"model.verification roads`): {p['length_m'] / 1e3:g} km of {described}, "
            f"{' / '.join(_count(w) for w in waves)} cosines, sampled every {p['step_m']:g} m; "
            f"Welch (`nperseg` = {_count(p['nperseg'])}, i.e. "
            f"{1.0 / (p['nperseg'] * p['step_m']):g} cycle/m bins) "
            f"on the time signal converted to spatial frequency (`n = f/v`, `G_d = v G_t`). "
            f"Over {n_lo:g} to {n_hi:g} cycle/m, on all four wheels: mean ratio to `G_d(n)` "
            f"{span('mean_ratio')} (asserted within 10 %), octave means {span('octave_mean')} "
            f"(asserted within 25 %), single bins {span('single_bin')} (asserted within a "
            f"factor 1.5). Left/right correlation of the rates {rates[0]:.3f} to "
            f"{rates[-1]:.3f} (asserted < 0.1); of the heights, mean over "
            f"{heights['seeds']} seeds ({heights['length_m'] / 1e3:g} km, {heights['n_waves']} "
            f"cosines) {heights['mean']:.3f} (asserted < 0.1).")


ROADS_BLOCKS: tuple[Block, ...] = (
    Block("road_switch_misses", ("road_checks",), _switch_misses),
    Block("iso8608_facts", ("road_checks",), _iso_facts),
    Block("iso8608_psd_check", ("road_checks",), _psd_check),
)
"""The blocks of docs/roads.md."""
