"""The checkpoint of a tuning run: fingerprint, sealed file, refusals, which file (in-process)."""

import json
import os
import re
import pickle
from types import SimpleNamespace

import pytest

from model.compute.compiled import CompileOptions
from model.parameters import Parameters
from model.roads.profiles import training_road
from model.workbench.outputs import seal
from tuning.checkpoint import (CHECKPOINT_NAME, CheckpointRefused, plan_checkpoint,
                               promote_checkpoint, read_checkpoint)
from tuning.fingerprint import fingerprint_difference, run_fingerprint, run_id
from tuning.closed_loop import TrainingLoop
from tuning.results import RESULT_NAME, read_result
from tuning.settings import TuningSettings
from tuning.tune import tune

SMALL = dict(n_food=2, cycles=2, periods=0.5)


@pytest.fixture(scope="module")
def written(short_loop, tmp_path_factory):
    """A finished run's checkpoint and its fingerprint."""
    ck = tmp_path_factory.mktemp("ck") / CHECKPOINT_NAME
    settings = TuningSettings(**SMALL)
    result = tune(settings, loop=short_loop, checkpoint=ck)
    return ck, run_fingerprint(settings, short_loop), result


def test_fingerprint_names_the_first_setting_that_differs(short_loop):
    here = run_fingerprint(TuningSettings(**SMALL, seed=1), short_loop)
    there = run_fingerprint(TuningSettings(**SMALL), short_loop)
    assert fingerprint_difference(here, here) is None
    assert fingerprint_difference(here, there) == "seed is 1 here but 0 in the checkpoint"
    online = run_fingerprint(TuningSettings(**SMALL), short_loop, training="online")
    assert "training is 'online' here but 'offline'" in fingerprint_difference(online, there)
    assert run_id(here) != run_id(there) and run_id(here) == run_id(dict(here))


def test_read_back_is_the_run(written):
    ck, fingerprint, result = written
    back = read_checkpoint(ck, fingerprint, SMALL["cycles"])
    assert back.path == ck and back.fingerprint == fingerprint
    assert back.state.cycle == SMALL["cycles"] and back.processes == 1
    assert len(back.best_per_cycle) == SMALL["cycles"] + 1
    assert back.objective["counts"]["simulations"] == result.stats["closed_loop_simulations"]


def test_another_run_is_refused_in_words_about_the_run(written, short_loop):
    ck, _, _ = written
    other = run_fingerprint(TuningSettings(**{**SMALL, "cycles": 3}), short_loop)
    with pytest.raises(CheckpointRefused) as info:
        read_checkpoint(ck, other, 3)
    exc = info.value
    assert isinstance(exc, ValueError)
    assert exc.difference == "cycles is 3 here but 2 in the checkpoint" and exc.path == ck
    assert str(exc).startswith("resume refused: cycles is 3 here but 2") and "--" not in str(exc)
    again = pickle.loads(pickle.dumps(exc))  # as from a worker process of a seeds run
    assert (type(again), str(again), again.difference) == (CheckpointRefused, str(exc),
                                                           exc.difference)


def test_an_edited_checkpoint_is_refused(written, tmp_path):
    ck, fingerprint, _ = written
    data = json.loads(ck.read_text())
    data["abc_state"]["cycle"] = 1
    edited = tmp_path / CHECKPOINT_NAME
    edited.write_text(json.dumps(data))
    with pytest.raises(ValueError, match="does not match its digest"):
        read_checkpoint(edited, fingerprint)
    edited.write_text("[1, 2]")
    with pytest.raises(ValueError, match="expected a JSON object, got list"):
        read_checkpoint(edited, fingerprint)


