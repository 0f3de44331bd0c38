"""BatchCostRunner from a given initial state: the same numbers in both kernels, the
simulator's final state, and refused bad shapes."""

import shutil

import casadi as ca
import numpy as np
import pytest

from model.compute.batch import BatchCostRunner
from model.compute.cpu import best_isa
from model.dynamics import build_plant
from model.feedback import controlled_signals, corner_feedback
from model.roads.profile import RoadProfile
from model.roads.profiles import sine_road
from model.simulation import Simulator

pytestmark = pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc")

FIELDS = ("ise", "peak", "pressure_ratio", "saturated_steps", "clamped_steps", "diverged",
          "relief_steps", "stop_steps", "airborne_steps", "final_state")
STEPS = 400


@pytest.fixture(scope="module")
def pieces():
    plant = build_plant(active=True)
    m = ca.SX.sym("m", len(plant.measurement_names))
    z, _ = controlled_signals(plant, m)
    signals = ca.Function("x0_errors", [m], [z])
    return plant, signals, corner_feedback(plant)


def _start(plant, scale):
    """A state away from rest: displacements of a few mm, no pressure."""
    rng = np.random.default_rng(7)
    x = np.zeros(plant.nx)
    x[:10] = scale * rng.uniform(-1, 1, 10)
    return x


def _flat(n):
    t = np.arange(n) * 1e-3
    return RoadProfile(t, np.zeros((n, 4)), np.zeros((n, 4)), "flat")


def test_initial_state_is_used_and_the_final_state_is_the_simulators(pieces):
    plant, signals, ctl = pieces
    runner = BatchCostRunner(plant, signals, ctl, kernel="scalar", chunk_steps=STEPS,
                             name="x0_scalar", workers=1)
    x0 = _start(plant, 0.004)
    road = _flat(3 * STEPS)  # three whole chunks: no padded step
    zero = runner.run(road)
    moved = runner.run(road, x0=x0)
    assert np.all(zero.ise == 0.0) and np.all(zero.final_state == 0.0)
    assert np.all(moved.ise[0, :4] > 0.0)  # the corners start displaced
    # independent reference: the step-by-step simulator from the same state
    sim = Simulator(active=True, controller=ctl)
    ref = sim.run(_flat(3 * STEPS + 1), x0=x0)
    np.testing.assert_allclose(moved.final_state[0], ref.states[-1], rtol=1e-9, atol=1e-14)


@pytest.mark.skipif(best_isa() is None, reason="this CPU has neither AVX2 nor AVX-512")
def test_vector_kernel_equals_scalar_to_the_bit_from_initial_states(pieces):
    plant, signals, ctl = pieces
    kw = dict(chunk_steps=STEPS, name="x0_lanes")
    t = np.arange(2 * STEPS + 37) * 1e-3  # padded last chunk
    roads = [sine_road(t, 0.01, 1.0), _flat(t.size), sine_road(t, 0.005, 2.0)]
    x0 = np.array([_start(plant, s) for s in (0.0, 0.003, -0.002)])
    scalar = BatchCostRunner(plant, signals, ctl, kernel="scalar", **kw)
    vector = BatchCostRunner(plant, signals, ctl, kernel="simd", **kw)
    a = scalar.run(roads, None, x0=x0)
    b = vector.run(roads, None, x0=x0)
    for f in FIELDS:
        np.testing.assert_array_equal(getattr(a, f), getattr(b, f), err_msg=f)
    assert len(set(a.ise[:, 0])) == 3
    one = vector.run(roads[1], None, x0=x0[1])  # one state for one run: the same lane
    np.testing.assert_array_equal(one.ise[0], b.ise[1])


def test_bad_initial_states_are_refused(pieces):
    plant, signals, ctl = pieces
    runner = BatchCostRunner(plant, signals, ctl, kernel="scalar", chunk_steps=STEPS,
                             name="x0_scalar", workers=1)
    road = _flat(STEPS)
    with pytest.raises(ValueError, match="x0 must have"):
        runner.run(road, x0=np.zeros(plant.nx + 1))
    with pytest.raises(ValueError, match="x0: got 2 values for a batch of 3"):
        runner.run([road] * 3, x0=np.zeros((2, plant.nx)))
    with pytest.raises(ValueError, match="finite"):
        runner.run(road, x0=np.full(plant.nx, np.nan))
