"""Summaries of ``python -m model.verification``: the checks docs/roads.md and
docs/comfort.md quote, read through :func:`model.verification.checks.read_checks`.

Fractions are kept as fractions with every digit; the generation time of the random road
goes to ``machine``, which no test compares.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Sequence

__all__ = ["road_checks", "comfort_checks"]


def _range(values: Sequence[float]) -> list[float]:
    return [min(values), max(values)]


def road_checks(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of ``python -m model.verification roads``.

    Parameters
    ----------
    folder : Path
        Its ``--out`` (holds ``roads_checks.json``).
    quick : bool
        Unused (the checks have one form).

    Returns
    -------
    dict
        ``results``: ``psd`` (the check's settings and, per road, ``iso_class``,
        ``spacing``, ``n_waves`` and ``[min, max]`` over the four wheels of the mean ratio
        to ``G_d`` (``mean_ratio``), of the octave means (``octave_mean``) and of single
        Welch bins (``single_bin``), with the left/right ``rate_correlation``),
        ``height_correlation`` (mean over seeds), ``correlation_spread``,
        ``lowest_cosine_share``, ``class_rms_m``, ``naive_switch_misses``, as
        ``roads_checks.json`` holds them; ``machine``: the generation time.
    """
    from model.verification.checks import read_checks

    data = read_checks(folder, "roads")
    r = data["results"]
    psd = {k: v for k, v in r["psd"].items() if k != "roads"}
    psd["roads"] = [{"iso_class": road["iso_class"], "spacing": road["spacing"],
                     "n_waves": road["n_waves"],
                     "mean_ratio": _range([w["mean"] for w in road["wheels"]]),
                     "octave_mean": _range([o for w in road["wheels"] for o in w["octaves"]]),
                     "single_bin": [min(w["min"] for w in road["wheels"]),
                                    max(w["max"] for w in road["wheels"])],
                     "rate_correlation": road["rate_correlation"]} for road in r["psd"]["roads"]]
    heights = {k: v for k, v in r["height_correlation_seeds"].items() if k != "values"}
    return {"results": {"psd": psd, "height_correlation": heights,
                        "correlation_spread": r["correlation_spread"],
                        "lowest_cosine_share": r["lowest_cosine_share"],
                        "class_rms_m": r["class_rms_m"],
                        "naive_switch_misses": r["naive_switch_misses"]},
            "machine": data["machine"]}


def comfort_checks(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of ``python -m model.verification comfort``.

    Parameters
    ----------
    folder : Path
        Its ``--out`` (holds ``comfort_checks.json``).
    quick : bool
        Unused (the checks have one form).

    Returns
    -------
    dict
        ``results``: the file's results as they are (``table3``, ``wd_10hz``,
        ``discretisations``, ``against_dt``, ``low_frequency``, ``dc_leak``,
        ``startup``: every one is quoted), ``machine`` empty.
    """
    from model.verification.checks import read_checks

    return {"results": read_checks(folder, "comfort")["results"], "machine": {}}
