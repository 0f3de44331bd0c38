"""Seeds runs of the tuned LQR (``--controller lqr --seeds``): summary, loader, resume, CLI."""

import json
import shutil
import statistics as pystats

import numpy as np
import pytest
from scipy.io import loadmat

from model.controllers.abcf import ClosedLoopSettings
from model.workbench.outputs import write_file_set
from tests.workers import tasks_in_this_process
from tuning.abc import main
from tuning.results import AbcResult, LqrResult, read_lqr_result
from tuning.seeds.report import seeds_report_pages, seeds_summary_text
from tuning.seeds.run import run_seeds
from tuning.seeds.summary import read_seeds, seeds_controller
from tuning.settings import TuningSettings

SMALL = TuningSettings(controller="lqr", mode="joint", n_food=2, cycles=1, periods=0.5)
SEEDS = (0, 2)


@pytest.fixture(scope="module")
def lqr_seeds(tmp_path_factory):
    out = tmp_path_factory.mktemp("lqr_seeds") / "run"
    with tasks_in_this_process():
        run = run_seeds(out, SMALL, seeds=SEEDS, processes=2, command="test")
    return out, run


def _per_seed(out):
    return [json.loads((out / f"seed_{s}" / "abc_result.json").read_text()) for s in SEEDS]


def test_summary_statistics_equal_those_of_the_per_seed_files(lqr_seeds):
    out, run = lqr_seeds
    summary = json.loads((out / "seeds_summary.json").read_text())
    per_seed = _per_seed(out)
    assert summary["controller"] == "lqr" and summary["schema_version"] == 2
    assert summary["seeds"] == list(SEEDS) and summary["failed_seeds"] == []
    assert summary["centres"] is None and summary["centres_table3_layout"] is None
    assert "paper_table3_in_this_loop" not in summary
    names = list(per_seed[0]["improvement_over_passive"]["outputs"])
    assert list(summary["outputs"]) == names and "roll" in names
    for n in names:
        for m in ("ise_reduction", "peak_reduction", "ise", "peak"):
            v = [r["improvement_over_passive"]["outputs"][n][m] for r in per_seed]
            st = summary["outputs"][n][m]
            assert st["mean"] == pytest.approx(pystats.fmean(v), rel=1e-12, abs=1e-15)
            assert st["std"] == pytest.approx(pystats.stdev(v), rel=1e-9, abs=1e-15)
            assert (st["min"], st["max"]) == (min(v), max(v))
    # the tuned weights in place of the centres: log10 values, every tuned weight
    wnames = list(per_seed[0]["lqr_log10_weights"])
    assert list(summary["lqr_log10_weights"]) == wnames and "force" in wnames
    for n in wnames:
        v = [r["lqr_log10_weights"][n] for r in per_seed]
        st = summary["lqr_log10_weights"][n]
        assert st["mean"] == pytest.approx(pystats.fmean(v), rel=1e-12, abs=1e-15)
        assert st["std"] == pytest.approx(pystats.stdev(v), rel=1e-9, abs=1e-15)
        assert (st["min"], st["max"]) == (min(v), max(v))
        # log10 of the largest acceptable values written beside them
        for r, x in zip(per_seed, v):
            assert 10 ** x == pytest.approx(r["lqr_weights"][n], rel=1e-12)
    # the Bryson LQR in the same loop, in place of Table 3 (the same for every seed)
    b = per_seed[0]["bryson_in_this_loop"]["outputs"]
    assert summary["bryson_in_this_loop"] == {
        n: {m: b[n][m] for m in ("ise_reduction", "peak_reduction")} for n in b}
    assert per_seed[1]["bryson_in_this_loop"]["outputs"] == b
    assert summary["force_bound_N"] == 500.0 and summary["lqr_design_model"] == "reduced"
    assert summary["settings"]["controller"] == "lqr" and "seed" not in summary["settings"]
    # CSV and MAT carry the same numbers
    rows = (out / "seeds_summary.csv").read_text().splitlines()
    assert rows[0] == "quantity,mean,std,min,max,seed_0,seed_2"
    assert not any(r.startswith("centres.") for r in rows)
    f = next(r for r in rows if r.startswith("lqr_log10_weights.force,")).split(",")
    assert float(f[1]) == summary["lqr_log10_weights"]["force"]["mean"]
    assert [float(x) for x in f[5:]] == [r["lqr_log10_weights"]["force"] for r in per_seed]
    mat = loadmat(out / "seeds_summary.mat")
    assert "centres" not in mat
    np.testing.assert_array_equal(mat["log10_weights"],
                                  [[r["lqr_log10_weights"][n] for n in wnames] for r in per_seed])
    assert mat["ise_reduction"].shape == (len(SEEDS), len(names))
    assert (out / "seeds_report.pdf").is_file() and (out / "seeds_manifest.json").is_file()


