"""``python -m analysis.sensitivity`` (see :mod:`analysis.sensitivity.cli`)."""

from model.workbench.cli import run_main

from analysis.sensitivity.cli import main

raise SystemExit(run_main(main))
