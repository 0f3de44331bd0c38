"""Sensitivity of the tuned controllers to the settings the paper does not give.

``python -m analysis.sensitivity`` re-tunes ABCF and the LQR (the tuning
library's job, :func:`tuning.job.run_into_folder`) at several values of the
fuzzy input gains, the centre (force) bound, the valve opening limit, the
friction and the force-loop time constant, over seeds, and writes the ISE
reduction and the ABCF-against-LQR verdict at each value
(``docs/sensitivity.md``).

Modules: :mod:`.study` (the jobs, running one, and the summary), :mod:`.run`
(running the jobs in worker processes), :mod:`.distributed` (the jobs on a
Dask cluster), :mod:`.plots` (the PDF pages), :mod:`.files` (the result
set), :mod:`.cli`.
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "analysis.sensitivity.study": ("PARAMETERS", "Budget", "Job", "plan_jobs"),
    "analysis.sensitivity.outcomes": ("Outcome", "run_study_job"),
    "analysis.sensitivity.summary": ("Summary", "summarise"),
    "analysis.sensitivity.run": ("run_jobs",),
})
