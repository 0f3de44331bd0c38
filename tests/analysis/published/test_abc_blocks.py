"""The blocks of docs/abc.md and the summary they read (abc_benchmarks)."""

from __future__ import annotations

import pytest

from analysis.published.abc_blocks import cost_text, tolerance_text
from analysis.published.blocks import find_block
from analysis.published.experiments import expand, find_experiment
from analysis.published.summaries import abc_benchmarks
from tuning.optimisers.benchmark_files import write_benchmarks

_META = {"commands": ["python -m x"], "commit": "c", "date": "d", "quick": False}


def _case(dim, half, cycles, tol, costs):
    return {"dimension": dim, "half_width": half, "cycles": cycles,
            "evaluations": 20 * (1 + 2 * cycles), "tolerance": tol, "costs": costs}


def _file():
    accuracy = {"sphere": _case(5, 100.0, 150, 1e-7, [3e-10, 1e-10, 4e-9, 2e-10]),
                "griewank": _case(5, 600.0, 200, 0.05, [7.4e-3, 2.1e-2, 9.9e-3, 7.4e-3])}
    scouts = {"sphere": {**_case(7, 100.0, 30, 0.0, []), "scouts": [0, 1, 0, 0],
                         "peak": [41, 135, 30, 50]},
              "ise_like": {**_case(7, 500.0, 30, 0.0, []), "scouts": [0, 0, 0, 0],
                           "peak": [12, 22, 11, 13]}}
    return {"schema": "abc_benchmarks", "schema_version": 1,
            "settings": {"seeds": 4, "long_seeds": 2, "scout_seeds": 4, "rare_scout_seeds": 1000,
                         "food_sources": 20, "scout_dimension": 7, "scout_cycles": 30},
            "accuracy": {"sequential": accuracy, "batch": accuracy},
            "long_runs": {"sphere": _case(5, 100.0, 500, 0.0, [1e-16, 2e-16]),
                          "rastrigin": _case(5, 5.12, 500, 0.0, [0.0, 0.0])},
            "scouts": {"roulette": scouts, "karaboga": scouts},
            "rare_scouts": {"case": "sphere", "onlooker": "roulette",
                            "scouts": [0] * 997 + [1, 1, 1]},
            "wall_time_s": 12.0}


@pytest.fixture
def summaries(tmp_path):
    write_benchmarks(tmp_path, _file())
    return {"abc_benchmarks": {**_META, **abc_benchmarks(tmp_path, False)}}


def test_the_summary_keeps_medians_worst_cases_and_scout_fractions(summaries):
    r = summaries["abc_benchmarks"]["results"]
    assert r["accuracy"]["sequential"]["sphere"]["median"] == pytest.approx(2.5e-10)
    assert r["accuracy"]["batch"]["griewank"]["worst"] == 2.1e-2
    assert r["scouts"]["roulette"]["sphere"]["with_scout"] == 0.25
    assert r["scouts"]["karaboga"]["sphere"]["peak_median"] == 45.5
    assert r["rare_scouts"] == {"runs": 1000, "with_scout": 3, "most_scouts": 1}
    assert summaries["abc_benchmarks"]["machine"]["wall_time_s"] == 12.0


def test_cost_and_tolerance_texts():
    assert cost_text(3.26e-10) == "3.3e-10" and cost_text(0.0) == "0"
    assert cost_text(0.0099) == "9.9e-3"
    assert [tolerance_text(x) for x in (1e-7, 1e-3, 0.05, 0.1)] == ["1e-7", "1e-3", "0.05",
                                                                    "0.1"]


def test_the_accuracy_table_renders_every_case_and_the_batch_sentence(summaries):
    text = find_block("abc_accuracy").render(summaries)
    assert "| sphere | 5 | +-100 | 150 (6 020) | 2.5e-10 | 4.0e-9 | 1e-7 |" in text
    assert "| Griewank | 5 | +-600 | 200 (8 020) | 8.7e-3 | 2.1e-2 | 0.05 |" in text
    assert "worst of 4 |" in text and "4 seeds each (0 to 3)" in text
    assert "2.4 to 25 times the worst seed" in text
    assert "Batch updates: sphere 2.5e-10 median (worst 4.0e-9), Griewank 8.7e-3 (2.1e-2)." \
        in text


def test_the_long_runs_and_the_scouts(summaries):
    assert find_block("abc_long_runs").render(summaries) == (
        "With 500 cycles (2 seeds, sequential): sphere median 1.5e-16 (best 1.0e-16), "
        "Rastrigin median 0 (best 0).")
    table = find_block("abc_scouts").render(summaries)
    assert "| sphere, +-100 | roulette | 25 % | 45.5 | 135 |" in table
    assert "| 0.05 + \\|x/500\\|^2, +-500 (costs 0.05 to 7, of the size of the normalised ISE) " \
           "| roulette | 0 % | 12.5 | 22 |" in table
    assert "| same | karaboga | 0 % | 12.5 | 22 |" in table
    assert "4 seeds per row" in table
    assert find_block("abc_rare_scouts").render(summaries) == (
        "Over 1 000 seeds of the sphere with the roulette, 3 runs (0.3 %) had one scout.")


def test_the_experiment_runs_the_command_and_its_quick_form():
    e = find_experiment("abc_benchmarks")
    assert expand(e, "OUT", {}, quick=False) == [
        ["tuning.optimisers.benchmark_cli", "--quiet", "--out", "OUT"]]
    assert expand(e, "OUT", {}, quick=True)[0][:2] == ["tuning.optimisers.benchmark_cli",
                                                       "--quick"]
