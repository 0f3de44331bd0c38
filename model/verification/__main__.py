"""``python -m model.verification`` (see :mod:`model.verification.cli`)."""

import sys

from model.verification.cli import main
from model.workbench.cli import run_main

sys.exit(run_main(main))
