"""The analysis report: one multi-page PDF of the whole reproduction.

:func:`build_report` runs (or reads from the sweep cache) everything the
report shows, collected in a :class:`ReportData` by :func:`collect_report`;
:func:`report_pages` turns it into the pages and :func:`model.workbench.outputs.write_file_set`
writes ``analysis_report.pdf`` atomically. The pages, in order: a title page
(command, date, package versions), the parameter table, the linear model's
modes (:mod:`analysis.linearize`), the ABCF tuning summary (from an
``abc_result.json``, read by :func:`tuning.results.read_result`), the LQR
design, the time responses of passive, ABCF and LQR on the training square
road (the paper's Figs 11 and 12), the robustness sweeps (Fig. 13 a-d) and the
uncertainty sweeps (:mod:`analysis.sweeps`), their tables, and the comparison
tables (:mod:`analysis.compare`).

``--abc`` may name a seeds folder (``python -m tuning.abc --seeds``): every
seed's ABCF is simulated, swept and compared; the tuning summary lists the
seeds' spread (``seeds_summary.json``), the sweep pages show ABCF as the mean
over the seeds with a min..max band and std error bars
(:mod:`analysis.sweeps.plots`), and the comparison pages are the spread pages
of :mod:`analysis.spread` (mean +- std tables, reductions with error bars).

Command line (only parses arguments and calls :func:`build_report`)::

    python -m analysis.report --abc reports/abc/abc_result.json --out reports/
"""

from __future__ import annotations

import argparse
import datetime as _dt
import inspect
import json
import re
import shlex
import sys
import time
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any, Sequence

import numpy as np
from matplotlib.figure import Figure

from model.compute.batch import DEFAULT_WORKERS
from model.workbench.signals import Terminated
from model.workbench.cli import add_output_argument, add_quiet_argument, run_main
from model.options import add_parameter_arguments, add_workers_argument, parameters_from_args
from model.dynamics import build_plant
from model.feedback import CONTROLLED_POINTS
from model.workbench.figures import pdf_bytes, text_page, text_pages
from model.workbench.files import package_versions
from model.workbench.outputs import FolderLock, check_output_folder, write_file_set
from model.parameters import Hydraulics, Parameters, Uncertainty, Vehicle
from model.plots import RESPONSE_OUTPUTS, plot_responses
from model.roads.profiles import TRAINING_PERIODS, RoadProfile, training_road
from model.simulation import SimulationError, SimulationResult
from model.workbench.validation import require_int
from model.controllers.abcf import TABLE3, format_centres_table

from tuning.results import AbcResult, read_result

from analysis import compare as cmp
from analysis import linearize as lin
from model.controllers import lqr as lqr_module
from analysis import spread as spread_module
from analysis import sweeps as sw
from model.evaluation.cases import default_cases
from analysis.contenders import rest_state
from analysis.options import (CONTENDER_KINDS, DEFAULT_FORCE_BOUND, add_abc_argument,
                              add_cache_arguments, add_force_bound_argument, add_lqr_argument,
                              command_parser, add_contenders_argument, parse_contenders,
                              check_config_file, force_bound_from_args, read_abc_file,
                              read_lqr_file, require_not_empty)

__all__ = ["Report", "ReportData", "build_report", "collect_report", "report_pages",
           "parameter_table", "build_parser", "main", "REPORT_NAME", "MANIFEST"]

REPORT_NAME = "analysis_report.pdf"
"""File name of the report inside the output folder."""

MANIFEST = "report.manifest.json"
"""Manifest of the report's result set, written after the PDF
(:func:`model.workbench.outputs.write_file_set`)."""

REPORT_TITLE = "ABCF active suspension: analysis report"
"""Title of the report (first page and PDF metadata)."""

PAPER_TITLE = ("Reproduction of 'Design of ABCF Control Scheme for Full Vehicle Nonlinear "
               "Active Suspension System with Passenger Seat'")


QUICK_PERIODS = 1.0
"""Periods of the training road in a quick report (a full report: three)."""

QUICK_CASE_DURATION = 2.0
"""Simulated time of every comparison case in a quick report [s]."""

