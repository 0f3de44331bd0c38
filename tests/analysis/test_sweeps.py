"""Tests of analysis.sweeps (Fig. 13 and uncertainty sweeps) and analysis.distributed."""

from __future__ import annotations

import json

import numpy as np
import pytest

from analysis import sweeps as sw
from analysis.sweeps import (
    ContenderSpec,
    SweepSettings,
    contender_specs,
    define_sweeps,
    evaluate_sweep,
    monte_carlo_stats,
    run_sweeps,
    select_sweeps,
)
from model.simulation import Simulator

FIVE = ("z_s1", "z_s2", "z_s3", "z_s4", "z_us5")


@pytest.fixture(scope="module")
def passive_runner():
    return ContenderSpec("passive").cost_runner(workers=2)


@pytest.fixture(scope="module")
def abcf_runner():
    return contender_specs(["abcf"])[0].cost_runner(workers=2)


def test_passive_J_equals_direct_simulation(passive_runner):
    """J of a sweep point = 0.5 sum_k sum_i z_i^2 of a Simulator run (eq. 20 per sample)."""
    s = SweepSettings(points=2, duration=3.0)
    spec_a, spec_c = define_sweeps(["fig13a", "fig13c"], s)
    sim = Simulator(active=False)
    for spec, i in ((spec_a, 1), (spec_c, 0)):
        costs = evaluate_sweep(spec, passive_runner, "passive")
        p = spec.points[i]
        res = sim.run(spec.road.build(p.road), spec.parameters(i), torque_x=p.torque_x,
                      torque_y=p.torque_y)
        for point5, last in (("seat", "z_us5"), ("body", "z_s5")):
            direct = 0.5 * sum(np.sum(res.output(n) ** 2) for n in FIVE[:4] + (last,))
            assert costs.J(point5)[i] == pytest.approx(direct, rel=1e-10)
        assert not costs.rejected.any()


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


def test_overpressure_is_flagged_not_raised(abcf_runner, tmp_path):
    """A 20 cm road step drives |P_L| past P_s: J = inf, rejected, files still written."""
    s = SweepSettings(points=2, amplitude_range=(0.01, 0.1), duration=6.0)
    (spec,) = define_sweeps(["fig13b"], s)
    costs = evaluate_sweep(spec, abcf_runner, "ABCF")
    assert np.isfinite(costs.J()[0]) and not costs.rejected[0]
    assert costs.overpressure[1] and costs.rejected[1] and np.isinf(costs.J()[1])
    result = sw.SweepsResult((spec,), ("ABCF",), {}, {"fig13b": {"ABCF": costs}})
    paths = sw.write_outputs(result, tmp_path)
    data = json.loads(paths["json"].read_text())
    assert data["sweeps"]["fig13b"]["J"]["ABCF"][1] == "inf"
    assert data["sweeps"]["fig13b"]["rejected"]["ABCF"] == [False, True]
    rows = paths["csv"].read_text().splitlines()
    assert rows[2].split(",")[6] == "inf" and rows[2].split(",")[9] == "1"


def test_cache_hit_returns_identical_results_without_recomputing(tmp_path, monkeypatch):
    specs = define_sweeps(["fig13d", "spring"], SweepSettings.quick(duration=2.0,
                                                                    training_periods=0.5))
    contenders = contender_specs(["passive"])
    built = []
    real = ContenderSpec.cost_runner

    def counting(self, workers=2):
        built.append(self.kind)
        return real(self, workers)

    monkeypatch.setattr(ContenderSpec, "cost_runner", counting)
    first = run_sweeps(specs, contenders, cache_dir=tmp_path)
    assert built == ["passive"]
    assert len(list(tmp_path.glob("*.json"))) == 2

    def refuse(*args, **kwargs):
        raise AssertionError("recomputed a cached sweep")

    monkeypatch.setattr(sw.run, "evaluate_sweep", refuse)
    monkeypatch.setattr(ContenderSpec, "cost_runner", refuse)
    second = run_sweeps(specs, contenders, cache_dir=tmp_path)
    for s in specs:
        a, b = first.costs[s.name]["passive"], second.costs[s.name]["passive"]
        assert b.cached and not a.cached
        for k in ("ise", "peak", "pressure_ratio", "saturated_fraction", "diverged"):
            assert np.array_equal(getattr(a, k), getattr(b, k))
    # another setting is another key; --no-cache recomputes
    with pytest.raises(AssertionError, match="recomputed"):
        run_sweeps(specs, contenders, cache_dir=tmp_path, use_cache=False)
    other = define_sweeps(["fig13d"], SweepSettings.quick(duration=2.0, road_seed=1))
    with pytest.raises(AssertionError, match="recomputed"):
        run_sweeps(other, contenders, cache_dir=tmp_path)


def test_cache_key_depends_on_settings_and_provenance():
    (a,) = define_sweeps(["fig13a"], SweepSettings(points=3))
    (b,) = define_sweeps(["fig13a"], SweepSettings(points=4))
    p, q = ContenderSpec("passive"), contender_specs(["abcf"])[0]
    v, code = {"casadi": "1"}, "x"
    assert sw.cache_key(a, p, v, code) == sw.cache_key(a, p, v, code)
    keys = {sw.cache_key(a, p, v, code), sw.cache_key(b, p, v, code),
            sw.cache_key(a, q, v, code), sw.cache_key(a, p, {"casadi": "2"}, code),
            sw.cache_key(a, p, v, "y")}
    assert len(keys) == 5


