"""The analysis report: one multi-page PDF of the whole reproduction.

:func:`build_report` runs (or reads from the sweep cache) everything the
report shows, collected in a :class:`analysis.reporting.collect.ReportData` by
:func:`analysis.reporting.collect.collect_report`; :func:`report_pages` turns
it into the pages and :func:`model.workbench.outputs.write_file_set` writes
``analysis_report.pdf`` atomically. The pages, in order: a title page
(command, date, package versions), the paper's Figs 1-3 drawn by code
(:mod:`analysis.diagrams`), the parameter table, the linear model's modes
(:mod:`analysis.linear`), the ABCF tuning summary (from an
``abc_result.json``, read by :func:`tuning.results.read_result`), the LQR
design, the time responses of passive, ABCF and LQR on the training square
road (the paper's Figs 11 and 12), the robustness sweeps (Fig. 13 a-d) and the
uncertainty sweeps (:mod:`analysis.sweeps`), their tables, and the comparison
tables (:mod:`analysis.comparison`).

``abc`` may name a seeds folder (``python -m tuning.abc --seeds``): every
seed's ABCF is simulated, swept and compared; the tuning summary lists the
seeds' spread (``seeds_summary.json``), the sweep pages show ABCF as the mean
over the seeds with a min..max band and std error bars
(:mod:`analysis.sweeps.plots`), and the comparison pages show mean +- std
tables and reductions with error bars (:mod:`analysis.comparison`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

from model.compute.batch import DEFAULT_WORKERS
from model.controllers import lqr as lqr_module
from model.feedback import CONTROLLED_POINTS
from model.parameters import Parameters
from model.plots import plot_responses
from model.workbench.figures import pdf_bytes, text_page, text_pages
from model.workbench.files import package_versions
from model.workbench.outputs import write_file_set

from analysis import sweeps as sw
from analysis.comparison.figures import plotted_span, reduction_figure
from analysis.comparison.seeds import has_seeds
from analysis.comparison.tables import summary_text
from analysis.diagrams.figures import diagram_figures
from analysis.options import CONTENDER_KINDS, DEFAULT_FORCE_BOUND
from analysis.reporting.collect import ReportData, collect_report
from analysis.reporting.texts import (abc_summary, comparison_text, parameter_table,
                                      seeds_summary_text, title_text)

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["REPORT_NAME", "MANIFEST", "REPORT_TITLE", "PAPER_TITLE", "FIG11_OUTPUTS",
           "FIG12_OUTPUTS", "Report", "report_pages", "build_report"]

REPORT_NAME = "analysis_report.pdf"
"""File name of the report inside the output folder."""


MANIFEST = "report.manifest.json"
"""Manifest of the report's result set, written after the PDF
(:func:`model.workbench.outputs.write_file_set`)."""


REPORT_TITLE = "ABCF active suspension: analysis report"
"""Title of the report (first page and PDF metadata)."""


PAPER_TITLE = ("Reproduction of 'Design of ABCF Control Scheme for Full Vehicle Nonlinear "
               "Active Suspension System with Passenger Seat'")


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

    pages = [(REPORT_TITLE, text_page(REPORT_TITLE, title_text(
        data.command, package_versions(), data.notes, data.quick), subtitle=PAPER_TITLE))]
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
        pages += texts("LQR design summary",
                       lqr_module.design_summary(data.lqr, force_bound=data.force_bound))
    if data.responses:
        span = f"{data.road.duration:.1f} s"
        shown = plotted_span(data.road)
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
    if has_seeds(data.comparison):  # ABCF as mean and spread over the seeds
        pages += texts("Comparison over the seeds (analysis.compare)",
                       summary_text(data.comparison))
        pages.append(("Reductions against passive over the seeds",
                      reduction_figure(data.comparison)))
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