FIG11_OUTPUTS = CONTROLLED_POINTS
"""The paper's Fig. 11: the corner points P1..P4 and the seat P5."""
FIG12_OUTPUTS = ("z_c", "pitch", "roll")
"""The paper's Fig. 12: the centre Pc, pitch and roll."""


@dataclass(frozen=True)
class Report:
    """What :func:`build_report` wrote.

    Attributes
    ----------
    path : Path
        The PDF.
    pages : tuple of str
        Title of every page, in order (one PDF page each).
    notes : tuple of str
        Runs that failed and choices the reader should know of.
    sweeps : analysis.sweeps.SweepsResult
        The sweeps shown.
    wall_time : float
        [s].
    """

    path: Path
    pages: tuple[str, ...]
    notes: tuple[str, ...]
    sweeps: Any
    wall_time: float


@dataclass(frozen=True, eq=False)
class ReportData:
    """Everything the pages of the report show, computed by :func:`collect_report`.

    Attributes
    ----------
    command : str
        Shown on the title page.
    quick : bool
        Short runs and few points.
    parameters : Parameters
    abc : AbcResult or None
        The tuning result, or None for the paper's Table 3 centres.
    road : RoadProfile
        The training square road of the time responses.
    responses : dict of str to SimulationResult
        Each contender's run on ``road``.
    modal : str
        The modal tables of the passive and the open-loop active vehicle.
    lqr : LQRDesign or None
        The LQR design, when LQR is a contender.
    sweeps : analysis.sweeps.SweepsResult
    comparison : analysis.compare.ComparisonResult
        Without time histories.
    notes : tuple of str
    seeds : tuning.seeds.summary.SeedsResult, optional
        The seeds folder given as ``--abc`` (then ``abc`` is None).
    """

    command: str
    quick: bool
    parameters: Parameters
    abc: AbcResult | None
    road: RoadProfile
    responses: dict[str, SimulationResult]
    modal: str
    lqr: Any
    sweeps: Any
    comparison: Any
    notes: tuple[str, ...]
    seeds: Any = None


# --------------------------------------------------------------------------
# texts
# --------------------------------------------------------------------------
def _units_from_docstring(cls: type) -> dict[str, str]:
    """``{field: unit}`` from the ``name : type`` / ``description [unit]`` entries."""
    doc = inspect.getdoc(cls) or ""
    units: dict[str, str] = {}
    for m in re.finditer(r"^(\w[\w, ]*) : [^\n]*\n((?:    [^\n]*\n?)+)", doc, re.M):
        found = re.search(r"\[([^\]]+)\]", m.group(2))
        for name in m.group(1).split(","):
            units[name.strip()] = found.group(1) if found else ""
    return units


def parameter_table(parameters: Parameters | None = None) -> str:
    """Plain-text table of every flat parameter: group, name, value, unit, default.

    Parameters
    ----------
    parameters : Parameters, optional
        Default: the paper's.

    Returns
    -------
    str
        One row per flat parameter; overridden values are marked ``*``.
    """
    parameters = parameters or Parameters()
    default = Parameters().to_flat()
    lines = [f"{'group':12s}{'name':18s}{'value':>16s}  {'unit':18s}{'default':>14s}"]
    for group, cls in (("vehicle", Vehicle), ("hydraulics", Hydraulics),
                       ("uncertainty", Uncertainty)):
        units = _units_from_docstring(cls)
        obj = getattr(parameters, group)
        for f in fields(obj):
            value = getattr(obj, f.name)
            values = list(value) if isinstance(value, tuple) else [value]
            names = [f"{f.name}{i}" for i in range(1, len(values) + 1)] \
                if isinstance(value, tuple) else [f.name]
            for n, v in zip(names, values):
                mark = "" if default[n] == float(v) else "  *"
                lines.append(f"{group:12s}{n:18s}{float(v):>16.6g}  {units.get(f.name, ''):18s}"
                             f"{default[n]:>14.6g}{mark}")
    lines += ["", "* = overridden (--set / --config). Sources: docs/model.md (the paper's "
                  "appendix and the values this project chose)."]
    return "\n".join(lines)


