"""Tuned LQR in the analysis, equal force bound, and the start at rest."""

import casadi as ca
import numpy as np
import pytest

from model.evaluation.cases import Case, torque_case
from analysis.compare import main as compare_main
from analysis.comparison import compare, default_contenders
from analysis.contenders import abcf, bounded, lqr, rest_state
from model.controllers.lqr_weights import LQRWeights
from model.controllers.lqr import design_lqr
from analysis.sweeps.contenders import contender_specs
from model.controllers.abcf import TABLE3
from model.dynamics import build_plant
from model.roads.profile import RoadProfile, time_grid


@pytest.fixture(scope="module")
def lqr_file(tmp_path_factory):
    """A tuned LQR result of a tiny run of python -m tuning.abc --controller lqr."""
    from tuning.abc import main
    out = tmp_path_factory.mktemp("lqr")
    assert main(["--controller", "lqr", "--food-sources", "2", "--cycles", "1",
                 "--horizon", "1.5", "--out", str(out), "--quiet", "--no-pdf"]) == 0
    return out / "abc_result.json"


def _flat_case(duration=1.0):
    t = time_grid(duration, 1e-3)
    road = RoadProfile(t, np.zeros((t.size, 4)), np.zeros((t.size, 4)), "flat")
    return Case("flat", "flat road, no torque", road)


def test_tuned_lqr_result_loads_in_compare(lqr_file):
    from tuning.results import read_lqr_result

    cs = default_contenders(lqr_file=lqr_file)
    assert [c.name for c in cs] == ["passive", "ABCF", "LQR", "LQR-Bryson"]
    tuned = read_lqr_result(lqr_file)
    K = design_lqr(weights=tuned.weights).K
    np.testing.assert_array_equal(np.array(cs[2].controller.theta), K.ravel())
    np.testing.assert_array_equal(np.array(cs[3].controller.theta), design_lqr().K.ravel())
    assert not np.allclose(K, design_lqr().K)
    res = compare(cs, [torque_case("roll", duration=0.6)], keep_results=False)
    for name in ("ABCF", "LQR", "LQR-Bryson"):
        auth = res.metrics["roll_torque"][name]["authority"]
        assert auth["force"]["peak_N"] > 0 and auth["valve"]["peak_ratio"] > 0
    assert "authority" not in res.metrics["roll_torque"]["passive"]
    with pytest.raises(ValueError, match="does not exist"):
        default_contenders(lqr_file="/nonexistent/abc_result.json")


def test_lqr_file_given_as_abc_is_refused(lqr_file):
    with pytest.raises(ValueError, match="pass it with lqr_file$") as info:
        default_contenders(abc=lqr_file)
    assert "--" not in str(info.value)


def test_equal_force_bound_clips_both_controllers():
    """A measurement far from rest: the unclipped LQR law asks for kN; with a bound of
    123 N both the LQR and the ABCF command at most 123 N, and within it the law is the
    controller's own."""
    plant = build_plant(True, "force")
    m = np.zeros(len(plant.measurement_names))
    from model.feedback import CONTROLLED_POINTS, CONTROLLED_RATES
    for n in ("z_c",) + CONTROLLED_POINTS:
        m[plant.measurement_index(n)] = 0.05
    for n in ("dz_c",) + CONTROLLED_RATES:
        m[plant.measurement_index(n)] = 0.5
    design = design_lqr()
    free = lqr(design, force_bound=None).controller
    u_free = np.array(free.law(m, free.theta)).ravel()
    assert np.max(np.abs(u_free)) > 123.0
    clipped = lqr(design, force_bound=123.0).controller
    u = np.array(clipped.law(m, clipped.theta)).ravel()
    np.testing.assert_allclose(u, np.clip(u_free, -123.0, 123.0), rtol=0, atol=1e-9)
    big = TABLE3 * 10.0                      # centres up to 2.3 kN
    a = abcf(big, force_bound=123.0).controller
    a_free = abcf(big).controller
    ua, ua_free = (np.array(c.law(m, c.theta)).ravel() for c in (a, a_free))
    assert np.max(np.abs(ua_free)) > 123.0
    np.testing.assert_allclose(ua, np.clip(ua_free, -123.0, 123.0), rtol=0, atol=1e-9)
    # inside the bound: bit for bit the controller's own
    small = np.zeros_like(m)
    small[plant.measurement_index("z_s1")] = 1e-4
    np.testing.assert_array_equal(np.array(a.law(small, a.theta)),
                                  np.array(a_free.law(small, a_free.theta)))


