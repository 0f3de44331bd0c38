"""``python -m tuning.optimisers`` (see :mod:`tuning.optimisers.cli`)."""

from model.workbench.signals import hold_signals

hold_signals()  # SIGINT / SIGTERM held, never lost, while the imports below load

import sys

from model.workbench.cli import run_main

from tuning.optimisers.cli import main

sys.exit(run_main(main))
