"""The figures of a comparison: the reduction chart, and the span the response figures show.

:func:`reduction_figure` draws, per case, the reduction of the
:data:`REDUCTION_MEASURES` against the reference vehicle; with seeds groups
each group is its mean over the seeds with std error bars and the min-max
range (:func:`spread_reduction_figure`). Figures are built on
:class:`matplotlib.figure.Figure` (:func:`model.workbench.figures.new_figure`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from model.roads.profile import RoadProfile
from model.workbench.figures import A4_PORTRAIT, contender_colours, new_figure

from analysis.comparison.run import ComparisonResult
from analysis.comparison.seeds import GROUP_COLOURS, has_seeds, seed_contender_names, seeds_groups
from analysis.comparison.spread import group_spreads

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["BAR_FLOOR", "REDUCTION_MEASURES", "RIDE_OUTPUTS", "reduction_figure",
           "spread_reduction_figure", "plotted_span"]

BAR_FLOOR = 100.0
"""Bars of the reduction chart are clipped at -100 % [%] (a cross-axis response that the
passive vehicle hardly has makes huge negative reductions); their value is written at
the axis edge with an arrow."""


REDUCTION_MEASURES: tuple[tuple[str, str], ...] = (
    ("seat Wk RMS", "acceleration.seat.wk_rms_m_s2"),
    ("body Wk RMS", "acceleration.body.wk_rms_m_s2"),
    ("J (eq. 20)", "cost.J_eq20_m2"),
    ("z_s1 peak", "displacement.z_s1.peak_m"),
    ("roll peak", "displacement.roll.peak_rad"),
    ("pitch peak", "displacement.pitch.peak_rad"),
)
"""Measures ``(label, flattened key)`` of the reduction chart."""


RIDE_OUTPUTS = ("acc_body", "acc_seat", "defl1", "defl3", "tyre_load1", "tyre_load3", "F1", "F5")
"""Outputs of the second figure per case: accelerations, travel, tyre loads, forces."""


def _annotate_clipped(ax: Any, xs: np.ndarray, vals: np.ndarray, floor: float) -> None:
    """Write the value of every bar clipped at ``-floor`` [%] just above the floor, level,
    with an arrow pointing down."""
    for xi, v in zip(xs, vals):
        if v < -floor:
            ax.annotate(f"{v:.0f} %", xy=(xi, -floor), xytext=(xi, -floor * 0.45), ha="center",
                        va="bottom", fontsize=7, color="k",
                        bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none",
                              "alpha": 0.9},
                        arrowprops={"arrowstyle": "->", "lw": 0.8, "color": "k"})


def _style_panel(ax: Any, x: np.ndarray, title: str) -> None:
    """The axes of one case's panel: the clipped range, the zero line, the measures."""
    ax.set_ylim(-BAR_FLOOR * 1.05, 105.0)
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xticks(x, [lab for lab, _ in REDUCTION_MEASURES], fontsize=8)
    ax.set_ylabel("reduction [%]")
    ax.set_title(title, fontsize=9)
    ax.grid(True, axis="y", alpha=0.3)


def reduction_figure(result: ComparisonResult) -> Figure:
    """Bar chart of the reductions against the reference, one panel per case.

    Parameters
    ----------
    result : ComparisonResult
        From :func:`analysis.comparison.run.compare`.

    Returns
    -------
    Figure
        Bars below ``-BAR_FLOOR`` % are clipped; their value is written
        horizontally just above the floor with an arrow pointing down. With
        seeds groups, :func:`spread_reduction_figure`.
    """
    if has_seeds(result):
        return spread_reduction_figure(result)
    red = result.reductions()
    others = [n for n in result.names if n != result.reference]
    fig = new_figure((A4_PORTRAIT[0], 2.0 * len(result.cases) + 1.4), layout="constrained")
    axes = fig.subplots(len(result.cases), 1, squeeze=False)
    width = 0.8 / max(1, len(others))
    colours = contender_colours(others)
    x = np.arange(len(REDUCTION_MEASURES))
    for ax, case in zip(axes[:, 0], result.cases):
        for j, name in enumerate(others):
            vals = np.array([100 * red.get(case.name, {}).get(name, {}).get(k, np.nan)
                             for _, k in REDUCTION_MEASURES])
            xs = x + (j - (len(others) - 1) / 2) * width
            ax.bar(xs, np.clip(vals, -BAR_FLOOR, 100.0), width, label=name,
                   color=colours[name])
            _annotate_clipped(ax, xs, vals, BAR_FLOOR)
        _style_panel(ax, x, case.description)
    axes[-1, 0].set_xlabel("measure")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    if labels:
        fig.legend(handles, labels, loc="outside lower center", ncol=len(labels), fontsize=8,
                   frameon=False)
    fig.suptitle(f"Reduction against the {result.reference} vehicle (positive = smaller;\n"
                 f"bars clipped at -{BAR_FLOOR:g} %, their value written above the arrow)",
                 fontsize=11)
    return fig


