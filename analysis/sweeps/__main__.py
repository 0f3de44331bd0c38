"""``python -m analysis.sweeps`` (see :mod:`analysis.sweeps.cli`)."""

import sys

from model.workbench.cli import run_main

from analysis.sweeps.cli import main

sys.exit(run_main(main))
