"""ISO 2631-1 frequency weightings and comfort measures (re-exported from :mod:`model.comfort`).

The measures live in :mod:`model.comfort` so that the tuning's composite costs
(:mod:`tuning.costs`) and the analysis share them without the tuning importing the
analysis (docs/architecture.md). Every public name is still importable from here.
"""

from __future__ import annotations

from model.comfort import (  # noqa: F401
    WEIGHTINGS,
    WeightingParameters,
    weighting_parameters,
    weighting_tf,
    weighting_response,
    discrete_weighting_response,
    weight_signal,
    weighted_rms,
    vdv,
    total_value,
    comfort_label,
)
from model.comfort import __all__ as _MODEL_ALL

__all__ = list(_MODEL_ALL)
