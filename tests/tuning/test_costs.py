"""tuning.costs: composite cost terms, training sets and their use in tuning.abc."""

from __future__ import annotations

import json

import numpy as np
import pytest

from model.evaluation.metrics import ride_metrics
from model.controllers.abcf import TABLE3
from model.evaluation.cases import bump_case
from model.evaluation.comfort import weighted_rms
from model.feedback import CONTROLLED_POINTS
from model.parameters import UNCERTAINTY_RANGE, Parameters
from tuning.fingerprint import run_fingerprint
from tuning.costs import TERM_NAMES, CompositeCost, CostWeights, TrainingSet, cost_help, term_values
from tuning.lqr_loop import LQRTrainingLoop
from tuning.settings import TuningSettings
from tuning.tune import final_costs, tune
from tests.cli import run_in_process

ROW = {n: k for k, n in enumerate(TERM_NAMES)}


@pytest.fixture(scope="module")
def bump_run(short_loop):
    """A stored run: Table 3 centres over the comparison bump, with its parameters."""
    case = bump_case(duration=1.5)
    p = Parameters()
    return short_loop.simulate(np.asarray(TABLE3, float), road=case.road, parameters=p), p


def test_each_term_equals_its_metric(bump_run):
    res, p = bump_run
    v = term_values(res, p)
    m = ride_metrics(res, p)
    for i, point in enumerate(CONTROLLED_POINTS):
        assert v[ROW["ise"], i] == m["displacement"][point]["ise_m2s"]
        assert v[ROW["travel"], i] == m["suspension_travel"][f"defl{i + 1}"]["rms_m"]
        assert v[ROW["force"], i] == pytest.approx(
            m["actuator"][f"F{i + 1}"]["rms_N"] / m["reference"]["max_force_N"], rel=1e-15)
    assert np.all(v[ROW["seat_wk"]] == m["acceleration"]["seat"]["wk_rms_m_s2"])
    assert np.all(v[ROW["body_wk"]] == m["acceleration"]["body"]["wk_rms_m_s2"])
    tyre = [m["tyre_load"][f"tyre_load{i}"]["rms_ratio"] for i in range(1, 5)]
    assert list(v[ROW["tyre"], :4]) == tyre and v[ROW["tyre"], 4] == pytest.approx(np.mean(tyre))


def test_terms_against_their_definitions_on_the_raw_outputs(bump_run):
    res, p = bump_run
    v = term_values(res, p)
    h = res.dt
    for i, point in enumerate(CONTROLLED_POINTS):
        assert v[ROW["ise"], i] == pytest.approx(h * np.sum(res.output(point) ** 2), rel=1e-12)
        d = res.output(f"defl{i + 1}")
        assert v[ROW["travel"], i] == pytest.approx(np.sqrt(np.mean(d ** 2)), rel=1e-12)
        f = res.output(f"F{i + 1}")
        assert v[ROW["force"], i] == pytest.approx(
            np.sqrt(np.mean(f ** 2)) / (p.hydraulics.A_p * p.hydraulics.P_s), rel=1e-12)
    static = p.vehicle.static_tyre_loads
    for i in range(4):
        r = res.output(f"tyre_load{i + 1}") / static[i]
        assert v[ROW["tyre"], i] == pytest.approx(np.sqrt(np.mean(r ** 2)), rel=1e-12)
    assert v[ROW["seat_wk"], 0] == pytest.approx(weighted_rms(res.output("acc_seat"), h, "Wk"))
    assert 0 < v[ROW["seat_wk"], 0] < np.sqrt(np.mean(res.output("acc_seat") ** 2)) * 1.5


def test_ise_term_equals_the_batch_kernels_normalised_ise(short_loop):
    """Two independent paths: trajectories + ride_metrics vs the compiled cost integrator."""
    c = np.asarray(TABLE3, float)
    cost, batch = CompositeCost(short_loop, workers=2).costs([c, 0.5 * c])
    ref = short_loop.costs(np.array([c, 0.5 * c])).ise / short_loop.passive_ise()
    np.testing.assert_allclose(cost, ref, rtol=1e-12)
    assert batch.simulations == 2 and not batch.rejected.any()


