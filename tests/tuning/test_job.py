"""One tuning job (tuning.job): its rules, checked before anything is compiled or written; the
job's outcome and summary; the folder it runs into (in-process)."""

import errno

import numpy as np
import pytest

from model.roads.profiles import TRAINING_FREQUENCY
from tuning.checkpoint import CHECKPOINT_NAME
from tuning.fingerprint import run_fingerprint, run_id
from tuning.costs import CostWeights, TrainingSet
from tuning.job import (MAX_TRAINING_MEMORY, check_job, check_training_memory, run_into_folder,
                        run_job, training_memory)
from tuning.lqr_loop import LQRTuningSettings
from tuning.outcome import TuningJob, job_wall_time, summary_text
from tuning.results import CENTRES_CSV_NAME, MANIFEST_NAME, RESULT_NAME, read_result
from tuning.settings import TuningSettings
from tuning.tune import tune

SMALL = dict(n_food=2, cycles=1, periods=0.5)


@pytest.fixture(scope="module")
def job(short_loop):
    return run_job(TuningSettings(**SMALL), loop=short_loop)


def test_job_holds_the_tuned_and_the_paper_centres_in_one_loop(job):
    assert isinstance(job, TuningJob) and job.training == "offline" and job.online is None
    assert job.result.stats["closed_loop_simulations"] == 2 + 2 * 2 * 1
    assert set(job.tuned) == set(job.table3) == {"outputs", "rest_offset", "flags"}
    assert 0.0 <= job.build_time <= job.tuning_time
    wall = job_wall_time(job)
    assert set(wall) == {"build", "tuning_total", "total", "this_process", "processes"}
    assert wall["processes"] == 1 and wall["total"] >= wall["tuning_total"]


def test_summary_text_names_the_outputs(job):
    text = summary_text(job)
    assert "Controller 5" in text and "(paper)" in text
    for name in ("z_s1", "z_us5", "z_c", "pitch", "roll"):
        assert f"\n{name}" in text


@pytest.mark.parametrize("settings,training,words", [
    (TuningSettings(**SMALL, optimiser="pso"), "online",
     "optimiser 'pso' works offline only"),
    (TuningSettings(**SMALL, cost=CostWeights.parse("ise=1,tyre=1")), "online",
     "composite costs and training sets"),
    (TuningSettings(**SMALL, training=TrainingSet.parse("square,bump")), "online",
     "roads square, bump"),
    (TuningSettings(**SMALL, controller="lqr", mode="joint"), "online",
     "controller 'lqr' is trained offline only"),
    (TuningSettings(**SMALL), "sideways", "training must be one of 'offline', 'online'"),
])
def test_the_library_refuses_what_the_training_cannot_run(settings, training, words, tmp_path):
    """The settings ``python -m tuning.abc`` refuses are refused by the library, in words
    about settings, before any loop is compiled or folder made."""
    with pytest.raises(ValueError, match=words) as info:
        check_job(settings, training)
    assert "--" not in str(info.value)
    with pytest.raises(ValueError, match=words):
        run_job(settings, training=training)  # no loop given: refused before compiling
    with pytest.raises(ValueError, match=words):
        run_into_folder(tmp_path / "out", settings, training=training)
    assert not (tmp_path / "out").exists()


def test_only_abc_runs_resume(short_loop, tmp_path):
    with pytest.raises(ValueError, match="^cannot resume: only ABC runs are checkpointed; "
                                         "optimiser 'de'"):
        run_job(TuningSettings(**SMALL, optimiser="de"), loop=short_loop, resume=True,
                checkpoint=tmp_path / "x.json")
    with pytest.raises(ValueError, match="^cannot resume: no checkpoint at"):
        run_into_folder(tmp_path / "none", TuningSettings(**SMALL), resume=True)
    with pytest.raises(ValueError, match="output folder must be named"):
        run_into_folder(" ", TuningSettings(**SMALL))


