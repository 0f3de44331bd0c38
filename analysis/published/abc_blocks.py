"""The blocks of docs/abc.md: the ABC's accuracy on the test functions (sequential and batch
updates, and longer runs) and how often its scout fires at the paper's setting, rendered
from the summary of the ``abc_benchmarks`` experiment
(:func:`analysis.published.tuning_summaries.abc_benchmarks`).

Costs are shown with two significant digits (``3.3e-10``), as the page always showed them.
"""

from __future__ import annotations

from typing import Any, Mapping

from analysis.published.format import Block, Summaries, percent

__all__ = ["ABC_BLOCKS", "FUNCTION_NAMES", "SCOUT_LABELS", "cost_text", "tolerance_text"]

FUNCTION_NAMES = {"sphere": "sphere", "rosenbrock": "Rosenbrock", "rastrigin": "Rastrigin",
                  "griewank": "Griewank", "ackley": "Ackley"}
"""The name of each test function on the page."""

SCOUT_LABELS = {"ise_like": "0.05 + \\|x/500\\|^2"}
"""The label of a scout case that is not one of :data:`FUNCTION_NAMES`."""

_SCOUT_NOTES = {"ise_like": " (costs 0.05 to 7, of the size of the normalised ISE)"}


def cost_text(x: float) -> str:
    """A final cost with two significant digits: ``3.3e-10``, ``0.1``, ``0``.

    Parameters
    ----------
    x : float
        The cost [-].

    Returns
    -------
    str
        ``"0"`` for zero, else the mantissa with one decimal and the exponent.
    """
    if x == 0.0:
        return "0"
    mantissa, exponent = f"{x:.1e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def tolerance_text(x: float) -> str:
    """A test's tolerance as the page writes it: ``1e-7``, ``0.05``, ``0.1``.

    Parameters
    ----------
    x : float
        The tolerance [-].

    Returns
    -------
    str
        Plain below 0.01 in powers of ten, else as it is.
    """
    if x >= 0.01:
        return f"{x:g}"
    mantissa, exponent = f"{x:.0e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def _count(n: int) -> str:
    return f"{n:,}".replace(",", " ")


def _results(summaries: Summaries) -> Mapping[str, Any]:
    return summaries["abc_benchmarks"]["results"]


def _accuracy(summaries: Summaries) -> str:
    r = _results(summaries)
    seeds = r["settings"]["seeds"]
    cases = r["accuracy"]["sequential"]
    ratios = [c["tolerance"] / c["worst"] for c in cases.values() if c["worst"] > 0]
    head = (f"Canonical settings (FS = {r['settings']['food_sources']}, default limit = 20 D, "
            f"roulette, sequential), {seeds} seeds each (0 to {seeds - 1}); the tests assert "
            f"seed 0 against the tolerance, {min(ratios):.2g} to {max(ratios):.2g} times the "
            f"worst seed.")
    rows = ["| function | D | bounds | cycles (evaluations) | median | worst of "
            f"{seeds} | test tolerance |", "|---|---|---|---|---|---|---|"]
    for name, c in cases.items():
        rows.append(f"| {FUNCTION_NAMES[name]} | {c['dimension']} | +-{c['half_width']:g} | "
                    f"{c['cycles']} ({_count(c['evaluations'])}) | {cost_text(c['median'])} | "
                    f"{cost_text(c['worst'])} | {tolerance_text(c['tolerance'])} |")
    batch = ", ".join(f"{FUNCTION_NAMES[n]} {cost_text(c['median'])}"
                      + (" median (worst " if i == 0 else " (") + f"{cost_text(c['worst'])})"
                      for i, (n, c) in enumerate(r["accuracy"]["batch"].items()))
    return f"{head}\n\n" + "\n".join(rows) + f"\n\nBatch updates: {batch}."


def _long_runs(summaries: Summaries) -> str:
    r = _results(summaries)
    runs = r["long_runs"]
    cycles = {c["cycles"] for c in runs.values()}
    parts = [f"{FUNCTION_NAMES[n]} median {cost_text(c['median'])} (best "
             f"{cost_text(c['best'])})" for n, c in runs.items()]
    return (f"With {', '.join(str(c) for c in sorted(cycles))} cycles "
            f"({r['settings']['long_seeds']} seeds, sequential): {', '.join(parts)}.")


def _scouts(summaries: Summaries) -> str:
    r = _results(summaries)
    s = r["settings"]
    head = (f"Measured (FS = {s['food_sources']}, D = {s['scout_dimension']}, "
            f"{s['scout_cycles']} cycles, the default limit, sequential, {s['scout_seeds']} seeds "
            "per row; \"peak\" is the largest counter seen at the end of any cycle of a run):")
    rows = ["| function, bounds | onlooker | runs with a scout | peak counter, median | "
            "peak counter, max |", "|---|---|---|---|---|"]
    names = list(r["scouts"]["roulette"])
    for name in names:
        for onlooker in ("roulette", "karaboga"):
            c = r["scouts"][onlooker][name]
            label = SCOUT_LABELS.get(name, FUNCTION_NAMES.get(name, name))
            first = onlooker == "roulette"
            where = (f"{label}, +-{c['half_width']:g}{_SCOUT_NOTES.get(name, '')}" if first
                     else "same" if name in SCOUT_LABELS else
                     f"{label}, +-{c['half_width']:g}")
            rows.append(f"| {where} | {onlooker} | {percent(c['with_scout'], 0)} % | "
                        f"{c['peak_median']:g} | {c['peak_max']} |")
    return head + "\n\n" + "\n".join(rows)


def _rare_scouts(summaries: Summaries) -> str:
    rare = _results(summaries)["rare_scouts"]
    runs, hits = rare["runs"], rare["with_scout"]
    most = rare["most_scouts"]
    scouts = "one scout" if most == 1 else f"at most {most} scouts each"
    where = f"Over {_count(runs)} seeds of the sphere with the roulette"
    return (f"{where}, {hits} runs ({percent(hits / runs, 1)} %) had {scouts}." if hits else
            f"{where}, no run had a scout.")


ABC_BLOCKS: tuple[Block, ...] = (
    Block("abc_accuracy", ("abc_benchmarks",), _accuracy),
    Block("abc_long_runs", ("abc_benchmarks",), _long_runs),
    Block("abc_scouts", ("abc_benchmarks",), _scouts),
    Block("abc_rare_scouts", ("abc_benchmarks",), _rare_scouts),
)
"""The blocks of docs/abc.md."""