def _title_text(command: str, versions: dict, notes: Sequence[str], quick: bool) -> str:
    date = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    text = [f"command : {command}", f"date    : {date}",
            f"mode    : {'quick (short runs, few points)' if quick else 'full'}", "",
            "Package versions:"] + [f"  {k:18s}{v}" for k, v in versions.items()]
    if notes:
        text += ["", "Notes:"] + [f"  - {n}" for n in notes]
    text += ["", "Contents: parameters; linear model modes; ABCF tuning summary; LQR design; "
                 "time responses (Figs 11-12); robustness sweeps (Fig. 13 a-d); uncertainty "
                 "sweeps; sweep tables; comparison tables. Definitions: docs/sweeps.md, "
                 "docs/comparison.md."]
    return "\n".join(text)


def modal_text(parameters: Parameters) -> str:
    """The modal tables of the passive and the open-loop active vehicle at rest.

    Parameters
    ----------
    parameters : Parameters

    Returns
    -------
    str
        :func:`analysis.linearize.format_modal_table` of each vehicle.
    """
    parts = []
    for label, plant in (("Passive vehicle", build_plant(False)),
                         ("Active vehicle, force-tracking actuators, open loop",
                          build_plant(True, "force"))):
        system = lin.linear_system(plant, parameters)
        rows = lin.modal_table(system)
        parts += [f"{label} ({system.nstates} states), linearised at rest:",
                  lin.format_modal_table(rows), ""]
    parts.append("Dominant coordinate from participation factors (analysis.linearize).")
    return "\n".join(parts)


def _percent(value: Any) -> float:
    return 100 * (np.nan if value is None else value)


def abc_summary(abc: AbcResult | None, responses: dict[str, SimulationResult]) -> str:
    """The ABCF tuning summary: centres, the tuning run's improvement, this report's runs.

    Parameters
    ----------
    abc : AbcResult or None
        The tuning result (None: the paper's Table 3 centres).
    responses : dict of str to SimulationResult
        Runs on the training square road, ``"passive"`` among them for the
        reductions.

    Returns
    -------
    str
    """
    lines = []
    if abc is None:
        lines += ["No --abc file: ABCF uses the paper's Table 3 centres with the default "
                  "closed-loop settings.", "", "Output centres [N] (paper's Table 3):",
                  format_centres_table(TABLE3)]
    else:
        lines += [f"ABC result: {abc.path}", f"command: {abc.command or '?'}",
                  f"message: {abc.message}", f"stats: {json.dumps(abc.stats)}", "",
                  "Output centres [N] in the layout of Table 3 ('(paper)' = Table 3):",
                  format_centres_table(abc.centres, TABLE3), "",
                  "Improvement over passive on the training road (from the ABC run):",
                  f"{'output':8s}{'ISE red.':>10s}{'peak red.':>11s}{'Table 3 ISE':>13s}"
                  f"{'Table 3 peak':>14s}"]
        paper = abc.table3.get("outputs", {})
        for n, m in abc.improvement.get("outputs", {}).items():
            p = paper.get(n, {})
            lines.append(f"{n:8s}{_percent(m['ise_reduction']):9.1f}%"
                         f"{_percent(m['peak_reduction']):10.1f}%"
                         f"{_percent(p.get('ise_reduction')):12.1f}%"
                         f"{_percent(p.get('peak_reduction')):13.1f}%")
    if "passive" in responses and len(responses) > 1:
        lines += ["", "This report's runs on the training square road (reduction of ISE / peak "
                      "against passive):",
                  f"{'output':8s}" + "".join(f"{n + ' ISE':>12s}{n + ' peak':>12s}"
                                             for n in responses if n != "passive")]
        base = responses["passive"].metrics()
        for out in RESPONSE_OUTPUTS:
            row = f"{out:8s}"
            for n, r in responses.items():
                if n == "passive":
                    continue
                m = r.metrics([out])[out]
                row += (f"{100 * (1 - m['ise'] / base[out]['ise']):11.1f}%"
                        f"{100 * (1 - m['peak'] / base[out]['peak']):11.1f}%")
            lines.append(row)
    return "\n".join(lines)