def test_lqr_candidates_score_the_same_way(monkeypatch):
    from model.roads.profiles import training_road
    loop = LQRTrainingLoop(road=training_road(0.5))
    x = np.array([-2, -2, -2, -2, 0, 0, -1.3, -2, 3.0])
    cc = CompositeCost(loop)
    cost, batch = cc.costs([x])
    ref = loop.costs(x[None]).batch.ise / loop.passive_ise()
    np.testing.assert_allclose(cost, ref, rtol=1e-12)
    # a design with no stabilising gain (loop.theta is None) is rejected unsimulated
    monkeypatch.setattr(loop, "theta", lambda c: None if c[0] > 0 else loop.design(c).K.ravel())
    c2, b2 = cc.costs([x, np.abs(x)])
    np.testing.assert_array_equal(c2[0], cost[0])
    assert np.all(np.isinf(c2[1])) and b2.unstable.tolist() == [False, True]
    assert b2.simulations == 1 and b2.rejected.tolist() == [[False], [True]]


def test_passive_references_and_force(passive_sim):
    """A passive car scored against itself gives 1 for every passive-normalised term."""
    p = Parameters()
    case = bump_case(duration=1.0)
    res = passive_sim.run(case.road, p)
    v = term_values(res, p)
    assert np.all(v[ROW["force"]] == 0) and np.all(v[[ROW[n] for n in TERM_NAMES
                                                       if n != "force"]] > 0)


def test_composite_cost_is_the_weighted_sum_and_the_set_aggregates(short_loop):
    c = np.asarray(TABLE3, float)
    w = CostWeights.parse("ise=1,seat_wk=0.5,travel=0.2")
    tr = TrainingSet(("square", "bump"), robust=2, robust_stat="max", robust_seed=3)
    cc = CompositeCost(short_loop, w, tr)
    cost, batch = cc.costs([c])
    assert batch.terms.shape == (1, 6, len(TERM_NAMES), 5) and batch.simulations == 6
    per = (batch.terms[0, :, ROW["ise"]] + 0.5 * batch.terms[0, :, ROW["seat_wk"]]
           + 0.2 * batch.terms[0, :, ROW["travel"]])  # (6, 5)
    expect = 0.5 * (per[0:3].max(axis=0) + per[3:6].max(axis=0))
    np.testing.assert_allclose(cost[0], expect, rtol=1e-14)
    mean = CompositeCost(short_loop, w, TrainingSet(("square", "bump"), 2, "mean", 3))
    assert np.all(mean.costs([c])[0] <= cost + 1e-15)
    obj = cc.objectives(batch, ["ise", "seat_wk"])
    assert obj.shape == (1, 2)
    assert obj[0, 1] == pytest.approx(0.5 * (batch.terms[0, 0:3, ROW["seat_wk"], 0].max()
                                             + batch.terms[0, 3:6, ROW["seat_wk"], 0].max()))


def test_cost_weights_parse_and_refuse():
    w = CostWeights.parse(" ise=1, seat_wk=0.5,tyre=1")
    assert w.text == "ise=1,seat_wk=0.5,tyre=1"
    assert w.vector[ROW["seat_wk"]] == 0.5 and w.vector[ROW["force"]] == 0
    assert CostWeights() == CostWeights.parse("ise=1") and w != CostWeights()
    for bad, msg in [("ise=1,nope=2", "cost term must be one of"), ("ise=-1", ">= 0"),
                     ("ise=nan", "finite"), ("ise=0", "positive weight"), ("ise=1,ise=2", "once"),
                     ("ise=x", "a number"), ("ise=1,,", "empty term"),
                     ("ise", "'ise' has no weight"), ("ise=1,tyre=", "'tyre' has no weight")]:
        with pytest.raises(ValueError, match=msg):
            CostWeights.parse(bad)
    assert all(n in cost_help() for n in TERM_NAMES)