def test_settings_rules_between_controller_and_its_settings():
    with pytest.raises(ValueError, match="structure is an ABCF setting"):
        TuningSettings(controller="lqr", mode="joint", structure="antisymmetric")
    with pytest.raises(ValueError, match="apply to controller 'lqr'"):
        TuningSettings(lqr=LQRTuningSettings(force_bound=300.0))
    with pytest.raises(ValueError, match="symmetric about 0"):
        TuningSettings.main_job(bounds=(-100.0, 500.0))
    with pytest.raises(ValueError, match="shorter than two steps of the training road"):
        TuningSettings(periods=1e-4)  # python -m tuning.abc --horizon 0.0003 likewise
    main = TuningSettings.main_job(cycles=3)
    assert (main.structure, main.symmetric, main.cycles) == ("antisymmetric", True, 3)
    assert TuningSettings.literal() == TuningSettings()


def test_memory_of_a_long_horizon_is_refused_in_seconds(monkeypatch):
    monkeypatch.delenv("ABCF_MEMORY_LIMIT_GIB", raising=False)
    assert training_memory(2.0) == 2 * training_memory(1.0)
    check_training_memory(3.0)
    longest = MAX_TRAINING_MEMORY / training_memory(1.0)  # periods
    with pytest.raises(ValueError, match=r"^training horizon 3000 s needs about .*, above the "
                                         r"limit of 2 GiB; a horizon up to 354 s"):
        check_training_memory(3000 * TRAINING_FREQUENCY)
    with pytest.raises(ValueError, match="training horizon"):
        check_job(TuningSettings(periods=2 * longest))


def test_the_memory_limit_of_a_job_honours_the_variable(monkeypatch):
    """``$ABCF_MEMORY_LIMIT_GIB`` raises and lowers the job's bound, as every command's."""
    longest = MAX_TRAINING_MEMORY / training_memory(1.0)  # periods at 2 GiB
    monkeypatch.setenv("ABCF_MEMORY_LIMIT_GIB", "4")
    check_job(TuningSettings(periods=1.5 * longest))
    with pytest.raises(ValueError, match=r"above the limit of 4 GiB; a horizon up to 707 s "
                                         r"\(or raise the limit with ABCF_MEMORY_LIMIT_GIB\)"):
        check_job(TuningSettings(periods=2.5 * longest))
    monkeypatch.setenv("ABCF_MEMORY_LIMIT_GIB", "0.5")
    with pytest.raises(ValueError, match="above the limit of 512 MiB"):
        check_training_memory(0.5 * longest)
    check_training_memory(0.2 * longest)
    monkeypatch.setenv("ABCF_MEMORY_LIMIT_GIB", "-1")
    with pytest.raises(ValueError, match="ABCF_MEMORY_LIMIT_GIB must be a positive number"):
        check_training_memory(3.0)


def test_run_into_folder_writes_one_result_set(short_loop, tmp_path):
    out = tmp_path / "run"
    job, files = run_into_folder(out, TuningSettings(**SMALL), loop=short_loop, pdf=False,
                                 command="test")
    assert [f.name for f in files][:2] == [RESULT_NAME, CENTRES_CSV_NAME]
    assert (out / MANIFEST_NAME).is_file() and (out / "checkpoint.json").is_file()
    assert job.result.checkpoint is not None


SMALL_RUN = dict(n_food=2, cycles=2, periods=0.5)




def test_interrupted_other_run_keeps_the_folder_checkpoint(finished, short_loop, tmp_path):
    out = tmp_path / "f"
    out.mkdir()
    for f in finished[0].iterdir():
        if f.is_file():
            (out / f.name).write_bytes(f.read_bytes())
    before = {f.name: f.read_bytes() for f in out.iterdir()}
    other = TuningSettings(**{**SMALL_RUN, "seed": 9})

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
    first = run_job(TuningSettings(**SMALL_RUN, seed=3), loop=short_loop, folder=out, resume=True)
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
        run_into_folder(out, TuningSettings(**SMALL_RUN, seed=3), loop=short_loop, pdf=False)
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
    job, files = run_into_folder(out, TuningSettings(**SMALL_RUN), loop=short_loop, pdf=False)
    assert job.result.checkpoint.name.startswith("checkpoint-")
    assert job.result.checkpoint.is_file() and read_result(out / RESULT_NAME)
    again, _ = run_into_folder(out, TuningSettings(**SMALL_RUN), loop=short_loop, pdf=False,
                               resume=True)
    np.testing.assert_array_equal(again.result.centres, job.result.centres)
