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
import re
import textwrap
from pathlib import Path
from typing import TYPE_CHECKING, Callable, Iterable, Mapping, Sequence, Union

from model.workbench.files import atomic_write_bytes

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["A4_PORTRAIT", "A4_LANDSCAPE", "new_figure", "text_page", "text_pages",
           "write_pdf", "pdf_bytes", "overflowing_text", "overlapping_text", "repeated_units",
           "page_problems", "paginate", "table_head", "continued_without_head", "page_body",
           "page_title", "KEEP_TOGETHER",
           "LINES_PER_PAGE", "CHARS_PER_LINE", "CONTINUED", "CONTENDER_COLOURS",
           "contender_colours", "TITLE_WIDTH"]

A4_PORTRAIT = (8.27, 11.69)
"""A4 page size [in], portrait."""
A4_LANDSCAPE = (11.69, 8.27)
"""A4 page size [in], landscape."""

LINES_PER_PAGE = 85
"""Lines of monospace text that fit an A4 text page at the default font size (7 pt)."""
CHARS_PER_LINE = 118
"""Characters of monospace text that fit the width of an A4 text page at the default size."""

TITLE_WIDTH = 75
"""Characters of a text page's 13 pt title on one line; a longer title is wrapped."""

CONTINUED = " (continued)"
"""Appended to the first line of a paragraph (a table's title) repeated at the top of the
next page when the paragraph runs over a page break (:func:`text_pages`)."""

KEEP_TOGETHER = 40
"""A paragraph of at most this many lines is never split by :func:`text_pages`: it starts
the next page instead."""

_TEXT_FONTSIZE = 7.0  # [pt]; 118 characters of DejaVu Sans Mono fit 8.27 in minus margins
_BODY_GID = "text_page_body"  # the gid of a text page's monospace body (page_body)
_TITLE_GID = "text_page_title"  # the gid of its title (page_title)
_TITLE_LINE = 0.0195  # height of one line of the 13 pt title, as a fraction of the A4 height


CONTENDER_COLOURS = {"passive": "0.25", "ABCF": "tab:red", "LQR": "tab:blue"}
"""The colour of each contender in every figure of the workbench (matplotlib colours):
time responses, sweeps, reduction charts, Pareto fronts."""

_SHADES = {"passive": ("0.55", "0.7"),
           "ABCF": ("tab:orange", "tab:brown", "tab:pink", "darkred", "gold"),
           "LQR": ("tab:cyan", "tab:purple", "navy", "slateblue", "teal")}
_OTHER_COLOURS = ("tab:green", "tab:olive", "darkgoldenrod", "tab:gray", "black", "lime")


def _family(name: str) -> tuple[str | None, bool]:
    """The contender a name belongs to (``"ABCF"`` for ``"ABCF s3"``, ``"LQR"`` for
    ``"LQR-Bryson"``) and whether it *is* that contender (its name, one of its seeds, or
    the mean over them) rather than a variant of it."""
    for family in CONTENDER_COLOURS:
        if name.lower().startswith(family.lower()):
            rest = name[len(family):]
            main = (not rest or re.fullmatch(r" s\d+", rest) is not None
                    or rest.startswith((" (mean of", " (tuned)", " +- std", ": min..max")))
            return family, main
    return None, False


def contender_colours(names: Sequence[str]) -> dict[str, str]:
    """The colour of each name of a figure: one fixed colour per contender.

    Parameters
    ----------
    names : sequence of str
        Legend names in the order they are drawn.

    Returns
    -------
    dict
        ``{name: colour}``: passive, ABCF and LQR (their seeds and their means
        over seeds too) in :data:`CONTENDER_COLOURS`; a variant of one
        (``"LQR-Bryson"``, ``"ABCF (paper's Table 3)"``) in a shade of its own
        family, in order; any other name in colours none of them uses.
    """
    out: dict[str, str] = {}
    used = {family: 0 for family in _SHADES}
    others = 0
    for name in dict.fromkeys(names):
        family, main = _family(name)
        if family is None:
            out[name] = _OTHER_COLOURS[others % len(_OTHER_COLOURS)]
            others += 1
        elif main:
            out[name] = CONTENDER_COLOURS[family]
        else:
            shades = _SHADES[family]
            out[name] = shades[used[family] % len(shades)]
            used[family] += 1
    return out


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
    for line in text.split("\n"):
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
    title = _wrap(title, TITLE_WIDTH)
    fig.text(0.06, 0.965, title, fontsize=13, weight="bold", va="top", gid=_TITLE_GID)
    top = 0.955 - _TITLE_LINE * (title.count("\n") + 1)   # under the last line of the title
    if subtitle:
        subtitle = _wrap(subtitle, 120)
        fig.text(0.06, top, subtitle, fontsize=8.5, style="italic", va="top")
        top -= 0.0135 * (subtitle.count("\n") + 1) + 0.0165
    fig.text(0.06, top, _wrap(text, width), family="monospace", fontsize=fontsize, va="top",
             gid=_BODY_GID)
    return fig


