"""tuning.job: a run into a folder never damages the folder's earlier result set or
checkpoint (another run's interruption, a full disk, a folder in place of the checkpoint)."""

import errno

import numpy as np
import pytest

from tuning.checkpoint import CHECKPOINT_NAME, run_fingerprint, run_id
from tuning.job import run_into_folder, run_job
from tuning.results import RESULT_NAME, read_result
from tuning.tune import TuningSettings, tune

SMALL = dict(n_food=2, cycles=2, periods=0.5)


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
