"""Ride evaluation: the ride measures, eq. 20, ISO 2631-1 comfort and the comparison cases.

Every name of :data:`__all__` is loaded from its module on first access
(:func:`model.workbench.lazy_exports`).
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "model.evaluation.metrics": ("ACCELERATIONS", "DISPLACEMENTS", "N_SUSPENSIONS", "N_TYRES",
                                 "eq20_cost", "flatten", "metric_unit", "ride_metrics"),
    "model.evaluation.comfort": (
        "WEIGHTINGS", "WeightingParameters", "comfort_label", "discrete_weighting_response",
        "total_value", "vdv", "weight_signal", "weighted_rms", "weighting_parameters",
        "weighting_response", "weighting_sections", "weighting_tf"),
    "model.evaluation.cases": (
        "CASE_NAMES", "DEFAULT_DT", "DEFAULT_DURATIONS", "DEFAULT_SEED", "DEFAULT_TORQUE",
        "MIN_DURATION", "Case", "bump_case", "case_samples", "default_cases", "random_case",
        "square_case", "torque_case"),
})
