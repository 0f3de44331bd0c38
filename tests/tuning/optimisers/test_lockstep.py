"""Other optimisers at equal budget: tuning.optimisers.lockstep (through the driver),
tune(optimiser=...), tuning.optimisers."""

import csv
import importlib
import io
import json
from dataclasses import replace

import numpy as np
import pytest
from scipy import stats

from model.workbench.outputs import verify_file_set
from tuning.optimisers.cli import main as study_main
from tuning.optimisers.driver import minimize
from tuning.optimisers.lockstep import PENALTY
from tuning.settings import TuningSettings
from tuning.tune import tune
from tests.cli import run_in_process

OTHERS = ("pso", "de", "cmaes", "random")
K, D = 3, 4
LO = np.tile([-2.0, -1.0, 0.0, -5.0], (K, 1))
HI = np.tile([1.0, 3.0, 0.5, 5.0], (K, 1))
OPT = np.array([[0.3, -0.5, 0.25, 1.0], [-1.0, 2.0, 0.1, -4.0], [0.9, 0.0, 0.4, 0.0]])


def run_lockstep(name, fun, lower, upper, **kw):
    """``minimize`` of the K lock-step colonies of :data:`LO`, :data:`HI` by ``name``."""
    return minimize(fun, np.stack([lower, upper], -1), name, n_colonies=K, vectorized=True,
                    **kw)


class Recorder:
    """A lock-step objective (a shifted sphere per colony plus a small coupling between
    colonies) that keeps every row it is given."""

    def __init__(self, nan_every=0):
        self.rows = []
        self.nan_every = nan_every

    def __call__(self, X):
        assert X.ndim == 3 and X.shape[1:] == (K, D)
        self.rows.extend(np.array(X))
        cost = ((X - OPT) ** 2).sum(axis=2) + 0.01 * X[:, ::-1, 0] ** 2
        if self.nan_every:
            idx = np.arange(len(self.rows) - len(X), len(self.rows))
            cost[idx % self.nan_every == 0] = np.inf
        return cost


@pytest.mark.parametrize("name", OTHERS)
@pytest.mark.parametrize("budget", [1, 37, 300])
def test_budget_exact_and_bounds_respected(name, budget):
    f = Recorder()
    res = run_lockstep(name, f, LO, HI, budget=budget, seed=5, pop_size=8)
    assert res.nfev == budget and len(f.rows) == budget
    rows = np.array(f.rows)
    assert np.all(rows >= LO) and np.all(rows <= HI)
    assert np.all(res.x >= LO) and np.all(res.x <= HI)
    # fun is the true minimum over what was evaluated, and x achieves it
    cost = ((rows - OPT) ** 2).sum(axis=2) + 0.01 * rows[:, ::-1, 0] ** 2
    np.testing.assert_array_equal(res.fun, cost.min(axis=0))
    # iterations end after 8, 24, 40, ... simulations (ABC's cycles), the last at the budget
    ends = [n for n in range(8, budget, 16)] + [budget]
    assert res.history.shape == (len(ends), K) and res.nit == len(ends) - 1
    np.testing.assert_array_equal(res.history, [cost[:n].min(axis=0) for n in ends])


@pytest.mark.parametrize("name", OTHERS)
def test_same_seed_same_result_other_seed_differs(name):
    a = run_lockstep(name, Recorder(), LO, HI, budget=150, seed=3, pop_size=10)
    b = run_lockstep(name, Recorder(), LO, HI, budget=150, seed=3, pop_size=10)
    c = run_lockstep(name, Recorder(), LO, HI, budget=150, seed=4, pop_size=10)
    np.testing.assert_array_equal(a.x, b.x)
    np.testing.assert_array_equal(a.fun, b.fun)
    assert not np.array_equal(a.x, c.x)


@pytest.mark.parametrize("name", ("pso", "de", "cmaes"))
def test_pymoo_optimisers_beat_random_search_on_a_sphere(name):
    """At 800 evaluations per colony each real optimiser gets far below random search."""
    r = run_lockstep("random", Recorder(), LO, HI, budget=800, seed=0, pop_size=20)
    o = run_lockstep(name, Recorder(), LO, HI, budget=800, seed=0, pop_size=20)
    assert np.all(o.fun < 0.1 * r.fun)
    # the minimiser of colony k's own term (coupling 0.01 x0^2 of another colony aside)
    np.testing.assert_allclose(o.x, OPT, atol=0.05)


