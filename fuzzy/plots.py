"""Figures of the fuzzy controller: membership functions, control surface.

Figures are built on :class:`matplotlib.figure.Figure` with the Agg canvas,
never through ``pyplot``, so nothing global changes and no window opens;
nothing is written unless a ``path`` is given.
"""

from __future__ import annotations

import os
from collections.abc import Sequence

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from model.workbench.validation import require_choice

from fuzzy.controller import mamdani_function
from fuzzy.rules import N_SETS, SET_NAMES
from fuzzy.settings import FuzzySettings

__all__ = ["output_display_half_width", "plot_memberships", "plot_control_surface",
           "SURFACE_KINDS"]

SURFACE_KINDS = ("surface", "contour")
"""Valid ``kind`` of :func:`plot_control_surface`: a 3-D surface or filled contours."""


def _new_figure(size: tuple[float, float]) -> Figure:
    # the fuzzy core depends on no other package of the project, so it does not use
    # model.workbench.figures.new_figure; this is the same two lines
    fig = Figure(figsize=size, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _finish(fig: Figure, path: str | os.PathLike[str] | None, dpi: int) -> Figure:
    if path is not None:
        fig.savefig(path, dpi=dpi)
    return fig


_ROW = 0.8  # height of membership 1 in a row of the output-set panel [row]


def output_display_half_width(centres: ArrayLike) -> float:
    """Half-width used to *draw* the output triangles [N].

    Parameters
    ----------
    centres : array_like, shape (7,)
        Output set centres [N].

    Returns
    -------
    float
        One sixth of the centres' range (the half-width at which seven
        evenly spread triangles would just reach their neighbours' apexes),
        or 1 N when all centres coincide.

    Notes
    -----
    The width is a display choice only: it cancels in the centre of gravity
    (eq. 11, all output triangles share one width) and does not enter the
    mean of maximum (eq. 12).
    """
    c = np.asarray(centres, dtype=float)
    span = float(np.ptp(c))
    return span / (N_SETS - 1) if span > 0 else 1.0


def plot_memberships(
    centres: ArrayLike | None = None,
    *,
    display_half_width: float | None = None,
    extent: float = 1.3,
    path: str | os.PathLike[str] | None = None,
    dpi: int = 150,
) -> Figure:
    """Plot the input sets (shared by ``e`` and ``de``) and the output sets.

    Parameters
    ----------
    centres : array_like, shape (7,), optional
        Output set centres ``c1..c7`` [N]; evenly spread on [-1, 1] when
        omitted (a normalised output).
    display_half_width : float, optional
        Half-width [N] at which to draw the output triangles; see
        :func:`output_display_half_width` for the default.
    extent : float
        Half-range of the normalised input axis, beyond 1 to show the
        saturation of NB and PB.
    path : path-like, optional
        Where to save the figure; nothing is written when omitted.
    dpi : int
        Resolution when saving.

    Returns
    -------
    matplotlib.figure.Figure
        Two panels: inputs on the normalised universe (``g_e e`` or
        ``g_de de``), outputs at the centres, one row per set (NB at the
        bottom, each row labelled with its set and centre), so sets whose
        centres cross or coincide stay apart.
    """
    c = (np.linspace(-1.0, 1.0, N_SETS) if centres is None
         else np.asarray(centres, dtype=float).reshape(-1))
    if c.shape != (N_SETS,):
        raise ValueError(f"centres must have {N_SETS} entries, got {c.size}")
    w = output_display_half_width(c) if display_half_width is None else float(display_half_width)
    if w <= 0:
        raise ValueError(f"display_half_width must be positive, got {w}")

    fig = _new_figure((8.0, 7.0))
    ax_in, ax_out = fig.subplots(2, 1, height_ratios=(1.0, 1.45))
    x = np.linspace(-extent, extent, 1001)
    xs = np.clip(x, -1.0, 1.0)
    half = 2.0 / (N_SETS - 1)
    for k, name in enumerate(SET_NAMES):
        apex = -1.0 + k * half
        mu = np.maximum(0.0, 1.0 - np.abs(xs - apex) / half)
        ax_in.plot(x, mu, label=name, color=f"C{k}")
    ax_in.axvspan(-extent, -1.0, color="0.9")
    ax_in.axvspan(1.0, extent, color="0.9")
    ax_in.set_xlim(-extent, extent)
    ax_in.set_ylim(-0.05, 1.35)
    ax_in.set_xlabel(r"normalised input $g_e\,e$ or $g_{de}\,\dot e$ (saturated in grey)")
    ax_in.set_ylabel("membership")
    ax_in.set_title("Input sets (triangles, half-width 1/3)")
    ax_in.legend(ncol=N_SETS, fontsize=8, loc="upper center")

    # one row per output set (NB at the bottom): tuned centres may cross or coincide,
    # and a set drawn over another would hide it
    for k, name in enumerate(SET_NAMES):
        ax_out.fill([c[k] - w, c[k], c[k] + w], [k, k + _ROW, k], color=f"C{k}", alpha=0.25,
                    lw=0)
        ax_out.plot([c[k] - w, c[k], c[k] + w], [k, k + _ROW, k], color=f"C{k}",
                    label=f"{name} ({c[k]:.4g})")
        ax_out.plot([c[k]], [k + _ROW], ls="none", marker="o", ms=3, color=f"C{k}")
    ax_out.set_yticks(np.arange(N_SETS) + _ROW / 2,
                      [f"{name} ({c[k]:.4g} N)" for k, name in enumerate(SET_NAMES)],
                      fontsize=8)
    ax_out.set_ylim(-0.2, N_SETS - 1 + _ROW + 0.2)
    ax_out.grid(True, axis="x", alpha=0.3)
    ax_out.set_xlabel("controller output u [N]")
    ax_out.set_ylabel("output set (row: membership 0 to 1)")
    ax_out.set_title(f"Output sets at their centres, one row each\n(display half-width "
                     f"{w:.3g} N; it cancels in COG)", fontsize=11)
    return _finish(fig, path, dpi)


def plot_control_surface(
    centres: ArrayLike,
    *,
    settings: FuzzySettings | None = None,
    gains: Sequence[float] = (1.0, 1.0),
    n: int = 81,
    extent: float = 1.2,
    kind: str = "surface",
    path: str | os.PathLike[str] | None = None,
    dpi: int = 150,
) -> Figure:
    """Plot the control surface ``u(e, de)``.

    Parameters
    ----------
    centres : array_like, shape (7,)
        Output set centres ``c1..c7`` [N].
    settings : FuzzySettings, optional
        Inference choices; product, product, COG by default.
    gains : sequence of 2 float
        ``(g_e [1/m], g_de [s/m])``; the axes are in physical units and span
        ``extent / gain`` either side of zero.
    n : int
        Grid points per axis.
    extent : float
        Half-range of the axes on the normalised universe (beyond 1 shows the
        saturation).
    kind : {"surface", "contour"}
        A 3-D surface or filled contours.
    path : path-like, optional
        Where to save the figure; nothing is written when omitted.
    dpi : int
        Resolution when saving.

    Returns
    -------
    matplotlib.figure.Figure
        The figure, evaluated with the CasADi controller.
    """
    require_choice("kind", kind, SURFACE_KINDS)
    s = settings if settings is not None else FuzzySettings()
    g = np.asarray(gains, dtype=float).reshape(-1)
    if g.shape != (2,) or np.any(g <= 0):
        raise ValueError(f"gains must be two positive numbers, got {gains!r}")
    c = np.asarray(centres, dtype=float).reshape(-1)
    e = np.linspace(-extent, extent, n) / g[0]
    de = np.linspace(-extent, extent, n) / g[1]
    ee, dd = np.meshgrid(e, de, indexing="ij")
    f = mamdani_function(settings=s).map(ee.size)
    u = np.asarray(f(ee.reshape(1, -1), dd.reshape(1, -1), c, g)).reshape(ee.shape)

    fig = _new_figure((7.0, 5.5))
    title = f"Control surface ({s.label}), u in [{u.min():.4g}, {u.max():.4g}] N"
    if kind == "surface":
        ax = fig.add_subplot(projection="3d")
        ax.plot_surface(ee, dd, u, cmap="viridis", linewidth=0, antialiased=True)
        ax.set_zlabel("u [N]")
    else:
        ax = fig.add_subplot()
        filled = ax.contourf(ee, dd, u, levels=25, cmap="viridis")
        fig.colorbar(filled, ax=ax, label="u [N]")
    ax.set_xlabel("e [m]")
    ax.set_ylabel(r"$\dot e$ [m/s]")
    ax.set_title(title)
    return _finish(fig, path, dpi)
