"""The blocks of docs/tuning.md and the training-road summary they read."""

from __future__ import annotations

import json

from analysis.published.blocks import find_block
from analysis.published.experiments import expand, find_experiment
from analysis.published.summaries import training_road_ranges

_META = {"commands": ["python -m x"], "commit": "c", "date": "d", "quick": False}


def _ranges():
    passive = {"z_s1": (0.0265, 0.138, 1.6e-3), "z_s2": (0.0251, 0.128, 1.56e-3),
               "z_s3": (0.0185, 0.175, 1.13e-3), "z_s4": (0.0184, 0.181, 1.11e-3),
               "z_us5": (0.0221, 0.203, 1.37e-3)}
    tuned = {"z_s1": 0.0034, "z_s2": 0.0034, "z_s3": 0.0048, "z_s4": 0.0047, "z_us5": 0.0020}
    return {"training_road_ranges": {**_META, "results": {
        "passive": {p: {"peak_m": a, "rate_peak_m_s": b, "ise_m2s": c}
                    for p, (a, b, c) in passive.items()},
        "tuned": {p: {"peak_m": v} for p, v in tuned.items()}}}}


def test_the_ranges_sentence_reads_the_peaks_rates_and_ises():
    text = find_block("training_road_ranges").render(_ranges())
    assert "the passive body points z_s1..z_s4 peak at 2.6 cm and the seat z_us5 at 2.2 cm" in text
    assert "the body points stay within 0.5 cm and the seat within 0.2 cm" in text
    assert "0.14 m/s at the front (z_s1, z_s2) and 0.18 m/s at the rear, the seat's at " \
           "0.20 m/s" in text
    assert "1.1e-3 to 1.6e-3 m^2 s" in text and "above 0.9984" in text


def test_the_seeds_wall_time_is_marked_machine_dependent():
    summary = {"main_seeds": {**_META, "commands": ["python -m tuning.abc --seeds 0-4"],
                              "versions": {"platform": "Linux-x"}, "date": "2026-12-21",
                              "results": {"seeds": [0, 1, 2, 3, 4]},
                              "machine": {"experiment_wall_time_s": 82.4}}}
    text = find_block("main_seeds_wall_time").render(summary)
    assert "seeds 0-4" in text and "82 s for the whole command" in text
    assert "(wall time, machine-dependent: Linux-x, 2026-12-21)" in text


def test_the_experiment_simulates_the_passive_vehicle_and_tunes_the_main_job():
    commands = expand(find_experiment("training_road_ranges"), "OUT", {}, quick=False)
    assert commands == [["model.simulate", "--plant", "passive", "--out", "OUT/passive"],
                        ["tuning.abc", "--no-pdf", "--quiet", "--out", "OUT/main_job"]]


def test_the_summary_reads_what_the_commands_write(tmp_path):
    from model.simulate import main as simulate_main
    from tuning.abc import main as abc_main

    assert simulate_main(["--plant", "passive", "--duration", "1", "--out",
                          str(tmp_path / "passive")]) == 0
    assert abc_main(["--colony", "4", "--cycles", "1", "--horizon", "1.5", "--no-pdf", "--quiet",
                     "--out", str(tmp_path / "main_job")]) == 0
    got = training_road_ranges(tmp_path, False)["results"]
    metrics = json.loads((tmp_path / "passive" / "result.json").read_text())
    metrics = metrics["results"]["passive"]["metrics"]
    assert got["passive"]["z_s3"]["rate_peak_m_s"] == metrics["v_s3"]["peak"]
    assert got["passive"]["z_us5"]["peak_m"] == metrics["z_us5"]["peak"]
    assert set(got["tuned"]) == {"z_s1", "z_s2", "z_s3", "z_s4", "z_us5"}
    assert all(0 < v["peak_m"] for v in got["tuned"].values())