def test_plan_checkpoint_chooses_the_file(written, short_loop, tmp_path):
    ck, fingerprint, _ = written
    # an empty folder: checkpoint.json, nothing to resume
    assert plan_checkpoint(tmp_path, fingerprint, False) == (None, tmp_path / CHECKPOINT_NAME)
    with pytest.raises(ValueError, match="^cannot resume: no checkpoint at"):
        plan_checkpoint(tmp_path, fingerprint, True)
    # a folder holding this run's checkpoint: resumed from it
    (tmp_path / CHECKPOINT_NAME).write_bytes(ck.read_bytes())
    found, path = plan_checkpoint(tmp_path, fingerprint, True, SMALL["cycles"])
    assert path == tmp_path / CHECKPOINT_NAME and found.state.cycle == SMALL["cycles"]
    # another run into the same folder writes its own file, which becomes checkpoint.json
    other = run_fingerprint(TuningSettings(**SMALL, seed=3), short_loop)
    found, side = plan_checkpoint(tmp_path, other, False)
    assert found is None and side == tmp_path / f"checkpoint-{run_id(other)}.json"
    with pytest.raises(CheckpointRefused, match="seed is 3 here but 0"):
        plan_checkpoint(tmp_path, other, True)
    side.write_bytes(b"{}")
    assert promote_checkpoint(side) == tmp_path / CHECKPOINT_NAME and not side.exists()
    assert (tmp_path / CHECKPOINT_NAME).read_bytes() == b"{}"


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
    from tuning.fingerprint import fingerprint_difference
    other = json.loads(json.dumps(fp))
    other["loop_code_sha256"] = "0" * 64
    assert fingerprint_difference(fp, other).startswith("compiled closed-loop code")
    other = json.loads(json.dumps(fp))
    other["versions"]["casadi"] = "3.0.0"
    assert "CasADi version is" in fingerprint_difference(fp, other)
    longer = TrainingLoop(road=training_road(periods=0.6))
    assert run_fingerprint(TuningSettings(**SMALL), longer)["road"] != fp["road"]


def test_parameters_of_the_loop_are_fingerprinted(tmp_path, short_loop):
    stiff = TrainingLoop(road=training_road(periods=0.5),
                         parameters=Parameters().with_overrides({"k_s1": 40000.0}))
    ck = tmp_path / CHECKPOINT_NAME
    tune(TuningSettings(**SMALL), loop=short_loop, checkpoint=ck)
    with pytest.raises(ValueError, match="k_s1 is 40000.0 here but 19960.0 in the checkpoint"):
        tune(TuningSettings(**SMALL), loop=stiff, checkpoint=ck, resume=True)


def test_resume_refuses_another_arithmetic_of_the_compiled_loop():
    """The fast arithmetic moves costs in their last digits: a resume must not mix it in."""
    from types import SimpleNamespace

    from model.compute.compiled import CompileOptions
    from tuning.fingerprint import run_fingerprint

    class Loop(SimpleNamespace):
        pass

    from model.roads.profiles import training_road
    from model.parameters import Parameters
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
    (b"\xff\xfe\x00garbage", "is not UTF-8 text"),
    ("", "is not JSON"),
])
def test_structurally_damaged_checkpoint_one_line_naming_the_file(tmp_path, content, message):
    ck = tmp_path / CHECKPOINT_NAME
    ck.write_bytes(content if isinstance(content, bytes) else content.encode())
    with pytest.raises(ValueError, match=message) as info:
        read_checkpoint(ck)
    assert str(ck) in str(info.value)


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
    with pytest.raises(ValueError, match="is 102 bytes, larger than 10 bytes: too large for a checkpoint"):
        read_checkpoint(ck)


@pytest.mark.parametrize("kind,message", [
    ("deep", "is nested 100000 levels deep, more than the 64 a checkpoint can be"),
    ("deep-object", "is nested 5000 levels deep"),
    ("loop", "is a loop of symbolic links, not a file"),
])
def test_a_deeply_nested_checkpoint_or_a_link_loop_is_one_line(tmp_path, kind, message):
    ck = tmp_path / CHECKPOINT_NAME
    if kind == "deep":
        ck.write_text("[" * 100_000 + "]" * 100_000)
    elif kind == "deep-object":
        ck.write_text('{"a": ' * 5000 + "1" + "}" * 5000)
    else:
        ck.symlink_to(ck)
    with pytest.raises(ValueError, match=f"^checkpoint {re.escape(str(ck))} {message}"):
        read_checkpoint(ck)
