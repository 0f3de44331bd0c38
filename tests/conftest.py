"""Fixtures shared by every test package: compiled simulators built once per session."""

import pytest

from model.simulation import Simulator


@pytest.fixture(scope="session")
def passive_sim():
    """The passive vehicle's simulator (default parameters are given per run)."""
    return Simulator(active=False)


@pytest.fixture(scope="session")
def active_sim():
    """The active vehicle's simulator, actuators commanded to zero force."""
    return Simulator(active=True)
