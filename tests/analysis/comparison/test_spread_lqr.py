"""analysis.compare --lqr SEEDS_FOLDER (and with --abc SEEDS_FOLDER): the tuned LQR over seeds."""

import csv
import io
import json
import statistics as pystats

import numpy as np
import pytest

from model.evaluation.cases import default_cases
from analysis.compare import main
from analysis.comparison import (LQR_GROUP, compare, comparison_pages, default_contenders,
                                 seed_contender_names, seeds_groups, seeds_spread,
                                 spread_reduction_figure, spread_table, summary_text)
from model.workbench.figures import overflowing_text
from tests.workers import tasks_in_this_process
from tuning.results import read_lqr_result
from tuning.seeds.run import run_seeds
from tuning.settings import TuningSettings

ABCF_SEEDS = (1, 4)
LQR_SEEDS = (0, 2)
KEYS = ("cost.J_eq20_m2", "acceleration.seat.wk_rms_m_s2", "displacement.z_s1.peak_m")


@pytest.fixture(scope="module")
def folders(tmp_path_factory):
    root = tmp_path_factory.mktemp("seeds")
    with tasks_in_this_process():
        run_seeds(root / "abcf", TuningSettings(n_food=2, cycles=1, periods=0.5),
                  seeds=ABCF_SEEDS, processes=2, pdf=False)
        run_seeds(root / "lqr", TuningSettings(controller="lqr", mode="joint", n_food=2,
                                               cycles=1, periods=0.5), seeds=LQR_SEEDS,
                  processes=2, pdf=False)
    return root / "abcf", root / "lqr"


@pytest.fixture(scope="module")
def both(folders):
    # from the zero state, as tests/analysis/comparison/test_spread.py (the one-cycle ABCF centres)
    abcf, lqr = folders
    return compare(default_contenders(abc=abcf, lqr_file=lqr),
                   default_cases(1.0, names=("square", "pitch_torque")), start_at_rest=False)


def test_one_tuned_lqr_per_seed_and_bryson_once(folders, both):
    _, lqr = folders
    assert both.names == ("passive", "ABCF s1", "ABCF s4", "LQR s0", "LQR s2", "LQR-Bryson")
    assert [g.label for g in seeds_groups(both)] == ["ABCF", "LQR"]
    assert seed_contender_names(both, "LQR") == ["LQR s0", "LQR s2"]
    for c in both.contenders[3:5]:
        r = read_lqr_result(lqr / f"seed_{c.info['seed']}" / "abc_result.json")
        assert c.info["seeds_group"] == "LQR" and c.info["seeds_folder"] == str(lqr)
        for name, value in r.weights.items():  # the tuned weights, re-designed for the plant
            got = c.info["weights"]["weights"][name]
            assert got == value or np.isclose(got, value, rtol=1e-12, atol=0.0), name
        assert c.info["force_bound_N"] == 500.0
    assert "Bryson" in both.contenders[5].info["source"]


def test_a_seed_equals_the_same_result_passed_as_one_file(folders, both):
    """LQR s2 of the seeds folder is the --lqr seed_2/abc_result.json comparison's LQR."""
    _, lqr = folders
    single = compare(default_contenders(lqr_file=lqr / "seed_2" / "abc_result.json"),
                     default_cases(1.0, names=("square",)), start_at_rest=False)
    assert single.names == ("passive", "ABCF", "LQR", "LQR-Bryson")
    for key in KEYS:
        assert both.flat("square", "LQR s2")[key] == single.flat("square", "LQR")[key]
        assert both.flat("square", "LQR-Bryson")[key] == single.flat("square", "LQR-Bryson")[key]


def test_lqr_spread_equals_statistics_of_the_seed_runs(both):
    spread = seeds_spread(both, LQR_GROUP)
    abcf_spread = seeds_spread(both)  # default: ABCF's
    red = both.reductions()
    for case in ("square", "pitch_torque"):
        assert spread[case]["seeds"] == list(LQR_SEEDS) and spread[case]["diverged"] == []
        assert abcf_spread[case]["seeds"] == list(ABCF_SEEDS)
        for key in KEYS:
            v = [both.flat(case, f"LQR s{s}")[key] for s in LQR_SEEDS]
            st = spread[case]["values"][key]
            assert st["mean"] == pytest.approx(pystats.fmean(v), rel=1e-12)
            assert st["std"] == pytest.approx(pystats.stdev(v), rel=1e-9)
            assert (st["min"], st["max"]) == (min(v), max(v))
            ref = both.flat(case, "passive")[key]
            r = [1 - x / ref for x in v]
            assert [red[case][f"LQR s{s}"][key] for s in LQR_SEEDS] == pytest.approx(r, rel=1e-12)
            assert spread[case]["reduction_vs_passive"][key]["mean"] == pytest.approx(
                pystats.fmean(r), rel=1e-12)
            a = [both.flat(case, f"ABCF s{s}")[key] for s in ABCF_SEEDS]
            assert abcf_spread[case]["values"][key]["mean"] == pytest.approx(pystats.fmean(a),
                                                                             rel=1e-12)


