"""The blocks of docs/roads.md and their summariser, from synthetic checks."""

from __future__ import annotations

import copy

from model.workbench.files import write_json

from analysis.published.blocks import find_block
from analysis.published.verification_summaries import road_checks

_META = {"commands": ["python -m model.verification roads --out x"], "commit": "c",
         "date": "2026-01-02", "quick": False}


def _wheel(mean, octaves, lo, hi):
    return {"mean": mean, "octaves": octaves, "min": lo, "max": hi, "outside": 1e-5}


def _checks():
    roads = [{"iso_class": "B", "spacing": "linear", "n_waves": 1000, "seed": 1,
              "wheels": [_wheel(1.004, [0.97, 1.02], 0.71, 1.2),
                         _wheel(0.987, [1.081, 1.0], 0.75, 1.31)],
              "rate_correlation": -0.0123, "height_correlation": 0.2, "variance_ratio": 1.0},
             {"iso_class": "E", "spacing": "log", "n_waves": 1000, "seed": 1,
              "wheels": [_wheel(1.013, [0.955, 1.0], 0.664, 1.25)],
              "rate_correlation": 0.0456, "height_correlation": 0.0, "variance_ratio": 0.9}]
    return {"schema": 1, "subject": "roads", "results": {
        "psd": {"length_m": 2000.0, "step_m": 0.1, "speed_m_s": 20.0, "band": [0.05, 1.6],
                "nperseg": 1000, "roads": roads},
        "height_correlation_seeds": {"seeds": 20, "n_waves": 300, "length_m": 1000.0,
                                     "values": [0.1, -0.2], "mean": -0.0071},
        "correlation_spread": {"seeds": 20, "n_waves": 500, "length_m": 1000.0,
                               "linear": 0.3449, "log": 0.0812},
        "lowest_cosine_share": {"spacing": "linear", "n_waves": 2000, "share": 0.1261},
        "class_rms_m": {"A": 0.00381, "B": 0.00762, "C": 0.01523, "D": 0.03046},
        "naive_switch_misses": {"frequency_hz": 0.7, "periods": 10, "per_period": 3000,
                                "misses": 7}},
        "machine": {"generation_time_s": 0.234, "duration_s": 10.0, "dt_s": 1e-3,
                    "n_waves": 2000}}


def _summaries(tmp_path):
    write_json(tmp_path / "roads_checks.json", _checks())
    return {"road_checks": {**_META, **road_checks(tmp_path, False)}}


def test_the_summary_keeps_the_ranges_over_the_wheels(tmp_path):
    s = _summaries(tmp_path)["road_checks"]
    first = s["results"]["psd"]["roads"][0]
    assert first["mean_ratio"] == [0.987, 1.004]
    assert first["octave_mean"] == [0.97, 1.081]
    assert first["single_bin"] == [0.71, 1.31]
    assert "values" not in s["results"]["height_correlation"]
    assert s["machine"]["generation_time_s"] == 0.234


def test_the_psd_check_spans_both_roads_and_every_wheel(tmp_path):
    text = find_block("iso8608_psd_check").render(_summaries(tmp_path))
    assert "2 km of class B (linear bins) and class E (log bins), 1 000 cosines" in text
    assert "i.e. 0.01 cycle/m bins" in text
    assert "mean ratio to `G_d(n)` 0.99 to 1.01 (asserted within 10 %)" in text
    assert "octave means 0.95 to 1.08" in text          # 0.955 and 1.081: both roads
    assert "single bins 0.66 to 1.31" in text
    assert "rates -0.012 to 0.046" in text
    assert "mean over 20 seeds (1 km, 300 cosines) -0.007" in text


def test_the_facts_and_the_machine_dependent_time(tmp_path):
    summaries = _summaries(tmp_path)
    text = find_block("iso8608_facts").render(summaries)
    assert "2 000 cosines the lowest cosine carries 13 % of the variance" in text
    assert "standard deviation 0.34 with linear bins, 0.08 with log bins" in text
    assert "3.8, 7.6, 15.2, 30.5 mm for classes A..D" in text
    assert "took 0.23 s (wall time, machine-dependent" in text and "2026-01-02" in text
    bare = copy.deepcopy(summaries)
    bare["road_checks"]["machine"] = {}
    assert "took" not in find_block("iso8608_facts").render(bare)
    misses = find_block("road_switch_misses").render(summaries)
    assert "leaves 7 of the switch points of 10 periods at 0.7 Hz (`dt = T/3000`)" in misses


def test_the_checks_run_one_command_each_in_both_forms():
    from analysis.published.experiments import expand, find_experiment

    for name, subject in (("road_checks", "roads"), ("comfort_checks", "comfort")):
        e = find_experiment(name)
        for quick in (False, True):
            assert expand(e, "OUT", {}, quick) == [["model.verification", subject, "--out",
                                                    "OUT"]]
