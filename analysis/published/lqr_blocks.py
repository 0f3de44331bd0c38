"""The blocks of docs/lqr.md: the linearised plants' sizes and modes, and the Bryson LQR
against the passive vehicle on the training road, each rendered from the summaries of its
experiments."""

from __future__ import annotations

from typing import Any, Mapping, Sequence

from analysis.published.format import Block, Summaries, percent

__all__ = ["LQR_BLOCKS", "MODE_NAMES", "BODY_COORDINATES", "eigenvalue_text"]

MODE_NAMES = {"z_c": "body heave", "pitch": "body pitch", "roll": "body roll",
              "z_us5": "seat", "z_us1": "wheel hop FL", "z_us2": "wheel hop FR",
              "z_us3": "wheel hop RL", "z_us4": "wheel hop RR"}
"""Name of a mode by its dominant coordinate."""

BODY_COORDINATES = ("z_c", "pitch", "roll")
"""Coordinates whose modes are the body's."""

_PLANTS = (("passive", "passive"), ("active_force", "active, force actuator"),
           ("active_valve", "active, valve actuator"),
           ("active_force_lag", "active, force actuator with the valve lag (`--valve-lag`)"))

_CORNERS = ("z_s1", "z_s2", "z_s3", "z_s4", "z_us5")


def eigenvalue_text(eigenvalue: Sequence[float]) -> str:
    """An eigenvalue as the pages write it: ``-1.113 +- 6.085j`` or ``-1001``.

    Parameters
    ----------
    eigenvalue : sequence of float
        ``[real, imag]`` [1/s], the imaginary part >= 0.

    Returns
    -------
    str
        Four significant digits each.
    """
    re, im = eigenvalue
    return f"{re:.4g} +- {im:.4g}j" if im else f"{re:.4g}"


def _plants(summaries: Summaries) -> Mapping[str, Any]:
    return summaries["linear_plants"]["results"]["plants"]


def _sizes(summaries: Summaries) -> str:
    plants = _plants(summaries)
    parts = [f"{label}: {p['states']} states, {p['inputs']} inputs, {p['outputs']} outputs"
             for key, label in _PLANTS if (p := plants.get(key))]
    return "Linearised at rest: " + "; ".join(parts) + "."


def _passive_modes(summaries: Summaries) -> str:
    rows = ["| mode | eigenvalue [1/s] | f_n [Hz] | zeta | dominant (share) |",
            "|---|---|---|---|---|"]
    for m in _plants(summaries)["passive"]["modes"]:
        rows.append(f"| {MODE_NAMES.get(m['dominant'], m['dominant'])} | "
                    f"{eigenvalue_text(m['eigenvalue'])} | {m['frequency_hz']:.3f} | "
                    f"{m['damping']:.3f} | {m['dominant']} ({m['share']:.2f}) |")
    return "\n".join(rows)


def _damping_range(modes: Sequence[Mapping[str, Any]]) -> str:
    zetas = [m["damping"] for m in modes if m["dominant"] in BODY_COORDINATES]
    return f"{min(zetas):.2f} to {max(zetas):.2f}"


def _active_modes(summaries: Summaries) -> str:
    plants = _plants(summaries)
    active = plants["active_force"]["modes"]
    real = sum(1 for m in active if m["dominant"] in BODY_COORDINATES and not m["eigenvalue"][1])
    pressure = [m for m in active if m["dominant"].startswith("p_L")]
    reals = sorted(m["eigenvalue"][0] for m in pressure)
    where = (f"{reals[0]:.4g}" if f"{reals[0]:.4g}" == f"{reals[-1]:.4g}"
             else f"{reals[0]:.4g} to {reals[-1]:.4g}")
    return (f"Active force-actuator plant at rest: the modes dominated by a body coordinate "
            f"(z_c, pitch, roll) have damping ratios {_damping_range(active)} ({real} of them "
            f"real), against {_damping_range(plants['passive']['modes'])} for the passive "
            f"plant; the {len(pressure)} modes dominated by a load pressure sit at {where} 1/s.")


def _training_road(summaries: Summaries) -> str:
    case = summaries["lqr_training_road"]["results"]["cases"]["square"]
    p, q = case["passive"], case["LQR"]

    def reduction(a: float, b: float) -> str:
        return f"{percent(1.0 - b / a)} %"

    rows = ["| signal | ISE passive [m^2 s] | ISE LQR | reduction | peak passive [m] | peak LQR "
            "| reduction |", "|---|---|---|---|---|---|---|"]
    for o in _CORNERS:
        ise, peak = f"{o} ISE [m^2 s]", f"{o} peak [m]"
        label = "z_us5 (seat)" if o == "z_us5" else o
        rows.append(f"| {label} | {p[ise]:.3e} | {q[ise]:.3e} | {reduction(p[ise], q[ise])} | "
                    f"{p[peak]:.4f} | {q[peak]:.4f} | {reduction(p[peak], q[peak])} |")
    sums = [sum(r[f"{o} ISE [m^2 s]"] for o in _CORNERS) for r in (p, q)]
    rows.append(f"| sum of the five | {sums[0]:.3e} | {sums[1]:.3e} | "
                f"{reduction(*sums)} | | | |")

    def largest(row: Mapping[str, float], pattern: str, n: int) -> float:
        return max(row[pattern.format(i)] for i in range(1, n + 1))

    table = ["| measure | passive | LQR | change |", "|---|---|---|---|"]
    for label, key in (("body acceleration RMS [m/s^2]", "body acc RMS"),
                       ("body acceleration, Wk-weighted RMS", "body acc Wk RMS"),
                       ("seat acceleration RMS [m/s^2]", "seat acc RMS"),
                       ("seat acceleration, Wk-weighted RMS", "seat acc Wk RMS")):
        table.append(f"| {label} | {p[key]:.3f} | {q[key]:.3f} | "
                     f"{percent(q[key] / p[key] - 1.0)} % |")
    travel = [largest(r, "travel {} peak [m]", 4) for r in (p, q)]
    table.append(f"| peak suspension deflection 1-4 [m] | {travel[0]:.4f} | {travel[1]:.4f} | "
                 f"{percent(travel[1] / travel[0] - 1.0)} % |")
    tyre = [largest(r, "tyre {} peak ratio", 4) for r in (p, q)]
    table.append(f"| peak dynamic tyre load / static | {tyre[0]:.3f} | {tyre[1]:.3f} | "
                 f"{percent(tyre[1] / tyre[0] - 1.0)} % |")
    table.append(f"| largest actuator force [N] | - | {largest(q, 'F{} peak [N]', 5):.0f} | "
                 f"{percent(largest(q, 'F{} peak / A_p P_s', 5), 0)} % of `A_p P_s` |")
    table.append(f"| valve saturated / sqrt floor / relief open | - | "
                 f"{percent(q['valve saturated'])} % / {percent(q['sqrt floor'])} % / "
                 f"{percent(q['relief open'])} % | |")
    return "\n".join(rows) + "\n\n" + "\n".join(table)


LQR_BLOCKS: tuple[Block, ...] = (
    Block("linear_sizes", ("linear_plants",), _sizes),
    Block("passive_modes", ("linear_plants",), _passive_modes),
    Block("active_modes", ("linear_plants",), _active_modes),
    Block("lqr_training_road", ("lqr_training_road",), _training_road),
)
"""The blocks of docs/lqr.md."""
