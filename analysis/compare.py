"""Compare passive, ABCF and LQR vehicles on the same roads and torques.

Library: :func:`default_cases` builds the comparison cases, :func:`default_contenders`
the three vehicles, :func:`compare` runs every case for every contender and
returns a :class:`ComparisonResult` with :func:`model.evaluation.metrics.ride_metrics`
per run; :func:`write_comparison` writes ``comparison.json``,
``comparison.csv`` and ``comparison.pdf``.

Command line (only parses arguments and calls the library)::

    python -m analysis.compare --abc reports/abc/abc_result.json --out reports/compare

``docs/comparison.md`` describes the cases and the measures and holds the
measured table.
"""

from __future__ import annotations

import argparse
import csv
import io
import shlex
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np
from matplotlib.figure import Figure

from model.workbench.signals import Terminated
from model.workbench.cli import (add_output_argument, add_quiet_argument, non_negative_int,
                                 positive_float, run_main)
from model.options import add_parameter_arguments, parameters_from_args
from model.compute.compiled import CompileOptions
from model.dynamics import N_DISTURBANCES, build_plant
from model.workbench.figures import A4_PORTRAIT, new_figure, pdf_bytes, text_page, text_pages
from model.workbench.figures import write_pdf as write_pages
from model.workbench.files import json_bytes, package_versions
from model.workbench.memory import ROAD_COLUMNS, check_memory
from model.workbench.outputs import FolderLock, check_output_folder, write_file_set
from model.parameters import Parameters
from model.plots import RESPONSE_OUTPUTS, plot_responses
from model.roads.profiles import RoadProfile
from model.simulation import SimulationError, SimulationResult
from model.evaluation.cases import (CASE_NAMES, DEFAULT_SEED, DEFAULT_TORQUE, MIN_DURATION, Case,
                                    case_samples, default_cases)
from analysis.contenders import PAPER_CENTRES_NOTE, Contender, default_contenders, rest_state
from model.evaluation.metrics import flatten, metric_unit, ride_metrics
from analysis.options import (add_abc_also_argument, add_abc_argument, add_force_bound_argument,
                              add_lqr_argument, check_abc_file, check_config_file, command_parser,
                              force_bound_from_args, require_not_empty)
from analysis import spread as _spread

__all__ = [
    "ComparisonResult",
    "HEADLINE",
    "RIDE_OUTPUTS",
    "default_contenders",
    "compare",
    "format_table",
    "summary_text",
    "headline_tables",
    "reduction_figure",
    "plotted_span",
    "comparison_pages",
    "BAR_FLOOR",
    "REDUCTION_MEASURES",
    "write_comparison",
    "write_pdf",
    "comparison_memory",
    "EXIT_NOTHING_MEASURED",
    "OUTPUT_NAMES",
    "MANIFEST",
    "build_parser",
    "main",
]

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

_SKIP_GROUPS = ("window", "reference")


# --------------------------------------------------------------------------
# contenders
# --------------------------------------------------------------------------
def _provenance(c: Contender) -> dict[str, Any]:
    ctrl = c.controller
    return {"name": c.name, "active": c.active, "actuator": c.actuator if c.active else None,
            "valve_lag": c.valve_lag, "compensation": c.compensation,
            "controller": ctrl.name if ctrl is not None else None,
            "n_theta": ctrl.n_theta if ctrl is not None else 0, "info": c.info}


