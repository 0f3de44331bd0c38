"""``python -m tuning.pareto`` (see :mod:`tuning.pareto.cli`)."""

import sys

from model.workbench.cli import run_main

from tuning.pareto.cli import main

sys.exit(run_main(main))
