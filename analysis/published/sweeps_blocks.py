"""The blocks of docs/sweeps.md and of docs/results.md's Fig. 13 section: every sweep of
``python -m analysis.sweeps --abc SEEDS --lqr LQR_SEEDS`` over the main job's and the tuned
LQR's seeds, rendered from the summary ``sweeps_main``
(:func:`analysis.published.summaries.sweeps_over_seeds`)."""

from __future__ import annotations

from typing import Any, Mapping, Sequence

from analysis.published.format import Block, Summaries, percent

__all__ = ["SWEEPS_BLOCKS", "FIG13", "CAPACITY", "UNCERTAINTY", "MEET_TOLERANCE"]

FIG13 = ("fig13a", "fig13b", "fig13c", "fig13d")
"""The paper's Fig. 13 panels, in their order."""

CAPACITY = ("valve", "supply")
"""The valve-capacity sweeps."""

UNCERTAINTY = ("spring", "damper", "actuator", "friction")
"""The parametric uncertainty sweeps on the training road."""

MEET_TOLERANCE = 0.06
"""Largest difference of J / J_passive [-] between the contenders for them to "meet"."""

_NAME = "sweeps_main"
_ACTIVE = ("ABCF", "LQR", "LQR-Bryson")
_SHOWN = {"ABCF": "ABCF", "LQR": "the tuned LQR", "LQR-Bryson": "the Bryson LQR"}
_SCALE = {"fig13a": (100.0, "cm"), "fig13b": (100.0, "cm"), "fig13c": (1e-3, "kN m"),
          "fig13d": (1e-3, "kN m"), "valve": (1e3, "mm"), "supply": (1e-6, "MPa"),
          "friction": (1.0, "N")}
"""How a sweep's values are shown in a sentence: factor from its unit, shown unit."""


def _results(summaries: Summaries) -> Mapping[str, Any]:
    return summaries[_NAME]["results"]


def _at(sweep: str, value: float) -> str:
    """A swept value in a sentence, e.g. ``0.01`` of fig13b -> ``"1 cm"``."""
    scale, unit = _SCALE.get(sweep, (1.0, ""))
    return f"{value * scale:g} {unit}".rstrip()


def _means(entry: Mapping[str, Any], label: str) -> list[float | None]:
    """J / J_passive at each point: the mean over a group's seeds, or a single contender's."""
    ratio = entry["ratio"][label]
    return list(ratio["mean"]) if isinstance(ratio, Mapping) else list(ratio)


def _seeds_text(results: Mapping[str, Any]) -> str:
    counts = {len(seeds) for seeds in results["groups"].values()}
    if len(counts) == 1:
        n = counts.pop()
        return f"{n} seed{'s' if n != 1 else ''}"
    return ", ".join(f"{g}: {len(s)} seeds" for g, s in results["groups"].items())


def _ratio_cell(entry: Mapping[str, Any], label: str, i: int) -> str:
    ratio = entry["ratio"][label]
    if isinstance(ratio, Mapping):
        mean, std = ratio["mean"][i], ratio["std"][i]
        return "rejected" if mean is None else f"{mean:.3f} ± {std:.3f}"
    return "rejected" if ratio[i] is None else f"{ratio[i]:.3f}"


def _sweep_table(results: Mapping[str, Any], name: str) -> str:
    entry = results["sweeps"][name]
    axis = entry["axis"]
    lines = [f"**{name}**: {entry['title']} ({axis} [{entry['unit']}]). Passive J [m^2]; "
             f"J / J_passive of ABCF and of the tuned LQR (mean ± std over "
             f"{_seeds_text(results)}), and of the Bryson LQR:", "",
             f"| {axis} | passive J | ABCF | tuned LQR | LQR-Bryson |", "|---|---|---|---|---|"]
    for i, value in enumerate(entry["values"]):
        lines.append(f"| {value:g} | {entry['passive_J'][i]:.4g} | "
                     + " | ".join(_ratio_cell(entry, label, i) for label in _ACTIVE) + " |")
    return "\n".join(lines)


def _left_out(results: Mapping[str, Any]) -> int:
    return sum(n for s in results["sweeps"].values() for n in s["left_out"].values())


