"""LQR tuning (``--controller lqr``): candidates, unstable designs, budget, resume, result file."""

import json

import numpy as np
import pytest

from model.controllers.lqr_weights import LQRWeights
from model.controllers.lqr import closed_loop_poles, design_lqr
from model.roads.profiles import training_road
from tuning.abc import main
from tuning.lqr_loop import LQRTrainingLoop, LQRTuningSettings
from tuning.results import read_lqr_result, read_result
from tuning.settings import TuningSettings
from tuning.tune import tune

SMALL = dict(controller="lqr", mode="joint", n_food=4, cycles=2, periods=0.5)


@pytest.fixture(scope="module")
def lqr_loop():
    return LQRTrainingLoop(road=training_road(periods=0.5))


def test_candidate_is_log10_of_the_bryson_values():
    s = LQRTuningSettings()
    w = s.weights(s.vector(LQRWeights()))
    for name in s.names:
        assert getattr(w, name) == pytest.approx(getattr(LQRWeights(), name), rel=1e-12)
    assert np.all(s.bounds[:, 0] < s.vector(LQRWeights()))
    assert np.all(s.vector(LQRWeights()) < s.bounds[:, 1])


def test_bryson_candidate_costs_equal_an_independent_simulation(lqr_loop):
    """The batch cost of the Bryson weights equals the ISE of a trajectory simulated with
    the gain of design_lqr and the same force bound."""
    from model.controllers.lqr import lqr_controller
    from model.simulation import Simulator

    x = lqr_loop.settings.vector(LQRWeights())
    got = lqr_loop.costs(x[None]).batch.ise[0]
    design = design_lqr()
    sim = Simulator(True, "force", controller=lqr_controller(design, force_bound=500.0))
    res = sim.run(lqr_loop.road)
    want = [res.metrics([n])[n]["ise"] for n in ("z_s1", "z_s2", "z_s3", "z_s4", "z_us5")]
    np.testing.assert_allclose(got, want, rtol=1e-9)


def _unstable_weights():
    """Weights whose design is not stable on the full plant: found by a seeded search,
    each checked with closed_loop_poles (independent of the loop's own check)."""
    s = LQRTuningSettings()
    rng = np.random.default_rng(0)
    for _ in range(200):
        x = s.bounds[:, 0] + rng.random(len(s.names)) * np.diff(s.bounds, axis=1)[:, 0]
        try:
            d = design_lqr(weights=s.weights(x))
        except ValueError:
            return x
        if np.max(closed_loop_poles(d).real) >= 0:
            return x
    pytest.skip("no unstable design found in 200 seeded candidates")


def test_unstable_design_gets_infinite_cost_and_counts_as_diverged(lqr_loop):
    bad = _unstable_weights()
    good = lqr_loop.settings.vector(LQRWeights())
    out = lqr_loop.costs(np.vstack([good, bad, good]))
    assert out.unstable.tolist() == [False, True, False]
    assert np.all(np.isinf(out.batch.ise[1])) and out.batch.diverged[1]
    assert np.all(np.isfinite(out.batch.ise[[0, 2]]))
    np.testing.assert_array_equal(out.batch.ise[0], out.batch.ise[2])


def test_unstable_designs_do_not_stop_the_run(lqr_loop, monkeypatch):
    """Every other candidate refused as unstable: the run goes on, counts them, and finds
    a finite best."""
    import tuning.lqr_loop as mod

    calls = {"n": 0}
    real = mod.is_stable

    def every_other(poles, margin=0.0):
        calls["n"] += 1
        return real(poles, margin) and calls["n"] % 2 == 0

    monkeypatch.setattr(mod, "is_stable", every_other)
    res = tune(TuningSettings(**SMALL, seed=3), loop=lqr_loop)
    s = res.stats
    assert s["unstable_designs"] >= 4
    assert s["diverged"] >= s["unstable_designs"] and s["rejected"] >= s["unstable_designs"]
    assert s["closed_loop_simulations"] == 4 + 2 * 2 * 4
    assert np.isfinite(res.history[-1, 0])


def test_budget_history_and_bounds(lqr_loop):
    res = tune(TuningSettings(**SMALL, seed=1), loop=lqr_loop)
    assert res.centres is None and res.controller == "lqr"
    assert res.stats["closed_loop_simulations"] == 4 + 2 * 2 * 4
    assert res.best_per_cycle.shape == (3, len(LQRTuningSettings().names))
    assert np.all(np.diff(res.history[:, 0]) <= 0)
    b = LQRTuningSettings().bounds
    assert np.all(res.best_per_cycle >= b[:, 0]) and np.all(res.best_per_cycle <= b[:, 1])
    # the reported ISE is the best's, re-simulated
    np.testing.assert_array_equal(res.ise, lqr_loop.costs(res.best_per_cycle[-1][None]).batch.ise[0])
    assert res.history[-1, 0] == pytest.approx(np.mean(res.ise / res.passive_ise), rel=1e-12)
    assert res.gain.shape == (5, 16)


