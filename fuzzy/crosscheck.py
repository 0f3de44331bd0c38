"""Cross-checks of the fuzzy core against independent implementations (import it explicitly).

* scikit-fuzzy (:func:`skfuzzy_agreement`): min AND, min implication, *max* aggregation and
  the centroid of the aggregated set. It equals eq. (11) where no two firing rules share a
  conclusion and the implied sets do not overlap; elsewhere it is eq. (11) with max instead
  of sum per conclusion (docs/fuzzy.md, "Cross-checks and tolerances").
* fuzzylab (:func:`fuzzylab_agreement`), a Python port of Octave's fuzzy-logic-toolkit,
  reading the ``.fis`` files of :mod:`fuzzy.fis` with its own ``readfis`` and evaluating
  them with its own membership functions, sampling and centroid (docs/export.md).
* :func:`antisymmetry_defect`: how far a set of centres is from ``c[6-k] = -c[k]``.

Each function returns the largest differences it saw; the tests assert the bounds, and
``python -m analysis.crosscheck`` writes them for the published pages.
"""

from __future__ import annotations

import importlib
import tempfile
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fuzzy.controller import mamdani_function
from fuzzy.fis import FIS_NUM_POINTS, fis_text, output_layout
from fuzzy.reference import implied_area, rule_strengths, skfuzzy_simulation
from fuzzy.rules import N_SETS
from fuzzy.settings import FuzzySettings

__all__ = ["SKFUZZY_CENTRES", "SKFUZZY_HALF_WIDTH", "SKFUZZY_POINTS", "SKFUZZY_REACH",
           "FUZZYLAB_GAINS", "FUZZYLAB_POINTS", "FUZZYLAB_REACH", "SkfuzzyAgreement",
           "antisymmetry_defect", "skfuzzy_agreement", "max_aggregated_output", "input_grid",
           "fuzzylab_octave_semantics", "fuzzylab_agreement", "UNSORTED_CENTRES",
           "LAYOUT_GAINS", "LAYOUT_POINTS", "LAYOUT_REACH", "INEXACT_SAMPLES", "cross_checks"]

SKFUZZY_CENTRES: tuple[float, ...] = (-290.0, -210.0, -95.0, 5.0, 110.0, 190.0, 320.0)
"""Output centres [N] of the scikit-fuzzy check: at least 80 N apart, so that triangles of
half-width :data:`SKFUZZY_HALF_WIDTH` never overlap."""

SKFUZZY_HALF_WIDTH = 30.0
"""Half-width [N] of the output triangles of the scikit-fuzzy check."""

SKFUZZY_POINTS = 31
"""Points per input of the scikit-fuzzy grid."""

SKFUZZY_REACH = 1.25
"""The scikit-fuzzy grid spans +-this on the normalised universe (saturation included)."""

FUZZYLAB_GAINS = (37.0, 3.3)
"""Input gains ``(g_e [1/m], g_de [s/m])`` of the fuzzylab check."""

FUZZYLAB_POINTS = 15
"""Points per input of the fuzzylab grid."""

FUZZYLAB_REACH = 1.6
"""The fuzzylab grid spans +-this times the input range (saturation included)."""

UNSORTED_CENTRES: tuple[float, ...] = (40.0, -310.0, 12.5, 0.0, -7.25, 260.0, -99.0)
"""Centres [N] in no order, a case of the fuzzylab check beside Table 3 and all zeros."""

LAYOUT_GAINS = (50.0, 5.0)
"""Input gains ``(g_e [1/m], g_de [s/m])`` of the check of the output layout."""

LAYOUT_POINTS = 7
"""Points per input of that check."""

LAYOUT_REACH = 0.9
"""Its grid spans +-this times the input range."""

INEXACT_SAMPLES = 100
"""Output samples for which the layout of :data:`fuzzy.fis.FIS_NUM_POINTS` is not exact."""


def antisymmetry_defect(centres: ArrayLike) -> float:
    """The largest ``|c_k + c_{6-k}|`` of one or several controllers' centres.

    Parameters
    ----------
    centres : array_like, shape (7,) or (n, 7)
        Output centres [N] (a row per controller).

    Returns
    -------
    float
        [N]; 0 for exactly antisymmetric centres (``c[6-k] = -c[k]``, so ``c4 = 0``).
    """
    c = np.atleast_2d(np.asarray(centres, dtype=float))
    if c.shape[-1] != N_SETS:
        raise ValueError(f"need {N_SETS} centres per controller, got {c.shape[-1]}")
    return float(np.max(np.abs(c + c[:, ::-1])))