def test_rejected_runs_are_penalised_not_kept():
    f = Recorder(nan_every=3)
    res = run_lockstep("de", f, LO, HI, budget=200, seed=1, pop_size=10)
    assert np.all(np.isfinite(res.fun)) and np.all(res.n_nonfinite == np.ceil(200 / 3))
    assert np.all(res.fun < PENALTY)


def test_random_search_is_uniform_within_bounds():
    f = Recorder()
    run_lockstep("random", f, LO, HI, budget=4000, seed=11, pop_size=64)
    rows = np.array(f.rows)
    for k in range(K):
        for j in range(D):
            u = (rows[:, k, j] - LO[k, j]) / (HI[k, j] - LO[k, j])
            assert stats.kstest(u, "uniform").pvalue > 1e-3
    # columns are independent (no shared draws between colonies or dimensions)
    corr = np.corrcoef(rows.reshape(len(rows), -1).T)
    assert np.max(np.abs(corr - np.eye(K * D))) < 0.08


@pytest.mark.parametrize("name", OTHERS)
def test_tune_with_other_optimiser_on_the_closed_loop(short_loop, name):
    s = TuningSettings(optimiser=name, n_food=3, cycles=2, periods=0.5, seed=2,
                       structure="antisymmetric", symmetric=True)
    r = tune(s, loop=short_loop, workers=1)
    assert r.stats["closed_loop_simulations"] == s.budget == 15
    assert r.trace.shape == (15, 3) and r.history.shape == (3, 5)
    lo, hi = s.bounds
    assert np.all(r.centres >= lo) and np.all(r.centres <= hi)
    np.testing.assert_array_equal(r.centres[:, 3], 0.0)  # c4 = 0 (antisymmetric)
    np.testing.assert_array_equal(r.centres[:, 4:], -r.centres[:, 2::-1])
    np.testing.assert_array_equal(r.centres[0], r.centres[1])  # left = right (symmetric)
    # the history's last row is the best seen over the whole budget
    np.testing.assert_array_equal(r.history[-1, [0, 2, 4]], r.trace[-1])
    again = tune(s, loop=short_loop, workers=1)
    np.testing.assert_array_equal(r.centres, again.centres)
    with pytest.raises(ValueError, match="only ABC runs are checkpointed"):
        tune(s, loop=short_loop, workers=1, resume=True, checkpoint="x.json")


def test_abc_trace_and_fingerprint_unchanged(short_loop):
    s = TuningSettings(n_food=3, cycles=2, periods=0.5, seed=2)
    assert "optimiser" not in s.to_dict()
    assert TuningSettings(optimiser="pso").to_dict()["optimiser"] == "pso"
    r = tune(s, loop=short_loop, workers=1)
    n = r.stats["closed_loop_simulations"]
    assert r.trace.shape == (n, 5)
    # ABC keeps the best of every evaluation (greedy selection), so its history's last row
    # is the best seen by the trace
    np.testing.assert_array_equal(r.history[-1], r.trace[-1])
    with pytest.raises(ValueError, match="optimiser must be one of"):
        TuningSettings(optimiser="ga")