# --------------------------------------------------------------------------
# the comparison
# --------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class ComparisonResult:
    """Measures of every contender on every case.

    Attributes
    ----------
    cases : tuple of Case
    contenders : tuple of Contender
    parameters : Parameters
        Plant parameters of every run.
    metrics : dict
        ``metrics[case][contender]``: :func:`model.evaluation.metrics.ride_metrics`
        of the run, or ``{"error": message}`` when it diverged.
    results : dict
        ``results[case][contender]``: the :class:`SimulationResult` (absent
        for a run that diverged); empty when ``compare(keep_results=False)``.
    reference : str or None
        Contender the reductions refer to (``"passive"``).
    wall_time_s : dict
        Build time of each contender's simulator and total time [s].
    rest : dict
        ``rest[contender]``: its state at rest on a flat road
        (:func:`analysis.contenders.rest_state`), from which every run
        started (empty with ``compare(start_at_rest=False)``).
    """

    cases: tuple[Case, ...]
    contenders: tuple[Contender, ...]
    parameters: Parameters
    metrics: dict
    results: dict
    reference: str | None
    wall_time_s: dict
    rest: dict = field(default_factory=dict)

    @property
    def names(self) -> tuple[str, ...]:
        """Contender names, in order."""
        return tuple(c.name for c in self.contenders)

    @property
    def notes(self) -> tuple[str, ...]:
        """Provenance warnings and failed runs, one line each."""
        out = [f"{c.name}: {c.info['note']}" for c in self.contenders if c.info.get("note")]
        for case, row in self.metrics.items():
            for name, m in row.items():
                if "error" in m:
                    out.append(f"{name} on {case}: {m['error']}")
        return tuple(out)

    def flat(self, case: str, contender: str) -> dict[str, float]:
        """Flattened measures of one run (empty for a failed run)."""
        m = self.metrics[case][contender]
        return {} if "error" in m else flatten(m)

    def reductions(self) -> dict[str, dict[str, dict[str, float]]]:
        """Relative reduction ``1 - value / reference`` of every measure.

        Returns
        -------
        dict
            ``[case][contender][flattened key]`` -> fraction (0.9 = 90 %
            smaller than the reference, negative = larger), for every
            contender other than the reference and every measure the
            reference has with a non-zero value (window and reference
            entries excluded).
        """
        out: dict[str, dict[str, dict[str, float]]] = {}
        if self.reference is None:
            return out
        for case in self.metrics:
            ref = self.flat(case, self.reference)
            out[case] = {}
            for name in self.names:
                if name == self.reference:
                    continue
                values = self.flat(case, name)
                out[case][name] = {k: 1.0 - v / ref[k] for k, v in values.items()
                                   if k in ref and ref[k] != 0.0
                                   and not k.startswith(_SKIP_GROUPS)}
        return out

    def rows(self) -> list[dict[str, Any]]:
        """One row per case x contender: ``case``, ``contender``, flattened measures."""
        return [{"case": case.name, "contender": name, **self.flat(case.name, name),
                 "error": self.metrics[case.name][name].get("error", "")}
                for case in self.cases for name in self.names]

    def to_dict(self, command: str | None = None) -> dict[str, Any]:
        """JSON summary: settings, provenance, measures, reductions, versions."""
        return {
            "command": command,
            "notes": list(self.notes),
            "settings": {"cases": [c.to_dict() for c in self.cases],
                         "reference": self.reference,
                         "start": ("every contender starts at its own rest on a flat road "
                                   "(analysis.contenders.rest_state)" if self.rest
                                   else "zero state"),
                         "rest_state": {n: x.tolist() for n, x in self.rest.items()},
                         "parameters": self.parameters.to_flat(),
                         "metric_definitions": "docs/comparison.md; units are the suffixes "
                                               "of the keys (_m, _rad, _m2, _m2s, _m_s2, _N; "
                                               "_ratio and _fraction dimensionless)"},
            "contenders": [_provenance(c) for c in self.contenders],
            "metrics": self.metrics,
            "reduction_vs_passive": self.reductions(),
            **_spread.spread_entry(self),
            "versions": package_versions(),
            "wall_time_s": self.wall_time_s,
        }


