"""Figures of a sweep result: the pages of ``sweeps.pdf``.

Every figure is a :class:`matplotlib.figure.Figure` made by
:func:`model.workbench.figures.new_figure` (no pyplot, no backend chosen at import),
A4 landscape with a constrained layout. A rejected run (diverged)
has no cost, so it is not drawn on the cost axes: it is an
``x`` in a strip below the panel labelled "rejected", one row per contender,
with the count in the legend (``docs/sweeps.md``, "Outputs"). A contender over
seeds (a seeds folder, :func:`analysis.sweeps.stats.seed_groups`) is one line:
the mean over its seeds, a band from the smallest to the largest seed and
error bars of one sample standard deviation
(:func:`analysis.sweeps.stats.seeds_spread`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

from model.workbench.figures import (A4_LANDSCAPE, CONTENDER_COLOURS, contender_colours,
                                     new_figure)

from analysis.sweeps.spec import CAPACITY_SWEEPS, FIG13_SWEEPS, MONTE_CARLO, UNCERTAINTY_SWEEPS
from analysis.sweeps.stats import seed_groups, seeds_spread

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from analysis.sweeps.results import SweepsResult

__all__ = ["STYLE", "REJECTED", "plot_fig13", "plot_fig13_relative", "plot_uncertainty",
           "plot_monte_carlo", "plot_capacity", "sweep_figures"]

STYLE = {"passive": dict(color=CONTENDER_COLOURS["passive"], marker="o", ls="-"),
         "ABCF": dict(color=CONTENDER_COLOURS["ABCF"], marker="s", ls="-"),
         "LQR": dict(color=CONTENDER_COLOURS["LQR"], marker="^", ls="-")}
"""Line style of each contender in every sweep figure (the colours of
:data:`model.workbench.figures.CONTENDER_COLOURS`; another contender, such as ``LQR-Bryson``, in a
shade of its family, :func:`model.workbench.figures.contender_colours`)."""

REJECTED = "diverged"
"""Why a run is rejected, as the legends say it."""

_STRIP_HEIGHT = 0.22  # height of the rejection strip relative to its cost panel [-]


def _series(result: "SweepsResult", name: str, relative: bool
            ) -> list[tuple[str, np.ndarray, np.ndarray, dict | None]]:
    """(label, y, finite mask, spread) of one panel; y is J or J / J_passive.

    A contender over seeds is one entry: y the mean over its seeds, spread
    the per-point statistics of :func:`seeds_spread` (None for the others).
    """
    groups = seed_groups(result)
    member = {n: g for g, names in groups.items() for n in names}
    spread = seeds_spread(result)[name] if groups else {}
    base = result.J(name, "passive") if relative else None
    out = []
    for c in result.contenders:
        if relative and c == "passive":
            continue
        if c in member:
            g = member[c]
            if c != groups[g][0] or g not in spread:
                continue
            st = spread[g]["ratio_to_passive" if relative else "J"]
            st = {k: np.asarray(v, float) for k, v in st.items()}
            y = st["mean"]
            out.append((f"{g} (mean of {len(groups[g])} seeds)", y, np.isfinite(y), st))
            continue
        J = result.J(name, c)
        y = J / base if relative else J
        out.append((c, y, np.isfinite(y), None))
    return out


def _style(label: str) -> dict:
    base = label.split(" (")[0]
    return STYLE.get(base) or dict(color=contender_colours([base])[base], marker="D", ls="-")


def _panel(fig: "Figure", cell: Any, result: "SweepsResult", name: str, relative: bool,
           log: bool) -> None:
    """One sweep: cost (or ratio) against the swept value, rejections in a strip below."""
    s = result.spec(name)
    x = np.asarray(s.values)
    series = _series(result, name, relative)
    rejecting = [(c, ok) for c, _, ok, _ in series if (~ok).any()]
    if rejecting:
        sub = cell.subgridspec(2, 1, height_ratios=(1.0, _STRIP_HEIGHT), hspace=0.0)
        ax = fig.add_subplot(sub[0])
        strip = fig.add_subplot(sub[1], sharex=ax)
    else:
        ax, strip = fig.add_subplot(cell), None
    for c, y, ok, st in series:
        style = _style(c)
        if st is None:
            ax.plot(x[ok], y[ok], label=c, ms=4, lw=1.3, **style)
            continue
        color = style.get("color")
        ax.fill_between(x[ok], st["min"][ok], st["max"][ok], color=color, alpha=0.18, lw=0,
                        label=f"{c.split(' (')[0]}: min..max over seeds")
        ax.errorbar(x[ok], y[ok], yerr=st["std"][ok], label=c + " +- std", ms=4, lw=1.3,
                    capsize=2, elinewidth=0.8, **style)
    if relative:
        ax.axhline(1.0, color=CONTENDER_COLOURS["passive"], lw=1, ls="--", label="passive")
    ax.set_ylabel("J / J_passive [-]" if relative else "J [m^2]")
    ax.set_title(s.title, fontsize=9)
    ax.grid(True, alpha=0.3)
    if log:
        ax.set_yscale("log")
    handles, labels = ax.get_legend_handles_labels()
    bottom = ax
    if strip is not None:
        for row, (c, ok) in enumerate(rejecting):
            (h,) = strip.plot(x[~ok], np.full((~ok).sum(), row), ls="none", marker="x", ms=7,
                              mew=1.5, color=_style(c).get("color"))
            handles.append(h)
            what = "no seed counted" if " seeds)" in c else "rejected"
            labels.append(f"{c}: {(~ok).sum()} of {ok.size} {what} ({REJECTED})")
        strip.set_ylim(-0.7, len(rejecting) - 0.3)
        strip.set_yticks(range(len(rejecting)), [c.split(" (")[0] for c, _ in rejecting],
                         fontsize=7)
        strip.set_ylabel("rejected", fontsize=7)
        strip.grid(True, axis="x", alpha=0.3)
        ax.tick_params(labelbottom=False)
        bottom = strip
    bottom.set_xlabel(f"{s.axis} [{s.unit}]")
    _outside_legend(ax, handles, labels)


def _outside_legend(ax: Any, handles: list | None = None, labels: list | None = None) -> None:
    """The panel's legend right of the panel, never over a point (constrained layout
    narrows the panel to make room)."""
    if handles is None:
        handles, labels = ax.get_legend_handles_labels()
    ax.legend(handles, labels, fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0),
              borderaxespad=0.0)


def _grid_figure(result: "SweepsResult", names: Sequence[str], title: str,
                 relative: bool = False, log: bool = False) -> "Figure":
    names = [n for n in names if n in result.costs]
    ncol = 2 if len(names) > 1 else 1
    nrow = max(1, -(-len(names) // ncol))
    fig = new_figure(A4_LANDSCAPE, layout="constrained")
    grid = fig.add_gridspec(nrow, ncol)
    for k, n in enumerate(names):
        _panel(fig, grid[k // ncol, k % ncol], result, n, relative, log)
    fig.suptitle(title)
    return fig


def plot_fig13(result: "SweepsResult") -> "Figure":
    """The paper's Fig. 13 a-d: J against amplitude and torque, all contenders.

    Parameters
    ----------
    result : SweepsResult
        From :func:`analysis.sweeps.run.run_sweeps`.

    Returns
    -------
    Figure
        An A4 landscape page.
    """
    return _grid_figure(result, FIG13_SWEEPS,
                        "Fig. 13 analogue: cost J of eq. (20) against the disturbance")


def plot_fig13_relative(result: "SweepsResult") -> "Figure":
    """Fig. 13 a-d as ratios of each active contender's J to the passive J.

    Parameters
    ----------
    result : SweepsResult
        From :func:`analysis.sweeps.run.run_sweeps`.

    Returns
    -------
    Figure
        An A4 landscape page.
    """
    return _grid_figure(result, FIG13_SWEEPS,
                        "Fig. 13 analogue relative to the passive vehicle", relative=True)


def plot_uncertainty(result: "SweepsResult", relative: bool = False) -> "Figure":
    """J against the spring, damper and actuator factors and the friction mu
    (logarithmic J axis: the contenders differ by orders of magnitude).

    Parameters
    ----------
    result : SweepsResult
        From :func:`analysis.sweeps.run.run_sweeps`.
    relative : bool
        Plot each contender's J divided by the passive J [-] instead of J.

    Returns
    -------
    Figure
        An A4 landscape page.
    """
    what = "relative to passive" if relative else "cost J (log scale)"
    return _grid_figure(result, UNCERTAINTY_SWEEPS,
                        f"Parametric uncertainty on the training square road: {what}", relative,
                        log=not relative)


def plot_capacity(result: "SweepsResult", relative: bool = False) -> "Figure":
    """J against the valve limit ``x_v_max`` and the supply pressure ``P_s`` on the
    large square road (docs/sweeps.md, valve capacity).

    Parameters
    ----------
    result : SweepsResult
        From :func:`analysis.sweeps.run.run_sweeps`.
    relative : bool
        Plot each contender's J divided by the passive J [-] instead of J.

    Returns
    -------
    Figure
        An A4 landscape page.
    """
    what = "relative to passive" if relative else "cost J"
    return _grid_figure(result, CAPACITY_SWEEPS, f"Valve capacity: {what}", relative)


def _label(ax: Any, xlabel: str, ylabel: str, title: str) -> None:
    """Axis labels (with units), a small title, a light grid and the legend."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=9)
    ax.grid(True, alpha=0.3)
    _outside_legend(ax)


