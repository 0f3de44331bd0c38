"""The benchmark summaries and the blocks of docs/performance.md, docs/fuzzy.md and README.md."""

from __future__ import annotations

import copy
import json

import pytest

from analysis.published.bench_summaries import BENCH_FILE, benchmark
from analysis.published.blocks import find_block
from analysis.published.experiments import BENCHMARKS, expand, find_experiment
from analysis.published.pages import DATA_FOLDER, read_summaries
from analysis.published.experiments import ROOT
from analysis.published.performance_blocks import (default_kernel, duration, grouped,
                                                   machine_heading, ratio, sig, verdict)

_MACHINE = {"description": "2 cores (Test CPU, x86_64), 8 GiB", "date": "2026-01-02",
            "load_average_before": [0.5, 0.4, 0.3], "load_average_after": [1.25, 0.9, 0.8]}


@pytest.fixture(scope="module")
def committed():
    return read_summaries(ROOT / DATA_FOLDER)


def test_the_number_formats():
    assert grouped(1191.4) == "1 191" and grouped(61_000_000) == "61 000 000"
    assert sig(4.4123) == "4.41" and sig(44.123) == "44.1" and sig(1191.4) == "1 191"
    assert duration(45.5e-9) == "45.5 ns" and duration(30.5e-6) == "30.5 us"
    assert duration(4.4123e-3) == "4.41 ms" and duration(1.3) == "1.30 s"
    assert ratio(5.64) == "5.6x" and ratio(373.4) == "373x" and ratio(1_213_610) == "1 210 000x"


def test_a_verdict_reads_the_target_both_ways():
    assert verdict([3.1, 5.0], 3.0) == "met" and verdict([2.9, 5.0], 3.0) == "not met"
    assert verdict([2.5], 3.0, at_most=True) == "met"
    assert verdict([3.5], 3.0, at_most=True) == "not met"


def test_the_heading_names_the_machine_its_load_the_date_and_the_repeats():
    text = machine_heading({"machine": _MACHINE}, "medians of 7")
    assert text == ("(wall times, machine-dependent: 2 cores (Test CPU, x86_64), 8 GiB, load "
                    "average 0.5 to 1.2, 2026-01-02, medians of 7)")


def test_the_default_kernel_is_the_widest_measured():
    assert default_kernel(["scalar exact 1T", "avx2 exact 1T", "avx512+2 exact 1T"]) == "avx512+2"
    assert default_kernel(["scalar exact 1T", "avx2 exact 1T"]) == "avx2"
    assert default_kernel(["scalar exact 1T"]) is None


def test_the_summariser_keeps_results_and_machine_apart(tmp_path):
    record = {"results": {"steps": 3}, "machine": {**_MACHINE, "timings": {"a_s": 0.1}}}
    (tmp_path / BENCH_FILE).write_text(json.dumps(record))
    assert benchmark(tmp_path, False) == record
    (tmp_path / BENCH_FILE).write_text(json.dumps({"results": {}, "machine": {}}))
    with pytest.raises(ValueError, match="not a benchmark's record"):
        benchmark(tmp_path, False)


def test_every_benchmark_runs_as_python_m_with_its_json_and_its_quick_form():
    for name, _, words in BENCHMARKS:
        full = expand(find_experiment(name), "OUT", {}, quick=False)
        quick = expand(find_experiment(name), "OUT", {}, quick=True)
        assert full == [[f"bench.{name}", *words, "--json", "OUT/bench.json"]]
        assert quick == [[f"bench.{name}", *words, "--quick", "--json", "OUT/bench.json"]]
    assert dict((n, w) for n, _, w in BENCHMARKS)["bench_kernel"] == (
        "--repeats", "9", "--tuning-repeats", "3")


def test_the_model_table_is_rendered_from_the_summary(committed):
    s = committed["bench_model"]
    text = find_block("perf_model").render(committed)
    t = s["machine"]["timings"]["closed_loop"]
    ops = grouped(s["results"]["cases"]["closed_loop"]["operations"])
    assert (f"| active + five ABCF controllers | {ops} | {duration(t['compiled_s'])} | "
            in text)
    assert s["machine"]["description"] in text and s["machine"]["date"] in text
    assert f"medians of {s['machine']['repeats']['compiled']}" in text