def test_study_cli_end_to_end(tmp_path, capsys):
    out = tmp_path / "opt"
    assert study_main(["--seeds", "0-1", "--optimisers", "abc,random,cmaes", "--food-sources",
                       "2", "--cycles", "1", "--horizon", "1.5", "--workers", "1", "--quiet",
                       "--out", str(out)]) == 0
    verify_file_set(out, "optimisers_manifest.json")
    doc = json.loads((out / "optimisers.json").read_text())
    assert doc["budget_simulations"] == 6
    assert [(r["optimiser"], r["seed"]) for r in doc["runs"]] == [
        ("abc", 0), ("abc", 1), ("random", 0), ("random", 1), ("cmaes", 0), ("cmaes", 1)]
    for r in doc["runs"]:
        c = np.array(r["curve"], float)
        assert c.size == 6 and np.all(np.diff(c[np.isfinite(c)]) <= 0)
    summ = doc["summary"]
    abc_final = np.mean([r["curve"][-1] for r in doc["runs"] if r["optimiser"] == "abc"])
    assert summ["target"] == pytest.approx(1.05 * abc_final)
    assert summ["optimisers"]["abc"]["seeds_reaching_target"] == 2  # ABC reaches its own mean
    rows = list(csv.DictReader((out / "optimisers.csv").open()))
    assert [r["optimiser"] for r in rows] == ["abc", "random", "cmaes"]
    assert float(rows[1]["final_best_mean"]) == pytest.approx(
        summ["optimisers"]["random"]["final_best"]["mean"])
    assert (out / "convergence.png").read_bytes()[:4] == b"\x89PNG"
    text = capsys.readouterr().out
    assert "sims to target seen" in text and "sims to target together" in text
    assert "together: the colony bests simulated together" in text


def test_abc_cli_optimiser_option(tmp_path):
    from tuning.abc import main
    out = tmp_path / "pso"
    assert main(["--optimiser", "pso", "--food-sources", "3", "--cycles", "1", "--horizon",
                 "1.5", "--quiet", "--no-pdf", "--out", str(out)]) == 0
    data = json.loads((out / "abc_result.json").read_text())
    assert data["stats"]["closed_loop_simulations"] == 9
    assert data["stats"]["optimiser"] == "pso" and data["settings"]["optimiser"] == "pso"
    # both costs, tied to the entries they summarise: the best seen is the history's last
    # row (one column per colony), the reported one the tuned ISEs over the passive ones
    groups = TuningSettings.main_job().groups
    seen = np.array(data["history_best_cost"][-1])
    assert data["stats"]["best_seen_cost"] == pytest.approx(
        np.mean([seen[m[0]] for m in groups]), rel=1e-12)
    norm = {k: data["tuned_ise"][k] / data["passive_ise"][k] for k in data["tuned_ise"]}
    cost = np.array(list(norm.values()))
    assert data["stats"]["reported_cost"] == pytest.approx(
        np.mean([cost[list(m)].mean() for m in groups]), rel=1e-12)


@pytest.mark.parametrize("module,args,message", [
    ("tuning.optimisers", ["--optimisers", "abc,ga"], "error: --optimisers 'abc,ga'"),
    ("tuning.optimisers", ["--seeds", "3-1"], "error: --seeds"),
    ("tuning.abc", ["--optimiser", "ga"], "invalid choice: 'ga'"),
])
def test_bad_input_is_one_line(module, args, message, capsys):
    main = importlib.import_module(module + (".cli" if module == "tuning.optimisers" else "")).main
    res = run_in_process(main, [*args, "--quiet"], capsys)
    assert res.returncode != 0 and message in res.stderr and "Traceback" not in res.stderr


def test_trace_memory_is_bounded():
    from tuning.optimisers.lockstep import SimulationTrace
    f = SimulationTrace(Recorder(), K, max_rows=10)
    out = f(np.zeros((25, K, D)))
    assert out.shape == (25, K) and f.trace().shape == (10, K)


@pytest.mark.slow
def test_python_m_tuning_optimisers_refuses_a_bad_option():
    """Smoke test of the entry point."""
    import os
    import subprocess
    import sys
    from pathlib import Path
    root = Path(__file__).resolve().parents[3]
    res = subprocess.run([sys.executable, "-m", "tuning.optimisers", "--optimisers", "abc,ga",
                          "--quiet"], cwd=root, capture_output=True, text=True, timeout=120,
                         env={**os.environ, "PYTHONPATH": str(root)})
    assert res.returncode == 2 and "error: --optimisers 'abc,ga'" in res.stderr
    assert "Traceback" not in res.stderr


LITERAL_SMALL = TuningSettings(n_food=3, cycles=2, periods=0.5)
"""The literal setting (five free colonies in lock-step) at a budget of 3 + 2 x 3 x 2 = 15."""


