"""Pages with rendered blocks: README.md and ``docs/*.md`` between markers.

A page quotes a block of :data:`analysis.published.blocks.BLOCKS` between two
HTML comments, which Markdown does not show::

    <!-- published: main_seeds_table -->
    ... replaced on every rendering ...
    <!-- /published -->

:func:`render_page` replaces what lies between each pair by the block rendered
from the summaries, followed by its provenance line; everything outside the
markers is the page's own prose. :func:`stale_pages` is what the tests check:
every page equals its rendering from the committed summaries.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any, Mapping

from model.workbench.files import atomic_write_bytes
from model.workbench.reading import read_json_file

from analysis.published.experiments import ROOT
from analysis.published.blocks import find_block
from analysis.published.format import provenance

__all__ = ["PAGES", "DATA_FOLDER", "MARKER", "blocks_of", "render_page", "read_summaries",
           "render_pages", "stale_pages", "write_pages"]

PAGES = ("README.md", "docs/results.md", "docs/sweeps.md", "docs/lqr.md",
         "docs/comparison.md", "docs/sensitivity.md",
         "docs/fuzzy.md", "docs/export.md", "docs/roads.md", "docs/comfort.md",
         "docs/model.md", "docs/abc.md", "docs/tuning.md", "docs/performance.md")
"""The pages with rendered blocks, relative to the repository root."""

DATA_FOLDER = Path("docs") / "data"
"""Where the published summaries are committed, one ``<experiment>.json`` each."""

MARKER = re.compile(r"(<!-- published: (?P<name>[a-z0-9_]+) -->\n)(?P<body>.*?)"
                    r"(<!-- /published -->)", re.S)
"""A block between its opening and closing markers."""


def blocks_of(text: str) -> list[str]:
    """The names of the blocks a page quotes, in order.

    Parameters
    ----------
    text : str
        The page's Markdown.

    Returns
    -------
    list of str
        Block names.
    """
    return [m.group("name") for m in MARKER.finditer(text)]


def render_page(text: str, summaries: Mapping[str, Mapping[str, Any]]) -> str:
    """``text`` with every block rendered from ``summaries``.

    Parameters
    ----------
    text : str
        The page's Markdown with its markers.
    summaries : mapping
        Summary by experiment name (:func:`read_summaries`).

    Returns
    -------
    str
        The page; a block whose experiments have no summary is left as it is.
    """
    def one(match: re.Match) -> str:
        block = find_block(match.group("name"))
        if not all(n in summaries for n in block.needs):
            return match.group(0)
        body = block.render(summaries).rstrip("\n")
        return (f"{match.group(1)}{body}\n\n{provenance(summaries, block.needs)}\n"
                f"{match.group(4)}")

    return MARKER.sub(one, text)


def read_summaries(folder: Path | str) -> dict[str, dict[str, Any]]:
    """Every summary in ``folder``.

    Parameters
    ----------
    folder : Path or str
        Holds ``<experiment>.json`` files (``docs/data``).

    Returns
    -------
    dict
        Summary by experiment name.
    """
    return {p.stem: read_json_file(p, "summary", 2**28)
            for p in sorted(Path(folder).glob("*.json"))}


def render_pages(summaries: Mapping[str, Mapping[str, Any]], root: Path = ROOT
                 ) -> dict[str, str]:
    """Every page of :data:`PAGES` rendered from ``summaries``.

    Parameters
    ----------
    summaries : mapping
        Summary by experiment name.
    root : Path
        The repository whose pages are read.

    Returns
    -------
    dict
        The rendered text by page path (relative to ``root``).
    """
    return {page: render_page((root / page).read_text(), summaries) for page in PAGES}


def stale_pages(root: Path = ROOT) -> list[str]:
    """The pages that differ from their rendering from the committed summaries.

    Parameters
    ----------
    root : Path
        The repository.

    Returns
    -------
    list of str
        Page paths; empty when every page is up to date.
    """
    rendered = render_pages(read_summaries(root / DATA_FOLDER), root)
    return [page for page, text in rendered.items() if (root / page).read_text() != text]


def write_pages(rendered: Mapping[str, str], out: Path) -> list[Path]:
    """Write rendered pages below ``out``, each atomically.

    Parameters
    ----------
    rendered : mapping
        Text by page path (:func:`render_pages`).
    out : Path
        The folder the page paths are relative to (the repository root to
        update the pages in place).

    Returns
    -------
    list of Path
        The files written.
    """
    return [atomic_write_bytes(out / page, text.encode()) for page, text in rendered.items()]
