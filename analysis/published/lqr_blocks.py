"""The blocks of docs/lqr.md: the linearised plants' sizes and modes, the Bryson LQR
against the passive vehicle on the training road, and the linearisation check and design
facts of ``python -m analysis.lqr_facts`` (stability, gain structure, closed-loop poles,
design variants), each rendered from the summaries of its experiments."""

from __future__ import annotations

from typing import Any, Mapping, Sequence

from analysis.published.format import Block, Summaries, percent

__all__ = ["LQR_BLOCKS", "MODE_NAMES", "BODY_COORDINATES", "eigenvalue_text", "sci",
           "VARIANT_LABELS"]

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


def sci(x: float, digits: int = 2) -> str:
    """A number as the pages write gains and costs: ``-3.0e4``, ``8.54e-4``.

    Parameters
    ----------
    x : float
        The number.
    digits : int
        Significant digits.

    Returns
    -------
    str
        Mantissa and a plain exponent (``e4``, ``e-4``).
    """
    mantissa, exponent = f"{x:.{digits - 1}e}".split("e")
    return f"{mantissa}e{int(exponent)}"


VARIANT_LABELS = (("default", "default"),
                  ("hrovat", "Hrovat set only (no heave/seat/angle weights)"),
                  ("heave_seat_0.005", "`heave = seat = 0.005`"),
                  ("force_500", "`force = 500`"), ("force_2000", "`force = 2000`"),
                  ("friction", "`friction=True`"), ("full", '`model="full"`'))
"""Row label of each design variant of :data:`analysis.linear.facts.DESIGN_VARIANTS`."""


def _facts(summaries: Summaries) -> Mapping[str, Any]:
    return summaries["lqr_facts"]["results"]


def _bump_check(summaries: Summaries) -> str:
    b = _facts(summaries)["bump"]
    rel, rest, halving = b["relative_difference"], b["remainder"], b["halving_ratio"]
    return (f"A {b['amplitude_m'] * 1e3:g} mm one-sided bump gives the same `z_c` and pitch on "
            f"the nonlinear simulator and on the ZOH-discretised linear model within "
            f"{sci(rel['z_c'])} and {sci(rel['pitch'])} of the peak; at half the height the "
            f"difference is smaller by a factor {halving['z_c']:.3f} (`z_c`) and "
            f"{halving['pitch']:.3f} (pitch), and extrapolated to zero amplitude the remainder "
            f"is {sci(rest['z_c'])} / {sci(rest['pitch'])} of the peak.")


def _design_stability(summaries: Summaries) -> str:
    f = _facts(summaries)
    s, v = f["stability"], f["variants"]
    fr, pas = v["friction"], v["passive"]
    worse = fr["ise"] / pas["ise"] - 1.0
    ms = s["sample_time_s"] * 1e3
    return "\n".join([
        f"- Reduced model: the force loop ({s['force_loop_rate']:.0f} 1/s) is "
        f"{s['force_loop_rate'] / s['design_fastest_pole']:.0f} times faster than the fastest "
        f"closed-loop pole (|p| = {s['design_fastest_pole']:.0f} 1/s).",
        f"- `model=\"full\"`: a force-loop pole at {sci(s['full_design_fastest_real'])} 1/s; "
        f"sampled and held at {ms:g} ms the largest |z| is {s['full_design_sampled_z_max']:.1f}; "
        f"on the nonlinear plant (training road) seat acceleration RMS "
        f"{v['full']['acc_seat_rms']:.1f} m/s^2.",
        f"- `friction=True`: on the nonlinear plant seat acceleration RMS "
        f"{fr['acc_seat_rms']:.1f} m/s^2, valves saturated {percent(fr['valve_saturated'], 0)} % "
        f"of the time, ISE {percent(abs(worse), 0)} % "
        f"{'*worse*' if worse > 0 else 'better'} than passive.",
        f"- The reduced gain on the full 21-state plant with friction: every continuous pole "
        f"with real part <= {s['full_plant_real_max']:.3g} 1/s, sampled and held at {ms:g} ms "
        f"<= {s['full_plant_sampled_real_max']:.3g} 1/s."])


def _wheel_heaves(summaries: Summaries) -> str:
    v = _facts(summaries)["variants"]
    a, d = v["wheel_heaves"], v["default"]
    return (f"Absolute wheel heaves fed back (same K), on the training road: ISE "
            f"{sci(a['ise'], 3)} instead of {sci(d['ise'], 3)} m^2 s, body acceleration RMS "
            f"{a['acc_body_rms']:.3f} instead of {d['acc_body_rms']:.3f} m/s^2.")


