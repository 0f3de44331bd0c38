"""Figures and PDF files: one A4 text page and one multi-page PDF writer.

Every figure of the project is a :class:`matplotlib.figure.Figure` built
without pyplot, so no module selects a backend as an import side effect and
figures are freed by the garbage collector like any object. Reports are
written atomically: the whole PDF is rendered in memory and renamed into
place (:func:`model.workbench.files.atomic_write_bytes`). matplotlib is imported by the
functions that draw, so that importing this module for its page sizes costs nothing.
"""

from __future__ import annotations

import io
import textwrap
from pathlib import Path
from typing import TYPE_CHECKING, Callable, Iterable, Mapping, Union

from model.workbench.files import atomic_write_bytes

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["A4_PORTRAIT", "A4_LANDSCAPE", "new_figure", "text_page", "text_pages",
           "write_pdf", "pdf_bytes", "overflowing_text", "LINES_PER_PAGE", "CHARS_PER_LINE"]

A4_PORTRAIT = (8.27, 11.69)
"""A4 page size [in], portrait."""
A4_LANDSCAPE = (11.69, 8.27)
"""A4 page size [in], landscape."""

LINES_PER_PAGE = 85
"""Lines of monospace text that fit an A4 text page at the default font size (7 pt)."""
CHARS_PER_LINE = 118
"""Characters of monospace text that fit the width of an A4 text page at the default size."""

_TEXT_FONTSIZE = 7.0  # [pt]; 118 characters of DejaVu Sans Mono fit 8.27 in minus margins