def _simulated(results: Mapping[str, Any]) -> str:
    rejected, left = results["rejected_runs"], _left_out(results)
    if rejected == 0 and left == 0:
        return "**No run of any sweep was rejected or left out**"
    return (f"**{rejected} run{'s' if rejected != 1 else ''} rejected and {left} seed "
            f"run{'s' if left != 1 else ''} left out of the spread**")


def _tables(summaries: Summaries) -> str:
    results = _results(summaries)
    parts = [f"{_simulated(results)}: with the limits every point of the "
             f"{len(results['sweeps']) + ('monte_carlo' in results)} sweeps is "
             f"{'simulated' if results['rejected_runs'] == 0 else 'simulated or rejected'}."]
    parts += [_sweep_table(results, name) for name in (*FIG13, *CAPACITY)
              if name in results["sweeps"]]
    return "\n\n".join(parts)


def _span(values: Sequence[float | None], digits: int = 3) -> str:
    finite = [v for v in values if v is not None]
    return f"{min(finite):.{digits}f} to {max(finite):.{digits}f}" if finite else "rejected"


def _uncertainty(summaries: Summaries) -> str:
    results = _results(summaries)
    nominal = results.get("nominal", {})
    rows = ["| sweep | range | ABCF J/J_pas (mean over seeds) | tuned LQR (mean, and its "
            "largest std) | Bryson LQR |", "|---|---|---|---|---|"]
    for name in UNCERTAINTY:
        if name not in results["sweeps"]:
            continue
        entry = results["sweeps"][name]
        values = entry["values"]
        std = max((s for s in entry["ratio"]["LQR"]["std"] if s is not None), default=0.0)
        rows.append(f"| {name} | {_at(name, values[0])} to {_at(name, values[-1])} | "
                    f"{_span(_means(entry, 'ABCF'))} | {_span(_means(entry, 'LQR'))} "
                    f"(std ≤ {std:.3f}) | {_span(_means(entry, 'LQR-Bryson'))} |")
    lines = []
    if nominal:
        seeds = nominal["seeds"]
        costs = [s["J"] for s in seeds.values()]
        lines.append(f"At nominal (factors 1, mu = 20 N) the passive J is "
                     f"{nominal['passive_J']:.4g} m^2 and ABCF's {_span(costs, 4)} m^2 over "
                     f"the seeds; {_nominal_check(seeds)}")
        lines.append("")
    return "\n".join(lines + rows)


def _nominal_check(seeds: Mapping[str, Mapping[str, float | None]]) -> str:
    """Whether each seed's J at nominal is its tuning run's own cost."""
    known = {n: s for n, s in seeds.items() if s.get("tuning_cost") is not None}
    if not known:
        return "the tuning runs' own costs were not found beside the sweep."
    worst = max(abs(s["J"] - s["tuning_cost"]) / abs(s["tuning_cost"]) for s in known.values())
    how = "exactly" if worst == 0.0 else f"to {worst:.1e} relative"
    missing = len(seeds) - len(known)
    return (f"each of {len(known)} seed{'s' if len(known) != 1 else ''} equals "
            f"`0.5 * sum(tuned_ise) / h` of its own `abc_result.json` {how}"
            + (f" ({missing} not found)." if missing else "."))


def _monte_carlo(summaries: Summaries) -> str:
    mc = _results(summaries)["monte_carlo"]
    draws = mc["draws"]
    rows = [f"{draws} draws; passive J mean {mc['passive_J_mean']:.4g} m^2. Paired ratio J / "
            f"J_passive on the same draw:", "",
            "| contender | J/J_pas mean | median | p5 to p95 | beats passive | rejected |",
            "|---|---|---|---|---|---|"]
    for name, e in mc["contenders"].items():
        rows.append(f"| {name} | {e['mean']:.3f} | {e['p50']:.3f} | {e['p5']:.3f} to "
                    f"{e['p95']:.3f} | {round(e['beats_passive'] * draws)} of {draws} | "
                    f"{e['rejected']} |")
    return "\n".join(rows)


def _range_over(results: Mapping[str, Any], sweeps: Sequence[str], label: str
                ) -> list[float] | None:
    got = [results["sweeps"][s]["point5"].get(label) for s in sweeps if s in results["sweeps"]]
    got = [g for g in got if g]
    return [min(g[0] for g in got), max(g[1] for g in got)] if got else None


