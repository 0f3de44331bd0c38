"""Shared compiled closed loops (built once per session)."""

import pytest

from model.roads.profiles import training_road
from tuning.closed_loop import TrainingLoop


@pytest.fixture(scope="session")
def short_loop():
    """Training loop over half a period (1.5 s): quick, same code as the default."""
    return TrainingLoop(road=training_road(periods=0.5))


@pytest.fixture(scope="session")
def finished(short_loop, tmp_path_factory):
    """A finished small run (2 food sources, 2 cycles, seed 3) written into a folder as a
    result set: ``(folder, job)``. Tests copy the folder before changing anything."""
    from tuning.job import run_job
    from tuning.result_writer import write_result_files
    from tuning.settings import TuningSettings
    out = tmp_path_factory.mktemp("finished")
    job = run_job(TuningSettings(n_food=2, cycles=2, periods=0.5, seed=3), loop=short_loop,
                  folder=out)
    write_result_files(out, job, "test")
    return out, job
