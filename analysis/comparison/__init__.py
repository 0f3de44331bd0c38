"""Compare passive, ABCF and LQR vehicles on the same roads and torques.

:func:`default_contenders` makes the vehicles, :func:`compare` runs every case
(:func:`model.evaluation.cases.default_cases`) for every contender and returns
a :class:`ComparisonResult` with :func:`model.evaluation.metrics.ride_metrics`
per run; :func:`write_comparison` writes ``comparison.json``,
``comparison.csv`` and ``comparison.pdf``. Tuned controllers given as seeds
folders are one contender per seed, summarised as mean and spread over the
seeds. ``python -m analysis.compare`` is the command line
(:mod:`analysis.compare`); ``docs/comparison.md`` describes the cases and the
measures.

One module per job; dependencies point down this list, never up:

* :mod:`~analysis.comparison.budget`: the memory a comparison holds;
* :mod:`~analysis.comparison.seeds`: the seeds groups and a contender per seed;
* :mod:`~analysis.comparison.lineup`: the contenders of a comparison;
* :mod:`~analysis.comparison.spread`: each seeds group's measures over its seeds;
* :mod:`~analysis.comparison.run`: running the cases, :class:`ComparisonResult`;
* :mod:`~analysis.comparison.tables`: the text tables and the summary;
* :mod:`~analysis.comparison.figures`: the reduction chart;
* :mod:`~analysis.comparison.pages`: the pages of ``comparison.pdf``;
* :mod:`~analysis.comparison.files`: the result set.
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "analysis.comparison.budget": ("comparison_memory",),
    "analysis.comparison.seeds": (
        "SeedsGroup", "ABCF_SEEDS", "LQR_SEEDS", "ABCF_GROUP", "LQR_GROUP", "GROUPS",
        "GROUP_COLOURS", "find_group", "seed_count", "check_seeds_or_files",
        "seeds_contenders", "lqr_seeds_contenders", "group_of", "seed_contender_names",
        "seeds_groups", "has_seeds"),
    "analysis.comparison.lineup": ("PAPER_CENTRES_NOTE", "default_contenders"),
    "analysis.comparison.spread": (
        "STATISTICS", "seeds_spread", "group_spreads", "spread_entry", "spread_rows"),
    "analysis.comparison.run": ("SKIP_GROUPS", "ComparisonResult", "compare"),
    "analysis.comparison.tables": (
        "HEADLINE", "measure_label", "format_table", "spread_table", "case_table",
        "headline_tables", "run_description", "summary_text"),
    "analysis.comparison.figures": (
        "BAR_FLOOR", "REDUCTION_MEASURES", "RIDE_OUTPUTS", "reduction_figure",
        "spread_reduction_figure", "plotted_span"),
    "analysis.comparison.pages": (
        "PDF_TITLE", "TABLE_FONTSIZE", "TABLE_ROWS", "SUMMARY_LINES", "table_pages", "case_pages",
        "comparison_pages", "write_pdf"),
    "analysis.comparison.files": ("OUTPUT_NAMES", "MANIFEST", "csv_bytes", "write_comparison"),
})
