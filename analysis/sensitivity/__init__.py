"""Sensitivity of the tuned controllers to the settings the paper does not give.

``python -m analysis.sensitivity`` re-tunes ABCF and the LQR with
``python -m tuning.abc`` at several values of the fuzzy input gains, the
centre (force) bound, the valve opening limit, the friction and the
force-loop time constant, over seeds, and writes the ISE reduction and the
ABCF-against-LQR verdict at each value (``docs/sensitivity.md``).

Modules: :mod:`.study` (the jobs and the summary), :mod:`.run` (running the
jobs), :mod:`.distributed` (the jobs on a Dask cluster), :mod:`.plots` (the
PDF pages), :mod:`.files` (the result set), :mod:`.cli`.
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "analysis.sensitivity.study": ("PARAMETERS", "Job", "Outcome", "Summary", "plan_jobs",
                                   "summarise"),
    "analysis.sensitivity.run": ("run_jobs",),
})