def input_grid(gains: Sequence[float], points: int, reach: float) -> NDArray[np.float64]:
    """A square grid of inputs over ``+-reach`` times the input range.

    Parameters
    ----------
    gains : sequence of 2 float
        ``(g_e [1/m], g_de [s/m])``; the range of each input is ``+-1/g``.
    points : int
        Points per input.
    reach : float
        Half-width of the grid over the range [-] (above 1 includes saturation).

    Returns
    -------
    ndarray, shape (points**2, 2)
        ``(e [m], de [m/s])``, ``e`` varying slowest.
    """
    e = np.linspace(-reach / gains[0], reach / gains[0], points)
    de = np.linspace(-reach / gains[1], reach / gains[1], points)
    return np.array([(a, b) for a in e for b in de])


@dataclass(frozen=True)
class SkfuzzyAgreement:
    """Our min-min-cog controller against scikit-fuzzy on a grid.

    Attributes
    ----------
    points : int
        Grid points compared.
    distinct_share : float
        Share of them [-] where no two firing rules share a conclusion (there the two
        controllers are the same).
    distinct_error : float
        Largest ``|u_skfuzzy - u|`` [N] at those points.
    max_aggregated_error : float
        Largest difference [N] at every point between scikit-fuzzy and eq. (11) with max
        instead of sum per conclusion (:func:`max_aggregated_output`).
    shared_difference : float
        Largest ``|u_skfuzzy - u|`` [N] at the other points: how far the max-aggregated
        controller is from ours.
    """

    points: int
    distinct_share: float
    distinct_error: float
    max_aggregated_error: float
    shared_difference: float


def max_aggregated_output(e: float, de: float, centres: ArrayLike, half_width: float) -> float:
    """Eq. (11) with max instead of sum over the rules of one conclusion (min AND, min
    implication, unit gains).

    Parameters
    ----------
    e, de : float
        Inputs on the normalised universe [-].
    centres : array_like, shape (7,)
        Output centres [N].
    half_width : float
        Output half-width [N].

    Returns
    -------
    float
        The output [N].
    """
    c = np.asarray(centres, dtype=float)
    best: dict[int, float] = {}
    for a, k in rule_strengths(e, de, (1.0, 1.0), "min"):
        best[k] = max(best.get(k, 0.0), a)
    area = {k: implied_area(a, half_width, "min") for k, a in best.items()}
    return sum(c[k] * v for k, v in area.items()) / sum(area.values())


def skfuzzy_agreement(centres: ArrayLike = SKFUZZY_CENTRES,
                      half_width: float = SKFUZZY_HALF_WIDTH, points: int = SKFUZZY_POINTS,
                      reach: float = SKFUZZY_REACH) -> SkfuzzyAgreement:
    """Compare our min-min-cog controller with scikit-fuzzy on a ``points`` x ``points`` grid.

    Parameters
    ----------
    centres : array_like, shape (7,)
        Output centres [N]; far enough apart that the implied sets do not overlap.
    half_width : float
        Output half-width [N] of scikit-fuzzy's triangles.
    points : int
        Points per input.
    reach : float
        The grid spans ``+-reach`` on the normalised universe (unit gains).

    Returns
    -------
    SkfuzzyAgreement
        The largest differences.

    Raises
    ------
    ImportError
        Without scikit-fuzzy and networkx.
    """
    import warnings

    c = np.asarray(centres, dtype=float)
    grid = np.linspace(-reach, reach, points)
    x, y = (a.ravel() for a in np.meshgrid(grid, grid))
    sim: Any = skfuzzy_simulation(c, half_width)
    sim.input["e"] = x
    sim.input["de"] = y
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        sim.compute()
    u_sk = np.asarray(sim.output["u"], dtype=float)
    f = mamdani_function("min", "min", "cog").map(x.size)
    u = np.asarray(f(x.reshape(1, -1), y.reshape(1, -1), c, np.ones(2))).ravel()
    distinct = np.array([
        len({k for s, k in rule_strengths(a, b, (1.0, 1.0), "min") if s > 0})
        == sum(1 for s, _ in rule_strengths(a, b, (1.0, 1.0), "min") if s > 0)
        for a, b in zip(x, y)])
    u_max = np.array([max_aggregated_output(a, b, c, half_width) for a, b in zip(x, y)])
    diff = np.abs(u_sk - u)
    return SkfuzzyAgreement(
        points=int(x.size), distinct_share=float(distinct.mean()),
        distinct_error=float(diff[distinct].max()) if distinct.any() else 0.0,
        max_aggregated_error=float(np.max(np.abs(u_sk - u_max))),
        shared_difference=float(diff[~distinct].max()) if (~distinct).any() else 0.0)


