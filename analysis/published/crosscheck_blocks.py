"""The blocks of docs/fuzzy.md and docs/export.md (and docs/results.md's note on Table 3):
how far Table 3 is from antisymmetric, the agreement with scikit-fuzzy and with fuzzylab
reading the exported ``.fis`` files, and the output layout of the widest controller, each
rendered from the summary of ``python -m analysis.crosscheck``."""

from __future__ import annotations

from typing import Any, Mapping

from analysis.published.format import Block, Summaries, percent

__all__ = ["CROSSCHECK_BLOCKS", "newtons"]

_FIS_TESTS = "`tests/fuzzy/test_fis.py` and `tests/fuzzy/test_crosscheck.py`"


def newtons(x: float) -> str:
    """A small difference as the pages write it: ``1.5e-13 N``, or ``0 N``.

    Parameters
    ----------
    x : float
        The difference [N].

    Returns
    -------
    str
        Two significant digits in scientific notation.
    """
    return "0 N" if x == 0.0 else f"{x:.1e} N"


def _checks(summaries: Summaries) -> Mapping[str, Any]:
    return summaries["crosscheck"]["results"]


def _antisymmetry(summaries: Summaries) -> str:
    table = _checks(summaries)["table"]
    per = table["per_controller_N"]
    worst = max(range(len(per)), key=per.__getitem__)
    return (f"Table 3 is antisymmetric to within {table['antisymmetry_defect_N']:.2f} N "
            f"(`max |c_k + c_{{6-k}}|` over its five controllers, largest for controller "
            f"{worst + 1}; {', '.join(f'{v:.2f}' for v in per)} N for controllers 1 to "
            f"{len(per)}).")


def _skfuzzy(summaries: Summaries) -> str:
    sk = _checks(summaries)["skfuzzy"]
    n, reach = sk["grid_points"], sk["reach"]
    return (f"On a {n} x {n} grid over [-{reach:g}, {reach:g}]^2 (saturation included), at the "
            f"{percent(sk['distinct_share'])} % of the points where (b) holds our min-min-cog "
            f"controller and scikit-fuzzy differ by at most {newtons(sk['distinct_error'])}, "
            f"pure rounding on outputs of a few hundred N (the test asserts 1e-9 N there, and "
            f"a share between 10 % and 90 %). At every point scikit-fuzzy equals eq. (11) with "
            f"max instead of sum per conclusion to {newtons(sk['max_aggregated_error'])}, and "
            f"at the other points it differs from our controller by up to "
            f"{sk['shared_difference']:.1f} N (asserted: more than 1 N): a different "
            f"controller, not an approximation error (`tests/fuzzy/test_reference.py`, "
            f"`tests/fuzzy/test_crosscheck.py`).")


def _fuzzylab(summaries: Summaries) -> str:
    checks = _checks(summaries)
    lab = checks["fuzzylab"]
    n = lab["grid_points"]
    worst = max(v for by_case in lab["errors_N"].values() for v in by_case.values())
    return (f"On a {n} x {n} grid over `+-{lab['reach']:g}` times the input range (saturation "
            f"included), for Table 3's controller {checks['layout']['controller']}, unsorted "
            f"and all-zero centres, with product and min AND, fuzzylab and our controller "
            f"differ by at most {newtons(worst)} (asserted: 1e-9 N, {_FIS_TESTS}).")


def _layout(summaries: Summaries) -> str:
    checks = _checks(summaries)
    lay, lab = checks["layout"], checks["fuzzylab"]
    top, fraction = lay["max_centre_N"], lay["fraction"]
    m = lab["layout_grid_points"]
    return (f"Table 3's widest controller, {lay['controller']}: `{top:.2f} / {fraction:g} = "
            f"{top / fraction:.1f}`, so `R = {lay['radius_N']:g} N`, `w = "
            f"{lay['half_width_N']:g} N`. Read by fuzzylab on a {m} x {m} grid over "
            f"`+-{lab['layout_reach']:g}` times the input range, the file sampled at its "
            f"{lay['num_points']} points is off by {newtons(lab['layout_exact_N'])}, sampled at "
            f"{lab['inexact_samples']} points instead by {lab['layout_inexact_N']:.3f} N "
            f"(asserted: at most 1e-9 N and more than 1e-3 N, {_FIS_TESTS}).")


CROSSCHECK_BLOCKS: tuple[Block, ...] = (
    Block("table3_antisymmetry", ("crosscheck",), _antisymmetry),
    Block("skfuzzy_agreement", ("crosscheck",), _skfuzzy),
    Block("fuzzylab_agreement", ("crosscheck",), _fuzzylab),
    Block("fis_layout_example", ("crosscheck",), _layout),
)
"""The blocks of the cross-checks."""
