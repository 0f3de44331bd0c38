"""The text tables of a comparison: one case's measures, and the headline tables.

:func:`format_table` shows one case with a column per contender and its
reduction against the reference; :func:`spread_table` shows a comparison with
seeds groups, each group as ``mean +- std`` over its seeds beside the other
contenders; :func:`case_table` picks the one that fits the comparison.
:func:`summary_text` is what ``python -m analysis.compare`` prints and the
first page of ``comparison.pdf`` shows. Values are in display units (mm,
mrad, %; :func:`measure_label`).
"""

from __future__ import annotations

from typing import Any, Mapping, Sequence

from model.evaluation.metrics import metric_unit

from analysis.comparison.run import SKIP_GROUPS, ComparisonResult
from analysis.comparison.seeds import ABCF_SEEDS, has_seeds, seed_contender_names, seeds_groups
from analysis.comparison.spread import group_spreads

__all__ = ["HEADLINE", "measure_label", "format_table", "spread_table", "case_table",
           "headline_tables", "run_description", "summary_text"]

HEADLINE: tuple[tuple[str, str], ...] = (
    ("z_s1 peak", "displacement.z_s1.peak_m"),
    ("seat z_us5 peak", "displacement.z_us5.peak_m"),
    ("seat z_us5 RMS", "displacement.z_us5.rms_m"),
    ("z_c RMS", "displacement.z_c.rms_m"),
    ("pitch peak", "displacement.pitch.peak_rad"),
    ("roll peak", "displacement.roll.peak_rad"),
    ("J (eq. 20)", "cost.J_eq20_m2"),
    ("body Wk RMS", "acceleration.body.wk_rms_m_s2"),
    ("seat Wk RMS", "acceleration.seat.wk_rms_m_s2"),
    ("travel defl1 peak", "suspension_travel.defl1.peak_m"),
    ("tyre load 1 RMS/static", "tyre_load.tyre_load1.rms_ratio"),
    ("F1 peak / (A_p P_s)", "actuator.F1.peak_ratio"),
    ("F peak (max of 5)", "authority.force.peak_N"),
    ("F RMS (all 5)", "authority.force.rms_N"),
    ("x_v peak / x_v,max", "authority.valve.peak_ratio"),
    ("valve saturated", "actuator.all.valve_saturated_fraction"),
)
"""Headline measures ``(label, flattened key)`` of the summary tables."""


_DISPLAY = {"m": (1e3, "mm"), "rad": (1e3, "mrad"), "m^2 s": (1e6, "mm^2 s"),
            "m^2": (1.0, "m^2"),
            "rad^2 s": (1e6, "mrad^2 s"), "-": (1.0, "-")}


def measure_label(key: str) -> tuple[str, float, str]:
    """Row label, display scale and unit of a flattened measure key.

    Parameters
    ----------
    key : str
        Flattened key of :func:`model.evaluation.metrics.flatten`
        (``"displacement.z_s1.peak_m"``), its unit the suffix.

    Returns
    -------
    (str, float, str)
        The label (``"z_s1 peak"``), the factor from SI to the display unit
        (1000 for m to mm and rad to mrad, 100 for a fraction to %) and the
        display unit.
    """
    parts = key.split(".")
    unit = metric_unit(key)
    leaf = parts[-1]
    for suffix in ("_m3_s", "_m2s", "_rad2s", "_m_s2", "_m2", "_rad", "_N", "_Pa", "_m", "_s"):
        if leaf.endswith(suffix):
            leaf = leaf[: -len(suffix)]
            break
    scale, shown = _DISPLAY.get(unit, (1.0, unit))
    if leaf.endswith("fraction"):
        scale, shown = 100.0, "%"
    return " ".join(parts[1:-1] + [leaf]), scale, shown


def format_table(result: ComparisonResult, case: str, keys: Sequence[str] | None = None) -> str:
    """Text table of one case: rows = measures, columns = contenders and reductions.

    Parameters
    ----------
    result : ComparisonResult
        From :func:`analysis.comparison.run.compare`.
    case : str
        Case name.
    keys : sequence of str, optional
        Flattened keys to show (default: every measure of any contender,
        except the window and reference entries).

    Returns
    -------
    str
        Monospace table; values in display units (mm, mrad, %), ``red.`` =
        reduction against the reference contender in percent.
    """
    if case not in result.metrics:
        raise ValueError(f"unknown case {case!r}; valid: {', '.join(result.metrics)}")
    flats = {n: result.flat(case, n) for n in result.names}
    if keys is None:
        keys = list(dict.fromkeys(k for f in flats.values() for k in f
                                  if not k.startswith(SKIP_GROUPS)))
    red = result.reductions().get(case, {})
    w = {n: max(11, len(n) + 2) for n in result.names}  # a long name widens its column
    rows = {key: "{} [{}]".format(*(measure_label(key)[::2])) for key in keys}
    lw = max([34, *(len(r) + 2 for r in rows.values())])
    header = f"{'measure':{lw}s}" + "".join(
        f"{n:>{w[n]}s}" + ("" if n == result.reference or result.reference is None
                           else f"{'red.':>9s}") for n in result.names)
    lines = [header, "-" * len(header)]
    for key in keys:
        scale = measure_label(key)[1]
        row = f"{rows[key]:{lw}s}"
        for n in result.names:
            v = flats[n].get(key)
            row += f"{v * scale:{w[n]}.4g}" if v is not None else f"{'-':>{w[n]}s}"
            if n != result.reference and result.reference is not None:
                r = red.get(n, {}).get(key)
                row += f"{100 * r:8.1f}%" if r is not None else f"{'-':>9s}"
        lines.append(row)
    for n in result.names:
        err = result.metrics[case][n].get("error")
        if err:
            lines.append(f"{n}: {err}")
    return "\n".join(lines)