@contextmanager
def fuzzylab_octave_semantics() -> Iterator[tuple[Callable[..., Any], Callable[[str], Any]]]:
    """fuzzylab's ``evalfis`` with Octave's product implication and sum aggregation.

    fuzzylab 0.13 implements only ``min`` implication and ``max`` aggregation (a ``prod``
    implication is silently not applied, ``sum`` aggregation fails), and under numpy 2.4
    its one-element membership arrays are not accepted as scalars. Inside the
    ``with`` block its module ``fuzzylab.evalfis`` has exactly these two branches as
    Octave's toolkit writes them (``fuzzy_out *= degree``; ``sum``) and the scalar
    conversion; they are restored on leaving it.

    Yields
    ------
    tuple of (callable, callable)
        fuzzylab's ``evalfis(fis, inputs, num_points=101)`` and ``readfis(path)``.

    Raises
    ------
    ImportError
        Without fuzzylab.
    """
    ev = importlib.import_module("fuzzylab.evalfis")
    readfis = importlib.import_module("fuzzylab.readfis").readfis
    original = {name: getattr(ev, name) for name in
                ("evalmf", "eval_rules_mamdani", "aggregate_output_mamdani")}

    def eval_rules(fis: Any, firing_strength: Any, num_points: int) -> Any:
        method = fis.ImplicationMethod
        fis.ImplicationMethod = "none"  # fuzzylab then leaves the sets unscaled
        try:
            out = original["eval_rules_mamdani"](fis, firing_strength, num_points)
        finally:
            fis.ImplicationMethod = method
        if method == "prod":
            return out * np.asarray(firing_strength)[None, :]
        if method != "min":
            raise ValueError(f"implication {method!r} is neither prod nor min")
        return np.minimum(out, np.asarray(firing_strength)[None, :])

    def aggregate(fis: Any, rule_output: Any) -> Any:
        if fis.AggregationMethod != "sum":
            raise ValueError(f"aggregation {fis.AggregationMethod!r} is not sum")
        return rule_output.sum(axis=1, keepdims=True)

    def scalar_evalmf(mf: Any, x: Any) -> Any:
        y = original["evalmf"](mf, x)
        return float(y[0]) if np.ndim(x) == 0 else y

    ev.evalmf, ev.eval_rules_mamdani, ev.aggregate_output_mamdani = (
        scalar_evalmf, eval_rules, aggregate)
    try:
        yield ev.evalfis, readfis
    finally:
        for name, function in original.items():
            setattr(ev, name, function)


def fuzzylab_agreement(centres: ArrayLike, gains: Sequence[float] = FUZZYLAB_GAINS,
                       settings: FuzzySettings | None = None, points: int = FUZZYLAB_POINTS,
                       reach: float = FUZZYLAB_REACH, num_points: int | None = None) -> float:
    """The largest difference between fuzzylab evaluating our ``.fis`` file and our controller.

    Parameters
    ----------
    centres : array_like, shape (7,)
        Output centres [N].
    gains : sequence of 2 float
        ``(g_e [1/m], g_de [s/m])``.
    settings : FuzzySettings, optional
        AND, implication, defuzzifier (default: product, product, COG); the file must be
        exact for them (:func:`fuzzy.fis.check_exportable`).
    points : int
        Points per input of the grid (:func:`input_grid`).
    reach : float
        The grid spans ``+-reach`` times the input range.
    num_points : int, optional
        Output samples fuzzylab uses (default its 101, which the file is laid out for).

    Returns
    -------
    float
        ``max |u_fuzzylab - u|`` [N] over the grid.

    Raises
    ------
    ImportError
        Without fuzzylab.
    """
    s = settings or FuzzySettings()
    grid = input_grid(gains, points, reach)
    f = mamdani_function(settings=s)
    ours = np.array([float(f(a, b, centres, gains)) for a, b in grid])
    extra = {} if num_points is None else {"num_points": num_points}
    with tempfile.TemporaryDirectory() as folder, fuzzylab_octave_semantics() as (evalfis,
                                                                                   readfis):
        path = Path(folder) / "c.fis"
        path.write_text(fis_text(centres, gains, s, name="c"))
        fis = readfis(str(path))
        theirs = np.array([float(evalfis(fis, p, **extra)) for p in grid])
    return float(np.max(np.abs(theirs - ours)))


