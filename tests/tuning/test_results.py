"""tuning.results: abc_result.json, its one writer and its one reader with a schema
version; the result set with its manifest (a run killed between its writes, a file
changed afterwards, damaged or mistyped files refused in one line naming the file)."""

import json
import os
from pathlib import Path

import numpy as np
import pytest

from model.controllers.abcf import TABLE3
from tuning.job import run_job
from tuning.result_writer import result_record, write_result_files
from tuning.results import MANIFEST_NAME, RESULT_NAME, SCHEMA, SCHEMA_VERSION, read_result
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


def test_mat_file_rebuilds_the_controllers_alone(job, tmp_path):
    """abc_result.mat holds centres, gains, input ranges, settings and the sign convention:
    the closed loop's parameter vector is rebuilt from it alone (scipy.io.loadmat)."""
    from scipy.io import loadmat
    from fuzzy import FuzzySettings
    from model.controllers.abcf import ClosedLoopSettings, pack_theta
    write_result_files(tmp_path, job, "test")
    mat = loadmat(tmp_path / "abc_result.mat")
    assert mat["centres"].shape == (7, 5) and mat["gains"].shape == (2, 5)
    np.testing.assert_array_equal(mat["input_range"], [[0.02] * 5, [0.2] * 5])
    assert mat["command_sign"].ravel().tolist() == [1, 1, 1, 1, -1]
    assert [str(v[0]) for v in mat["controlled_point"].ravel()] == ["z_s1", "z_s2", "z_s3",
                                                                    "z_s4", "z_us5"]
    assert "F_d,5 = -u_5" in str(mat["sign_convention"][0])
    st = {k: mat["settings"][k][0, 0].ravel()[0] for k in mat["settings"].dtype.names}
    settings = ClosedLoopSettings(
        fuzzy=FuzzySettings(str(st["and_op"]), str(st["implication"]), str(st["defuzz"]),
                            float(st["tie_tol"])),
        actuator=str(st["actuator"]), gain_e=float(mat["gain_e"][0, 0]),
        gain_de=float(mat["gain_de"][0, 0]), valve_gain=float(st["valve_gain"]),
        compensation=bool(st["compensation"]), valve_lag=bool(st["valve_lag"]))
    assert settings == job.settings.closed_loop
    np.testing.assert_array_equal(pack_theta(mat["centres"].T, mat["gains"]),
                                  pack_theta(job.result.centres, settings.gains()))
    written = json.loads((tmp_path / "abc_result.json").read_text())
    assert json.loads(str(mat["settings_json"][0])) == written["settings"]
    units = {k: str(mat["units"][k][0, 0][0]) for k in mat["units"].dtype.names}
    assert units["gain_e"] == "1/m" and units["centres"].startswith("N")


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


def test_result_set_has_a_manifest_and_reads_back(finished):
    out, job = finished
    manifest = json.loads((out / MANIFEST_NAME).read_text())
    assert manifest["complete"] is True
    assert set(manifest["files"]) == {"abc_result.json", "centres.csv", "abc_result.mat"}
    np.testing.assert_array_equal(read_result(out / RESULT_NAME).centres, job.result.centres)


def test_run_killed_between_its_writes_is_refused_by_the_reader(finished, tmp_path,
                                                                monkeypatch):
    out = tmp_path / "set"
    out.mkdir()
    for f in finished[0].iterdir():
        if f.is_file():
            (out / f.name).write_bytes(f.read_bytes())
    assert read_result(out / RESULT_NAME).centres.shape == (5, 7)  # the old set: fine

    calls = []
    real = os.replace

    def die_after_first(src, dst):
        calls.append(Path(dst).name)
        if len(calls) == 3:  # the pending manifest, abc_result.json renamed, then killed
            raise KeyboardInterrupt
        return real(src, dst)

    monkeypatch.setattr("os.replace", die_after_first)
    with pytest.raises(KeyboardInterrupt):
        write_result_files(out, finished[1], "newer run")
    monkeypatch.undo()
    assert calls == [MANIFEST_NAME, RESULT_NAME, "centres.csv"]
    assert not [f for f in out.iterdir() if f.name.endswith(".tmp")]  # staged files removed
    with pytest.raises(ValueError, match="interrupted") as info:
        read_result(out / RESULT_NAME)
    assert str(out / RESULT_NAME) in str(info.value)


