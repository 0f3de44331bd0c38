"""``python -m analysis.sweeps`` (see :mod:`analysis.sweeps.cli`)."""

from model.workbench.signals import hold_signals

hold_signals()  # SIGINT / SIGTERM held, never lost, while the imports below load

import sys

from model.workbench.cli import run_main

from analysis.sweeps.cli import main

sys.exit(run_main(main))
