"""Shared compiled closed loops (built once per session)."""

import pytest

from model.roads.profiles import training_road
from tuning.closed_loop import TrainingLoop


@pytest.fixture(scope="session")
def short_loop():
    """Training loop over half a period (1.5 s): quick, same code as the default."""
    return TrainingLoop(road=training_road(periods=0.5))