def test_bounded_keeps_theta_and_refuses_bad_bounds():
    c = lqr(force_bound=None).controller
    assert bounded(c, 100.0).theta == c.theta and bounded(c, None) is c
    with pytest.raises(ValueError, match="positive finite"):
        bounded(c, -1.0)


def test_contender_with_force_bias_starts_without_transient():
    """ABCF centres with c4 = 150 N command a constant force at zero error: from the zero
    state the body moves by millimetres on a flat road; from its rest state it does not."""
    centres = TABLE3.copy()
    centres[:, 3] = 150.0
    c = abcf(centres, force_bound=500.0)
    case = _flat_case()
    at_rest = compare([c], [case], reference=None, start_at_rest=True)
    from_zero = compare([c], [case], reference=None, start_at_rest=False)
    z = at_rest.results["flat"]["ABCF"].output("z_s1")
    z0 = from_zero.results["flat"]["ABCF"].output("z_s1")
    assert np.ptp(z0) > 1e-3                     # a start-up transient of > 1 mm
    assert np.ptp(z) < 1e-9                      # none from rest
    assert abs(z[0]) > 1e-3                      # the rest is not the zero state
    f = at_rest.results["flat"]["ABCF"].output("F1")
    assert abs(f[0]) > 10.0 and np.ptp(f) < 1e-6    # a bias force, constant
    x = at_rest.rest["ABCF"]
    np.testing.assert_allclose(rest_state(c), x, atol=1e-12)


def test_rest_of_passive_and_lqr_is_the_zero_state():
    for c in (abcf(np.zeros_like(TABLE3)), lqr(force_bound=500.0)):
        assert np.max(np.abs(rest_state(c))) < 1e-12


def test_sweep_specs_with_a_tuned_lqr(lqr_file):
    specs = contender_specs("passive,abcf,lqr", lqr=lqr_file, force_bound=250.0)
    assert [s.name for s in specs] == ["passive", "ABCF", "LQR", "LQR-Bryson"]
    assert specs[2].lqr_weights != specs[3].lqr_weights
    assert all(s.key_material()["force_bound"] == 250.0 for s in specs[1:])
    assert specs[2].build().info["force_bound_N"] == 250.0
    assert specs[3].build().name == "LQR-Bryson"


def test_compare_cli_with_lqr_and_force_bound(tmp_path, lqr_file, capsys):
    import json
    code = compare_main(["--lqr", str(lqr_file), "--case", "pitch_torque", "--duration", "0.6",
                         "--force-bound", "300", "--no-pdf", "--quiet", "--out",
                         str(tmp_path / "cmp")])
    assert code == 0
    text = capsys.readouterr().out
    assert "LQR-Bryson" in text and "force peak [N]" in text and "+-300 N" in text
    data = json.loads((tmp_path / "cmp" / "comparison.json").read_text())
    assert [c["name"] for c in data["contenders"]] == ["passive", "ABCF", "LQR", "LQR-Bryson"]
    assert "starts at its own rest" in data["settings"]["start"]
    csv = (tmp_path / "cmp" / "comparison.csv").read_text().splitlines()[0]
    assert "authority.force.peak_N" in csv and "authority.valve.peak_ratio" in csv
    with pytest.raises(ValueError, match="--force-bound must be a positive"):
        compare_main(["--force-bound", "0", "--quiet", "--out", str(tmp_path / "c2")])


def test_every_contender_name_gives_a_valid_compiled_function_name():
    """'LQR-Bryson' once made CasADi refuse the sweep's cost function (a traceback)."""
    from dataclasses import replace

    from analysis.contenders import passive
    for name in ("LQR-Bryson", "ABCF s3", "a--b__c", "-"):
        runner = replace(passive(), name=name).cost_runner(workers=1)
        assert runner is not None
