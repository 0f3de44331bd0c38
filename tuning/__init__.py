"""Tuning the fuzzy controllers (and the LQR) by the Artificial Bee Colony, and the studies
around it: Pareto fronts, seeds, optimiser comparisons.

The names a notebook needs, loaded from their modules on first access
(:func:`model.workbench.lazy_exports`), so that ``import tuning`` loads neither CasADi nor
NumPy. The job of ``python -m tuning.abc``, from a notebook::

    import tuning
    job = tuning.run_job(tuning.TuningSettings.main_job())
    print(tuning.summary_text(job))
    tuning.write_result_files("reports/abc", job)
    result = tuning.read_result("reports/abc/abc_result.json")

The job
    :class:`TuningSettings` (:meth:`TuningSettings.main_job`, the command's defaults;
    :meth:`TuningSettings.literal`, the paper read literally), :func:`run_job` (a
    :class:`TuningJob`: the tuning and its evaluation against Table 3, :func:`summary_text`),
    :func:`run_into_folder` (the job and its result set in a locked folder, resumable), the
    checks :func:`check_job` and :func:`check_training`. The search alone is
    :func:`tuning.tune.tune` (``tuning.tune`` is its module), returning a
    :class:`TuningResult`; :func:`make_loop` builds the compiled closed loop of a settings
    object and :func:`evaluate_centres` simulates centres in it; :func:`tune_online` is the
    paper's online training (eq. 19).
Costs
    :class:`CostWeights` (the composite cost of a candidate), :class:`TrainingSet` (roads and
    robust draws), :class:`CompositeCost`; the closed loops :class:`TrainingLoop` and, for the
    LQR's weights, :class:`LQRTuningSettings`.
Results
    :func:`write_result_files` writes a run's ``abc_result.json`` set; :func:`read_result`
    (:class:`AbcResult`), :func:`load_abc_result` (centres and closed-loop settings),
    :func:`read_lqr_result` (:class:`LqrResult`) and :func:`read_tuned_result` (either) read it;
    :func:`write_report` draws its PDF report.
Controllers leaving the workbench
    :class:`ControllerSet` (:func:`from_abc_result`, :func:`table3_set`,
    :func:`read_controllers_json`), :func:`write_export` and :func:`load_controllers`
    (``python -m tuning.export``).
Studies
    Pareto fronts: :class:`ParetoSettings`, :func:`run_pareto`, :func:`load_pareto`
    (:mod:`tuning.pareto`); several seeds: :func:`run_seeds`, :func:`read_seeds`
    (:mod:`tuning.seeds`); the optimisers: :func:`minimize` over :data:`OPTIMISERS` (ABC and,
    at its budget, PSO, DE, CMA-ES, random search), returning an :class:`OptimiserResult`
    (ABC's resumable state: :class:`ABCState`; :mod:`tuning.optimisers`), and their
    comparison :func:`run_study` (:mod:`tuning.studies`).

Subpackages, each with its own namespace: :mod:`tuning.optimisers`, :mod:`tuning.pareto`,
:mod:`tuning.seeds`, :mod:`tuning.studies`.
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "tuning.settings": ("TuningSettings", "check_training", "expand_centres"),
    "tuning.job": ("check_job", "run_into_folder", "run_job"),
    "tuning.outcome": ("TuningJob", "summary_text"),
    "tuning.tune": ("TuningResult", "make_loop"),
    "tuning.evaluation": ("evaluate_centres",),
    "tuning.online": ("tune_online",),
    "tuning.costs": ("CompositeCost", "CostWeights", "TrainingSet"),
    "tuning.closed_loop": ("TrainingLoop",),
    "tuning.lqr_loop": ("LQRTuningSettings",),
    "tuning.results": ("AbcResult", "LqrResult", "load_abc_result", "read_lqr_result",
                       "read_result", "read_tuned_result"),
    "tuning.result_writer": ("write_result_files",),
    "tuning.report": ("write_report",),
    "tuning.controllers": ("ControllerSet", "from_abc_result", "read_controllers_json",
                           "table3_set"),
    "tuning.export": ("load_controllers", "write_export"),
    "tuning.pareto.run": ("ParetoSettings", "run_pareto"),
    "tuning.pareto.files": ("load_pareto",),
    "tuning.seeds.run": ("run_seeds",),
    "tuning.seeds.summary": ("read_seeds",),
    "tuning.optimisers.driver": ("minimize",),
    "tuning.optimisers.result": ("OptimiserResult",),
    "tuning.optimisers.convergence": ("Convergence",),
    "tuning.optimisers.state": ("ABCState",),
    "tuning.optimisers.lockstep": ("OPTIMISERS",),
    "tuning.studies.optimisers": ("run_study",),
})
