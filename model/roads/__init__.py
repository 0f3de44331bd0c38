"""Road profiles: the paper's square training road, sine, step, bump, ISO 8608 and CSV roads.

Every name of :data:`__all__` is loaded from its module on first access
(:func:`model.workbench.lazy_exports`).
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "model.roads.profile": ("DEFAULT_WHEELBASE", "RoadProfile", "check_time_grid", "time_grid"),
    "model.roads.profiles": (
        "ROAD_NAMES", "TRAINING_AMPLITUDE", "TRAINING_FREQUENCY", "TRAINING_PERIODS",
        "TRAINING_STEPS_PER_PERIOD", "aligned_step", "bump_road", "make_road", "sine_road",
        "square_road", "step_road", "training_road", "training_step", "MAX_FREQUENCY_FRACTION",
        "MAX_ROAD_PERIOD", "check_road_frequency"),
    "model.roads.iso8608": ("ISO8608_BAND", "ISO8608_GD_N0", "ISO8608_N0", "iso8608_psd",
                            "iso8608_road", "iso8608_waves"),
    "model.roads.files": ("load_road_csv", "save_road_csv"),
})
