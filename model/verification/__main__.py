"""``python -m model.verification`` (see :mod:`model.verification.cli`)."""

from model.workbench.signals import hold_signals

hold_signals()  # SIGINT / SIGTERM held, never lost, while the imports below load

import sys

from model.verification.cli import main
from model.workbench.cli import run_main

sys.exit(run_main(main))
