"""The summaries behind docs/lqr.md, from real and synthetic output folders."""

from __future__ import annotations

import json

import pytest

from analysis.published.analysis_summaries import linear_plants, single_comparison
from model.workbench.outputs import write_file_set


def test_the_linear_summary_reads_the_model_the_command_writes(tmp_path):
    from analysis.linear.files import export_linear_system
    from model.dynamics import build_plant
    from model.parameters import Parameters

    export_linear_system(build_plant(False), Parameters(), tmp_path / "passive", "json")
    (tmp_path / "empty").mkdir()
    plants = linear_plants(tmp_path, False)["results"]["plants"]
    assert list(plants) == ["passive"]
    passive = plants["passive"]
    assert passive["states"] == 16 and passive["inputs"] == 10
    assert [m["dominant"] for m in passive["modes"]][:4] == ["z_c", "pitch", "roll", "z_us5"]
    assert all(m["eigenvalue"][0] < 0 and 0 < m["damping"] < 1 for m in passive["modes"])


def test_the_linear_summary_refuses_a_changed_model(tmp_path):
    from analysis.linear.files import export_linear_system
    from model.dynamics import build_plant
    from model.parameters import Parameters

    export_linear_system(build_plant(False), Parameters(), tmp_path / "passive", "json")
    with open(tmp_path / "passive" / "linear_model.json", "a") as f:
        f.write(" ")
    with pytest.raises(Exception, match="linear_model.json"):
        linear_plants(tmp_path, False)


def _comparison(folder):
    def metrics(scale, active):
        m = {"displacement": {o: {"ise_m2s": scale * 1e-3, "peak_m": scale * 0.02}
                              for o in ("z_s1", "z_s2", "z_s3", "z_s4", "z_us5")},
             "cost": {"J_eq20_m2": scale},
             "acceleration": {"body": {"rms_m_s2": scale, "wk_rms_m_s2": scale},
                              "seat": {"rms_m_s2": scale, "wk_rms_m_s2": scale}}}
        if active:
            m["actuator"] = {"F1": {"peak_N": 600.0, "peak_ratio": 0.17},
                             "all": {"valve_saturated_fraction": 0.005}}
        return m

    data = {"metrics": {"square": {"passive": metrics(1.0, False), "LQR": metrics(0.2, True),
                                   "ABCF": {"error": "diverged"}}},
            "contenders": [{"name": "passive", "info": {}},
                           {"name": "LQR", "info": {"weights": {"model": "reduced"},
                                                    "force_bound_N": None}}],
            "wall_time_s": {"total": 1.5}}
    write_file_set(folder, {"comparison.json": json.dumps(data).encode()},
                   "comparison.manifest.json")


def test_the_single_comparison_keeps_the_quoted_measures_of_every_run(tmp_path):
    _comparison(tmp_path)
    got = single_comparison(tmp_path, False)
    square = got["results"]["cases"]["square"]
    assert sorted(square) == ["LQR", "passive"]          # a diverged run has no measures
    assert square["LQR"]["z_s1 ISE [m^2 s]"] == pytest.approx(2e-4)
    assert square["LQR"]["F1 peak [N]"] == 600.0 and "F1 peak [N]" not in square["passive"]
    assert square["LQR"]["valve saturated"] == 0.005
    assert got["results"]["lqr"] == {"weights": {"model": "reduced"}, "force_bound_N": None}
    assert got["machine"] == {"wall_time_s": {"total": 1.5}}
