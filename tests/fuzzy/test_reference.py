"""The literal NumPy reference: closed forms, and scikit-fuzzy agreement."""

import numpy as np
import pytest

from fuzzy.reference import (INPUT_CENTRES, implied_area, input_memberships, reference_output,
                             reference_outputs, rule_strengths, skfuzzy_simulation, triangle)
from fuzzy.rules import RULE_TABLE
from fuzzy.settings import FuzzySettings


def test_memberships_partition_unity_and_saturate():
    for x in np.linspace(-2.0, 2.0, 401):
        mu = input_memberships(x, 1.0)
        assert mu.sum() == pytest.approx(1.0, abs=1e-15)
        assert np.count_nonzero(mu) <= 2
    assert input_memberships(-5.0, 1.0)[0] == 1.0
    assert input_memberships(5.0, 1.0)[6] == 1.0
    assert input_memberships(0.05, 20.0)[6] == 1.0  # gain scales into [-1, 1]
    np.testing.assert_allclose(INPUT_CENTRES, np.linspace(-1, 1, 7))
    assert triangle(0.5, 0.0, 1.0, 2.0) == 0.5


def test_implied_areas():
    assert implied_area(1.0, 2.0, "prod") == pytest.approx(2.0)
    assert implied_area(0.5, 2.0, "prod") == pytest.approx(1.0)
    # Clipped triangle: w * a * (2 - a).
    for a in (0.0, 0.25, 0.5, 1.0):
        assert implied_area(a, 3.0, "min") == pytest.approx(3.0 * a * (2.0 - a))
    with pytest.raises(ValueError):
        implied_area(0.5, 1.0, "max")


def test_prod_prod_cog_is_bilinear_interpolation_of_the_table():
    c = np.array([-9.0, -4.0, -1.0, 0.5, 2.0, 5.0, 11.0])
    cmat = c[np.array(RULE_TABLE)]
    rng = np.random.default_rng(3)
    for x, y in rng.uniform(-1.3, 1.3, size=(50, 2)):
        mu, nu = input_memberships(x, 1.0), input_memberships(y, 1.0)
        assert reference_output(x, y, c, (1.0, 1.0)) == pytest.approx(mu @ cmat @ nu, abs=1e-12)


def test_output_half_width_cancels():
    c = np.linspace(-3, 3, 7) ** 3
    for s in (FuzzySettings("min", "min", "cog"), FuzzySettings("prod", "min", "cog")):
        a = reference_output(0.21, -0.47, c, (1, 1), s, output_half_width=1.0)
        b = reference_output(0.21, -0.47, c, (1, 1), s, output_half_width=37.0)
        assert a == pytest.approx(b, rel=1e-14)


def test_strengths_and_vectorised_helper():
    rules = rule_strengths(0.1, -0.2, (1.0, 1.0), "prod")
    assert len(rules) == 49 and sum(a for a, _ in rules) == pytest.approx(1.0)
    out = reference_outputs([0.0, 0.1], [[0.0], [0.2]], np.arange(7.0), (1, 1))
    assert out.shape == (2, 2)
    with pytest.raises(ValueError, match="centres must have 7"):
        reference_output(0.0, 0.0, np.zeros(6), (1, 1))


# --- scikit-fuzzy -----------------------------------------------------------
# scikit-fuzzy implements min AND, min implication, *max* aggregation and the
# centroid of the aggregated set on a discrete universe.  Eq. (11) instead
# sums the areas of the implied sets rule by rule.  The two agree exactly
# when (a) the implied sets do not overlap, so the union's centroid is the
# area-weighted mean of the sets' centres, and (b) no two firing rules share
# a conclusion (max and sum of one term are then the same).  (a) holds by
# construction below: half-width 30 N, centres at least 80 N apart, and an
# output universe that holds every triangle in full; scikit-fuzzy adds the
# clipping points to the universe and integrates piecewise-linear functions
# exactly, so there is no discretisation error either.  Only rounding is
# left: the tolerance is 1e-9 N on outputs of a few hundred N.  Where (b)
# fails the test compares with the max-aggregated variant of eq. (11).
SK_CENTRES = np.array([-290.0, -210.0, -95.0, 5.0, 110.0, 190.0, 320.0])
SK_HALF_WIDTH = 30.0
SK_TOL = 1e-9  # [N]


def _max_aggregated(x, y):
    best = {}
    for a, k in rule_strengths(x, y, (1.0, 1.0), "min"):
        best[k] = max(best.get(k, 0.0), a)
    area = {k: implied_area(a, SK_HALF_WIDTH, "min") for k, a in best.items()}
    return sum(SK_CENTRES[k] * v for k, v in area.items()) / sum(area.values())


@pytest.mark.filterwarnings("ignore::DeprecationWarning")
def test_agrees_with_scikit_fuzzy():
    pytest.importorskip("skfuzzy.control")
    from fuzzy.controller import mamdani_function

    grid = np.linspace(-1.25, 1.25, 31)  # includes points beyond saturation
    x, y = (a.ravel() for a in np.meshgrid(grid, grid))
    sim = skfuzzy_simulation(SK_CENTRES, SK_HALF_WIDTH)
    sim.input["e"] = x
    sim.input["de"] = y
    sim.compute()
    u_sk = np.asarray(sim.output["u"])

    gains = np.array([1.0, 1.0])
    f = mamdani_function("min", "min", "cog").map(x.size)
    u = np.asarray(f(x.reshape(1, -1), y.reshape(1, -1), SK_CENTRES, gains)).ravel()
    distinct = np.array([
        len({k for a, k in rule_strengths(a, b, gains, "min") if a > 0})
        == sum(1 for s, _ in rule_strengths(a, b, gains, "min") if s > 0)
        for a, b in zip(x, y)
    ])
    assert 0.1 < distinct.mean() < 0.9  # both cases are well represented
    np.testing.assert_allclose(u_sk[distinct], u[distinct], rtol=0, atol=SK_TOL)
    # Elsewhere scikit-fuzzy is eq. (11) with max instead of sum per conclusion ...
    u_max = np.array([_max_aggregated(a, b) for a, b in zip(x, y)])
    np.testing.assert_allclose(u_sk, u_max, rtol=0, atol=SK_TOL)
    # ... which is a genuinely different controller.
    assert np.max(np.abs(u_sk - u)[~distinct]) > 1.0
