"""The experiments: their order, their commands and their keys."""

from __future__ import annotations

import pytest

from analysis.published.experiments import (EXPERIMENTS, QUICK_CYCLES, SEEDS, expand,
                                            experiment_key, find_experiment, in_order)
from analysis.published.summaries import SUMMARISERS
from analysis.published.tuning_summaries import bound_corner_centres


def test_every_experiment_comes_after_those_it_reads_and_has_a_summariser():
    seen = set()
    for e in EXPERIMENTS:
        assert set(e.needs) <= seen, e.name
        assert e.summariser in SUMMARISERS
        seen.add(e.name)
    assert len(seen) == len(EXPERIMENTS)


def test_in_order_adds_what_an_experiment_reads():
    assert [e.name for e in in_order(["compare_main"])] == ["main_seeds", "lqr_seeds",
                                                            "compare_main"]
    assert in_order() == list(EXPERIMENTS)
    with pytest.raises(ValueError, match="unknown experiment 'nope'"):
        find_experiment("nope")


def test_the_full_and_quick_commands():
    e = find_experiment("compare_main")
    full = expand(e, "OUT", {"main_seeds": "A", "lqr_seeds": "L"}, quick=False)
    assert full == [["analysis.compare", "--abc", "A", "--lqr", "L", "--no-pdf", "--quiet",
                     "--out", "OUT"]]
    seeds = expand(find_experiment("main_seeds"), "OUT", {}, quick=False)[0]
    assert seeds[:3] == ["tuning.abc", "--seeds", SEEDS] and "--cycles" not in seeds
    quick = expand(find_experiment("main_seeds"), "OUT", {}, quick=True)[0]
    assert quick[:3] == ["tuning.abc", "--seeds", "0"]
    assert quick[quick.index("--cycles") + 1] == str(QUICK_CYCLES)
    bounds = expand(find_experiment("centre_bound"), "OUT", {}, quick=False)
    assert [c[c.index("--bounds") + 1:c.index("--bounds") + 3] for c in bounds] == [
        ["-125", "125"], ["-250", "250"], ["-500", "500"], ["-1000", "1000"]]
    assert [c[-1] for c in bounds] == ["OUT/bound_125", "OUT/bound_250", "OUT/bound_500",
                                       "OUT/bound_1000"]


def test_the_key_depends_on_the_form_the_code_the_versions_and_what_it_reads():
    e = find_experiment("compare_main")
    needs = {"main_seeds": "k1", "lqr_seeds": "k2"}
    versions = {"numpy": "1", "platform": "here"}
    key = experiment_key(e, False, needs, "code", versions)
    assert key == experiment_key(e, False, dict(needs), "code", {"numpy": "1", "platform": "there"})
    assert key != experiment_key(e, True, needs, "code", versions)
    assert key != experiment_key(e, False, needs, "other code", versions)
    assert key != experiment_key(e, False, {**needs, "lqr_seeds": "k3"}, "code", versions)
    assert key != experiment_key(e, False, needs, "code", {"numpy": "2"})


def test_the_bound_corner_controller():
    centres = bound_corner_centres(250.0)
    assert len(centres) == 5
    assert all(c == [-250.0, -250.0, -250.0, 0.0, 250.0, 250.0, 250.0] for c in centres)


def test_the_sweeps_read_both_seeds_folders_and_quick_thins_every_grid():
    e = find_experiment("sweeps_main")
    assert e.needs == ("main_seeds", "lqr_seeds")
    full = expand(e, "OUT", {"main_seeds": "A", "lqr_seeds": "L"}, quick=False)
    assert full == [["analysis.sweeps", "--abc", "A", "--lqr", "L", "--quiet", "--out", "OUT"]]
    quick = expand(e, "OUT", {"main_seeds": "A", "lqr_seeds": "L"}, quick=True)[0]
    for option, value in (("--points", "3"), ("--uncertainty-points", "3"),
                          ("--monte-carlo", "4")):
        assert quick[quick.index(option) + 1] == value


def test_the_fingerprint_covers_every_analysis_module_but_this_package():
    from analysis.published.experiments import FINGERPRINT_FILES, FINGERPRINT_FOLDERS, ROOT

    analysis = ROOT / "analysis"
    packages = {f"analysis/{p.name}" for p in analysis.iterdir()
                if (p / "__init__.py").exists() and p.name != "published"}
    modules = {f"analysis/{p.name}" for p in analysis.glob("*.py") if p.name != "__init__.py"}
    assert packages <= set(FINGERPRINT_FOLDERS)
    assert modules == set(FINGERPRINT_FILES)
    assert {"model", "fuzzy", "tuning"} <= set(FINGERPRINT_FOLDERS)


def test_the_sensitivity_study_runs_its_defaults_and_its_own_quick_form():
    e = find_experiment("sensitivity")
    assert e.summariser == "sensitivity" and e.needs == ()
    full = expand(e, "OUT", {}, quick=False)
    assert full == [["analysis.sensitivity", "--no-pdf", "--quiet", "--out", "OUT"]]
    quick = expand(e, "OUT", {}, quick=True)
    assert quick == [["analysis.sensitivity", "--quick", "--no-pdf", "--quiet", "--out", "OUT"]]
    assert experiment_key(e, False, {}, "code", {}) != experiment_key(e, True, {}, "code", {})
