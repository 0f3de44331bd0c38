"""Reliability of ``python -m tuning.abc`` (issue 8): checkpoints, resume, locks, result sets.

Every test here failed on the code before the issue-8 work: a resume with
other parameters gave a hybrid run, an edited checkpoint was accepted, two
runs mixed their files, a run killed between its writes left a mixed set,
a run without a finite cost wrote nothing and replaced the folder's
checkpoint, and damaged files gave tracebacks.
"""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from model.controllers.abcf import TABLE3
from model.workbench.outputs import FolderLock, seal
from model.parameters import Parameters
from model.roads.profiles import training_road
from tuning.checkpoint import CHECKPOINT_NAME, read_checkpoint, run_fingerprint, run_id
from tuning.closed_loop import TrainingLoop
from tuning.job import run_job
from tuning.results import MANIFEST_NAME, RESULT_NAME, read_result, write_result_files
from tuning.tune import TuningSettings, tune

ROOT = Path(__file__).resolve().parents[2]
SMALL = dict(n_food=2, cycles=2, periods=0.5)
CLI_SMALL = ["--food-sources", "2", "--cycles", "2", "--horizon", "1.5", "--quiet", "--no-pdf"]


def run_cli(*args, timeout=300):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "tuning.abc", *args], capture_output=True,
                          text=True, timeout=timeout, cwd=ROOT, env=env)


def _lines(stderr):
    """The lines of stderr, without compiler-cache warnings (model.compute.compiled's ``warning:``)."""
    return [ln for ln in stderr.splitlines() if ln.strip() and not ln.startswith("warning:")]


def one_line_error(res, code=2):
    assert res.returncode == code, (res.returncode, res.stderr)
    assert "Traceback" not in res.stderr
    lines = _lines(res.stderr)
    assert len(lines) == 1, res.stderr
    return lines[0]


@pytest.fixture(scope="module")
def finished(short_loop, tmp_path_factory):
    """A finished small run into a folder: (folder, job)."""
    out = tmp_path_factory.mktemp("finished")
    job = run_job(TuningSettings(**SMALL, seed=3), loop=short_loop, folder=out)
    write_result_files(out, job, "test")
    return out, job


# --------------------------------------------------------------------------
# item 1: resume refuses any difference, naming the setting
# --------------------------------------------------------------------------
def test_resume_with_other_vehicle_parameters_is_refused_naming_them(tmp_path):
    out = tmp_path / "x"
    assert run_cli(*CLI_SMALL, "--out", str(out)).returncode == 0
    line = one_line_error(run_cli(*CLI_SMALL, "--out", str(out), "--resume",
                                  "--set", "k_s1=40000"))
    assert "--resume refused: k_s1 is 40000.0 here but 19960.0 in the checkpoint" in line
    assert str(out / CHECKPOINT_NAME) in line
    config = tmp_path / "p.toml"
    config.write_text("M_s = 1500.0\n")
    line = one_line_error(run_cli(*CLI_SMALL, "--out", str(out), "--resume",
                                  "--config", str(config)))
    assert "M_s is 1500.0 here but" in line


@pytest.mark.parametrize("change,name", [
    (dict(seed=1), "seed is 1 here but 0"),
    (dict(cycles=3), "cycles is 3 here but 2"),
    (dict(bounds=(-400.0, 500.0)), "bounds is [-400.0, 500.0] here but [-500.0, 500.0]"),
    (dict(onlooker="karaboga"), "onlooker is 'karaboga' here but 'roulette'"),
])
def test_resume_refuses_every_tuning_setting(short_loop, tmp_path, change, name):
    ck = tmp_path / CHECKPOINT_NAME
    tune(TuningSettings(**SMALL), loop=short_loop, checkpoint=ck)
    with pytest.raises(ValueError, match="^resume refused") as info:
        tune(TuningSettings(**{**SMALL, **change}), loop=short_loop, checkpoint=ck, resume=True)
    assert name in str(info.value)


