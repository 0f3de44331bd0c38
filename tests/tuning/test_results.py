"""abc_result.json: the one writer and the one reader, with a schema version."""

import json

import numpy as np
import pytest

from model.controllers.abcf import TABLE3
from tuning.job import run_job
from tuning.results import SCHEMA, SCHEMA_VERSION, read_result, result_record, write_result_files
from tuning.settings import TuningSettings


@pytest.fixture(scope="module")
def job(short_loop):
    return run_job(TuningSettings(n_food=2, cycles=1, periods=0.5), loop=short_loop)


def test_written_file_reads_back(job, tmp_path):
    files = write_result_files(tmp_path, job, "python -m tuning.abc --cycles 1")
    assert [f.name for f in files] == ["abc_result.json", "centres.csv", "abc_result.mat"]
    r = read_result(files[0])
    np.testing.assert_array_equal(r.centres, job.result.centres)
    assert r.closed_loop == job.settings.closed_loop
    assert r.schema_version == SCHEMA_VERSION and r.command.endswith("--cycles 1")
    assert r.stats == job.result.stats and r.message == job.result.message
    assert r.improvement["outputs"]["z_s1"]["ise"] == job.tuned["outputs"]["z_s1"]["ise"]
    assert r.table3["outputs"]["z_s1"]["ise"] == job.table3["outputs"]["z_s1"]["ise"]


def test_record_keeps_every_entry_of_the_earlier_layout(job):
    record = result_record(job)
    earlier = ["command", "centres", "centres_table3_layout", "history_best_cost", "objective",
               "passive_ise", "tuned_ise", "improvement_over_passive",
               "paper_table3_in_this_loop", "stats", "message", "settings", "parameters",
               "seed", "versions", "wall_time_s"]
    assert list(record) == ["schema", "schema_version", "status"] + earlier + ["processes",
                                                                                "controller"]
    assert record["status"] == "ok"
    assert record["schema"] == SCHEMA
    assert record["centres"]["controller_5"]["c7"] == job.result.centres[4, 6]


def _write(tmp_path, data):
    path = tmp_path / "abc_result.json"
    path.write_text(json.dumps(data))
    return path


def test_file_without_schema_is_the_earlier_layout(tmp_path):
    r = read_result(_write(tmp_path, {"centres_table3_layout": TABLE3.T.tolist()}))
    np.testing.assert_array_equal(r.centres, TABLE3)
    assert r.schema_version == 0


@pytest.mark.parametrize("extra,message", [
    ({"schema": "someone-else/result", "schema_version": 1}, "schema 'someone-else/result'"),
    ({"schema": SCHEMA, "schema_version": SCHEMA_VERSION + 1}, "newer than this program"),
    ({"schema": SCHEMA, "schema_version": "one"}, "schema_version must be"),
    ({"settings": {"closed_loop": {"gain_e": -1.0}}}, "closed-loop settings: gain_e must be"),
])
def test_other_schema_or_newer_version_refused_naming_the_file(tmp_path, extra, message):
    path = _write(tmp_path, {**extra, "centres_table3_layout": TABLE3.T.tolist()})
    with pytest.raises(ValueError, match=message) as info:
        read_result(path)
    assert str(path) in str(info.value) and "\n" not in str(info.value)
