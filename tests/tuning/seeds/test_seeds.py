"""Seeds runs: parsing, each seed as its single run, the summary against its files, resume, lock."""

import json
import shutil
import statistics as pystats
from pathlib import Path

import numpy as np
import pytest
from scipy.io import loadmat

from model.workbench.outputs import FolderLock
from model.parameters import Parameters
from tuning.job import run_into_folder
from tuning.results import read_result
from tuning.result_kinds import result_kind
from tuning.seeds.run import run_seeds, seed_status
from tuning.seeds.summary import read_seeds
from model.workbench.cli import parse_seeds
from tuning.seeds.report import seeds_report_pages
from tuning.settings import TuningSettings
from tests.cli import run_in_process, signal_when

ROOT = Path(__file__).resolve().parents[3]

SMALL = TuningSettings(n_food=2, cycles=1, periods=0.5)
SEEDS = (0, 2, 3)


@pytest.mark.parametrize("text,seeds", [
    ("0-4", (0, 1, 2, 3, 4)), ("0,2,7", (0, 2, 7)), ("0-2,5", (0, 1, 2, 5)),
    (" 3 ", (3,)), ("5,1-2,2", (1, 2, 5)), ("4-4", (4,)),
])
def test_parse_seeds(text, seeds):
    assert parse_seeds(text) == seeds


@pytest.mark.parametrize("text,message", [
    ("", "is empty"), ("a", "bad entry 'a'"), ("1-", "bad entry '1-'"), ("-1", "bad entry"),
    ("1,,2", "bad entry ''"), ("4-2", "runs backwards; write 2-4"), ("1-2-3", "bad entry"),
    ("0-20000", "more than 10000 seeds"), ("1.5", "bad entry '1.5'"), ("²", "bad entry"),
])
def test_parse_seeds_refuses_bad_text(text, message):
    with pytest.raises(ValueError, match="--seeds") as info:
        parse_seeds(text)
    assert message in str(info.value)


@pytest.mark.parametrize("args,message", [
    (["--seeds", "0-x"], "error: --seeds '0-x': bad entry '0-x'"),
    (["--seeds", "0-2", "--seed", "3"], "error: give --seed or --seeds, not both"),
])
def test_cli_bad_seeds_is_one_line(args, message, capsys):
    from tuning.abc import main
    res = run_in_process(main, [*args, "--quiet"], capsys)
    assert res.returncode == 2 and message in res.stderr and "Traceback" not in res.stderr


@pytest.fixture(scope="module")
def seeds_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("seeds") / "run"
    seen = []
    # without PDFs (5 s of CPU each): the LQR seeds test writes them
    # (tests/tuning/seeds/test_seeds_lqr.py); the pages are checked below
    run = run_seeds(out, SMALL, seeds=SEEDS, processes=2, command="test", pdf=False,
                    on_seed=lambda s, how: seen.append((s, how)))
    return out, run, seen


def test_each_seed_is_its_single_run_bit_for_bit(seeds_run, tmp_path, short_loop):
    out, run, seen = seeds_run
    assert sorted(seen) == [(s, "ran") for s in SEEDS] and run.ran == SEEDS and run.kept == ()
    for s in (0, 3):
        single, _ = run_into_folder(tmp_path / f"single_{s}", TuningSettings(
            n_food=2, cycles=1, periods=0.5, seed=s), workers=2, pdf=False, loop=short_loop)
        a = json.loads((out / f"seed_{s}" / "abc_result.json").read_text())
        b = json.loads((tmp_path / f"single_{s}" / "abc_result.json").read_text())
        for key in ("centres_table3_layout", "history_best_cost", "tuned_ise", "passive_ise",
                    "improvement_over_passive", "paper_table3_in_this_loop", "settings",
                    "parameters", "seed"):
            assert a[key] == b[key], key
        assert a["stats"]["closed_loop_simulations"] == b["stats"]["closed_loop_simulations"]
        assert a["command"] == f"test [seed {s}]"


