"""analysis.compare --abc-also: more tuned ABCF results (e.g. composite costs) side by side."""

from __future__ import annotations

import json

import numpy as np

from analysis.compare import main
from model.controllers.abcf import TABLE3
from model.workbench.cli import run_main


def _result(folder, centres):
    folder.mkdir(parents=True)
    path = folder / "abc_result.json"
    path.write_text(json.dumps({"centres_table3_layout": np.asarray(centres).T.tolist(),
                                "settings": {"closed_loop": {}, "cost": "ise=1,seat_wk=1"}}))
    return path


def test_each_extra_result_is_a_contender_named_after_its_folder(tmp_path, capsys):
    half = _result(tmp_path / "abc_comfort", 0.5 * np.asarray(TABLE3))
    out = tmp_path / "cmp"
    assert main(["--abc-also", str(half), "--case", "bump", "--duration", "0.6", "--no-pdf",
                 "--no-lqr", "--quiet", "--out", str(out)]) == 0
    data = json.loads((out / "comparison.json").read_text())
    names = ["passive", "ABCF", "ABCF (abc_comfort)"]
    assert list(data["metrics"]["bump"]) == names
    m = data["metrics"]["bump"]
    a, b = (m[n]["actuator"]["F1"]["rms_N"] for n in names[1:])
    assert a != b and 0 < b
    printed = capsys.readouterr().out
    header = next(line for line in printed.splitlines() if line.startswith("measure"))
    assert "ABCF (abc_comfort)" in header


def test_bad_or_clashing_extra_results_are_one_line(tmp_path, capsys):
    a = _result(tmp_path / "x" / "abc", TABLE3)
    b = _result(tmp_path / "y" / "abc", TABLE3)
    for args, msg in ((["--abc-also", str(tmp_path / "none.json")], "none.json does not exist"),
                      (["--abc-also", str(a), "--abc-also", str(b)], "same name")):
        assert run_main(main, args + ["--case", "bump", "--no-pdf", "--quiet", "--out",
                                      str(tmp_path / "o")]) == 2
        err = capsys.readouterr().err.strip()
        assert msg in err and len(err.splitlines()) == 1
