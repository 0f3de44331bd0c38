"""The analysis report: one multi-page PDF of the whole reproduction.

:func:`build_report` writes ``analysis_report.pdf`` (atomically) with, in
order: a title page (command, date, package versions), the parameter table,
the linear model's modes (:mod:`analysis.linearize`), the ABCF tuning summary
(from an ``abc_result.json``), the time responses of passive, ABCF and LQR on
the training square road (the paper's Figs 11 and 12), the robustness sweeps
(Fig. 13 a-d) and the uncertainty sweeps (:mod:`analysis.sweeps`, read from
its cache when they were computed before), their tables, and the comparison
tables (:mod:`analysis.compare`). Parts whose module is missing are replaced
by a page that says so.

Command line (only parses arguments and calls :func:`build_report`)::

    python -m analysis.report --abc reports/abc/abc_result.json --out reports/
"""

from __future__ import annotations

import argparse
import datetime as _dt
import importlib
import importlib.util
import inspect
import io
import json
import re
import shlex
import sys
import time
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.backends.backend_pdf import PdfPages  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from model.files import atomic_write_bytes, package_versions  # noqa: E402
from model.parameters import Hydraulics, Parameters, Uncertainty, Vehicle  # noqa: E402

from . import sweeps as sw  # noqa: E402

__all__ = ["Report", "build_report", "parameter_table", "text_pages", "build_parser", "main",
           "REPORT_NAME"]

REPORT_NAME = "analysis_report.pdf"
"""File name of the report inside the output folder."""

_LINES_PER_PAGE = 88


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
        Parts that were missing or runs that failed.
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


# --------------------------------------------------------------------------
# pages
# --------------------------------------------------------------------------
def _text_figure(title: str, text: str, fontsize: float = 7.0) -> Figure:
    fig = plt.figure(figsize=(8.27, 11.69))
    fig.text(0.06, 0.965, title, fontsize=13, weight="bold", va="top")
    fig.text(0.06, 0.935, text, family="monospace", fontsize=fontsize, va="top")
    return fig


def text_pages(title: str, text: str, lines_per_page: int = _LINES_PER_PAGE
               ) -> list[tuple[str, Figure]]:
    """A long text as titled A4 pages: ``[(page title, figure), ...]``.

    Pages after the first are titled ``"<title> (k/n)"``.
    """
    lines = text.splitlines() or [""]
    chunks = [lines[i:i + lines_per_page] for i in range(0, len(lines), lines_per_page)]
    out = []
    for k, chunk in enumerate(chunks, 1):
        t = title if len(chunks) == 1 else f"{title} ({k}/{len(chunks)})"
        out.append((t, _text_figure(t, "\n".join(chunk))))
    return out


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
    """Plain-text table of every flat parameter: group, name, value, unit, default."""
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
    lines += ["", "* = overridden (--set / --config). Sources: docs/model.md (paper appendix, "
                  "SPEC sections 3-4)."]
    return "\n".join(lines)


def _title_page(command: str, versions: dict, notes: Sequence[str], quick: bool) -> Figure:
    date = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    text = [f"command : {command}", f"date    : {date}",
            f"mode    : {'quick (short runs, few points)' if quick else 'full'}", "",
            "Package versions:"] + [f"  {k:18s}{v}" for k, v in versions.items()]
    if notes:
        text += ["", "Notes:"] + [f"  - {n}" for n in notes]
    text += ["", "Contents: parameters; linear model modes; ABCF tuning summary; time "
                 "responses", "(Figs 11-12); robustness sweeps (Fig. 13 a-d); uncertainty "
                 "sweeps; sweep", "tables; comparison tables. Definitions: docs/sweeps.md, "
                 "docs/comparison.md."]
    fig = plt.figure(figsize=(8.27, 11.69))
    fig.text(0.06, 0.93, "ABCF active suspension: analysis report", fontsize=17, weight="bold")
    fig.text(0.06, 0.905, "Reproduction of 'Design of ABCF Control Scheme for Full Vehicle "
                          "Nonlinear Active Suspension System with Passenger Seat'",
             fontsize=8.5, style="italic")
    fig.text(0.06, 0.87, "\n".join(text), family="monospace", fontsize=7.5, va="top")
    return fig


