"""model.experiment: the controller gains and the memory of a run checked by the library."""

import pytest


def test_gains_checked_by_the_library(tmp_path):
    from model.experiment import experiment_road, run_plants
    from model.parameters import Parameters
    road = experiment_road("square", duration=0.1)
    with pytest.raises(ValueError, match="^gains k_p must be finite"):
        run_plants(road, Parameters(), ("active",), controller="pd", gains=(float("nan"), 1.0))
    with pytest.raises(ValueError, match="^gains k_d must be non-negative"):
        run_plants(road, Parameters(), ("active",), controller="pd", gains=(1.0, -1.0))


def test_experiment_memory_counts_every_plant(monkeypatch):
    from model.experiment import experiment_memory
    from model.workbench.memory import MEMORY_LIMIT_ENV
    one = experiment_memory(100_000, ("passive",))
    both = experiment_memory(100_000, ("passive", "active"))
    assert both > 2 * one > 0
    monkeypatch.setenv(MEMORY_LIMIT_ENV, str(1.5 * both / 2**30 / 100))
    with pytest.raises(ValueError, match="this run needs about"):
        experiment_memory(100 * 100_000, ("passive", "active"))
