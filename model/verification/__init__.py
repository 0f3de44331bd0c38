"""Verification of the model, the roads and the comfort weightings against independent
references and their definitions (docs/model.md, docs/roads.md, docs/comfort.md).

:mod:`~model.verification.plant` computes the model's figures (stiffness and RK4's limits,
RK4 against CVODES, the physical limits) and writes and reads ``verification.json``;
:mod:`~model.verification.roads` and :mod:`~model.verification.comfort`
compute the checks, :mod:`~model.verification.checks` writes and reads their JSON files;
``python -m model.verification {plant,roads,comfort} --out DIR`` runs them
(:mod:`~model.verification.cli`, not part of this namespace).

Every name of :data:`__all__` is loaded from its module on first access
(:func:`model.workbench.lazy_exports`).
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "model.verification.plant": (
        "RK4_STABILITY_LIMIT", "STIFFNESS_PLANTS", "STUDY_STEPS_PER_PERIOD",
        "STUDY_RUNS", "HARD_RUN", "HARDEST_SWEEP_ROAD", "RELIEF_OVERRIDE",
        "PISTON_SPEED", "STOP_DEPTHS", "MEMORY_EXAMPLE_LIMIT_GIB", "PARTS",
        "VERIFICATION_FILE", "VERIFICATION_VERSION", "stiffness_at_rest", "step_errors",
        "hard_run_road", "hard_run_agreement", "airborne_episodes",
        "training_road_limits", "relief_figures", "stop_figures", "static_loads",
        "memory_example", "CHUNK_SIZES", "generated_sizes", "verification_figures",
        "write_verification", "read_verification"),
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
