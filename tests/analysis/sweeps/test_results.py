"""The costs (eq. 20 per sample), one batch, the statistics and the files (a result set
with a manifest written last)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from analysis import sweeps as sw
from model.evaluation.metrics import eq20_cost
from analysis.sweeps import SweepSettings, define_sweeps, evaluate_sweep, monte_carlo_stats
from analysis.sweeps import cli

FIVE = ("z_s1", "z_s2", "z_s3", "z_s4", "z_us5")
QUICK = ["--quick", "--sweeps", "fig13a", "--contenders", "passive", "--duration", "1",
         "--quiet"]


def test_passive_J_equals_direct_simulation(passive_runner, passive_sim):
    """J of a sweep point = 0.5 sum_k sum_i z_i^2 of a Simulator run (eq. 20 per sample)."""
    s = SweepSettings(points=2, duration=3.0)
    spec_a, spec_c = define_sweeps(["fig13a", "fig13c"], s)
    sim = passive_sim
    for spec, i in ((spec_a, 1), (spec_c, 0)):
        costs = evaluate_sweep(spec, passive_runner, "passive")
        p = spec.points[i]
        res = sim.run(spec.road.build(p.road), spec.parameters(i), torque_x=p.torque_x,
                      torque_y=p.torque_y)
        for point5, last in (("seat", "z_us5"), ("body", "z_s5")):
            direct = 0.5 * sum(np.sum(res.output(n) ** 2) for n in FIVE[:4] + (last,))
            assert costs.J(point5)[i] == pytest.approx(direct, rel=1e-10)
        assert not costs.rejected.any()


def _costs(ise, diverged=(), relief=()):
    ise = np.asarray(ise, float)
    n = ise.shape[0]
    flag = lambda idx: np.isin(np.arange(n), idx)  # noqa: E731
    zeros = np.zeros(n)
    return sw.SweepCosts("fig13a", "ABCF", 1e-3, ise, np.abs(ise), zeros, zeros, zeros,
                         flag(diverged), 0.1 * flag(relief), zeros, zeros)


def test_J_is_eq20_cost_of_the_five_points_and_inf_when_rejected():
    rng = np.random.default_rng(1)
    ise = rng.uniform(0.0, 1e-3, (4, len(sw.SIGNALS)))
    k = _costs(ise, diverged=[2, 3], relief=[1])
    seat = [sw.SIGNALS.index(n) for n in FIVE]
    body = [sw.SIGNALS.index(n) for n in FIVE[:4] + ("z_s5",)]
    assert np.array_equal(k.J("seat")[:2], eq20_cost(ise[:2, seat], 1e-3))
    assert np.array_equal(k.J("body")[:2], eq20_cost(ise[:2, body], 1e-3))
    assert np.all(np.isinf(k.J()[2:])) and k.rejected.tolist() == [False, False, True, True]
    with pytest.raises(ValueError, match="point5 must be 'seat'"):
        k.J("wheel")


def test_costs_round_trip_through_json_with_inf_as_a_string():
    ise = np.array([[1e-4] * 6, [np.inf] * 6])
    k = _costs(ise, diverged=[1])
    text = json.dumps(sw.SweepsResult((), (), {}, {}).to_dict())  # an empty result is JSON-able
    assert '"sweeps": {}' in text
    from model.workbench.files import jsonable
    data = json.loads(json.dumps(jsonable(k.to_dict()), allow_nan=False))
    assert data["ise"][1][0] == "inf"
    back = sw.SweepCosts.from_dict(data)
    assert back.cached and np.array_equal(back.ise, ise) and np.array_equal(back.J(), k.J())
    joined = sw.SweepCosts.concatenate([k, back])
    assert joined.ise.shape == (4, 6) and joined.rejected.tolist() == [False, True, False, True]


def test_J_grows_with_amplitude_nearly_quadratically(passive_runner):
    """Passive vehicle: J(0.1 m) / J(0.01 m) is close to 100 (nearly linear plant).

    Measured (10 s): sine 99.9998, square 101.03 (the cubic spring and quadratic
    damper terms add about 1 % on the square road's 20 cm steps).
    """
    s = SweepSettings(points=4, duration=10.0)
    for name, lo, hi in (("fig13a", 99.0, 101.0), ("fig13b", 99.0, 104.0)):
        (spec,) = define_sweeps([name], s)
        J = evaluate_sweep(spec, passive_runner, "passive").J()
        assert np.all(np.diff(J) > 0)
        assert lo < J[-1] / J[0] < hi, (name, J[-1] / J[0])


def test_a_road_beyond_supply_pressure_is_simulated_with_its_limits(abcf_runner, tmp_path):
    """A 20 cm road step drives |P_L| past P_s: the relief opens, the wheels leave the
    road and hit their stops, and J is finite (the limits are counted, not rejected)."""
    s = SweepSettings(points=2, amplitude_range=(0.01, 0.1), duration=6.0)
    (spec,) = define_sweeps(["fig13b"], s)
    costs = evaluate_sweep(spec, abcf_runner, "ABCF")
    assert np.all(np.isfinite(costs.J())) and not costs.rejected.any()
    assert costs.pressure_ratio[1] > 1 and costs.relief_fraction[1] > 0
    assert costs.stop_fraction[1] > 0 and costs.airborne_fraction[1] > 0
    assert costs.relief_fraction[0] == 0 and costs.stop_fraction[0] == 0
    result = sw.SweepsResult((spec,), ("ABCF",), {}, {"fig13b": {"ABCF": costs}})
    paths = sw.write_outputs(result, tmp_path)
    data = json.loads(paths["json"].read_text())
    assert data["sweeps"]["fig13b"]["rejected"]["ABCF"] == [False, False]
    rows = paths["csv"].read_text().splitlines()
    head = rows[0].split(",")
    assert head == list(sw.files.CSV_COLUMNS)
    assert float(rows[2].split(",")[head.index("relief_fraction")]) == costs.relief_fraction[1]
    assert paths["pdf"].read_bytes()[:4] == b"%PDF"


def test_monte_carlo_is_summarised(passive_runner, abcf_runner):
    (a,) = define_sweeps(["montecarlo"], SweepSettings(monte_carlo=5, seed=3,
                                                       training_periods=0.5))
    costs = {"passive": evaluate_sweep(a, passive_runner, "passive"),
             "ABCF": evaluate_sweep(a, abcf_runner, "ABCF")}
    result = sw.SweepsResult((a,), ("passive", "ABCF"), {}, {"montecarlo": costs})
    st = monte_carlo_stats(result)
    assert st["passive"]["J"]["n"] == 5
    J = result.J("montecarlo", "ABCF")
    assert st["ABCF"]["J"]["mean"] == pytest.approx(np.mean(J))
    assert st["ABCF"]["J"]["p50"] == pytest.approx(np.median(J))
    ratio = J / result.J("montecarlo", "passive")
    assert st["ABCF"]["beats_passive"] == pytest.approx(np.mean(ratio < 1.0))
    assert st["ABCF"]["ratio_to_passive"]["max"] == pytest.approx(np.max(ratio))
    text = sw.format_summary(result)
    assert a.title in text and "beats pas." in text
    assert result.to_dict()["monte_carlo"] == st


def test_outputs_are_a_result_set_with_a_manifest_written_last(tmp_path):
    out = tmp_path / "out"
    assert cli.main(QUICK + ["--out", str(out)]) == 0
    manifest = json.loads((out / sw.MANIFEST).read_text())
    assert set(manifest["files"]) == {"sweeps.json", "sweeps.csv", "sweeps.pdf"}
    assert manifest["command"].startswith("python -m analysis.sweeps --quick")
    assert sw.read_outputs(out)["point5"] == "seat"
    # a run killed between two writes leaves a file of another run: detected
    csv = out / "sweeps.csv"
    csv.write_text(csv.read_text().replace("passive", "ABCF", 1))
    with pytest.raises(ValueError, match="sweeps.csv does not belong to the result set"):
        sw.read_outputs(out)
    (out / sw.MANIFEST).unlink()
    with pytest.raises(ValueError, match="holds no complete result set"):
        sw.read_outputs(out)