def test_file_changed_after_the_run_is_refused_and_a_lone_copy_reads(finished, tmp_path):
    out = tmp_path / "set"
    out.mkdir()
    for f in finished[0].iterdir():
        if f.is_file():
            (out / f.name).write_bytes(f.read_bytes())
    (out / "centres.csv").write_text("centre,controller_1\n1,0.0\n")
    with pytest.raises(ValueError, match="centres.csv does not belong to the result set"):
        read_result(out / RESULT_NAME)
    lone = tmp_path / "elsewhere" / RESULT_NAME
    lone.parent.mkdir()
    lone.write_bytes((out / RESULT_NAME).read_bytes())
    assert read_result(lone).centres.shape == (5, 7)


def _result(tmp_path, **entries):
    data = {"centres_table3_layout": TABLE3.T.tolist(), **entries}
    path = tmp_path / RESULT_NAME
    path.write_text(json.dumps(data))
    return path


@pytest.mark.parametrize("entries,message", [
    (dict(settings=None), "'settings' must be an object, got null"),
    (dict(settings=[1]), "'settings' must be an object, got list"),
    (dict(settings={"closed_loop": "x"}), "'settings.closed_loop' must be an object"),
    (dict(settings={"closed_loop": {"fuzzy": [1]}}), "'settings.closed_loop.fuzzy' must be"),
    (dict(settings={"closed_loop": {"nope": 1}}), "unexpected closed-loop settings"),
    (dict(settings={"closed_loop": {"valve_lag": "yes"}}), "valve_lag must be true or false"),
    (dict(settings={"closed_loop": {"compensation": 2}}), "compensation must be true or false"),
    (dict(settings={"closed_loop": {"gain_e": "abc"}}), "gain_e must be a real number"),
    (dict(settings={"closed_loop": {"fuzzy": {"defuzz": None}}}), "defuzz must be one of"),
    (dict(command=5), "'command' must be a string, got int"),
    (dict(stats=[1]), "'stats' must be an object, got list"),
    (dict(improvement_over_passive=None), "'improvement_over_passive' must be an object"),
    (dict(centres_table3_layout=None), "'centres_table3_layout' must be 7 rows of 5"),
    (dict(centres_table3_layout=[["1"] * 5] * 7), "'centres_table3_layout' must be 7 rows"),
    (dict(centres_table3_layout=[[True] * 5] * 7), "'centres_table3_layout' must be 7 rows"),
    (dict(centres_table3_layout=[[1.0] * 5] * 6), "'centres_table3_layout' must be 7 rows"),
    (dict(status="no finite cost"), "no tuned centres"),
    (dict(schema_version=None), "schema_version must be"),
    (dict(centres_table3_layout=[["nan"] * 5] * 7), "'centres_table3_layout' must be 7 rows"),
    (dict(centres_table3_layout=[[1e9] + [0.0] * 4] + [[0.0] * 5] * 6),
     "centre c1 of controller 1 is 1e\\+09 N, outside the tuning's bounds -500 .. 500 N "
     "\\(1 centres outside\\): the file was edited or damaged"),
    (dict(settings={"bounds": [-100.0, 100.0]}),
     "centre c3 of controller 1 is -220.601 N, outside the tuning's bounds -100 .. 100 N "
     "\\(10 centres outside\\)"),
    (dict(settings={"bounds": [1, "x"]}), "'settings.bounds' must be two increasing numbers"),
    (dict(controller="lqr"), "is a tuned LQR result .*not ABCF centres"),
])
def test_result_file_with_wrong_types_is_one_line_naming_the_file(tmp_path, entries, message):
    path = _result(tmp_path, **entries)
    with pytest.raises(ValueError, match=message.replace("[", r"\[")) as info:
        read_result(path)
    assert str(path) in str(info.value) and "\n" not in str(info.value)


def test_centres_a_rounding_beyond_the_bounds_are_read(tmp_path):
    centres = TABLE3.T.copy()
    centres[0, 0] = -500.00000000000006  # measured in online-training results
    assert read_result(_result(tmp_path, centres_table3_layout=centres.tolist())).centres[0, 0] \
        == -500.00000000000006


@pytest.mark.parametrize("content,message", [
    (b"null", "expected a JSON object, got null"),
    (b"[]", "expected a JSON object, got list"),
    (b"\xff\xfe\x00\x01", "is not UTF-8 text"),
    (b"{", "is not JSON"),
    (b"[" * 100000 + b"]" * 100000, "is nested 100000 levels deep"),
])
def test_damaged_result_file_is_one_line_naming_the_file(tmp_path, content, message):
    path = tmp_path / RESULT_NAME
    path.write_bytes(content)
    with pytest.raises(ValueError, match=message) as info:
        read_result(path)
    assert str(path) in str(info.value)