def test_unknown_sweep_and_empty_range_raise_clear_errors():
    with pytest.raises(ValueError, match=r"unknown sweep 'fig14'; valid names: fig13a"):
        select_sweeps("fig13a,fig14")
    assert select_sweeps("fig13") == sw.FIG13_SWEEPS
    assert select_sweeps("all") == sw.SWEEP_NAMES
    with pytest.raises(ValueError, match="empty range 0.1 .. 0.01 m"):
        SweepSettings(amplitude_range=(0.1, 0.01))
    with pytest.raises(ValueError, match="torque range: empty range 10000 .. 10000 N m"):
        SweepSettings(torque_range=(1e4, 1e4))
    with pytest.raises(ValueError, match="points must be an integer >= 1, got 0"):
        SweepSettings(points=0)
    with pytest.raises(ValueError, match="montecarlo: empty range"):
        define_sweeps(["montecarlo"], SweepSettings(monte_carlo=0))
    with pytest.raises(ValueError, match="unknown contender 'pid'"):
        contender_specs(["passive", "pid"])


def test_cli_errors_are_one_line_and_exit_2(capsys):
    from model.cli import run_main
    for argv, text in ((["--sweeps", "fig13e"], "unknown sweep 'fig13e'"),
                       (["--sweeps", "fig13a", "--amplitudes", "0.1", "0.1"], "empty range"),
                       (["--abc", "/nonexistent/abc_result.json"], "does not exist")):
        assert run_main(sw.main, argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("error: ") and text in err[0], err


def test_cli_writes_json_csv_pdf(tmp_path, capsys):
    out = tmp_path / "out"
    assert sw.main(["--quick", "--sweeps", "fig13a,friction", "--contenders", "passive",
                    "--duration", "2", "--out", str(out), "--quiet"]) == 0
    assert "Table 3" not in capsys.readouterr().err  # no ABCF, no note
    data = json.loads((out / "sweeps.json").read_text())
    assert set(data["sweeps"]) == {"fig13a", "friction"}
    assert data["sweeps"]["fig13a"]["values"] == pytest.approx([0.01, 0.055, 0.1])
    assert data["settings"]["duration"] == 2.0 and data["point5"] == "seat"
    assert (out / "sweeps.pdf").read_bytes()[:4] == b"%PDF"
    assert len((out / "sweeps.csv").read_text().splitlines()) == 1 + 3 + 3
    assert list((out / "cache").glob("*.json"))


def test_monte_carlo_is_seeded_and_summarised(passive_runner, abcf_runner):
    s = SweepSettings(monte_carlo=5, seed=3, training_periods=0.5)
    (a,) = define_sweeps(["montecarlo"], s)
    (b,) = define_sweeps(["montecarlo"], s)
    (c,) = define_sweeps(["montecarlo"], SweepSettings(monte_carlo=5, seed=4))
    assert a.points == b.points and a.points != c.points
    draws = np.array([[v for _, v in p.overrides] for p in a.points])
    assert np.all((draws[:, :3] >= 0.7) & (draws[:, :3] <= 1.3))
    assert np.all((draws[:, 3] >= 0) & (draws[:, 3] <= 200))
    costs = {"passive": evaluate_sweep(a, passive_runner, "passive"),
             "ABCF": evaluate_sweep(a, abcf_runner, "ABCF")}
    result = sw.SweepsResult((a,), ("passive", "ABCF"), {}, {"montecarlo": costs})
    st = monte_carlo_stats(result)
    assert st["passive"]["J"]["n"] == 5
    J = result.J("montecarlo", "ABCF")
    assert st["ABCF"]["J"]["mean"] == pytest.approx(np.mean(J))
    assert st["ABCF"]["J"]["p50"] == pytest.approx(np.median(J))
    assert 0.0 <= st["ABCF"]["beats_passive"] <= 1.0
    assert "Monte Carlo" in sw.format_summary(result)


def test_dask_local_cluster_equals_local_run():
    distributed = pytest.importorskip("distributed")
    from analysis.sweeps.distributed import evaluate_on_cluster
    specs = define_sweeps(["fig13a", "fig13c", "damper"],
                          SweepSettings.quick(points=3, uncertainty_points=3, duration=2.0,
                                              training_periods=0.5))
    contenders = contender_specs(["passive", "abcf"])
    local = run_sweeps(specs, contenders)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        remote = run_sweeps(specs, contenders, scheduler=client, workers=1)
        split = evaluate_on_cluster([(specs[0], contenders[1])], client, workers=1,
                                    points_per_task=1)[0]
    for s in specs:
        for c in local.contenders:
            a, b = local.costs[s.name][c], remote.costs[s.name][c]
            for k in ("ise", "peak", "pressure_ratio", "saturated_fraction", "diverged",
                      "overpressure"):
                assert np.array_equal(getattr(a, k), getattr(b, k)), (s.name, c, k)
    assert np.array_equal(split.ise, local.costs["fig13a"]["ABCF"].ise)


def test_scheduler_without_distributed_gives_clear_error(monkeypatch):
    import sys
    from analysis.sweeps.distributed import require_distributed
    monkeypatch.setitem(sys.modules, "distributed", None)
    with pytest.raises(ValueError, match=r"pip install 'abcf-suspension\[dask\]'"):
        require_distributed()
