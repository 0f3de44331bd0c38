"""analysis.sweeps --abc SEEDS_FOLDER: every seed swept, J shown as mean and spread."""

from __future__ import annotations

import csv
import json
import math
import statistics as pystats

import numpy as np
import pytest

import analysis.sweeps as sw
from analysis.sweeps import cli
from analysis.sweeps import (SweepCosts, SweepSettings, SweepsResult, contender_specs,
                             define_sweeps, run_sweeps, seed_groups, seeds_spread)
from tests.workers import tasks_in_this_process
from tuning.results import read_result
from tuning.seeds.run import run_seeds
from tuning.settings import TuningSettings

SEEDS = (1, 3, 4)  # with this tiny tuning seed 1 has no rest state (a limit cycle)


@pytest.fixture(scope="module")
def seeds_folder(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep_seeds") / "run"
    with tasks_in_this_process():
        run_seeds(out, TuningSettings(n_food=2, cycles=1, periods=0.5), seeds=SEEDS,
                  processes=2, pdf=False)
    return out


@pytest.fixture(scope="module")
def swept(seeds_folder, tmp_path_factory):
    specs = define_sweeps(["fig13b", "spring"], SweepSettings.quick(points=3,
                                                                    uncertainty_points=3))
    contenders = contender_specs(["passive", "abcf"], abc=seeds_folder)
    cache = tmp_path_factory.mktemp("sweep_seeds_cache")
    return run_sweeps(specs, contenders, cache_dir=cache), contenders, cache


def _spread_reference(values, use):
    """mean, sample std, min, max of the values that count, by the statistics module."""
    v = [float(x) for x, ok in zip(values, use) if ok]
    if not v:
        return None
    return {"mean": pystats.fmean(v), "std": pystats.stdev(v) if len(v) > 1 else 0.0,
            "min": min(v), "max": max(v), "n": len(v)}


def test_one_abcf_contender_per_seed(seeds_folder, swept):
    _, contenders, _ = swept
    assert [c.name for c in contenders] == ["passive"] + [f"ABCF s{s}" for s in SEEDS]
    for c in contenders[1:]:
        r = read_result(seeds_folder / f"seed_{c.seed}" / "abc_result.json")
        np.testing.assert_array_equal(np.asarray(c.centres), r.centres)
        assert c.group == "ABCF" and c.closed_loop == r.closed_loop
    assert len({c for c in contenders}) == len(contenders)  # distinct specs: distinct caches


def test_spread_equals_the_statistics_of_the_per_seed_sweeps(swept):
    result, _, _ = swept
    assert seed_groups(result) == {"ABCF": [f"ABCF s{s}" for s in SEEDS]}
    spread = seeds_spread(result)
    counted = 0
    for sweep in ("fig13b", "spring"):
        e = spread[sweep]["ABCF"]
        assert e["seeds"] == list(SEEDS)
        assert all(1 in left for left in e["left_out"])  # no rest state: left out, named
        Jp = result.J(sweep, "passive")
        for i in range(result.spec(sweep).n):
            J = [result.J(sweep, f"ABCF s{s}")[i] for s in SEEDS]
            use = [math.isfinite(j) and result.costs[sweep][f"ABCF s{s}"].at_rest[i]
                   for j, s in zip(J, SEEDS)]
            assert e["left_out"][i] == [s for s, ok in zip(SEEDS, use) if not ok]
            for quantity, values in (("J", J), ("ratio_to_passive", [j / Jp[i] for j in J])):
                ref = _spread_reference(values, use)
                st = {k: e[quantity][k][i] for k in ("mean", "std", "min", "max", "n")}
                if ref is None:
                    assert st["n"] == 0 and math.isnan(st["mean"])
                    continue
                assert st["n"] == ref["n"]
                assert st["mean"] == pytest.approx(ref["mean"], rel=1e-12)
                assert st["std"] == pytest.approx(ref["std"], rel=1e-9, abs=1e-300)
                assert (st["min"], st["max"]) == (ref["min"], ref["max"])
                counted += ref["n"] > 1
    assert counted > 0  # a spread over more than one seed was checked


def test_a_seed_not_at_rest_or_diverged_is_left_out():
    """Hand-made costs: at a point, one seed diverged and one did not settle."""
    (spec,) = define_sweeps(["fig13b"], SweepSettings.quick(points=2))
    h = 1e-3

    def costs(name, scale, diverged=(False, False), at_rest=(True, True)):
        ise = np.full((2, 6), scale) * np.array([[1.0], [2.0]])
        ise[np.asarray(diverged)] = np.inf
        zero = np.zeros(2)
        return SweepCosts("fig13b", name, h, ise, ise.copy(), zero, zero, zero,
                          np.asarray(diverged), at_rest=np.asarray(at_rest))

    c = {"passive": costs("passive", 4.0), "ABCF s0": costs("ABCF s0", 1.0),
         "ABCF s1": costs("ABCF s1", 2.0, diverged=(False, True)),
         "ABCF s2": costs("ABCF s2", 3.0, at_rest=(True, False))}
    prov = {n: {"group": "ABCF", "seed": int(n[-1])} for n in c if n != "passive"}
    result = SweepsResult((spec,), tuple(c), prov, {"fig13b": c})
    e = seeds_spread(result)["fig13b"]["ABCF"]
    J = {n: c[n].J() for n in c}
    assert e["left_out"] == [[], [1, 2]]
    assert e["J"]["n"] == [3, 1]
    assert e["J"]["mean"][0] == pytest.approx(pystats.fmean(J[n][0] for n in prov))
    assert e["J"]["std"][0] == pytest.approx(pystats.stdev(J[n][0] for n in prov))
    assert e["J"]["mean"][1] == J["ABCF s0"][1] and e["J"]["std"][1] == 0.0
    assert e["ratio_to_passive"]["max"][0] == pytest.approx(3.0 / 4.0)
    table = sw.format_summary(result)
    assert "ABCF (3 seeds)" in table and "ABCF s1" not in table


def test_outputs_show_the_spread(swept, tmp_path):
    result, _, _ = swept
    paths = sw.write_outputs(result, tmp_path)
    data = json.loads(paths["json"].read_text())
    assert data["seed_groups"] == {"ABCF": [f"ABCF s{s}" for s in SEEDS]}
    spread = seeds_spread(result)
    for sweep in ("fig13b", "spring"):
        for k in ("mean", "std", "min", "max"):
            got = [float(v) for v in data["seeds_spread"][sweep]["ABCF"]["J"][k]]
            np.testing.assert_array_equal(got, spread[sweep]["ABCF"]["J"][k])
    with open(paths["spread_csv"], newline="") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == list(sw.SPREAD_COLUMNS)
    assert len(rows) == 2 * (3 + 3)  # J and the ratio at every point of both sweeps
    row = next(r for r in rows if r["sweep"] == "spring" and r["quantity"] == "J"
               and r["index"] == "1")
    assert float(row["mean"]) == spread["spring"]["ABCF"]["J"]["mean"][1]
    assert paths["pdf"].read_bytes()[:4] == b"%PDF"
    figs = dict(sw.sweep_figures(result))
    ax = figs["Fig. 13 a-d: robustness sweeps"].axes[0]
    labels = ax.get_legend_handles_labels()[1]
    assert any("ABCF: min..max over seeds" in t for t in labels)
    assert any(t.startswith("ABCF (mean of 3 seeds)") for t in labels)
    assert not any(t.startswith("ABCF s") for t in labels)


def test_every_seed_is_cached_and_read_back(swept):
    result, contenders, cache = swept
    again = run_sweeps(result.specs, contenders, cache_dir=cache)
    assert all(k.cached for d in again.costs.values() for k in d.values())
    for s in result.specs:
        for n in result.contenders:
            np.testing.assert_array_equal(again.J(s.name, n), result.J(s.name, n))
            np.testing.assert_array_equal(again.costs[s.name][n].at_rest,
                                          result.costs[s.name][n].at_rest)


def test_cli_accepts_a_seeds_folder(seeds_folder, tmp_path, capsys):
    out = tmp_path / "out"
    code = cli.main(["--abc", str(seeds_folder), "--quick", "--sweeps", "fig13b", "--points",
                    "2", "--contenders", "passive,abcf", "--out", str(out), "--quiet"])
    assert code == 0
    err = capsys.readouterr().err
    assert f"ABCF over seeds {list(SEEDS)}" in err
    assert (out / sw.SPREAD_CSV).exists()
