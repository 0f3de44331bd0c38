"""The blocks of docs/model.md: the integrator study, the agreement with CVODES, the physical
limits and the static figures, rendered from the summary of ``python -m model.verification plant``; and
the seed-0 tuning with and without the limits, from the readings' summary."""

from __future__ import annotations

import math
from typing import Any, Mapping

from analysis.published.format import Block, Summaries, percent

__all__ = ["MODEL_BLOCKS", "grouped", "scientific", "STIFFNESS_LABELS"]

_SOURCE = "model_verification"

STIFFNESS_LABELS = {
    "passive": ("passive", "wheel hop"),
    "active_force": ("active, force loop (`tau_F` = 1 ms)", "the force loop, `1/tau_F + beta`"),
    "active_valve": ("active, valve closed (`x_v` = 0)",
                     "hydraulic stiffness against the wheel and seat masses"),
    "active_force_lag": ("active, force loop + valve lag", "")}
"""Row label and the origin of the largest eigenvalue of each plant of the stiffness table."""

_STIFFEST = {"passive": "the passive plant", "active_force": "the active plant's force loop",
             "active_valve": "the active plant with the valve closed",
             "active_force_lag": "the active plant's force loop with the valve lag"}

_CORNERS = ("z_s1", "z_s2", "z_s3", "z_s4", "z_us5")


def grouped(x: float, digits: int = 0) -> str:
    """A number with its thousands separated by spaces: ``5390.1`` -> ``"5 390"``.

    Parameters
    ----------
    x : float
        The number.
    digits : int
        Decimals shown.

    Returns
    -------
    str
        The text.
    """
    return f"{x:,.{digits}f}".replace(",", " ")


def scientific(x: float, digits: int = 2) -> str:
    """A number in the pages' scientific form: ``1.6645e9`` -> ``"1.66e9"``.

    Parameters
    ----------
    x : float
        The number (non-zero, finite).
    digits : int
        Decimals of the mantissa.

    Returns
    -------
    str
        ``mantissa e exponent`` without ``+`` or leading zeros.
    """
    exponent = math.floor(math.log10(abs(x)))
    mantissa = round(x / 10 ** exponent, digits)
    if abs(mantissa) >= 10:
        mantissa, exponent = mantissa / 10, exponent + 1
    return f"{mantissa:.{digits}f}e{exponent}"


def _figures(summaries: Summaries, part: str) -> Mapping[str, Any]:
    return summaries[_SOURCE]["results"][part]


def _derived(summaries: Summaries) -> str:
    s = _figures(summaries, "static")
    front, rear = s["tyre_loads_N"]
    return (f"Derived facts, tested in `tests/model/test_parameters.py`: the maximum force "
            f"`A_p P_s` = {grouped(s['max_force_N'])} N; the force slew rate at `P_L = 0` is "
            f"{scientific(s['slew_rate_N_s_per_m'])} N/s per metre of opening; the closed-valve "
            f"actuator is a stiff Maxwell element, `sigma A_p^2` = "
            f"{scientific(s['hydraulic_stiffness'])} N/m; static tyre loads {grouped(front)} N "
            f"(front) and {grouped(rear)} N (rear) with g = {s['gravity']:g} m/s^2.")


def _relief(summaries: Summaries) -> str:
    r = _figures(summaries, "relief")
    return (f"With these settings the onset is `w` = {r['band_Pa'] / 1e6:.2f} MPa wide and "
            f"`K_r` = {scientific(r['gain'], 1)} m^3/(s Pa) passes "
            f"{r['gain_l_min_per_MPa']:.1f} L/min per MPa. The relief adds the eigenvalue "
            f"`-sigma K_r` = -{r['eigenvalue_abs']:.0f} 1/s to the pressure equation: "
            f"`sigma K_r h` = {r['step_product']:.2f} at `h` = {r['step_s'] * 1e3:g} ms, where "
            f"RK4 needs less than {r['rk4_limit']:g}. A cross-port relief passing the valve's "
            f"full flow ({r['valve_flow_m3_s'] * 6e4:.1f} L/min at `P_s`) with a "
            f"{percent(r['override'], 0)} % override would have "
            f"{scientific(r['catalogue_gain'], 1)} m^3/(s Pa), {r['catalogue_ratio']:.1f} times "
            f"more, which RK4 at {r['step_s'] * 1e3:g} ms cannot integrate. A piston driven at "
            f"{r['piston_speed_m_s']:g} m/s against a shut valve is capped "
            f"{r['cap_per_speed_Pa'] / 1e6:.2f} MPa above `P_cr + w/2` (`A_p |v| / K_r`).")


