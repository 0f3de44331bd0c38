"""Settings of the Mamdani controllers: inference operators and constants.

Kept apart from :mod:`fuzzy.controller` so that the NumPy reference can use
the same validated settings without importing CasADi. Validation goes
through :mod:`model.workbench.validation`, the project's one set of checks (plain
Python, it imports nothing of the vehicle model).
"""

from __future__ import annotations

from dataclasses import dataclass

from model.workbench.validation import format_value, require_choice, require_real

__all__ = [
    "AND_OPS",
    "IMPLICATIONS",
    "DEFUZZIFIERS",
    "DEFAULT_TIE_TOL",
    "MAX_TIE_TOL",
    "TINY",
    "FuzzySettings",
    "all_settings",
]

#: Valid premise operators ("and"): minimum or algebraic product.
AND_OPS: tuple[str, ...] = ("min", "prod")
#: Valid implication operators: clip (minimum) or scale (product).
IMPLICATIONS: tuple[str, ...] = ("min", "prod")
#: Valid defuzzifiers: centre of gravity (eq. 11), mean of maximum (eq. 12).
DEFUZZIFIERS: tuple[str, ...] = ("cog", "mom")

#: Default absolute tolerance under which two rule strengths count as tied
#: in mean-of-maximum defuzzification (strengths lie in [0, 1]).
DEFAULT_TIE_TOL: float = 1e-9

#: Upper end (excluded) of the tie tolerance: the strength of a fired rule at
#: the maximum is at least 1/4, so a tolerance of 1/4 or more would merge
#: unrelated rules.
MAX_TIE_TOL: float = 0.25

#: Floor of a denominator that can only be zero when no rule fires; the
#: numerator is then zero too, so the output is 0 without a NaN.
TINY: float = 1e-300


@dataclass(frozen=True)
class FuzzySettings:
    """Inference choices of one Mamdani controller.

    Parameters
    ----------
    and_op : {"prod", "min"}
        Premise operator combining the memberships of ``e`` and ``de``.
    implication : {"prod", "min"}
        Implication: "prod" scales the output triangle by the rule strength,
        "min" clips it.  Mean of maximum does not depend on it.
    defuzz : {"cog", "mom"}
        Defuzzifier: centre of gravity (eq. 11) or mean of maximum (eq. 12).
    tie_tol : float
        Absolute tolerance [-] on rule strengths within which rules count as
        reaching the maximum (mean of maximum only); must be in [0, 0.25).

    Raises
    ------
    ValueError
        For an unknown operator name (the message lists the valid ones) or a
        tolerance out of range.

    Notes
    -----
    The default (product, product, centre of gravity) is our choice: the
    cheapest combination (no division) and smooth between the set apexes.
    The paper names the operators without saying which it used, only that
    it defuzzified by COG.
    """

    and_op: str = "prod"
    implication: str = "prod"
    defuzz: str = "cog"
    tie_tol: float = DEFAULT_TIE_TOL

    def __post_init__(self) -> None:
        require_choice("and_op", self.and_op, AND_OPS)
        require_choice("implication", self.implication, IMPLICATIONS)
        require_choice("defuzz", self.defuzz, DEFUZZIFIERS)
        tol = require_real("tie_tol", self.tie_tol)
        if not 0.0 <= tol < MAX_TIE_TOL:
            raise ValueError(f"tie_tol must be a number in [0, {MAX_TIE_TOL:g}), "
                             f"got {format_value(self.tie_tol)}")

    @property
    def label(self) -> str:
        """Short name such as ``"prod-prod-cog"`` for tables and file names."""
        return f"{self.and_op}-{self.implication}-{self.defuzz}"


def all_settings(tie_tol: float = DEFAULT_TIE_TOL) -> tuple[FuzzySettings, ...]:
    """Return the eight combinations of AND, implication and defuzzifier.

    Parameters
    ----------
    tie_tol : float
        Tie tolerance given to every combination.

    Returns
    -------
    tuple of FuzzySettings
        In the order and_op, implication, defuzz (each varying slowest first).
    """
    return tuple(
        FuzzySettings(a, i, d, tie_tol)
        for a in AND_OPS
        for i in IMPLICATIONS
        for d in DEFUZZIFIERS
    )