def page_body(fig: Figure) -> list[str] | None:
    """The lines of the monospace body of a :func:`text_page`, or None for another figure.

    Parameters
    ----------
    fig : Figure
        A page.

    Returns
    -------
    list of str or None
        The body's lines as drawn (wrapped).
    """
    for artist in fig.texts:
        if artist.get_gid() == _BODY_GID:
            return artist.get_text().split("\n")
    return None


def page_title(fig: Figure) -> str:
    """The title of a :func:`text_page` on one line, or ``""`` for another figure.

    Parameters
    ----------
    fig : Figure
        A page.

    Returns
    -------
    str
        The title, its wrapped lines joined by spaces.
    """
    for artist in fig.texts:
        if artist.get_gid() == _TITLE_GID:
            return " ".join(artist.get_text().split())
    return ""


def _is_rule(line: str) -> bool:
    """A line of only ``-``, ``=`` and spaces, at least three of them: a table's rule."""
    body = line.strip()
    return len(body) >= 3 and set(body) <= {"-", "=", " "}


def table_head(paragraph: Sequence[str]) -> list[str]:
    """The lines a paragraph repeats at the top of a page it continues on.

    Parameters
    ----------
    paragraph : sequence of str
        The lines of one paragraph (no blank line among them).

    Returns
    -------
    list of str
        Its first line (the table's title, or the line that starts the
        paragraph) and, when a rule (``-----``) follows within its first
        four lines, every line through the rule (the column heads); empty
        for an empty paragraph.
    """
    lines = list(paragraph)
    for k, line in enumerate(lines[:4]):
        if k and _is_rule(line):
            return lines[:k + 1]
    return lines[:1]



def _paragraphs(lines: list[str]) -> list[tuple[list[str], int]]:
    """Lines as ``(paragraph, blank lines after it)``; leading blank lines dropped."""
    out: list[tuple[list[str], int]] = []
    for line in lines:
        if not line.strip():
            if out:
                out[-1] = (out[-1][0], out[-1][1] + 1)
        elif out and not out[-1][1]:
            out[-1][0].append(line)
        else:
            out.append(([line], 0))
    return out


def paginate(text: str, lines_per_page: int = LINES_PER_PAGE,
             fontsize: float = _TEXT_FONTSIZE) -> list[list[str]]:
    """A long text cut into pages of at most ``lines_per_page`` lines.

    A page that ends where a paragraph ends ends with a blank line. A
    paragraph of at most :data:`KEEP_TOGETHER` lines that does not fit the
    rest of a page starts the next one; a longer paragraph is cut (the page
    ends on one of its lines), and the page it continues on starts with its
    :func:`table_head`, the first line marked :data:`CONTINUED`.

    Parameters
    ----------
    text : str
        The text (wrapped to the page width first).
    lines_per_page : int
        Lines on a page, at least 10.
    fontsize : float
        Font size of the text [pt]: the page width in characters follows it.

    Returns
    -------
    list of list of str
        The lines of every page, at least one page.
    """
    if lines_per_page < 10:
        raise ValueError(f"lines_per_page must be at least 10, got {lines_per_page}")
    pages: list[list[str]] = [[]]
    width = int(CHARS_PER_LINE * _TEXT_FONTSIZE / fontsize)
    for para, blanks in _paragraphs(_wrap(text, width).splitlines()):
        need = len(para) + 1  # with the blank line that ends it
        if (need > lines_per_page - len(pages[-1]) and pages[-1]
                and len(para) <= min(KEEP_TOGETHER, lines_per_page - 1)):
            pages.append([])
        head = table_head(para)
        rest = para
        while rest:
            page = pages[-1]
            room = lines_per_page - len(page)
            if len(rest) + 1 <= room:               # the rest and its blank line fit
                page.extend(rest + [""] * min(max(blanks, 1), room - len(rest)))
                break
            if room <= len(head) + 1 and page:      # not the head and a row: a new page
                pages.append([])
                continue
            page.extend(rest[:room])
            rest = rest[room:]
            pages.append([head[0] + CONTINUED] + head[1:])
    while pages[-1] and not pages[-1][-1].strip():
        pages[-1].pop()
    return [p for p in pages if p] or [[""]]


