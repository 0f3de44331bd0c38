"""The one driver over every optimiser (tuning.optimisers.driver.minimize) and its one result."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tuning.optimisers.benchmarks import rosenbrock, sphere
from tuning.optimisers.colony import ABCSolver
from tuning.optimisers.driver import OptimiserResult, minimize
from tuning.optimisers.lockstep import OPTIMISERS, LockstepSolver, LockstepState, iteration_ends
from tuning.optimisers.problem import Problem, check_bounds
from tuning.optimisers.state import ABCState

OTHERS = tuple(o for o in OPTIMISERS if o != "abc")


class Counter:
    """A plain objective (one candidate a call) that counts its calls."""

    def __init__(self, fun):
        self.fun, self.calls = fun, 0

    def __call__(self, x):
        self.calls += 1
        return self.fun(x)


@pytest.mark.parametrize("optimiser", OPTIMISERS)
@pytest.mark.parametrize("K", [1, 3])
def test_every_optimiser_returns_the_one_result_type(optimiser, K):
    res = minimize(sphere, [(-2.0, 2.0)] * 4, optimiser, seed=1, pop_size=6, iterations=3,
                   n_colonies=K, vectorized=True)
    assert type(res) is OptimiserResult and res.optimiser == optimiser
    assert isinstance(res.state, ABCState if optimiser == "abc" else LockstepState)
    assert res.nit == 3 and res.success and res.message
    if K == 1:
        assert res.x.shape == (4,) and isinstance(res.fun, float)
        assert res.history.shape == (4,) and isinstance(res.n_nonfinite, int)
    else:
        assert res.x.shape == (K, 4) and res.fun.shape == (K,)
        assert res.history.shape == (4, K) and res.n_nonfinite.shape == (K,)
    # the history never rises and ends at the best cost
    assert np.all(np.diff(res.history, axis=0) <= 0)
    np.testing.assert_array_equal(res.history[-1], res.fun)
    np.testing.assert_array_equal(sphere(res.x), res.fun)


@pytest.mark.parametrize("optimiser", OPTIMISERS)
def test_same_seed_same_result_other_seed_differs(optimiser):
    kw = dict(pop_size=8, iterations=5, n_colonies=2, vectorized=True)
    a = minimize(rosenbrock, [(-2.0, 2.0)] * 3, optimiser, seed=7, **kw)
    b = minimize(rosenbrock, [(-2.0, 2.0)] * 3, optimiser, seed=7, **kw)
    c = minimize(rosenbrock, [(-2.0, 2.0)] * 3, optimiser, seed=8, **kw)
    for name in ("x", "fun", "history", "n_nonfinite"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    assert (a.nfev, a.n_calls, a.nit, a.message) == (b.nfev, b.n_calls, b.nit, b.message)
    assert not np.array_equal(a.x, c.x)


@pytest.mark.parametrize("optimiser", OTHERS)
@pytest.mark.parametrize("pop_size,iterations", [(5, 0), (4, 7)])
def test_the_other_optimisers_spend_abc_s_budget_exactly(optimiser, pop_size, iterations):
    f = Counter(sphere)
    res = minimize(f, [(-1.0, 1.0)] * 2, optimiser, seed=0, pop_size=pop_size,
                   iterations=iterations)
    assert res.nfev == f.calls == res.n_calls == pop_size * (1 + 2 * iterations)
    assert res.nit == iterations and res.history.shape == (iterations + 1,)


def test_abc_spends_its_cycles_and_one_evaluation_per_scout():
    f = Counter(sphere)
    res = minimize(f, [(-1.0, 1.0)] * 2, seed=0, pop_size=4, iterations=12,
                   options={"limit": 2})
    assert res.state.n_scouts[0] > 0
    assert res.nfev == f.calls == 4 + 12 * 8 + res.state.n_scouts[0]


def test_a_budget_cuts_the_last_iteration():
    f = Counter(sphere)
    res = minimize(f, [(-1.0, 1.0)] * 2, "pso", seed=0, pop_size=4, budget=23)
    assert res.nfev == f.calls == 23
    assert iteration_ends(4, 23) == (4, 12, 20, 23) and res.nit == 3


@pytest.mark.parametrize("optimiser", ("abc", "pso", "de", "cmaes"))
def test_the_optimum_of_the_sphere_is_reached(optimiser):
    res = minimize(sphere, [(-5.0, 5.0)] * 3, optimiser, seed=1, iterations=200,
                   vectorized=True)
    assert res.fun < 1e-6 and res.success
    np.testing.assert_allclose(res.x, 0.0, atol=1e-3)


@pytest.mark.parametrize("optimiser", OPTIMISERS)
def test_a_callback_sees_every_iteration_and_can_stop_the_run(optimiser):
    seen = []

    def stop_after_two(state):
        seen.append((state.cycle, np.array(state.best_f)))
        return state.cycle == 2

    res = minimize(sphere, [(-1.0, 1.0)] * 2, optimiser, seed=3, pop_size=4, iterations=10,
                   callback=stop_after_two)
    assert [c for c, _ in seen] == [0, 1, 2]
    assert res.nit == 2 and not res.success and "Stopped by the callback" in res.message
    np.testing.assert_array_equal(res.history, [f[0] for _, f in seen])


@pytest.mark.parametrize("optimiser", OTHERS)
def test_vectorized_changes_only_the_calls_of_the_other_optimisers(optimiser):
    kw = dict(seed=2, pop_size=5, iterations=3, n_colonies=2)
    a = minimize(lambda X: np.sum(X ** 2, -1), [(-1.0, 1.0)] * 3, optimiser, **kw)
    b = minimize(lambda X: np.sum(X ** 2, -1), [(-1.0, 1.0)] * 3, optimiser,
                 vectorized=True, **kw)
    np.testing.assert_array_equal(a.x, b.x)
    np.testing.assert_array_equal(a.history, b.history)
    assert a.n_calls == a.nfev > b.n_calls


def test_abc_resumes_bit_for_bit_through_the_driver():
    kw = dict(seed=4, pop_size=5, iterations=9, options={"limit": 3})
    full = minimize(rosenbrock, [(-2.0, 2.0)] * 3, **kw)
    states = []
    minimize(rosenbrock, [(-2.0, 2.0)] * 3, callback=lambda s: states.append(s) or s.cycle == 4,
             **kw)
    resumed = minimize(rosenbrock, [(-2.0, 2.0)] * 3, state=states[-1].to_dict(), **kw)
    np.testing.assert_array_equal(full.x, resumed.x)
    np.testing.assert_array_equal(full.history, resumed.history)
    assert (full.nfev, full.nit, full.message) == (resumed.nfev, resumed.nit, resumed.message)
    assert full.state.rng_state == resumed.state.rng_state


@pytest.mark.parametrize("optimiser", OPTIMISERS)
@pytest.mark.parametrize("bounds,message", [
    ([(1.0, -1.0)], "bounds need lower < upper, got lower = 1.0 >= upper = -1.0 for dimension 0"),
    ([(0.0, math.inf)], "bounds must be finite"),
    ([[0.0, 1.0, 2.0]], r"bounds must have shape \(D, 2\)"),
])
def test_bad_bounds_are_refused_alike_by_every_optimiser(optimiser, bounds, message):
    with pytest.raises(ValueError, match=message):
        minimize(sphere, bounds, optimiser)


@pytest.mark.parametrize("call,message", [
    (dict(optimiser="ga"), "optimiser must be one of"),
    (dict(optimiser="pso", options={"limit": 3}), "optimiser 'pso' takes no options"),
    (dict(optimiser="abc", options={"popsize": 3}), "unknown option 'popsize' of optimiser 'abc'"),
    (dict(optimiser="abc", budget=100), "budget is for the other optimisers"),
    (dict(optimiser="de", state={}), "only ABC resumes from a state"),
    (dict(optimiser="cmaes", seed=np.random.default_rng(0)), "must be an int, a SeedSequence"),
    (dict(optimiser="random", seed=-1), "seed must be"),
    (dict(optimiser="pso", pop_size=0), "pop_size must be"),
    (dict(optimiser="abc", pop_size=1), "n_food must be"),
    (dict(optimiser="random", iterations=-1), "iterations must be"),
    (dict(optimiser="de", budget=0), "budget must be"),
])
def test_bad_settings_are_refused(call, message):
    with pytest.raises(ValueError, match=message):
        minimize(sphere, [(-1.0, 1.0)] * 2, **call)


def test_the_solvers_see_the_objective_through_one_problem():
    lo, hi = check_bounds([(-1.0, 1.0)] * 2, 3)
    assert lo.shape == hi.shape == (3, 2)
    problem = Problem(lambda X: np.sum(X ** 2, -1), lo, hi, vectorized=True)
    cost, bad = problem.evaluate(np.full((4, 3, 2), 0.5))
    assert cost.shape == bad.shape == (4, 3) and not bad.any()
    assert (problem.nfev, problem.n_calls) == (4, 1)
    assert isinstance(ABCSolver(problem, n_food=3, max_cycles=1), ABCSolver)
    assert LockstepSolver("random", problem, budget=5, pop_size=2).ends == (2, 5)