def _point5(summaries: Summaries) -> str:
    results = _results(summaries)
    parts = []
    for sweeps, where in ((("fig13a", "fig13b"), "on the sine and square roads"),
                          (("fig13c", "fig13d"), "on the torque sweeps"),
                          (UNCERTAINTY, "on the uncertainty sweeps")):
        cells = []
        for label in ("passive", *_ACTIVE):
            got = _range_over(results, sweeps, label)
            if got:
                cells.append(f"{_SHOWN.get(label, label)} {got[0]:.3f} to {got[1]:.3f}")
        parts.append(f"{where}, " + ", ".join(cells))
    return ("Measured, J with the body point z_s5 over J with the seat z_us5, over every point "
            "and seed (`--point5 body` against the default): " + "; ".join(parts) + ".")


def _runs_of_lowest(results: Mapping[str, Any], name: str) -> str:
    """Which contender has the lowest mean J / J_passive, point after point."""
    entry = results["sweeps"][name]
    means = {label: _means(entry, label) for label in _ACTIVE}
    best = [min(_ACTIVE, key=lambda lab: (means[lab][i] is None, means[lab][i] or 0.0))
            for i in range(len(entry["values"]))]
    runs: list[tuple[str, int, int]] = []
    for i, label in enumerate(best):
        if runs and runs[-1][0] == label:
            runs[-1] = (label, runs[-1][1], i)
        else:
            runs.append((label, i, i))
    values = entry["values"]
    return ", ".join(
        f"{_SHOWN[label]} at {_at(name, values[lo])}" if lo == hi else
        f"{_SHOWN[label]} from {_at(name, values[lo])} to {_at(name, values[hi])}"
        for label, lo, hi in runs)


def _where_lower(results: Mapping[str, Any], name: str, label: str, than: str = "ABCF") -> str:
    """Where ``label``'s mean ratio is below ``than``'s: everywhere, nowhere, from a point on,
    or at the listed points."""
    entry = results["sweeps"][name]
    a, b = _means(entry, label), _means(entry, than)
    lower = [x is not None and (y is None or x < y) for x, y in zip(a, b)]
    values = entry["values"]
    if all(lower):
        return "at every point"
    if not any(lower):
        return "nowhere"
    first = lower.index(True)
    if all(lower[first:]):
        return f"from {_at(name, values[first])}"
    return "at " + ", ".join(_at(name, v) for v, low in zip(values, lower) if low)


def _meet_from(results: Mapping[str, Any], name: str) -> tuple[int, float, float] | None:
    """The first point from which the three contenders stay within :data:`MEET_TOLERANCE`,
    and the range of their ratios there."""
    entry = results["sweeps"][name]
    means = [_means(entry, label) for label in _ACTIVE]
    n = len(entry["values"])
    close = [all(m[i] is not None for m in means)
             and max(m[i] for m in means) - min(m[i] for m in means) <= MEET_TOLERANCE
             for i in range(n)]
    for i in range(n):
        if all(close[i:]):
            got = [m[j] for m in means for j in range(i, n)]
            return i, min(got), max(got)
    return None


def _ends(results: Mapping[str, Any], name: str, label: str, digits: int = 3) -> str:
    m = _means(results["sweeps"][name], label)
    return f"{m[0]:.{digits}f} to {m[-1]:.{digits}f}"


