"""The one driver over every optimiser (tuning.optimisers.driver.minimize) and its one result."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import OptimizeResult

from tuning.optimisers.benchmarks import rosenbrock, sphere
from tuning.optimisers.colony import ABCSolver
from tuning.optimisers.driver import minimize
from tuning.optimisers.convergence import Convergence, converged, verdict
from tuning.optimisers.result import (CONVERGED, NO_FINITE_COST, NOT_CONVERGED,
                                      STOPPED_BY_CALLBACK, OptimiserResult)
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
    assert res.nit == 3 and not res.success and res.status == NOT_CONVERGED
    assert isinstance(res, OptimizeResult) and res["nfev"] == res.nfev
    assert res.message.startswith(res.reason) and "Not converged: 3" in res.message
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


# --------------------------------------------------------------------------
# success: convergence by a stated test (tuning.optimisers.convergence), never running out
# --------------------------------------------------------------------------
def test_rosenbrock_on_a_small_budget_is_no_success():
    res = minimize(rosenbrock, [(-2.0, 2.0)] * 3, seed=0, iterations=30)
    assert res.fun > 1e-2 and res.nit == 30 and res.nfev >= 20 + 30 * 40
    assert not res.success and res.status == NOT_CONVERGED and res.converged is False
    assert res.reason == "Maximum number of cycles reached (30)."
    assert res.message.startswith("Maximum number of cycles reached (30). Not converged: the "
                                  "best cost fell by ")
    assert "over the last 20 cycles, more than ftol = 1e-08." in res.message


def test_stop_on_convergence_ends_the_run_early():
    test = Convergence(ftol=1e-8, period=5, stop=True)
    kw = dict(seed=1, pop_size=6, iterations=150, vectorized=True)
    full = minimize(sphere, [(-5.0, 5.0)] * 2, **kw)
    res = minimize(sphere, [(-5.0, 5.0)] * 2, convergence=test, **kw)
    assert res.success and res.status == CONVERGED and res.nit < 150 and res.nfev < full.nfev
    h = res.history
    assert (h[-6] - h[-1]) / max(abs(h[-6]), abs(h[-1]), 1.0) <= 1e-8  # the stated test
    assert res.message.startswith(f"Stopped after cycle {res.nit}, once the colony had "
                                  f"converged. Converged: the best cost fell by at most ")
    # the iterations before the stop are those of the full run, which converged too
    np.testing.assert_array_equal(full.history[:res.nit + 1], res.history)
    assert full.success and full.message.startswith("Maximum number of cycles reached (150). "
                                                    "Converged: ")
    # a resumed run that has already converged stops before any new evaluation
    again = minimize(sphere, [(-5.0, 5.0)] * 2, convergence=test, state=res.state, **kw)
    assert again.success and (again.nit, again.nfev) == (res.nit, res.nfev)


def test_a_target_is_success_when_reached_and_every_colony_counts():
    test = Convergence(target=1e-4, stop=True)
    res = minimize(sphere, [(-5.0, 5.0)] * 2, seed=2, pop_size=6, iterations=300,
                   n_colonies=2, vectorized=True, convergence=test)
    assert res.success and np.all(res.fun <= 1e-4) and res.nit < 300
    assert res.message.endswith("<= target 0.0001.")
    short = minimize(sphere, [(-5.0, 5.0)] * 2, seed=2, iterations=1, n_colonies=2,
                     vectorized=True, convergence=Convergence(target=1e-12))
    assert not short.success and list(short.converged) == [False, False]
    assert "Not converged: best cost" in short.message and "> target 1e-12" in short.message


def test_callback_and_no_finite_cost_have_their_status():
    stopped = minimize(sphere, [(-1.0, 1.0)] * 2, seed=0, iterations=5, callback=lambda s: True)
    assert stopped.status == STOPPED_BY_CALLBACK and not stopped.success
    assert stopped.message == stopped.reason == "Stopped by the callback after cycle 0."
    nan = minimize(lambda x: math.nan, [(-1.0, 1.0)] * 2, seed=0, iterations=25)
    assert nan.status == NO_FINITE_COST and not nan.success
    assert "No finite cost found. Not converged: no finite cost." in nan.message


def test_the_convergence_test_on_given_histories():
    test = Convergence(ftol=1e-3, period=2)
    assert converged([5.0, 4.0, 4.0, 4.0], test).tolist() == [True]
    assert converged([5.0, 4.0, 3.0], test).tolist() == [False]
    assert converged([4.0, 4.0], test).tolist() == [False]  # fewer iterations than the period
    h = np.array([[math.inf, 9.0], [math.inf, 2.0], [1.0, 2.0], [1.0, 2.0]])
    assert converged(h, test).tolist() == [False, True]  # inf two iterations back; 2 -> 2
    assert converged(h[:3], test).tolist() == [False, False]  # 9 -> 2
    assert verdict(h, test) == "Not converged: no finite cost 2 cycles before the last for colony 1 of 2."
    assert verdict(h[:3], test).startswith("Not converged: the best cost fell by 7 (relative 0.778)")
    assert converged([0.5, 0.5 - 1e-4, 0.5 - 2e-4], test).tolist() == [True]  # scale max(|f|, 1)
    assert converged([3.0, 0.2], Convergence(target=0.25)).tolist() == [True]


@pytest.mark.parametrize("kw,message", [
    ({"ftol": -1.0}, "ftol must be non-negative"),
    ({"period": 0}, "period must be"),
    ({"target": math.nan}, "target must be finite"),
    ({"stop": 1}, "stop must be True or False"),
])
def test_a_convergence_test_is_checked(kw, message):
    with pytest.raises(ValueError, match=message):
        Convergence(**kw)
    with pytest.raises(ValueError, match="convergence must be"):
        minimize(sphere, [(-1.0, 1.0)], convergence={"ftol": 1e-3})
