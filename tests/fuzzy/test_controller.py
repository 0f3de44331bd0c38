"""The CasADi controller against the literal NumPy reference and itself."""

import casadi as ca
import numpy as np
import pytest

from fuzzy.controller import (FuzzySettings, all_settings, count_operations, mamdani_bank,
                              mamdani_expression, mamdani_function)
from fuzzy.reference import reference_output
from fuzzy.rules import RULE_TABLE

SETTINGS = all_settings()
IDS = [s.label for s in SETTINGS]
GAINS = np.array([25.0, 4.0])  # g_e [1/m], g_de [s/m]


def _tolerance(c):
    """Agreement to 1e-12 relative to the size of the centres [N]."""
    return 1e-12 * max(1.0, float(np.max(np.abs(c))))


def _points(rng, n_random=150):
    """Random points plus set centres, ties, zero and far-out values."""
    grid = np.arange(-9, 10) / 6.0  # apexes, midpoints (ties) and beyond
    special = np.array(np.meshgrid(grid, grid)).reshape(2, -1).T
    far = np.array([[0.0, 0.0], [1e6, -1e6], [-1e12, 1e-300], [3.0, 1e300], [-1.0, 1.0]])
    rand = rng.uniform(-1.6, 1.6, size=(n_random, 2))
    normalised = np.vstack([special, far, rand])
    return normalised[:, 0] / GAINS[0], normalised[:, 1] / GAINS[1]


def _evaluate(f, e, de, c, g):
    mapped = f.map(e.size)
    return np.asarray(mapped(e.reshape(1, -1), de.reshape(1, -1), c, g)).ravel()


@pytest.fixture(scope="module")
def rng():
    return np.random.default_rng(20240521)


@pytest.fixture(scope="module")
def centres(rng):
    return np.sort(rng.normal(scale=150.0, size=7))


@pytest.mark.parametrize("settings", SETTINGS, ids=IDS)
def test_fast_agrees_with_numpy_reference(settings, rng, centres):
    e, de = _points(rng)
    u = _evaluate(mamdani_function(settings=settings), e, de, centres, GAINS)
    ref = np.array([reference_output(a, b, centres, GAINS, settings) for a, b in zip(e, de)])
    np.testing.assert_allclose(u, ref, rtol=0, atol=_tolerance(centres))


@pytest.mark.parametrize("settings", SETTINGS, ids=IDS)
def test_fast_equals_naive(settings, rng):
    c = rng.normal(scale=200.0, size=7)  # unsorted centres too
    e, de = _points(rng, n_random=400)
    fast = _evaluate(mamdani_function(settings=settings), e, de, c, GAINS)
    naive = _evaluate(mamdani_function(settings=settings, formulation="naive"), e, de, c, GAINS)
    np.testing.assert_allclose(fast, naive, rtol=0, atol=_tolerance(c))


@pytest.mark.parametrize("settings", SETTINGS, ids=IDS)
def test_output_within_centres_and_finite(settings, rng):
    c = rng.normal(scale=300.0, size=7)
    e, de = _points(rng, n_random=300)
    for formulation in ("fast", "naive"):
        u = _evaluate(mamdani_function(settings=settings, formulation=formulation), e, de, c, GAINS)
        assert np.all(np.isfinite(u))
        assert np.all(u >= c.min() - _tolerance(c)) and np.all(u <= c.max() + _tolerance(c))


@pytest.mark.parametrize("settings", SETTINGS, ids=IDS)
def test_odd_for_antisymmetric_centres(settings, rng):
    # Table 1 is exactly antisymmetric, so u(-e, -de) = -u(e, de) whenever
    # c[6 - k] = -c[k], for every operator and defuzzifier.
    half = rng.uniform(50.0, 300.0, size=3)
    c = np.concatenate([-half, [0.0], half[::-1]])
    e, de = _points(rng)
    f = mamdani_function(settings=settings)
    np.testing.assert_allclose(
        _evaluate(f, -e, -de, c, GAINS), -_evaluate(f, e, de, c, GAINS),
        rtol=0, atol=_tolerance(c),
    )


def test_table_3_centres_are_odd_to_their_own_asymmetry():
    # Table 3 (controller 1) is antisymmetric up to c4 = -0.0382 and a few
    # 0.1 N; the output is odd to within that.
    c = np.array([0.0, -30.1142, -220.6008, -0.0382, 220.4156, 29.7895, 0.0])
    f = mamdani_function()
    e = np.linspace(-0.06, 0.06, 25)
    de = np.linspace(-0.3, 0.3, 25)
    asym = _evaluate(f, e, de, c, GAINS) + _evaluate(f, -e, -de, c, GAINS)
    assert np.max(np.abs(asym)) <= 2 * np.max(np.abs(c + c[::-1])) + 1e-12