def _pm_text(st: Mapping[str, float] | None, scale: float, fmt: str) -> str:
    """``"mean +- std"`` of a statistic in display units (``"-"`` without one)."""
    if st is None:
        return "-"
    return f"{format(st['mean'] * scale, fmt)} +- {format(st['std'] * scale, fmt)}"


_RED_HEAD = "red. +- std"
"""Head of a group's reduction column: the mean reduction against the reference [%] +- its
sample std over the seeds."""


def _red_fmt(st: Mapping[str, float] | None) -> str:
    """One decimal of a percentage, none from 1000 % on (keeps the columns on the page)."""
    big = st is not None and max(abs(st["mean"]), abs(st["std"])) >= 10.0
    return ".0f" if big else ".1f"


_GAP = 3
"""Spaces at least between two columns of a seeds table (a cell ``a +- b`` has spaces of
its own)."""


def _pm(st: Mapping[str, float] | None, scale: float, width: int, fmt: str = ".4g") -> str:
    return " " * _GAP + _pm_text(st, scale, fmt).rjust(width - _GAP)


def spread_table(result: ComparisonResult, case: str, keys: Sequence[str] | None = None,
                 spread: Mapping[str, Any] | None = None) -> str:
    """Text table of one case: passive, each seeds group (mean +- std and reduction), others.

    Parameters
    ----------
    result : ComparisonResult
        With seed contenders (ABCF, LQR or both).
    case : str
        Case name.
    keys : sequence of str, optional
        Flattened keys (default: every measure).
    spread : dict, optional
        ``{label: seeds_spread(result, label)}`` for the groups present
        (computed when not given); a single :func:`seeds_spread` of the
        ABCF seeds is accepted too.

    Returns
    -------
    str
        Values in display units (mm, mrad, %); ``red.`` = reduction against
        the reference in percent, for a group its mean +- std over the seeds.
    """
    if case not in result.metrics:
        raise ValueError(f"unknown case {case!r}; valid: {', '.join(result.metrics)}")
    groups = seeds_groups(result)
    if spread is None:
        spread = group_spreads(result)
    elif case in spread and "values" in spread[case]:  # one seeds_spread (ABCF's)
        spread = {ABCF_SEEDS: spread}
    sps = {g.label: spread[g.label][case] for g in groups}
    seeds = set(seed_contender_names(result))
    others = [n for n in result.names if n not in seeds]
    flats = {n: result.flat(case, n) for n in others}
    red = result.reductions().get(case, {})
    if keys is None:
        keys = list(dict.fromkeys([k for f in flats.values() for k in f]
                                  + [k for sp in sps.values() for k in sp["values"]]))
        keys = [k for k in keys if not k.startswith(SKIP_GROUPS)]
    ref = result.reference
    labels = {key: measure_label(key) for key in keys}
    widths = {}  # a group's value and reduction columns, as wide as their widest cell
    for g in groups:
        sp = sps[g.label]
        values = [_pm_text(sp["values"].get(k), labels[k][1], ".3g") for k in keys]
        reds = [_pm_text(sp["reduction_vs_passive"].get(k), 100.0, _red_fmt(
            sp["reduction_vs_passive"].get(k))) for k in keys]
        widths[g.label] = (_GAP + max(len(t) for t in [f"{g.label} mean +- std", *values]),
                           _GAP + max(len(t) for t in [_RED_HEAD, *reds]))
    group_head = "".join(f"{g.label + ' mean +- std':>{widths[g.label][0]}s}"
                         f"{_RED_HEAD:>{widths[g.label][1]}s}" for g in groups)
    rows = {key: f"{labels[key][0]} [{labels[key][2]}]" for key in keys}
    lw = max([30, *(len(r) + _GAP for r in rows.values())])
    w = {n: max(11, len(n) + _GAP) for n in others}  # a long name widens its column
    head = f"{'measure':{lw}s}"
    for n in others:
        head += f"{n:>{w[n]}s}" + ("" if n == ref or ref is None else f"{'red.':>9s}")
        if n == ref or (ref is None and n == others[0]):
            head += group_head
    if ref not in others:
        head += group_head
    lines = ["; ".join(f"{g.label} over {len(sps[g.label]['seeds'])} seed(s) "
                       f"{sps[g.label]['seeds']}"
                       + (f", diverged: {sps[g.label]['diverged']}" if sps[g.label]["diverged"]
                          else "") for g in groups)
             + ": mean +- std; red. = % reduction vs reference", head,
             "-" * len(head)]
    for key in keys:
        scale = labels[key][1]
        row = f"{rows[key]:{lw}s}"
        group_cells = "".join(_pm(sps[g.label]["values"].get(key), scale, widths[g.label][0],
                                  ".3g")
                              + _pm(sps[g.label]["reduction_vs_passive"].get(key), 100.0,
                                    widths[g.label][1],
                                    _red_fmt(sps[g.label]["reduction_vs_passive"].get(key)))
                              for g in groups)
        for n in others:
            v = flats[n].get(key)
            row += f"{v * scale:{w[n]}.4g}" if v is not None else f"{'-':>{w[n]}s}"
            if n != ref and ref is not None:
                r = red.get(n, {}).get(key)
                row += f"{100 * r:8.1f}%" if r is not None else f"{'-':>9s}"
            if n == ref or (ref is None and n == others[0]):
                row += group_cells
        if ref not in others:
            row += group_cells
        lines.append(row)
    return "\n".join(lines)


