"""tuning.pareto.search: NSGA-II at an exact budget, non-dominated fronts, bit-identical resume."""

import itertools

import numpy as np
import pytest

from tuning.optimisers.lockstep import PENALTY
from tuning.pareto.search import Archive, minimize_nsga2, non_dominated

D = 4
LO, HI = np.array([0.0, -1.0, -1.0, 0.0]), np.array([1.0, 1.0, 2.0, 3.0])


class ZDT:
    """A ZDT1-like problem on the box (3 values: f1, f2, f1 + f2) that records what it is
    given and rejects (inf) candidates with x[3] > 2.7."""

    def __init__(self, reject=True):
        self.rows, self.reject = [], reject

    def __call__(self, X):
        self.rows.extend(np.array(X))
        f1 = X[:, 0]
        g = 1.0 + 9.0 * ((X[:, 1:] - LO[1:]) / (HI[1:] - LO[1:])).mean(axis=1)
        f2 = g * (1.0 - np.sqrt(f1 / g))
        V = np.column_stack([f1, f2, f1 + f2])
        if self.reject:
            V[X[:, 3] > 2.7] = np.inf
        return V


def _brute_front(F):
    """Independent reference: indices of non-dominated finite rows, duplicates kept once."""
    keep = []
    for i, f in enumerate(F):
        if not np.all(np.isfinite(f)):
            continue
        if any(np.all(g <= f) and np.any(g < f) for g in F if np.all(np.isfinite(g))):
            continue
        if any(np.array_equal(F[j], f) for j in keep):
            continue
        keep.append(i)
    return sorted(keep)


def test_non_dominated_matches_brute_force_with_ties_and_inf():
    rng = np.random.default_rng(1)
    F = rng.integers(0, 5, (60, 2)).astype(float)  # many ties and duplicates
    F[::7] = np.inf
    got = non_dominated(F)
    assert sorted(got.tolist()) == _brute_front(F)
    assert np.all(np.diff(F[got, 0]) >= 0)  # by increasing first objective
    F3 = rng.random((80, 3))
    assert sorted(non_dominated(F3).tolist()) == _brute_front(F3)


@pytest.mark.parametrize("budget,pop", [(8, 8), (37, 8), (203, 20)])
def test_budget_spent_exactly_and_bounds_respected(budget, pop):
    f = ZDT()
    res = minimize_nsga2(f, LO, HI, [0, 1], budget=budget, pop_size=pop, seed=2)
    assert res.finished and res.archive.size == budget and len(f.rows) == budget
    rows = np.array(f.rows)
    assert np.all(rows >= LO) and np.all(rows <= HI)
    np.testing.assert_array_equal(res.archive.all_X(D), rows)
    sizes = [len(x) for x in res.archive.X]
    assert sizes[:-1] == [pop] * (len(sizes) - 1) and 0 < sizes[-1] <= pop


def test_front_is_non_dominated_and_complete():
    res = minimize_nsga2(ZDT(), LO, HI, [0, 1], budget=300, pop_size=20, seed=0)
    F = res.archive.all_values(3)[:, :2]
    front = F[res.front]
    assert np.all(np.isfinite(front)) and len(front) > 3
    for a, b in itertools.permutations(front, 2):  # pairwise: no point dominates another
        assert not (np.all(a <= b) and np.any(a < b))
    for f in F[np.all(np.isfinite(F), axis=1)]:  # every finite point is covered by the front
        assert np.any(np.all(front <= f, axis=1))
    assert sorted(res.front.tolist()) == _brute_front(F)


def test_rejected_candidates_never_enter_the_front():
    f = ZDT()
    res = minimize_nsga2(f, LO, HI, [0, 1], budget=120, pop_size=12, seed=4)
    V = res.archive.all_values(3)
    assert np.any(~np.isfinite(V[:, 0]))  # some were rejected
    assert np.all(np.isfinite(V[res.front]))
    assert PENALTY > 1e3


def test_same_seed_same_run_other_seed_differs_and_global_rng_untouched():
    np.random.seed(123)
    before = np.random.get_state()[1].copy()
    a = minimize_nsga2(ZDT(), LO, HI, [0, 1], budget=100, pop_size=10, seed=7)
    np.testing.assert_array_equal(np.random.get_state()[1], before)
    b = minimize_nsga2(ZDT(), LO, HI, [0, 1], budget=100, pop_size=10, seed=7)
    c = minimize_nsga2(ZDT(), LO, HI, [0, 1], budget=100, pop_size=10, seed=8)
    np.testing.assert_array_equal(a.archive.all_X(D), b.archive.all_X(D))
    np.testing.assert_array_equal(a.front, b.front)
    assert not np.array_equal(a.archive.all_X(D), c.archive.all_X(D))


@pytest.mark.parametrize("stop_at", [1, 3, 9])
def test_stopped_and_resumed_run_is_the_uninterrupted_run_bit_for_bit(stop_at):
    full = minimize_nsga2(ZDT(), LO, HI, [0, 2], budget=95, pop_size=10, seed=5)
    part = minimize_nsga2(ZDT(), LO, HI, [0, 2], budget=95, pop_size=10, seed=5,
                          callback=lambda ar, replaying: ar.generations == stop_at)
    assert not part.finished and part.archive.generations == stop_at
    f = ZDT()
    resumed = minimize_nsga2(f, LO, HI, [0, 2], budget=95, pop_size=10, seed=5,
                             archive=part.archive)
    assert resumed.finished and resumed.replayed == stop_at
    assert len(f.rows) == 95 - 10 * stop_at  # only the rest was evaluated
    np.testing.assert_array_equal(resumed.archive.all_X(D), full.archive.all_X(D))
    np.testing.assert_array_equal(resumed.archive.all_values(3), full.archive.all_values(3))
    np.testing.assert_array_equal(resumed.front, full.front)


def test_resume_with_an_archive_of_another_seed_is_refused():
    part = minimize_nsga2(ZDT(), LO, HI, [0, 1], budget=40, pop_size=8, seed=1,
                          callback=lambda ar, r: ar.generations == 2)
    with pytest.raises(ValueError, match="generation 0 asks for other candidates"):
        minimize_nsga2(ZDT(), LO, HI, [0, 1], budget=40, pop_size=8, seed=2,
                       archive=part.archive)
    big = Archive([np.zeros((50, D))], [np.zeros((50, 3))])
    with pytest.raises(ValueError, match="more than the budget"):
        minimize_nsga2(ZDT(), LO, HI, [0, 1], budget=40, pop_size=8, seed=1, archive=big)


@pytest.mark.parametrize("kwargs,match", [
    (dict(budget=5, pop_size=8), "less than one generation"),
    (dict(budget=40, pop_size=2), "pop_size"),
    (dict(budget=40, pop_size=8, objectives=[0]), "at least two objectives"),
])
def test_bad_arguments(kwargs, match):
    objectives = kwargs.pop("objectives", [0, 1])
    with pytest.raises(ValueError, match=match):
        minimize_nsga2(ZDT(), LO, HI, objectives, seed=0, **kwargs)
    with pytest.raises(ValueError, match="lower < upper"):
        minimize_nsga2(ZDT(), HI, LO, [0, 1], budget=40, pop_size=8, seed=0)