def spread_reduction_figure(result: ComparisonResult) -> Figure:
    """Reductions against the reference per case: each group's mean, std bars and range; others.

    Parameters
    ----------
    result : ComparisonResult
        With seed contenders (ABCF, LQR or both).

    Returns
    -------
    Figure
        Per case a panel: each seeds group's mean reduction over its seeds [%]
        with sample-std error bars and its min-max range, and the other
        contenders' reductions; bars clipped at ``-BAR_FLOOR`` % carry their value.
    """
    spread = group_spreads(result)
    groups = [g.label for g in seeds_groups(result)]
    red = result.reductions()
    seeds = set(seed_contender_names(result))
    others = [n for n in result.names if n != result.reference and n not in seeds]
    bars = groups + others
    fig = new_figure((A4_PORTRAIT[0], 2.0 * len(result.cases) + 1.6), layout="constrained")
    axes = fig.subplots(len(result.cases), 1, squeeze=False)
    width = 0.8 / len(bars)
    colours = contender_colours(bars)
    x = np.arange(len(REDUCTION_MEASURES))
    for ax, case in zip(axes[:, 0], result.cases):
        for j, name in enumerate(bars):
            xs = x + (j - (len(bars) - 1) / 2) * width
            if name in groups:
                sp = spread[name][case.name]
                st = [sp["reduction_vs_passive"].get(k) for _, k in REDUCTION_MEASURES]
                mean = np.array([100 * s["mean"] if s else np.nan for s in st])
                std = np.array([100 * s["std"] if s else 0.0 for s in st])
                lo = np.array([100 * s["min"] if s else np.nan for s in st])
                hi = np.array([100 * s["max"] if s else np.nan for s in st])
                shown = np.clip(mean, -BAR_FLOOR, 100.0)
                first = name == groups[0]
                ax.bar(xs, shown, width, color=GROUP_COLOURS.get(name, colours[name]),
                       label=f"{name}, mean over {len(sp['seeds'])} seeds")
                ax.errorbar(xs, shown, yerr=np.where(mean < -BAR_FLOOR, 0.0, std), fmt="none",
                            ecolor="k", capsize=3, lw=0.9, label="+- std" if first else None)
                ax.vlines(xs + width * 0.3, np.clip(lo, -BAR_FLOOR, 100.0),
                          np.clip(hi, -BAR_FLOOR, 100.0), color="0.45", lw=1.6,
                          label="min .. max" if first else None)
                vals = mean
            else:
                vals = np.array([100 * red.get(case.name, {}).get(name, {}).get(k, np.nan)
                                 for _, k in REDUCTION_MEASURES])
                ax.bar(xs, np.clip(vals, -BAR_FLOOR, 100.0), width, label=name,
                       color=colours[name])
            _annotate_clipped(ax, xs, vals, BAR_FLOOR)
        _style_panel(ax, x, case.description)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=min(len(labels), 4),
               fontsize=8, frameon=False)
    fig.suptitle(f"Reduction against the {result.reference} vehicle (positive = smaller);\n"
                 f"{' and '.join(groups)}: mean over the seeds, std bars, min-max line; "
                 f"clipped at -{BAR_FLOOR:g} %", fontsize=11)
    return fig


def plotted_span(road: RoadProfile) -> tuple[float, float]:
    """The time span [s] the response figures show: the run, less a final road step.

    A case whose last sample falls on a switch of a square road ends on a jump
    of the road height that the vehicle has had no time to answer (the tyre
    load shows a one-sample spike); the figures end one sample before it. The
    measures (:func:`model.evaluation.metrics.ride_metrics`) keep every sample.

    Parameters
    ----------
    road : RoadProfile
        The road of the run (its time [s] and heights [m]).

    Returns
    -------
    (float, float)
        First and last time shown [s]: the last sample is left out when the
        road height jumps there (a step larger than twice what its rate
        explains).
    """
    t, h = road.t, road.height
    step = np.abs(h[-1] - h[-2])
    smooth = 2.0 * road.dt * np.maximum(np.abs(road.rate[-1]), np.abs(road.rate[-2])) + 1e-12
    end = t[-2] if np.any(step > smooth) else t[-1]
    return float(t[0]), float(end)
