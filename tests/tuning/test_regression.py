"""Regression pins: the main job and the paper's literal setting give their recorded centres
bit for bit.

``data/main_job_seed0_centres.json`` and ``data/main_job_seed0_centres.csv``
hold the centres and ``centres.csv`` of the main job, the default
``python -m tuning.abc`` (seed 0, :meth:`tuning.settings.TuningSettings.main_job`:
antisymmetric centres, left and right controllers equal).
``data/abc_seed0_centres.json`` holds the centres of the paper's setting taken
literally (:meth:`tuning.settings.TuningSettings.literal`, the defaults of
:class:`~tuning.settings.TuningSettings`: five independent controllers, seven
free centres each; ``python -m tuning.abc --literal``). Any change to the
optimiser, the closed loop, the training road or the settings that moves a
single bit of them fails here: if the change is meant, re-record the files
and say so in docs/results.md.
"""

import json
from pathlib import Path

import numpy as np

from tuning.job import run_into_folder
from tuning.results import CENTRES_CSV_NAME, RESULT_NAME
from tuning.settings import TuningSettings
from tuning.tune import tune

DATA = Path(__file__).parent / "data"
LITERAL_PIN = DATA / "abc_seed0_centres.json"
MAIN_JOB_PIN = DATA / "main_job_seed0_centres.json"
MAIN_JOB_CSV = DATA / "main_job_seed0_centres.csv"


def _pinned(path: Path) -> np.ndarray:
    pinned = np.array(json.loads(path.read_text())["centres_table3_layout"])
    assert pinned.shape == (7, 5)
    return pinned


def test_literal_setting_gives_the_pinned_centres_bit_for_bit():
    assert TuningSettings.literal() == TuningSettings()
    result = tune(TuningSettings.literal())
    np.testing.assert_array_equal(result.centres.T, _pinned(LITERAL_PIN))


def test_main_job_gives_the_pinned_centres_bit_for_bit():
    settings = TuningSettings.main_job()
    recorded = json.loads(MAIN_JOB_PIN.read_text())["settings"]
    assert json.loads(json.dumps(settings.to_dict())) == recorded
    result = tune(settings)
    np.testing.assert_array_equal(result.centres.T, _pinned(MAIN_JOB_PIN))


def test_main_job_into_a_folder_writes_the_pinned_files(tmp_path):
    """What ``python -m tuning.abc`` calls (tests/tuning/test_abc_cli.py: its default
    settings are the main job's) writes the pinned ``centres.csv`` byte for byte."""
    run_into_folder(tmp_path, TuningSettings.main_job(), pdf=False)
    assert (tmp_path / CENTRES_CSV_NAME).read_bytes() == MAIN_JOB_CSV.read_bytes()
    data = json.loads((tmp_path / RESULT_NAME).read_text())
    np.testing.assert_array_equal(np.array(data["centres_table3_layout"]), _pinned(MAIN_JOB_PIN))
