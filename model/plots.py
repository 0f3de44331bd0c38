"""Time-response plots of simulation results (pyplot-free figures, no display needed)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Mapping, Sequence

import numpy as np

from model.dynamics import output_units
from model.workbench.figures import contender_colours, new_figure
from model.roads.profile import RoadProfile
from model.simulation import SimulationResult

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["plot_responses", "RESPONSE_OUTPUTS"]

RESPONSE_OUTPUTS = ("z_s1", "z_s2", "z_s3", "z_s4", "z_us5", "z_c", "pitch", "roll")
"""The paper's Figs 11 and 12: corner points P1..P4, seat P5, centre Pc, pitch, roll."""

_LABELS = {"z_s1": "P1 (front left)", "z_s2": "P2 (front right)", "z_s3": "P3 (rear left)",
           "z_s4": "P4 (rear right)", "z_us5": "P5 (seat)", "z_c": "Pc (centre)",
           "pitch": "pitch", "roll": "roll"}

_ROAD_TRACK = {"z_s1": 0, "z_s2": 1, "z_s3": 2, "z_s4": 3, "z_us1": 0, "z_us2": 1, "z_us3": 2,
               "z_us4": 3, "z_c": 0, "z_us5": 0}
"""Which wheel's road height is drawn as the reference of a displacement panel."""


def _scale(unit: str) -> tuple[float, str]:
    if unit == "m":
        return 1e3, "mm"
    if unit == "rad":
        return 1e3, "mrad"
    return 1.0, unit


def _in_range(t: np.ndarray, t_range: tuple[float, float] | None) -> np.ndarray:
    """Mask of the samples inside ``t_range`` (all of them without one)."""
    t = np.asarray(t)
    if t_range is None:
        return np.ones(t.shape, dtype=bool)
    return (t >= t_range[0]) & (t <= t_range[1])


def plot_responses(results: Mapping[str, SimulationResult],
                   outputs: Sequence[str] = RESPONSE_OUTPUTS, title: str = "", *,
                   road: RoadProfile | None = None, measured_from: float | None = None,
                   t_range: tuple[float, float] | None = None) -> Figure:
    """Overlay named outputs of several results, one panel per output.

    Parameters
    ----------
    results : mapping of label to SimulationResult
        E.g. ``{"passive": r1, "ABCF": r2}``; one colour per label in every
        panel, whatever outputs a result lacks
        (:func:`model.workbench.figures.contender_colours`).
    outputs : sequence of str
        Output names, one panel each.
    title : str
        Figure title.
    road : RoadProfile, optional
        Drawn as a grey dashed reference on the displacement panels (the
        height under the corner, or under wheel 1 for the centre and seat) [mm].
    measured_from : float, optional
        Time [s] from which measures are taken; the earlier part of every
        panel is shaded and labelled "not measured".
    t_range : (float, float), optional
        Time span shown [s] (default: the whole run); only the samples inside
        it are drawn, so the vertical scale fits what is shown.

    Returns
    -------
    Figure
        Two columns of panels; the legend sits below the panels, outside
        them, so it never covers a trace.
    """
    n = len(outputs)
    ncol = 2
    nrow = -(-n // ncol)
    fig = new_figure((11, 2.3 * nrow + 1.2), layout="constrained")
    axes = fig.subplots(nrow, ncol, sharex=True, squeeze=False)
    colours = contender_colours(list(results))
    for ax, name in zip(axes.flat, outputs):
        scale, shown = _scale(output_units(name))
        for label, res in results.items():
            if name in res.output_names:
                keep = _in_range(res.t, t_range)
                ax.plot(res.t[keep], res.output(name)[keep] * scale, label=label, lw=1.1,
                        color=colours[label])
        if road is not None and shown == "mm" and name in _ROAD_TRACK:
            keep = _in_range(road.t, t_range)
            ax.plot(road.t[keep], road.height[keep, _ROAD_TRACK[name]] * 1e3, color="0.5",
                    ls="--", lw=0.8, label="road height")
        if measured_from is not None and measured_from > 0:
            start = min(float(res.t[0]) for res in results.values()) if results else 0.0
            ax.axvspan(start if t_range is None else t_range[0], measured_from,
                       color="0.85", alpha=0.5, lw=0, label="not measured")
        ax.set_title(_LABELS.get(name, name), fontsize=10)
        ax.set_ylabel(f"{name} [{shown}]")
        ax.grid(True, alpha=0.3)
        if t_range is not None:
            ax.set_xlim(*t_range)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    # the lowest visible panel of each column carries the time axis
    for col in range(ncol):
        visible = [axes[r, col] for r in range(nrow) if axes[r, col].get_visible()]
        if visible:
            visible[-1].xaxis.set_tick_params(labelbottom=True)
            visible[-1].set_xlabel("time [s]")
    handles, labels = {}, []
    for ax in axes.flat[:n]:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in handles:
                handles[lab] = h
                labels.append(lab)
    if labels:
        fig.legend([handles[lab] for lab in labels], labels, loc="outside lower center",
                   ncol=min(len(labels), 4), fontsize=8, frameon=False)
    if title:
        fig.suptitle(title)
    return fig
