"""Pages of ``sensitivity.pdf``: the ISE reduction against each setting, and the verdicts.

Each figure is made by :func:`model.workbench.figures.new_figure` (no pyplot). A point
is the mean over seeds; the thick bar is +- one standard deviation, the thin
bar the range (min to max). The nominal value is marked by a dotted line.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

from model.workbench.figures import A4_LANDSCAPE, new_figure, text_pages

from analysis.sensitivity.study import PARAMETERS
from analysis.sensitivity.summary import Summary

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = ["STYLE", "parameter_figure", "verdict_text", "sensitivity_pages"]

STYLE = {"abcf": dict(color="tab:red", marker="s", label="ABCF"),
         "lqr": dict(color="tab:blue", marker="^", label="LQR (tuned)")}
"""Marker and colour of each controller."""


def _rows(summary: Summary, parameter: str, controller: str) -> list[dict[str, Any]]:
    return sorted((r for r in summary.rows
                   if r["parameter"] == parameter and r["controller"] == controller),
                  key=lambda r: r["value"])


def _errorbars(ax: Any, rows: Sequence[dict], key: str, scale: float, style: dict) -> None:
    x = np.array([r["value"] * scale for r in rows])
    s = [r.get(key) or {"mean": math.nan, "std": math.nan, "min": math.nan, "max": math.nan}
         for r in rows]
    mean = np.array([v["mean"] for v in s])
    ax.errorbar(x, mean, yerr=[mean - [v["min"] for v in s], [v["max"] for v in s] - mean],
                fmt="none", ecolor=style["color"], elinewidth=0.8, capsize=2)
    ax.errorbar(x, mean, yerr=[v["std"] for v in s], fmt="-", color=style["color"],
                marker=style["marker"], elinewidth=2.5, label=style["label"])


def parameter_figure(summary: Summary, parameter: str) -> "Figure":
    """The objective's and each point's ISE reduction against one setting.

    Parameters
    ----------
    summary : Summary
        From :func:`analysis.sensitivity.summary.summarise`.
    parameter : str
        The setting (a key of :data:`~analysis.sensitivity.study.PARAMETERS`).

    Returns
    -------
    Figure
        An A4 landscape page.
    """
    setting = PARAMETERS[parameter]
    controllers = [c for c in STYLE if _rows(summary, parameter, c)]
    points = sorted({k for r in summary.rows if r["parameter"] == parameter for k in r
                     if k not in ("parameter", "value", "controller", "seeds", "failed",
                                  "objective")})
    fig = new_figure(A4_LANDSCAPE, layout="constrained")
    keys = ["objective", *points][:6]
    axes = [fig.add_subplot(2, 3, i + 1) for i in range(len(keys))]
    values = sorted({r["value"] * setting.scale for r in summary.rows
                     if r["parameter"] == parameter})
    for ax, key in zip(axes, keys):
        for c in controllers:
            _errorbars(ax, _rows(summary, parameter, c), key, setting.scale, STYLE[c])
        ax.axvline(setting.nominal * setting.scale, color="0.5", ls=":", lw=1)
        ax.set_xscale("log")
        ax.set_xticks(values, [f"{v:g}" for v in values])
        ax.minorticks_off()
        ax.set_xlabel(setting.label)
        ax.set_ylabel("ISE reduction over passive [%]")
        ax.set_title("tuning objective (mean normalised ISE)" if key == "objective" else key,
                     fontsize=10)
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    seeds = sorted({s for r in summary.rows for s in r["seeds"]})
    fig.suptitle(f"Sensitivity to {setting.label}: re-tuned at each value, mean over "
                 f"{len(seeds)} seed(s); thick bar +- 1 std, thin bar min..max; "
                 f"dotted: nominal", fontsize=10)
    return fig


def verdict_text(summary: Summary) -> str:
    """The table: at each value, each controller's objective reduction (mean +- std over
    seeds) and, with both controllers, which one's is larger.

    Parameters
    ----------
    summary : Summary
        From :func:`analysis.sensitivity.summary.summarise`.

    Returns
    -------
    str
        Monospace text.
    """
    lines = [f"{'setting':<9} {'value':>12}  {'ABCF [%]':>18}  {'LQR [%]':>18}  "
             f"{'ABCF-LQR':>9}  verdict"]
    rows = {(r["parameter"], r["value"], r["controller"]): r for r in summary.rows}
    verdicts = {(v["parameter"], v["value"]): v for v in summary.verdicts}

    def cell(row: dict | None) -> str:
        if row is None:
            return f"{'-':>18}"
        o = row["objective"]
        return f"{o['mean']:>8.1f} +- {o['std']:<6.1f}"

    for parameter, value in dict.fromkeys((r["parameter"], r["value"]) for r in summary.rows):
        setting = PARAMETERS[parameter]
        v = verdicts.get((parameter, value))
        lines.append(f"{parameter:<9} {value * setting.scale:>12.4g}  "
                     f"{cell(rows.get((parameter, value, 'abcf')))}  "
                     f"{cell(rows.get((parameter, value, 'lqr')))}  "
                     + (f"{v['difference']:>9.1f}  {v['winner']}" if v else f"{'-':>9}  -"))
    failed = [(r["parameter"], r["value"], r["controller"], s, why) for r in summary.rows
              for s, why in r["failed"].items()]
    if failed:
        lines += ["", "runs without a result:"]
        lines += [f"  {p} = {x:g}, {c}, seed {s}: {why}" for p, x, c, s, why in failed]
    lines += ["", "values in the unit of the setting's label (docs/sensitivity.md); reduction of "
              "the tuning objective", "(mean normalised ISE of the five controlled points) over "
              "passive on the training road;", "verdict: the controller with the larger mean "
              "reduction; 'tie' when the means differ by less", "than the larger standard "
              "deviation over seeds."]
    return "\n".join(lines)


def sensitivity_pages(summary: Summary) -> list:
    """Every page: the verdict table, then one figure per setting.

    Parameters
    ----------
    summary : Summary
        From :func:`analysis.sensitivity.summary.summarise`.

    Returns
    -------
    list of Figure or callable
        The pages of ``sensitivity.pdf``, in order: the verdict pages, then for each
        setting a callable that draws its figure (:func:`model.workbench.figures.pdf_bytes`).
    """
    pages: list = [fig for _, fig in text_pages("Sensitivity: ABCF against the tuned LQR",
                                                verdict_text(summary))]
    for parameter in dict.fromkeys(r["parameter"] for r in summary.rows):
        pages.append(lambda p=parameter: parameter_figure(summary, p))
    return pages
