"""The summary behind docs/sensitivity.md, from a synthetic output folder of
``python -m analysis.sensitivity``."""

from __future__ import annotations

import json

import pytest

from analysis.published.analysis_summaries import sensitivity
from model.workbench.outputs import write_file_set


def _stats(mean):
    return {"mean": mean, "std": 0.1, "min": mean - 0.1, "max": mean + 0.1}


def _study(folder, failed_key="k3"):
    jobs = [{"controller": c, "parameter": "mu", "value": v, "seed": s, "arguments": [],
             "key": key, "status": "failed" if key == failed_key else "ok", "error": ""}
            for c, v, s, key in (("abcf", 20.0, 0, "k1"), ("abcf", 40.0, 0, "k2"),
                                 ("lqr", 20.0, 0, "k3"), ("lqr", 40.0, 0, "k4"))]
    # the nominal job of another setting is the same run: listed again, summarised once
    jobs.append({**jobs[0], "parameter": "tau_F", "value": 0.001})
    rows = [{"parameter": "mu", "value": v, "controller": c, "seeds": [0], "failed": {},
             "objective": _stats(m), "z_s1": _stats(m)}
            for c, v, m in (("abcf", 20.0, 96.9), ("abcf", 40.0, 96.8), ("lqr", 20.0, 99.5),
                            ("lqr", 40.0, 99.4))]
    data = {"settings": {"parameters": ["mu"], "values": {"mu": [20.0, 40.0]}, "seeds": [0],
                         "controllers": ["abcf", "lqr"], "tuning_arguments": [],
                         "cache": "/elsewhere"},
            "rows": rows, "verdicts": [{"parameter": "mu", "value": 20.0, "winner": "lqr",
                                        "difference": -2.6}], "jobs": jobs}
    write_file_set(folder, {"sensitivity.json": json.dumps(data).encode()},
                   "sensitivity.manifest.json")
    for i, key in enumerate(("k1", "k2", "k4")):
        result = {"stats": {"closed_loop_simulations": 1220, "diverged": i, "unstable_designs": i},
                  "wall_time_s": {"total": 10.0}}
        write_file_set(folder / "jobs" / key, {"abc_result.json": json.dumps(result).encode()},
                       "abc_manifest.json")


def test_the_summary_keeps_the_rows_verdicts_and_each_runs_counts(tmp_path):
    _study(tmp_path)
    got = sensitivity(tmp_path, False)
    results = got["results"]
    assert results["settings"]["parameters"] == ["mu"]
    assert results["settings"]["settings"]["mu"] == {"label": "friction mu [N]", "nominal": 20.0,
                                                     "scale": 1.0, "lqr": True}
    assert "cache" not in results["settings"]
    assert [r["objective"]["mean"] for r in results["rows"]] == [96.9, 96.8, 99.5, 99.4]
    assert all("z_s1" not in r for r in results["rows"])   # only the objective is quoted
    assert results["rows"][1]["runs"] == {"seed": [0], "simulations": [1220], "diverged": [1],
                                          "unstable": [1]}
    assert results["rows"][2]["runs"] == {"seed": [], "simulations": [], "diverged": [],
                                          "unstable": []}   # the failed job has no result set
    assert results["verdicts"] == [{"parameter": "mu", "value": 20.0, "winner": "lqr",
                                    "difference": -2.6}]
    assert results["jobs"] == {"distinct": 4, "without_result": 1}
    assert got["machine"] == {"tuning_wall_time_s": 30.0}


def test_the_summary_refuses_a_changed_job(tmp_path):
    _study(tmp_path)
    with open(tmp_path / "jobs" / "k2" / "abc_result.json", "a") as f:
        f.write(" ")
    with pytest.raises(Exception, match="abc_result.json"):
        sensitivity(tmp_path, False)


def test_the_summary_refuses_a_changed_study(tmp_path):
    _study(tmp_path)
    with open(tmp_path / "sensitivity.json", "a") as f:
        f.write(" ")
    with pytest.raises(Exception, match="sensitivity.json"):
        sensitivity(tmp_path, False)
