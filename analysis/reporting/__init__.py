"""The analysis report: one multi-page PDF of the whole reproduction.

:func:`build_report` runs (or reads from the sweep cache) everything the
report shows (:func:`collect_report`), draws the pages (:func:`report_pages`)
and writes ``analysis_report.pdf`` with its manifest.
``python -m analysis.report`` is the command line (:mod:`analysis.report`).

Modules, from the bottom up: :mod:`~analysis.reporting.texts` (the text
pages), :mod:`~analysis.reporting.collect` (what the report shows),
:mod:`~analysis.reporting.build` (the pages and the file).
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "analysis.reporting.texts": (
        "parameter_table", "title_text", "modal_text", "abc_summary", "seeds_summary_text",
        "comparison_text"),
    "analysis.reporting.collect": (
        "QUICK_PERIODS", "QUICK_CASE_DURATION", "ReportData", "collect_report"),
    "analysis.reporting.build": (
        "REPORT_NAME", "MANIFEST", "REPORT_TITLE", "PAPER_TITLE", "FIG11_OUTPUTS", "FIG12_OUTPUTS",
        "Report", "report_pages", "build_report"),
})