def test_fingerprint_covers_road_code_and_versions(short_loop):
    fp = run_fingerprint(TuningSettings(**SMALL), short_loop)
    assert set(fp) == {"settings", "parameters", "road", "loop_code_sha256", "arithmetic",
                       "versions"}
    assert fp["parameters"]["k_s1"] == 19960.0 and fp["road"]["steps"] == short_loop.road.t.size
    assert set(fp["versions"]) == {"casadi", "numpy"} and len(fp["loop_code_sha256"]) == 64
    from tuning.checkpoint import fingerprint_difference
    other = json.loads(json.dumps(fp))
    other["loop_code_sha256"] = "0" * 64
    assert fingerprint_difference(fp, other).startswith("compiled closed-loop code")
    other = json.loads(json.dumps(fp))
    other["versions"]["casadi"] = "3.0.0"
    assert "CasADi version is" in fingerprint_difference(fp, other)
    longer = TrainingLoop(road=training_road(periods=0.6))
    assert run_fingerprint(TuningSettings(**SMALL), longer)["road"] != fp["road"]


# --------------------------------------------------------------------------
# item 2: edited or damaged checkpoints
# --------------------------------------------------------------------------
@pytest.fixture(scope="module")
def checkpoint_doc(short_loop, tmp_path_factory):
    ck = tmp_path_factory.mktemp("ck") / CHECKPOINT_NAME
    tune(TuningSettings(**SMALL), loop=short_loop, checkpoint=ck)
    return json.loads(ck.read_text())


def _edit(doc, path, value):
    doc = json.loads(json.dumps(doc))
    node = doc
    for key in path[:-1]:
        node = node[key]
    if value is KeyError:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return doc


EDITS = [
    (("abc_state", "population", 0, 1, 2), 1e9, "population[0, 1, 2] = 1000000000.0 is above"),
    (("abc_state", "population", 0, 0, 0), float("nan"), "not a finite number"),
    (("abc_state", "costs", 1, 0), -1.0, "costs[1, 0] = -1.0 is below 0.0"),
    (("abc_state", "best_f", 0), 1e-9, "history last row must equal best_f"),
    (("abc_state", "trials", 0, 0), -3, "trials[0, 0] = -3.0 is below"),
    (("abc_state", "trials", 0, 0), 1.5, "must hold integers"),
    (("abc_state", "nfev"), "many", "abc_state.nfev must be a non-negative integer"),
    (("abc_state", "cycle"), 7, "exceeds the run's 2 cycles"),
    (("abc_state", "n_scouts", 0), 4, "n_evaluations must be FS + 2 FS cycles + scouts"),
    (("abc_state", "rng_state", "bit_generator"), "MT19937", "must be 'PCG64'"),
    (("abc_state", "rng_state", "state", "inc"), 2, "must be odd"),
    (("abc_state", "rng_state", "state"), None, "with 'state' and 'inc'"),
    (("abc_state", "rng_state", "uinteger"), -1, "uinteger must be an integer"),
    (("objective", "counts", "simulations"), -1, "simulations must be a non-negative"),
    (("objective", "counts"), KeyError, "objective.counts must have the entries"),
    (("objective",), KeyError, "objective is missing"),
    (("abc_state",), [], "abc_state must be an object, got list"),
    (("best_per_cycle",), [], "best_per_cycle must have 3 entries, got 0"),
    (("elapsed",), float("inf"), "elapsed must be a non-negative number"),
    (("best_per_cycle", 1, 2, 3), -600.0, "best_per_cycle[1, 2, 3] = -600.0 is outside"),
    (("format",), "abc-state/0", "format must be"),
]


@pytest.mark.parametrize("path,value,message", EDITS)
def test_edited_checkpoint_is_refused_by_its_digest(checkpoint_doc, tmp_path, path, value,
                                                    message):
    ck = tmp_path / CHECKPOINT_NAME
    ck.write_text(json.dumps(_edit(checkpoint_doc, path, value)))
    with pytest.raises(ValueError, match="does not match its digest") as info:
        read_checkpoint(ck)
    assert str(ck) in str(info.value)