def run_description(result: ComparisonResult) -> list[str]:
    """The summary's lines on the start state, the notes and the cases.

    Parameters
    ----------
    result : ComparisonResult
        From :func:`analysis.comparison.run.compare`.

    Returns
    -------
    list of str
        Lines without line ends: the start state, the notes (if any) and one
        line per case (duration [s], step [ms], start of the measures [s]).
    """
    lines = ["  start: " + ("each contender at its own rest on a flat road (no start-up "
                            "transient in a measure)" if result.rest else "zero state")]
    if result.notes:
        lines += ["", "Notes:"] + [f"  - {n}" for n in result.notes]
    lines += ["", "Cases:"]
    for c in result.cases:
        lines.append(f"  {c.name:13s} {c.description}; {c.road.duration:g} s, "
                     f"h = {c.road.dt * 1e3:.4g} ms, measures after {c.settle_time:g} s")
    return lines


def case_table(result: ComparisonResult, case: str, keys: Sequence[str] | None = None,
               spread: Mapping[str, Any] | None = None) -> str:
    """The table of one case: :func:`spread_table` with seeds groups, else :func:`format_table`.

    Parameters
    ----------
    result : ComparisonResult
        From :func:`analysis.comparison.run.compare`.
    case : str
        Case name.
    keys : sequence of str, optional
        Flattened keys to show (default: every measure).
    spread : dict, optional
        ``{label: seeds_spread(result, label)}`` of the groups present, passed to
        :func:`spread_table` (computed when not given; unused without seeds).

    Returns
    -------
    str
        Monospace table in display units (mm, mrad, %).
    """
    if has_seeds(result):
        return spread_table(result, case, keys, spread)
    return format_table(result, case, keys)


def headline_tables(result: ComparisonResult, describe: bool = False) -> str:
    """The :data:`HEADLINE` table of every case, each under its name.

    Parameters
    ----------
    result : ComparisonResult
        From :func:`analysis.comparison.run.compare`.
    describe : bool
        Add each case's description to its name.

    Returns
    -------
    str
        :func:`case_table` of every case (seeds groups as mean +- std over their
        seeds), separated by blank lines.
    """
    keys = [k for _, k in HEADLINE]
    spread = group_spreads(result) if has_seeds(result) else None
    lines = []
    for case in result.cases:
        lines += [f"{case.name}: {case.description}" if describe else f"{case.name}:",
                  case_table(result, case.name, keys, spread), ""]
    return "\n".join(lines)


def _bound_text(bound: float) -> str:
    """What the equal force bound ``bound`` [N] bounds: the commanded forces."""
    return f"commanded forces within +-{bound:g} N"


def summary_text(result: ComparisonResult) -> str:
    """The contenders, notes, cases and the headline table of every case, as text.

    Parameters
    ----------
    result : ComparisonResult
        From :func:`analysis.comparison.run.compare`.

    Returns
    -------
    str
        What ``python -m analysis.compare`` prints and the PDF's first page
        shows; each seeds group is one line among the contenders and its
        measures are mean +- std over its seeds.
    """
    seeds = set(seed_contender_names(result))
    groups = seeds_groups(result)
    lines = ["Contenders:"]
    for c in result.contenders:
        if c.name not in seeds:
            bound = c.info.get("force_bound_N")
            lines.append(f"  {c.name:10s} {c.info.get('source', '')}"
                         + (f"; {_bound_text(bound)}" if bound is not None else ""))
    for g in groups:
        members = [c for c in result.contenders if c.name in seed_contender_names(result, g)]
        bound = members[0].info.get("force_bound_N")
        lines.append(f"  {g.label:10s} {len(members)} seed(s) of "
                     f"{members[0].info.get('seeds_folder')}: "
                     + ", ".join(str(c.info["seed"]) for c in members)
                     + (f"; {_bound_text(bound)}" if bound is not None else ""))
    lines += run_description(result)
    over = (f"; {' and '.join(g.label for g in groups)}: mean +- sample std over the seeds"
            if groups else "")
    lines += ["", f"Headline measures (red. = reduction vs passive{over}):", "",
              headline_tables(result)]
    return "\n".join(lines)
