"""A published experiment rerun here gives its committed summary bit for bit."""

from __future__ import annotations

import json

import pytest

from analysis.published.experiments import ROOT
from analysis.published.pages import DATA_FOLDER
from analysis.published.run import DONE_NAME, regenerate


@pytest.fixture(scope="module")
def main_job(tmp_path_factory):
    cache = tmp_path_factory.mktemp("published")
    return cache, regenerate(["main_job"], cache=cache, data=cache / "data")["main_job"]


@pytest.mark.slow
def test_the_main_job_reproduces_its_committed_summary_bit_for_bit(main_job):
    _, summary = main_job
    committed = json.loads((ROOT / DATA_FOLDER / "main_job.json").read_text())
    assert summary["results"] == committed["results"], (
        "a published number moved: regenerate with python -m analysis.published")
    assert summary["commands"] == committed["commands"]


@pytest.mark.slow
def test_a_finished_experiment_is_read_back_not_rerun(main_job):
    cache, summary = main_job
    folder = next((cache / "full").glob("main_job-*"))
    done = json.loads((folder / DONE_NAME).read_text())
    assert done["key"] == summary["key"] and folder.name.endswith(summary["key"])
    (folder / "abc_result.json").touch()
    stamp = (folder / "abc_result.json").stat().st_mtime_ns
    again = regenerate(["main_job"], cache=cache)["main_job"]
    assert again["results"] == summary["results"]
    assert (folder / "abc_result.json").stat().st_mtime_ns == stamp
    written = json.loads((cache / "data" / "main_job.json").read_text())
    assert written["results"] == summary["results"] and "wall_time_s" in written["machine"]