def test_resume_after_interruption_equals_uninterrupted(tmp_path, lqr_loop):
    settings = TuningSettings(**{**SMALL, "cycles": 4}, seed=11)
    full = tune(settings, loop=lqr_loop)
    ck = tmp_path / "checkpoint.json"

    def stop_after_two(state, best):
        if state.cycle == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        tune(settings, loop=lqr_loop, checkpoint=ck, progress=stop_after_two)
    saved = json.loads(ck.read_text())
    assert saved["run"]["settings"]["controller"] == "lqr"
    resumed = tune(settings, loop=lqr_loop, checkpoint=ck, resume=True)
    np.testing.assert_array_equal(resumed.best_per_cycle, full.best_per_cycle)
    np.testing.assert_array_equal(resumed.history, full.history)
    assert resumed.stats == full.stats
    # an ABCF run cannot resume an LQR checkpoint
    with pytest.raises(ValueError, match="controller is 'abcf' here but 'lqr'"):
        from tuning.checkpoint import read_checkpoint
        from tuning.fingerprint import run_fingerprint
        read_checkpoint(ck, run_fingerprint(TuningSettings(**{**SMALL, "cycles": 4,
                                                               "controller": "abcf", "seed": 11}),
                                         lqr_loop))


def test_lqr_settings_refuse_abcf_options():
    with pytest.raises(ValueError, match="mode 'joint'"):
        TuningSettings(controller="lqr")
    with pytest.raises(ValueError, match="fix_c4"):
        TuningSettings(controller="lqr", mode="joint", fix_c4=True)
    with pytest.raises(ValueError, match="force_bound"):
        LQRTuningSettings(force_bound=0.0)
    with pytest.raises(ValueError, match="log_bounds"):
        LQRTuningSettings(log_bounds=(("heave", 1.0, 0.0),))


def test_cli_end_to_end_tiny_budget(tmp_path, capsys):
    out = tmp_path / "lqr"
    code = main(["--controller", "lqr", "--food-sources", "2", "--cycles", "1",
                 "--horizon", "1.5", "--out", str(out), "--quiet", "--force-bound", "400"])
    assert code == 0
    text = capsys.readouterr().out
    assert "Tuned LQR largest acceptable values" in text and "+-400 N" in text
    r = read_lqr_result(out / "abc_result.json")
    assert r.force_bound == 400.0 and r.data["controller"] == "lqr"
    assert r.data["schema_version"] == 2
    assert r.stats["closed_loop_simulations"] == 2 + 2 * 2 * 1
    w = LQRWeights(**r.weights)
    assert np.log10(w.heave) == pytest.approx(r.data["lqr_log10_weights"]["heave"], rel=1e-12)
    assert (out / "abc_report.pdf").stat().st_size > 10_000
    _check_lqr_mat(out / "abc_result.mat", r, tmp_path / "linear")
    with pytest.raises(ValueError, match="read it with tuning.results.read_lqr_result"):
        read_result(out / "abc_result.json")
    # resume of the finished run: the same result
    assert main(["--controller", "lqr", "--food-sources", "2", "--cycles", "1",
                 "--horizon", "1.5", "--out", str(out), "--quiet", "--force-bound", "400",
                 "--resume", "--no-pdf"]) == 0
    assert read_lqr_result(out / "abc_result.json").weights == r.weights


def _cells(a) -> list[str]:
    return [str(v[0]) for v in np.asarray(a).ravel()]


def _check_lqr_mat(path, r, linear_dir):
    """abc_result.mat alone with the linear model's .mat gives A - B K: its eigenvalues are the
    closed loop the LQR code reports (model.controllers.lqr.closed_loop_poles)."""
    from scipy.io import loadmat
    from analysis.linear.files import export_linear_system
    from model.dynamics import build_plant
    from model.parameters import Parameters
    mat = loadmat(path)
    assert _cells(mat["K_state_names"]) == list(r.data["lqr_state_names"])
    assert _cells(mat["K_state_units"])[:4] == ["m", "rad", "rad", "m"]
    assert float(mat["force_bound_N"][0, 0]) == 400.0 and "A - B*K_linear" in str(mat["law"][0])
    assert np.array_equal(mat["K"], np.asarray(r.gain, float))
    _, lin_path = export_linear_system(build_plant(True, "force"), Parameters(), linear_dir, "mat")
    lin = loadmat(lin_path)
    assert _cells(lin["StateName"]) == _cells(mat["linear_state_names"])
    assert _cells(lin["StateUnit"])[-1] == "MPa" and "Pa" in _cells(lin["OutputUnit"])
    inputs = _cells(lin["InputName"])
    B = lin["B"][:, [inputs.index(f"F_d{i}") for i in range(1, 6)]]
    poles = np.linalg.eigvals(lin["A"] - B @ mat["K_linear"])
    design = design_lqr(weights=LQRWeights(**r.weights), model=r.design_model)
    np.testing.assert_allclose(design.K, mat["K"], rtol=1e-12, atol=0)
    expected = closed_loop_poles(design)
    got = poles[np.lexsort((poles.imag, np.abs(poles)))]
    assert np.all(expected.real < 0)
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-9)


def test_cli_refuses_abcf_options_with_lqr(tmp_path):
    for extra, msg in ((["--symmetric"], "symmetric are ABCF settings"),
                       (["--mode", "cooperative"], "mode 'joint'"),
                       (["--force-bound", "-1"], "--force-bound")):
        with pytest.raises(ValueError, match=msg):
            main(["--controller", "lqr", *extra, "--out", str(tmp_path / "x"), "--quiet"])
    with pytest.raises(ValueError, match="apply to controller 'lqr'"):
        main(["--force-bound", "300", "--out", str(tmp_path / "y"), "--quiet"])