def compare(contenders: Sequence[Contender], cases: Sequence[Case],
            parameters: Parameters | None = None, *, reference: str | None = "passive",
            progress: Callable[[int, int, str], None] | None = None,
            compile: CompileOptions | None = None, keep_results: bool = True,
            start_at_rest: bool = True) -> ComparisonResult:
    """Run every case for every contender and measure each run.

    Parameters
    ----------
    contenders : sequence of Contender
        Vehicles (e.g. :func:`default_contenders`), distinct names.
    cases : sequence of Case
        Road and torque histories (e.g. :func:`default_cases`), distinct
        names; every contender drives the same ones.
    parameters : Parameters, optional
        Plant parameters of every run (default: the paper's).
    reference : str or None
        Contender the reductions refer to (default ``"passive"``; must be
        one of the contenders, or None for no reductions).
    progress : callable, optional
        Called as ``progress(done, total, label)`` after each simulator
        build and each run (``total`` = contenders + cases x contenders).
    compile : CompileOptions, optional
        Passed to :meth:`Contender.simulator`.
    keep_results : bool
        Keep the time histories (needed for the PDF figures).
    start_at_rest : bool
        Start every run of a contender from its own rest on a flat road
        (:func:`analysis.contenders.rest_state`, a force bias included), so
        that no start-up transient enters a measure (default); False starts
        from the zero state.

    Returns
    -------
    ComparisonResult

    Raises
    ------
    ValueError
        No contender or case, duplicate names, or an unknown reference. A
        run that diverges (:class:`model.simulation.SimulationError`) does
        not raise: its measures are ``{"error": message}``.
    """
    contenders, cases = tuple(contenders), tuple(cases)
    parameters = parameters or Parameters()
    if not contenders or not cases:
        raise ValueError("compare needs at least one contender and one case")
    for what, names in (("contender", [c.name for c in contenders]),
                        ("case", [c.name for c in cases])):
        dup = {n for n in names if names.count(n) > 1}
        if dup:
            raise ValueError(f"duplicate {what} name(s): {', '.join(sorted(dup))}")
    if reference is not None and reference not in [c.name for c in contenders]:
        raise ValueError(f"reference {reference!r} is not a contender; "
                         f"valid: {', '.join(c.name for c in contenders)}")
    total = len(contenders) * (1 + len(cases))
    done = 0
    t_start = time.perf_counter()
    wall: dict[str, Any] = {"build": {}}
    metrics: dict[str, dict[str, dict]] = {case.name: {} for case in cases}
    results: dict[str, dict[str, SimulationResult]] = {case.name: {} for case in cases}
    rest: dict[str, np.ndarray] = {}
    for contender in contenders:
        t0 = time.perf_counter()
        sim = contender.simulator(compile)
        x0 = None
        if start_at_rest:
            try:
                x0 = rest[contender.name] = rest_state(contender, parameters, simulator=sim)
            except (SimulationError, ValueError) as exc:
                x0 = None
                for case in cases:
                    metrics[case.name][contender.name] = {
                        "error": f"no rest state on a flat road: {exc}"}
        wall["build"][contender.name] = time.perf_counter() - t0
        done += 1
        if progress:
            progress(done, total, f"built {contender.name}")
        for case in cases:
            if start_at_rest and x0 is None:
                done += 1
                continue
            try:
                res = sim.run(case.road, parameters, torque_x=case.torque_x,
                              torque_y=case.torque_y, x0=x0,
                              settings={"case": case.name, "contender": contender.name})
            except SimulationError as exc:
                metrics[case.name][contender.name] = {"error": str(exc)}
            else:
                metrics[case.name][contender.name] = _with_authority(
                    ride_metrics(res, parameters, case.settle_time))
                if keep_results:
                    results[case.name][contender.name] = res
            done += 1
            if progress:
                progress(done, total, f"{contender.name} on {case.name}")
    wall["total"] = time.perf_counter() - t_start
    return ComparisonResult(cases, contenders, parameters, metrics, results, reference, wall,
                            rest)


def _with_authority(m: dict) -> dict:
    """Add the ``authority`` group: the force and valve opening a controller used.

    ``force.peak_N``: the largest ``|F_i|`` of the five actuators [N];
    ``force.rms_N``: the RMS over the five forces together,
    ``sqrt(mean_i RMS_i^2)`` [N]; ``valve.peak_ratio``: the largest
    ``|x_v,i| / x_v,max``. Over the measured window, as the other measures
    (from the ``actuator`` group of :func:`model.evaluation.metrics.ride_metrics`;
    a passive run has none).
    """
    act = m.get("actuator")
    if not act:
        return m
    forces = [v for k, v in act.items() if k.startswith("F")]
    valves = [v for k, v in act.items() if k.startswith("x_v")]
    m["authority"] = {
        "force": {"peak_N": float(max(f["peak_N"] for f in forces)),
                  "rms_N": float(np.sqrt(np.mean([f["rms_N"] ** 2 for f in forces])))},
        "valve": {"peak_ratio": float(max(v["peak_ratio"] for v in valves))}}
    return m