def cross_checks(table: ArrayLike, *, skfuzzy_points: int = SKFUZZY_POINTS,
                 fuzzylab_points: int = FUZZYLAB_POINTS,
                 layout_points: int = LAYOUT_POINTS) -> dict[str, Any]:
    """Every cross-check of docs/fuzzy.md and docs/export.md, as plain JSON.

    Parameters
    ----------
    table : array_like, shape (n, 7)
        A table of output centres [N], one row per controller (the paper's Table 3).
    skfuzzy_points : int, optional
        Points per input of the scikit-fuzzy grid (default :data:`SKFUZZY_POINTS`).
    fuzzylab_points : int, optional
        Points per input of the fuzzylab grid (default :data:`FUZZYLAB_POINTS`).
    layout_points : int, optional
        Points per input of the check of the output layout (default :data:`LAYOUT_POINTS`).

    Returns
    -------
    dict
        ``table``: its :func:`antisymmetry_defect` [N] overall and per controller;
        ``layout``: the output layout of its widest controller (``controller``, 1-based,
        ``max_centre`` [N], ``radius`` and ``half_width`` [N] of
        :func:`fuzzy.fis.output_layout`, ``fraction`` ``1 - w/R`` [-]); ``skfuzzy``: the
        fields of :func:`skfuzzy_agreement` and its grid; ``fuzzylab``: the largest error
        [N] of :func:`fuzzylab_agreement` by AND and centres (``table``: the widest
        controller, ``unsorted``, ``zero``) with its grid, and ``layout_exact`` and
        ``layout_inexact`` [N], the same file sampled at :data:`fuzzy.fis.FIS_NUM_POINTS`
        and at :data:`INEXACT_SAMPLES` points.
    """
    rows = np.atleast_2d(np.asarray(table, dtype=float))
    widest = int(np.argmax(np.max(np.abs(rows), axis=1)))
    centres = rows[widest]
    lay = output_layout(centres)
    radius = lay.range[1]
    sk = skfuzzy_agreement(points=skfuzzy_points)
    cases = {"table": centres, "unsorted": np.array(UNSORTED_CENTRES), "zero": np.zeros(N_SETS)}
    fuzzylab = {and_op: {name: fuzzylab_agreement(c, settings=FuzzySettings(and_op=and_op),
                                                  points=fuzzylab_points)
                         for name, c in cases.items()} for and_op in ("prod", "min")}
    layout_check = {"layout_exact": fuzzylab_agreement(centres, LAYOUT_GAINS,
                                                       points=layout_points, reach=LAYOUT_REACH),
                    "layout_inexact": fuzzylab_agreement(centres, LAYOUT_GAINS,
                                                         points=layout_points, reach=LAYOUT_REACH,
                                                         num_points=INEXACT_SAMPLES)}
    return {
        "table": {"antisymmetry_defect_N": antisymmetry_defect(rows),
                  "per_controller_N": [antisymmetry_defect(r) for r in rows]},
        "layout": {"controller": widest + 1, "max_centre_N": float(np.max(np.abs(centres))),
                   "fraction": 1.0 - lay.half_width / radius, "radius_N": float(radius),
                   "half_width_N": float(lay.half_width), "num_points": FIS_NUM_POINTS},
        "skfuzzy": {"centres_N": list(SKFUZZY_CENTRES), "half_width_N": SKFUZZY_HALF_WIDTH,
                    "grid_points": skfuzzy_points, "reach": SKFUZZY_REACH,
                    **{k: getattr(sk, k) for k in SkfuzzyAgreement.__dataclass_fields__}},
        "fuzzylab": {"grid_points": fuzzylab_points, "reach": FUZZYLAB_REACH,
                     "gains": list(FUZZYLAB_GAINS), "errors_N": fuzzylab,
                     "layout_grid_points": layout_points, "layout_reach": LAYOUT_REACH,
                     "inexact_samples": INEXACT_SAMPLES,
                     **{f"{k}_N": v for k, v in layout_check.items()}},
    }