@pytest.mark.parametrize("path,value,message", [e for e in EDITS if e[2] is not None])
def test_resealed_bad_checkpoint_is_refused_by_validation(checkpoint_doc, tmp_path, path,
                                                          value, message):
    """Defence in depth: a file sealed again after the edit still fails validation."""
    ck = tmp_path / CHECKPOINT_NAME
    body = {k: v for k, v in _edit(checkpoint_doc, path, value).items() if k != "sha256"}
    ck.write_text(json.dumps(seal(body)))
    with pytest.raises(ValueError) as info:
        read_checkpoint(ck, max_cycles=2)
    text = str(info.value)
    assert message in text and str(ck) in text and "\n" not in text
    assert "np.float64" not in text


def test_resealed_better_cost_than_the_population_is_refused(checkpoint_doc, tmp_path):
    ck = tmp_path / CHECKPOINT_NAME
    doc = _edit(checkpoint_doc, ("abc_state", "best_f", 0), 5.0)
    doc = {k: v for k, v in doc.items() if k != "sha256"}
    ck.write_text(json.dumps(seal(doc)))
    with pytest.raises(ValueError, match="history last row must equal best_f|best_f is worse"):
        read_checkpoint(ck)


@pytest.mark.parametrize("content,message", [
    ("null", "expected a JSON object, got null"),
    ("[1, 2]", "expected a JSON object, got list"),
    ('{"format": 1}', "no content digest"),
    ("{not json", "is not JSON"),
    (b"\xff\xfe\x00garbage", "is not JSON"),
    ("", "is not JSON"),
])
def test_structurally_damaged_checkpoint_one_line_naming_the_file(tmp_path, content, message):
    ck = tmp_path / CHECKPOINT_NAME
    ck.write_bytes(content if isinstance(content, bytes) else content.encode())
    with pytest.raises(ValueError, match=message) as info:
        read_checkpoint(ck)
    assert str(ck) in str(info.value)


def test_checkpoint_that_is_a_folder_cli(tmp_path):
    out = tmp_path / "run"
    (out / CHECKPOINT_NAME).mkdir(parents=True)
    line = one_line_error(run_cli(*CLI_SMALL, "--out", str(out), "--resume"))
    assert f"checkpoint {out / CHECKPOINT_NAME} is a folder" in line
    (out / CHECKPOINT_NAME).rmdir()
    (out / CHECKPOINT_NAME).write_text("[]")
    line = one_line_error(run_cli(*CLI_SMALL, "--out", str(out), "--resume"))
    assert "expected a JSON object, got list" in line and str(out) in line


# --------------------------------------------------------------------------
# item 3: one run per folder
# --------------------------------------------------------------------------
def test_second_run_into_a_locked_folder_is_refused(tmp_path):
    out = tmp_path / "busy"
    with FolderLock(out):
        line = one_line_error(run_cli(*CLI_SMALL, "--out", str(out)))
    assert "is in use by another run" in line and str(os.getpid()) in line
    assert not (out / RESULT_NAME).exists() and not (out / CHECKPOINT_NAME).exists()


# --------------------------------------------------------------------------
# item 4: the result set
# --------------------------------------------------------------------------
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


# --------------------------------------------------------------------------
# item 5: no finite cost, and a failed run never damages the folder
# --------------------------------------------------------------------------
def test_run_without_a_finite_cost_says_so_and_keeps_the_earlier_run(tmp_path):
    out = tmp_path / "x"
    assert run_cli(*CLI_SMALL, "--out", str(out)).returncode == 0
    before = (out / CHECKPOINT_NAME).read_bytes()
    res = run_cli(*CLI_SMALL, "--set", "sigma=1e16", "--out", str(out))
    line = one_line_error(res, code=3)
    assert "no finite cost" in line and "Traceback" not in res.stdout
    data = json.loads((out / RESULT_NAME).read_text())
    assert data["status"] == "no finite cost" and data["centres_table3_layout"] is None
    assert data["stats"]["diverged"] == data["stats"]["closed_loop_simulations"] == 10
    assert not (out / "centres.csv").exists()  # no stale centres beside the new result
    with pytest.raises(ValueError, match="no tuned centres"):
        read_result(out / RESULT_NAME)
    assert (out / CHECKPOINT_NAME).read_bytes() == before  # the earlier run can resume
    assert run_cli(*CLI_SMALL, "--out", str(out), "--resume").returncode == 0
    assert read_result(out / RESULT_NAME).centres.shape == (5, 7)