# --------------------------------------------------------------------------
# tables and files
# --------------------------------------------------------------------------
_DISPLAY = {"m": (1e3, "mm"), "rad": (1e3, "mrad"), "m^2 s": (1e6, "mm^2 s"),
            "m^2": (1.0, "m^2"),
            "rad^2 s": (1e6, "mrad^2 s"), "-": (1.0, "-")}


def _label(key: str) -> tuple[str, float, str]:
    """Row label, display scale and unit of a flattened key."""
    parts = key.split(".")
    unit = metric_unit(key)
    leaf = parts[-1]
    for suffix in ("_m2s", "_rad2s", "_m_s2", "_m2", "_rad", "_N", "_m"):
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
                                  if not k.startswith(_SKIP_GROUPS)))
    red = result.reductions().get(case, {})
    w = {n: max(11, len(n) + 1) for n in result.names}  # a long name widens its column
    header = f"{'measure':34s}" + "".join(
        f"{n:>{w[n]}s}" + ("" if n == result.reference or result.reference is None
                           else f"{'red.':>9s}") for n in result.names)
    lines = [header, "-" * len(header)]
    for key in keys:
        label, scale, shown = _label(key)
        row = f"{(label + ' [' + shown + ']')[:34]:34s}"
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


def _csv_bytes(rows: list[dict[str, Any]]) -> bytes:
    columns = list(dict.fromkeys(k for r in rows for k in r if k != "error")) + ["error"]
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(columns)
    for r in rows:
        writer.writerow([repr(r[c]) if isinstance(r.get(c), float) else r.get(c, "")
                         for c in columns])
    return buf.getvalue().encode()


_TABLE_FONTSIZE = 6.3
"""Font size of the table pages [pt]."""
_TABLE_ROWS = 88
"""Measures per table page at :data:`_TABLE_FONTSIZE` (94 lines fit an A4 text page);
a case's full table (about 103 measures with the travel, stop, lift-off, relief and
authority measures) takes two pages."""



def summary_text(result: ComparisonResult) -> str:
    """The contenders, notes, cases and the headline table of every case, as text.

    Parameters
    ----------
    result : ComparisonResult

    Returns
    -------
    str
        What ``python -m analysis.compare`` prints and the PDF's first page shows.
    """
    if _spread.has_seeds(result):  # ABCF and/or the tuned LQR as mean +- std over seeds
        return _spread.spread_summary_text(result)
    lines = ["Contenders:"]
    for c in result.contenders:
        bound = c.info.get("force_bound_N")
        lines.append(f"  {c.name:10s} {c.info.get('source', '')}"
                     + (f"; forces within +-{bound:g} N" if bound is not None else ""))
    lines += _spread.run_description(result)
    lines += ["", "Headline measures (red. = reduction vs passive):", "",
              headline_tables(result)]
    return "\n".join(lines)


def headline_tables(result: ComparisonResult, describe: bool = False) -> str:
    """The :data:`HEADLINE` table of every case, each under its name.

    Parameters
    ----------
    result : ComparisonResult
    describe : bool
        Add each case's description to its name.

    Returns
    -------
    str
        :func:`format_table` of every case, separated by blank lines.
    """
    keys = [k for _, k in HEADLINE]
    lines = []
    for case in result.cases:
        lines += [f"{case.name}: {case.description}" if describe else f"{case.name}:",
                  format_table(result, case.name, keys), ""]
    return "\n".join(lines)


BAR_FLOOR = 100.0
"""Bars of the reduction chart are clipped at -100 % [%] (a cross-axis response that the
passive vehicle hardly has makes huge negative reductions); their value is written at
the axis edge with an arrow."""

REDUCTION_MEASURES: tuple[tuple[str, str], ...] = (
    ("seat Wk RMS", "acceleration.seat.wk_rms_m_s2"),
    ("body Wk RMS", "acceleration.body.wk_rms_m_s2"),
    ("J (eq. 20)", "cost.J_eq20_m2"),
    ("z_s1 peak", "displacement.z_s1.peak_m"),
    ("roll peak", "displacement.roll.peak_rad"),
    ("pitch peak", "displacement.pitch.peak_rad"),
)
"""Measures ``(label, flattened key)`` of the reduction chart."""


