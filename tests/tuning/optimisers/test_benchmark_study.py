"""Tests of the ABC benchmarks (tuning.optimisers.benchmark_study, .benchmark_files, .benchmark_cli)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tuning.optimisers import benchmark_study as study
from tuning.optimisers.benchmark_cli import main
from tuning.optimisers.benchmark_files import (BENCHMARKS_FILE, read_benchmarks,
                                               write_benchmarks)
from tuning.optimisers.benchmark_study import (ACCURACY_CASES, SCOUT_CASES, BenchmarkCase,
                                               BenchmarkSettings, final_costs, ise_like,
                                               run_benchmarks, scout_counts)
from tuning.optimisers.benchmarks import rastrigin, sphere
from tuning.optimisers.driver import minimize

TINY = BenchmarkCase("sphere", sphere, 2, 5.0, 3, 1.0)


@pytest.fixture
def tiny_cases(monkeypatch):
    """Every part of the study on two cheap cases."""
    small = (TINY, BenchmarkCase("rastrigin", rastrigin, 2, 5.12, 3, 1.0))
    scouts = (BenchmarkCase("sphere", sphere, 3, 100.0, 4), BenchmarkCase("ise_like", ise_like,
                                                                          3, 500.0, 4))
    monkeypatch.setattr(study, "ACCURACY_CASES", small)
    monkeypatch.setattr(study, "LONG_CASES", small[:1])
    monkeypatch.setattr(study, "SCOUT_CASES", scouts)


def test_the_cases_are_the_documented_ones():
    assert [c.name for c in ACCURACY_CASES] == ["sphere", "rosenbrock", "rastrigin", "griewank",
                                                "ackley"]
    assert [c.evaluations for c in ACCURACY_CASES] == [6020, 8020, 6020, 8020, 8020]
    assert all(c.dimension == 7 and c.cycles == 30 and c.evaluations == 1220
               for c in SCOUT_CASES)


def test_ise_like_spans_the_normalised_ise():
    assert ise_like(np.zeros(7)) == pytest.approx(0.05)
    assert ise_like(np.full(7, 500.0)) == pytest.approx(7.05)
    np.testing.assert_allclose(ise_like(np.zeros((3, 7))), [0.05] * 3)


def test_final_costs_are_the_driver_s_best_per_seed():
    got = final_costs(TINY, 2)
    for seed, cost in enumerate(got):
        res = minimize(sphere, [(-5.0, 5.0)] * 2, "abc", seed=seed, pop_size=20, iterations=3)
        assert cost == res.fun
    assert got[0] != got[1]
    # batch runs are vectorised: other draws, the same kind of result
    assert final_costs(TINY, 1, "batch") != got[:1]


def test_scout_counts_see_the_counter_and_the_scouts():
    case = BenchmarkCase("sphere", sphere, 7, 100.0, 30)
    counts = scout_counts(case, 2)
    assert counts["scouts"] == [0, 0]
    assert all(0 < p < 140 for p in counts["peak"])
    # a flat function never improves: in D = 1 (limit 20) the counters pass the limit
    flat = BenchmarkCase("flat", lambda x: np.zeros(np.shape(x)[:-1]) + 1.0, 1, 1.0, 30)
    got = scout_counts(flat, 1)
    assert got["scouts"][0] > 0 and got["peak"][0] >= 20   # one scout per cycle at most


def test_settings_are_checked():
    with pytest.raises(ValueError, match="seeds"):
        BenchmarkSettings(seeds=0)
    assert BenchmarkSettings.quick().rare_scout_seeds == 1


def test_run_write_and_read(tiny_cases, tmp_path):
    data = run_benchmarks(BenchmarkSettings(seeds=2, long_seeds=1, scout_seeds=2,
                                            rare_scout_seeds=3))
    assert set(data["accuracy"]) == {"sequential", "batch"}
    assert len(data["accuracy"]["batch"]["rastrigin"]["costs"]) == 2
    assert data["accuracy"]["sequential"]["sphere"]["costs"] == final_costs(TINY, 2)
    assert len(data["scouts"]["karaboga"]["ise_like"]["peak"]) == 2
    assert len(data["rare_scouts"]["scouts"]) == 3
    path = write_benchmarks(tmp_path, data)
    assert path.name == BENCHMARKS_FILE
    back = read_benchmarks(tmp_path)
    assert back["accuracy"] == data["accuracy"] and back["scouts"] == data["scouts"]
    other = tmp_path / "other.json"
    other.write_text(json.dumps({**data, "schema_version": 99}))
    with pytest.raises(ValueError, match="version 99"):
        read_benchmarks(other)
    other.write_text(json.dumps({"schema": "abc_result"}))
    with pytest.raises(ValueError, match="not an abc_benchmarks file"):
        read_benchmarks(other)


def test_the_command_writes_the_file(tiny_cases, tmp_path, capsys):
    assert main(["--seeds", "1", "--long-seeds", "1", "--scout-seeds", "1",
                 "--rare-scout-seeds", "2", "--quiet", "--out", str(tmp_path)]) == 0
    data = read_benchmarks(tmp_path / BENCHMARKS_FILE)
    assert data["settings"]["rare_scout_seeds"] == 2
    assert len(data["accuracy"]["sequential"]["sphere"]["costs"]) == 1
    assert "abc_benchmarks.json" in capsys.readouterr().out
