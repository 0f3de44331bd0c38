"""Sweep runs start at the contender's rest state: no start-up transient in J."""

from __future__ import annotations

import numpy as np
import pytest

from analysis.contenders import rest_state
from analysis.sweeps import (ContenderSpec, SweepSettings, cache_key, define_sweeps, evaluate_sweep,
                             rest_key, rest_states)
from model.controllers.abcf import TABLE3
from model.parameters import Parameters
from model.roads.profile import RoadProfile

DT = 1e-3


def _biased() -> ContenderSpec:
    """ABCF with a ZE centre c4 of 150 N in every controller: a constant force at rest."""
    c = np.array(TABLE3, float)
    c[:, 3] = 150.0
    return ContenderSpec("abcf", tuple(map(tuple, c.tolist())), source="test: biased c4")


@pytest.fixture(scope="module")
def biased():
    spec = _biased()
    return spec, spec.cost_runner(workers=2)


def _flat(n: int) -> RoadProfile:
    t = np.arange(n) * DT
    return RoadProfile(t, np.zeros((n, 4)), np.zeros((n, 4)), "flat")


def test_rest_states_equal_the_comparisons_rest_state(biased):
    spec, runner = biased
    soft = Parameters().with_overrides({"k_s1": 0.7 * Parameters().to_flat()["k_s1"]})
    x, settled = rest_states(runner, [Parameters(), soft, Parameters()], DT)
    assert settled.all()
    np.testing.assert_array_equal(x[0], x[2])  # one parameter set, one rest state
    contender = spec.build()
    for row, p in zip(x, (Parameters(), soft)):
        ref = rest_state(contender, p, dt=DT)  # the step-by-step simulator's
        np.testing.assert_allclose(row, ref, rtol=1e-6, atol=1e-9)
    assert np.max(np.abs(x[0])) > 1e-4  # the bias really moves the vehicle
    assert np.max(np.abs(x[0] - x[1])) > 1e-6  # and the rest state depends on the springs


def test_a_force_bias_gives_no_start_up_transient(biased):
    """From its rest the biased vehicle stays put: its (offset) costs grow exactly with
    time and its peaks do not grow; from the zero state they do not."""
    spec, runner = biased
    x, settled = rest_states(runner, [Parameters()], DT)
    assert settled.all()
    steps = runner.stepper.n_steps  # whole chunks: no padded step
    one, three = _flat(steps), _flat(3 * steps)
    r1, r3 = runner.run(one, x0=x), runner.run(three, x0=x)
    np.testing.assert_allclose(r3.ise, 3 * r1.ise, rtol=1e-8)
    np.testing.assert_allclose(r3.peak, r1.peak, rtol=1e-8)
    np.testing.assert_allclose(r3.final_state[0], x[0], rtol=1e-7, atol=1e-10)
    z1, z3 = runner.run(one), runner.run(three)
    assert np.max(np.abs(z3.ise[0, :5] / (3 * z1.ise[0, :5]) - 1.0)) > 1e-3  # a transient


def test_sweep_runs_start_at_rest(biased):
    spec, runner = biased
    settings = SweepSettings.quick(amplitude_range=(1e-9, 0.02), points=2)
    fig13b = define_sweeps(["fig13b"], settings)[0]
    costs = evaluate_sweep(fig13b, runner, spec.name)
    assert costs.at_rest.all()
    road = fig13b.road.build(fig13b.points[0].road)
    x, _ = rest_states(runner, [fig13b.parameters(0)], road.dt)
    flat = runner.run(_flat(road.t.size), fig13b.parameters(0), x0=x)
    zero = runner.run(_flat(road.t.size), fig13b.parameters(0))
    # a 1e-9 m road from rest costs what resting costs: the offset, no transient
    np.testing.assert_allclose(costs.ise[0], flat.ise[0], rtol=1e-6)
    assert np.max(np.abs(zero.ise[0, :5] / flat.ise[0, :5] - 1.0)) > 1e-3


def test_the_start_is_part_of_the_cache_key(monkeypatch):
    spec = define_sweeps(["fig13b"], SweepSettings.quick())[0]
    c = ContenderSpec("passive")
    key = cache_key(spec, c, {}, "code")
    import analysis.sweeps.cache as cache_module
    monkeypatch.setattr(cache_module, "rest_key", lambda: {**rest_key(), "tolerance": 1.0})
    assert cache_key(spec, c, {}, "code") != key