def reduction_figure(result: ComparisonResult) -> Figure:
    """Bar chart of the reductions against the reference, one panel per case.

    Parameters
    ----------
    result : ComparisonResult

    Returns
    -------
    Figure
        Bars below ``-BAR_FLOOR`` % are clipped; their value is written
        horizontally just above the floor with an arrow pointing down.
    """
    red = result.reductions()
    others = [n for n in result.names if n != result.reference]
    fig = new_figure((A4_PORTRAIT[0], 2.0 * len(result.cases) + 1.4), layout="constrained")
    axes = fig.subplots(len(result.cases), 1, squeeze=False)
    width = 0.8 / max(1, len(others))
    x = np.arange(len(REDUCTION_MEASURES))
    for ax, case in zip(axes[:, 0], result.cases):
        for j, name in enumerate(others):
            vals = np.array([100 * red.get(case.name, {}).get(name, {}).get(k, np.nan)
                             for _, k in REDUCTION_MEASURES])
            xs = x + (j - (len(others) - 1) / 2) * width
            ax.bar(xs, np.clip(vals, -BAR_FLOOR, 100.0), width, label=name, color=f"C{j}")
            for xi, v in zip(xs, vals):
                if v < -BAR_FLOOR:  # clipped bar: its value at the edge, with an arrow
                    ax.annotate(f"{v:.0f} %", xy=(xi, -BAR_FLOOR), xytext=(xi, -BAR_FLOOR * 0.45),
                                ha="center", va="bottom", fontsize=7, color="k",
                                bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none",
                                      "alpha": 0.9},
                                arrowprops={"arrowstyle": "->", "lw": 0.8, "color": "k"})
        ax.set_ylim(-BAR_FLOOR * 1.05, 105.0)
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_xticks(x, [lab for lab, _ in REDUCTION_MEASURES], fontsize=8)
        ax.set_ylabel("reduction [%]")
        ax.set_title(case.description, fontsize=9)
        ax.grid(True, axis="y", alpha=0.3)
    axes[-1, 0].set_xlabel("measure")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    if labels:
        fig.legend(handles, labels, loc="outside lower center", ncol=len(labels), fontsize=8,
                   frameon=False)
    fig.suptitle(f"Reduction against the {result.reference} vehicle (positive = smaller;\n"
                 f"bars clipped at -{BAR_FLOOR:g} %, their value written above the arrow)",
                 fontsize=11)
    return fig


RIDE_OUTPUTS = ("acc_body", "acc_seat", "defl1", "defl3", "tyre_load1", "tyre_load3", "F1", "F5")
"""Outputs of the second figure per case: accelerations, travel, tyre loads, forces."""


def plotted_span(road: RoadProfile) -> tuple[float, float]:
    """The time span [s] the response figures show: the run, less a final road step.

    A case whose last sample falls on a switch of a square road ends on a jump
    of the road height that the vehicle has had no time to answer (the tyre
    load shows a one-sample spike); the figures end one sample before it. The
    measures (:func:`model.evaluation.metrics.ride_metrics`) keep every sample.

    Parameters
    ----------
    road : RoadProfile

    Returns
    -------
    (float, float)
        First and last time shown [s]: the last sample is left out when the
        road height jumps there (a step larger than twice what its rate
        explains).
    """
    t, h = road.t, road.height
    step = np.abs(h[-1] - h[-2])
    smooth = 2.0 * road.dt * np.maximum(np.abs(road.rate[-1]), np.abs(road.rate[-2])) + 1e-12
    end = t[-2] if np.any(step > smooth) else t[-1]
    return float(t[0]), float(end)


def table_pages(title: str, table: str, rows_per_page: int = _TABLE_ROWS,
                header: int = 2) -> list[Figure]:
    """A measure table as A4 pages of at most ``rows_per_page`` measures, each page with
    the table's first ``header`` lines; pages after the first are titled ``"<title> (k/n)"``."""
    lines = table.splitlines()
    head, body = lines[:header], lines[header:]
    chunks = [body[i:i + rows_per_page] for i in range(0, len(body), rows_per_page)] or [[]]
    return [text_page(title if len(chunks) == 1 else f"{title} ({k}/{len(chunks)})",
                      "\n".join(head + chunk), fontsize=_TABLE_FONTSIZE)
            for k, chunk in enumerate(chunks, 1)]