def test_tables_show_both_groups_side_by_side(both):
    table = spread_table(both, "square")
    assert "ABCF mean +- std" in table and "LQR mean +- std" in table
    assert "ABCF over 2 seed(s) [1, 4]; LQR over 2 seed(s) [0, 2]" in table
    assert "LQR-Bryson" in table and "LQR s0" not in table and "ABCF s1" not in table
    text = summary_text(both)
    assert "ABCF and LQR: mean +- sample std over the seeds" in text
    j = next(line for line in spread_table(both, "square", ["cost.J_eq20_m2"]).splitlines()
             if line.startswith("J_eq20"))
    st = seeds_spread(both, "LQR")["square"]["values"]["cost.J_eq20_m2"]
    assert f"{st['mean']:.3g} +- {st['std']:.3g}" in j


def test_reduction_chart_has_error_bars_for_both(both):
    fig = spread_reduction_figure(both)
    labels = fig.legends[0].get_texts()
    shown = [t.get_text() for t in labels]
    assert "ABCF, mean over 2 seeds" in shown and "LQR, mean over 2 seeds" in shown
    ax = fig.axes[0]
    bars = [c for c in ax.containers if type(c).__name__ == "ErrorbarContainer"]
    assert len(bars) == 2  # one per group
    pages = comparison_pages(both)
    assert sum(1 for p in pages if p.axes) == 1 + 2 * 2  # the chart, two figures a case
    for page in pages:
        assert overflowing_text(page) == [], page


def test_cli_json_and_csv_carry_both_spreads(folders, tmp_path, capsys):
    abcf, lqr = folders
    out = tmp_path / "cmp"
    assert main(["--abc", str(abcf), "--lqr", str(lqr), "--case", "square", "--duration", "1.0",
                 "--no-pdf", "--quiet", "--start", "zero", "--out", str(out)]) == 0
    data = json.loads((out / "comparison.json").read_text())
    assert set(data) >= {"abcf_over_seeds", "lqr_over_seeds"}
    sp = data["lqr_over_seeds"]["square"]
    v = [data["metrics"]["square"][f"LQR s{s}"]["cost"]["J_eq20_m2"] for s in LQR_SEEDS]
    assert sp["seeds"] == list(LQR_SEEDS) and sp["values"]["cost.J_eq20_m2"]["max"] == max(v)
    assert [c["name"] for c in data["contenders"]][-3:] == ["LQR s0", "LQR s2", "LQR-Bryson"]
    rows = list(csv.DictReader(io.StringIO((out / "comparison.csv").read_text())))
    mean = next(r for r in rows if r["contender"] == "LQR mean over seeds")
    assert float(mean["cost.J_eq20_m2"]) == pytest.approx(pystats.fmean(v), rel=1e-15)
    std = next(r for r in rows if r["contender"] == "ABCF reduction_vs_passive std over seeds")
    assert float(std["cost.J_eq20_m2"]) == data["abcf_over_seeds"]["square"][
        "reduction_vs_passive"]["cost.J_eq20_m2"]["std"]
    assert "LQR mean +- std" in capsys.readouterr().out


def test_lqr_seeds_alone_beside_table3(folders):
    _, lqr = folders
    result = compare(default_contenders(lqr_file=lqr), default_cases(1.0, names=("square",)))
    assert result.names == ("passive", "ABCF", "LQR s0", "LQR s2", "LQR-Bryson")
    assert [g.label for g in seeds_groups(result)] == ["LQR"]
    table = spread_table(result, "square")
    assert "LQR mean +- std" in table and "ABCF mean +- std" not in table
    assert np.isfinite(seeds_spread(result, "LQR")["square"]["values"]["cost.J_eq20_m2"]["std"])


@pytest.mark.parametrize("option,which,message", [
    ("--abc", 1, "holds tuned LQR seeds"), ("--lqr", 0, "holds ABCF seeds, not a tuned LQR"),
])
def test_a_seeds_folder_of_the_other_controller_is_refused(folders, tmp_path, capsys, option,
                                                           which, message):
    from model.workbench.cli import run_main
    folder = folders[which]
    assert run_main(main, [option, str(folder), "--case", "square", "--duration", "1.0",
                           "--no-pdf", "--quiet", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: {option} {folder}:") and message in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
