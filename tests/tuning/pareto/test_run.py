"""tuning.pareto: fronts of the real closed loops (short road), budget, bounds, resume, files."""

import itertools
import json

import numpy as np
import pytest

from model.controllers.abcf import TABLE3
from tuning.costs import TERM_NAMES, CompositeCost, TrainingSet
from tuning.pareto.run import (CHECKPOINT_NAME, ParetoSettings, candidates_of, decision_bounds,
                               default_tuning, run_pareto)
from tuning.pareto.files import load_pareto, write_pareto
from tuning.settings import expand_centres
from tuning.tune import make_loop

PERIODS = 0.5  # 1.5 s of the square road: quick, the same code as the default


def settings(controller="abcf", **kw):
    kw.setdefault("budget", 24)
    kw.setdefault("pop_size", 8)
    kw.setdefault("seed", 3)
    return ParetoSettings(controller=controller, tuning=default_tuning(controller, PERIODS),
                          **kw)


@pytest.fixture(scope="module")
def abcf_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("abcf")
    return out, run_pareto(settings(), out=out, workers=2)


def _non_dominated_pairwise(F):
    for a, b in itertools.permutations(F, 2):
        assert not (np.all(a <= b) and np.any(a < b)), (a, b)


def test_abcf_budget_bounds_front(abcf_run):
    out, res = abcf_run
    s = res.settings
    assert res.finished and res.counts["candidates"] == 24 and res.counts["simulations"] == 24
    assert res.counts["generations"] == 3
    lo, hi = decision_bounds(s.tuning)
    assert lo.shape == (9,) and np.all(res.X >= lo) and np.all(res.X <= hi)
    F = res.front_objectives
    assert len(F) >= 1 and np.all(np.isfinite(F))
    _non_dominated_pairwise(F)
    finite = res.values[np.all(np.isfinite(res.values[:, :2]), axis=1)][:, :2]
    for f in finite:  # every evaluated point is weakly dominated by a front point
        assert np.any(np.all(F <= f, axis=1))
    assert (out / CHECKPOINT_NAME).exists()


def test_front_terms_equal_an_independent_evaluation(abcf_run):
    """The stored terms of a front point and of Table 3 equal a fresh CompositeCost's."""
    _, res = abcf_run
    tuning = res.settings.tuning
    loop = make_loop(tuning, None, 1)
    cc = CompositeCost(loop, training=TrainingSet(), workers=1)
    x = res.front_X[0]
    centres = expand_centres(tuning, x[None])[0]
    np.testing.assert_array_equal(centres[0], centres[1])  # left/right symmetric
    np.testing.assert_array_equal(centres[:, 6], -centres[:, 0])  # antisymmetric
    batch = cc.terms([centres, np.asarray(TABLE3, float)])
    # the vehicle-level term: the mean over the five controllers of each normalised term
    direct = batch.terms[:, 0].mean(axis=-1)
    np.testing.assert_array_equal(direct[0], res.front_values[0])
    np.testing.assert_array_equal(direct[1], res.paper)


def test_resume_after_generation_k_is_bit_identical(abcf_run, tmp_path):
    _, full = abcf_run
    stopped = run_pareto(settings(), out=tmp_path, workers=2,
                         callback=lambda p: p.generation == 1)
    assert not stopped.finished and stopped.counts["candidates"] == 8
    resumed = run_pareto(settings(), out=tmp_path, workers=2, resume=True)
    assert resumed.finished and resumed.counts["replayed_generations"] == 1
    assert resumed.counts["processes"] == 2
    np.testing.assert_array_equal(resumed.X, full.X)
    np.testing.assert_array_equal(resumed.values, full.values)
    np.testing.assert_array_equal(resumed.front, full.front)
    np.testing.assert_array_equal(resumed.paper, full.paper)


def test_resume_with_other_settings_is_refused_naming_the_setting(abcf_run):
    out, _ = abcf_run
    with pytest.raises(ValueError, match=r"^resume refused: .*seed is 4 here but 3"):
        run_pareto(settings(seed=4), out=out, resume=True)
    with pytest.raises(ValueError, match=r"^resume refused: .*objectives"):
        run_pareto(settings(objectives=("ise", "travel")), out=out, resume=True)


def test_files_hold_every_term_and_read_back(abcf_run, tmp_path):
    _, res = abcf_run
    json_path, csv_path = write_pareto(tmp_path, res, "test")
    doc = json.loads(json_path.read_text())
    assert doc["schema_version"] == 1 and doc["seed"] == 3 and doc["budget"] == 24
    assert doc["counts"]["candidates"] == 24 and len(doc["front"]) == len(res.front)
    p = doc["front"][0]
    assert set(p["terms"]) == set(TERM_NAMES) and list(p["objectives"]) == ["ise", "seat_wk"]
    np.testing.assert_array_equal(np.array(p["centres"]),
                                  candidates_of(res.settings.tuning, res.front_X[0])[0])
    assert doc["passive"] == {n: 1.0 for n in TERM_NAMES}
    back = load_pareto(tmp_path)
    np.testing.assert_array_equal(back.front, res.front_values)
    np.testing.assert_array_equal(back.paper, res.paper)
    header = csv_path.read_text().splitlines()[0].split(",")
    assert header[:3] == ["front_c1", "front_c2", "front_c3"]
    assert "centre_5_7" in header and all(n in header for n in TERM_NAMES)


def test_lqr_front_and_a_two_road_training_set(tmp_path):
    s = settings("lqr", budget=32, training=TrainingSet(("square", "bump")), seed=1)
    assert s.candidates == 16
    res = run_pareto(s, workers=2, paper=False)
    assert res.counts["simulations"] == 32 and res.counts["candidates"] == 16
    assert res.counts["simulations_run"] == 32 - 2 * res.counts["unstable"]
    lo, hi = decision_bounds(s.tuning)
    assert np.all(res.X >= lo) and np.all(res.X <= hi) and res.paper is None
    _non_dominated_pairwise(res.front_objectives)
    write_pareto(tmp_path, res)
    doc = json.loads((tmp_path / "pareto.json").read_text())
    w = doc["front"][0]["weights"]
    assert w["heave"] == pytest.approx(10 ** res.front_X[0][0], rel=1e-15)


@pytest.mark.parametrize("kw,match", [
    (dict(objectives=("ise",)), "at least two objectives"),
    (dict(objectives=("ise", "comfort")), "objective"),
    (dict(objectives=("ise", "ise")), "once"),
    (dict(budget=7), "less than one generation"),
    (dict(budget=25, training=TrainingSet(("square", "bump"))), "multiple of 2"),
])
def test_bad_settings(kw, match):
    with pytest.raises(ValueError, match=match):
        settings(**kw)
