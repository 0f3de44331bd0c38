"""Tuning runs: budgets, determinism, modes, checkpoint and resume."""

import json
import os
import signal
import time

import numpy as np
import pytest

from tuning.checkpoint import CHECKPOINT_NAME
from tuning.settings import TuningSettings
from tuning.tune import tune

SMALL = dict(n_food=4, cycles=2, periods=0.5)


@pytest.fixture(scope="module")
def small_run(short_loop):
    return tune(TuningSettings(**SMALL, seed=7), loop=short_loop)


def test_lockstep_budget_is_fs_plus_2fs_per_cycle(small_run):
    assert small_run.stats["closed_loop_simulations"] == 4 + 2 * 2 * 4
    assert small_run.history.shape == (3, 5)
    assert small_run.best_per_cycle.shape == (3, 5, 7)
    assert np.all(np.diff(small_run.history, axis=0) <= 0)  # best so far never worsens


def test_same_seed_same_result(small_run, short_loop):
    again = tune(TuningSettings(**SMALL, seed=7), loop=short_loop)
    np.testing.assert_array_equal(again.centres, small_run.centres)
    other = tune(TuningSettings(**SMALL, seed=8), loop=short_loop)
    assert not np.array_equal(other.centres, small_run.centres)


def test_result_is_the_five_bests_together(small_run, short_loop):
    np.testing.assert_array_equal(small_run.ise, short_loop.costs(small_run.centres).ise[0])
    assert np.all(small_run.centres >= -500) and np.all(small_run.centres <= 500)


def test_cooperative_costs_five_simulations_per_evaluation(short_loop):
    res = tune(TuningSettings(**SMALL, mode="cooperative"), loop=short_loop)
    assert res.stats["closed_loop_simulations"] == 5 * (4 + 2 * 2 * 4)


def test_joint_mode_one_colony(short_loop):
    res = tune(TuningSettings(**SMALL, mode="joint"), loop=short_loop)
    assert res.stats["closed_loop_simulations"] == 4 + 2 * 2 * 4
    assert np.all(res.history[:, 0] == res.history[:, 4])


def test_fix_c4_keeps_ze_centre_at_zero(short_loop):
    res = tune(TuningSettings(**SMALL, fix_c4=True), loop=short_loop)
    assert np.all(res.centres[:, 3] == 0.0)


def test_resume_after_interruption_equals_uninterrupted(tmp_path, short_loop):
    settings = TuningSettings(n_food=4, cycles=4, periods=0.5, seed=11)
    full = tune(settings, loop=short_loop)
    ck = tmp_path / "checkpoint.json"

    def stop_after_two(state, best):
        if state.cycle == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        tune(settings, loop=short_loop, checkpoint=ck, progress=stop_after_two)
    assert json.loads(ck.read_text())["abc_state"]["cycle"] == 2
    saved = json.loads(ck.read_text())
    assert saved["objective"]["coop_cost"] == ["inf"] * 5  # lockstep: never set, +inf as "inf"
    resumed = tune(settings, loop=short_loop, checkpoint=ck, resume=True)
    np.testing.assert_array_equal(resumed.centres, full.centres)
    np.testing.assert_array_equal(resumed.history, full.history)
    np.testing.assert_array_equal(resumed.best_per_cycle, full.best_per_cycle)
    assert resumed.stats == full.stats


def test_edited_checkpoint_is_refused_and_null_for_inf_still_decodes(tmp_path, short_loop):
    """Any edit breaks the seal; a sealed state with null for +inf (as earlier versions
    wrote it) still decodes to the uninterrupted result."""
    from model.workbench.outputs import seal

    settings = TuningSettings(n_food=4, cycles=3, periods=0.5, seed=5)
    full = tune(settings, loop=short_loop)
    ck = tmp_path / "checkpoint.json"

    def stop_after_one(state, best):
        if state.cycle == 1:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        tune(settings, loop=short_loop, checkpoint=ck, progress=stop_after_one)
    edited = json.loads(ck.read_text().replace('"inf"', "null"))
    ck.write_text(json.dumps(edited))
    with pytest.raises(ValueError, match="does not match its digest"):
        tune(settings, loop=short_loop, checkpoint=ck, resume=True)
    ck.write_text(json.dumps(seal(edited)))
    resumed = tune(settings, loop=short_loop, checkpoint=ck, resume=True)
    np.testing.assert_array_equal(resumed.centres, full.centres)
    assert resumed.processes == 2