def test_interrupted_other_run_keeps_the_folder_checkpoint(finished, short_loop, tmp_path):
    out = tmp_path / "f"
    out.mkdir()
    for f in finished[0].iterdir():
        if f.is_file():
            (out / f.name).write_bytes(f.read_bytes())
    before = {f.name: f.read_bytes() for f in out.iterdir()}
    other = TuningSettings(**{**SMALL, "seed": 9})

    def stop(state, best):
        if state.cycle == 1:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_job(other, loop=short_loop, folder=out, progress=stop)
    side = out / f"checkpoint-{run_id(run_fingerprint(other, short_loop))}.json"
    assert side.is_file()
    assert {f.name: f.read_bytes() for f in out.iterdir() if f != side} == before
    # both runs resume, each from its own checkpoint
    resumed = run_job(other, loop=short_loop, folder=out, resume=True)
    assert resumed.result.checkpoint == side and resumed.result.processes == 2
    full = tune(other, loop=short_loop)
    np.testing.assert_array_equal(resumed.result.centres, full.centres)
    first = run_job(TuningSettings(**SMALL, seed=3), loop=short_loop, folder=out, resume=True)
    assert first.result.checkpoint == out / CHECKPOINT_NAME
    np.testing.assert_array_equal(first.result.centres, finished[1].result.centres)


# --------------------------------------------------------------------------
# items 10/11: OSErrors and damaged result files
# --------------------------------------------------------------------------
def test_bad_output_folders_are_one_line(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    assert "is a file, not a folder" in one_line_error(run_cli(*CLI_SMALL, "--out", str(f)))
    assert "which is a file" in one_line_error(run_cli(*CLI_SMALL, "--out", str(f / "sub")))
    assert "cannot be created" in one_line_error(run_cli(*CLI_SMALL, "--out", "/proc/nope/x"))
    assert "--out must name a folder" in one_line_error(run_cli(*CLI_SMALL, "--out", ""))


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
])
def test_result_file_with_wrong_types_is_one_line_naming_the_file(tmp_path, entries, message):
    path = _result(tmp_path, **entries)
    with pytest.raises(ValueError, match=message.replace("[", r"\[")) as info:
        read_result(path)
    assert str(path) in str(info.value) and "\n" not in str(info.value)


@pytest.mark.parametrize("content,message", [
    (b"null", "expected a JSON object, got null"),
    (b"[]", "expected a JSON object, got list"),
    (b"\xff\xfe\x00\x01", "is not a UTF-8 text file"),
    (b"{", "is not JSON"),
    (b"[" * 100000 + b"]" * 100000, "nested too deeply|is not JSON"),
])
def test_damaged_result_file_is_one_line_naming_the_file(tmp_path, content, message):
    path = tmp_path / RESULT_NAME
    path.write_bytes(content)
    with pytest.raises(ValueError, match=message) as info:
        read_result(path)
    assert str(path) in str(info.value)


