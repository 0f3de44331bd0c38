"""Studies that re-tune: the optimiser comparison.

Every name of :data:`__all__` is loaded from its module on first access
(:func:`model.workbench.lazy_exports`). :func:`run_study` tunes the same settings with every
optimiser and seed at equal budget (:class:`Study`, :class:`StudyRun`); :func:`study_files`
makes its result set. The command is ``python -m tuning.optimisers``.
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "tuning.studies.optimisers": (
        "StudyRun", "Study", "run_one", "run_task", "run_study", "summarise", "study_files",
        "TARGET_FACTOR", "TARGET_CURVES", "STUDY_NAME", "STUDY_CSV", "STUDY_PLOT", "STUDY_MANIFEST",
        "STUDY_MEMBERS", "check_study"),
})
