"""The Mamdani fuzzy controller of the paper as a CasADi SX function.

The controller is built symbolically so that it is inlined into, and code
generated with, the vehicle plant.  Two formulations compute the same
function:

``"fast"`` (default)
    exploits the structure of the sets: seven evenly spaced triangles that
    form a partition of unity on the saturated universe.  For product AND
    with product implication and COG the output is exactly the bilinear form
    ``mu_e^T C mu_de`` with ``C[i, j] = c[T[i, j]]`` (the denominator of
    eq. 11 is 1), evaluated by summation by parts on the *cumulative*
    memberships, which are clipped ramps and saturate by themselves.  With
    product AND and min implication, COG is two such bilinear forms; with
    min AND, MOM is one (the rules at the maximum form a product set).  Min
    AND with COG and product AND with MOM fire all 49 cells branch-free but
    group them by conclusion before touching the centres.  See
    ``docs/fuzzy.md`` for the derivations and operation counts.
``"naive"``
    literally 49 rules in full generality (general triangles, implied areas,
    numerator and denominator of eq. 11, maximum over all rules for eq. 12);
    a cross-check and a yardstick for the operation count.

Inputs of every function: ``e`` [m], ``de`` [m/s], ``centres`` (7,) [N],
``gains`` (2,) = ``(g_e [1/m], g_de [s/m])``; output ``u`` [N].
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import casadi as ca

from model.workbench.validation import require_choice, require_int

from fuzzy.rules import N_SETS, RULE_TABLE
from fuzzy.settings import (AND_OPS, DEFAULT_TIE_TOL, DEFUZZIFIERS, IMPLICATIONS, TINY,
                            FuzzySettings, all_settings)

__all__ = [
    "FORMULATIONS",
    "FuzzySettings",
    "AND_OPS",
    "IMPLICATIONS",
    "DEFUZZIFIERS",
    "all_settings",
    "OperationCount",
    "mamdani_expression",
    "mamdani_function",
    "mamdani_bank",
    "count_operations",
]

#: Valid values of the ``formulation`` argument.
FORMULATIONS: tuple[str, ...] = ("fast", "naive")

_LAST = N_SETS - 1  # index of PB
_HALF = (N_SETS - 1) // 2  # index of ZE; set k has its apex at p = k - 3


# ---------------------------------------------------------------------------
# Fuzzification
# ---------------------------------------------------------------------------
def _scaled(x: ca.SX, gain: ca.SX) -> ca.SX:
    """Input in units of set spacing: ``p = 3 g x``; set k peaks at k - 3."""
    return (float(_HALF) * gain) * x


def _cumulative_memberships(p: ca.SX) -> list[ca.SX]:
    """``S_j = sum_{k<=j} mu_k`` for j = 0..5 (``S_6 = 1``), unclipped ``p``.

    On evenly spaced triangles the cumulative sum of the memberships is the
    ramp ``clip(j - 2 - p, 0, 1)``; it saturates outside the universe by
    itself, which is exactly the saturation of the input.
    """
    return [
        ca.fmin(ca.fmax(float(j - _HALF + 1) - p, 0.0), 1.0)
        for j in range(N_SETS - 1)
    ]


def _memberships(p: ca.SX) -> list[ca.SX]:
    """Memberships mu_0..mu_6 of the saturated input, branch-free.

    Differences of the cumulative ramps: ``mu_0 = S_0``, ``mu_k = S_k -
    S_k-1``, ``mu_6 = 1 - S_5``.  As cheap as ``max(0, 1 - |p - k + 3|)``
    on a clipped ``p`` and free of ``fabs``, which CasADi's C89 code writes
    as a branch.
    """
    s = _cumulative_memberships(p)
    return [s[0]] + [s[k] - s[k - 1] for k in range(1, N_SETS - 1)] + [1.0 - s[-1]]


def _and(op: str, a: ca.SX, b: ca.SX) -> ca.SX:
    return a * b if op == "prod" else ca.fmin(a, b)


# ---------------------------------------------------------------------------
# Aggregation helpers
# ---------------------------------------------------------------------------
def _differences(c: ca.SX) -> Callable[[int, int], tuple[ca.SX, float]]:
    """Cache ``c_a - c_b`` as a signed pair so each difference is built once."""
    cache: dict[tuple[int, int], ca.SX] = {}

    def diff(a: int, b: int) -> tuple[ca.SX, float]:
        lo, hi = (a, b) if a < b else (b, a)
        if (lo, hi) not in cache:
            cache[(lo, hi)] = c[lo] - c[hi]
        return cache[(lo, hi)], (1.0 if a < b else -1.0)

    return diff


def _add_signed(acc: ca.SX, sign: float, term: ca.SX) -> ca.SX:
    return acc + term if sign > 0 else acc - term


def _bilinear_by_parts(
    q_e: Sequence[ca.SX], q_de: Sequence[ca.SX], c: ca.SX
) -> ca.SX:
    """``sum_ij c[T_ij] w_e,i w_de,j`` from cumulative weights.

    Parameters are the partial sums ``Q_i = sum_{k<=i} w_k``: either six
    (i = 0..5, the total ``Q_6`` being 1, as for memberships) or seven.
    Summation by parts along ``e`` turns column j of the table into
    ``K_j = C_6j Q^e_6 + sum_i (C_ij - C_i+1,j) Q^e_i``, with a term only
    where the column changes (20 of the 42 steps in Table 1); once more
    along ``de``, ``u = K_6 Q^de_6 + sum_j (K_j - K_j+1) Q^de_j``.
    """
    diff = _differences(c)
    total_e = q_e[N_SETS - 1] if len(q_e) == N_SETS else None
    total_de = q_de[N_SETS - 1] if len(q_de) == N_SETS else None
    columns = []
    for j in range(N_SETS):
        k = c[RULE_TABLE[_LAST][j]]
        if total_e is not None:
            k = k * total_e
        for i in range(N_SETS - 1):
            a, b = RULE_TABLE[i][j], RULE_TABLE[i + 1][j]
            if a != b:
                d, sign = diff(a, b)
                k = _add_signed(k, sign, d * q_e[i])
        columns.append(k)
    u = columns[_LAST] if total_de is None else columns[_LAST] * total_de
    for j in range(N_SETS - 1):
        same = all(RULE_TABLE[i][j] == RULE_TABLE[i][j + 1] for i in range(N_SETS))
        if not same:
            u = u + (columns[j] - columns[j + 1]) * q_de[j]
    return u


def _partial_sums(w: Sequence[ca.SX]) -> list[ca.SX]:
    """``[w_0, w_0 + w_1, ..., sum w]`` (seven entries, the last the total)."""
    out = [w[0]]
    for x in w[1:]:
        out.append(out[-1] + x)
    return out


def _grouped_sum(weights: Sequence[Sequence[ca.SX]]) -> list[ca.SX]:
    """Sum the 49 cell weights by conclusion: ``W_k = sum_{T_ij = k} w_ij``."""
    groups: list[ca.SX | None] = [None] * N_SETS
    for i in range(N_SETS):
        for j in range(N_SETS):
            k = RULE_TABLE[i][j]
            w = weights[i][j]
            groups[k] = w if groups[k] is None else groups[k] + w
    return [ca.SX(0.0) if g is None else g for g in groups]


def _dot(c: ca.SX, w: Sequence[ca.SX]) -> ca.SX:
    acc = c[0] * w[0]
    for k in range(1, len(w)):
        acc = acc + c[k] * w[k]
    return acc


def _total(w: Sequence[ca.SX]) -> ca.SX:
    acc = w[0]
    for x in w[1:]:
        acc = acc + x
    return acc


def _safe_ratio(num: ca.SX, den: ca.SX, floor: float) -> ca.SX:
    """``num / max(den, floor)``: 0 (not NaN) when nothing fired (num = 0)."""
    return num / ca.fmax(den, floor)


# ---------------------------------------------------------------------------
# Formulations
# ---------------------------------------------------------------------------
def _fast(
    e: ca.SX, de: ca.SX, c: ca.SX, g: ca.SX, s: FuzzySettings
) -> ca.SX:
    p_e = _scaled(e, g[0])
    p_de = _scaled(de, g[1])
    if s.defuzz == "cog" and s.and_op == "prod" and s.implication == "prod":
        # Strength mu_e,i mu_de,j, area proportional to it, and the strengths
        # sum to exactly 1 (partition of unity): u = mu_e^T C mu_de.
        return _bilinear_by_parts(
            _cumulative_memberships(p_e), _cumulative_memberships(p_de), c
        )
    mu_e = _memberships(p_e)
    mu_de = _memberships(p_de)
    if s.defuzz == "cog" and s.and_op == "prod":  # min implication
        # Area ~ a (2 - a) with a = mu_e,i mu_de,j is separable:
        # sum C a (2 - a) = 2 mu_e^T C mu_de - (mu_e^2)^T C (mu_de^2),
        # sum a (2 - a) = 2 - (sum mu_e^2) (sum mu_de^2).
        sq_e = _partial_sums([m * m for m in mu_e])
        sq_de = _partial_sums([m * m for m in mu_de])
        linear = _bilinear_by_parts(
            _cumulative_memberships(p_e), _cumulative_memberships(p_de), c
        )
        square = _bilinear_by_parts(sq_e, sq_de, c)
        den = 2.0 - sq_e[-1] * sq_de[-1]
        return _safe_ratio(2.0 * linear - square, den, TINY)
    if s.defuzz == "cog":  # min AND: strengths do not factor, fire 49 cells
        alpha = [[ca.fmin(mu_e[i], mu_de[j]) for j in range(N_SETS)]
                 for i in range(N_SETS)]
        if s.implication == "prod":
            weights = alpha  # area = w * alpha
        else:  # clipped triangle: area = w * alpha * (2 - alpha)
            weights = [[a * (2.0 - a) for a in row] for row in alpha]
        groups = _grouped_sum(weights)
        return _safe_ratio(_dot(c, groups), _total(groups), TINY)
    # Mean of maximum (independent of the implication).  AND is monotone,
    # so the largest strength is the AND of the largest memberships, exactly
    # in floating point too.
    top = _and(s.and_op, _max(mu_e), _max(mu_de))
    threshold = ca.fmax(top - s.tie_tol, TINY)
    if s.and_op == "min":
        # min(mu_e,i, mu_de,j) >= t  <=>  mu_e,i >= t and mu_de,j >= t: the
        # rules at the maximum form a product set, so both the sum of their
        # centres and their count are bilinear forms of 0/1 indicators.
        hit_e = _partial_sums([threshold <= m for m in mu_e])
        hit_de = _partial_sums([threshold <= m for m in mu_de])
        num = _bilinear_by_parts(hit_e, hit_de, c)
        return _safe_ratio(num, hit_e[-1] * hit_de[-1], 1.0)
    hits = [[threshold <= mu_e[i] * mu_de[j] for j in range(N_SETS)]
            for i in range(N_SETS)]
    counts = _grouped_sum(hits)
    return _safe_ratio(_dot(c, counts), _total(counts), 1.0)


def _max(values: Sequence[ca.SX]) -> ca.SX:
    acc = values[0]
    for v in values[1:]:
        acc = ca.fmax(acc, v)
    return acc


def _naive(
    e: ca.SX, de: ca.SX, c: ca.SX, g: ca.SX, s: FuzzySettings
) -> ca.SX:
    half_width = 2.0 / (N_SETS - 1)
    apexes = [-1.0 + k * half_width for k in range(N_SETS)]

    def fuzzify(x: ca.SX, gain: ca.SX) -> list[ca.SX]:
        xn = ca.fmin(ca.fmax(gain * x, -1.0), 1.0)
        out = []
        for b in apexes:
            left, right = b - half_width, b + half_width
            rising = (xn - left) / (b - left)
            falling = (right - xn) / (right - b)
            out.append(ca.fmax(0.0, ca.fmin(rising, falling)))
        return out

    mu_e = fuzzify(e, g[0])
    mu_de = fuzzify(de, g[1])
    strengths = []
    for i in range(N_SETS):
        for j in range(N_SETS):
            strengths.append((_and(s.and_op, mu_e[i], mu_de[j]), RULE_TABLE[i][j]))
    if s.defuzz == "cog":
        w = ca.SX(1.0)  # half-width of the output triangles; cancels
        num = ca.SX(0.0)
        den = ca.SX(0.0)
        for a, k in strengths:
            if s.implication == "prod":
                area = w * a
            else:
                area = 0.5 * (2.0 * w + 2.0 * w * (1.0 - a)) * a
            num = num + c[k] * area
            den = den + area
        return _safe_ratio(num, den, TINY)
    top = _max([a for a, _ in strengths])
    threshold = ca.fmax(top - s.tie_tol, TINY)
    num = ca.SX(0.0)
    n = ca.SX(0.0)
    for a, k in strengths:
        hit = threshold <= a
        num = num + hit * c[k]
        n = n + hit
    return _safe_ratio(num, n, 1.0)


# ---------------------------------------------------------------------------
# Public API
# ---------------------------------------------------------------------------
def _settings_from(
    settings: FuzzySettings | None, and_op: str, implication: str, defuzz: str,
    tie_tol: float,
) -> FuzzySettings:
    if settings is not None:
        if not isinstance(settings, FuzzySettings):
            raise TypeError(f"settings must be a FuzzySettings, got {type(settings).__name__}")
        return settings
    return FuzzySettings(and_op, implication, defuzz, tie_tol)


def _check_formulation(formulation: str) -> None:
    require_choice("formulation", formulation, FORMULATIONS)


def mamdani_expression(
    e: ca.SX,
    de: ca.SX,
    centres: ca.SX,
    gains: ca.SX,
    settings: FuzzySettings | None = None,
    formulation: str = "fast",
) -> ca.SX:
    """Build the controller output as an SX expression of given symbols.

    Parameters
    ----------
    e : casadi.SX
        Error [m], scalar.
    de : casadi.SX
        Error rate [m/s], scalar.
    centres : casadi.SX
        Output set centres ``c1..c7`` [N] for NB..PB, 7 entries.
    gains : casadi.SX
        ``(g_e [1/m], g_de [s/m])``, 2 entries.
    settings : FuzzySettings, optional
        Inference choices; product, product, COG by default.
    formulation : {"fast", "naive"}
        Which of the two equivalent formulations to build.

    Returns
    -------
    casadi.SX
        Scalar output ``u`` [N].

    Notes
    -----
    Use this to embed the controller in a larger SX graph without a function
    call; calling the :func:`mamdani_function` result on SX arguments inlines
    the same operations.
    """
    s = settings if settings is not None else FuzzySettings()
    _check_formulation(formulation)
    if centres.numel() != N_SETS or gains.numel() != 2:
        raise ValueError(
            f"centres must have {N_SETS} entries and gains 2, got "
            f"{centres.numel()} and {gains.numel()}"
        )
    c = ca.vec(centres)
    g = ca.vec(gains)
    if formulation == "fast":
        return ca.cse(_fast(e, de, c, g, s))
    return _naive(e, de, c, g, s)


def mamdani_function(
    and_op: str = "prod",
    implication: str = "prod",
    defuzz: str = "cog",
    *,
    name: str = "mamdani",
    formulation: str = "fast",
    tie_tol: float = DEFAULT_TIE_TOL,
    settings: FuzzySettings | None = None,
) -> ca.Function:
    """Build one Mamdani controller of the paper as a CasADi function.

    Parameters
    ----------
    and_op : {"prod", "min"}
        Premise operator (ignored when ``settings`` is given).
    implication : {"prod", "min"}
        Implication operator (ignored when ``settings`` is given).
    defuzz : {"cog", "mom"}
        Centre of gravity, eq. (11), or mean of maximum, eq. (12) (ignored
        when ``settings`` is given).
    name : str
        Name of the function, and of its C code when generated (avoid
        ``step``, which clashes with glibc).
    formulation : {"fast", "naive"}
        Equivalent formulations; see the module notes.
    tie_tol : float
        Tie tolerance on rule strengths for mean of maximum [-].
    settings : FuzzySettings, optional
        All inference choices at once; overrides the three names above.

    Returns
    -------
    casadi.Function
        ``u = f(e, de, centres, gains)`` with inputs ``e`` [m] (1x1),
        ``de`` [m/s] (1x1), ``centres`` [N] (7x1), ``gains`` (2x1) =
        ``(g_e [1/m], g_de [s/m])``, and output ``u`` [N] (1x1).

    Raises
    ------
    ValueError
        For an unknown operator, defuzzifier or formulation; the message
        lists the valid values.

    Notes
    -----
    Memberships: seven triangles NB..PB with apexes at -1, -2/3, ..., 1 and
    half-width 1/3 on the normalised universe; the scaled inputs ``g_e e``
    and ``g_de de`` saturate at +-1.  Centre of gravity, eq. (11):

    .. math:: u = \\frac{\\sum_q b_q A_q}{\\sum_q A_q},

    with rule q's centre :math:`b_q = c_{T(q)}` and the area of its implied
    set :math:`A_q = w\\alpha_q` (product implication) or
    :math:`w\\alpha_q(2 - \\alpha_q)` (min implication, a clipped triangle)
    for strength :math:`\\alpha_q` and a half-width w common to all output
    triangles, which cancels.  Mean of maximum, eq. (12): the mean of
    :math:`b_q` over the rules whose strength is within ``tie_tol`` of the
    largest (rules counted individually), computed with 0/1 indicators and
    ``n = max(count, 1)``, never a NaN.  Both give 0 when no rule fires.
    """
    s = _settings_from(settings, and_op, implication, defuzz, tie_tol)
    _check_formulation(formulation)
    e = ca.SX.sym("e")
    de = ca.SX.sym("de")
    c = ca.SX.sym("centres", N_SETS)
    g = ca.SX.sym("gains", 2)
    u = mamdani_expression(e, de, c, g, s, formulation)
    return ca.Function(
        name, [e, de, c, g], [u], ["e", "de", "centres", "gains"], ["u"]
    )


def mamdani_bank(
    n: int = 5,
    settings: FuzzySettings | None = None,
    *,
    name: str = "mamdani_bank",
    formulation: str = "fast",
) -> ca.Function:
    """Build ``n`` independent controllers (one per actuator) as one function.

    Parameters
    ----------
    n : int
        Number of controllers (5: four corners and the seat).
    settings : FuzzySettings, optional
        Inference choices shared by all controllers.
    name : str
        Function name.
    formulation : {"fast", "naive"}
        Formulation of each controller.

    Returns
    -------
    casadi.Function
        ``u = f(e, de, centres, gains)`` with ``e`` [m] (n x 1), ``de``
        [m/s] (n x 1), ``centres`` [N] (7 x n, column i for controller i),
        ``gains`` (2 x n, column i = ``(g_e, g_de)`` of controller i) and
        ``u`` [N] (n x 1).  Plain SX: no call nodes, so it inlines and code
        generates like hand-written expressions.
    """
    require_int("n", n, 1)
    s = settings if settings is not None else FuzzySettings()
    e = ca.SX.sym("e", n)
    de = ca.SX.sym("de", n)
    c = ca.SX.sym("centres", N_SETS, n)
    g = ca.SX.sym("gains", 2, n)
    u = ca.vertcat(*[
        mamdani_expression(e[i], de[i], c[:, i], g[:, i], s, formulation)
        for i in range(n)
    ])
    return ca.Function(
        name, [e, de, c, g], [u], ["e", "de", "centres", "gains"], ["u"]
    )


@dataclass(frozen=True)
class OperationCount:
    """Size of an SX function's algorithm.

    Parameters
    ----------
    instructions : int
        ``Function.n_instructions()``: every instruction, including input,
        output and constant loads.
    operations : int
        Arithmetic and logical operations (instructions that are not input,
        output or constant loads).
    fmin_fmax : int
        How many of ``operations`` are ``fmin`` or ``fmax``.
    """

    instructions: int
    operations: int
    fmin_fmax: int


def count_operations(f: ca.Function) -> OperationCount:
    """Count the instructions of an SX function.

    Parameters
    ----------
    f : casadi.Function
        An SX function (an MX function is expanded first).

    Returns
    -------
    OperationCount
        Instruction, operation and fmin/fmax counts.
    """
    if not f.is_a("SXFunction"):
        f = f.expand()
    ids = [f.instruction_id(k) for k in range(f.n_instructions())]
    loads = {ca.OP_INPUT, ca.OP_OUTPUT, ca.OP_CONST}
    return OperationCount(
        instructions=len(ids),
        operations=sum(i not in loads for i in ids),
        fmin_fmax=sum(i in (ca.OP_FMIN, ca.OP_FMAX) for i in ids),
    )