def _stops(summaries: Summaries) -> str:
    s = _figures(summaries, "stops")
    roads = s["roads"]
    forces = " and ".join(f"{grouped(f / 1e3, 1)} kN at {d * 1e2:g} cm"
                          for d, f in zip(s["depths_m"], s["corner_force_N"]))

    def entered(key: str) -> str:
        r = roads[key]
        return (f"{r['penetration_m'] * 1e2:.1f} cm (suspension {r['suspension']}, tangent "
                f"stiffness {scientific(r['tangent_stiffness'], 1)} N/m, wheel mode `omega h` = "
                f"{r['omega_h']:.2f})")

    deepest = max(roads.values(), key=lambda r: r["tangent_stiffness"])
    below = "below" if deepest["tangent_stiffness"] < s["hydraulic_stiffness"] else "above"
    return (f"The corner stop's force is {forces} of penetration. On the largest road of "
            f"Fig. 13b (10 cm square at 0.1 Hz) the passive vehicle enters the stops by "
            f"{entered('sweep_passive')}, the active one with zero force commands by "
            f"{entered('sweep_active')}; on the run that hits every limit (below) "
            f"{entered('hard_run')}. The stiffest of these is {below} the hydraulic spring "
            f"`sigma A_p^2` = {scientific(s['hydraulic_stiffness'])} N/m the step already "
            f"integrates (`omega h` = {s['hydraulic_omega_h']:.2f} against the lightest wheel "
            f"at 1 ms).")


def _contact(summaries: Summaries) -> str:
    s = _figures(summaries, "static")
    loads = [grouped(x) for x in s["contact_N"]]
    front, rear = s["tyre_loads_N"]
    return (f"Static contact forces: {', '.join(loads[:3])} and {loads[3]} N (front left, front "
            f"right, rear left, rear right); without the seat (`Vehicle.static_tyre_loads`) "
            f"{grouped(front)} and {grouped(rear)} N.")


def _hard_run(summaries: Summaries) -> str:
    h = _figures(summaries, "hard_run")
    road, f = h["road"], h["flags"]
    return (f"The run: a {road['amplitude'] * 1e2:g} cm, {road['frequency']:g} Hz square road "
            f"for {road['duration']:g} s at {road['step_s'] * 1e3:g} ms with zero force commands; "
            f"valves saturated {percent(f['valve_saturated'], 0)} % of the time, reliefs open "
            f"{percent(f['relief_active'], 0)} %, stops {percent(f['on_stop'], 0)} %, a wheel "
            f"airborne {percent(f['airborne'], 0)} %. Against CVODES (tolerance {h['rtol']:g}) "
            f"the RK4 positions agree to {scientific(h['position_error'], 1)} m and the rates to "
            f"{scientific(h['rate_error'], 1)} m/s (peaks {h['position_peak']:.2f} m and "
            f"{h['rate_peak']:.1f} m/s), the pressures to {percent(h['pressure_error_ratio'])} % "
            f"of their peak.")


def _episodes(wheels: Mapping[str, Any]) -> str:
    spans = [(w["shortest_s"], w["longest_s"]) for w in wheels.values() if w["fraction"] > 0]
    low, high = min(a for a, _ in spans) * 1e3, max(b for _, b in spans) * 1e3
    return f"{low:.0f} ms" if round(low) == round(high) else f"{low:.0f} to {high:.0f} ms"


def _training_road(summaries: Summaries) -> str:
    t = _figures(summaries, "training_road")
    texts = {}
    for name in ("passive", "active"):
        r = t["runs"][name]
        touched = [k for k in ("relief_active", "on_stop") if r[k] > 0]
        air = [i for i, w in r["wheels"].items() if w["fraction"] > 0]
        texts[name] = (("no stop or relief is touched" if not touched else
                        "a stop or a relief is touched")
                       + f", wheels {' and '.join(air)} leave the road for "
                       f"{_episodes(r['wheels'])} after each drop, {percent(r['airborne'])} % of "
                       f"the time")
    if texts["passive"] == texts["active"]:
        parts = [f"passive and active with zero force commands alike: {texts['passive']}"]
    else:
        parts = [f"passive: {texts['passive']}",
                 f"active with zero force commands: {texts['active']}"]
    contact = t["static_contact_N"][2:]
    kick = t["drop_tyre_force_N"][2]
    change = t["passive_cost_change"]
    return ("Training road (1 cm square, 0.3334 Hz, three periods): " + "; ".join(parts)
            + f". A {t['drop_m'] * 1e2:g} cm drop unloads a tyre by `k_t` x "
            f"{t['drop_m'] * 1e2:g} cm = {kick / 1e3:.1f} kN against "
            f"{min(contact) / 1e3:.1f}-{max(contact) / 1e3:.1f} kN of static load at the rear. "
            f"The passive J changes by {scientific(change, 1)} (relative) with lift-off on.")


