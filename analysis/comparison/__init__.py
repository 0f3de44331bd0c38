"""Compare passive, ABCF and LQR vehicles on the same roads and torques.

:func:`default_contenders` makes the vehicles, :func:`compare` runs every case
(:func:`model.evaluation.cases.default_cases`) for every contender and returns
a :class:`ComparisonResult` with :func:`model.evaluation.metrics.ride_metrics`
per run; :func:`write_comparison` writes ``comparison.json``,
``comparison.csv`` and ``comparison.pdf``. Tuned controllers given as seeds
folders are one contender per seed, summarised as mean and spread over the
seeds. ``python -m analysis.compare`` is the command line
(:mod:`analysis.compare`); ``docs/comparison.md`` describes the cases and the
measures.

One module per job; dependencies point down this list, never up:

* :mod:`~analysis.comparison.budget`: the memory a comparison holds;
* :mod:`~analysis.comparison.seeds`: the seeds groups and a contender per seed;
* :mod:`~analysis.comparison.lineup`: the contenders of a comparison;
* :mod:`~analysis.comparison.spread`: each seeds group's measures over its seeds;
* :mod:`~analysis.comparison.run`: running the cases, :class:`ComparisonResult`;
* :mod:`~analysis.comparison.tables`: the text tables and the summary;
* :mod:`~analysis.comparison.figures`: the reduction chart;
* :mod:`~analysis.comparison.pages`: the pages of ``comparison.pdf``;
* :mod:`~analysis.comparison.files`: the result set.
"""

from analysis.comparison import budget, figures, files, lineup, pages, run, seeds, spread, tables
from analysis.comparison.budget import *  # noqa: F401,F403
from analysis.comparison.seeds import *  # noqa: F401,F403
from analysis.comparison.lineup import *  # noqa: F401,F403
from analysis.comparison.spread import *  # noqa: F401,F403
from analysis.comparison.run import *  # noqa: F401,F403
from analysis.comparison.tables import *  # noqa: F401,F403
from analysis.comparison.figures import *  # noqa: F401,F403
from analysis.comparison.pages import *  # noqa: F401,F403
from analysis.comparison.files import *  # noqa: F401,F403

__all__ = [*budget.__all__, *seeds.__all__, *lineup.__all__, *spread.__all__, *run.__all__,
           *tables.__all__, *figures.__all__, *pages.__all__, *files.__all__]
"""The public API: each module's own ``__all__``, from the bottom up."""