def _modal_text(parameters: Parameters) -> tuple[str, str | None]:
    try:
        lin = importlib.import_module("analysis.linearize")
    except ImportError as exc:
        return (f"analysis.linearize is not available ({exc}); no modal table.",
                "modal table missing: analysis.linearize not importable")
    from model.dynamics import build_plant
    parts = []
    for label, plant in (("Passive vehicle (16 states)", build_plant(False)),
                         ("Active vehicle, force-tracking actuators, open loop (21 states)",
                          build_plant(True, "force"))):
        rows = lin.modal_table(lin.linear_system(plant, parameters))
        parts += [label + ", linearised at rest:", lin.format_modal_table(rows), ""]
    parts.append("Dominant coordinate from participation factors (analysis.linearize).")
    return "\n".join(parts), None


def _abc_summary(abc: str | Path | None, responses: dict) -> str:
    from fuzzy.abcf import TABLE3
    from tuning.report import format_centres_table
    lines = []
    if abc is None:
        lines += ["No --abc file: ABCF uses the paper's Table 3 centres with the default "
                  "closed-loop settings.", "", "Output centres [N] (paper's Table 3):",
                  format_centres_table(TABLE3)]
    else:
        data = json.loads(Path(abc).read_text())
        centres = np.asarray(data["centres_table3_layout"], float).T
        lines += [f"ABC result: {abc}", f"command: {data.get('command', '?')}",
                  f"message: {data.get('message', '')}",
                  f"stats: {json.dumps(data.get('stats', {}))[:180]}", "",
                  "Output centres [N] in the layout of Table 3 ('(paper)' = Table 3):",
                  format_centres_table(centres, TABLE3), "",
                  "Improvement over passive on the training road (from the ABC run):",
                  f"{'output':8s}{'ISE red.':>10s}{'peak red.':>11s}{'Table 3 ISE':>13s}"
                  f"{'Table 3 peak':>14s}"]
        mine = data.get("improvement_over_passive", {}).get("outputs", {})
        paper = data.get("paper_table3_in_this_loop", {}).get("outputs", {})
        for n, m in mine.items():
            p = paper.get(n, {})
            lines.append(f"{n:8s}{100 * m['ise_reduction']:9.1f}%{100 * m['peak_reduction']:10.1f}%"
                         f"{100 * p.get('ise_reduction', np.nan):12.1f}%"
                         f"{100 * p.get('peak_reduction', np.nan):13.1f}%")
    if "passive" in responses and len(responses) > 1:
        lines += ["", "This report's runs on the training square road (reduction of ISE / peak "
                      "against passive):",
                  f"{'output':8s}" + "".join(f"{n + ' ISE':>12s}{n + ' peak':>12s}"
                                             for n in responses if n != "passive")]
        base = responses["passive"].metrics()
        for out in ("z_s1", "z_s2", "z_s3", "z_s4", "z_us5", "z_c", "pitch", "roll"):
            row = f"{out:8s}"
            for n, r in responses.items():
                if n == "passive":
                    continue
                m = r.metrics([out])[out]
                row += (f"{100 * (1 - m['ise'] / base[out]['ise']):11.1f}%"
                        f"{100 * (1 - m['peak'] / base[out]['peak']):11.1f}%")
            lines.append(row)
    return "\n".join(lines)


