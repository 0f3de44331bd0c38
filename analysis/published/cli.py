"""``python -m analysis.published``: regenerate the published results and render the pages.

Parses the options and calls :func:`analysis.published.run.regenerate` and
:mod:`analysis.published.pages`.
"""

from __future__ import annotations

import sys
import time
from typing import Sequence

from model.workbench.cli import add_quiet_argument
from model.workbench.dask import add_scheduler_arguments
from model.workbench.progress import progress_bar

from analysis.options import command_parser
from analysis.published.experiments import EXPERIMENTS, ROOT, find_experiment
from analysis.published.pages import (DATA_FOLDER, read_summaries, render_pages, stale_pages,
                                      write_pages)
from analysis.published.run import DEFAULT_CACHE, regenerate

__all__ = ["main"]


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m analysis.published``: run the experiments, write the summaries, render the pages.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0; with ``--check``, 1 when a page differs from its rendering.
    """
    p = command_parser("analysis.published",
                       "Run (or read from the cache) every experiment that README.md and docs/ "
                       "quote, write its summary to docs/data/ and render the pages' tables "
                       "between their markers.")
    p.add_argument("--quick", action="store_true",
                   help="one seed and 3 ABC cycles per experiment: summaries and rendered pages "
                        "go to CACHE/quick/ (data/, pages/), nothing published changes")
    p.add_argument("--only", action="append", metavar="NAME", default=None,
                   help="run this experiment (and those it reads) only; repeatable; one of "
                        + ", ".join(e.name for e in EXPERIMENTS))
    p.add_argument("--render", action="store_true",
                   help="run nothing: render the pages from the committed summaries")
    p.add_argument("--check", action="store_true",
                   help="run nothing: list the pages that differ from what the committed "
                        "summaries render, exit code 1 if any")
    p.add_argument("--cache", default=str(DEFAULT_CACHE),
                   help="folder of the experiments' output folders, relative to the repository")
    add_scheduler_arguments(p, "each experiment")
    add_quiet_argument(p)
    args = p.parse_args(sys.argv[1:] if argv is None else argv)
    for name in args.only or ():
        find_experiment(name)
    if args.check:
        stale = stale_pages()
        print("\n".join(f"stale: {page}" for page in stale) or "every page is up to date")
        return 1 if stale else 0
    if args.render:
        written = write_pages(render_pages(read_summaries(ROOT / DATA_FOLDER)), ROOT)
        print(f"rendered {', '.join(str(w.relative_to(ROOT)) for w in written)}")
        return 0
    if not str(args.cache).strip():
        raise ValueError("--cache must not be empty: give a folder (default "
                         f"{DEFAULT_CACHE})")
    cache = ROOT / args.cache
    data = cache / "quick" / "data" if args.quick else ROOT / DATA_FOLDER
    start = time.perf_counter()
    bar = progress_bar(None, "experiments", "experiment", quiet=args.quiet)

    def progress(done: int, total: int) -> None:
        bar.total = total
        bar.n = done
        bar.refresh()

    pages_out = cache / "quick" / "pages" if args.quick else ROOT
    try:
        regenerate(args.only, quick=args.quick, cache=cache, data=data, figures=pages_out,
                   scheduler=args.scheduler, scheduler_timeout=args.scheduler_timeout,
                   progress=progress)
    finally:
        bar.close()
    written = write_pages(render_pages(read_summaries(data)), pages_out)
    print(f"summaries in {data}; rendered {', '.join(str(w) for w in written)} "
          f"({time.perf_counter() - start:.0f} s)")
    return 0