def comparison_pages(result: ComparisonResult) -> list[Figure]:
    """The pages of ``comparison.pdf``, in order.

    Parameters
    ----------
    result : ComparisonResult
        With its time histories (``compare(keep_results=True)``) for the
        response figures.

    Returns
    -------
    list of Figure
        The summary (one or more text pages); reductions (bar chart); per case
        a table page, the displacement responses (P1..P5, Pc, pitch, roll,
        with the road height) and the accelerations, travels, tyre loads and
        forces. The time before a case's settle time is shaded as not measured.
    """
    if _spread.has_seeds(result):  # ABCF and/or the tuned LQR as mean and spread
        return _spread.spread_pages(result)
    pages = [fig for _, fig in text_pages("Passive vs ABCF vs LQR: summary",
                                          summary_text(result))]
    pages.append(reduction_figure(result))
    for case in result.cases:
        runs = result.results.get(case.name, {})
        span = plotted_span(case.road)
        pages.extend(table_pages(f"{case.name}: {case.description}",
                                 format_table(result, case.name)))
        pages.append(plot_responses(runs, RESPONSE_OUTPUTS,
                                    title=f"{case.description}: displacements",
                                    road=case.road, measured_from=case.settle_time,
                                    t_range=span))
        pages.append(plot_responses(
            runs, RIDE_OUTPUTS,
            title=f"{case.description}: accelerations, travel, tyre loads, forces",
            measured_from=case.settle_time, t_range=span))
    return pages


def write_pdf(result: ComparisonResult, path: str | Path) -> Path:
    """Write the comparison report PDF (:func:`comparison_pages`) atomically.

    Parameters
    ----------
    result : ComparisonResult
        With its time histories (``compare(keep_results=True)``).
    path : str or Path
        Output file.

    Returns
    -------
    Path
        The file written.
    """
    return write_pages(path, comparison_pages(result), {"Title": PDF_TITLE})


EXIT_NOTHING_MEASURED = 3
"""Exit code of a comparison in which every run diverged (its files say so)."""

PDF_TITLE = "Passive vs ABCF vs LQR: comparison"
"""Title of ``comparison.pdf`` (PDF metadata)."""

OUTPUT_NAMES = {"csv": "comparison.csv", "pdf": "comparison.pdf", "json": "comparison.json"}
"""Files of a comparison's result set, in the order they are written."""

MANIFEST = "comparison.manifest.json"
"""Manifest of the result set, written last (:func:`model.workbench.outputs.write_file_set`)."""


def _plant_columns(active: bool) -> int:
    """Float64 values per sample a kept run of this plant holds (as :meth:`Simulator.run`
    estimates it: states, outputs, inputs and disturbances twice)."""
    plant = build_plant(active, "force")
    return plant.nx + len(plant.output_names) + 2 * (N_DISTURBANCES + plant.nu)


def comparison_memory(duration: float | None, names: Sequence[str] = CASE_NAMES,
                      lqr: bool | int = True, keep_results: bool = True, abcf_runs: int = 1) -> int:
    """Estimate [bytes] of what :func:`compare` holds, and refuse it above the memory limit.

    Every case's road (9 values a sample) and torques (2) are made first; with
    ``keep_results`` every run's time histories are kept (per contender its
    states, outputs, inputs and disturbances twice), otherwise one run at a
    time. Checked before any road is made (:func:`model.workbench.memory.check_memory`).

    Parameters
    ----------
    duration : float or None
        Simulated time of every case [s] (None: each case's default).
    names : sequence of str
        Cases (:data:`model.evaluation.cases.CASE_NAMES`).
    lqr : bool or int
        The LQR contender is included (passive and ABCF always are); an int
        counts the LQR contenders (2: a tuned one and the Bryson one).
    keep_results : bool
        The time histories are kept (for the PDF).
    abcf_runs : int
        ABCF contenders (one per seed of a seeds folder).

    Returns
    -------
    int
        The estimate [bytes].

    Raises
    ------
    ValueError
        When the estimate exceeds :func:`model.workbench.memory.memory_limit`; the
        message says how much was asked for.
    """
    samples = [case_samples(n, duration) for n in dict.fromkeys(names)]
    runs = [_plant_columns(False)] + [_plant_columns(True)] * (int(abcf_runs) + int(lqr))
    columns = ROAD_COLUMNS + 2 + (sum(runs) if keep_results else max(runs))
    return check_memory("this comparison", sum(samples), columns,
                        "shorten --duration, run fewer cases (--case) or add --no-pdf")


