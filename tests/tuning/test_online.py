"""The online training (eq. 19): active rules, one continuing simulation, resume, CLI."""

import json

import numpy as np
import pytest

from model.controllers.abcf import TABLE3
from fuzzy.reference import rule_strengths
from model.workbench.figures import overflowing_text
from model.roads.profiles import training_road
from tuning.fingerprint import run_fingerprint
from tuning.online import OnlineObjective, active_centres, eq19, tune_online
from tuning.settings import TuningSettings

SMALL = dict(n_food=3, cycles=2, periods=0.5, symmetric=True, structure="antisymmetric")
GAINS = np.tile([[50.0], [5.0]], (1, 5))


def test_active_centres_match_the_reference_rule_strengths():
    rng = np.random.default_rng(3)
    e = rng.uniform(-0.03, 0.03, (40, 5))   # beyond the universe's ends too (saturation)
    de = rng.uniform(-0.3, 0.3, (40, 5))
    got = active_centres(e, de, GAINS)
    want = np.zeros((5, 7), bool)
    for i in range(5):
        for n in range(40):
            for strength, out in rule_strengths(e[n, i], de[n, i], GAINS[:, i], "prod"):
                if strength > 0:
                    want[i, out] = True
    np.testing.assert_array_equal(got, want)


def test_at_rest_only_the_ze_rule_fires():
    act = active_centres(np.zeros((3, 5)), np.zeros((3, 5)), GAINS)
    assert act.sum() == 5 and np.all(act[:, 3])


def test_eq19_moves_exactly_the_active_centres():
    # controller 1 sees e in PS only (p = 0.5 .. on ZE/PS) and de = 0: rules (ZE, ZE) -> ZE and
    # (PS, ZE) -> PS; controller 2 sees e = -1/150 m (p = -1: NS only) and de = 0: (NS, ZE) -> NS
    e = np.zeros((2, 5))
    e[:, 0] = [0.5 / 150, 0.5 / 150]
    e[:, 1] = [-1 / 150, -1 / 150]
    act = active_centres(e, np.zeros((2, 5)), GAINS)
    expected = np.zeros((5, 7), bool)
    expected[0, [3, 4]] = True
    expected[1, 2] = True
    expected[2:, 3] = True
    np.testing.assert_array_equal(act, expected)
    rng = np.random.default_rng(0)
    c, target = rng.uniform(-300, 300, (2, 5, 7))
    new, p = eq19(c, target, act)
    np.testing.assert_array_equal(new[~act], c[~act])          # bit for bit
    np.testing.assert_array_equal(p[~act], 0.0)
    np.testing.assert_array_equal(new[act], c[act] + (target[act] - c[act]))
    np.testing.assert_allclose(new[act], target[act], rtol=0, atol=1e-12)


def test_first_period_moves_only_ze_then_the_rules_that_fired(short_loop):
    obj = OnlineObjective(short_loop, TuningSettings(**SMALL))
    obj.period(TABLE3)   # before period 1 the vehicle is at rest: only ZE -> c4 moves
    want = np.zeros((5, 7))
    want[:, 3] = TABLE3[:, 3]
    np.testing.assert_array_equal(obj.c, want)
    before, active = obj.c.copy(), obj.active.copy()
    assert 5 < active.sum() < 35 or active.all()
    target = np.full((5, 7), 123.0)
    obj.period(target)
    np.testing.assert_array_equal(obj.c[~active], before[~active])
    np.testing.assert_array_equal(obj.c[active], before[active] + (123.0 - before[active]))
    assert obj.k == 2 and obj.counts["simulations"] == 2


