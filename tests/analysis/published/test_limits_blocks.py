"""The blocks of the runs without the physical limits (docs/results.md, docs/sweeps.md) from a
synthetic summary, and the summary of what the ``limits_off`` experiment's commands write."""

from __future__ import annotations

from analysis.published.blocks import find_block
from analysis.published.experiments import expand, find_experiment
from analysis.published.limits_blocks import centimetres, first_above
from analysis.published.summaries import SUMMARISERS

_META = {"commands": ["python -m x"], "commit": "c", "date": "d", "quick": False}


def _run(j, rejected=0, **columns):
    return {"J": j, "rejected": rejected, "diverged": 0, **columns}


def _summaries():
    amplitudes = [0.01, 0.04, 0.07, 0.1]
    fig13b = {"values": amplitudes, "unit": "m", "contenders": {
        "passive": _run([1.0] * 4, pressure_ratio=[0.0] * 4),
        "ABCF": _run([0.5] * 4, pressure_ratio=[0.2, 0.9, 1.5, 6.25]),
        "LQR": _run([0.4] * 4, rejected=1, pressure_ratio=[0.3, 1.1, 4.0, 3.0])}}
    fig13c = {"values": [1000.0, 10000.0], "unit": "N m", "contenders": {
        "passive": _run([30.0, 1234.56]), "ABCF": _run([3.0, 1000.0]),
        "LQR": _run([10.0, 900.0])}}
    spring = {"values": [0.7, 0.8, 0.9, 1.0], "unit": "-", "contenders": {
        "passive": _run([2.0, 2.0, 2.0, 2.0]), "ABCF": _run([0.1] * 4),
        "LQR": _run([14.0, 8.2, 0.4, None])}}
    valve = {"closed_loop_simulations": 1220, "rejected": 0, "overpressure": 1219,
             "final_pressure_ratio": 3.456}
    return {"limits_off": {**_META, "results": {
        "sweeps": {"fig13b": fig13b, "fig13c": fig13c, "spring": spring},
        "literal_valve": valve}}}


def test_helpers():
    assert first_above([1, 2, 3], [0.5, None, 2.0], 1.0) == 3
    assert first_above([1, 2], [0.5, 0.7], 1.0) is None
    assert centimetres(0.030000000000000006) == "3 cm"
    assert centimetres(0.055) == "5.5 cm"


def test_the_pressure_block_names_where_each_passes_the_supply():
    text = find_block("fig13_limits_off").render(_summaries())
    assert "ABCF (the main job, seed 0) above the supply from 7 cm, up to 6.25 `P_s` at 10 cm" \
        in text
    assert "the Bryson LQR above the supply from 4 cm, up to 4.00 `P_s` at 7 cm" in text
    assert "(1 of 12 runs rejected" in text


def test_the_valve_block_counts_the_runs_above_the_supply():
    text = find_block("valve_relief_off").render(_summaries())
    assert "0 of 1 220 simulations rejected, 1 219 with the load pressure above `P_s`" in text
    assert "peaks at 3.46 `P_s`." in text


def test_the_sweeps_block_quotes_the_torque_the_passive_j_and_the_lqr_ratios():
    text = find_block("sweeps_limits_off").render(_summaries())
    assert "exceeds `P_s` from 4 cm (1 of 12 runs rejected)" in text
    assert "under the 10 000 N m roll torque the passive J is 1234.6 m^2" in text
    assert "the Bryson LQR's J is 4.1 to 7.0 times passive's at spring factors 0.70 to 0.80, " \
           "below passive's at every other factor." in text


def test_the_commands_switch_the_limits_off():
    commands = expand(find_experiment("limits_off"), "OUT", {}, quick=True)
    assert [c[0] for c in commands] == ["tuning.abc", "analysis.sweeps", "tuning.abc"]
    sweep = commands[1]
    for word in ("relief_on=0", "stops_on=0", "lift_off_on=0", "--no-force-bound"):
        assert word in sweep
    assert sweep[sweep.index("--abc") + 1] == "OUT/main/abc_result.json"
    assert commands[2][-1] == "OUT/literal_valve" and "relief_on=0" in commands[2]


def test_the_summary_reads_what_the_commands_write(tmp_path, monkeypatch):
    from analysis.sweeps import files
    from analysis.sweeps.cli import main as sweeps_main
    from tuning.abc import main as abc_main

    # sweeps.pdf is not read by the summary (its pages: tests/analysis/sweeps)
    monkeypatch.setattr(files, "sweep_figures", lambda result: [])
    tune = ("--colony", "4", "--cycles", "1", "--horizon", "1.5", "--no-pdf", "--quiet")
    assert abc_main([*tune, "--out", str(tmp_path / "main")]) == 0
    assert sweeps_main(["--abc", str(tmp_path / "main" / "abc_result.json"), "--sweeps",
                        "fig13b,fig13c,spring", "--points", "2", "--uncertainty-points", "2",
                        "--duration", "1", "--no-force-bound", "--set", "relief_on=0",
                        "--no-cache", "--quiet", "--out", str(tmp_path / "sweeps")]) == 0
    assert abc_main([*tune, "--literal", "--actuator", "valve", "--set", "relief_on=0", "--out",
                     str(tmp_path / "literal_valve")]) == 0
    got = SUMMARISERS["limits_off"](tmp_path, False)["results"]
    b = got["sweeps"]["fig13b"]
    assert b["values"] == [0.01, 0.1] and set(b["contenders"]) == {"passive", "ABCF", "LQR"}
    assert len(b["contenders"]["ABCF"]["pressure_ratio"]) == 2
    assert got["sweeps"]["spring"]["contenders"]["LQR"]["J"][0] > 0
    assert set(got["literal_valve"]) == {"closed_loop_simulations", "rejected", "overpressure",
                                         "final_pressure_ratio"}
    assert got["literal_valve"]["final_pressure_ratio"] > 1.0
