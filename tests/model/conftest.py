"""Shared fixtures of the model tests (built once per test session); the passive and
active simulators are in tests/conftest.py."""

import numpy as np
import pytest

from model.feedback import corner_feedback
from model.simulation import Simulator


@pytest.fixture(scope="session")
def closed_loop_sim():
    from model.dynamics import build_plant
    return Simulator(active=True, controller=corner_feedback(build_plant(active=True)))


@pytest.fixture(scope="session")
def rng():
    return np.random.default_rng(12345)