def _fig13(summaries: Summaries) -> str:
    results = _results(summaries)
    sweeps = results["sweeps"]
    b = sweeps["fig13b"]
    worst = max(v for v in b["ratio"]["ABCF"]["max"] if v is not None)
    confirmed = worst < 1.0 and all(v is not None for v in b["ratio"]["ABCF"]["max"])
    lo, hi = _at("fig13b", b["values"][0]), _at("fig13b", b["values"][-1])
    peak, relief = b["pressure_peak"], b["relief_open"]
    lines = [f"{results['batches']} sweep x contender runs over {_seeds_text(results)}. "
             f"{_simulated(results)}.", "", _sweep_table(results, "fig13b"), "",
             f"**Fig. 13b: the paper's claim (ABCF better than passive over {lo} to {hi}) is "
             f"{'confirmed' if confirmed else 'not confirmed'}**: J / J_passive "
             f"{_ends(results, 'fig13b', 'ABCF')} from {lo} to {hi} (the largest of any seed "
             f"{worst:.3f}). Against the LQRs: the tuned LQR is lower "
             f"{_where_lower(results, 'fig13b', 'LQR')}, the Bryson LQR "
             f"{_where_lower(results, 'fig13b', 'LQR-Bryson')}. The relief valves open for "
             f"up to {percent(max(relief.values()), 2)} % of a run and |P_L| peaks at "
             f"{max(peak.values()):.2f} P_s ({'above' if max(peak.values()) > 1 else 'within'} "
             f"the supply)."]
    spread = max(s for n in (*FIG13, *CAPACITY) if n in sweeps
                 for s in sweeps[n]["ratio"]["ABCF"]["std"] if s is not None)
    lines += ["", f"The other panels, J / J_passive (ABCF's spread over the seeds is at most "
                  f"{spread:.3f}; lowest mean point by point):", ""]
    a = sweeps["fig13a"]
    lines.append(f"- **(a) 0.1 Hz sine**: ABCF {_ends(results, 'fig13a', 'ABCF')} over "
                 f"{_at('fig13a', a['values'][0])} to {_at('fig13a', a['values'][-1])}; the "
                 f"tuned LQR is lower {_where_lower(results, 'fig13a', 'LQR')} "
                 f"({_ends(results, 'fig13a', 'LQR')}), the Bryson LQR "
                 f"{_where_lower(results, 'fig13a', 'LQR-Bryson')}.")
    for name, what in (("fig13c", "roll torque on ISO C"), ("fig13d", "pitch torque on ISO C")):
        e = sweeps[name]
        first = (f"at {_at(name, e['values'][0])} ABCF {_means(e, 'ABCF')[0]:.3f} against "
                 f"{e['ratio']['LQR']['mean'][0]:.2f} ± {e['ratio']['LQR']['std'][0]:.2f} "
                 f"(tuned LQR) and {_means(e, 'LQR-Bryson')[0]:.2f} (Bryson LQR)")
        last = (f"at {_at(name, e['values'][-1])} "
                + " / ".join(f"{_means(e, lab)[-1]:.2f}" for lab in _ACTIVE))
        meet = _meet_from(results, name)
        met = ""
        if meet is not None:
            i, m_lo, m_hi = meet
            met = (f"; from {_at(name, e['values'][i])} on the three are within "
                   f"{MEET_TOLERANCE:g} of each other ({m_lo:.2f} to {m_hi:.2f}), a wheel of the "
                   f"passive vehicle in the air up to {percent(e['airborne']['passive'], 0)} % "
                   f"of the run and of ABCF's up to {percent(e['airborne']['ABCF'], 0)} %")
        lines.append(f"- **({name[-1]}) {what}**: lowest {_runs_of_lowest(results, name)}; "
                     f"{first}; {last} (ABCF / tuned LQR / Bryson LQR){met}.")
    v, s = sweeps.get("valve"), sweeps.get("supply")
    if v and s:
        lqrs = [m for lab in ("LQR", "LQR-Bryson") for m in _means(v, lab)]
        rising = all(all(x is not None and y is not None and y >= x
                         for x, y in zip(_means(s, lab), _means(s, lab)[1:])) for lab in _ACTIVE)
        lines.append(
            f"- **Valve capacity** ({_at('fig13b', max(b['values']))} square road): x_v,max from "
            f"{_at('valve', v['values'][0])} to {_at('valve', v['values'][-1])} moves ABCF "
            f"{_ends(results, 'valve', 'ABCF')} and the LQRs within {_span(lqrs, 3)}; supply "
            f"pressure {_at('supply', s['values'][0])} to {_at('supply', s['values'][-1])}: "
            f"ABCF {_ends(results, 'supply', 'ABCF')}, the tuned LQR "
            f"{_ends(results, 'supply', 'LQR')}, the Bryson LQR "
            f"{_ends(results, 'supply', 'LQR-Bryson')} (J "
            f"{'rises with the supply for every contender' if rising else 'does not rise monotonically with the supply'}).")
    return "\n".join(lines)


