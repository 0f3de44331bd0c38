"""``python -m analysis.published`` (see :mod:`analysis.published.cli`)."""

from model.workbench.signals import hold_signals

hold_signals()  # SIGINT / SIGTERM held, never lost, while the imports below load

import sys

from model.workbench.cli import run_main

from analysis.published.cli import main

sys.exit(run_main(main))
