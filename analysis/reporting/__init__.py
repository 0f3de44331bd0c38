"""The analysis report: one multi-page PDF of the whole reproduction.

:func:`build_report` runs (or reads from the sweep cache) everything the
report shows (:func:`collect_report`), draws the pages (:func:`report_pages`)
and writes ``analysis_report.pdf`` with its manifest.
``python -m analysis.report`` is the command line (:mod:`analysis.report`).

Modules, from the bottom up: :mod:`~analysis.reporting.texts` (the text
pages), :mod:`~analysis.reporting.collect` (what the report shows),
:mod:`~analysis.reporting.build` (the pages and the file).
"""

from analysis.reporting import build, collect, texts
from analysis.reporting.texts import *  # noqa: F401,F403
from analysis.reporting.collect import *  # noqa: F401,F403
from analysis.reporting.build import *  # noqa: F401,F403

__all__ = [*texts.__all__, *collect.__all__, *build.__all__]
"""The public API: each module's own ``__all__``, from the bottom up."""