def test_periods_continue_one_simulation(short_loop):
    """Two periods with fixed centres, period by period, = one run over two periods."""
    obj = OnlineObjective(short_loop, TuningSettings(**SMALL))
    obj.active[:] = True  # apply the centres everywhere from the start
    for _ in range(2):
        obj.period(TABLE3)
    whole = short_loop.simulate(TABLE3, road=training_road(2.0))
    np.testing.assert_allclose(obj.x, whole.states[-1], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(obj.last[-1][1][:, 0], whole.output("z_s1")[3000:6000:5],
                               rtol=0, atol=1e-12)


@pytest.fixture(scope="module")
def online_run(short_loop):
    return tune_online(TuningSettings(**SMALL, seed=4), loop=short_loop)


def test_budget_is_counted_in_training_periods(online_run):
    result, record = online_run
    assert result.stats["closed_loop_simulations"] == 3 + 2 * 2 * 3 == record.periods
    assert record.period_cost.shape == (15, 5)
    assert [k for k, _ in record.first] == list(range(7))
    assert [k for k, _ in record.last] == list(range(8, 15))
    assert record.active_count[0] == 5  # at rest: the ZE centre of each controller


def test_same_seed_same_online_result(online_run, short_loop):
    again, rec = tune_online(TuningSettings(**SMALL, seed=4), loop=short_loop)
    np.testing.assert_array_equal(again.centres, online_run[0].centres)
    np.testing.assert_array_equal(rec.period_cost, online_run[1].period_cost)
    other, _ = tune_online(TuningSettings(**SMALL, seed=5), loop=short_loop)
    assert not np.array_equal(other.centres, online_run[0].centres)


def test_resume_is_bit_identical(tmp_path, short_loop):
    settings = TuningSettings(**{**SMALL, "cycles": 3}, seed=2)
    full, full_rec = tune_online(settings, loop=short_loop)
    ck = tmp_path / "checkpoint.json"

    def stop(state, best):
        if state.cycle == 2:
            raise KeyboardInterrupt

    fp = run_fingerprint(settings, short_loop, training="online")
    with pytest.raises(KeyboardInterrupt):
        tune_online(settings, loop=short_loop, checkpoint=ck, progress=stop, fingerprint=fp)
    assert json.loads(ck.read_text())["run"]["settings"]["training"] == "online"
    resumed, rec = tune_online(settings, loop=short_loop, checkpoint=ck, resume=True,
                               fingerprint=fp)
    np.testing.assert_array_equal(resumed.centres, full.centres)
    np.testing.assert_array_equal(resumed.history, full.history)
    np.testing.assert_array_equal(rec.period_cost, full_rec.period_cost)
    for a, b in zip(rec.last, full_rec.last):
        assert a[0] == b[0]
        np.testing.assert_array_equal(a[1], b[1])
    assert resumed.stats == full.stats and resumed.processes == 2


def test_offline_fingerprint_unchanged_and_modes_refuse_each_other(tmp_path, short_loop):
    s = TuningSettings(**SMALL)
    off = run_fingerprint(s, short_loop)
    assert "training" not in off["settings"]
    assert run_fingerprint(s, short_loop, training="online")["settings"]["training"] == "online"


def test_cli_end_to_end(tmp_path):
    from tuning.abc import main
    from tuning.job import run_job
    from tuning.report import report_pages
    out = tmp_path / "run"
    argv = ["--training", "online", "--food-sources", "2", "--cycles", "2", "--horizon", "1.5",
            "--out", str(out), "--quiet", "--no-pdf"]
    assert main(argv) == 0
    data = json.loads((out / "abc_result.json").read_text())
    assert data["settings"]["training"] == "online"
    on = data["online"]
    assert on["periods"] == data["stats"]["closed_loop_simulations"] == 2 + 2 * 2 * 2
    assert len(on["first"]) == len(on["last"]) == 7 and len(on["first"][0]) == 6
    assert len(on["passive_first"][0][0]) == len(on["t"]) == 600
    with pytest.raises(ValueError, match="refused: training is 'offline' here but 'online'"):
        main(argv[2:] + ["--resume"])
    # the report's pages: six Figs 5-10 analogues, nothing overflowing
    job = run_job(TuningSettings(n_food=2, cycles=1, periods=0.5), training="online")
    pages = report_pages(job)
    titles = [p._suptitle.get_text() for p in pages if p._suptitle is not None]
    assert sum("analogue" in t and "online training" in t for t in titles) == 6
    for p in pages:
        assert overflowing_text(p) == []
    legend = pages[3].axes[0].get_legend()
    assert len(legend.get_texts()) == 3   # ABCF, passive, road: no trace hidden


def test_cli_refuses_seeds_and_lqr_online(tmp_path):
    from tuning.abc import main
    for extra, words in ((["--seeds", "0-1"], "--training online: run one --seed at a time"),
                         (["--controller", "lqr"], "controller 'lqr' is trained offline only")):
        with pytest.raises(ValueError, match=words):
            main(["--training", "online", "--out", str(tmp_path / "x"), "--quiet"] + extra)
    assert not (tmp_path / "x").exists()


def test_online_training_with_another_optimiser_is_refused(tmp_path, capsys):
    """The online mode is the bee colony's (eq. 19); --optimiser pso must not be ignored."""
    from model.workbench.cli import run_main
    from tuning.abc import main as abc_main
    assert run_main(abc_main, ["--training", "online", "--optimiser", "pso",
                               "--out", str(tmp_path / "o")]) == 2
    assert "works offline only" in capsys.readouterr().err
    assert not (tmp_path / "o" / "abc_result.json").exists()
