"""Regression pin: the default tuning run gives the published centres bit for bit.

``data/abc_seed0_centres.json`` holds the centres of the default
``python -m tuning.abc`` (seed 0), recorded once.
Any change to the optimiser, the closed loop, the training road or the
defaults that moves a single bit of them fails here: if the change is meant,
re-record the file and say so in docs/results.md.
"""

import json
from pathlib import Path

import numpy as np

from tuning.tune import TuningSettings, tune

PIN = Path(__file__).parent / "data" / "abc_seed0_centres.json"


def test_default_run_gives_the_pinned_centres_bit_for_bit():
    pinned = np.array(json.loads(PIN.read_text())["centres_table3_layout"])
    assert pinned.shape == (7, 5)
    result = tune(TuningSettings())  # the CLI's defaults (tests/tuning/test_abc_cli.py)
    np.testing.assert_array_equal(result.centres.T, pinned)