def test_the_scipy_target_follows_the_ratios(committed):
    summaries = copy.deepcopy(committed)
    timings = summaries["bench_model"]["machine"]["timings"]
    for case in timings.values():
        case["scipy_s"] = 1000.0 * case["compiled_s"]
    assert "300x is **met for every case**" in find_block("perf_model").render(summaries)
    for case in timings.values():
        case["scipy_s"] = 10.0 * case["compiled_s"]
    assert "300x is **not met for any case**" in find_block("perf_model").render(summaries)
    timings["closed_loop"]["scipy_s"] = 400.0 * timings["closed_loop"]["compiled_s"]
    text = find_block("perf_model").render(summaries)
    assert ("**met for the closed-loop active vehicle (400x) and not for the passive vehicle "
            "(10x) and the open-loop active one (10x)**") in text


def test_the_fuzzy_target_follows_the_summary(committed):
    summaries = copy.deepcopy(committed)
    t = summaries["bench_fuzzy"]["machine"]["timings"]
    c = t["against"]["min-min-cog"]["compiled_s"]
    t["skfuzzy"]["scalar_s"] = 1e5 * max(c, t["against"]["prod-prod-cog"]["compiled_s"])
    assert "is **met** against scalar use" in find_block("fuzzy_against").render(summaries)
    t["skfuzzy"]["scalar_s"] = 100.0 * c
    assert "is **not met** against scalar use" in find_block("fuzzy_against").render(summaries)


def test_the_fuzzy_tables_quote_every_combination(committed):
    s = committed["bench_fuzzy"]
    text = find_block("fuzzy_combinations").render(committed)
    for label, ops in s["results"]["operations"].items():
        c = s["machine"]["timings"]["combinations"][label]
        assert f"| {label} | {ops['fast']} | {ops['naive']} | " in text
        assert f"{c['c_naive_s'] * 1e9:.1f}" in text
    flags = find_block("fuzzy_flags").render(committed)
    x = s["machine"]["timings"]["flags"]["min-min-cog"]
    assert f"| min-min-cog | {x['c99_s'] * 1e9:.1f} | {x['gnu89_s'] * 1e9:.1f} |" in flags


def test_the_kernel_table_and_targets_are_rendered_from_the_summary(committed):
    s = committed["bench_kernel"]
    batch = s["machine"]["timings"]["batch_s"]
    text = find_block("perf_kernel").render(committed)
    assert f"| scalar (CasADi chunk), exact | {duration(batch['scalar exact 1T'])} | " in text
    best = default_kernel(s["results"]["configurations"])
    exact = batch["scalar exact 1T"] / batch[f"{best} exact 1T"]
    targets = find_block("perf_kernel_targets").render(committed)
    assert f"the default, {exact:.2f}x (**{verdict([exact], 4.0)}**)" in targets
    summaries = copy.deepcopy(committed)
    for job in summaries["bench_main_job"]["machine"]["timings"]["jobs"]:
        job["median_s"] = 2.5
    assert "main job <= 3 s wall on 2 cores: **met** (2.50 s" in (
        find_block("perf_kernel_targets").render(summaries))


def test_the_main_job_blocks_quote_its_runs(committed):
    s = committed["bench_main_job"]
    jobs = [j for j in s["machine"]["timings"]["jobs"] if j["this_tree"]]
    with_pdf = next(j for j in jobs if j["pdf"])
    text = find_block("perf_main_job_pdf").render(committed)
    assert f"| `python -m tuning.abc --quiet` | {duration(with_pdf['median_s'])} |" in text
    readme = find_block("readme_job_time").render(committed)
    assert (f"the main job took {duration(with_pdf['median_s'])} with the compiled code cached"
            in readme)
    parts = find_block("perf_main_job_parts").render(committed)
    assert f"pages 1 to {len(s['machine']['timings']['parts']['pages_s'])}" in parts


def test_the_tuning_table_quotes_the_counts(committed):
    r = committed["bench_tuning"]["results"]
    text = find_block("perf_tuning").render(committed)
    assert f"{grouped(r['step_instructions'])} instructions (the five controllers " in text
    assert f"default tuning run, {grouped(r['tuning_simulations'])} simulations" in text