def _seed0(summaries: Summaries) -> str:
    runs = summaries["readings_seed0"]["results"]["runs"]
    on, off = runs["main"]["outputs"], runs["limits_off"]["outputs"]

    def row(outputs: Mapping[str, Any]) -> str:
        return ", ".join(percent(outputs[o]["ise_reduction"], 2) for o in _CORNERS)

    gap = max(abs(on[o]["ise_reduction"] - off[o]["ise_reduction"]) for o in on)
    return (f"The main job's seed-0 run (`python -m tuning.abc`) reduces the ISE on the training "
            f"road by {row(on)} % (z_s1..z_s4, z_us5) with the limits on and by {row(off)} % "
            f"with all three off; over every output (roll and pitch too) the two differ by at "
            f"most {100 * gap:.2f} percentage points.")


def _stiffness(summaries: Summaries) -> str:
    s = _figures(summaries, "stiffness")
    rows = ["| plant at rest | largest `|lambda|` of the Jacobian | RK4 stability limit "
            "`2.785/|lambda|` |", "|---|---|---|"]
    for name, (label, origin) in STIFFNESS_LABELS.items():
        p = s["plants"].get(name)
        if p is None:
            continue
        big = p["largest_eigenvalue_abs"]
        value = grouped(big) if big >= 1000 else f"{big:.3g}"
        limit = p["rk4_step_limit_s"] * 1e3
        rows.append(f"| {label} | {value} 1/s{f' ({origin})' if origin else ''} | "
                    f"{limit:.3g} ms |")
    return ("\n".join(rows) + f"\n\nThe step of the training road, "
            f"{s['step_s'] * 1e3:.4f} ms, is {percent(s['step_fraction_of_limit'], 0)} % of the "
            f"stability limit of the stiffest mode, {_STIFFEST[s['stiffest']]}.")


def _step_errors(summaries: Summaries) -> str:
    e = _figures(summaries, "step_errors")
    runs = e["runs"]

    def cell(row: Mapping[str, Any], key: str = "position_error") -> str:
        value = row.get(key)
        if value is None:
            return "unstable" if key == "position_error" else "-"
        return f"{value:.2g} N" if key == "force_error_N" else scientific(value, 1)

    rows = ["| h [ms] | passive | active, zero force command | active + linear corner "
            "feedback | force error (feedback) |", "|---|---|---|---|---|"]
    for i, h in enumerate(e["steps_s"]):
        rows.append(f"| {h * 1e3:.2f} | {cell(runs['passive'][i])} | {cell(runs['active'][i])} "
                    f"| {cell(runs['feedback'][i])} | {cell(runs['feedback'][i], 'force_error_N')} |")
    at = min(range(len(e["steps_s"])), key=lambda i: abs(e["steps_s"][i] - 1e-3))
    worst = max(runs[n][at]["position_error"] for n in runs
                if runs[n][at]["position_error"] is not None)
    return ("\n".join(rows) + f"\n\nAt h = {e['steps_s'][at] * 1e3:.4f} ms the largest "
            f"displacement error is {scientific(worst, 1)} of the response.")


def _codegen(summaries: Summaries) -> str:
    g = _figures(summaries, "codegen")
    sizes = [f"{b / 1e3:.0f} kB for {grouped(n)} steps" for n, b in zip(g["steps"], g["bytes"])]
    return ("The C source of the active chunk is " + ", ".join(sizes[:-1])
            + f" and {sizes[-1]}: the loop is not unrolled.")


def _memory(summaries: Summaries) -> str:
    m = _figures(summaries, "memory")
    return (f"Within the limit of that message, {m['limit_gib']:g} GiB, `--plant both` "
            f"({m['values_per_sample']} values a sample) can last "
            f"{grouped(math.floor(m['longest_duration_s']))} s at {m['step_s'] * 1e3:g} ms.")


MODEL_BLOCKS: tuple[Block, ...] = (
    Block("model_derived", (_SOURCE,), _derived),
    Block("model_relief", (_SOURCE,), _relief),
    Block("model_stops", (_SOURCE,), _stops),
    Block("model_contact", (_SOURCE,), _contact),
    Block("model_hard_run", (_SOURCE,), _hard_run),
    Block("model_training_road", (_SOURCE,), _training_road),
    Block("model_seed0_limits", ("readings_seed0",), _seed0),
    Block("model_stiffness", (_SOURCE,), _stiffness),
    Block("model_step_errors", (_SOURCE,), _step_errors),
    Block("model_codegen", (_SOURCE,), _codegen),
    Block("model_memory", (_SOURCE,), _memory),
)
"""The blocks of docs/model.md."""
