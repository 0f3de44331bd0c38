"""The memory a comparison holds, estimated and checked before any road is made."""

from __future__ import annotations

from typing import Sequence

from model.dynamics import N_DISTURBANCES, build_plant
from model.evaluation.cases import CASE_NAMES, case_samples
from model.workbench.memory import ROAD_COLUMNS, check_memory

__all__ = ["comparison_memory"]


def _plant_columns(active: bool) -> int:
    """Float64 values per sample a kept run of this plant holds (as :meth:`Simulator.run`
    estimates it: states, outputs, inputs and disturbances twice)."""
    plant = build_plant(active, "force")
    return plant.nx + len(plant.output_names) + 2 * (N_DISTURBANCES + plant.nu)


def comparison_memory(duration: float | None, names: Sequence[str] = CASE_NAMES,
                      lqr: bool | int = True, keep_results: bool = True, abcf_runs: int = 1) -> int:
    """Estimate [bytes] of what :func:`compare` holds, and refuse it above the memory limit.

    Every case's road (9 values a sample) and torques (2) are made first; with
    ``keep_results`` every run's time histories are kept (per contender its
    states, outputs, inputs and disturbances twice), otherwise one run at a
    time. Checked before any road is made (:func:`model.workbench.memory.check_memory`).

    Parameters
    ----------
    duration : float or None
        Simulated time of every case [s] (None: each case's default).
    names : sequence of str
        Cases (:data:`model.evaluation.cases.CASE_NAMES`).
    lqr : bool or int
        The LQR contender is included (passive and ABCF always are); an int
        counts the LQR contenders (2: a tuned one and the Bryson one).
    keep_results : bool
        The time histories are kept (for the PDF).
    abcf_runs : int
        ABCF contenders (one per seed of a seeds folder).

    Returns
    -------
    int
        The estimate [bytes].

    Raises
    ------
    ValueError
        When the estimate exceeds :func:`model.workbench.memory.memory_limit`; the
        message says how much was asked for.
    """
    samples = [case_samples(n, duration) for n in dict.fromkeys(names)]
    runs = [_plant_columns(False)] + [_plant_columns(True)] * (int(abcf_runs) + int(lqr))
    columns = ROAD_COLUMNS + 2 + (sum(runs) if keep_results else max(runs))
    return check_memory("this comparison", sum(samples), columns,
                        "shorten duration, run fewer cases (names) or keep_results=False",
                        ("duration", "names", "keep_results"))