# --------------------------------------------------------------------------
# item 12 and option faults
# --------------------------------------------------------------------------
@pytest.mark.parametrize("args,message", [
    (["--horizon", "1e7"], "--horizon 1e+07 s needs about"),
    (["--horizon", "inf"], "--horizon must be finite"),
    (["--horizon", "nan"], "--horizon must be finite"),
    (["--horizon", "1e-9"], "--horizon must be at least two steps"),
    (["--cycles", "100000000000"], "--cycles must be an integer in [0, 10000]"),
    (["--food-sources", "1000000000"], "--food-sources must be an integer in [2, 10000]"),
    (["--colony", "3"], "--colony must be an integer in [4, 20000], got 3"),
    (["--limit", "nan"], "--limit must be positive"),
    (["--limit", "-1"], "--limit must be positive"),
    (["--bounds", "nan", "1"], "--bounds low must be finite"),
    (["--bounds", "0", "inf"], "--bounds high must be finite"),
    (["--gain-e", "nan"], "gain_e must be finite"),
    (["--gain-de", "inf"], "gain_de must be finite"),
    (["--valve-gain", "-1"], "valve_gain must be positive"),
    (["--seed", "-1"], "--seed must be an integer >= 0, got -1"),
    (["--set", "k_s1=nan"], "k_s1 must be finite"),
    (["--out", ""], "--out must name a folder"),
])
def test_bad_numbers_are_refused_before_any_work(tmp_path, args, message):
    from tuning.abc import main
    argv = ["--out", str(tmp_path / "o"), *args]
    with pytest.raises(ValueError) as info:
        main(argv)
    assert message in str(info.value) and "np.float64" not in str(info.value)
    assert not (tmp_path / "o").exists()  # nothing made