def _term(coefficient: float, name: str, first: bool) -> str:
    text = sci(abs(coefficient))
    sign = ("-" if coefficient < 0 else "") if first else ("- " if coefficient < 0 else "+ ")
    return f"{sign}{text} {name}"


def _gain_structure(summaries: Summaries) -> str:
    f = _facts(summaries)
    g = f["gain"]
    row = g["first_row"]
    terms = " ".join(_term(c, n, k == 0) for k, (n, c) in enumerate(row.items()))
    heave, rate = [abs(x) for x in g["heave"]], [abs(x) for x in g["heave_rate"]]
    seat = " ".join((_term(g["seat_body"], "z_s5", True), _term(g["seat_heave"], "z_us5", False),
                     _term(g["seat_rate"], "v_us5", False)))
    seat_mode = [m for m in f["closed_loop_modes"] if m["dominant"] == "z_us5"]
    moved = (f"; the seat mode moves from {f['passive_seat_hz']:.1f} Hz to "
             f"{seat_mode[0]['frequency_hz']:.1f} Hz" if seat_mode else "")
    roll_arm, pitch_arm = g["seat_arms"]
    return "\n".join([
        f"- corners 1-4: `F_d1 = {terms} + ...`; over the four corners "
        f"{sci(min(heave))} to {sci(max(heave))} N/m and {sci(min(rate))} to {sci(max(rate))} "
        f"N s/m in heave, tyre-deflection gains up to {sci(g['tyre_max'])} N/m, wheel-rate gains "
        f"up to {g['wheel_rate_max']:.0f} N s/m;",
        f"- seat actuator: `F_d5 = {seat} + ...`, its roll and pitch gains "
        f"{sci(g['seat_body'])} times {g['seat_roll_arm']:.3f} m and {g['seat_pitch_arm']:.3f} m "
        f"(the seat's arms: {roll_arm:.3f} m, {pitch_arm:.3f} m); the `z_us5` gain is "
        f"{percent(abs(g['seat_heave']) / g['seat_spring'], 0)} % of the "
        f"{g['seat_spring'] / 1e3:.0f} kN/m seat spring{moved}."])


_POLE_NAMES = {"z_c": "heave", "pitch": "pitch", "roll": "roll", "z_us5": "seat",
               "z_us1": "wheel FL", "z_us2": "wheel FR", "z_us3": "wheel RL",
               "z_us4": "wheel RR"}


def _closed_loop_poles(summaries: Summaries) -> str:
    rows = ["| pole [1/s] | f_n [Hz] | zeta | dominant (participation) |", "|---|---|---|---|"]
    for m in _facts(summaries)["closed_loop_modes"]:
        rows.append(f"| {eigenvalue_text(m['eigenvalue'])} | {m['frequency_hz']:.3f} | "
                    f"{m['damping']:.3f} | {_POLE_NAMES.get(m['dominant'], m['dominant'])} "
                    f"({m['share']:.2f}) |")
    return "\n".join(rows)


def _variants(summaries: Summaries) -> str:
    v = _facts(summaries)["variants"]
    rows = ["| design | ISE [m^2 s] | acc_body RMS | acc_seat RMS | F max [N] |",
            "|---|---|---|---|---|"]
    for key, label in VARIANT_LABELS:
        r = v[key]
        seat = f"{r['acc_seat_rms']:.3g}" if r["acc_seat_rms"] >= 1 else \
            f"{r['acc_seat_rms']:.3f}"
        rows.append(f"| {label} | {sci(r['ise'], 3)} | {r['acc_body_rms']:.3f} | {seat} | "
                    f"{r['force_max']:.0f} |")
    return "\n".join(rows)


LQR_BLOCKS: tuple[Block, ...] = (
    Block("linear_sizes", ("linear_plants",), _sizes),
    Block("passive_modes", ("linear_plants",), _passive_modes),
    Block("active_modes", ("linear_plants",), _active_modes),
    Block("lqr_training_road", ("lqr_training_road",), _training_road),
    Block("lqr_bump_check", ("lqr_facts",), _bump_check),
    Block("lqr_design_stability", ("lqr_facts",), _design_stability),
    Block("lqr_wheel_heaves", ("lqr_facts",), _wheel_heaves),
    Block("lqr_gain_structure", ("lqr_facts",), _gain_structure),
    Block("lqr_closed_loop_poles", ("lqr_facts",), _closed_loop_poles),
    Block("lqr_variants", ("lqr_facts",), _variants),
)
"""The blocks of docs/lqr.md."""