def seeds_summary_text(seeds: Any) -> str:
    """The ABCF tuning summary of a seeds folder: seeds, and each output's reductions over them.

    Parameters
    ----------
    seeds : tuning.seeds.summary.SeedsResult
        :func:`tuning.seeds.summary.read_seeds` of the ``--abc`` folder.

    Returns
    -------
    str
        The reductions of ISE and peak on the training road (from the tuning
        runs, ``seeds_summary.json``) as mean +- std [min, max] over the seeds.
    """
    summary = seeds.summary
    lines = [f"ABC seeds folder: {seeds.folder}", f"command: {summary.get('command') or '?'}",
             f"seeds with a result: {list(seeds.seeds)}"
             + (f"; no finite cost: {list(seeds.failed_seeds)}" if seeds.failed_seeds else ""),
             f"statistics: {summary.get('statistics', '')}", "",
             "Improvement over passive on the training road (from the ABC runs), over the seeds:",
             f"{'output':8s}{'ISE red. mean +- std':>24s}{'[min, max]':>20s}"
             f"{'peak red. mean +- std':>24s}{'[min, max]':>20s}"]

    def cell(st: Any) -> str:
        if not isinstance(st, dict):
            return f"{'-':>24s}{'':>20s}"
        span = f"[{100 * st['min']:.1f}, {100 * st['max']:.1f}] %"
        return f"{100 * st['mean']:>13.1f} +- {100 * st['std']:5.1f} %{span:>20s}"

    for name, m in (summary.get("outputs") or {}).items():
        lines.append(f"{name:8s}{cell(m.get('ise_reduction'))}{cell(m.get('peak_reduction'))}")
    lines += ["", "Each seed's centres: seed_N/abc_result.json; the comparison and sweeps "
                  "below show every seed's ABCF as mean and spread."]
    return "\n".join(lines)


def comparison_text(result: Any) -> str:
    """The headline table of every comparison case (:func:`analysis.compare.format_table`).

    Parameters
    ----------
    result : ComparisonResult

    Returns
    -------
    str
    """
    lines = ["Headline measures per case (values in display units; red. = reduction against "
             "passive). Cases and measures: docs/comparison.md.", "",
             cmp.headline_tables(result, describe=True)]
    if result.notes:
        lines += ["Notes:"] + [f"  - {n}" for n in result.notes]
    return "\n".join(lines)