def _comparison_pages(contenders: list, parameters: Parameters, quick: bool
                      ) -> tuple[list[tuple[str, Figure]], str | None]:
    try:
        cmp = importlib.import_module("analysis.compare")
    except ImportError as exc:
        return (text_pages("Comparison tables", f"analysis.compare is not available ({exc})."),
                "comparison tables missing: analysis.compare not importable")
    cases = cmp.default_cases(duration=2.0 if quick else None)
    result = cmp.compare(contenders, cases, parameters, keep_results=False)
    keys = [k for _, k in cmp.HEADLINE]
    lines = ["Headline measures per case (values in display units; red. = reduction against "
             "passive). Cases and measures: docs/comparison.md.", ""]
    for case in result.cases:
        lines += [f"{case.name}: {getattr(case, 'description', '')}",
                  cmp.format_table(result, case.name, keys), ""]
    if result.notes:
        lines += ["Notes:"] + [f"  - {n}" for n in result.notes]
    return text_pages("Comparison tables (analysis.compare)", "\n".join(lines)), None


# --------------------------------------------------------------------------
# the report
# --------------------------------------------------------------------------
def build_report(out_dir: str | Path = "reports", abc: str | Path | None = None, *,
                 quick: bool = False, parameters: Parameters | None = None,
                 cache_dir: str | Path | None = None, use_cache: bool = True,
                 workers: int = 2, command: str | None = None, progress: bool = False,
                 contenders: Sequence[str] = sw.CONTENDER_KINDS,
                 sweep_settings: "sw.SweepSettings | None" = None) -> Report:
    """Run (or read from the cache) everything and write the report PDF.

    Parameters
    ----------
    out_dir : path
        Folder of ``analysis_report.pdf``.
    abc : path, optional
        ``abc_result.json`` of ``python -m tuning.abc`` (default: the
        paper's Table 3 centres, with a note).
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
        Kinds (:data:`analysis.sweeps.CONTENDER_KINDS`); LQR is dropped with
        a note when :mod:`analysis.lqr` is missing.
    sweep_settings : SweepSettings, optional
        Overrides the sweep settings chosen by ``quick``.

    Returns
    -------
    Report
    """
    from model.simulation import SimulationError
    from model.roads import training_road
    t0 = time.perf_counter()
    parameters = parameters or Parameters()
    out = Path(out_dir)
    notes: list[str] = []
    kinds = [k.strip().lower() for k in contenders if k.strip()]
    if "lqr" in kinds:
        if importlib.util.find_spec("analysis.lqr") is None:
            kinds.remove("lqr")
            notes.append("LQR left out: analysis.lqr is not available")
    if abc is None and "abcf" in kinds:
        notes.append("no --abc file: ABCF uses the paper's Table 3 centres")
    specs_c = sw.contender_specs(kinds, abc, parameters)
    settings = sweep_settings or (sw.SweepSettings.quick() if quick else sw.SweepSettings())
    specs = sw.define_sweeps("all", settings, sw.parameter_overrides(parameters))
    sweeps = sw.run_sweeps(specs, specs_c,
                           cache_dir=Path(cache_dir) if cache_dir else out / "sweeps" / "cache",
                           use_cache=use_cache, workers=workers, progress=progress,
                           point5=settings.point5, settings=settings, notes=notes)
    built = [c.build() for c in specs_c]
    road = training_road(periods=1.0 if quick else 3.0)
    responses = {}
    for c in built:
        try:
            responses[c.name] = c.simulator().run(road, parameters)
        except SimulationError as exc:
            notes.append(f"{c.name} diverged on the training road: {exc}")

    pages: list[tuple[str, Figure]] = []
    versions = package_versions()
    cmd = command or f"analysis.report.build_report(out_dir={str(out)!r}, abc={abc!r}, " \
                     f"quick={quick})"
    modal, missing = _modal_text(parameters)
    if missing:
        notes.append(missing)
    try:
        comparison, missing = _comparison_pages(built, parameters, quick)
    except SimulationError as exc:  # compare reports divergence itself; belt and braces
        comparison, missing = text_pages("Comparison tables", str(exc)), str(exc)
    if missing:
        notes.append(missing)
    pages.append(("ABCF active suspension: analysis report",
                  _title_page(cmd, versions, notes, quick)))
    pages += text_pages("Vehicle and actuator parameters", parameter_table(parameters))
    pages += text_pages("Linear model: modes at rest", modal)
    pages += text_pages("ABCF tuning summary", _abc_summary(abc, responses))
    if "LQR" in [c.name for c in built]:
        lqr_module = importlib.import_module("analysis.lqr")
        pages += text_pages("LQR design summary",
                            lqr_module.design_summary(lqr_module.design_lqr(parameters)))
    if responses:
        from model.plots import plot_responses
        span = f"{road.duration:.1f} s"
        pages.append(("Time responses on the training square road (Fig. 11 analogue)",
                      plot_responses(responses, ("z_s1", "z_s2", "z_s3", "z_s4", "z_us5"),
                                     title="Fig. 11 analogue: displacement at P1..P4 and the "
                                           f"seat P5, training square road ({span})")))
        pages.append(("Time responses on the training square road (Fig. 12 analogue)",
                      plot_responses(responses, ("z_c", "pitch", "roll"),
                                     title="Fig. 12 analogue: centre Pc, pitch and roll, "
                                           f"training square road ({span})")))
    pages += sw.sweep_figures(sweeps)
    pages += text_pages("Sweep tables", sw.format_summary(sweeps))
    pages += comparison

    buf = io.BytesIO()
    titles = tuple(t for t, _ in pages)
    with PdfPages(buf, metadata={"Title": "ABCF active suspension: analysis report",
                                 "Subject": " | ".join(titles)[:2000]}) as pdf:
        for _, fig in pages:
            pdf.savefig(fig)
            plt.close(fig)
    path = atomic_write_bytes(out / REPORT_NAME, buf.getvalue())
    return Report(path=path, pages=titles, notes=tuple(notes), sweeps=sweeps,
                  wall_time=time.perf_counter() - t0)


