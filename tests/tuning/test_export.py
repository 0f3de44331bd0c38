"""python -m tuning.export: C compiled with gcc against Python, JSON and .fis round trips, CLI."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from fuzzy import FuzzySettings, mamdani_function
from model.controllers.abcf import TABLE3, ClosedLoopSettings, pack_theta
from fuzzy.reference import reference_output
from model.workbench.cli import run_main
from model.workbench.outputs import verify_file_set
from tuning.controllers import (COMMAND_SIGNS, ControllerSet, controllers_record, parse_controllers,
                                read_controllers_json, table3_set)
from fuzzy.fis import COMMENT_WIDTH, fis_text
from tuning.export import (C_NAME, FIS_VARIABLE_NAMES, README_NAME, c_function, fis_names,
                           import_fis, load_controllers, main, manifest_name, write_export)

RNG = np.random.default_rng(7)
CENTRES = TABLE3 + RNG.normal(0.0, 20.0, TABLE3.shape)  # unsymmetric, unsorted in places
GAINS = np.array([[50.0, 45.0, 60.0, 55.0, 40.0], [5.0, 4.0, 6.0, 5.5, 3.0]])


def _abc_file(folder: Path, centres=CENTRES, fuzzy=None) -> Path:
    """A lone abc_result.json in the layout tuning.results reads (no manifest)."""
    fz = fuzzy or {"and_op": "prod", "implication": "prod", "defuzz": "cog", "tie_tol": 1e-9}
    data = {"schema": "abcf-suspension/abc_result", "schema_version": 1, "status": "ok",
            "command": "test", "centres_table3_layout": np.asarray(centres).T.tolist(),
            "settings": {"closed_loop": {"fuzzy": fz, "actuator": "force", "gain_e": 40.0,
                                         "gain_de": 4.0, "valve_gain": 1e-5,
                                         "compensation": True, "valve_lag": False}}}
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "abc_result.json"
    path.write_text(json.dumps(data))
    return path


def _ours(cs: ControllerSet, e: np.ndarray, de: np.ndarray) -> np.ndarray:
    f = mamdani_function(settings=cs.fuzzy)
    return np.array([float(f(e[i], de[i], cs.centres[i], cs.gains[:, i])) for i in range(5)])


@pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc")
@pytest.mark.parametrize("fuzzy", [FuzzySettings(), FuzzySettings("min", "min", "cog")],
                         ids=["prod-prod-cog", "min-min-cog"])
def test_generated_c_compiles_and_matches_python(tmp_path, fuzzy):
    cs = ControllerSet(CENTRES, GAINS, ClosedLoopSettings(fuzzy=fuzzy), "test")
    write_export(tmp_path, cs, "c")
    exe = tmp_path / "abcf"
    build = subprocess.run(["gcc", "-O2", "-std=gnu89", "-Wall", "-Wextra", "-Werror", "-o",
                            str(exe), "main.c", f"{C_NAME}.c", "-lm"], cwd=tmp_path,
                           capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    out = subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout
    assert len(out.splitlines()) == 5  # the built-in example point
    f = c_function(cs)
    for _ in range(12):
        reach = RNG.uniform(0.2, 1.6)  # saturation included
        e = RNG.uniform(-reach, reach, 5) / cs.gains[0]
        de = RNG.uniform(-reach, reach, 5) / cs.gains[1]
        args = [repr(float(v)) for v in np.concatenate([e, de])]
        res = subprocess.run([str(exe), *args], capture_output=True, text=True, check=True)
        table = np.array([[float(v) for v in line.split()] for line in res.stdout.splitlines()])
        ours = _ours(cs, e, de)
        scale = max(1.0, float(np.max(np.abs(cs.centres))))
        assert np.max(np.abs(table[:, 0] - ours)) <= 1e-12 * scale
        assert np.array_equal(table[:, 1], table[:, 0] * np.array(COMMAND_SIGNS))
        u, cmd = f(e, de)
        assert np.max(np.abs(np.asarray(u).ravel() - table[:, 0])) <= 1e-12 * scale
        # and the literal NumPy reference (independent of the CasADi formulation)
        ref = [reference_output(e[i], de[i], cs.centres[i], cs.gains[:, i], fuzzy) for i in range(5)]
        assert np.max(np.abs(np.array(ref) - table[:, 0])) <= 1e-9 * scale
    assert not (tmp_path / "controller_1.fis").exists()
    verify_file_set(tmp_path, manifest_name("c"))


def test_valve_reading_scales_the_command():
    cs = ControllerSet(CENTRES, GAINS, ClosedLoopSettings(actuator="valve", valve_gain=2e-5))
    e, de = np.full(5, 0.004), np.full(5, -0.01)
    u, cmd = (np.asarray(v).ravel() for v in c_function(cs)(e, de))
    assert np.allclose(cmd, u * np.array(COMMAND_SIGNS) * 2e-5, rtol=1e-15, atol=0)


@pytest.mark.parametrize("fuzzy", [FuzzySettings(), FuzzySettings("min", "min", "mom", 1e-7)])
def test_json_round_trip(tmp_path, fuzzy):
    cs = ControllerSet(CENTRES, GAINS, ClosedLoopSettings(fuzzy=fuzzy, actuator="valve",
                                                          valve_gain=3e-5), "mine")
    write_export(tmp_path, cs, "json")
    back = read_controllers_json(tmp_path / "controllers.json")
    assert np.array_equal(back.centres, cs.centres) and np.array_equal(back.gains, cs.gains)
    assert back.fuzzy == fuzzy
    assert (back.closed_loop.actuator, back.closed_loop.valve_gain) == ("valve", 3e-5)
    assert np.array_equal(back.theta(), pack_theta(CENTRES, GAINS))
    verify_file_set(tmp_path, manifest_name("json"))


@pytest.mark.parametrize("edit,message", [
    (lambda d: d.update(schema="other"), "not a controllers.json"),
    (lambda d: d.update(schema_version=99), "newer than this program"),
    (lambda d: d["rule_table"][0].__setitem__(0, 3), "not Table 1"),
    (lambda d: d["controllers"].pop(), "must list 5"),
    (lambda d: d["controllers"][0].update(gain_e=-1), "positive"),
    (lambda d: d["controllers"][4].update(command_sign=1), "command_sign"),
    (lambda d: d["fuzzy"].update(defuzz="centroid"), "defuzz must be one of"),
])
def test_bad_json_is_refused(edit, message):
    data = json.loads(json.dumps(controllers_record(table3_set())))
    edit(data)
    with pytest.raises(ValueError, match=message):
        parse_controllers(data, "c.json")


def test_fis_export_and_import_round_trip(tmp_path):
    cs = ControllerSet(CENTRES, GAINS, ClosedLoopSettings(fuzzy=FuzzySettings(and_op="min")))
    write_export(tmp_path, cs, "fis")
    back = import_fis([tmp_path / n for n in fis_names()])
    assert np.array_equal(back.centres, cs.centres)
    assert np.allclose(back.gains, cs.gains, rtol=1e-15, atol=0)
    assert back.fuzzy == FuzzySettings(and_op="min")
    one = import_fis([tmp_path / "controller_2.fis"])  # one file for all five
    assert np.array_equal(one.centres, np.tile(cs.centres[1], (5, 1)))
    verify_file_set(tmp_path, manifest_name("fis"))
    with pytest.raises(ValueError, match="give 1 .fis file"):
        import_fis([tmp_path / n for n in fis_names()[:2]])


def test_fis_files_carry_units_signs_ranges_and_a_readme(tmp_path):
    """Comments and names an Octave-style reader (fuzzylab's port of Octave's readfis) and ours
    both take; the grammar below the comments is the plain one; README.txt is in each set."""
    fuzzylab = pytest.importorskip("fuzzylab")
    cs = table3_set()
    write_export(tmp_path, cs, "fis")
    for i, name in enumerate(fis_names()):
        text = (tmp_path / name).read_text()
        head = text[:text.index("[System]")].splitlines()
        assert head and all(line.startswith("%") and len(line) <= COMMENT_WIDTH for line in head)
        words = " ".join(line.lstrip("% ") for line in head)
        assert f"F_d{i + 1} = {'-' if i == 4 else ''}u{i + 1} [N]" in words
        assert "Range [-0.02 0.02] m" in words and "Range [-0.2 0.2] m/s" in words
        assert "Clip the inputs to the Range" in words
        fis = fuzzylab.readfis(str(tmp_path / name))
        assert [v.Name for v in fis.Inputs + fis.Outputs] == list(FIS_VARIABLE_NAMES)
        assert [list(v.Range) for v in fis.Inputs] == [[-0.02, 0.02], [-0.2, 0.2]]
        assert text[text.index("[System]"):] == fis_text(  # comments added, nothing else moved
            cs.centres[i], cs.gains[:, i], cs.fuzzy, name=f"abcf_controller_{i + 1}",
            variable_names=FIS_VARIABLE_NAMES)
    back = import_fis([tmp_path / n for n in fis_names()])
    assert np.array_equal(back.centres, cs.centres)
    readme = (tmp_path / README_NAME).read_text()
    assert "F_d,5 = -u_5" in readme and "+-0.02 m, +-0.2 m/s" in readme and "Saturation" in readme
    verify_file_set(tmp_path, manifest_name("fis"))
    write_export(tmp_path, cs, "json")  # formats sharing a folder write the same README
    assert (tmp_path / README_NAME).read_text() == readme
    verify_file_set(tmp_path, manifest_name("fis"))


def test_imported_controller_drives_the_closed_loop(tmp_path):
    write_export(tmp_path, table3_set(), "fis")
    cs = load_controllers([tmp_path / n for n in fis_names()])
    ctrl = cs.controller()
    assert np.allclose(ctrl.theta, pack_theta(TABLE3, ClosedLoopSettings().gains()), rtol=1e-15,
                       atol=0)
    assert ctrl.n_theta == len(ctrl.theta)


def _cli(args, capsys):
    code = run_main(main, args)
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_exports_an_abc_result_in_each_format(tmp_path, capsys):
    abc = _abc_file(tmp_path / "run")
    for fmt in ("fis", "json"):
        code, out, err = _cli(["--abc", str(abc), "--format", fmt, "--out", str(tmp_path / fmt)],
                              capsys)
        assert code == 0, err
        assert str(abc) in out and "wrote" in out
    back = read_controllers_json(tmp_path / "json" / "controllers.json")
    assert np.array_equal(back.centres, CENTRES)
    assert np.array_equal(back.gains, ClosedLoopSettings(gain_e=40.0, gain_de=4.0).gains())
    fis = import_fis(sorted((tmp_path / "fis").glob("controller_*.fis")))
    assert np.array_equal(fis.centres, CENTRES)


def test_cli_default_is_table3_and_import_writes_json(tmp_path, capsys):
    code, out, err = _cli(["--format", "fis", "--out", str(tmp_path / "fis")], capsys)
    assert code == 0 and "paper Table 3" in out
    files = [str(tmp_path / "fis" / n) for n in fis_names()]
    code, out, err = _cli(["--import", *files, "--out", str(tmp_path / "back")], capsys)
    assert code == 0, err
    back = read_controllers_json(tmp_path / "back" / "controllers.json")
    assert np.array_equal(back.centres, TABLE3)


@pytest.mark.parametrize("args,message", [
    (["--format", "fis"], "cannot hold this controller exactly"),  # with a min-implication run
    (["--import", "a.txt"], "--import takes .fis files"),
    (["--import", "missing.fis"], "does not exist"),
])
def test_cli_errors_are_one_line(tmp_path, capsys, args, message):
    abc = _abc_file(tmp_path / "run", fuzzy={"and_op": "min", "implication": "min",
                                             "defuzz": "cog", "tie_tol": 1e-9})
    extra = ["--abc", str(abc)] if args[0] == "--format" else []
    code, out, err = _cli([*extra, *args, "--out", str(tmp_path / "o")], capsys)
    assert code == 2
    assert err.startswith("error: ") and message in err and err.count("\n") == 1


def test_cli_refuses_an_abc_result_with_centres_outside_its_bounds(tmp_path, capsys):
    centres = np.array(CENTRES, float)
    centres[1, 2] = 1e9
    abc = _abc_file(tmp_path / "run", centres=centres)
    code, out, err = _cli(["--abc", str(abc), "--format", "json", "--out", str(tmp_path / "o")],
                          capsys)
    assert code == 2 and err.count("\n") == 1 and not (tmp_path / "o" / "controllers.json").exists()
    assert err == (f"error: {abc}: centre c3 of controller 2 is 1e+09 N, outside the tuning's "
                   "bounds -500 .. 500 N (1 centres outside): the file was edited or damaged\n")


def test_cli_refuses_abc_and_import_together(tmp_path, capsys):
    with pytest.raises(SystemExit):
        main(["--abc", "x.json", "--import", "y.fis"])


@pytest.mark.parametrize("apexes", [3, None, "NB..PB", [0.0, "x"]])
def test_import_of_a_controllers_json_with_mistyped_apexes_is_one_line(tmp_path, capsys, apexes):
    data = json.loads(json.dumps(controllers_record(table3_set())))
    data["sets"]["input_apexes"] = apexes
    path = tmp_path / "controllers.json"
    path.write_text(json.dumps(data))
    code, out, err = _cli(["--import", str(path), "--out", str(tmp_path / "o")], capsys)
    assert code == 2 and err.count("\n") == 1, err
    assert err.startswith(f"error: {path}: sets: 'input_apexes' must be a list of 7 numbers")


def test_import_of_a_deeply_nested_or_fifo_controllers_json_is_one_line(tmp_path, capsys):
    import os
    from tests.guards import within
    deep, fifo = tmp_path / "deep.json", tmp_path / "fifo.json"
    deep.write_text('{"sets": ' * 3000 + "1" + "}" * 3000)
    os.mkfifo(fifo)
    for path, message in ((deep, "is nested 3000 levels deep"),
                          (fifo, "is not a regular file (a pipe)")):
        code, out, err = within(30, lambda: _cli(["--import", str(path), "--out",
                                                  str(tmp_path / "o")], capsys))
        assert code == 2 and err.count("\n") == 1, err
        assert err.startswith(f"error: controllers file {path} {message}")


def test_fis_export_of_centres_near_the_largest_double_is_one_line(tmp_path):
    centres = np.array(CENTRES, float)
    centres[2, 6] = 1.7e308
    cs = ControllerSet(centres, GAINS, ClosedLoopSettings(fuzzy=FuzzySettings(and_op="min")),
                       "big.json")
    with pytest.raises(ValueError, match=r"^big\.json: controller 3: centre c7 = 1\.7e\+308 N "
                                         r"cannot be written to a \.fis file"):
        write_export(tmp_path / "o", cs, "fis")
    assert not (tmp_path / "o").exists()
    from fuzzy.fis import output_layout  # the layout itself refuses it too
    with pytest.raises(ValueError, match="too large for a .fis output range"):
        output_layout([0.0, 1.7e308])


def test_a_fis_file_with_a_huge_line_gives_a_short_message(tmp_path, capsys):
    write_export(tmp_path / "fis", table3_set(), "fis")
    path = tmp_path / "fis" / fis_names()[0]
    text = path.read_text().replace("[System]", "[System]\n" + "x" * 500_000, 1)
    path.write_text(text)
    code, out, err = _cli(["--import", str(path), "--out", str(tmp_path / "o")], capsys)
    assert code == 2 and err.count("\n") == 1 and len(err) < 700, err[:1000]
    assert err.startswith(f"error: {path}: ") and err.rstrip().endswith("...")