# --------------------------------------------------------------------------
# the report
# --------------------------------------------------------------------------
def collect_report(out_dir: str | Path = "reports", abc: str | Path | None = None, *,
                   quick: bool = False, parameters: Parameters | None = None,
                   cache_dir: str | Path | None = None, use_cache: bool = True,
                   workers: int = DEFAULT_WORKERS, command: str | None = None,
                   progress: bool = False, contenders: Sequence[str] = CONTENDER_KINDS,
                   sweep_settings: "sw.SweepSettings | None" = None,
                   lqr: str | Path | None = None,
                   force_bound: float | None = DEFAULT_FORCE_BOUND) -> ReportData:
    """Run (or read from the sweep cache) everything the report shows.

    Parameters
    ----------
    out_dir, abc, quick, parameters, cache_dir, use_cache, workers, command, progress, \
contenders, sweep_settings, lqr, force_bound : see :func:`build_report`
        The same arguments.

    Returns
    -------
    ReportData
    """
    parameters = parameters or Parameters()
    out = Path(out_dir)
    notes: list[str] = []
    kinds = [k.strip().lower() for k in contenders if k.strip()]
    specs_c = sw.contender_specs(kinds, abc, parameters, lqr=lqr,
                                 force_bound=force_bound)  # checks the --abc file first
    seeded = sw.is_seeds_folder(abc)
    result = read_result(abc) if abc is not None and not seeded else None
    seeds = None
    if seeded:
        from tuning.seeds.summary import read_seeds as load_seeds
        seeds = load_seeds(abc)
        notes.append(f"ABCF over seeds {list(seeds.seeds)} of {abc}: every seed simulated, "
                     "swept and compared; shown as mean and spread")
        if seeds.failed_seeds:
            notes.append(f"seeds {list(seeds.failed_seeds)} of {abc} found no finite cost "
                         "and are left out")
    if abc is None and "abcf" in kinds:
        notes.append("no --abc file: ABCF uses the paper's Table 3 centres")
    settings = sweep_settings or (sw.SweepSettings.quick() if quick else sw.SweepSettings())
    specs = sw.define_sweeps("all", settings, sw.parameter_overrides(parameters))
    sweeps = sw.run_sweeps(specs, specs_c,
                           cache_dir=Path(cache_dir) if cache_dir else out / "sweeps" / "cache",
                           use_cache=use_cache, workers=workers, progress=progress,
                           point5=settings.point5, settings=settings, notes=notes)
    built = [c.build() for c in specs_c]
    road = training_road(periods=QUICK_PERIODS if quick else TRAINING_PERIODS)
    responses = {}
    for c in built:
        try:
            sim = c.simulator()
            responses[c.name] = sim.run(road, parameters,
                                        x0=rest_state(c, parameters, simulator=sim))
        except SimulationError as exc:
            notes.append(f"{c.name} diverged on the training road: {exc}")
        except ValueError as exc:  # no rest state (a limit cycle): not run
            notes.append(f"{c.name} is not shown on the training road: {exc}")
    comparison = cmp.compare(built, default_cases(duration=QUICK_CASE_DURATION if quick
                                                  else None),
                             parameters, keep_results=False)
    cmd = command or f"analysis.report.build_report(out_dir={str(out)!r}, abc={abc!r}, " \
                     f"quick={quick})"
    lqr_spec = next((c for c in specs_c if c.name == "LQR"), None)
    design = None if lqr_spec is None else lqr_module.design_lqr(
        parameters, None if lqr_spec.lqr_weights is None else dict(lqr_spec.lqr_weights),
        model=lqr_spec.lqr_model)
    return ReportData(command=cmd, quick=quick, parameters=parameters, abc=result, road=road,
                      responses=responses, modal=modal_text(parameters), lqr=design,
                      sweeps=sweeps, comparison=comparison, notes=tuple(notes), seeds=seeds)


def report_pages(data: ReportData) -> list[tuple[str, Figure]]:
    """The pages of the report, ``[(page title, figure), ...]`` in order.

    Parameters
    ----------
    data : ReportData
        From :func:`collect_report`.

    Returns
    -------
    list of (str, Figure)
    """
    def texts(title: str, text: str) -> list[tuple[str, Figure]]:
        return text_pages(title, text)

    pages = [(REPORT_TITLE, text_page(REPORT_TITLE, _title_text(
        data.command, package_versions(), data.notes, data.quick), subtitle=PAPER_TITLE))]
    from analysis.diagrams import diagram_figures
    titles = {"fig1_vehicle": "Fig. 1 analogue: the vehicle model",
              "fig2_fuzzy": "Fig. 2 analogue: the fuzzy controller",
              "fig3_abcf_loop": "Fig. 3 analogue: the ABCF scheme"}
    pages += [(titles[name], fig) for name, fig in diagram_figures(data.parameters)]
    pages += texts("Vehicle and actuator parameters", parameter_table(data.parameters))
    pages += texts("Linear model: modes at rest", data.modal)
    if data.seeds is not None:
        pages += texts("ABCF tuning summary over the seeds", seeds_summary_text(data.seeds))
    else:
        pages += texts("ABCF tuning summary", abc_summary(data.abc, data.responses))
    if data.lqr is not None:
        pages += texts("LQR design summary", lqr_module.design_summary(data.lqr))
    if data.responses:
        span = f"{data.road.duration:.1f} s"
        shown = cmp.plotted_span(data.road)
        pages.append(("Time responses on the training square road (Fig. 11 analogue)",
                      plot_responses(data.responses, FIG11_OUTPUTS, road=data.road, t_range=shown,
                                     title="Fig. 11 analogue: displacement at P1..P4 and the "
                                           f"seat P5, training square road ({span})")))
        pages.append(("Time responses on the training square road (Fig. 12 analogue)",
                      plot_responses(data.responses, FIG12_OUTPUTS, road=data.road, t_range=shown,
                                     title="Fig. 12 analogue: centre Pc, pitch and roll, "
                                           f"training square road ({span})")))
    pages += sw.sweep_figures(data.sweeps)
    pages += texts("Sweep tables", sw.format_summary(data.sweeps))
    if spread_module.has_seeds(data.comparison):  # ABCF as mean and spread over the seeds
        pages += texts("Comparison over the seeds (analysis.compare)",
                       spread_module.spread_summary_text(data.comparison))
        pages.append(("Reductions against passive over the seeds",
                      spread_module.spread_reduction_figure(data.comparison)))
    else:
        pages += texts("Comparison tables (analysis.compare)",
                       comparison_text(data.comparison))
    return pages