# --------------------------------------------------------------------------
# command line
# --------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m analysis.report``."""
    from model.cli import add_parameter_arguments
    p = argparse.ArgumentParser(
        prog="python -m analysis.report",
        description="Write one PDF with the parameters, modes, ABCF tuning summary, time "
                    "responses (Figs 11-12), robustness and uncertainty sweeps (Fig. 13) and "
                    "comparison tables.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--abc", metavar="FILE",
                   help="abc_result.json of python -m tuning.abc (default: paper's Table 3)")
    p.add_argument("--out", default="reports", help="output folder")
    p.add_argument("--quick", action="store_true", help="short runs and few points")
    p.add_argument("--contenders", default="passive,abcf,lqr",
                   help="comma-separated: " + ", ".join(sw.CONTENDER_KINDS))
    p.add_argument("--cache", metavar="DIR", help="sweep cache (default OUT/sweeps/cache)")
    p.add_argument("--no-cache", action="store_true", help="recompute the sweeps")
    p.add_argument("--workers", type=int, default=2, help="threads per batch")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    add_parameter_arguments(p)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m analysis.report``: parse and call :func:`build_report`."""
    from model.cli import parameters_from_args
    argv = list(sys.argv[1:] if argv is None else argv)
    args = build_parser().parse_args(argv)
    report = build_report(args.out, args.abc, quick=args.quick,
                          parameters=parameters_from_args(args), cache_dir=args.cache,
                          use_cache=not args.no_cache, workers=args.workers,
                          command="python -m analysis.report " + shlex.join(argv),
                          progress=not args.quiet,
                          contenders=[c for c in args.contenders.split(",") if c.strip()])
    for n in report.notes:
        print(f"note: {n}", file=sys.stderr)
    print(f"wrote {report.path} ({len(report.pages)} pages) in {report.wall_time:.1f} s")
    return 0


if __name__ == "__main__":
    from analysis.report import main as _main
    from model.cli import run_main
    sys.exit(run_main(_main))