@pytest.mark.parametrize("settings", SETTINGS, ids=IDS)
def test_on_a_set_centre_the_output_is_that_rules_centre(settings):
    # With both inputs on apexes exactly one rule fires, with strength 1.
    c = np.arange(7.0) * 10.0 - 30.0
    f = mamdani_function(settings=settings)
    for i in range(7):
        for j in range(7):
            u = float(f((i - 3) / 3.0 / GAINS[0], (j - 3) / 3.0 / GAINS[1], c, GAINS))
            assert u == pytest.approx(c[RULE_TABLE[i][j]], abs=1e-12)


def test_mean_of_maximum_handles_ties():
    # e on the ZE apex, de halfway between ZE and PS: rules (ZE, ZE) -> ZE and
    # (ZE, PS) -> PM tie at strength 1/2 (product 1/2, min 1/2).
    c = np.array([-3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0]) * 100.0
    de = 1.0 / 6.0 / GAINS[1]
    for and_op in ("prod", "min"):
        f = mamdani_function(and_op, "min", "mom")
        assert float(f(0.0, de, c, GAINS)) == pytest.approx((c[3] + c[5]) / 2, abs=1e-12)
    # Just off the tie, by more than the tolerance, the larger rule wins ...
    f = mamdani_function("prod", "prod", "mom")
    assert float(f(0.0, de * (1 - 1e-6), c, GAINS)) == pytest.approx(c[3])
    # ... and within the tolerance it is still a tie.
    assert float(f(0.0, de * (1 - 1e-12), c, GAINS)) == pytest.approx((c[3] + c[5]) / 2)


def test_no_nan_at_zero_and_with_zero_gains():
    c = np.linspace(-100.0, 100.0, 7)
    for s in SETTINGS:
        f = mamdani_function(settings=s)
        for g in ([0.0, 0.0], [1e-300, 1e300], [1.0, 1.0]):
            assert np.isfinite(float(f(0.0, 0.0, c, g)))


def test_derivatives_are_finite():
    e = ca.SX.sym("e")
    de = ca.SX.sym("de")
    c = ca.SX.sym("c", 7)
    g = ca.SX.sym("g", 2)
    for s in SETTINGS:
        u = mamdani_expression(e, de, c, g, s)
        jac = ca.Function("du", [e, de, c, g], [ca.jacobian(u, ca.vertcat(e, de, c))])
        for point in [(0.0, 0.0), (1e3, -1e3), (1.0 / 75.0, 1.0 / 24.0)]:
            val = np.asarray(jac(*point, np.linspace(-1, 1, 7), GAINS))
            assert np.all(np.isfinite(val))


def test_fast_is_much_cheaper_than_naive():
    counts = {}
    for s in SETTINGS:
        fast = count_operations(mamdani_function(settings=s))
        naive = count_operations(mamdani_function(settings=s, formulation="naive"))
        counts[s.label] = (fast.operations, naive.operations)
        assert fast.operations < naive.operations
    # The default is the cheapest by far: no division, 100 operations.
    assert counts["prod-prod-cog"][0] == min(f for f, _ in counts.values())
    assert counts["prod-prod-cog"][0] <= 110


def test_bank_equals_individual_controllers(rng):
    n = 5
    s = FuzzySettings("min", "prod", "cog")
    bank = mamdani_bank(n, s)
    single = mamdani_function(settings=s)
    e = rng.uniform(-0.05, 0.05, n)
    de = rng.uniform(-0.4, 0.4, n)
    c = rng.normal(scale=100.0, size=(7, n))
    g = np.vstack([rng.uniform(10, 40, n), rng.uniform(2, 6, n)])
    u = np.asarray(bank(e, de, c, g)).ravel()
    for i in range(n):
        assert u[i] == pytest.approx(float(single(e[i], de[i], c[:, i], g[:, i])), abs=1e-12)
    assert bank.is_a("SXFunction")
    assert count_operations(bank).operations == n * count_operations(single).operations


def test_function_signature_and_errors():
    f = mamdani_function(name="ctl")
    assert f.name() == "ctl"
    assert f.name_in() == ["e", "de", "centres", "gains"]
    assert f.name_out() == ["u"]
    assert [f.size1_in(k) for k in range(4)] == [1, 1, 7, 2]
    with pytest.raises(ValueError, match="formulation must be one of 'fast', 'naive'"):
        mamdani_function(formulation="clever")
    with pytest.raises(ValueError, match="defuzz must be one of"):
        mamdani_function(defuzz="bisector")
    with pytest.raises(ValueError, match="centres must have 7"):
        mamdani_expression(ca.SX.sym("e"), ca.SX.sym("d"), ca.SX.sym("c", 6), ca.SX.sym("g", 2))
    with pytest.raises(TypeError):
        mamdani_function(settings="prod")