@pytest.mark.parametrize("name", ["abc", "pso", "random"])
def test_literal_run_records_best_seen_and_reported_costs(short_loop, name):
    """What holds by construction (the best seen may be above or below the reported cost):
    each colony's best seen is the minimum of its trace, and the reported cost is a fresh
    simulation of the final centres together."""
    from tuning.objective import TuningObjective
    from tuning.tune import colony_columns, final_costs, together_costs
    s = replace(LITERAL_SMALL, optimiser=name, seed=1)
    assert s.groups == tuple((k,) for k in range(5)) and s.mode == "lockstep"
    r = tune(s, loop=short_loop, workers=1)
    finite = np.where(np.isfinite(r.trace), r.trace, np.inf)
    np.testing.assert_array_equal(r.history[-1], finite.min(axis=0))
    assert r.stats["best_seen_cost"] == pytest.approx(float(finite.min(axis=0).mean()),
                                                      rel=1e-12)
    obj = TuningObjective(short_loop, s, workers=1)
    fresh = together_costs(obj, r.centres[None])[0]
    assert obj.counts["simulations"] == 1
    np.testing.assert_array_equal(fresh, final_costs(r))
    np.testing.assert_array_equal(fresh, r.ise / r.passive_ise)
    assert r.stats["reported_cost"] == float(fresh[colony_columns(s)].mean())
    # the last cycle's bests are the final centres
    np.testing.assert_array_equal(together_costs(obj, r.best_per_cycle)[-1], fresh)


def test_study_reports_both_costs_and_both_convergence_measures(short_loop):
    from tuning.studies.optimisers import (STUDY_CSV, STUDY_NAME, TARGET_CURVES, Study,
                                           run_one, study_files)
    runs = tuple(run_one(replace(LITERAL_SMALL, optimiser=n, seed=k), None, short_loop, 1)
                 for n in ("abc", "random") for k in (0, 1))
    study = Study(settings=LITERAL_SMALL, runs=runs, budget=LITERAL_SMALL.budget, wall_time=0.0)
    files, summ = study_files(study)
    ends = [3, 9, 15]
    assert summ["iteration_ends"] == ends and summ["target_curves"] == TARGET_CURVES
    for r in runs:
        assert r.together_curve.shape == (3,) and r.curve.shape == (15,)
        assert r.together_curve[-1] == r.final_together  # the final centres, simulated again
    abc = [r for r in runs if r.optimiser == "abc"]
    assert summ["target"] == pytest.approx(1.05 * np.mean([r.curve[-1] for r in abc]))
    assert summ["target_together"] == pytest.approx(1.05 * np.mean([r.final_together
                                                                    for r in abc]))
    for n, o in summ["optimisers"].items():
        mine = [r for r in runs if r.optimiser == n]
        seen = np.array([r.curve[-1] for r in mine])
        together = np.array([r.final_together for r in mine])
        assert o["final_best"]["mean"] == pytest.approx(seen.mean())
        assert o["final_together"]["mean"] == pytest.approx(together.mean())
        assert o["together_over_best"] == pytest.approx(together.mean() / seen.mean())
        assert o["together_over_best_per_seed"]["max"] == pytest.approx(
            max(together / seen))
        for k, r in zip(o["simulations_to_target_together_per_seed"], mine):
            first = next((e for e, c in zip(ends, r.together_curve)
                          if c <= summ["target_together"]), None)
            assert k == first
        for k, r in zip(o["simulations_to_target_per_seed"], mine):
            hit = np.flatnonzero(r.curve <= summ["target"])
            assert k == (int(hit[0]) + 1 if hit.size else None)
    doc = json.loads(files[STUDY_NAME])
    assert [r["together_curve"][-1] for r in doc["runs"]] == [r.final_together for r in runs]
    rows = list(csv.DictReader(io.StringIO(files[STUDY_CSV].decode())))
    for row in rows:
        o = summ["optimisers"][row["optimiser"]]
        assert float(row["together_over_best"]) == o["together_over_best"]
        assert float(row["final_together_mean"]) == o["final_together"]["mean"]
        assert int(row["seeds_reaching_target_together"]) == o["seeds_reaching_target_together"]