def build_report(out_dir: str | Path = "reports", abc: str | Path | None = None, *,
                 quick: bool = False, parameters: Parameters | None = None,
                 cache_dir: str | Path | None = None, use_cache: bool = True,
                 workers: int = DEFAULT_WORKERS, command: str | None = None,
                 progress: bool = False, contenders: Sequence[str] = CONTENDER_KINDS,
                 sweep_settings: "sw.SweepSettings | None" = None,
                 lqr: str | Path | None = None,
                 force_bound: float | None = DEFAULT_FORCE_BOUND) -> Report:
    """Run (or read from the cache) everything and write the report PDF.

    :func:`collect_report` computes what the pages show, :func:`report_pages`
    draws them and :func:`model.workbench.outputs.write_file_set` writes the PDF
    atomically, then :data:`MANIFEST` (its size and SHA-256) last.

    Parameters
    ----------
    out_dir : path
        Folder of ``analysis_report.pdf``.
    abc : path, optional
        ``abc_result.json`` of ``python -m tuning.abc`` (default: the
        paper's Table 3 centres, with a note), or the folder of
        ``python -m tuning.abc --seeds`` (every seed, shown as mean and spread).
    quick : bool
        Short runs and few points (:meth:`analysis.sweeps.SweepSettings.quick`,
        one period of the training road, 2 s comparison cases).
    parameters : Parameters, optional
        Plant parameters (default: the paper's).
    cache_dir : path, optional
        Sweep cache (default ``out_dir/sweeps/cache``, the default of
        ``python -m analysis.sweeps --out out_dir/sweeps``).
    use_cache : bool
        Read cached sweeps.
    workers : int
        Threads per batch of sweep runs.
    command : str, optional
        Shown on the title page.
    progress : bool
        Progress bar of the sweeps.
    contenders : sequence of str
        Kinds (:data:`analysis.options.CONTENDER_KINDS`).
    sweep_settings : SweepSettings, optional
        Overrides the sweep settings chosen by ``quick``.
    lqr : path, optional
        A tuned LQR (``python -m tuning.abc --controller lqr``): the LQR
        contender uses it, the Bryson LQR is shown beside it as ``LQR-Bryson``.
    force_bound : float or None
        Equal authority: every controller's forces within ``+-force_bound`` [N].

    Returns
    -------
    Report
    """
    t0 = time.perf_counter()
    data = collect_report(out_dir, abc, quick=quick, parameters=parameters,
                          cache_dir=cache_dir, use_cache=use_cache, workers=workers,
                          command=command, progress=progress, contenders=contenders,
                          sweep_settings=sweep_settings, lqr=lqr, force_bound=force_bound)
    pages = report_pages(data)
    titles = tuple(t for t, _ in pages)
    pdf = pdf_bytes([fig for _, fig in pages],
                    {"Title": REPORT_TITLE, "Subject": " | ".join(titles)[:2000]})
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    write_file_set(out, {REPORT_NAME: pdf}, MANIFEST, {"command": data.command})
    return Report(path=out / REPORT_NAME, pages=titles, notes=data.notes, sweeps=data.sweeps,
                  wall_time=time.perf_counter() - t0)


