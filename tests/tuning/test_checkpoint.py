"""The checkpoint of a tuning run: fingerprint, sealed file, refusals, which file (in-process)."""

import json
import pickle

import pytest

from tuning.checkpoint import (CHECKPOINT_NAME, CheckpointRefused, fingerprint_difference,
                               plan_checkpoint, promote_checkpoint, read_checkpoint, run_fingerprint,
                               run_id)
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