def text_pages(title: str, text: str, lines_per_page: int = LINES_PER_PAGE,
               fontsize: float = _TEXT_FONTSIZE) -> list[tuple[str, Figure]]:
    """A long text as titled A4 pages.

    Lines are wrapped to the page width first, then cut into pages by
    :func:`paginate` (short paragraphs kept whole, a table cut over a page
    break continued under its title and column heads); pages after the first
    are titled ``"<title> (k/n)"``.

    Parameters
    ----------
    title : str
        The title of the first page.
    text : str
        The text, in monospace.
    lines_per_page : int
        Lines on a page (default :data:`LINES_PER_PAGE`).
    fontsize : float
        Font size of the text [pt] (default 7).

    Returns
    -------
    list of (str, Figure)
        ``[(page title, figure), ...]``.
    """
    chunks = paginate(text, lines_per_page, fontsize)
    out = []
    for k, chunk in enumerate(chunks, 1):
        t = title if len(chunks) == 1 else f"{title} ({k}/{len(chunks)})"
        out.append((t, text_page(t, "\n".join(chunk), fontsize=fontsize)))
    return out


def continued_without_head(pages: Sequence[Figure]) -> list[str]:
    """Text pages that continue a paragraph of the page before without its head.

    A page whose body starts with a line of a paragraph the previous page
    ended in must start with that paragraph's :func:`table_head`, its first
    line marked :data:`CONTINUED` (as :func:`paginate` writes it).

    Parameters
    ----------
    pages : sequence of Figure
        Consecutive pages; figures that are not :func:`text_page` pages are
        skipped (and break the chain).

    Returns
    -------
    list of str
        One description per offending page (``"page 3: ..."``); empty when
        every continued table is headed.
    """
    import re

    out = []
    for k in range(1, len(pages)):
        before, after = page_body(pages[k - 1]), page_body(pages[k])
        series = re.search(r"\((\d+)/(\d+)\)$", page_title(pages[k]))
        if not before or not after or not series or int(series[1]) < 2:
            continue
        if not before[-1].strip():                  # the page before ended a paragraph
            continue
        start = max((i + 1 for i, line in enumerate(before) if not line.strip()), default=0)
        head = table_head(before[start:])
        if head[0].endswith(CONTINUED):
            head = [head[0][:-len(CONTINUED)]] + head[1:]
        want = [head[0] + CONTINUED] + head[1:]
        if after[:len(want)] != want and after[:len(head)] != head:
            out.append(f"page {k + 1}: {after[0].strip()[:50]!r} continues "
                       f"{head[0].strip()[:50]!r} of page {k} without its head")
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


