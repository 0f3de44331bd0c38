"""Tests of the canonical ABC optimiser (tuning.optimisers.colony), through the driver."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from tuning.optimisers.benchmark_study import ACCURACY_CASES
from tuning.optimisers.benchmarks import rastrigin, shifted_sphere, sphere
from tuning.optimisers.colony import abc_fitness, onlooker_probabilities
from tuning.optimisers.driver import minimize
from tuning.optimisers.convergence import Convergence
from tuning.optimisers.result import CONVERGED, NOT_CONVERGED, OptimiserResult
from tuning.optimisers.state import ABCState


def run_abc(fun, bounds, *, n_food=20, max_cycles=30, limit=None, onlooker="roulette",
            update="sequential", fitness="standard", **kw) -> OptimiserResult:
    """``minimize(..., "abc")`` with the ABC's own names: FS food sources, MCN cycles and
    its options as keywords."""
    return minimize(fun, bounds, "abc", pop_size=n_food, iterations=max_cycles, **kw,
                    options=dict(limit=limit, onlooker=onlooker, update=update, fitness=fitness))


class Recorder:
    """Objective wrapper that counts calls and keeps every point and cost."""

    def __init__(self, fun):
        self.fun = fun
        self.calls = 0
        self.points: list[np.ndarray] = []
        self.costs: list[np.ndarray] = []

    def __call__(self, x):
        self.calls += 1
        c = self.fun(x)
        self.points.append(np.array(x, copy=True))
        self.costs.append(np.array(c, dtype=float, copy=True))
        return c


# --------------------------------------------------------------------------
# eqs 13 and 16
# --------------------------------------------------------------------------
def test_fitness_eq13():
    f = np.array([0.0, 1.0, 3.0, -2.0, math.inf, math.nan, -math.inf])
    np.testing.assert_array_equal(abc_fitness(f), [1.0, 0.5, 0.25, 3.0, 0.0, 0.0, 0.0])


def test_onlooker_probabilities():
    fit = np.array([1.0, 0.5, 0.5, 0.0])
    np.testing.assert_allclose(onlooker_probabilities(fit, "roulette"), [0.5, 0.25, 0.25, 0.0])
    np.testing.assert_allclose(onlooker_probabilities(fit, "karaboga"), [1.0, 0.55, 0.55, 0.1])
    # all sources failed: treated as equally fit, no division by zero
    np.testing.assert_array_equal(onlooker_probabilities(np.zeros(4), "roulette"), [0.25] * 4)
    np.testing.assert_array_equal(onlooker_probabilities(np.zeros(4), "karaboga"), [1.0] * 4)
    with pytest.raises(ValueError, match="roulette"):
        onlooker_probabilities(fit, "tournament")


# --------------------------------------------------------------------------
# test functions: the cases and tolerances of docs/abc.md's accuracy table (a few to a few
# tens of times the worst of its seeds), asserted for seed 0
# --------------------------------------------------------------------------
X_OPT = {"sphere": 0.0, "rosenbrock": 1.0, "rastrigin": 0.0,
         "griewank": None,  # local minima next to 0 trap some runs
         "ackley": 0.0}


@pytest.mark.parametrize("case", ACCURACY_CASES, ids=[c.name for c in ACCURACY_CASES])
def test_benchmarks_reach_tolerance(case):
    fun = case.function
    res = run_abc(fun, [(-case.half_width, case.half_width)] * case.dimension, seed=0,
                  max_cycles=case.cycles, convergence=Convergence(target=case.tolerance))
    assert res.success and res.status == CONVERGED and "<= target" in res.message
    assert res.fun < case.tolerance
    assert res.fun == pytest.approx(fun(res.x), abs=0.0)
    if X_OPT[case.name] is not None:
        np.testing.assert_allclose(res.x, X_OPT[case.name], atol=0.35)
    # best-so-far never gets worse
    assert np.all(np.diff(res.history) <= 0.0)


def test_batch_update_converges_vectorised():
    res = run_abc(
        sphere, [(-100.0, 100.0)] * 5, seed=0, max_cycles=150, update="batch", vectorized=True
    )
    assert res.fun < 1e-6  # docs/abc.md: a few tens of times the worst batch run
    assert res.n_calls == 1 + 2 * 150  # initial population + one call per phase (no scouts here)


# --------------------------------------------------------------------------
# evaluation budget
# --------------------------------------------------------------------------
@pytest.mark.parametrize("update", ["sequential", "batch"])
@pytest.mark.parametrize("limit", [math.inf, 10**9])
def test_budget_1220_without_scouts(update, limit):
    rec = Recorder(sphere)
    res = run_abc(rec, [(-5.0, 5.0)] * 7, seed=3, n_food=20, max_cycles=30, limit=limit, update=update)
    assert res.nfev == res.state.n_evaluations == rec.calls == 20 + 30 * 40 == 1220
    assert res.n_calls == 1220
    assert res.state.n_scouts == 0
    assert res.nit == 30
    assert res.history.shape == (31,)


def test_budget_vectorised_call_counts():
    rec = Recorder(sphere)
    res = run_abc(rec, [(-5.0, 5.0)] * 7, seed=3, max_cycles=30, limit=math.inf, update="batch", vectorized=True)
    assert res.nfev == sum(len(p) for p in rec.points) == 1220
    assert res.n_calls == rec.calls == 1 + 60
    assert [len(p) for p in rec.points] == [20] * 61
    rec = Recorder(sphere)
    res = run_abc(rec, [(-5.0, 5.0)] * 7, seed=3, max_cycles=30, limit=math.inf, vectorized=True)
    assert res.nfev == 1220 and res.n_calls == rec.calls == 1 + 1200


@pytest.mark.parametrize("update", ["sequential", "batch"])
def test_budget_with_scouts(update):
    rec = Recorder(rastrigin)
    res = run_abc(rec, [(-5.12, 5.12)] * 7, seed=4, max_cycles=30, limit=5, update=update)
    assert 0 < res.state.n_scouts <= 30  # at most one per cycle
    assert res.nfev == res.state.n_evaluations == rec.calls == 1220 + res.state.n_scouts


def test_scout_fires_every_cycle_with_limit_one():
    res = run_abc(sphere, [(-5.0, 5.0)] * 4, seed=5, max_cycles=25, limit=1)
    assert res.state.n_scouts == 25
    assert res.nfev == 20 + 25 * 40 + 25


def test_scout_fires_when_counter_reaches_limit():
    # constant cost, FS = 2: cycle 1 makes 2 employed + 2 onlooker failures, so the largest
    # counter is 2 or 3; the reference code abandons when counter >= limit
    for seed in range(10):
        res = run_abc(lambda x: 1.0, [(-1.0, 1.0)], seed=seed, n_food=2, max_cycles=1, limit=2)
        assert res.state.n_scouts == 1
        res = run_abc(lambda x: 1.0, [(-1.0, 1.0)], seed=seed, n_food=2, max_cycles=1, limit=4)
        assert res.state.n_scouts == 0


def test_best_so_far_is_minimum_of_everything_evaluated():
    # limit = 1: one scout per cycle, so cycle c ends after 20 + 41 c evaluations
    rec = Recorder(rastrigin)
    res = run_abc(rec, [(-5.12, 5.12)] * 3, seed=8, max_cycles=40, limit=1)
    costs = np.array(rec.costs)
    assert res.fun == costs.min()
    np.testing.assert_array_equal(res.x, rec.points[int(np.argmin(costs))])
    for c in range(41):
        assert res.history[c] == costs[: 20 + 41 * c].min()


def test_scout_point_is_memorised_in_its_own_cycle():
    # every move costs 10 (all fail, so limit = 1 sends a scout each cycle); the scout of
    # cycle c (call FS + (2 FS + 1)(c - 1) + 2 FS) costs 1 / (c + 1)
    FS, calls = 4, [0]

    def fun(x):
        n = calls[0]
        calls[0] += 1
        c, pos = divmod(n - FS, 2 * FS + 1)
        return 1.0 / (c + 2) if n >= FS and pos == 2 * FS else 10.0

    res = run_abc(fun, [(-1.0, 1.0)] * 2, seed=0, n_food=FS, max_cycles=5, limit=1)
    assert res.state.n_scouts == 5
    np.testing.assert_array_equal(res.history, [10.0, 1 / 2, 1 / 3, 1 / 4, 1 / 5, 1 / 6])


def test_default_limit_is_onlookers_times_dim_and_rarely_fires():
    res = run_abc(sphere, [(-100.0, 100.0)] * 7, seed=0)
    assert res.state.config["limit"] == 20 * 7
    assert res.state.n_scouts == 0 and res.nfev == 1220


# --------------------------------------------------------------------------
# one move: one dimension, toward/away from a neighbour, clipped; documented draw order
# --------------------------------------------------------------------------
@pytest.mark.parametrize("onlooker", ["roulette", "karaboga"])
def test_first_cycle_follows_documented_draw_order(onlooker):
    """Replay cycle 1 from the documented draws and compare every evaluated point."""
    seed, FS, D, lo, hi = 11, 6, 3, -1.0, 2.0
    rec = Recorder(rastrigin)
    run_abc(rec, [(lo, hi)] * D, seed=seed, n_food=FS, max_cycles=1, limit=math.inf, onlooker=onlooker)
    assert rec.calls == FS + 2 * FS
    rng = np.random.default_rng(seed)
    pop = lo + rng.random((1, FS, D))[0] * (hi - lo)
    np.testing.assert_array_equal(np.array(rec.points[:FS]), pop)
    cost = np.array([rastrigin(p) for p in pop])

    def moves(src, first_call):
        j = rng.integers(0, D, size=(FS, 1))[:, 0]
        m = rng.integers(0, FS - 1, size=(FS, 1))[:, 0]
        phi = rng.uniform(-1.0, 1.0, size=(FS, 1))[:, 0]
        for t, i in enumerate(src):  # sequential update, replayed
            k = m[t] + (m[t] >= i)
            assert k != i
            v = pop[i].copy()
            v[j[t]] = np.clip(pop[i, j[t]] + phi[t] * (pop[i, j[t]] - pop[k, j[t]]), lo, hi)
            np.testing.assert_array_equal(rec.points[first_call + t], v)
            assert np.count_nonzero(v != pop[i]) <= 1
            if 1 / (1 + rastrigin(v)) > 1 / (1 + cost[i]):
                pop[i], cost[i] = v, rastrigin(v)

    moves(range(FS), FS)  # employed bee t on source t
    fit = 1 / (1 + cost)
    p = fit / fit.sum() if onlooker == "roulette" else 0.9 * fit / fit.max() + 0.1
    chosen: list[int] = []
    while len(chosen) < FS:  # the reference sweep, one random(FS) per pass
        chosen += list(np.flatnonzero(rng.random(FS) < p))
    moves(chosen[:FS], 2 * FS)


def test_candidates_stay_in_bounds_and_clip():
    rec = Recorder(lambda x: float(np.sum((x - 3.0) ** 2)))  # optimum outside the box
    res = run_abc(rec, [(-1.0, 1.0)] * 3, seed=2, max_cycles=40)
    pts = np.array(rec.points)
    assert pts.min() >= -1.0 and pts.max() <= 1.0
    assert np.any(pts == 1.0)  # clipped onto the bound
    np.testing.assert_allclose(res.x, 1.0, atol=1e-6)


# --------------------------------------------------------------------------
# reproducibility
# --------------------------------------------------------------------------
@pytest.mark.parametrize("update", ["sequential", "batch"])
def test_same_seed_identical_different_seed_different(update):
    kw = dict(max_cycles=20, update=update, limit=8)
    a = run_abc(rastrigin, [(-5.12, 5.12)] * 4, seed=42, **kw)
    b = run_abc(rastrigin, [(-5.12, 5.12)] * 4, seed=42, **kw)
    c = run_abc(rastrigin, [(-5.12, 5.12)] * 4, seed=43, **kw)
    _assert_same(a, b)
    assert not np.array_equal(a.state.population, c.state.population)
    assert not np.array_equal(a.history, c.history)


def test_generator_as_seed_and_no_global_state():
    np.random.seed(0)
    before = np.random.get_state()[1].copy()
    a = run_abc(sphere, [(-1.0, 1.0)] * 2, seed=np.random.default_rng(9), max_cycles=5)
    b = run_abc(sphere, [(-1.0, 1.0)] * 2, seed=9, max_cycles=5)
    _assert_same(a, b)
    np.testing.assert_array_equal(np.random.get_state()[1], before)


def test_sequential_and_batch_differ():
    a = run_abc(sphere, [(-5.0, 5.0)] * 3, seed=1, max_cycles=5, update="sequential")
    b = run_abc(sphere, [(-5.0, 5.0)] * 3, seed=1, max_cycles=5, update="batch")
    np.testing.assert_array_equal(a.history[0], b.history[0])  # same initial population
    assert not np.array_equal(a.state.population, b.state.population)


# --------------------------------------------------------------------------
# lock-step colonies
# --------------------------------------------------------------------------
CENTRES = np.array([[1.0, -2.0, 0.5], [-3.0, 2.5, 4.0], [0.0, 0.0, -4.5]])


def test_lockstep_each_colony_sees_only_its_cost():
    rec = Recorder(lambda X: shifted_sphere(X, CENTRES))
    res = run_abc(rec, [(-5.0, 5.0)] * 3, seed=0, n_colonies=3, max_cycles=100)
    assert all(p.shape == (3, 3) for p in rec.points)
    assert res.x.shape == (3, 3) and res.fun.shape == (3,) and res.history.shape == (101, 3)
    np.testing.assert_allclose(res.x, CENTRES, atol=1e-3)
    assert np.all(res.fun < 1e-6)
    assert res.nfev == rec.calls
    assert 4020 + res.state.n_scouts.max() <= res.nfev <= 4020 + res.state.n_scouts.sum()  # scouts share calls
    np.testing.assert_array_equal(res.state.n_evaluations, 4020 + res.state.n_scouts)


def test_lockstep_colony_ignores_other_colonies_costs():
    # colony 1 receives a constant cost: it never accepts a move, while colony 0 converges;
    # if colonies shared costs, colony 1 would move too
    def fun(X):
        return np.array([sphere(X[0]), 1.0])

    res = run_abc(fun, [(-5.0, 5.0)] * 2, seed=1, n_colonies=2, max_cycles=60, limit=math.inf)
    assert res.fun[0] < 1e-6
    assert res.fun[1] == 1.0
    assert res.state.trials[1].sum() == 60 * 40  # every one of its 2400 moves failed


def test_lockstep_per_colony_bounds_and_batch_shapes():
    bounds = np.array([[[0.0, 1.0]] * 4, [[-10.0, -5.0]] * 4, [[100.0, 101.0]] * 4])
    rec = Recorder(lambda Xs: np.sum(Xs**2, axis=-1))
    res = run_abc(
        rec, bounds, seed=0, n_colonies=3, max_cycles=10, update="batch", vectorized=True, limit=math.inf
    )
    assert [p.shape for p in rec.points] == [(20, 3, 4)] * 21
    pts = np.concatenate(rec.points)
    for k in range(3):
        assert pts[:, k].min() >= bounds[k, 0, 0] and pts[:, k].max() <= bounds[k, 0, 1]
    assert res.nfev == 20 + 10 * 40 and res.n_calls == 21
    np.testing.assert_array_equal(res.state.n_evaluations, [420, 420, 420])


def test_lockstep_scouts_share_one_evaluation():
    rec = Recorder(lambda X: np.sum(X**2, axis=-1))
    res = run_abc(rec, [(-5.0, 5.0)] * 3, seed=0, n_colonies=3, max_cycles=30, limit=1)
    np.testing.assert_array_equal(res.state.n_scouts, [30, 30, 30])
    assert res.nfev == rec.calls == 1220 + 30  # one shared evaluation per scout cycle
    np.testing.assert_array_equal(res.state.n_evaluations, [1250] * 3)


# --------------------------------------------------------------------------
# non-finite costs
# --------------------------------------------------------------------------
def test_nonfinite_costs_counted_not_fatal():
    def fun(x):
        if x[0] > 2.0:
            return math.nan
        if x[1] > 2.0:
            return math.inf
        return sphere(x)

    rec = Recorder(fun)
    res = run_abc(rec, [(-5.0, 5.0)] * 3, seed=0, max_cycles=50)
    expected = sum(not np.isfinite(c) for c in rec.costs)
    assert expected > 0 and res.n_nonfinite == expected
    assert np.isfinite(res.fun) and res.fun < 1e-3 and res.status == NOT_CONVERGED
    assert np.all(np.isfinite(res.history[1:]))


@pytest.mark.parametrize("onlooker", ["roulette", "karaboga"])
@pytest.mark.parametrize("update", ["sequential", "batch"])
def test_all_nonfinite_does_not_crash(onlooker, update):
    res = run_abc(lambda x: math.nan, [(-1.0, 1.0)] * 2, seed=0, max_cycles=5, onlooker=onlooker, update=update)
    assert res.fun == math.inf and not res.success
    assert res.n_nonfinite == res.nfev == 20 + 5 * 40 + res.state.n_scouts
    assert "No finite cost" in res.message
    text = json.dumps(res.state.to_dict(), allow_nan=False)  # strict JSON
    assert "Infinity" not in text and "null" not in text
    assert res.state.to_dict()["best_f"] == ["inf"]  # the project's one encoding of +inf
    restored = ABCState.from_dict(json.loads(text))
    np.testing.assert_array_equal(restored.costs, res.state.costs)


def test_state_of_earlier_layout_with_none_for_inf_is_read():
    """Checkpoints written before the "inf" encoding stored +inf as null."""
    res = run_abc(lambda x: math.nan, [(-1.0, 1.0)] * 2, seed=0, max_cycles=1, limit=math.inf)
    data = json.loads(json.dumps(res.state.to_dict()).replace('"inf"', "null"))
    assert data["config"]["limit"] is None and data["best_f"] == [None]
    old = ABCState.from_dict(data)
    assert old.config["limit"] == math.inf and np.all(np.isinf(old.costs))


def test_negative_costs_use_fitness_one_plus_abs():
    res = run_abc(lambda x: -10.0 + sphere(x), [(-3.0, 3.0)] * 2, seed=0, max_cycles=60)
    assert res.fun == pytest.approx(-10.0, abs=1e-5)


# --------------------------------------------------------------------------
# callback, checkpoint and resume
# --------------------------------------------------------------------------
def _objective(K):
    def one(x):
        x = np.asarray(x)
        return np.where(x[..., 0] > 4.0, np.nan, rastrigin(x))  # some non-finite costs too

    if K == 1:
        return lambda x: float(one(x))
    return lambda X: one(np.asarray(X) - CENTRES[:K, :1] * 0.1)


def _assert_same(a: OptimiserResult, b: OptimiserResult):
    np.testing.assert_array_equal(a.x, b.x)
    np.testing.assert_array_equal(a.fun, b.fun)
    np.testing.assert_array_equal(a.history, b.history)
    for name in ("optimiser", "nfev", "n_calls", "nit", "success", "message"):
        assert getattr(a, name) == getattr(b, name), name
    for name in ("n_nonfinite",):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    sa, sb = a.state, b.state
    for name in ("population", "costs", "trials", "best_x", "best_f", "history", "n_evaluations", "n_scouts", "n_nonfinite"):
        np.testing.assert_array_equal(getattr(sa, name), getattr(sb, name), err_msg=name)
    assert sa.rng_state == sb.rng_state
    assert (sa.cycle, sa.nfev, sa.n_calls) == (sb.cycle, sb.nfev, sb.n_calls)


@pytest.mark.parametrize("update", ["sequential", "batch"])
@pytest.mark.parametrize("K", [1, 3])
def test_resume_from_json_checkpoint_equals_uninterrupted(update, K):
    kw = dict(n_colonies=K, max_cycles=15, update=update, limit=6)  # small limit: scouts happen
    bounds = [(-5.12, 5.12)] * 4
    full = run_abc(_objective(K), bounds, seed=7, **kw)
    assert np.sum(full.state.n_scouts) > 0 and np.sum(full.n_nonfinite) > 0

    saved: list[str] = []

    def stop_at_7(state: ABCState) -> bool:
        saved.append(json.dumps(state.to_dict()))  # checkpoint every cycle
        return state.cycle == 7

    part = run_abc(_objective(K), bounds, seed=7, callback=stop_at_7, **kw)
    assert part.nit == 7 and not part.success and "callback" in part.message
    assert len(saved) == 8  # after initialisation and after cycles 1..7
    assert part.history.shape[0] == 8

    state = ABCState.from_dict(json.loads(saved[-1]))
    resumed = run_abc(_objective(K), bounds, seed=12345, state=state, **kw)  # seed ignored
    _assert_same(full, resumed)
    # a plain dict is accepted as well
    _assert_same(full, run_abc(_objective(K), bounds, state=json.loads(saved[-1]), **kw))


def test_result_state_extends_run():
    kw = dict(limit=5)
    long = run_abc(rastrigin, [(-5.12, 5.12)] * 3, seed=3, max_cycles=12, **kw)
    short = run_abc(rastrigin, [(-5.12, 5.12)] * 3, seed=3, max_cycles=5, **kw)
    assert not short.success and short.status == NOT_CONVERGED and short.nit == 5
    assert "Maximum number of cycles reached (5). Not converged: 5 cycles run" in short.message
    _assert_same(long, run_abc(rastrigin, [(-5.12, 5.12)] * 3, state=short.state, max_cycles=12, **kw))


def test_callback_sees_cycle_zero_and_can_stop_there():
    seen = []
    res = run_abc(sphere, [(-1.0, 1.0)] * 2, seed=0, callback=lambda s: seen.append(s.cycle) or True)
    assert seen == [0] and res.nit == 0 and res.nfev == 20
    assert res.message == "Stopped by the callback after cycle 0."


def test_state_is_a_read_only_snapshot():
    res = run_abc(sphere, [(-1.0, 1.0)] * 2, seed=0, max_cycles=2)
    with pytest.raises(ValueError):
        res.state.population[0, 0, 0] = 1.0
    with pytest.raises(AttributeError):
        res.state.cycle = 5


def test_resume_rejects_other_settings():
    res = run_abc(sphere, [(-1.0, 1.0)] * 2, seed=0, max_cycles=2)
    with pytest.raises(ValueError, match="onlooker"):
        run_abc(sphere, [(-1.0, 1.0)] * 2, state=res.state, onlooker="karaboga")
    with pytest.raises(ValueError, match="bounds"):
        run_abc(sphere, [(-1.0, 2.0)] * 2, state=res.state)
    with pytest.raises(ValueError, match="format"):
        ABCState.from_dict({"format": "something else"})


# --------------------------------------------------------------------------
# validation
# --------------------------------------------------------------------------
@pytest.mark.parametrize(
    "bounds, message",
    [
        ([(1.0, 1.0)], r"lower < upper, got lower = 1.0 >= upper = 1.0 for dimension 0"),
        ([(0.0, 1.0), (2.0, -2.0)], r"lower = 2.0 >= upper = -2.0 for dimension 1"),
        ([(0.0, math.inf)], r"bounds must be finite"),
        ([(math.nan, 1.0)], r"bounds must be finite"),
        ([0.0, 1.0], r"shape \(D, 2\) or \(n_colonies, D, 2\)"),
        ([(0.0, 1.0, 2.0)], r"shape \(D, 2\)"),
    ],
)
def test_bad_bounds_rejected(bounds, message):
    with pytest.raises(ValueError, match=message):
        run_abc(sphere, bounds)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(n_food=1), r"n_food must be an integer >= 2, got 1"),
        (dict(n_food=2.5), r"n_food must be an integer"),
        (dict(max_cycles=-1), r"max_cycles must be an integer >= 0, got -1"),
        (dict(limit=0), r"limit must be positive"),
        (dict(limit=-3.0), r"limit must be positive"),
        (dict(onlooker="wheel"), r"onlooker must be one of 'roulette', 'karaboga', got 'wheel'"),
        (dict(update="async"), r"update must be one of 'batch', 'sequential', got 'async'"),
        (dict(fitness="raw"), r"fitness must be one of \('standard',\)"),
        (dict(n_colonies=0), r"n_colonies must be an integer >= 1"),
    ],
)
def test_bad_settings_rejected(kwargs, message):
    with pytest.raises(ValueError, match=message):
        run_abc(sphere, [(-1.0, 1.0)] * 2, **kwargs)


def test_bounds_shape_must_match_colonies_and_colony_named():
    with pytest.raises(ValueError, match=r"\(2, D, 2\)"):
        run_abc(lambda X: X.sum(-1), np.zeros((3, 2, 2)) + [0.0, 1.0], n_colonies=2)
    b = np.array([[[0.0, 1.0]], [[1.0, 0.0]]])
    with pytest.raises(ValueError, match="colony 1, dimension 0"):
        run_abc(lambda X: X.sum(-1), b, n_colonies=2)


def test_objective_with_wrong_output_shape_rejected():
    with pytest.raises(ValueError, match=r"must return 3 costs"):
        run_abc(lambda X: 1.0, [(-1.0, 1.0)] * 2, n_colonies=3, max_cycles=1)
    with pytest.raises(ValueError, match=r"vectorised objective must return shape \(20,\)"):
        run_abc(lambda X: np.zeros(3), [(-1.0, 1.0)] * 2, vectorized=True, max_cycles=1)
    with pytest.raises(ValueError, match=r"must return a scalar"):
        run_abc(lambda x: np.zeros(2), [(-1.0, 1.0)] * 2, max_cycles=1)


def test_every_parameter_documented():
    import inspect

    doc = minimize.__doc__
    params = doc[doc.index("Parameters") : doc.index("Returns")]
    for name in inspect.signature(minimize).parameters:
        assert f"\n    {name} :" in params, name


def test_scipy_bounds_object_accepted():
    scipy_optimize = pytest.importorskip("scipy.optimize")
    b = scipy_optimize.Bounds([-1.0, -2.0], [1.0, 2.0])
    res = run_abc(sphere, b, seed=0, max_cycles=3)
    assert res.x.shape == (2,) and isinstance(res.fun, float) and isinstance(res.nfev, int)


@pytest.mark.parametrize("update", ["sequential", "batch"])
def test_vectorized_flag_changes_only_the_call_count(update):
    kw = dict(seed=6, max_cycles=10, update=update, limit=4, n_colonies=2)
    fun = lambda X: np.sum(np.asarray(X) ** 2, axis=-1)  # noqa: E731  (K,D)->(K,), (S,K,D)->(S,K)
    a = run_abc(fun, [(-2.0, 2.0)] * 3, vectorized=False, **kw)
    b = run_abc(fun, [(-2.0, 2.0)] * 3, vectorized=True, **kw)
    np.testing.assert_array_equal(a.state.population, b.state.population)
    np.testing.assert_array_equal(a.history, b.history)
    assert a.nfev == b.nfev and a.n_calls == a.nfev > b.n_calls


def _sphere(x):
    return (np.asarray(x) ** 2).sum(axis=-1)


@pytest.mark.parametrize("edit,message", [
    (lambda d: d.pop("config"), "entry 'config' is missing"),
    (lambda d: d.update(population="x"), "not an ABC state"),
    (lambda d: d.update(rng_state=[]), "is not a bit generator of numpy.random"),
    (lambda d: d["rng_state"].update(bit_generator="Generator"), "is not a bit generator"),
    (lambda d: d["rng_state"].update(bit_generator="__name__"), "is not a bit generator"),
    (lambda d: d["rng_state"].update(state=None), "is not a valid PCG64 state"),
])
def test_damaged_state_given_to_minimize_is_a_value_error(edit, message):
    first = run_abc(_sphere, [(-1, 1)] * 2, max_cycles=1, n_food=3)
    d = json.loads(json.dumps(first.state.to_dict()))
    edit(d)
    with pytest.raises(ValueError, match=message):
        run_abc(_sphere, [(-1, 1)] * 2, max_cycles=2, n_food=3, state=d)
    with pytest.raises(ValueError, match="expected a mapping, got list"):
        run_abc(_sphere, [(-1, 1)] * 2, max_cycles=2, n_food=3, state=[])
