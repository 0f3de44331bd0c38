"""The blocks of docs/results.md and docs/sweeps.md on the runs without the physical limits:
the load pressure on Fig. 13b, the passive J under the largest roll torque, the Bryson LQR
on the spring sweep and the literal valve-actuator tuning without the relief valve, each
rendered from the summary of the ``limits_off`` experiment."""

from __future__ import annotations

from typing import Any, Mapping, Sequence

from analysis.published.format import Block, Summaries

__all__ = ["LIMITS_BLOCKS", "first_above", "centimetres"]

_OPTIONS = "`--set relief_on=0 --set stops_on=0 --set lift_off_on=0 --no-force-bound`"

_NAMES = {"ABCF": "ABCF (the main job, seed 0)", "LQR": "the Bryson LQR"}


def first_above(values: Sequence[float], series: Sequence[float | None], bound: float
                ) -> float | None:
    """The first swept value at which ``series`` exceeds ``bound``.

    Parameters
    ----------
    values : sequence of float
        The swept values, in order.
    series : sequence of float or None
        A measure at each value (None where not finite).
    bound : float
        The threshold, in the measure's unit.

    Returns
    -------
    float or None
        The value, None if the series never exceeds the bound.
    """
    for v, s in zip(values, series):
        if s is not None and s > bound:
            return v
    return None


def centimetres(x: float) -> str:
    """A road amplitude in centimetres: ``0.03`` -> ``"3 cm"``.

    Parameters
    ----------
    x : float
        The amplitude [m].

    Returns
    -------
    str
        At most two decimals.
    """
    return f"{100.0 * x:.2f}".rstrip("0").rstrip(".") + " cm"


def _thousands(x: float) -> str:
    """A whole number with thin groups of three: ``1220`` -> ``"1 220"``."""
    return f"{x:,.0f}".replace(",", " ")


def _sweeps(summaries: Summaries) -> Mapping[str, Any]:
    return summaries["limits_off"]["results"]["sweeps"]


def _rejected(sweep: Mapping[str, Any]) -> str:
    runs = len(sweep["values"]) * len(sweep["contenders"])
    rejected = sum(c["rejected"] for c in sweep["contenders"].values())
    return f"{rejected} of {runs} runs rejected"


def _pressure(summaries: Summaries) -> str:
    sweep = _sweeps(summaries)["fig13b"]
    values = sweep["values"]
    parts = []
    for name in ("ABCF", "LQR"):
        ratios = sweep["contenders"][name]["pressure_ratio"]
        start = first_above(values, ratios, 1.0)
        where = (f"above the supply from {centimetres(start)}" if start is not None
                 else "never above the supply")
        parts.append(f"{_NAMES[name]} {where}, up to {max(ratios):.2f} `P_s` at "
                     f"{centimetres(values[ratios.index(max(ratios))])}")
    return (f"With the relief valve, the stops, lift-off and the force bound switched off "
            f"({_OPTIONS}), on the square road of Fig. 13b (1 cm to 10 cm) the largest load "
            f"pressure `|P_L|` of the active vehicles is: {'; '.join(parts)} "
            f"({_rejected(sweep)}: a run above `P_s` is kept and counted).")


def _valve(summaries: Summaries) -> str:
    valve = summaries["limits_off"]["results"]["literal_valve"]
    return (f"- `--literal --actuator valve` without the relief valve (`--set relief_on=0`, "
            f"seed 0): {valve['rejected']} of {_thousands(valve['closed_loop_simulations'])} "
            f"simulations rejected, {_thousands(valve['overpressure'])} with the load pressure "
            f"above `P_s`; the final run's load pressure peaks at "
            f"{valve['final_pressure_ratio']:.2f} `P_s`.")


def _ratios(sweep: Mapping[str, Any], name: str) -> list[float | None]:
    passive = sweep["contenders"]["passive"]["J"]
    return [None if a is None or p is None or p <= 0 else a / p
            for a, p in zip(sweep["contenders"][name]["J"], passive)]


def _sweeps_then(summaries: Summaries) -> str:
    sweeps = _sweeps(summaries)
    b, c, spring = sweeps["fig13b"], sweeps["fig13c"], sweeps["spring"]
    start = min(v for v in (first_above(b["values"], b["contenders"][n]["pressure_ratio"], 1.0)
                            for n in ("ABCF", "LQR")) if v is not None)
    torque = c["values"][-1]
    passive_j = c["contenders"]["passive"]["J"][-1]
    ratios = _ratios(spring, "LQR")
    above = [(v, r) for v, r in zip(spring["values"], ratios) if r is not None and r > 1.0]
    if above:
        lo = min(r for _, r in above)
        hi = max(r for _, r in above)
        lqr = (f"the Bryson LQR's J is {lo:.1f} to {hi:.1f} times passive's at spring factors "
               f"{above[0][0]:.2f} to {above[-1][0]:.2f}, below passive's at every other factor")
    else:
        lqr = "the Bryson LQR's J stays below passive's at every spring factor"
    return (f"The same runs today with the limits and the force bound switched off ({_OPTIONS}; "
            f"the main job's ABCF, seed 0, and the Bryson LQR at `A_p P_s`): on Fig. 13b the "
            f"load pressure of an active vehicle exceeds `P_s` from {centimetres(start)} "
            f"({_rejected(b)}); under the {_thousands(torque)} N m roll torque the passive J "
            f"is {passive_j:.1f} m^2; {lqr}.")


LIMITS_BLOCKS: tuple[Block, ...] = (
    Block("fig13_limits_off", ("limits_off",), _pressure),
    Block("valve_relief_off", ("limits_off",), _valve),
    Block("sweeps_limits_off", ("limits_off",), _sweeps_then),
)
"""The blocks of the runs without the physical limits."""