# --------------------------------------------------------------------------
# messages: interrupt, resume, wall time
# --------------------------------------------------------------------------
def _interrupt(tmp_path, sig):
    out = tmp_path / "run"
    args = ["--food-sources", "2", "--cycles", "60", "--horizon", "3", "--quiet", "--no-pdf",
            "--seed", "2", "--out", str(out)]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen([sys.executable, "-m", "tuning.abc", *args], cwd=ROOT, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    ck = out / CHECKPOINT_NAME
    deadline = time.time() + 240
    while not ck.exists() and proc.poll() is None and time.time() < deadline:
        time.sleep(0.01)
    proc.send_signal(sig)  # at once: the run is at cycle 0 or 1 of 60
    _, err = proc.communicate(timeout=240)
    return proc.returncode, err, out, args


@pytest.mark.parametrize("sig,code", [(signal.SIGINT, 130), (signal.SIGTERM, 143),
                                      (signal.SIGKILL, -9)])
def test_interrupt_checkpoints_says_one_line_and_resumes_bit_for_bit(tmp_path, sig, code):
    import model.workbench.cli
    if sig == signal.SIGTERM and not hasattr(model.workbench.cli, "Terminated"):
        pytest.skip("model.workbench.cli does not turn SIGTERM into KeyboardInterrupt yet")
    rc, err, out, args = _interrupt(tmp_path, sig)
    assert rc == code, err
    cycle = json.loads((out / CHECKPOINT_NAME).read_text())["abc_state"]["cycle"]
    assert cycle < 60, err
    if sig != signal.SIGKILL:
        lines = _lines(err)
        assert lines == [f"interrupted at cycle {cycle}; continue with --resume"], err
    assert not (out / RESULT_NAME).exists()
    assert run_cli(*args, "--resume").returncode == 0
    resumed = json.loads((out / RESULT_NAME).read_text())
    assert resumed["processes"] == 2
    assert resumed["wall_time_s"]["total"] > resumed["wall_time_s"]["this_process"]
    fresh = tmp_path / "fresh"
    assert run_cli(*args[:-1], str(fresh)).returncode == 0
    uninterrupted = json.loads((fresh / RESULT_NAME).read_text())
    assert resumed["centres_table3_layout"] == uninterrupted["centres_table3_layout"]
    assert resumed["history_best_cost"] == uninterrupted["history_best_cost"]
    assert resumed["stats"] == uninterrupted["stats"]


def test_wall_time_accumulates_over_processes(short_loop, tmp_path):
    ck = tmp_path / CHECKPOINT_NAME
    settings = TuningSettings(**SMALL)

    def stop(state, best):
        if state.cycle == 1:
            time.sleep(0.3)
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        tune(settings, loop=short_loop, checkpoint=ck, progress=stop)
    elapsed = json.loads(ck.read_text())["elapsed"]
    resumed = tune(settings, loop=short_loop, checkpoint=ck, resume=True)
    assert resumed.processes == 2 and resumed.wall_time > elapsed > 0.0


def test_parameters_of_the_loop_are_fingerprinted(tmp_path, short_loop):
    stiff = TrainingLoop(road=training_road(periods=0.5),
                         parameters=Parameters().with_overrides({"k_s1": 40000.0}))
    ck = tmp_path / CHECKPOINT_NAME
    tune(TuningSettings(**SMALL), loop=short_loop, checkpoint=ck)
    with pytest.raises(ValueError, match="k_s1 is 40000.0 here but 19960.0 in the checkpoint"):
        tune(TuningSettings(**SMALL), loop=stiff, checkpoint=ck, resume=True)


# --------------------------------------------------------------------------
# beyond the issue: special files, oversized files, OSErrors while running
# --------------------------------------------------------------------------
def test_fifo_or_device_as_checkpoint_or_result_is_refused_without_blocking(tmp_path):
    fifo = tmp_path / CHECKPOINT_NAME
    os.mkfifo(fifo)
    with pytest.raises(ValueError, match="is not a regular file"):
        read_checkpoint(fifo)
    fifo2 = tmp_path / "r" / RESULT_NAME
    fifo2.parent.mkdir()
    os.mkfifo(fifo2)
    with pytest.raises(ValueError, match="is not a regular file"):
        read_result(fifo2)
    with pytest.raises(ValueError, match="/dev/zero is not a regular file"):
        read_result("/dev/zero")
    link = tmp_path / "z" / CHECKPOINT_NAME
    link.parent.mkdir()
    link.symlink_to("/dev/zero")
    with pytest.raises(ValueError, match="is not a regular file"):
        read_checkpoint(link)


def test_oversized_checkpoint_is_refused_before_reading(tmp_path, monkeypatch):
    monkeypatch.setattr("tuning.checkpoint.MAX_CHECKPOINT_BYTES", 10)
    ck = tmp_path / CHECKPOINT_NAME
    ck.write_text("{" + " " * 100 + "}")
    with pytest.raises(ValueError, match="is 102 bytes, more than a checkpoint can be"):
        read_checkpoint(ck)


def test_lock_file_that_is_a_folder_is_one_line(tmp_path):
    out = tmp_path / "o"
    (out / ".lock").mkdir(parents=True)
    line = one_line_error(run_cli(*CLI_SMALL, "--out", str(out)))
    assert f"--out {out} cannot be locked: Is a directory" in line


def test_disk_full_while_writing_is_one_line_and_keeps_the_earlier_set(finished, short_loop,
                                                                       tmp_path, monkeypatch):
    import errno

    from tuning.job import run_into_folder
    out = tmp_path / "full"
    out.mkdir()
    for f in finished[0].iterdir():
        if f.is_file():
            (out / f.name).write_bytes(f.read_bytes())
    before = {f.name: f.read_bytes() for f in out.iterdir()}

    import model.workbench.outputs
    real = model.workbench.outputs.stage_bytes

    def full(path, data):
        if path.name == "centres.csv":  # abc_result.json staged, then the disk is full
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(path, data)

    monkeypatch.setattr("model.workbench.outputs.stage_bytes", full)
    with pytest.raises(ValueError, match="No space left on device") as info:
        run_into_folder(out, TuningSettings(**SMALL, seed=3), loop=short_loop, pdf=False)
    assert str(out) in str(info.value) and "\n" not in str(info.value)
    monkeypatch.undo()
    after = {f.name: f.read_bytes() for f in out.iterdir()}
    assert [n for n in after if n.endswith(".tmp")] == []  # no staged file left
    assert {n: b for n, b in after.items()
            if not n.startswith("checkpoint-") and n != ".lock"} == before
    assert read_result(out / RESULT_NAME).centres.shape == (5, 7)


def test_checkpoint_json_a_folder_does_not_stop_a_new_run(short_loop, tmp_path):
    from tuning.job import run_into_folder
    out = tmp_path / "d"
    (out / CHECKPOINT_NAME).mkdir(parents=True)
    job, files = run_into_folder(out, TuningSettings(**SMALL), loop=short_loop, pdf=False)
    assert job.result.checkpoint.name.startswith("checkpoint-")
    assert job.result.checkpoint.is_file() and read_result(out / RESULT_NAME)
    again, _ = run_into_folder(out, TuningSettings(**SMALL), loop=short_loop, pdf=False,
                               resume=True)
    np.testing.assert_array_equal(again.result.centres, job.result.centres)


def _sphere(x):
    return (np.asarray(x) ** 2).sum(axis=-1)


@pytest.mark.parametrize("edit,message", [
    (lambda d: d.pop("config"), "entry 'config' is missing"),
    (lambda d: d.update(population="x"), "not an ABC state"),
    (lambda d: d.update(rng_state=[]), "is not a bit generator of numpy.random"),
    (lambda d: d["rng_state"].update(bit_generator="Generator"), "is not a bit generator"),
    (lambda d: d["rng_state"].update(bit_generator="__name__"), "is not a bit generator"),
    (lambda d: d["rng_state"].update(state=None), "is not a valid PCG64 state"),
])
def test_damaged_state_given_to_minimize_abc_is_a_value_error(edit, message):
    from tuning.optimisers.colony import minimize_abc
    first = minimize_abc(_sphere, [(-1, 1)] * 2, max_cycles=1, n_food=3)
    d = json.loads(json.dumps(first.state.to_dict()))
    edit(d)
    with pytest.raises(ValueError, match=message):
        minimize_abc(_sphere, [(-1, 1)] * 2, max_cycles=2, n_food=3, state=d)
    with pytest.raises(ValueError, match="expected a mapping, got list"):
        minimize_abc(_sphere, [(-1, 1)] * 2, max_cycles=2, n_food=3, state=[])


def test_bounds_whose_width_overflows_are_refused(tmp_path):
    from tuning.abc import build_parser, settings_from_args
    from tuning.optimisers.colony import minimize_abc
    with pytest.raises(ValueError, match="bounds too wide"):
        TuningSettings(bounds=(-1e308, 1e308))
    with pytest.raises(ValueError, match="bounds too wide: upper - lower"):
        minimize_abc(_sphere, [(-1e308, 1e308)], max_cycles=1, n_food=3)
    args = build_parser().parse_args(["--out", str(tmp_path)])
    args.bounds = [-1e308, 1e308]  # argparse takes -1e308 once model.workbench.cli reads it as a number
    with pytest.raises(ValueError, match="--bounds too wide"):
        settings_from_args(args)


def test_resume_refuses_another_arithmetic_of_the_compiled_loop():
    """The fast arithmetic moves costs in their last digits: a resume must not mix it in."""
    from types import SimpleNamespace

    from model.compute.compiled import CompileOptions
    from tuning.checkpoint import run_fingerprint

    class Loop(SimpleNamespace):
        pass

    from model.roads.profiles import training_road
    from model.parameters import Parameters
    from tuning.tune import TuningSettings
    chunk = SimpleNamespace(serialize=lambda: "code")
    base = dict(road=training_road(0.1), parameters=Parameters(),
                runner=SimpleNamespace(stepper=SimpleNamespace(chunk=chunk)))
    exact = run_fingerprint(TuningSettings(), Loop(**base, compile_options=None))
    fast = run_fingerprint(TuningSettings(), Loop(
        **base, compile_options=CompileOptions(sine="polynomial", reciprocals=True)))
    simd = run_fingerprint(TuningSettings(), Loop(**base, compile_options=CompileOptions(
        kernel="scalar")))
    assert exact["arithmetic"] != fast["arithmetic"]
    assert exact == simd  # the kernel gives the same numbers: resuming across it is fine


def test_a_signal_between_checkpoint_and_progress_is_delivered_after_both():
    """The message about the last checkpoint must be true: Ctrl-C waits for the pair."""
    from tuning.tune import _signals_deferred
    reached = []
    with pytest.raises(KeyboardInterrupt):
        with _signals_deferred():
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.05)
            reached.append("checkpoint")
            reached.append("progress")
    assert reached == ["checkpoint", "progress"]
