"""python -m tuning.pareto: one-line errors, --help, reproducibility by seed, overlay and plot."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from model.workbench.cli import run_main
from tuning.costs import TERM_NAMES
from tuning.pareto.cli import main
from tests.cli import signal_when

ROOT = Path(__file__).resolve().parents[3]

SMALL = ["--budget", "16", "--pop-size", "8", "--horizon", "1.5", "--quiet", "--workers", "2"]


@pytest.mark.parametrize("args,match", [
    (["--objectives", "ise,comfort"], "objective"),
    (["--objectives", "ise"], "at least two objectives"),
    (["--budget", "4", "--pop-size", "8"], "less than one generation"),
    (["--roads", "square,bump", "--budget", "25"], "multiple of 2"),
    (["--roads", "moon"], "training road"),
    (["--pop-size", "2"], "pop_size"),
    (["--controller", "abcf", "--force-bound", "300"], "force_bound applies to controller 'lqr'"),
    (["--scheduler", "tcp://127.0.0.1:1"], "give --seeds too"),
])
def test_bad_input_is_one_line_and_exit_2(args, match, capsys, tmp_path):
    code = run_main(main, args + ["--out", str(tmp_path / "x"), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and err[0].startswith("error: ")
    assert match in err[0]
    assert not (tmp_path / "x").exists()


@pytest.mark.slow
def test_help_lists_objectives_and_their_definitions():
    """Also the smoke test of ``python -m tuning.pareto``."""
    text = subprocess.run([sys.executable, "-m", "tuning.pareto", "--help"], capture_output=True,
                          text=True, check=True, cwd=ROOT, timeout=120,
                          env={**os.environ, "PYTHONPATH": str(ROOT)}).stdout
    text = " ".join(text.split())  # argparse wraps lines
    for name in TERM_NAMES:
        assert f"{name} = " in text
    assert "Wk-weighted" in text and "A_p P_s" in text


def test_same_seed_same_front_overlay_and_plot_command(tmp_path, capsys):
    a, b, c = tmp_path / "a", tmp_path / "b", tmp_path / "c"
    assert run_main(main, SMALL + ["--seed", "2", "--out", str(a)]) == 0
    assert run_main(main, SMALL + ["--seed", "2", "--out", str(b)]) == 0
    fa, fb = (json.loads((p / "pareto.json").read_text()) for p in (a, b))
    assert fa["front"] == fb["front"] and fa["counts"] == fb["counts"]
    assert (a / "pareto.csv").read_bytes() == (b / "pareto.csv").read_bytes()
    assert fa["paper"]["terms"]["ise"] > 0
    # the LQR with the ABCF front overlaid
    assert run_main(main, SMALL + ["--controller", "lqr", "--out", str(c), "--overlay",
                                   str(a / "pareto.json")]) == 0
    assert (c / "pareto.png").read_bytes()[:4] == b"\x89PNG"
    assert json.loads((c / "pareto.json").read_text())["controller"] == "lqr"
    out = tmp_path / "both.pdf"
    assert run_main(main, ["plot", str(a / "pareto.json"), str(c), "--out", str(out),
                           "--objectives", "ise,travel"]) == 0
    assert out.read_bytes()[:4] == b"%PDF"
    capsys.readouterr()
    assert run_main(main, ["plot", str(tmp_path / "none.json"), "--out", str(out)]) == 2
    assert "no Pareto file" in capsys.readouterr().err
    # every text of the plot fits its page, overlaid and projected, linear and log
    from model.workbench.figures import overflowing_text
    from tuning.pareto.files import load_pareto
    from tuning.pareto.plot import pareto_figure
    fronts = [load_pareto(a / "pareto.json"), load_pareto(c / "pareto.json")]
    for objectives, log in ((None, False), (("ise", "travel"), True)):
        assert overflowing_text(pareto_figure(fronts, objectives, log=log)) == []
    # each controller's front in its colour of every figure, in whatever order
    from matplotlib.colors import to_hex
    from model.workbench.figures import CONTENDER_COLOURS

    def colours(fig):
        return {ln.get_label().split()[0]: to_hex(ln.get_color())
                for ln in fig.axes[0].get_lines() if "front" in ln.get_label()}

    expected = {"ABCF": to_hex(CONTENDER_COLOURS["ABCF"]), "LQR": to_hex(CONTENDER_COLOURS["LQR"])}
    assert colours(pareto_figure(fronts)) == colours(pareto_figure(fronts[::-1])) == expected


def test_resume_by_command_line_after_an_interrupted_run(tmp_path, capsys):
    """A finished run resumed replays everything and rewrites the same front."""
    out = tmp_path / "r"
    assert run_main(main, SMALL + ["--out", str(out)]) == 0
    first = (out / "pareto.csv").read_bytes()
    assert run_main(main, SMALL + ["--out", str(out), "--resume"]) == 0
    assert (out / "pareto.csv").read_bytes() == first
    doc = json.loads((out / "pareto.json").read_text())
    assert doc["counts"]["replayed_generations"] == 2 and doc["counts"]["processes"] == 2
    capsys.readouterr()
    assert run_main(main, SMALL + ["--out", str(out), "--resume", "--seed", "5"]) == 2
    assert "seed is 5 here but 0 in the checkpoint" in capsys.readouterr().err


def test_seeds_run_into_seed_folders_with_an_overlay_of_all(tmp_path):
    out = tmp_path / "s"
    assert run_main(main, SMALL + ["--seeds", "0,1", "--out", str(out), "--log"]) == 0
    docs = [json.loads((out / f"seed_{s}" / "pareto.json").read_text()) for s in (0, 1)]
    assert [d["seed"] for d in docs] == [0, 1] and docs[0]["front"] != docs[1]["front"]
    assert (out / "pareto_seeds.png").read_bytes()[:4] == b"\x89PNG"
    # killed (kill -9) while seed 1 had no checkpoint yet: --resume replays seed 0 and runs
    # seed 1 afresh, to the same front
    shutil.rmtree(out / "seed_1")
    assert run_main(main, SMALL + ["--seeds", "0,1", "--out", str(out), "--resume"]) == 0
    again = [json.loads((out / f"seed_{s}" / "pareto.json").read_text()) for s in (0, 1)]
    assert [d["front"] for d in again] == [d["front"] for d in docs]
    assert [d["counts"]["processes"] for d in again] == [2, 1]


def test_a_second_run_into_a_locked_folder_is_refused(tmp_path, capsys):
    from model.workbench.outputs import FolderLock
    out = tmp_path / "busy"
    with FolderLock(out):
        assert run_main(main, SMALL + ["--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "in use by another run" in err[0]
    assert not (out / "pareto.json").exists()


@pytest.mark.parametrize("damage,match", [
    (lambda p: p.write_text(p.read_text().replace('"generations"', '"generationz"', 1)),
     "digest"),
    (lambda p: p.write_bytes(p.read_bytes()[:200]), "not JSON"),
    (lambda p: (p.unlink(), p.mkdir()), "is a folder"),
    (lambda p: p.write_text("null"), "checkpoint"),
])
def test_a_damaged_checkpoint_is_refused_in_one_line(damage, match, tmp_path, capsys):
    from tuning.pareto.run import CHECKPOINT_NAME
    out = tmp_path / "run"
    assert run_main(main, SMALL + ["--out", str(out)]) == 0
    before = (out / "pareto.json").read_bytes()
    damage(out / CHECKPOINT_NAME)
    capsys.readouterr()
    assert run_main(main, SMALL + ["--out", str(out), "--resume"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and match in err[0], err
    assert (out / "pareto.json").read_bytes() == before  # the finished run's files untouched


@pytest.mark.slow
def test_sigterm_leaves_a_checkpoint_and_the_resume_equals_an_uninterrupted_run(tmp_path):
    """SIGTERM is sent as soon as the first checkpoint is written."""
    from tuning.pareto.run import CHECKPOINT_NAME
    args = ["--budget", "480", "--pop-size", "8", "--horizon", "1.5", "--quiet",
            "--workers", "1"]
    cut, whole = tmp_path / "cut", tmp_path / "whole"
    code, err = signal_when("tuning.pareto", [*args, "--out", str(cut)],
                            lambda: (cut / CHECKPOINT_NAME).exists())
    assert code == 143, err
    assert "interrupted at generation" in err and "--resume" in err and "Traceback" not in err
    assert main([*args, "--out", str(cut), "--resume"]) == 0
    assert main([*args, "--out", str(whole)]) == 0
    assert (cut / "pareto.csv").read_bytes() == (whole / "pareto.csv").read_bytes()


def test_pick_writes_a_point_the_comparison_takes(tmp_path, capsys):
    import numpy as np

    from analysis.compare import main as compare_main
    from tuning.results import read_lqr_result, read_result
    a, c = tmp_path / "a", tmp_path / "c"
    assert run_main(main, SMALL + ["--out", str(a)]) == 0
    assert run_main(main, SMALL + ["--controller", "lqr", "--out", str(c)]) == 0
    fa, fc = (json.loads((p / "pareto.json").read_text()) for p in (a, c))
    best = int(np.argmin([p["terms"]["seat_wk"] for p in fa["front"]]))
    assert run_main(main, ["pick", str(a), "--min", "seat_wk", "--out", str(tmp_path / "pa")]) == 0
    got = read_result(tmp_path / "pa" / "abc_result.json")
    np.testing.assert_array_equal(got.centres, np.array(fa["front"][best]["centres"]))
    assert got.data["source"]["index"] == best and got.data["source"]["kind"] == "Pareto point"
    assert run_main(main, ["pick", str(c / "pareto.json"), "--index", "0", "--out",
                           str(tmp_path / "pl")]) == 0
    lq = read_lqr_result(tmp_path / "pl" / "abc_result.json")
    assert lq.weights == fc["front"][0]["weights"] and lq.force_bound == 500.0
    lone = tmp_path / "lone" / "pareto.json"  # no manifest: the bounds still hold
    lone.parent.mkdir()
    name = next(iter(fc["front"][0]["weights"]))
    fc["front"][0]["weights"][name] = 1e30
    lone.write_text(json.dumps(fc))
    capsys.readouterr()
    assert run_main(main, ["pick", str(lone), "--index", "0", "--out", str(tmp_path / "pz")]) == 2
    assert capsys.readouterr().err.startswith(
        f"error: Pareto file {lone}: point 0 has LQR weight {name} = 1e+30, outside the run's "
        "bounds ")
    capsys.readouterr()
    # the comparison takes both: the picked ABCF beside the Table 3 one, the picked LQR
    out = tmp_path / "cmp"
    assert compare_main(["--abc-also", str(tmp_path / "pa" / "abc_result.json"), "--lqr",
                         str(tmp_path / "pl" / "abc_result.json"), "--case", "bump",
                         "--duration", "0.6", "--no-pdf", "--quiet", "--out", str(out)]) == 0
    names = list(json.loads((out / "comparison.json").read_text())["metrics"]["bump"])
    assert names == ["passive", "ABCF", "ABCF (pa)", "LQR", "LQR-Bryson"]
    capsys.readouterr()
    assert run_main(main, ["pick", str(a), "--index", "9999", "--out", str(tmp_path / "px")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--index must be an integer in 0.." in err[0], err
    from tuning.pareto.files import write_pick  # the library names its argument
    with pytest.raises(ValueError, match=r"^index must be an integer in 0\.\."):
        write_pick(a, tmp_path / "py", index=9999)
    with pytest.raises(ValueError, match="^give index or minimum"):
        write_pick(a, tmp_path / "py")
    for args, msg in ((["--index", "0", "--min", "ise"], "not allowed with argument"),
                      ([], "one of the arguments --index --min is required")):
        with pytest.raises(SystemExit) as exc:  # argparse: usage and one error line, exit 2
            main(["pick", str(a)] + args + ["--out", str(tmp_path / "px")])
        assert exc.value.code == 2 and msg in capsys.readouterr().err


@pytest.mark.parametrize("argv,line", [
    (["--budget", "0"], "error: --budget: '0' is below 1 (expected an integer >= 1)"),
    (["--seed", "1.5"], "error: --seed: '1.5' is not an integer (expected an integer >= 0)"),
    (["--horizon", "x"], "error: --horizon: 'x' is not a number"),
    (["--robust-stat", "median"], "error: --robust-stat: invalid choice: 'median' "
                                  "(expected one of mean, max)"),
    (["plot", "a.json"], "error: --out: not given (required) "
                         "(see python -m tuning.pareto plot --help)"),
    (["pick", "a.json", "--index", "1.5", "--out", "x"],
     "error: --index: '1.5' is not an integer (expected an integer, such as 12)"),
    (["pick", "a.json", "--min", "nosuch", "--out", "x"], "error: --min: invalid choice: "
                                                          "'nosuch' (expected one of "),
    (["plot", "a.json", "--out", ""], "error: --out must not be empty: give a .png or .pdf file"),
    (["pick", "a.json", "--index", "0", "--out", ""], "error: --out is empty: give a folder"),
])
def test_option_errors_are_one_line_without_usage(capsys, argv, line):
    from tests.cli import option_error
    assert option_error(main, argv, capsys).startswith(line)


@pytest.fixture(scope="module")
def one_run(tmp_path_factory):
    """The folder of one small run (copied, never changed, by each test)."""
    out = tmp_path_factory.mktemp("front") / "run"
    assert run_main(main, SMALL + ["--out", str(out)]) == 0
    return out


@pytest.fixture(scope="module")
def one_front(one_run):
    """The pareto.json of one small run (read, edited and written back by each test)."""
    return json.loads((one_run / "pareto.json").read_text())


def _edit(doc, edit):
    doc = json.loads(json.dumps(doc))
    edit(doc)
    return doc


@pytest.mark.parametrize("edit,message", [
    (lambda d: d.update(settings=None), "field 'settings' must be an object, got null"),
    (lambda d: d.pop("settings"), "field 'settings' is missing"),
    (lambda d: d.update(seed=None), "field 'seed' must be an integer, got null"),
    (lambda d: d.update(budget=[16]), "field 'budget' must be an integer, got a list"),
    (lambda d: d["settings"].update(tuning=[1]), "settings: field 'tuning' must be an object, "
                                                 "got a list"),
    (lambda d: d["settings"]["pareto"].update(training="square"),
     "settings.pareto: field 'training' must be an object, got a string"),
    (lambda d: d.update(controller=7), "field 'controller' must be a string, got an integer"),
    (lambda d: d.update(front="x" * 10**6), "front must be a list of points"),
])
def test_pick_and_plot_of_a_mistyped_front_are_one_line_naming_the_field(
        one_front, tmp_path, capsys, edit, message):
    path = tmp_path / "pareto.json"
    path.write_text(json.dumps(_edit(one_front, edit)))
    for argv in (["pick", str(path), "--index", "0", "--out", str(tmp_path / "p")],
                 ["plot", str(path), "--out", str(tmp_path / "f.png")]):
        capsys.readouterr()
        assert run_main(main, argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("error: ") and message in err[0], err
        assert str(path) in err[0] and len(err[0]) < 600
    assert not (tmp_path / "p" / "abc_result.json").exists() and not (tmp_path / "f.png").exists()


def test_pick_and_plot_honour_the_lock_and_keep_results_of_other_settings(
        one_front, tmp_path, capsys, monkeypatch):
    from model.workbench.outputs import FolderLock
    path = tmp_path / "pareto.json"
    path.write_text(json.dumps(one_front))
    held = tmp_path / "held"
    with FolderLock(held):  # a running tuning's folder
        assert run_main(main, ["pick", str(path), "--index", "0", "--out", str(held)]) == 2
        assert run_main(main, ["plot", str(path), "--out", str(held / "f.png")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all("is in use by another run" in e for e in err)
    assert list(held.iterdir()) == [held / ".lock"]
    out = tmp_path / "p"
    assert run_main(main, ["pick", str(path), "--index", "0", "--out", str(out)]) == 0
    before = (out / "abc_result.json").read_bytes()
    capsys.readouterr()
    assert run_main(main, ["pick", str(path), "--min", "ise", "--out", str(out)]) == 2
    assert "--overwrite" in capsys.readouterr().err
    assert (out / "abc_result.json").read_bytes() == before
    assert run_main(main, ["pick", str(path), "--min", "ise", "--overwrite", "--out",
                           str(out)]) == 0
    monkeypatch.chdir(tmp_path)  # a bare file name goes under reports/, not the current folder
    assert run_main(main, ["plot", str(path), "--out", "fronts.png"]) == 0
    assert (tmp_path / "reports" / "fronts.png").is_file() and not (tmp_path / "fronts.png").exists()


def test_a_deeply_nested_or_fifo_front_is_one_line(tmp_path, capsys):
    from tests.guards import within
    deep = tmp_path / "deep.json"
    deep.write_text('{"a": ' + "[" * 50_000 + "]" * 50_000 + "}")
    fifo = tmp_path / "fifo.json"
    os.mkfifo(fifo)
    for path, message in ((deep, "is nested 50001 levels deep"),
                          (fifo, "is not a regular file (a pipe)")):
        capsys.readouterr()
        assert within(30, lambda: run_main(main, ["pick", str(path), "--index", "0", "--out",
                                                  str(tmp_path / "p")])) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert err == [f"error: Pareto file {path} {message}" + err[0].split(message, 1)[1]]


def test_pick_of_a_front_without_its_tuning_settings_is_one_line(one_front, tmp_path, capsys):
    """plot needs no settings.tuning (the published summaries read such fronts); pick does."""
    path = tmp_path / "pareto.json"
    path.write_text(json.dumps(_edit(one_front, lambda d: d["settings"].pop("tuning"))))
    assert run_main(main, ["plot", str(path), "--out", str(tmp_path / "f.png")]) == 0
    capsys.readouterr()
    assert run_main(main, ["pick", str(path), "--index", "0", "--out", str(tmp_path / "p")]) == 2
    assert capsys.readouterr().err == f"error: Pareto file {path} settings: field 'tuning' is missing\n"


def _refused(argv, capsys):
    capsys.readouterr()
    assert run_main(main, argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and "Traceback" not in err[0], err
    return err[0]


@pytest.mark.parametrize("edit", [
    lambda d: d["front"][0]["centres"][0].__setitem__(1, 1e9),
    lambda d: d["front"][0]["terms"].update(ise=0.001),
])
def test_a_front_edited_after_its_run_is_refused_by_its_manifest(one_run, tmp_path, capsys, edit):
    import shutil

    from tuning.pareto.files import MANIFEST_NAME
    manifest = json.loads((one_run / MANIFEST_NAME).read_text())
    assert manifest["complete"] and set(manifest["files"]) == {"pareto.json", "pareto.csv"}
    run = tmp_path / "run"
    shutil.copytree(one_run, run)
    doc = json.loads((run / "pareto.json").read_text())
    (run / "pareto.json").write_text(json.dumps(_edit(doc, edit)))
    for argv in (["pick", str(run), "--index", "0", "--out", str(tmp_path / "p")],
                 ["plot", str(run / "pareto.json"), "--out", str(tmp_path / "f.png")]):
        line = _refused(argv, capsys)
        assert line == (f"error: Pareto file {run / 'pareto.json'} is refused: {run}: pareto.json "
                        f"does not belong to the result set recorded in {MANIFEST_NAME} (a run "
                        "was interrupted while writing, or the file was changed); rerun or "
                        "restore the folder")
    assert not (tmp_path / "p" / "abc_result.json").exists() and not (tmp_path / "f.png").exists()


def test_a_lone_front_without_a_manifest_is_read_but_centres_out_of_bounds_are_refused(
        one_front, tmp_path, capsys):
    """A pareto.json without a manifest beside it (written before the manifest, or a copy) is
    read on its own; pick still checks the point's centres against the run's bounds."""
    path = tmp_path / "pareto.json"
    path.write_text(json.dumps(_edit(one_front, lambda d: d["front"][0]["terms"].update(ise=0.5))))
    assert run_main(main, ["pick", str(path), "--index", "0", "--out", str(tmp_path / "p")]) == 0
    path.write_text(json.dumps(_edit(one_front,
                                     lambda d: d["front"][0]["centres"][2].__setitem__(4, 1e9))))
    assert _refused(["pick", str(path), "--index", "0", "--out", str(tmp_path / "q")], capsys) \
        == (f"error: Pareto file {path}: point 0 has centre c5 of controller 3 = 1e+09 N, outside "
            "the run's bounds -500 .. 500 N: the file was edited or damaged")
    path.write_text(json.dumps(_edit(one_front,
                                     lambda d: d["front"][0]["centres"][0].__setitem__(0, "nan"))))
    assert "point 0 has centres that are NaN or infinite" in _refused(
        ["pick", str(path), "--index", "0", "--out", str(tmp_path / "q")], capsys)
    assert not (tmp_path / "q" / "abc_result.json").exists()


def test_an_empty_front_is_neither_plotted_nor_picked(one_front, tmp_path, capsys):
    path = tmp_path / "pareto.json"
    path.write_text(json.dumps(_edit(one_front, lambda d: d.update(front=[]))))
    assert _refused(["plot", str(path), "--out", str(tmp_path / "f.png")], capsys) == (
        f"error: Pareto file {path}: the front holds no point (every candidate was rejected); "
        "there is nothing to plot")
    for how in (["--index", "0"], ["--min", "ise"]):
        assert _refused(["pick", str(path), *how, "--out", str(tmp_path / "p")], capsys) == (
            f"error: Pareto file {path}: the front holds no point (every candidate was "
            "rejected); there is nothing to pick")
    assert not (tmp_path / "f.png").exists() and not (tmp_path / "p" / "abc_result.json").exists()