def test_resume_with_other_settings_is_refused(tmp_path, short_loop):
    ck = tmp_path / "checkpoint.json"
    tune(TuningSettings(**SMALL), loop=short_loop, checkpoint=ck)
    with pytest.raises(ValueError, match=r"^resume refused: seed is 99 here but 0 in the "
                                         r"checkpoint"):
        tune(TuningSettings(**{**SMALL, "seed": 99}), loop=short_loop, checkpoint=ck, resume=True)
    with pytest.raises(ValueError, match="no checkpoint"):
        tune(TuningSettings(**SMALL), loop=short_loop, checkpoint=tmp_path / "none.json",
             resume=True)


@pytest.mark.parametrize("kwargs,match", [
    (dict(mode="greedy"), "mode must be one of 'lockstep', 'cooperative', 'joint'"),
    (dict(bounds=(5, 1)), "bounds: empty range 5 .. 1 N"),
    (dict(bounds=(0, float("inf"))), "bounds high must be finite"),
    (dict(bounds=(10, 20), fix_c4=True), "contain 0"),
    (dict(update="parallel"), "update must be one of 'batch', 'sequential'"),
    (dict(n_food=1), r"n_food must be an integer in \[2, 10000\], got 1"),
    (dict(cycles=-1), r"cycles must be an integer in \[0, 10000\]"),
    (dict(cycles=10_001), r"cycles must be an integer in \[0, 10000\], got 10001"),
    (dict(limit=0), "limit must be positive"),
    (dict(periods=0.0), "periods must be positive"),
    (dict(objective="mean"), "objective must be one of 'normalised', 'raw'"),
])
def test_bad_settings(kwargs, match):
    with pytest.raises(ValueError, match=match):
        TuningSettings(**kwargs)


@pytest.mark.parametrize("mode,sims", [("lockstep", 4 + 2 * 2 * 4), ("cooperative", 3 * (4 + 2 * 2 * 4)),
                                       ("joint", 4 + 2 * 2 * 4)])
def test_symmetric_ties_left_and_right(short_loop, mode, sims):
    res = tune(TuningSettings(**SMALL, mode=mode, symmetric=True), loop=short_loop)
    np.testing.assert_array_equal(res.centres[0], res.centres[1])
    np.testing.assert_array_equal(res.centres[2], res.centres[3])
    assert not np.array_equal(res.centres[0], res.centres[2])
    assert res.stats["closed_loop_simulations"] == sims
    np.testing.assert_array_equal(res.history[:, 0], res.history[:, 1])
    assert res.history.shape == (3, 5)


def test_symmetric_roll_stays_small_with_symmetric_centres(short_loop):
    """Equal left/right centres: the only roll input left is the seat's lateral offset."""
    res = tune(TuningSettings(**SMALL, symmetric=True, seed=2), loop=short_loop)
    sym = short_loop.simulate(res.centres)
    asym = res.centres.copy()
    asym[1] *= 0.5  # break the symmetry on purpose
    assert (np.abs(sym.output("roll")).max()
            < np.abs(short_loop.simulate(asym).output("roll")).max())


TINY = dict(n_food=2, cycles=2, periods=0.5)


def test_wall_time_accumulates_over_processes(short_loop, tmp_path):
    ck = tmp_path / CHECKPOINT_NAME
    settings = TuningSettings(**TINY)

    def stop(state, best):
        if state.cycle == 1:
            time.sleep(0.3)
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        tune(settings, loop=short_loop, checkpoint=ck, progress=stop)
    elapsed = json.loads(ck.read_text())["elapsed"]
    resumed = tune(settings, loop=short_loop, checkpoint=ck, resume=True)
    assert resumed.processes == 2 and resumed.wall_time > elapsed > 0.0


def test_a_signal_between_checkpoint_and_progress_is_delivered_after_both():
    """The message about the last checkpoint must be true: Ctrl-C waits for the pair and is
    then raised by the usual handler (installed here: the test does not rely on the
    handler that the test process happens to have)."""
    from tuning.tune import _signals_deferred
    reached = []
    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        with pytest.raises(KeyboardInterrupt):
            with _signals_deferred():
                os.kill(os.getpid(), signal.SIGINT)
                time.sleep(0.05)
                reached.append("checkpoint")
                reached.append("progress")
    finally:
        signal.signal(signal.SIGINT, before)
    assert reached == ["checkpoint", "progress"]