def new_figure(figsize: tuple[float, float] = A4_PORTRAIT, **kwargs) -> Figure:
    """A :class:`Figure` with an Agg canvas attached (no pyplot, no global state).

    Parameters
    ----------
    figsize : (float, float)
        Width and height [inch] (default :data:`A4_PORTRAIT`).
    **kwargs
        Other keywords of :class:`matplotlib.figure.Figure`.

    Returns
    -------
    Figure
        The empty figure.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, **kwargs)
    FigureCanvasAgg(fig)
    return fig


def _wrap(text: str, width: int) -> str:
    """Wrap lines longer than ``width`` characters, keeping their indentation."""
    out = []
    for line in text.splitlines() or [""]:
        if len(line) <= width:
            out.append(line)
            continue
        indent = len(line) - len(line.lstrip(" "))
        out.extend(textwrap.wrap(line, width, subsequent_indent=" " * (indent + 2),
                                 break_long_words=True, break_on_hyphens=False))
    return "\n".join(out)


def text_page(title: str, text: str, *, subtitle: str | None = None,
              fontsize: float = _TEXT_FONTSIZE) -> Figure:
    """An A4 portrait page: a bold title, an optional italic subtitle and monospace text.

    Lines longer than the page is wide are wrapped (continuation lines
    indented), so no text runs off the page; use :func:`text_pages` for text
    longer than one page.

    Parameters
    ----------
    title : str
        The page title.
    text : str
        The body, in monospace.
    subtitle : str, optional
        An italic line under the title.
    fontsize : float
        Font size of the body [pt]; the wrapping width follows it.

    Returns
    -------
    Figure
        The page.
    """
    fig = new_figure(A4_PORTRAIT)
    width = int(CHARS_PER_LINE * _TEXT_FONTSIZE / fontsize)
    fig.text(0.06, 0.965, _wrap(title, 75), fontsize=13, weight="bold", va="top")
    top = 0.935
    if subtitle:
        fig.text(0.06, top, _wrap(subtitle, 120), fontsize=8.5, style="italic", va="top")
        top -= 0.03
    fig.text(0.06, top, _wrap(text, width), family="monospace", fontsize=fontsize, va="top")
    return fig


def text_pages(title: str, text: str, lines_per_page: int = LINES_PER_PAGE
               ) -> list[tuple[str, Figure]]:
    """A long text as titled A4 pages.

    Lines are wrapped to the page width first; pages after the first are
    titled ``"<title> (k/n)"``.

    Parameters
    ----------
    title : str
        The title of the first page.
    text : str
        The text, in monospace.
    lines_per_page : int
        Lines on a page (default :data:`LINES_PER_PAGE`).

    Returns
    -------
    list of (str, Figure)
        ``[(page title, figure), ...]``.
    """
    lines = _wrap(text, CHARS_PER_LINE).splitlines() or [""]
    chunks = [lines[i:i + lines_per_page] for i in range(0, len(lines), lines_per_page)]
    out = []
    for k, chunk in enumerate(chunks, 1):
        t = title if len(chunks) == 1 else f"{title} ({k}/{len(chunks)})"
        out.append((t, text_page(t, "\n".join(chunk))))
    return out


PageSource = Union["Figure", Callable[[], "Figure"]]


def pdf_bytes(pages: Iterable[PageSource], metadata: Mapping[str, str] | None = None) -> bytes:
    """The PDF of ``pages`` rendered in memory.

    Parameters
    ----------
    pages : iterable of Figure or callable returning a Figure
        The pages in order (see :func:`write_pdf`).
    metadata : mapping, optional
        PDF document information (``Title``, ``Subject`` ...).

    Returns
    -------
    bytes
        The PDF file.
    """
    from matplotlib.backends.backend_pdf import PdfPages
    from matplotlib.figure import Figure

    buf = io.BytesIO()
    with PdfPages(buf, metadata=dict(metadata or {})) as pdf:
        for page in pages:
            fig = page() if callable(page) and not isinstance(page, Figure) else page
            pdf.savefig(fig)
    return buf.getvalue()


def write_pdf(path: str | Path, pages: Iterable[PageSource],
              metadata: Mapping[str, str] | None = None) -> Path:
    """Write figures as the pages of one PDF, atomically.

    Parameters
    ----------
    path : str or Path
        The PDF file; its folder is created.
    pages : iterable of Figure or callable returning a Figure
        The pages in order. A callable is called only when its page is
        rendered, so a long report holds one figure in memory at a time.
    metadata : mapping, optional
        PDF document information (``Title``, ``Subject`` ...).

    Returns
    -------
    Path
        The file written.
    """
    return atomic_write_bytes(path, pdf_bytes(pages, metadata))


def overflowing_text(fig: Figure, tolerance: float = 1.0) -> list[str]:
    """The visible text of a figure that extends past the page, as descriptions.

    Draws the figure (Agg) and compares the window extent of every visible,
    non-empty :class:`matplotlib.text.Text` (titles, labels, tick labels,
    legend entries, annotations, figure text) with the figure's own extent.

    Parameters
    ----------
    fig : Figure
        The figure to check.
    tolerance : float
        Pixels a text may overhang before it counts (anti-aliasing) [px].

    Returns
    -------
    list of str
        One ``"'text...' extends past the left/right/bottom/top edge by N px"``
        per offending artist; empty when everything fits.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.text import Text

    if fig.canvas is None or not hasattr(fig.canvas, "get_renderer"):
        FigureCanvasAgg(fig)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    page = fig.bbox
    boxes = []
    tick_labels = set()
    for ax in fig.axes:
        for name, axis in (("x", ax.xaxis), ("y", ax.yaxis)):
            tick_labels.update(id(t) for t in axis.get_ticklabels(which="both"))
            shown = axis.get_visible() and ax.axison  # ax.axis('off') hides both axes
            box = axis.get_tightbbox(renderer) if shown else None
            if box is not None:
                title = ax.get_title() or ax.get_ylabel() or "axes"
                boxes.append((f"{name} axis of {title[:30]!r}", box))
    for artist in fig.findobj(Text):
        if id(artist) in tick_labels or not artist.get_visible() or not artist.get_text().strip():
            continue
        boxes.append((repr(artist.get_text().strip().splitlines()[0][:40]),
                      artist.get_window_extent(renderer)))
    out = []
    for label, box in boxes:
        over = {"left": page.x0 - box.x0, "right": box.x1 - page.x1,
                "bottom": page.y0 - box.y0, "top": box.y1 - page.y1}
        out += [f"{label} extends past the {edge} edge by {px:.0f} px"
                for edge, px in over.items() if px > tolerance]
    return out
