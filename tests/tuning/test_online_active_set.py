"""The two readings of eq. (19)'s active set ``kT - T``: the previous training period
(``active_set="period"``, the default) or its last sample (``"sample"``)."""

import json

import numpy as np
import pytest

from model.controllers.abcf import TABLE3
from tuning.checkpoint import CheckpointRefused
from tuning.fingerprint import run_fingerprint
from tuning.online import (OnlineObjective, active_centres, active_count_stats, active_samples,
                           tune_online)
from tuning.settings import ACTIVE_SETS, TuningSettings, check_training

SMALL = dict(n_food=3, cycles=2, periods=0.5, symmetric=True, structure="antisymmetric")


def test_the_setting_is_accepted_and_refused_as_the_others():
    assert ACTIVE_SETS == ("period", "sample")
    assert TuningSettings().active_set == TuningSettings.main_job().active_set == "period"
    assert TuningSettings.main_job(active_set="sample").active_set == "sample"
    with pytest.raises(ValueError, match="active_set must be one of 'period', 'sample', "
                                         "got 'last'"):
        TuningSettings(active_set="last")
    with pytest.raises(ValueError, match="the LQR has none, got active_set 'sample'"):
        TuningSettings(controller="lqr", mode="joint", active_set="sample")
    # the default is not recorded (the fingerprints and pins of earlier runs stay valid)
    assert "active_set" not in TuningSettings.main_job().to_dict()
    assert TuningSettings(active_set="sample").to_dict()["active_set"] == "sample"
    check_training(TuningSettings(active_set="sample"), "online")
    with pytest.raises(ValueError, match="active_set 'sample' is a setting of the online "
                                         "training"):
        check_training(TuningSettings(active_set="sample"), "offline")


def test_offline_runs_refuse_the_sample_reading_before_compiling():
    from tuning.pareto.run import ParetoSettings
    from tuning.tune import tune
    with pytest.raises(ValueError, match="setting of the online training"):
        tune(TuningSettings(active_set="sample"))
    with pytest.raises(ValueError, match="setting of the online training"):
        ParetoSettings(tuning=TuningSettings.main_job(active_set="sample"))


def test_cli_flag(tmp_path, capsys):
    from tuning.abc import build_parser, main, settings_from_args
    parser = build_parser()
    assert settings_from_args(parser.parse_args([])).active_set == "period"
    args = parser.parse_args(["--training", "online", "--active-set", "sample"])
    assert settings_from_args(args) == TuningSettings.main_job(active_set="sample")
    with pytest.raises(SystemExit):
        parser.parse_args(["--active-set", "last"])
    assert "invalid choice: 'last'" in capsys.readouterr().err
    with pytest.raises(ValueError, match="setting of the online training"):
        main(["--active-set", "sample", "--out", str(tmp_path / "x"), "--quiet"])
    assert not (tmp_path / "x").exists()


def test_active_samples():
    assert active_samples(3000, "period") == slice(0, 3000)
    assert active_samples(3000, "sample") == slice(2999, 3000)
    assert np.arange(5)[active_samples(5, "sample")].tolist() == [4]
    with pytest.raises(ValueError, match="got 'x'"):
        active_samples(5, "x")
    with pytest.raises(ValueError, match="at least one sample"):
        active_samples(0, "sample")


def test_active_count_stats():
    st = active_count_stats(np.array([5, 12, 7]), "sample")
    assert st == {"active_set": "sample", "updates": 3, "mean": 8.0, "min": 5, "max": 12}
    assert active_count_stats(np.array([], int), "period")["mean"] is None


def test_the_last_sample_fires_a_subset_of_the_period(short_loop):
    """From rest both readings move the same ZE centres, so period 1 is the same run; the
    rules of its last sample are some of those of all its samples, and far fewer."""
    period = OnlineObjective(short_loop, TuningSettings(**SMALL))
    sample = OnlineObjective(short_loop, TuningSettings(**SMALL, active_set="sample"))
    np.testing.assert_array_equal(period.period(TABLE3), sample.period(TABLE3))
    np.testing.assert_array_equal(period.x, sample.x)
    assert not np.any(sample.active & ~period.active)
    assert 5 <= sample.active.sum() < period.active.sum() <= 35
    # the active set is the last sample's: the controller's inputs e = -z, de = -dz/dt there
    res = short_loop.simulate(np.where(np.arange(7) == 3, TABLE3, 0.0),
                              road=period.period_road)
    z = res.outputs[sample.n - 1:sample.n][:, sample._z]
    v = res.outputs[sample.n - 1:sample.n][:, sample._v]
    np.testing.assert_array_equal(sample.active,
                                  active_centres(-z, -v, short_loop.settings.gains()))


@pytest.fixture(scope="module")
def runs(short_loop):
    return {a: tune_online(TuningSettings(**SMALL, seed=4, active_set=a), loop=short_loop)
            for a in ACTIVE_SETS}


def test_the_counts_are_recorded_and_smaller_with_the_sample_reading(runs):
    means = {}
    for a, (result, record) in runs.items():
        st = result.stats["active_centres"]
        assert st == active_count_stats(record.active_count, a)
        assert st["updates"] == record.periods == result.stats["training_periods"] == 15
        assert record.active_count[0] == st["min"] == 5   # from rest: ZE only, both readings
        assert np.all((record.active_count >= 5) & (record.active_count <= 35))
        means[a] = st["mean"]
    assert means["sample"] < means["period"]
    assert means["period"] > 30  # nearly every centre fires over a period of this road
    assert not np.array_equal(runs["sample"][0].centres, runs["period"][0].centres)


def test_same_seed_same_result_with_the_sample_reading(runs, short_loop):
    again, rec = tune_online(TuningSettings(**SMALL, seed=4, active_set="sample"),
                             loop=short_loop)
    result, record = runs["sample"]
    np.testing.assert_array_equal(again.centres, result.centres)
    np.testing.assert_array_equal(rec.period_cost, record.period_cost)
    np.testing.assert_array_equal(rec.active_count, record.active_count)


def test_resume_with_the_sample_reading_is_bit_identical_and_the_other_refused(tmp_path,
                                                                             short_loop):
    settings = TuningSettings(**{**SMALL, "cycles": 3}, seed=2, active_set="sample")
    full, full_rec = tune_online(settings, loop=short_loop)
    ck = tmp_path / "checkpoint.json"

    def stop(state, best):
        if state.cycle == 2:
            raise KeyboardInterrupt

    fp = run_fingerprint(settings, short_loop, training="online")
    with pytest.raises(KeyboardInterrupt):
        tune_online(settings, loop=short_loop, checkpoint=ck, progress=stop, fingerprint=fp)
    assert json.loads(ck.read_text())["run"]["settings"]["active_set"] == "sample"
    other = TuningSettings(**{**SMALL, "cycles": 3}, seed=2)
    with pytest.raises(CheckpointRefused, match="active_set"):
        tune_online(other, loop=short_loop, checkpoint=ck, resume=True,
                    fingerprint=run_fingerprint(other, short_loop, training="online"))
    resumed, rec = tune_online(settings, loop=short_loop, checkpoint=ck, resume=True,
                               fingerprint=fp)
    np.testing.assert_array_equal(resumed.centres, full.centres)
    np.testing.assert_array_equal(rec.period_cost, full_rec.period_cost)
    np.testing.assert_array_equal(rec.active_count, full_rec.active_count)
    assert resumed.stats == full.stats
