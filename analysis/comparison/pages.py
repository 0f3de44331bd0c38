"""The pages of ``comparison.pdf``: the summary, the reduction chart and every case's pages.

Per case (:func:`case_pages`): its measure table (:func:`analysis.comparison.tables.case_table`)
on one or more A4 pages, the displacement responses (P1..P5, Pc, pitch, roll,
with the road height) and the accelerations, travels, tyre loads and forces;
with seeds groups every seed's trace is drawn.
"""

from __future__ import annotations

import textwrap
from pathlib import Path
from typing import TYPE_CHECKING

from model.plots import RESPONSE_OUTPUTS, plot_responses
from model.workbench.figures import CHARS_PER_LINE, TITLE_WIDTH, text_page, text_pages
from model.workbench.figures import write_pdf as write_pages

from analysis.comparison.figures import RIDE_OUTPUTS, plotted_span, reduction_figure
from analysis.comparison.run import ComparisonResult
from analysis.comparison.seeds import seeds_groups
from analysis.comparison.spread import group_spreads
from analysis.comparison.tables import case_table, summary_text

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["PDF_TITLE", "TABLE_FONTSIZE", "TABLE_ROWS", "SUMMARY_LINES", "table_pages",
           "case_pages", "comparison_pages", "write_pdf"]

PDF_TITLE = "Passive vs ABCF vs LQR: comparison"
"""Title of ``comparison.pdf`` (PDF metadata)."""


TABLE_FONTSIZE = 6.3
"""Font size of the table pages [pt]."""

TABLE_ROWS = 88
"""Measures per table page at :data:`TABLE_FONTSIZE` (94 lines fit an A4 text page);
a case's full table (about 103 measures with the travel, stop, lift-off, relief and
authority measures) takes two pages."""

SUMMARY_LINES = 80
"""Lines of the summary a page with seeds groups, in the tables' font (which holds 91),
a few left for the wrapped provenance lines."""


def table_pages(title: str, table: str, rows_per_page: int = TABLE_ROWS,
                header: int = 2) -> list[Figure]:
    """A measure table as A4 text pages, each with the table's head.

    Parameters
    ----------
    title : str
        Page title; pages after the first of several are titled ``"<title> (k/n)"``.
    table : str
        Monospace table, one line a row.
    rows_per_page : int
        Lines of the body a page (after the head), three fewer when the title
        takes two lines.
    header : int
        Lines of the table's head, repeated on every page.

    Returns
    -------
    list of Figure
        At least one page, in the font of :data:`TABLE_FONTSIZE` [pt], smaller
        when the widest line would not fit the page otherwise (a row is never
        wrapped).
    """
    lines = table.splitlines()
    head, body = lines[:header], lines[header:]
    # a title on two lines takes the place of three rows (the page's title is 13 pt)
    rows_per_page -= 3 * (len(textwrap.wrap(f"{title} (9/9)", TITLE_WIDTH)) - 1)
    chunks = [body[i:i + rows_per_page] for i in range(0, len(body), rows_per_page)] or [[]]
    return [text_page(title if len(chunks) == 1 else f"{title} ({k}/{len(chunks)})",
                      "\n".join(head + chunk), fontsize=_table_fontsize(lines))
            for k, chunk in enumerate(chunks, 1)]


def _table_fontsize(lines: list[str]) -> float:
    """The font size [pt] at which the widest of ``lines`` fits an A4 text page:
    :data:`TABLE_FONTSIZE` or less."""
    widest = max((len(line) for line in lines), default=0)
    return min(TABLE_FONTSIZE, 7.0 * CHARS_PER_LINE / max(widest, 1))


def case_pages(result: ComparisonResult) -> list[Figure]:
    """Every case's pages: its table, its displacement responses and its ride responses.

    Parameters
    ----------
    result : ComparisonResult
        With its time histories (``compare(keep_results=True)``) for the
        response figures (a case without them gets empty axes).

    Returns
    -------
    list of Figure
        Per case, in order: the table pages (:func:`analysis.comparison.tables.case_table`;
        seeds groups as mean +- std), the displacements (P1..P5, Pc, pitch,
        roll, with the road height; every seed's trace) and the accelerations,
        travels, tyre loads and forces. The time before a case's settle time
        is shaded as not measured.
    """
    groups = seeds_groups(result)
    over = " and ".join(g.label for g in groups)
    spread = group_spreads(result) if groups else None
    pages: list[Figure] = []
    for case in result.cases:
        runs = result.results.get(case.name, {})
        span = plotted_span(case.road)
        pages.extend(table_pages(f"{case.name}: {case.description}",
                                 case_table(result, case.name, spread=spread),
                                 header=3 if groups else 2))
        pages.append(plot_responses(runs, RESPONSE_OUTPUTS,
                                    title=f"{case.description}: displacements"
                                          + (f" ({over}: each seed)" if groups else ""),
                                    road=case.road, measured_from=case.settle_time,
                                    t_range=span))
        pages.append(plot_responses(
            runs, RIDE_OUTPUTS,
            title=f"{case.description}: accelerations, travel, tyre loads, forces",
            measured_from=case.settle_time, t_range=span))
    return pages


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
        The summary (:func:`analysis.comparison.tables.summary_text`, one or
        more text pages; with seeds groups in the tables' font so that the
        side-by-side columns fit), the reductions (bar chart,
        :func:`analysis.comparison.figures.reduction_figure`) and every
        case's pages (:func:`case_pages`).
    """
    groups = seeds_groups(result)
    if groups:
        over = " and ".join(g.label for g in groups)
        text = summary_text(result)
        pages = [fig for _, fig in text_pages(
            f"Passive vs ABCF vs LQR ({over} over seeds): summary", text,
            lines_per_page=SUMMARY_LINES, fontsize=_table_fontsize(text.splitlines()))]
    else:
        pages = [fig for _, fig in text_pages("Passive vs ABCF vs LQR: summary",
                                              summary_text(result))]
    pages.append(reduction_figure(result))
    pages.extend(case_pages(result))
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
