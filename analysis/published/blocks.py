"""Every block a page may quote, by name (:data:`BLOCKS`, :func:`find_block`).

Each page's blocks live in a module of their own (:mod:`.results_blocks` for
README.md and docs/results.md, :mod:`.sweeps_blocks` for docs/sweeps.md and
docs/results.md's Fig. 13 section, :mod:`.lqr_blocks` for docs/lqr.md,
:mod:`.comparison_blocks` for docs/comparison.md, :mod:`.readings_blocks` for
docs/results.md's other readings, composite-cost and comfort-first sections,
:mod:`.pareto_blocks` for its Pareto fronts over seeds, on the mixed road set and with
travel as a third objective, :mod:`.sensitivity_blocks` for docs/sensitivity.md,
:mod:`.crosscheck_blocks` for docs/fuzzy.md and docs/export.md, :mod:`.limits_blocks` for the
runs without the physical limits in docs/results.md and docs/sweeps.md,
:mod:`.roads_blocks` for docs/roads.md, :mod:`.comfort_blocks` for docs/comfort.md,
:mod:`.rest_blocks` for the "Start at rest" sections of docs/comparison.md and
docs/sweeps.md, :mod:`.model_blocks` for docs/model.md,
:mod:`.abc_blocks` for docs/abc.md, :mod:`.tuning_blocks` for docs/tuning.md,
:mod:`.performance_blocks` for docs/performance.md, docs/fuzzy.md's benchmark and README.md's
job time); this
module only gathers them.
"""

from __future__ import annotations

from analysis.published.comparison_blocks import COMPARISON_BLOCKS
from analysis.published.format import Block
from analysis.published.lqr_blocks import LQR_BLOCKS
from analysis.published.model_blocks import MODEL_BLOCKS
from analysis.published.pareto_blocks import PARETO_BLOCKS
from analysis.published.performance_blocks import PERFORMANCE_BLOCKS
from analysis.published.readings_blocks import READINGS_BLOCKS
from analysis.published.results_blocks import RESULTS_BLOCKS
from analysis.published.sensitivity_blocks import SENSITIVITY_BLOCKS
from analysis.published.sweeps_blocks import SWEEPS_BLOCKS
from analysis.published.crosscheck_blocks import CROSSCHECK_BLOCKS
from analysis.published.limits_blocks import LIMITS_BLOCKS
from analysis.published.roads_blocks import ROADS_BLOCKS
from analysis.published.comfort_blocks import COMFORT_BLOCKS
from analysis.published.rest_blocks import REST_BLOCKS
from analysis.published.abc_blocks import ABC_BLOCKS
from analysis.published.tuning_blocks import TUNING_BLOCKS

__all__ = ["BLOCKS", "find_block"]

BLOCKS: tuple[Block, ...] = (RESULTS_BLOCKS + SWEEPS_BLOCKS + LQR_BLOCKS + COMPARISON_BLOCKS
                             + READINGS_BLOCKS + PARETO_BLOCKS + SENSITIVITY_BLOCKS
                             + CROSSCHECK_BLOCKS + LIMITS_BLOCKS + ROADS_BLOCKS
                             + COMFORT_BLOCKS + REST_BLOCKS + MODEL_BLOCKS
                             + ABC_BLOCKS + TUNING_BLOCKS + PERFORMANCE_BLOCKS)
"""Every block a page may quote."""


def find_block(name: str) -> Block:
    """The block called ``name``.

    Parameters
    ----------
    name : str
        A name of :data:`BLOCKS`.

    Returns
    -------
    Block
        It.

    Raises
    ------
    ValueError
        For an unknown name.
    """
    for block in BLOCKS:
        if block.name == name:
            return block
    raise ValueError(f"unknown block {name!r}; the blocks are "
                     f"{', '.join(b.name for b in BLOCKS)}")