def test_training_set_roads_and_seeded_draws():
    tr = TrainingSet.parse("square,iso-c,bump", robust=4, robust_seed=7)
    assert tr.roads == ("square", "iso_c", "bump") and tr.size == 15 and tr != TrainingSet()
    f = tr.factors()
    assert f.shape == (4, 3) and np.all((f >= UNCERTAINTY_RANGE[0]) & (f <= UNCERTAINTY_RANGE[1]))
    np.testing.assert_array_equal(f, TrainingSet.parse("square", 4, robust_seed=7).factors())
    assert not np.array_equal(f, TrainingSet.parse("square", 4, robust_seed=8).factors())
    base = Parameters().with_overrides({"spring_factor": 1.1})
    sets = tr.parameter_sets(base)
    assert sets[0] is base and len(sets) == 5
    assert sets[1].uncertainty.spring_factor == pytest.approx(1.1 * f[0, 0])
    assert sets[2].uncertainty.actuator_factor == pytest.approx(f[1, 2])
    for bad, kw, msg in [("square,nope", {}, "training road must be one of"),
                         ("square,square", {}, "once"), ("square", {"robust": -1}, "robust"),
                         ("square", {"robust_stat": "median"}, "robust_stat")]:
        with pytest.raises(ValueError, match=msg):
            TrainingSet.parse(bad, **kw)


def test_a_composite_run_counts_its_simulations_and_is_fingerprinted(short_loop):
    base = dict(n_food=3, cycles=1, periods=0.5, structure="antisymmetric", symmetric=True)
    s = TuningSettings(**base, cost=CostWeights.parse("ise=1,seat_wk=0.5"),
                       training=TrainingSet(("square", "bump")))
    r = tune(s, loop=short_loop)
    n_candidates = r.stats["abc_evaluations"]
    assert r.stats["closed_loop_simulations"] == 2 * n_candidates
    assert set(r.stats["final_cost_terms"]) == set(TERM_NAMES)
    assert len(r.stats["table3_composite_cost"]) == 5
    per = np.array(r.stats["final_composite_cost"])  # final_costs: the mean of each group
    np.testing.assert_allclose(final_costs(r), [per[:2].mean()] * 2 + [per[2:4].mean()] * 2
                               + [per[4]], rtol=1e-14)
    assert np.all(np.isfinite(r.stats["final_composite_cost"]))
    again = tune(s, loop=short_loop)
    np.testing.assert_array_equal(r.centres, again.centres)
    paper = TuningSettings(**base)
    assert "cost" not in paper.to_dict() and "training_set" not in paper.to_dict()
    assert s.to_dict()["cost"] == "ise=1,seat_wk=0.5"
    assert s.to_dict()["training_set"]["roads"] == ["square", "bump"]
    assert run_fingerprint(s, short_loop) != run_fingerprint(paper, short_loop)
    with pytest.raises(ValueError, match="objective 'normalised'"):
        TuningSettings(objective="raw", training=TrainingSet(("bump",)))


@pytest.fixture
def cli(capsys):
    """``cli(*args)``: ``python -m tuning.abc ARGS --quiet`` in this process."""
    from tuning.abc import main
    return lambda *args: run_in_process(main, [*args, "--quiet"], capsys)


@pytest.mark.parametrize("args,message", [
    (["--cost", "ise=1,comfort=2"], "--cost: cost term must be one of"),
    (["--cost", "ise"], "--cost: cost term 'ise' has no weight; write it with one, e.g. ise=1"),
    (["--roads", "square,moon"], "--roads/--robust: training road must be one of"),
    (["--robust", "-2"], "--roads/--robust: robust must be an integer"),
    (["--cost", "ise=1,tyre=1", "--objective", "raw"], "needs objective 'normalised'"),
    (["--roads", "bump", "--training", "online"], "work offline only"),
])
def test_bad_cost_options_are_one_clear_line(cli, args, message, tmp_path):
    res = cli(*args, "--out", str(tmp_path / "x"))
    assert res.returncode == 2, res.stderr
    assert message in res.stderr and "Traceback" not in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1


def test_cli_writes_the_composite_cost_into_the_result(cli, tmp_path):
    out = tmp_path / "c"
    res = cli("--cost", "ise=1,tyre=0.5", "--roads", "square,bump", "--food-sources", "2",
               "--cycles", "0", "--horizon", "1.5", "--out", str(out), "--no-pdf")
    assert res.returncode == 0, res.stderr
    data = json.loads((out / "abc_result.json").read_text())
    assert data["settings"]["cost"] == "ise=1,tyre=0.5"
    assert data["settings"]["training_set"]["roads"] == ["square", "bump"]
    assert data["stats"]["closed_loop_simulations"] == 4
    assert "Composite cost ise=1,tyre=0.5 on square, bump" in res.stdout