# --------------------------------------------------------------------------
# command line
# --------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m analysis.report``.

    Returns
    -------
    argparse.ArgumentParser
    """
    p = command_parser(
        "analysis.report",
        "Write one PDF with the parameters, modes, ABCF tuning summary, time "
        "responses (Figs 11-12), robustness and uncertainty sweeps (Fig. 13) and "
        "comparison tables.")
    add_abc_argument(p, help="abc_result.json of python -m tuning.abc, or the --out folder "
                             "of python -m tuning.abc --seeds (every seed, shown as mean and "
                             "spread) (default: paper's Table 3)")
    add_output_argument(p, "reports")
    p.add_argument("--quick", action="store_true", help="short runs and few points")
    add_contenders_argument(p)
    add_lqr_argument(p)
    add_force_bound_argument(p)
    add_cache_arguments(p, "sweep cache (default OUT/sweeps/cache)",
                        no_cache_help="recompute the sweeps")
    add_workers_argument(p)
    add_quiet_argument(p)
    add_parameter_arguments(p)
    return p


def _check(args: argparse.Namespace) -> tuple[Parameters, list[str], Path, Path | None]:
    """Check every input before anything is computed: values, files, folders.

    Returns
    -------
    (Parameters, list of str, Path, Path or None)
        The parameters, the contender kinds, the output folder and the
        ``--cache`` folder.

    Raises
    ------
    ValueError
        One line naming the option or file at fault.
    """
    require_not_empty(args, "--out", "--cache", "--config")
    require_int("--workers", args.workers, 1)
    if args.abc is not None and not sw.is_seeds_folder(args.abc):
        read_abc_file(args.abc)  # a bad --abc file: one line naming it
    check_config_file(args.config)
    parameters = parameters_from_args(args)
    kinds = parse_contenders(args.contenders)
    if args.lqr is not None and not sw.is_seeds_folder(args.lqr):
        read_lqr_file(args.lqr)  # a bad --lqr file: one line naming it
    force_bound_from_args(args)
    sw.contender_specs(kinds, args.abc, parameters, lqr=args.lqr)  # unknown kinds
    out = check_output_folder(args.out, "--out")
    for name in (REPORT_NAME, MANIFEST):
        if (out / name).is_dir():
            raise ValueError(f"--out {out}: {name} there is a folder; remove it or choose "
                             f"another --out")
    cache = check_output_folder(args.cache, "--cache") if args.cache else None
    if cache is None:
        check_output_folder(out / "sweeps" / "cache", "--out")
    return parameters, kinds, out, cache


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m analysis.report``: parse, check and call :func:`build_report`.

    Every input is checked before anything is computed; the output folder is
    locked while the report is made (:class:`model.workbench.outputs.FolderLock`).

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0, or 130 / 143 when stopped by SIGINT / SIGTERM (errors raise;
        :func:`model.workbench.cli.run_main` turns them into one line and exit code 2).
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    args = build_parser().parse_args(argv)
    parameters, kinds, out, cache = _check(args)
    with FolderLock(out, "--out"):
        try:
            report = build_report(out, args.abc, quick=args.quick, parameters=parameters,
                                  cache_dir=cache, use_cache=not args.no_cache,
                                  workers=args.workers,
                                  command="python -m analysis.report " + shlex.join(argv),
                                  progress=not args.quiet, contenders=kinds, lqr=args.lqr,
                                  force_bound=force_bound_from_args(args))
        except KeyboardInterrupt as exc:  # SIGTERM arrives as model.workbench.cli.Terminated (run_main)
            name, code = ("SIGTERM", 143) if isinstance(exc, Terminated) else ("SIGINT", 130)
            print(f"interrupted ({name}): the report was not written (the one in --out {out}, "
                  f"if any, is unchanged); the sweeps finished so far are kept in the cache, "
                  f"so the same command resumes from there", file=sys.stderr)
            return code
    for n in report.notes:
        print(f"note: {n}", file=sys.stderr)
    print(f"wrote {report.path} ({len(report.pages)} pages) and {MANIFEST} in "
          f"{report.wall_time:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main))
