"""The paper's Figs 1-3 drawn by code: the vehicle, the fuzzy controller, the ABCF loop.

:mod:`~analysis.diagrams.figures` draws them (the namespace below);
``python -m analysis.diagrams --out DIR`` writes them (:mod:`~analysis.diagrams.cli`,
not part of this namespace).
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "analysis.diagrams.figures": (
        "vehicle_figure", "fuzzy_figure", "loop_figure", "diagram_figures"),
})
