"""Verification of the roads and the comfort weightings against their definitions
(docs/roads.md, docs/comfort.md).

:mod:`~model.verification.roads` and :mod:`~model.verification.comfort`
compute the checks, :mod:`~model.verification.checks` writes and reads their JSON files;
``python -m model.verification {roads,comfort} --out DIR`` runs them
(:mod:`~model.verification.cli`, not part of this namespace).

Every name of :data:`__all__` is loaded from its module on first access
(:func:`model.workbench.lazy_exports`).
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "model.verification.checks": ("SCHEMA_VERSION", "SUBJECTS", "checks_file", "run_checks",
                                  "write_checks", "read_checks"),
    "model.verification.roads": (
        "PSD_SPEED", "PSD_STEP", "PSD_LENGTH", "PSD_CASES", "PSD_BAND", "WELCH_SEGMENT",
        "psd_ratios", "psd_check", "height_correlations", "lowest_cosine_share", "class_rms",
        "naive_switch_misses", "generation_time", "road_checks"),
    "model.verification.comfort": (
        "ISO2631_FREQUENCIES", "ISO2631_TABLE3", "ISO2631_OUTLIERS", "DISCRETISATION_BAND",
        "BAND_POINTS", "DISCRETISATIONS", "ERROR_STEPS", "ERROR_BANDS", "table_agreement",
        "wd_10hz_entry", "discretised_response", "worst_error", "discretisation_errors", "errors_against_dt",
        "dc_leak", "startup_time_constant", "comfort_checks"),
})
