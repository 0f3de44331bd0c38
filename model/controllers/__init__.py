"""The controllers that close the loop on the plant: ABCF (the five fuzzy controllers) and the LQR.

Every name of :data:`__all__` is loaded from its module on first access
(:func:`model.workbench.lazy_exports`).
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "model.controllers.abcf": (
        "CONTROLLED_POINTS", "N_CENTRES", "N_CONTROLLERS", "N_THETA", "TABLE3",
        "ClosedLoopSettings", "abcf_controller", "format_centres_table", "pack_theta"),
    "model.controllers.lqr": (
        "DEFAULT_FORCE_BOUND", "DESIGN_MODELS", "LQRDesign", "LQRDesigner", "PLANT_STATE_NAMES",
        "closed_loop_poles", "design_lqr", "design_model", "design_summary",
        "gain_on_plant_states", "is_stable", "lqr_controller", "weight_matrices"),
    "model.controllers.lqr_weights": ("INF", "LQRWeights", "N_CORNERS"),
})
