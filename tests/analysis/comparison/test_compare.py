"""analysis.compare: cases, the comparison, its files and the command line."""

from __future__ import annotations

import csv
import json
import re
import subprocess
import sys

import numpy as np
import pytest

from model.evaluation.cases import CASE_NAMES, default_cases, square_case, torque_case
from analysis.compare import main
from analysis.comparison import (BAR_FLOOR, PAPER_CENTRES_NOTE, RIDE_OUTPUTS, compare,
                                 comparison_pages, default_contenders, format_table,
                                 plotted_span, reduction_figure)
from analysis.contenders import passive
from model.workbench.cli import run_main
from model.workbench.figures import (CONTENDER_COLOURS, continued_without_head, overflowing_text,
                                     page_body, page_problems)
from model.parameters import Parameters
from model.simulation import Simulator
from model.controllers.abcf import TABLE3
from model.roads.profiles import training_road

DURATION = 1.5
NAMES = ("passive", "ABCF", "LQR")


@pytest.fixture(scope="module")
def comparison():
    return compare(default_contenders(), default_cases(DURATION))


@pytest.fixture
def abc_file(tmp_path):
    path = tmp_path / "abc_result.json"
    path.write_text(json.dumps({"centres_table3_layout": TABLE3.T.tolist(),
                                "settings": {"closed_loop": {"gain_e": 50.0, "gain_de": 5.0}},
                                "parameters": {**Parameters().to_flat(), "mu": 35.0}}))
    return path


def test_one_entry_per_case_and_contender(comparison):
    assert comparison.names == NAMES
    assert [c.name for c in comparison.cases] == list(CASE_NAMES)
    assert set(comparison.metrics) == set(CASE_NAMES)
    for case in CASE_NAMES:
        assert set(comparison.metrics[case]) == set(NAMES)
        assert "actuator" not in comparison.metrics[case]["passive"]
        for name in NAMES[1:]:
            assert "actuator" in comparison.metrics[case][name]
    rows = comparison.rows()
    assert len(rows) == len(CASE_NAMES) * len(NAMES)
    assert {(r["case"], r["contender"]) for r in rows} == {(c, n) for c in CASE_NAMES
                                                           for n in NAMES}
    red = comparison.reductions()
    assert set(red["bump"]) == set(NAMES[1:])
    m = comparison.flat("bump", "ABCF")
    ref = comparison.flat("bump", "passive")
    key = "acceleration.seat.wk_rms_m_s2"
    assert red["bump"]["ABCF"][key] == pytest.approx(1 - m[key] / ref[key])
    assert not any(k.startswith(("window", "reference")) for k in red["bump"]["ABCF"])


def test_passive_square_peak_equals_a_direct_run(comparison):
    direct = Simulator(active=False).run(training_road(periods=DURATION * 0.3334), Parameters())
    got = comparison.metrics["square"]["passive"]["displacement"]["z_s1"]["peak_m"]
    assert got == direct.metrics(["z_s1"])["z_s1"]["peak"]
    assert comparison.cases[0].road.t.size == direct.t.size


def test_cases_are_shared_and_documented():
    cases = {c.name: c for c in default_cases(4.0)}
    assert cases["iso_c"].settle_time == 2.0 and cases["iso_c"].road.settings["fade_in"] == 1.0
    assert cases["bump"].road.settings["amplitude"] == 0.05
    roll, pitch = cases["roll_torque"], cases["pitch_torque"]
    assert np.max(roll.torque_x) == 3000.0 and np.all(np.asarray(roll.torque_y) == 0)
    assert np.min(pitch.torque_y) == -3000.0 and pitch.torque_y[0] == 0.0
    assert np.all(roll.road.height == 0.0)
    assert json.dumps(roll.to_dict())
    assert square_case().road.duration == pytest.approx(3 / 0.3334, abs=1e-3)
    with pytest.raises(ValueError, match="unknown case 'gravel'"):
        default_cases(names=["gravel"])
    with pytest.raises(ValueError, match="duration"):
        default_cases(-1.0)
    with pytest.raises(ValueError, match="torque magnitude"):
        torque_case("roll", -5.0)


def test_paper_centres_are_flagged_and_abc_file_is_used(abc_file):
    paper = default_contenders(lqr=False)
    assert paper[1].info["note"] == PAPER_CENTRES_NOTE
    tuned = default_contenders(abc=abc_file, lqr=False)
    assert tuned[1].info["source"].startswith("tuned centres from")
    assert "mu 35 (tuned) vs 20" in tuned[1].info["note"]
    np.testing.assert_allclose(tuned[1].info["centres"], TABLE3)


def test_diverging_run_is_recorded_not_raised():
    case = torque_case("roll", 1e7, duration=1.0)
    res = compare([passive()], [case])
    err = res.metrics["roll_torque"]["passive"]["error"]
    assert "diverged" in err and any("diverged" in n for n in res.notes)
    assert res.rows()[0]["error"] == err
    assert "diverged" in format_table(res, "roll_torque")


