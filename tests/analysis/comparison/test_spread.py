"""analysis.compare --abc SEEDS_FOLDER: one ABCF per seed, every measure as mean and spread."""

import json
import statistics as pystats

import numpy as np
import pytest

from model.evaluation.cases import default_cases
from analysis.compare import main
from analysis.comparison import (compare, comparison_pages, default_contenders,
                                 seed_count, seeds_spread, spread_table, summary_text)
from model.workbench.figures import overflowing_text
from tests.workers import tasks_in_this_process
from tuning.result_kinds import is_seeds_folder
from tuning.seeds.run import run_seeds
from tuning.settings import TuningSettings

SEEDS = (1, 4)


@pytest.fixture(scope="module")
def seeds_folder(tmp_path_factory):
    out = tmp_path_factory.mktemp("seeds") / "run"
    with tasks_in_this_process():
        run_seeds(out, TuningSettings(n_food=2, cycles=1, periods=0.5), seeds=SEEDS,
                  processes=2, pdf=False)
    return out


@pytest.fixture(scope="module")
def comparison(seeds_folder):
    # from the zero state: one cycle of two food sources leaves near-random centres, and
    # seed 1's closed loop has no rest state on a flat road (a limit cycle; see
    # test_a_seed_without_a_rest_state_is_left_out_and_named)
    return compare(default_contenders(abc=seeds_folder),
                   default_cases(1.0, names=("square", "roll_torque")), start_at_rest=False)


def test_a_seed_without_a_rest_state_is_left_out_and_named(seeds_folder):
    result = compare(default_contenders(abc=seeds_folder), default_cases(1.0, names=("square",)))
    errors = {n: m.get("error") for n, m in result.metrics["square"].items()}
    failed = [s for s in SEEDS if errors[f"ABCF s{s}"]]
    assert all("no rest state" in errors[f"ABCF s{s}"] for s in failed)
    spread = seeds_spread(result)["square"]
    assert spread["diverged"] == failed
    assert spread["seeds"] == [s for s in SEEDS if s not in failed]


def test_one_abcf_contender_per_seed(seeds_folder, comparison):
    assert comparison.names == ("passive", "ABCF s1", "ABCF s4", "LQR")
    assert is_seeds_folder(seeds_folder) and seed_count(seeds_folder) == 2
    assert not is_seeds_folder(seeds_folder / "seed_1" / "abc_result.json") and seed_count(None) == 0
    from tuning.results import read_result
    for c in comparison.contenders[1:3]:
        r = read_result(seeds_folder / f"seed_{c.info['seed']}" / "abc_result.json")
        np.testing.assert_array_equal(c.info["centres"], r.centres)


def test_spread_equals_statistics_of_the_seed_runs(comparison):
    spread = seeds_spread(comparison)
    red = comparison.reductions()
    for case in ("square", "roll_torque"):
        assert spread[case]["seeds"] == list(SEEDS) and spread[case]["diverged"] == []
        for key in ("cost.J_eq20_m2", "displacement.z_s1.peak_m",
                    "acceleration.seat.wk_rms_m_s2"):
            v = [comparison.flat(case, f"ABCF s{s}")[key] for s in SEEDS]
            st = spread[case]["values"][key]
            assert st["mean"] == pytest.approx(pystats.fmean(v), rel=1e-12)
            assert st["std"] == pytest.approx(pystats.stdev(v), rel=1e-9)
            assert (st["min"], st["max"]) == (min(v), max(v))
            r = [red[case][f"ABCF s{s}"][key] for s in SEEDS]
            ref = comparison.flat(case, "passive")[key]
            assert r == pytest.approx([1 - x / ref for x in v], rel=1e-12)
            assert spread[case]["reduction_vs_passive"][key]["mean"] == pytest.approx(
                pystats.fmean(r), rel=1e-12)
    table = spread_table(comparison, "square")
    assert "ABCF mean +- std" in table and "ABCF over 2 seed(s) [1, 4]" in table
    assert "ABCF s1" not in table  # the seeds are summarised, not listed
    assert "Headline measures" in summary_text(comparison)


def test_pages_fit_and_show_every_seed(comparison):
    pages = comparison_pages(comparison)
    assert len(pages) == 1 + 1 + 2 * 4  # a case: two table pages, two figures
    for fig in pages:
        assert overflowing_text(fig) == [], fig


def test_cli_with_a_seeds_folder(seeds_folder, tmp_path, capsys):
    out = tmp_path / "cmp"
    assert main(["--abc", str(seeds_folder), "--case", "square", "--duration", "1.0",
                 "--no-pdf", "--quiet", "--start", "zero", "--out", str(out)]) == 0
    data = json.loads((out / "comparison.json").read_text())
    spread = data["abcf_over_seeds"]["square"]
    assert spread["seeds"] == list(SEEDS)
    v = [data["metrics"]["square"][f"ABCF s{s}"]["cost"]["J_eq20_m2"] for s in SEEDS]
    assert spread["values"]["cost.J_eq20_m2"]["min"] == min(v)
    assert [c["info"].get("seed") for c in data["contenders"]] == [None, 1, 4, None]
    assert "+-" in capsys.readouterr().out


def test_cli_refuses_a_seeds_folder_that_does_not_match(seeds_folder, tmp_path, capsys):
    import shutil
    copy = tmp_path / "bad"
    shutil.copytree(seeds_folder, copy)
    (copy / "seed_4" / "abc_result.json").write_text("{}")
    from model.workbench.cli import run_main
    assert run_main(main, ["--abc", str(copy), "--case", "square", "--duration", "1.0",
                           "--no-pdf", "--quiet", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: --abc {copy}:") and "digest differs" in err
