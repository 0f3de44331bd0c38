"""``python -m analysis.sensitivity`` (see :mod:`analysis.sensitivity.cli`)."""

from model.workbench.signals import hold_signals

hold_signals()  # SIGINT / SIGTERM held, never lost, while the imports below load

from model.workbench.cli import run_main

from analysis.sensitivity.cli import main

raise SystemExit(run_main(main))