def _monte_carlo_boxes(ax: Any, result: "SweepsResult") -> None:
    """Box plots of J over the draws, with the draws themselves."""
    names = list(result.contenders)
    data = [result.J(MONTE_CARLO, n) for n in names]
    ax.boxplot([d[np.isfinite(d)] for d in data], tick_labels=names, whis=(5, 95))
    for k, (n, d) in enumerate(zip(names, data), 1):
        ok = np.isfinite(d)
        jitter = np.linspace(-0.12, 0.12, max(ok.sum(), 1))[:ok.sum()]
        ax.plot(k + jitter, d[ok], ls="none", marker=".", ms=4, alpha=0.6,
                color=_style(n)["color"],
                label=f"{n} ({ok.sum()} of {d.size}; {d.size - ok.sum()} rejected)")
    ax.set_yscale("log")
    _label(ax, "contender", "J [m^2] (log scale)",
           "J over the draws (box: quartiles, whiskers: 5-95 %)")


def _monte_carlo_ratios(ax: Any, result: "SweepsResult") -> None:
    """Histograms of the paired ratio J / J_passive on the same draw."""
    names = list(result.contenders)
    if "passive" in names:
        p = result.J(MONTE_CARLO, "passive")
        ratios = {n: result.J(MONTE_CARLO, n) / p for n in names if n != "passive"}
        ratios = {n: r[np.isfinite(r) & (r > 0)] for n, r in ratios.items()}
        every = np.concatenate([r for r in ratios.values()] + [np.array([1.0])])
        bins = np.geomspace(every.min() / 1.05, every.max() * 1.05, 30)
        for n, r in ratios.items():
            if r.size:
                ax.hist(r, bins=bins, alpha=0.6, label=f"{n} ({r.size} finite)",
                        color=_style(n)["color"])
        ax.axvline(1.0, color=CONTENDER_COLOURS["passive"], ls="--", label="passive")
        ax.set_xscale("log")
    _label(ax, "J / J_passive on the same draw [-] (log scale)", "number of draws [-]",
           "Paired ratio to the passive vehicle")


