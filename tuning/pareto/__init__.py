"""Pareto fronts: NSGA-II over the composite-cost terms (``python -m tuning.pareto``).

Every name of :data:`__all__` is loaded from its module on first access
(:func:`model.workbench.lazy_exports`)::

    from tuning import pareto
    result = pareto.run_pareto(pareto.ParetoSettings(controller="abcf"), out="reports/pareto")
    front = pareto.load_pareto("reports/pareto")

Running
    :class:`ParetoSettings`, :func:`run_pareto` (:class:`ParetoResult`, checkpointed after every
    generation), its search :func:`minimize_nsga2` over an :class:`Archive` and
    :func:`non_dominated`; several seeds on a Dask cluster, :func:`run_seeds_distributed`.
Files
    :func:`write_pareto` and :func:`load_pareto` (:class:`ParetoFile`), :func:`write_pick`.
Figures
    :func:`pareto_figure`, :func:`write_figure`.

The command's module is :mod:`tuning.pareto.cli`.
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "tuning.pareto.run": (
        "ParetoSettings", "ParetoProgress", "ParetoResult", "run_pareto", "default_tuning",
        "decision_bounds", "decision_names", "candidates_of", "paper_terms", "CHECKPOINT_NAME",
        "CHECKPOINT_FORMAT", "DEFAULT_OBJECTIVES", "GROUP_NAMES", "read_pareto_checkpoint",
        "has_checkpoint"),
    "tuning.pareto.search": (
        "MIN_POP_SIZE", "Archive", "SearchResult", "minimize_nsga2", "non_dominated"),
    "tuning.pareto.files": (
        "PARETO_FORMAT", "SCHEMA_VERSION", "JSON_NAME", "CSV_NAME", "ParetoFile",
        "pareto_record", "write_pareto", "load_pareto", "write_pick", "MANIFEST_NAME", "PARETO_SET"),
    "tuning.pareto.plot": ("pareto_figure", "write_figure", "FIGURE_FORMATS", "axis_label"),
    "tuning.pareto.distributed": ("seed_task", "run_seeds_distributed", "TASK_RETRIES"),
})
