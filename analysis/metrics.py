"""Ride, handling and actuator measures of one simulation (re-exported from :mod:`model.metrics`).

The measures live in :mod:`model.metrics` so that the tuning's composite costs
(:mod:`tuning.costs`) and the analysis share them without the tuning importing the
analysis (docs/architecture.md). Every public name is still importable from here.
"""

from __future__ import annotations

from model.metrics import (  # noqa: F401
    ride_metrics,
    eq20_cost,
    flatten,
    metric_unit,
    DISPLACEMENTS,
    ACCELERATIONS,
    N_SUSPENSIONS,
    N_TYRES,
)
from model.metrics import __all__ as _MODEL_ALL

__all__ = list(_MODEL_ALL)