def write_comparison(result: ComparisonResult, out: str | Path, command: str | None = None,
                     pdf: bool = True) -> dict[str, Path]:
    """Write ``comparison.csv``, ``comparison.pdf`` and ``comparison.json`` as one result set.

    The files are staged, renamed into place, then ``comparison.manifest.json``
    with the size and SHA-256 of each is written last
    (:func:`model.workbench.outputs.write_file_set`); a ``comparison.pdf`` of an earlier
    run is removed when ``pdf`` is False. :func:`model.workbench.outputs.verify_file_set`
    tells a complete set from a mixture of two runs (one killed while writing).

    Parameters
    ----------
    result : ComparisonResult
    out : str or Path
        Output folder (created).
    command : str, optional
        The command line, recorded in the JSON.
    pdf : bool
        Also write the PDF report.

    Returns
    -------
    dict of str to Path
        ``{"csv": ..., "pdf": ..., "json": ...}`` of the files written (the
        manifest is not listed).
    """
    out = Path(out)
    contents = {OUTPUT_NAMES["csv"]: _csv_bytes(result.rows() + _spread.spread_rows(result))}
    if pdf:
        contents[OUTPUT_NAMES["pdf"]] = pdf_bytes(comparison_pages(result),
                                                  {"Title": PDF_TITLE})
    contents[OUTPUT_NAMES["json"]] = json_bytes(result.to_dict(command))
    write_file_set(out, contents, MANIFEST, {"command": command},
                   members=OUTPUT_NAMES.values())
    return {kind: out / OUTPUT_NAMES[kind] for kind in ("csv", "pdf", "json")
            if OUTPUT_NAMES[kind] in contents}


