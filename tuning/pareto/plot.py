"""The plot of Pareto fronts (``pareto.png``): fronts overlaid, passive and paper points marked.

:func:`pareto_figure` draws, in two objectives (each over the passive
vehicle's value), the non-dominated points of one or more ``pareto.json``
files (:func:`tuning.pareto.files.load_pareto`) as step lines (the region a
front dominates lies above and to the right of it), the passive vehicle at
(1, 1) and the paper's operating point (Table 3 centres, the same cost).
It builds a :class:`matplotlib.figure.Figure` without pyplot;
:func:`write_figure` saves it atomically as PNG or PDF.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import TYPE_CHECKING, Sequence

import numpy as np

from model.workbench.figures import contender_colours
from model.workbench.files import atomic_write_bytes

from tuning.costs import COST_TERMS, TERM_NAMES
from tuning.pareto.files import ParetoFile

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["pareto_figure", "write_figure", "FIGURE_FORMATS", "axis_label"]

FIGURE_FORMATS = ("png", "pdf")
"""File types :func:`write_figure` writes (from the file's suffix)."""
_SHORT = {"ise": "ISE", "seat_wk": "seat Wk RMS", "body_wk": "body Wk RMS",
          "travel": "suspension travel RMS", "tyre": "dynamic tyre load RMS",
          "force": "actuator force RMS"}


def axis_label(name: str) -> str:
    """Axis label of a term: what it is, over what.

    Parameters
    ----------
    name : str
        A name of :data:`tuning.costs.TERM_NAMES`.

    Returns
    -------
    str
        The label.
    """
    ref = COST_TERMS[name].reference
    return f"{_SHORT.get(name, name)} / {'passive' if ref == 'passive' else ref}"


def _label(f: ParetoFile) -> str:
    rec = f.record
    roads = ",".join(rec.get("settings", {}).get("pareto", {}).get("training", {})
                     .get("roads", []) or ["?"])
    return (f"{f.controller.upper()} front ({len(f.front)} points; seed {f.seed}, "
            f"{f.budget} sims, {roads})")


def _colour_names(fronts: Sequence[ParetoFile]) -> list[str]:
    """A name per front for :func:`model.workbench.figures.contender_colours`: the first
    front of a controller is that contender (its colour in every figure), a second one a
    variant of it."""
    seen: dict[str, int] = {}
    names = []
    for k, f in enumerate(fronts):
        name = {"abcf": "ABCF", "lqr": "LQR"}.get(f.controller, f.controller)
        seen[name] = seen.get(name, 0) + 1
        names.append(name if seen[name] == 1 else f"{name} front {k + 1}")
    return names


def pareto_figure(fronts: Sequence[ParetoFile], objectives: Sequence[str] | None = None,
                  labels: Sequence[str] | None = None, log: bool = False) -> Figure:
    """Fronts overlaid in two objectives, with the passive vehicle and the paper's point.

    Parameters
    ----------
    fronts : sequence of ParetoFile
        At least one, each with at least one point; the first names the default axes.
    objectives : (str, str), optional
        The terms on the x and y axes (default the first file's first two objectives).
    labels : sequence of str, optional
        Legend entries of the fronts (default: controller, size, seed, budget, roads).
    log : bool
        Logarithmic axes (fronts far below the passive vehicle's 1 stay apart).

    Returns
    -------
    matplotlib.figure.Figure
    """
    if not fronts:
        raise ValueError("a Pareto plot needs at least one pareto.json")
    for f in fronts:
        if len(f.front) == 0:
            raise ValueError(f"Pareto file {f.path}: the front holds no point (every candidate "
                             "was rejected); there is nothing to plot")
    names = list(objectives) if objectives is not None else list(fronts[0].objectives[:2])
    if len(names) != 2 or any(n not in TERM_NAMES for n in names) or names[0] == names[1]:
        raise ValueError(f"the plot takes two different terms of {', '.join(TERM_NAMES)}, "
                         f"got {', '.join(names)}")
    if labels is not None and len(labels) != len(fronts):
        raise ValueError(f"{len(labels)} labels for {len(fronts)} fronts")
    ix, iy = TERM_NAMES.index(names[0]), TERM_NAMES.index(names[1])
    from matplotlib.figure import Figure  # imported here: matplotlib takes a second to import

    fig = Figure(figsize=(7.0, 6.0), layout="constrained")
    ax = fig.add_subplot(1, 1, 1)
    colours = list(contender_colours(_colour_names(fronts)).values())
    for k, f in enumerate(fronts):
        colour = colours[k]
        pts = f.front[:, [ix, iy]]
        pts = pts[np.lexsort((pts[:, 1], pts[:, 0]))]
        label = labels[k] if labels is not None else _label(f)
        if tuple(names) != tuple(f.objectives):  # a projection: points only, no front line
            label += f" [searched in {', '.join(f.objectives)}]"
        else:
            ax.step(pts[:, 0], pts[:, 1], where="post", color=colour, lw=1.0, alpha=0.6)
        ax.plot(pts[:, 0], pts[:, 1], "o", color=colour, ms=4, label=label)
    ax.plot([1.0], [1.0], "ks", ms=8, label="passive vehicle (1, 1)")
    paper = next((f.paper for f in fronts if f.paper is not None), None)
    if paper is not None:
        ax.plot([paper[ix]], [paper[iy]], "k*", ms=13,
                label=f"paper's operating point, Table 3 ({paper[ix]:.3f}, {paper[iy]:.3f})")
    ax.axvline(1.0, color="0.7", lw=0.6, ls=":")
    ax.axhline(1.0, color="0.7", lw=0.6, ls=":")
    if log:
        ax.set_xscale("log")
        ax.set_yscale("log")
    ax.set_xlabel(axis_label(names[0]))
    ax.set_ylabel(axis_label(names[1]))
    ax.set_title("Pareto fronts (NSGA-II); lower left is better")
    ax.grid(True, lw=0.3, alpha=0.5)
    # below the axes: a front can fill any corner of them
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.11), ncol=1,
              frameon=False)
    return fig


def write_figure(fig: Figure, path: str | Path, dpi: int = 130) -> Path:
    """Save ``fig`` atomically as PNG or PDF (from ``path``'s suffix).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str or Path
        The file, ``.png`` or ``.pdf``.
    dpi : int
        Resolution of a PNG [dots per inch].

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    kind = path.suffix.lower().lstrip(".")
    if kind not in FIGURE_FORMATS:
        raise ValueError(f"the plot is written as {' or '.join(FIGURE_FORMATS)}; "
                         f"got {path.name!r}")
    buf = io.BytesIO()
    meta = {"Software": None} if kind == "png" else {"Creator": None, "Producer": None,
                                                     "CreationDate": None}
    fig.savefig(buf, format=kind, dpi=dpi, metadata=meta)
    return atomic_write_bytes(path, buf.getvalue())
