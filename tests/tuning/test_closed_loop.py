"""The compiled ABCF closed loop against independent paths."""

import numpy as np
import pytest

from model.roads.profile import RoadProfile, time_grid
from model.controllers.abcf import CONTROLLED_POINTS, TABLE3, ClosedLoopSettings, pack_theta
from model.roads.profiles import training_road
from tuning.closed_loop import TrainingLoop


def flat(duration=2.0, dt=1e-3):
    t = time_grid(duration, dt)
    return RoadProfile(t, np.zeros((t.size, 4)), np.zeros((t.size, 4)), "flat")


def test_training_road_is_the_papers():
    road = training_road()
    period = 1 / 0.3334
    assert road.duration == pytest.approx(3 * period)
    assert road.dt == pytest.approx(period / 3000)
    assert road.height[0, 0] == 0.01 and np.all(road.height[:, 0] == road.height[:, 3])


def test_cost_ise_equals_simulated_ise(short_loop):
    """The accumulated cost and a full simulation (outputs recorded) agree to rounding."""
    rng = np.random.default_rng(3)
    centres = rng.uniform(-300, 300, (5, 7))
    cost = short_loop.costs(centres)
    res = short_loop.simulate(centres)
    for i, name in enumerate(CONTROLLED_POINTS):
        m = res.metrics([name])[name]
        assert cost.ise[0, i] == pytest.approx(m["ise"], rel=1e-12)
        assert cost.peak[0, i] == pytest.approx(m["peak"], rel=1e-12)
    P_s = short_loop.parameters.hydraulics.P_s
    p_max = max(np.abs(res.output(f"P_L{i}")).max() for i in range(1, 6))
    assert cost.pressure_ratio[0] == pytest.approx(p_max / P_s, rel=1e-12)


def test_zero_centres_equal_open_loop_zero_force(short_loop, active_sim):
    """All centres 0 -> u = 0 -> the active plant with a zero force command."""
    cost = short_loop.costs(np.zeros((5, 7)))
    res = active_sim.run(short_loop.road)
    expected = [res.metrics([n])[n]["ise"] for n in CONTROLLED_POINTS]
    np.testing.assert_allclose(cost.ise[0], expected, rtol=1e-12)


def test_passive_ise_is_the_passive_vehicles(short_loop, passive_sim):
    res = passive_sim.run(short_loop.road)
    np.testing.assert_allclose(short_loop.passive_ise(),
                               [res.metrics([n])[n]["ise"] for n in CONTROLLED_POINTS], rtol=1e-14)


def test_batch_on_threads_equals_one_by_one(short_loop):
    rng = np.random.default_rng(5)
    centres = rng.uniform(-400, 400, (5, 5, 7))
    batch = short_loop.costs(centres)
    for k in range(5):
        np.testing.assert_array_equal(batch.ise[k], short_loop.costs(centres[k]).ise[0])


def test_table3_beats_passive(short_loop):
    ratio = short_loop.costs(TABLE3).ise[0] / short_loop.passive_ise()
    assert np.all(ratio < 1.0)


@pytest.mark.parametrize("controller,output,sign", [(0, "z_s1", 1), (4, "z_us5", 1)])
def test_positive_output_pushes_its_mass_up(short_loop, controller, output, sign):
    """A constant +100 N output (all centres 100: partition of unity) lifts the controlled point.

    For the seat this checks the sign flip F_d,5 = -u_5 (docs/fuzzy.md, docs/tuning.md).
    """
    centres = np.zeros((5, 7))
    centres[controller] = 100.0
    res = short_loop.simulate(centres, road=flat())
    assert sign * res.output(output)[-1] > 1e-4
    if controller == 4:
        assert res.output("F5")[-1] == pytest.approx(-100.0, abs=2.0)


def test_diverging_candidate_costs_inf_and_is_flagged():
    """RK4 at h = 10 ms is unstable for the force loop: flagged, never a crash."""
    from model.roads.profiles import square_road
    road = square_road(time_grid(3.0, 1e-2))
    loop = TrainingLoop(road=road)
    cost = loop.costs(np.stack([TABLE3, TABLE3]))
    assert cost.diverged.all() and np.all(np.isinf(cost.ise))


def test_bad_centres_rejected(short_loop):
    with pytest.raises(ValueError, match="shape"):
        short_loop.costs(np.zeros((4, 7)))
    with pytest.raises(ValueError, match="NaN"):
        short_loop.costs(np.full((5, 7), np.nan))
    with pytest.raises(ValueError, match="centres must have shape"):
        pack_theta(np.zeros(3), np.zeros((2, 5)))


def test_settings_validated():
    with pytest.raises(ValueError, match="actuator must be one of 'force', 'valve'"):
        ClosedLoopSettings(actuator="magic")
    with pytest.raises(ValueError, match="gain_e must be positive"):
        ClosedLoopSettings(gain_e=-1.0)