def test_cli_writes_three_files(tmp_path, abc_file):
    out = tmp_path / "cmp"
    cases = ["square", "pitch_torque"]  # two cases keep the PDF (matplotlib) fast
    assert main(["--abc", str(abc_file), "--duration", "1.0", "--out", str(out), "--quiet",
                 *[a for c in cases for a in ("--case", c)]]) == 0
    data = json.loads((out / "comparison.json").read_text())
    assert set(data) >= {"command", "notes", "settings", "contenders", "metrics",
                         "reduction_vs_passive", "versions"}
    assert data["command"].startswith("python -m analysis.compare --abc")
    assert [c["name"] for c in data["contenders"]] == list(NAMES)
    assert data["contenders"][1]["info"]["abc_sha256"]
    assert [c["name"] for c in data["settings"]["cases"]] == cases
    assert set(data["metrics"]) == set(cases)
    assert data["metrics"]["square"]["passive"]["displacement"]["z_s1"]["peak_m"] > 0
    assert data["versions"]["casadi"]
    with open(out / "comparison.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0][:3] == ["case", "contender", "window.settle_time_s"]
    assert "acceleration.seat.wk_rms_m_s2" in rows[0] and "actuator.F1.peak_ratio" in rows[0]
    assert rows[0][-1] == "error"
    assert len(rows) == 1 + len(cases) * len(NAMES)
    assert [r[:2] for r in rows[1:3]] == [["square", "passive"], ["square", "ABCF"]]
    pdf = (out / "comparison.pdf").read_bytes()
    # summary (one page for two cases), reduction chart, then per case: table,
    # displacements, ride figure
    assert len(re.findall(rb"/Type\s*/Page[^s]", pdf)) == 2 + 4 * len(cases)  # a case: two table pages, two figures
    assert data["metrics"]["square"]["ABCF"]["cost"]["J_eq20_m2"] > 0


def test_cli_paper_centres_note_and_no_pdf(tmp_path, capsys):
    out = tmp_path / "cmp"
    assert main(["--case", "bump", "--duration", "1.0", "--out", str(out), "--quiet",
                 "--no-pdf", "--no-lqr"]) == 0
    data = json.loads((out / "comparison.json").read_text())
    assert any(PAPER_CENTRES_NOTE in n for n in data["notes"])
    assert not (out / "comparison.pdf").exists()
    assert PAPER_CENTRES_NOTE in capsys.readouterr().out


@pytest.mark.parametrize("args,message", [
    (["--abc", "{missing}"], "does not exist"),
    (["--abc", "{wrong}"], "is not an abc_result.json"),
    (["--set", "M_s=-3"], "sprung mass M_s must be positive"),
    (["--set", "nope=1"], "unknown parameter 'nope'"),
    (["--duration", "0"], "--duration: '0' is not a positive finite number"),
    (["--torque", "nan"], "--torque: 'nan' is not a positive finite number"),
])
def test_bad_input_is_one_clear_line(tmp_path, capsys, args, message):
    wrong = tmp_path / "wrong.json"
    wrong.write_text(json.dumps({"best": [1, 2, 3]}))
    args = [a.format(missing=tmp_path / "nothing.json", wrong=wrong) for a in args]
    try:
        code = run_main(main, [*args, "--out", str(tmp_path / "o"), "--quiet", "--no-pdf"])
    except SystemExit as exc:  # an option value refused by the parser
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
def test_cli_process_exit_code_and_no_traceback(tmp_path):
    """Smoke test of ``python -m analysis.compare``."""
    wrong = tmp_path / "abc.json"
    wrong.write_text("[1, 2]")
    res = subprocess.run([sys.executable, "-m", "analysis.compare", "--abc", str(wrong),
                          "--bogus"], capture_output=True, text=True, timeout=120)
    assert res.returncode == 2 and "unrecognized arguments: --bogus" in res.stderr
    res = subprocess.run([sys.executable, "-m", "analysis.compare", "--abc", str(wrong),
                          "--out", str(tmp_path / "o")], capture_output=True, text=True,
                         timeout=120)
    assert res.returncode == 2, res.stderr
    assert "is not an abc_result.json" in res.stderr and "Traceback" not in res.stderr


@pytest.fixture(scope="module")
def pages(comparison):
    """The pages of comparison.pdf, built once for every check of this module."""
    return comparison_pages(comparison)


def _response_pages(pages, description):
    return [fig for fig in pages if fig.get_suptitle().startswith(description)]


def test_pdf_panels_keep_one_colour_per_contender(comparison, pages):
    """Passive has no actuator force; ABCF and LQR keep their colours in that panel, in
    every response figure and in the reduction chart: the colours of every figure."""
    from matplotlib.colors import to_hex

    assert list(comparison.results["bump"]) == list(NAMES)
    fixed = {n: to_hex(c) for n, c in CONTENDER_COLOURS.items()}

    def colour(ax):
        return {ln.get_label(): to_hex(ln.get_color()) for ln in ax.get_lines()
                if ln.get_label() in NAMES}

    figures = [fig for fig in pages if fig.axes and fig.get_suptitle().endswith(
        ("displacements", "forces"))]
    assert len(figures) == 2 * len(CASE_NAMES)
    for fig in figures:
        for ax in fig.axes:
            if ax.get_visible():
                assert colour(ax) == {n: fixed[n] for n in colour(ax)}, fig.get_suptitle()
    ride = _response_pages(pages, comparison.cases[1].description)[1]
    panels = [ax for ax in ride.axes if ax.get_visible()]
    assert set(colour(panels[0])) == set(NAMES)
    assert set(colour(panels[RIDE_OUTPUTS.index("F1")])) == {"ABCF", "LQR"}
    chart = pages[2]
    handles, labels = chart.axes[0].get_legend_handles_labels()
    assert {lab: to_hex(h.patches[0].get_facecolor()) for h, lab in zip(handles, labels)} == {
        "ABCF": fixed["ABCF"], "LQR": fixed["LQR"]}


def test_every_page_fits(comparison, pages):
    """No text of comparison.pdf runs off its page or over another text, no label gives its
    unit twice, no legend covers a point, and a table cut over a page break continues under
    its head (:func:`model.workbench.figures.page_problems`, one layout a page, no pixel
    drawn): every text page, the reduction chart, and the two response figures of a case
    whose start is not measured (the most legend entries; every case's figures come from
    the same code: the other cases' titles, the one text that changes, are measured on
    their own)."""
    from matplotlib.text import Text

    assert len(pages) == 3 + 4 * len(CASE_NAMES)
    assert continued_without_head(pages) == []
    shaded = next(c for c in comparison.cases if c.settle_time > 0)
    drawn = {id(f) for f in _response_pages(pages, shaded.description)}
    assert len(drawn) == 2
    for k, fig in enumerate(pages, 1):
        if page_body(fig) is not None or k == 3 or id(fig) in drawn:
            assert page_problems(fig) == [], f"page {k}"
            continue
        title = next(t for t in fig.findobj(Text) if t.get_text() == fig.get_suptitle())
        box = title.get_window_extent(fig.canvas.get_renderer())
        assert 0 <= box.x0 and box.x1 <= fig.bbox.x1, f"page {k}"


def test_case_tables_are_never_wrapped_and_name_each_unit_once(comparison, pages):
    """A row too wide for the page is set in a smaller font, never wrapped; the label
    column is as wide as its widest label (units are never cut)."""
    tables = [page_body(fig) for fig in pages if page_body(fig) is not None][2:]
    assert len(tables) == 2 * len(CASE_NAMES)
    for body in tables:
        assert body[1].startswith("---") and all(not line.startswith(" ") for line in body)
    rows = [line for body in tables for line in body[2:]]
    assert any(line.startswith("all relief_peak_flow [m^3/s] ") for line in rows)
    assert all(re.match(r"^[^\[]+ \[[^\]]+\] ", line) for line in rows)


def test_clipped_bars_carry_a_horizontal_value(comparison, monkeypatch):
    """A reduction below the floor is drawn at the floor with its value, written level."""
    red = comparison.reductions()
    red["bump"]["LQR"]["cost.J_eq20_m2"] = -12.34       # -1234 %
    monkeypatch.setattr(type(comparison), "reductions", lambda self: red)
    fig = reduction_figure(comparison)
    notes = [t for ax in fig.axes for t in ax.texts if t.get_text() == "-1234 %"]
    assert len(notes) == 1 and notes[0].get_rotation() == 0.0
    assert notes[0].xy[1] == -BAR_FLOOR and notes[0].arrow_patch is not None
    assert overflowing_text(fig) == []


def test_plots_end_before_a_final_road_switch():
    """Three periods of the square road end on a switch: the figures stop one sample early,
    the measures keep it."""
    square = square_case()
    assert abs(square.road.height[-1, 0] - square.road.height[-2, 0]) > 0.01
    assert plotted_span(square.road) == (0.0, square.road.t[-2])
    bump = default_cases(names=["bump"])[0]
    assert plotted_span(bump.road) == (0.0, bump.road.t[-1])


def test_plotted_span_drops_the_final_spike_from_the_figure():
    """plot_responses draws only the samples inside t_range: the trace ends before the jump."""
    from model.plots import plot_responses
    square = square_case()
    run = Simulator(active=False).run(square.road, Parameters())
    load = run.output("tyre_load1")
    assert abs(load[-1]) > 10 * np.max(np.abs(load[-100:-1]))      # the one-sample spike
    fig = plot_responses({"passive": run}, ("tyre_load1",), t_range=plotted_span(square.road))
    line = fig.axes[0].get_lines()[0]
    assert line.get_xdata()[-1] == run.t[-2] and line.get_ydata()[-1] == load[-2]
