"""``python -m analysis.published`` (see :mod:`analysis.published.cli`)."""

import sys

from model.workbench.cli import run_main

from analysis.published.cli import main

sys.exit(run_main(main))
