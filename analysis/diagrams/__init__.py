"""The paper's Figs 1-3 drawn by code: the vehicle, the fuzzy controller, the ABCF loop.

:mod:`~analysis.diagrams.figures` draws them (the namespace below);
``python -m analysis.diagrams --out DIR`` writes them (:mod:`~analysis.diagrams.cli`,
not part of this namespace).
"""

from analysis.diagrams import figures
from analysis.diagrams.figures import *  # noqa: F401,F403

__all__ = [*figures.__all__]
"""The public API: the figures' ``__all__``."""
