"""Plain NumPy evaluation of the Mamdani controller, for cross-checks.

Written independently of :mod:`fuzzy.controller` and as literally as
possible: general triangular membership functions, a loop over the 49
rules, the areas of the implied output sets from their geometry, and
eqs. (11) and (12) of the paper as printed.  It is slow on purpose.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fuzzy.rules import N_SETS, RULE_TABLE, SET_NAMES
from fuzzy.settings import FuzzySettings

__all__ = [
    "INPUT_CENTRES",
    "INPUT_HALF_WIDTH",
    "triangle",
    "input_memberships",
    "implied_area",
    "rule_strengths",
    "reference_output",
    "reference_outputs",
    "skfuzzy_simulation",
]

#: Centres of the input sets NB..PB on the normalised universe [-1, 1].
INPUT_CENTRES: tuple[float, ...] = tuple(-1.0 + 2.0 * k / (N_SETS - 1) for k in range(N_SETS))
#: Half-width (centre to foot) of every input set on the normalised universe.
INPUT_HALF_WIDTH: float = 2.0 / (N_SETS - 1)


def triangle(x: float, left: float, peak: float, right: float) -> float:
    """Evaluate a triangular membership function.

    Parameters
    ----------
    x : float
        Point at which to evaluate.
    left, peak, right : float
        Feet and apex of the triangle, ``left < peak < right``.

    Returns
    -------
    float
        ``max(0, min((x - left)/(peak - left), (right - x)/(right - peak)))``.
    """
    rising = (x - left) / (peak - left)
    falling = (right - x) / (right - peak)
    return max(0.0, min(rising, falling))


def input_memberships(x: float, gain: float) -> NDArray[np.float64]:
    """Fuzzify one input: memberships of its seven sets NB..PB.

    Parameters
    ----------
    x : float
        Crisp input (``e`` [m] or ``de`` [m/s]).
    gain : float
        Scaling into the normalised universe (``g_e`` [1/m] or ``g_de``
        [s/m]).

    Returns
    -------
    numpy.ndarray
        Shape (7,), memberships in [0, 1].

    Notes
    -----
    The scaled input is saturated at the ends of the universe [-1, 1], so
    NB and PB keep membership 1 beyond them.
    """
    xn = min(1.0, max(-1.0, gain * x))
    return np.array(
        [
            triangle(xn, b - INPUT_HALF_WIDTH, b, b + INPUT_HALF_WIDTH)
            for b in INPUT_CENTRES
        ]
    )


def implied_area(strength: float, half_width: float, implication: str) -> float:
    """Area under an output triangle after implication by a rule strength.

    Parameters
    ----------
    strength : float
        Rule strength (premise value) in [0, 1].
    half_width : float
        Half-width of the output triangle (apex of height 1), in the output's
        unit ([N] for the ABCF controllers).
    implication : {"prod", "min"}
        "prod" scales the triangle to height ``strength``; "min" clips it at
        that height, leaving a trapezoid.

    Returns
    -------
    float
        The area, from the geometry of the shape.
    """
    base = 2.0 * half_width
    if implication == "prod":
        return 0.5 * base * strength
    if implication == "min":
        top = base * (1.0 - strength)
        return 0.5 * (base + top) * strength
    raise ValueError(f"implication must be 'prod' or 'min', got {implication!r}")


def rule_strengths(
    e: float, de: float, gains: Sequence[float], and_op: str
) -> list[tuple[float, int]]:
    """Fire the 49 rules of Table 1.

    Parameters
    ----------
    e : float
        Error [m].
    de : float
        Error rate [m/s].
    gains : sequence of 2 float
        ``(g_e [1/m], g_de [s/m])``.
    and_op : {"prod", "min"}
        Premise operator.

    Returns
    -------
    list of (float, int)
        For each rule, row-major, its strength and the index of its output
        set.
    """
    mu_e = input_memberships(e, gains[0])
    mu_de = input_memberships(de, gains[1])
    rules = []
    for i in range(N_SETS):
        for j in range(N_SETS):
            if and_op == "prod":
                strength = mu_e[i] * mu_de[j]
            elif and_op == "min":
                strength = min(mu_e[i], mu_de[j])
            else:
                raise ValueError(f"and_op must be 'prod' or 'min', got {and_op!r}")
            rules.append((float(strength), RULE_TABLE[i][j]))
    return rules


def reference_output(
    e: float,
    de: float,
    centres: ArrayLike,
    gains: Sequence[float],
    settings: FuzzySettings | None = None,
    output_half_width: float = 1.0,
) -> float:
    """Evaluate the controller at one point, literally by eq. (11) or (12).

    Parameters
    ----------
    e : float
        Error [m].
    de : float
        Error rate [m/s].
    centres : array_like, shape (7,)
        Output set centres ``c1..c7`` [N] (NB..PB).
    gains : sequence of 2 float
        ``(g_e [1/m], g_de [s/m])``.
    settings : FuzzySettings, optional
        Inference choices; product, product, COG by default.
    output_half_width : float
        Common half-width of the output triangles [N]; it cancels in
        eq. (11) and does not enter eq. (12).

    Returns
    -------
    float
        Controller output ``u`` [N]; 0 when no rule fires.

    Notes
    -----
    COG, eq. (11): ``u = sum_q b_q A_q / sum_q A_q`` with ``A_q`` the area of
    rule q's implied set and ``b_q`` its centre.  MOM, eq. (12): the mean of
    ``b_q`` over the rules whose strength is within ``settings.tie_tol`` of
    the largest, each rule counted once (two rules with the same conclusion
    count twice).
    """
    s = settings if settings is not None else FuzzySettings()
    c = np.asarray(centres, dtype=float).reshape(-1)
    if c.shape != (N_SETS,):
        raise ValueError(f"centres must have {N_SETS} entries, got {c.size}")
    rules = rule_strengths(e, de, gains, s.and_op)
    if s.defuzz == "cog":
        numerator = 0.0
        denominator = 0.0
        for strength, k in rules:
            area = implied_area(strength, output_half_width, s.implication)
            numerator += c[k] * area
            denominator += area
        return numerator / denominator if denominator > 0.0 else 0.0
    # Mean of maximum.
    top = max(strength for strength, _ in rules)
    chosen = [
        c[k] for strength, k in rules
        if strength > 0.0 and strength >= top - s.tie_tol
    ]
    return float(sum(chosen) / len(chosen)) if chosen else 0.0


def reference_outputs(
    e: ArrayLike,
    de: ArrayLike,
    centres: ArrayLike,
    gains: Sequence[float],
    settings: FuzzySettings | None = None,
) -> NDArray[np.float64]:
    """Evaluate :func:`reference_output` elementwise over broadcast arrays.

    Parameters
    ----------
    e : array_like
        Errors [m].
    de : array_like
        Error rates [m/s], broadcast against ``e``.
    centres : array_like, shape (7,)
        Output set centres [N].
    gains : sequence of 2 float
        ``(g_e [1/m], g_de [s/m])``.
    settings : FuzzySettings, optional
        Inference choices.

    Returns
    -------
    numpy.ndarray
        Outputs [N], shape of the broadcast inputs.
    """
    eb, deb = np.broadcast_arrays(np.asarray(e, float), np.asarray(de, float))
    out = np.empty(eb.shape)
    for idx in np.ndindex(eb.shape):
        out[idx] = reference_output(eb[idx], deb[idx], centres, gains, settings)
    return out


def skfuzzy_simulation(
    centres: ArrayLike,
    output_half_width: float,
    *,
    input_points: int = 61,
) -> object:
    """Build the same rule base in scikit-fuzzy, for comparison only.

    Parameters
    ----------
    centres : array_like, shape (7,)
        Output set centres [N].
    output_half_width : float
        Half-width [N] of the output triangles.
    input_points : int
        Points of the discrete input universe [-1, 1]; ``6 m + 1`` for an
        integer m puts every set apex on the grid, so the linear
        interpolation scikit-fuzzy does is exact.

    Returns
    -------
    skfuzzy.control.ControlSystemSimulation
        Inputs ``"e"`` and ``"de"`` on the *normalised* universe (scale by
        the gains first; out-of-range values are clipped, i.e. saturated),
        output ``"u"`` [N].  scikit-fuzzy uses min AND, min implication
        (clipping), max aggregation and the centroid of the aggregated set.

    Raises
    ------
    ImportError
        When ``skfuzzy.control`` (scikit-fuzzy and networkx) is missing.

    Notes
    -----
    The output universe holds only the feet and apexes of the output
    triangles; scikit-fuzzy adds the clipping points itself and integrates
    piecewise-linear functions exactly, so the centroid is exact when the
    implied sets do not overlap.  Where they overlap, the maximum of two
    lines between grid points is not linear and the centroid is only
    approximate.
    """
    try:
        import skfuzzy
        from skfuzzy import control
    except ImportError as exc:  # pragma: no cover - depends on environment
        raise ImportError(
            "skfuzzy_simulation needs scikit-fuzzy and networkx "
            "(pip install scikit-fuzzy networkx)"
        ) from exc
    c = np.asarray(centres, dtype=float).reshape(-1)
    w = float(output_half_width)
    if c.shape != (N_SETS,) or not w > 0:
        raise ValueError(
            f"need {N_SETS} centres and a positive half-width, got {c.size} and {w}"
        )
    names = SET_NAMES
    x = np.linspace(-1.0, 1.0, int(input_points))
    e = control.Antecedent(x, "e")
    de = control.Antecedent(x, "de")
    y = np.unique(np.concatenate([c - w, c, c + w]))
    u = control.Consequent(y, "u", defuzzify_method="centroid")
    for k, name in enumerate(names):
        b = INPUT_CENTRES[k]
        feet = [max(b - INPUT_HALF_WIDTH, -1.0), b, min(b + INPUT_HALF_WIDTH, 1.0)]
        e[name] = skfuzzy.trimf(x, feet)
        de[name] = skfuzzy.trimf(x, feet)
        u[name] = skfuzzy.trimf(y, [c[k] - w, c[k], c[k] + w])
    rules = [
        control.Rule(e[names[i]] & de[names[j]], u[names[RULE_TABLE[i][j]]])
        for i in range(N_SETS)
        for j in range(N_SETS)
    ]
    return control.ControlSystemSimulation(control.ControlSystem(rules), cache=False)