# --------------------------------------------------------------------------
# command line
# --------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m analysis.compare``.

    Returns
    -------
    argparse.ArgumentParser
    """
    p = command_parser(
        "analysis.compare",
        "Compare the passive, ABCF and LQR vehicles on the training square road, a "
        "bump, an ISO 8608 class C road and roll/pitch torque steps; writes "
        "comparison.json, comparison.csv and comparison.pdf.")
    add_abc_argument(p, help="abc_result.json of python -m tuning.abc, or a seeds folder of "
                             "tuning.abc --seeds (ABCF as mean and spread over the seeds) "
                             "(default: the paper's Table 3 centres, not a tuned result)")
    add_output_argument(p, "reports/compare")
    p.add_argument("--duration", type=positive_float, default=None,
                   help="simulated time of every case [s] (default: square 9, bump 3, "
                        "random 10, torques 5)")
    p.add_argument("--case", dest="cases", action="append", choices=CASE_NAMES, default=None,
                   help="run only this case (repeatable; default all)")
    p.add_argument("--seed", type=non_negative_int, default=DEFAULT_SEED,
                   help="seed of the random road")
    p.add_argument("--torque", type=positive_float, default=DEFAULT_TORQUE,
                   help="magnitude of the roll and pitch torque steps [N m]")
    p.add_argument("--no-lqr", action="store_true", help="leave the LQR contender out")
    add_abc_also_argument(p)
    add_lqr_argument(p)
    add_force_bound_argument(p)
    p.add_argument("--start", choices=("rest", "zero"), default="rest",
                   help="each contender starts at its own rest on a flat road (no start-up "
                        "transient in a measure), or from the zero state")
    p.add_argument("--no-pdf", action="store_true", help="skip comparison.pdf")
    add_quiet_argument(p)
    add_parameter_arguments(p)
    return p


def _progress_bar(total: int, quiet: bool):
    from tqdm import tqdm
    return tqdm(total=total, desc="compare", unit="run", file=sys.stderr, disable=quiet,
                dynamic_ncols=True)


@dataclass(frozen=True, eq=False)
class _Plan:
    """A checked comparison: everything :func:`main` needs, made before any simulation."""

    parameters: Parameters
    cases: tuple[Case, ...]
    contenders: tuple[Contender, ...]
    out: Path


def _plan(args: argparse.Namespace) -> _Plan:
    """Check every input (values, files, memory, the output folder) and build the cases.

    Raises
    ------
    ValueError
        One line naming the option or file at fault.
    """
    require_not_empty(args, "--out", "--config")
    n_abcf, n_tuned = _spread.check_seeds_or_files(args.abc, args.lqr)  # files or seeds folders
    n_abcf += len([check_abc_file(f, "--abc-also") for f in args.abc_also])
    if args.lqr is not None and args.no_lqr:
        raise ValueError("--lqr and --no-lqr contradict each other")
    check_config_file(args.config)
    params = parameters_from_args(args)
    if args.duration is not None and args.duration < MIN_DURATION:
        raise ValueError(f"--duration must be at least {MIN_DURATION:g} s, got {args.duration:g} s")
    names = tuple(args.cases) if args.cases else CASE_NAMES
    n_lqr = 0 if args.no_lqr else n_tuned + 1  # the tuned LQR(s) and the Bryson LQR
    comparison_memory(args.duration, names, lqr=n_lqr, keep_results=not args.no_pdf,
                      abcf_runs=n_abcf)
    cases = default_cases(args.duration, args.seed, args.torque, names)
    contenders = default_contenders(params, args.abc, lqr=not args.no_lqr, lqr_file=args.lqr,
                                    force_bound=force_bound_from_args(args), also=args.abc_also)
    out = check_output_folder(args.out, "--out")
    for name in (*OUTPUT_NAMES.values(), MANIFEST):
        if (out / name).is_dir():
            raise ValueError(f"--out {out}: {name} there is a folder; remove it or choose "
                             f"another --out")
    return _Plan(params, cases, contenders, out)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``python -m analysis.compare``: parse, check, call the library, write.

    Every input is checked before any simulation (:func:`_plan`); the output
    folder is locked during the run (:class:`model.workbench.outputs.FolderLock`) and
    the files are written as one result set with ``comparison.manifest.json``
    last (:func:`write_comparison`).

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0; 3 (:data:`EXIT_NOTHING_MEASURED`) when every run diverged (the
        files are written and say so); 130 / 143 when stopped by SIGINT /
        SIGTERM before the files are written (errors raise;
        :func:`model.workbench.cli.run_main` turns them into
        one line and exit code 2).
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    args = build_parser().parse_args(argv)
    plan = _plan(args)
    command = "python -m analysis.compare " + " ".join(shlex.quote(a) for a in argv)
    with FolderLock(plan.out, "--out"):
        try:
            with _progress_bar(len(plan.contenders) * (1 + len(plan.cases)), args.quiet) as bar:
                def progress(done: int, total: int, label: str) -> None:
                    bar.set_postfix_str(label)
                    bar.update(done - bar.n)
                result = compare(plan.contenders, plan.cases, plan.parameters,
                                 progress=progress, keep_results=not args.no_pdf,
                                 start_at_rest=args.start == "rest")
        except KeyboardInterrupt as exc:  # SIGTERM arrives as model.workbench.cli.Terminated (run_main)
            name, code = ("SIGTERM", 143) if isinstance(exc, Terminated) else ("SIGINT", 130)
            print(f"interrupted ({name}): nothing was written; the result set in --out "
                  f"{plan.out}, if any, is unchanged", file=sys.stderr)
            return code
        files = write_comparison(result, plan.out, command, pdf=not args.no_pdf)
    print(summary_text(result))
    print(f"\nwrote {', '.join(str(f) for f in files.values())} and {MANIFEST}; builds and "
          f"runs took {result.wall_time_s['total']:.1f} s")
    if all("error" in m for row in result.metrics.values() for m in row.values()):
        print(f"error: every run diverged, nothing was measured (the files in --out "
              f"{plan.out} say why)", file=sys.stderr)
        return EXIT_NOTHING_MEASURED
    return 0


if __name__ == "__main__":
    raise SystemExit(run_main(main))
