"""``python -m analysis.sensitivity`` (see :mod:`analysis.sensitivity.cli`)."""

from model.cli import run_main

from .cli import main

raise SystemExit(run_main(main))