def test_summary_statistics_equal_those_of_the_per_seed_files(seeds_run):
    out, run, _ = seeds_run
    summary = json.loads((out / "seeds_summary.json").read_text())
    per_seed = [json.loads((out / f"seed_{s}" / "abc_result.json").read_text())
                for s in SEEDS]
    assert summary["seeds"] == list(SEEDS) and summary["failed_seeds"] == []
    names = list(per_seed[0]["improvement_over_passive"]["outputs"])
    assert list(summary["outputs"]) == names and "roll" in names
    for n in names:
        for m in ("ise_reduction", "peak_reduction", "ise", "peak"):
            v = [r["improvement_over_passive"]["outputs"][n][m] for r in per_seed]
            st = summary["outputs"][n][m]
            assert st["mean"] == pytest.approx(pystats.fmean(v), rel=1e-12, abs=1e-15)
            assert st["std"] == pytest.approx(pystats.stdev(v), rel=1e-9, abs=1e-15)
            assert (st["min"], st["max"]) == (min(v), max(v))
    centres = np.array([r["centres_table3_layout"] for r in per_seed])  # seeds x 7 x 5
    np.testing.assert_allclose(summary["centres_table3_layout"]["mean"], centres.mean(0),
                               rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(np.array(summary["centres"]["std"]).T,
                               [[pystats.stdev(centres[:, k, i]) for i in range(5)]
                                for k in range(7)], rtol=1e-9, atol=1e-9)
    for n, st in summary["rest_offset"].items():
        v = [r["improvement_over_passive"]["rest_offset"][n] for r in per_seed]
        assert (st["min"], st["max"]) == (min(v), max(v))
    # the loader checks the same, and gives the per-seed results
    loaded = read_seeds(out)
    assert loaded.seeds == SEEDS and set(loaded.results) == set(SEEDS)
    np.testing.assert_array_equal(loaded.results[2].centres,
                                  read_result(out / "seed_2" / "abc_result.json").centres)
    # CSV and MAT carry the same numbers
    rows = (out / "seeds_summary.csv").read_text().splitlines()
    assert rows[0] == "quantity,mean,std,min,max,seed_0,seed_2,seed_3"
    z = next(r for r in rows if r.startswith("z_s1.ise_reduction,")).split(",")
    assert float(z[1]) == summary["outputs"]["z_s1"]["ise_reduction"]["mean"]
    assert [float(x) for x in z[5:]] == [
        r["improvement_over_passive"]["outputs"]["z_s1"]["ise_reduction"] for r in per_seed]
    mat = loadmat(out / "seeds_summary.mat")
    assert mat["centres"].shape == (3, 7, 5) and mat["ise_reduction"].shape == (3, len(names))
    np.testing.assert_array_equal(mat["centres"], centres)
    assert (out / "seeds_manifest.json").is_file() and not (out / "seeds_report.pdf").exists()


def test_result_kind_tells_a_seeds_folder_from_a_file(seeds_run, tmp_path):
    out, _, _ = seeds_run
    assert result_kind(out) == "seeds"
    assert result_kind(out / "seed_0" / "abc_result.json") == "result"
    assert result_kind(tmp_path) == "result" and result_kind(tmp_path / "none.json") == "result"
    with pytest.raises(ValueError, match="holds no seeds_summary.json"):
        read_seeds(tmp_path)


def test_loader_refuses_a_summary_that_does_not_match_its_seeds(seeds_run, tmp_path):
    out, _, _ = seeds_run
    copy = tmp_path / "copy"
    shutil.copytree(out, copy)
    # a seed's result replaced by another run's (its own set complete): digest differs
    other = tmp_path / "other"
    run_into_folder(other, TuningSettings(n_food=2, cycles=1, periods=0.5, seed=9), workers=1,
                    pdf=False)
    shutil.rmtree(copy / "seed_2")
    shutil.copytree(other, copy / "seed_2")
    with pytest.raises(ValueError, match="digest differs"):
        read_seeds(copy)
    # a summary edited (and its manifest re-made so the set itself is intact)
    copy2 = tmp_path / "copy2"
    shutil.copytree(out, copy2)
    data = json.loads((copy2 / "seeds_summary.json").read_text())
    data["outputs"]["z_s1"]["ise_reduction"]["mean"] += 1e-9
    from model.workbench.outputs import write_file_set
    files = {n: (copy2 / n).read_bytes() for n in ("seeds_summary.csv", "seeds_summary.mat")}
    files["seeds_summary.json"] = json.dumps(data).encode()
    write_file_set(copy2, files, "seeds_manifest.json")
    with pytest.raises(ValueError, match="'outputs' does not match the per-seed files"):
        read_seeds(copy2)
    # a file of the set changed behind the manifest
    (copy2 / "seeds_summary.csv").write_text("x")
    with pytest.raises(ValueError, match="refused"):
        read_seeds(copy2)


def test_resume_keeps_finished_seeds_and_runs_the_others(seeds_run, tmp_path):
    out, run, _ = seeds_run
    copy = tmp_path / "resume"
    shutil.copytree(out, copy)
    kept = (copy / "seed_0" / "abc_result.json").read_bytes()
    for name in ("abc_result.json", "abc_manifest.json", "centres.csv", "abc_result.mat",
                 "abc_report.pdf"):
        (copy / "seed_3" / name).unlink(missing_ok=True)  # as if killed before its result set
    shutil.rmtree(copy / "seed_2")  # seed 2 as if killed before its first checkpoint
    assert seed_status(copy / "seed_3", SMALL, Parameters(), 3) == "checkpoint"
    assert seed_status(copy / "seed_0", SMALL, Parameters(), 0) == "finished"
    assert seed_status(copy / "seed_0", SMALL, Parameters(), 1) == "checkpoint"  # another seed
    assert seed_status(tmp_path / "nothing", SMALL, Parameters(), 0) == "empty"
    seen = []
    again = run_seeds(copy, SMALL, seeds=SEEDS, processes=2, resume=True, command="test",
                      pdf=False, on_seed=lambda s, how: seen.append((s, how)))
    assert again.kept == (0,) and again.ran == (2, 3)
    assert sorted(seen) == [(0, "kept"), (2, "ran"), (3, "ran")]
    assert (copy / "seed_0" / "abc_result.json").read_bytes() == kept
    a = json.loads((out / "seeds_summary.json").read_text())
    b = json.loads((copy / "seeds_summary.json").read_text())
    assert a["outputs"] == b["outputs"] and a["centres"] == b["centres"]
    # a resume with other settings runs every seed again and is refused by the checkpoints
    with pytest.raises(ValueError, match="seed 0: resume refused: cycles is 2 here but 1"):
        run_seeds(copy, TuningSettings(n_food=2, cycles=2, periods=0.5), seeds=(0,),
                  processes=1, resume=True)


def test_the_folder_lock_holds_on_out(tmp_path):
    out = tmp_path / "locked"
    with FolderLock(out):
        with pytest.raises(ValueError, match="in use by another run"):
            run_seeds(out, SMALL, seeds=(0,), processes=1)
    assert not (out / "seed_0").exists()


def test_seeds_report_pages_fit(seeds_run):
    from model.workbench.figures import overflowing_text
    out, run, _ = seeds_run
    pages = seeds_report_pages(run.result.summary, run.result.results)
    assert len(pages) == 3
    for fig in pages:
        assert overflowing_text(fig) == []


@pytest.mark.slow
def test_sigterm_stops_every_seed_at_a_checkpoint_and_resume_finishes(tmp_path, capsys):
    """SIGTERM is sent as soon as the first seed has written a checkpoint."""
    from tuning.abc import main
    out = tmp_path / "killed"
    args = ["--seeds", "0-2", "--workers", "2", "--food-sources", "6", "--cycles", "40",
            "--no-pdf", "--quiet", "--out", str(out)]
    code, err = signal_when("tuning.abc", [*args],
                            lambda: (out / "seed_0" / "checkpoint.json").exists())
    assert code == 143, err
    assert "continue with --resume" in err and "Traceback" not in err
    assert not (out / "seeds_summary.json").exists()
    res = run_in_process(main, [*args, "--resume"], capsys)
    assert res.returncode == 0, res.stderr
    loaded = read_seeds(out)
    assert loaded.seeds == (0, 1, 2)
    assert any(r.data["processes"] == 2 for r in loaded.results.values())  # one was resumed
