"""``python -m tuning.optimisers`` (see :mod:`tuning.optimisers.cli`)."""

import sys

from model.workbench.cli import run_main

from tuning.optimisers.cli import main

sys.exit(run_main(main))
