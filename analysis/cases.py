"""The road-and-torque histories every contender of a comparison drives (re-exported from :mod:`model.cases`).

The cases live in :mod:`model.cases` so that the tuning's training sets
(:mod:`tuning.costs`, ``--roads``) and the comparisons drive the same roads without the
tuning importing the analysis (docs/architecture.md). Every public name is still
importable from here.
"""

from __future__ import annotations

from model.cases import (  # noqa: F401
    Case,
    CASE_NAMES,
    DEFAULT_DT,
    DEFAULT_SEED,
    DEFAULT_TORQUE,
    DEFAULT_DURATIONS,
    MIN_DURATION,
    case_samples,
    square_case,
    bump_case,
    random_case,
    torque_case,
    default_cases,
)
from model.cases import __all__ as _MODEL_ALL

__all__ = list(_MODEL_ALL)
