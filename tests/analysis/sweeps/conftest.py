"""Compiled cost runners shared by the sweep tests (built once per test run)."""

from __future__ import annotations

import pytest

from analysis.sweeps import ContenderSpec, contender_specs


@pytest.fixture(scope="package")
def passive_runner():
    return ContenderSpec("passive").cost_runner(workers=2)


@pytest.fixture(scope="package")
def abcf_runner():
    return contender_specs(["abcf"])[0].cost_runner(workers=2)
