"""``python -m analysis.diagrams`` (see :mod:`analysis.diagrams.cli`)."""

import sys

from model.workbench.cli import run_main

from analysis.diagrams.cli import main

sys.exit(run_main(main))
