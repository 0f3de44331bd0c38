"""Analyses of the vehicle and its controllers: comparisons, linear models, sweeps, reports.

The names a notebook needs, loaded from their modules on first access
(:func:`model.workbench.lazy_exports`), so that ``import analysis`` loads neither CasADi,
python-control nor matplotlib::

    import analysis
    sys = analysis.linear_system(model.build_plant(False), model.Parameters())
    print(analysis.format_modal_table(analysis.modal_table(sys)))

The contenders
    :class:`Contender` and its makers :func:`passive`, :func:`abcf`, :func:`lqr`,
    :func:`tuned_lqr`, :func:`bounded`; :func:`rest_state` (:data:`REST_TOLERANCE`,
    :data:`MAX_REST_TIME`); :func:`default_contenders`, the contenders of a comparison.
Comparing
    :class:`ComparisonResult` and :func:`write_comparison`; the comparison itself is
    :func:`analysis.comparison.compare` (``analysis.compare`` is the command line's module).
Linear models
    :func:`operating_point` (:class:`OperatingPoint`), :func:`linear_system`,
    :func:`modal_table`, :func:`format_modal_table`, :func:`write_linear_system`,
    :func:`read_linear_system`.
Sweeps, sensitivity and the report
    :class:`SweepSettings`, :func:`define_sweeps`, :func:`select_sweeps`, :func:`run_sweeps`;
    :func:`plan_jobs`, :func:`run_jobs`, :func:`summarise`; :func:`build_report`.

Subpackages, each with its own namespace: :mod:`analysis.comparison`, :mod:`analysis.linear`,
:mod:`analysis.sweeps`, :mod:`analysis.sensitivity`, :mod:`analysis.reporting`,
:mod:`analysis.diagrams`. The command lines are ``python -m analysis.compare``,
``analysis.linearize``, ``analysis.report``, ``analysis.sweeps``, ``analysis.sensitivity``
and ``analysis.diagrams``.
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "analysis.contenders": ("Contender", "passive", "abcf", "lqr", "tuned_lqr", "bounded",
                            "rest_state", "REST_TOLERANCE", "MAX_REST_TIME"),
    "analysis.comparison.lineup": ("default_contenders",),
    "analysis.comparison.run": ("ComparisonResult",),
    "analysis.comparison.files": ("write_comparison",),
    "analysis.linear.point": ("OperatingPoint", "operating_point"),
    "analysis.linear.system": ("linear_system",),
    "analysis.linear.modes": ("modal_table", "format_modal_table"),
    "analysis.linear.files": ("write_linear_system", "read_linear_system"),
    "analysis.sweeps.spec": ("SweepSettings", "select_sweeps"),
    "analysis.sweeps.define": ("define_sweeps",),
    "analysis.sweeps.run": ("run_sweeps",),
    "analysis.sensitivity.study": ("plan_jobs",),
    "analysis.sensitivity.summary": ("summarise",),
    "analysis.sensitivity.run": ("run_jobs",),
    "analysis.reporting.build": ("build_report",),
})