def _laid_out(fig: Figure):
    """Lay ``fig`` out as a draw would (layout engine, ticks, text extents) without
    rendering a pixel, and return the Agg renderer that measured it."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if fig.canvas is None or not hasattr(fig.canvas, "get_renderer"):
        FigureCanvasAgg(fig)
    if fig.axes or fig.get_layout_engine() is not None:  # a text page has nothing to lay out
        fig.draw_without_rendering()
    return fig.canvas.get_renderer()


def _extent(artist, renderer):
    """The window extent of a text; a long monospace text (a text page's body) measured
    line by line through the characters each line holds (the same height: a line's
    ascent and descent are its glyphs'), its longest line whole (the same width), which
    costs a tenth of measuring every line."""
    from matplotlib.text import Text

    lines = artist.get_text().split("\n")
    if len(lines) < 20 or "monospace" not in artist.get_fontfamily():
        return artist.get_window_extent(renderer)
    widest = max(range(len(lines)), key=lambda k: len(lines[k]))
    proxy = Text()
    proxy.update_from(artist)
    proxy.set_text("\n".join(line if k == widest else "".join(sorted(set(line)))
                             for k, line in enumerate(lines)))
    proxy.set_position(artist.get_position())
    proxy.set_transform(artist.get_transform())
    proxy.set_figure(artist.get_figure())
    return proxy.get_window_extent(renderer)


def _shown_texts(fig: Figure, renderer) -> list[tuple[str, object, bool]]:
    """``(description, window extent, is a tick label)`` of every text drawn on ``fig``.

    Tick labels count only when their tick lies inside the axis' view (matplotlib keeps
    labels of ticks it does not draw); text of a hidden axes does not count.
    """
    from matplotlib.text import Text

    ticks: dict[int, bool] = {}
    hidden: set[int] = set()
    for ax in fig.axes:
        if not ax.get_visible():
            hidden.update(id(t) for t in ax.findobj(Text))
            continue
        for axis, k in ((ax.xaxis, 0), (ax.yaxis, 1)):
            lo, hi = sorted(axis.get_view_interval())
            pad = 1e-9 * max(1.0, abs(hi - lo))
            shown = axis.get_visible() and ax.axison
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                inside = shown and lo - pad <= tick.get_loc() <= hi + pad
                for label in (tick.label1, tick.label2):
                    ticks[id(label)] = inside
    out = []
    for artist in fig.findobj(Text):
        text = artist.get_text().strip()
        if (id(artist) in hidden or not artist.get_visible() or not text
                or not ticks.get(id(artist), True)):
            continue
        out.append((repr(text.splitlines()[0][:40]), _extent(artist, renderer),
                    id(artist) in ticks))
    return out


def _overflow(fig: Figure, renderer, texts, tolerance: float) -> list[str]:
    page = fig.bbox
    boxes = []
    for ax in fig.axes:
        for name, axis in (("x", ax.xaxis), ("y", ax.yaxis)):
            shown = ax.get_visible() and axis.get_visible() and ax.axison
            box = axis.get_tightbbox(renderer) if shown else None
            if box is not None:
                title = ax.get_title() or ax.get_ylabel() or "axes"
                boxes.append((f"{name} axis of {title[:30]!r}", box))
    boxes += [(label, box) for label, box, tick in texts if not tick]
    out = []
    for label, box in boxes:
        over = {"left": page.x0 - box.x0, "right": box.x1 - page.x1,
                "bottom": page.y0 - box.y0, "top": box.y1 - page.y1}
        out += [f"{label} extends past the {edge} edge by {px:.0f} px"
                for edge, px in over.items() if px > tolerance]
    return out


def _overlaps(texts, tolerance: float) -> list[str]:
    import numpy as np

    if len(texts) < 2:
        return []
    b = np.array([[box.x0, box.y0, box.x1, box.y1] for _, box, _ in texts])
    w = np.minimum(b[:, None, 2], b[None, :, 2]) - np.maximum(b[:, None, 0], b[None, :, 0])
    h = np.minimum(b[:, None, 3], b[None, :, 3]) - np.maximum(b[:, None, 1], b[None, :, 1])
    hit = np.triu((w > tolerance) & (h > tolerance), 1)
    return [f"{texts[i][0]} overlaps {texts[j][0]} by {w[i, j]:.0f} x {h[i, j]:.0f} px"
            for i, j in zip(*np.nonzero(hit))]


def _covered_points(fig: Figure, renderer) -> list[str]:
    """Legends drawn over data points (line vertices, markers, scatter points)."""
    import numpy as np

    legends = [lg for ax in fig.axes if ax.get_visible() for lg in [ax.get_legend()]
               if lg is not None and lg.get_visible()]
    legends += [lg for lg in fig.legends if lg.get_visible()]
    out = []
    for legend in legends:
        box = legend.get_window_extent(renderer)
        for ax in fig.axes:
            if not ax.get_visible():
                continue
            clip = ax.bbox
            for line in ax.get_lines():
                xy = np.asarray(line.get_xydata(), dtype=float)
                if not line.get_visible() or xy.size == 0:
                    continue
                pts = line.get_transform().transform(xy[np.isfinite(xy).all(axis=1)])
                inside = ((pts[:, 0] > max(box.x0, clip.x0)) & (pts[:, 0] < min(box.x1, clip.x1))
                          & (pts[:, 1] > max(box.y0, clip.y0))
                          & (pts[:, 1] < min(box.y1, clip.y1)))
                if inside.any():
                    out.append(f"legend {legend.get_texts()[0].get_text()[:30]!r}... covers "
                               f"{int(inside.sum())} point(s) of {line.get_label()[:30]!r}")
    return out


def overflowing_text(fig: Figure, tolerance: float = 1.0) -> list[str]:
    """The visible text of a figure that extends past the page, as descriptions.

    Lays the figure out as a draw would (:meth:`Figure.draw_without_rendering`:
    the layout engine and every text extent, no pixel rendered) and compares
    the window extent of every visible, non-empty :class:`matplotlib.text.Text`
    (titles, labels, tick labels, legend entries, annotations, figure text)
    with the figure's own extent.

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
    renderer = _laid_out(fig)
    return _overflow(fig, renderer, _shown_texts(fig, renderer), tolerance)


def overlapping_text(fig: Figure, tolerance: float = 1.0) -> list[str]:
    """Pairs of visible texts of a figure drawn over each other, as descriptions.

    Every visible, non-empty text (titles, axis and tick labels of the ticks
    drawn, legend entries, annotations, figure text) is compared with every
    other by their window extents after a layout (no pixel rendered).

    Parameters
    ----------
    fig : Figure
        The figure to check.
    tolerance : float
        Pixels two extents may share in each direction before they count [px].

    Returns
    -------
    list of str
        One ``"'a' overlaps 'b' by W x H px"`` per pair; empty when no text
        covers another.
    """
    renderer = _laid_out(fig)
    return _overlaps(_shown_texts(fig, renderer), tolerance)


def repeated_units(fig: Figure) -> list[str]:
    """Lines of a figure's text that give one unit twice, as descriptions.

    A unit is a bracketed ``[...]``; a line that carries the same bracket
    twice, or a bracket whose unit also ends the name before it
    (``flow_m3_s [m^3/s]``, ``J_eq20_m2 [m^2]``), repeats it.

    Parameters
    ----------
    fig : Figure
        The figure (no layout needed).

    Returns
    -------
    list of str
        One ``"'line' gives [unit] twice"`` per offending line.
    """
    import re

    from matplotlib.text import Text

    bracket = re.compile(r"([A-Za-z0-9_]+)?\s*\[([^\[\],]+)\]")  # a list [a, b] is no unit
    out = []
    for artist in fig.findobj(Text):
        if not artist.get_visible():
            continue
        for line in artist.get_text().splitlines():
            found = [(name, unit.strip()) for name, unit in bracket.findall(line)]
            units = [u for _, u in found]
            twice = {u for u in units if units.count(u) > 1}
            for name, unit in found:
                key = re.sub(r"[^a-z0-9]", "", unit.lower())
                tokens = name.lower().split("_")
                if key and any("".join(tokens[-n:]) == key for n in range(1, len(tokens))):
                    twice.add(unit)
            out += [f"{line.strip()[:60]!r} gives [{u}] twice" for u in sorted(twice)]
    return out


def page_problems(fig: Figure, tolerance: float = 1.0) -> list[str]:
    """Everything :func:`overflowing_text`, :func:`overlapping_text` and
    :func:`repeated_units` find on one figure, and legends drawn over data
    points (line vertices and markers), from one layout.

    Parameters
    ----------
    fig : Figure
        The figure to check.
    tolerance : float
        [px], as in :func:`overflowing_text`.

    Returns
    -------
    list of str
        The descriptions; empty when the page is clean.
    """
    renderer = _laid_out(fig)
    texts = _shown_texts(fig, renderer)
    return (_overflow(fig, renderer, texts, tolerance) + _overlaps(texts, tolerance)
            + repeated_units(fig) + _covered_points(fig, renderer))