def _value_at(entry: Mapping[str, Any], label: str, i: int) -> str:
    ratio = entry["ratio"][label]
    if isinstance(ratio, Mapping) and "min" in ratio:
        return (f"{ratio['mean'][i]:.3f} ± {ratio['std'][i]:.3f} "
                f"[{ratio['min'][i]:.3f}, {ratio['max'][i]:.3f}]")
    return f"{_means(entry, label)[i]:.3f}"


def _seed_spread(summaries: Summaries) -> str:
    results = _results(summaries)
    sweeps = results["sweeps"]
    left = _left_out(results)
    picks = [("fig13b", 0), ("fig13b", -1), ("fig13a", -1), ("fig13c", 0), ("fig13c", -1),
             ("fig13d", -1)]
    cells = []
    for name, i in picks:
        e = sweeps[name]
        cells.append(f"Fig. 13{name[-1]} at {_at(name, e['values'][i])} "
                     f"{_value_at(e, 'ABCF', i)} ({_value_at(e, 'LQR-Bryson', i)})")
    spring = sweeps.get("spring")
    if spring and "nominal_index" in spring:
        i = spring["nominal_index"]
        cells.append(f"the training road at nominal {_value_at(spring, 'ABCF', i)} "
                     f"({_value_at(spring, 'LQR-Bryson', i)})")
    return (f"Measured, the sweeps of \"Measured results\" below ({_seeds_text(results)} of the "
            f"main job, `tuning.abc --seeds`): {results['batches']} sweep x contender batches "
            f"({len(results['contenders'])} contenders), "
            + ("every seed at rest at every point" if left == 0 else
               f"{left} seed runs left out (diverged or not at rest)")
            + ". J / J_passive of ABCF over the seeds, mean ± std [min, max] (the Bryson LQR "
              "at the same point): " + "; ".join(cells) + ".")


def _limits_now(summaries: Summaries) -> str:
    results = _results(summaries)
    sweeps = results["sweeps"]
    c = sweeps["fig13c"]
    spring = sweeps["spring"]
    bryson = _means(spring, "LQR-Bryson")
    worst = max(range(len(bryson)), key=lambda i: bryson[i] if bryson[i] is not None else 1e300)
    mc = results["monte_carlo"]
    beats = {label: min(e["beats_passive"] for n, e in mc["contenders"].items()
                        if n.split(" s")[0] == label) for label in results["groups"]}
    draws = mc["draws"]
    return (f"Now: under the {_at('fig13c', c['values'][-1])} roll torque the passive J is "
            f"{c['passive_J'][-1]:.4g} m^2 (a wheel in the air up to "
            f"{percent(c['airborne']['passive'], 0)} % of the run); the Bryson LQR's worst "
            f"ratio on the spring sweep is {bryson[worst]:.3f}, at spring factor "
            f"{spring['values'][worst]:g}; in the Monte Carlo draws the seed of each group that "
            f"beats passive least does so in "
            + ", ".join(f"{round(f * draws)} of {draws} ({_SHOWN.get(label, label)})"
                        for label, f in beats.items())
            + ".")


def _wall_time(summaries: Summaries) -> str:
    summary = summaries[_NAME]
    machine, results = summary["machine"], summary["results"]
    whole, inside = machine.get("experiment_wall_time_s"), machine.get("wall_time_s")
    if whole is None or inside is None:
        return "Wall time not recorded."
    return (f"The whole command, nothing cached: {whole:.0f} s, of which {inside:.0f} s in "
            f"`run_sweeps` (wall time, machine-dependent; {results['batches']} sweep x "
            f"contender batches, {len(results['contenders'])} contenders).")


SWEEPS_BLOCKS: tuple[Block, ...] = (
    Block("sweeps_point5", (_NAME,), _point5),
    Block("sweeps_seed_spread", (_NAME,), _seed_spread),
    Block("sweeps_tables", (_NAME,), _tables),
    Block("sweeps_uncertainty_table", (_NAME,), _uncertainty),
    Block("sweeps_monte_carlo_table", (_NAME,), _monte_carlo),
    Block("sweeps_limits_now", (_NAME,), _limits_now),
    Block("sweeps_wall_time", (_NAME,), _wall_time),
    Block("fig13_over_seeds", (_NAME,), _fig13),
)
"""The blocks of docs/sweeps.md and of docs/results.md's Fig. 13 section."""
