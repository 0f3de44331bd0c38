"""Several seeds of one tuning run, their summary and its report.

Every name of :data:`__all__` is loaded from its module on first access
(:func:`model.workbench.lazy_exports`)::

    from tuning import seeds
    from tuning.settings import TuningSettings
    run = seeds.run_seeds("reports/abc_seeds", TuningSettings.main_job(), seeds=(0, 1, 2))
    summary = seeds.read_seeds("reports/abc_seeds")

Running
    :func:`run_seeds` (:class:`SeedsRun`), :func:`seed_status`.
The summary set
    :class:`SeedsResult`, :func:`read_seeds`, :func:`seeds_record`, :func:`summary_files` and
    the file names (:data:`SEEDS_SET`).
The report
    :func:`seeds_summary_text`, :func:`seeds_report_pages`, :func:`seeds_report_bytes` and its
    figures.

``python -m tuning.abc --seeds`` goes through :mod:`tuning.seeds.cli`.
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "tuning.seeds.run": ("run_seeds", "SeedsRun", "seed_status"),
    "tuning.seeds.summary": (
        "SEEDS_CSV_NAME", "SEEDS_MAT_NAME", "SEEDS_REPORT_NAME", "SEEDS_MANIFEST_NAME",
        "SEEDS_SET", "SEEDS_SCHEMA", "SEEDS_SCHEMA_VERSION", "STATISTICS", "SeedsResult",
        "seed_folder_name", "statistics", "seeds_record", "seeds_controller", "summary_files",
        "read_seeds"),
    "tuning.seeds.report": (
        "seeds_summary_text", "plot_reduction_spread", "plot_centre_spread",
        "plot_weight_spread", "seeds_report_pages", "seeds_report_bytes"),
})
