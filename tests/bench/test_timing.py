"""The benchmarks' record: counts in ``results``, wall times with the machine in ``machine``."""

from __future__ import annotations

import json

from bench._timing import Record, machine_description, median_time


def test_the_median_of_the_repeats_after_an_untimed_call():
    calls = []
    t = median_time(lambda: calls.append(1), 3, warmup=True)
    assert len(calls) == 4 and t >= 0.0


def test_the_machine_is_described_in_one_line():
    m = machine_description()
    assert m["cores"] >= 1 and m["python"] in m["description"]
    assert f"CasADi {m['casadi']}" in m["description"]


def test_the_record_keeps_results_and_machine_apart(tmp_path):
    record = Record("python -m bench.x --json F")
    path = tmp_path / "sub" / "bench.json"
    path.parent.mkdir()
    record.write(path, {"steps": 9001}, {"run_s": 0.25}, {"run": 7})
    data = json.loads(path.read_text())
    assert data["results"] == {"steps": 9001}
    m = data["machine"]
    assert m["timings"] == {"run_s": 0.25} and m["repeats"] == {"run": 7}
    assert m["command"] == "python -m bench.x --json F" and len(m["date"]) == 10
    assert len(m["load_average_before"]) == 3 and len(m["load_average_after"]) == 3
    assert [p.name for p in path.parent.iterdir()] == ["bench.json"]   # no temporary left


def test_without_a_file_nothing_is_written(tmp_path):
    Record("c").write(None, {}, {}, {})
    assert list(tmp_path.iterdir()) == []