def plot_monte_carlo(result: "SweepsResult") -> "Figure":
    """Spread of J over the Monte Carlo draws: box plots and paired ratios.

    Parameters
    ----------
    result : SweepsResult
        From :func:`analysis.sweeps.run.run_sweeps`.

    Returns
    -------
    Figure
        An A4 landscape page.
    """
    fig = new_figure(A4_LANDSCAPE, layout="constrained")
    a1, a2 = fig.subplots(1, 2)
    _monte_carlo_boxes(a1, result)
    _monte_carlo_ratios(a2, result)
    fig.suptitle(result.spec(MONTE_CARLO).title, fontsize=10)
    return fig


def sweep_figures(result: "SweepsResult") -> list[tuple[str, "Figure"]]:
    """(page title, figure) of every plot the result supports, in report order.

    Parameters
    ----------
    result : SweepsResult
        From :func:`analysis.sweeps.run.run_sweeps`.

    Returns
    -------
    list of (str, Figure)
    """
    names = {s.name for s in result.specs}
    compared = "passive" in result.contenders and len(result.contenders) > 1
    figs: list[tuple[str, Any]] = []
    if names & set(FIG13_SWEEPS):
        figs.append(("Fig. 13 a-d: robustness sweeps", plot_fig13(result)))
        if compared:
            figs.append(("Fig. 13 a-d relative to passive", plot_fig13_relative(result)))
    if names & set(UNCERTAINTY_SWEEPS):
        figs.append(("Parametric uncertainty sweeps", plot_uncertainty(result)))
        if compared:
            figs.append(("Parametric uncertainty relative to passive",
                         plot_uncertainty(result, relative=True)))
    if MONTE_CARLO in names:
        figs.append(("Monte Carlo over combined uncertainty", plot_monte_carlo(result)))
    if names & set(CAPACITY_SWEEPS):
        figs.append(("Valve capacity sweeps", plot_capacity(result)))
        if compared:
            figs.append(("Valve capacity relative to passive", plot_capacity(result, True)))
    return figs