def test_the_loader_reads_an_lqr_seeds_folder_and_says_so(lqr_seeds):
    out, run = lqr_seeds
    loaded = read_seeds(out)
    assert loaded.controller == "lqr" and run.result.controller == "lqr"
    assert loaded.seeds == SEEDS
    for s in SEEDS:
        r = loaded.results[s]
        assert isinstance(r, LqrResult)
        assert r.weights == read_lqr_result(out / f"seed_{s}" / "abc_result.json").weights


def _rewrite_summary(folder, edit):
    data = json.loads((folder / "seeds_summary.json").read_text())
    edit(data)
    files = {n: (folder / n).read_bytes() for n in ("seeds_summary.csv", "seeds_summary.mat")}
    files["seeds_summary.json"] = json.dumps(data).encode()
    write_file_set(folder, files, "seeds_manifest.json")


def test_the_loader_refuses_edited_weights_or_controller(lqr_seeds, tmp_path):
    out, _ = lqr_seeds
    a = tmp_path / "a"
    shutil.copytree(out, a)
    _rewrite_summary(a, lambda d: d["lqr_log10_weights"]["force"].update(
        mean=d["lqr_log10_weights"]["force"]["mean"] + 1e-9))
    with pytest.raises(ValueError, match="'lqr_log10_weights' does not match"):
        read_seeds(a)
    b = tmp_path / "b"
    shutil.copytree(out, b)

    def as_abcf_v1(d):  # a version-1 summary is ABCF's: its LQR seeds contradict it
        d["schema_version"] = 1
        d.pop("controller")
    _rewrite_summary(b, as_abcf_v1)
    with pytest.raises(ValueError, match="says its seeds tuned abcf, but they hold lqr"):
        read_seeds(b)


def test_seeds_of_two_controllers_are_not_one_run():
    abcf = AbcResult(centres=np.zeros((5, 7)), closed_loop=ClosedLoopSettings())
    lqr = LqrResult(weights={}, force_bound=500.0)
    assert seeds_controller({0: abcf, 1: abcf}) == "abcf"
    assert seeds_controller({3: lqr}) == "lqr"
    with pytest.raises(ValueError, match=r"ABCF centres in seeds \[0\], a tuned LQR in seeds "
                                         r"\[1, 2\]"):
        seeds_controller({0: abcf, 1: lqr, 2: lqr})


def test_resume_keeps_finished_lqr_seeds_and_runs_the_others(lqr_seeds, tmp_path):
    out, _ = lqr_seeds
    copy = tmp_path / "resume"
    shutil.copytree(out, copy)
    kept = (copy / "seed_0" / "abc_result.json").read_bytes()
    for name in ("abc_result.json", "abc_manifest.json", "abc_result.mat", "abc_report.pdf"):
        (copy / "seed_2" / name).unlink()  # seed 2 as if killed before its result set
    seen = []
    with tasks_in_this_process():
        again = run_seeds(copy, SMALL, seeds=SEEDS, processes=2, resume=True, command="test",
                          on_seed=lambda s, how: seen.append((s, how)))
    assert again.kept == (0,) and again.ran == (2,)
    assert sorted(seen) == [(0, "kept"), (2, "ran")]
    assert (copy / "seed_0" / "abc_result.json").read_bytes() == kept
    a = json.loads((out / "seeds_summary.json").read_text())
    b = json.loads((copy / "seeds_summary.json").read_text())
    assert a["outputs"] == b["outputs"] and a["lqr_log10_weights"] == b["lqr_log10_weights"]


def test_seeds_report_shows_the_weights(lqr_seeds):
    from model.workbench.figures import overflowing_text
    _, run = lqr_seeds
    text = seeds_summary_text(run.result.summary)
    assert "Tuned LQR weights, log10" in text and "Bryson ISE" in text and "force" in text
    assert "Centres [N]" not in text
    pages = seeds_report_pages(run.result.summary, run.result.results)
    assert len(pages) == 3
    assert "weights" in pages[2].get_suptitle()
    for fig in pages:
        assert overflowing_text(fig) == []


def test_cli_lqr_seeds_writes_the_summary(tmp_path, capsys):
    """``--controller lqr --seeds`` runs every seed and writes the seeds' summary."""
    out = tmp_path / "x"
    with tasks_in_this_process():
        assert main(["--controller", "lqr", "--seeds", "0-1", "--cycles", "1", "--food-sources",
                     "2", "--horizon", "1.5", "--out", str(out), "--quiet", "--no-pdf"]) == 0
    printed = capsys.readouterr().out
    assert "Tuned LQR weights" in printed and "Seeds with a result: 0, 1" in printed
    assert read_seeds(out).controller == "lqr"
    assert not (out / "seeds_report.pdf").exists()
