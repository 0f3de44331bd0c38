"""The paper's Figs 1-3 drawn by code: the vehicle, the fuzzy controller, the ABCF loop.

Each function returns an A4-landscape :class:`matplotlib.figure.Figure` made by
:func:`model.workbench.figures.new_figure` (no pyplot). The vehicle is drawn from the
parameters it is given (arms ``l1``, ``l2``, ``l_s``, half-track ``b`` and the
seat's lateral offset ``b_s``, to scale), so a changed vehicle is drawn as it
is simulated. ``python -m analysis.diagrams --out DIR`` writes them as PNG and
PDF (:mod:`analysis.diagrams.cli`); the analysis report starts with them
(:mod:`analysis.reporting`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from model.workbench.figures import A4_LANDSCAPE, new_figure
from model.parameters import Parameters

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["vehicle_figure", "fuzzy_figure", "loop_figure", "diagram_figures"]

_BOX = dict(boxstyle="round,pad=0.4", fc="#eef3fa", ec="0.25", lw=1.0)
_ARROW = dict(arrowstyle="-|>", lw=1.1, color="0.15", shrinkA=2, shrinkB=2)


def _box(ax: "Axes", x: float, y: float, text: str, **kw) -> None:
    ax.text(x, y, text, ha="center", va="center", fontsize=kw.pop("fontsize", 9),
            bbox={**_BOX, **kw.pop("bbox", {})}, **kw)


def _arrow(ax: "Axes", a: tuple[float, float], b: tuple[float, float], text: str = "",
           offset: tuple[float, float] = (0.0, 0.012), **kw) -> None:
    ax.annotate("", xy=b, xytext=a, arrowprops={**_ARROW, **kw})
    if text:
        ax.text((a[0] + b[0]) / 2 + offset[0], (a[1] + b[1]) / 2 + offset[1], text,
                ha="center", va="bottom", fontsize=8)


def _spring(ax: "Axes", x: float, y0: float, y1: float, width: float, label: str = "",
            turns: int = 5) -> None:
    """A zig-zag spring from (x, y0) up to (x, y1)."""
    import numpy as np
    n = 2 * turns
    ys = np.linspace(y0, y1, n + 3)
    xs = np.r_[x, x + width * np.tile([-1, 1], n // 2 + 1)[:n + 1], x]
    ax.plot(xs, ys, color="0.2", lw=0.9)
    if label:
        ax.text(x - 1.6 * width, (y0 + y1) / 2, label, ha="right", va="center", fontsize=7)


def _damper(ax: "Axes", x: float, y0: float, y1: float, width: float, label: str = "") -> None:
    """A dashpot from (x, y0) up to (x, y1)."""
    mid = (y0 + y1) / 2
    ax.plot([x, x], [y0, mid + 0.15 * (y1 - y0)], color="0.2", lw=0.9)
    ax.plot([x - width, x - width, x + width, x + width],
            [mid + 0.25 * (y1 - y0), mid - 0.1 * (y1 - y0), mid - 0.1 * (y1 - y0),
             mid + 0.25 * (y1 - y0)], color="0.2", lw=0.9)
    ax.plot([x - 0.7 * width, x + 0.7 * width], [mid + 0.15 * (y1 - y0)] * 2, color="0.2",
            lw=1.4)
    ax.plot([x, x], [mid + 0.15 * (y1 - y0), y1], color="0.2", lw=0.9)
    if label:
        ax.text(x + 1.6 * width, (y0 + y1) / 2, label, ha="left", va="center", fontsize=7)


def _actuator(ax: "Axes", x: float, y0: float, y1: float, width: float, label: str) -> None:
    """A hydraulic actuator (a cylinder and its rod) from (x, y0) up to (x, y1)."""
    from matplotlib.patches import Rectangle
    h = y1 - y0
    ax.add_patch(Rectangle((x - width, y0 + 0.15 * h), 2 * width, 0.45 * h, fc="#f6e3c8",
                           ec="0.25", lw=0.9))
    ax.plot([x, x], [y0, y0 + 0.15 * h], color="0.2", lw=0.9)
    ax.plot([x, x], [y0 + 0.45 * h, y1], color="0.2", lw=1.6)
    ax.text(x, y0 + 0.37 * h, label, ha="center", va="center", fontsize=6.5)


def _corner(ax: "Axes", x: float, y_body: float, y_wheel: float, y_road: float, i: int,
            w: float) -> None:
    """Suspension, wheel mass and tyre of corner ``i`` below the body at ``x``."""
    from matplotlib.patches import Rectangle
    _spring(ax, x - 2.2 * w, y_wheel + 0.6 * w, y_body, 0.5 * w, f"k_s{i}")
    _damper(ax, x, y_wheel + 0.6 * w, y_body, 0.45 * w)
    _actuator(ax, x + 2.2 * w, y_wheel + 0.6 * w, y_body, 0.5 * w, f"F{i}")
    ax.text(x - 0.6 * w, y_wheel + 0.75 * w, f"c_s{i}", fontsize=7, ha="right")
    ax.add_patch(Rectangle((x - 3 * w, y_wheel - 0.6 * w), 6 * w, 1.2 * w, fc="#d9d9d9",
                           ec="0.25", lw=0.9))
    ax.text(x, y_wheel, f"M_us{i}", ha="center", va="center", fontsize=7)
    ax.annotate("", xy=(x + 3.6 * w, y_wheel + 0.9 * w), xytext=(x + 3.6 * w, y_wheel),
                arrowprops=dict(arrowstyle="-|>", lw=0.8))
    ax.text(x + 3.8 * w, y_wheel + 0.4 * w, f"z_us{i}", fontsize=7, va="center")
    _spring(ax, x - 0.9 * w, y_road, y_wheel - 0.6 * w, 0.45 * w, f"k_t{i}", turns=3)
    _damper(ax, x + 0.9 * w, y_road, y_wheel - 0.6 * w, 0.4 * w, f"c_t{i}")
    ax.plot([x - 3.4 * w, x + 3.4 * w], [y_road, y_road], color="0.3", lw=1.2)
    ax.text(x, y_road - 0.5 * w, f"road z_r{i}", ha="center", va="top", fontsize=7)


def _view(ax: "Axes", left: float, right: float, seat: float, labels: tuple[str, str],
          angle: str, seat_label: str, corners: tuple[int, int], w: float) -> None:
    """One view of the body (side or front), ``left``/``right`` the corner positions and
    ``seat`` the seat's position from the centre of gravity [m]."""
    from matplotlib.patches import Rectangle
    y_body, y_wheel, y_road = 1.0, 0.35, 0.0
    span = right - left
    ax.add_patch(Rectangle((left - 0.12 * span, y_body), 1.24 * span, 0.22, fc="#cfe0f3",
                           ec="0.2", lw=1.1))
    ax.plot(0, y_body + 0.11, "o", color="k", ms=4)
    ax.text(0.03 * span, y_body + 0.13, "CG, z_c, " + angle, fontsize=8)
    for x, i, lab in ((left, corners[0], labels[0]), (right, corners[1], labels[1])):
        _corner(ax, x, y_body, y_wheel, y_road, i, w)
        ax.text(x, y_body + 0.25, lab, ha="center", fontsize=7.5)  # two lines: clear of the seat
    # the seat on its own suspension above the body
    y_seat = y_body + 0.62
    _spring(ax, seat - 1.2 * w, y_body + 0.22, y_seat - 0.08, 0.4 * w)
    _damper(ax, seat + 0.1 * w, y_body + 0.22, y_seat - 0.08, 0.35 * w)
    _actuator(ax, seat + 1.4 * w, y_body + 0.22, y_seat - 0.08, 0.4 * w, "F5")
    ax.add_patch(Rectangle((seat - 2.2 * w, y_seat - 0.08), 4.4 * w, 0.16, fc="#f3d9d9",
                           ec="0.2", lw=0.9))
    ax.text(seat, y_seat + 0.12, "M_us5 (seat + passenger), z_us5", ha="center",
            va="bottom", fontsize=7)
    ax.text(seat + 2.4 * w, y_body + 0.4, seat_label, fontsize=7, va="center")
    # arms, to scale
    y_dim = -0.28
    for x0, x1, lab in ((left, 0.0, labels[0].split("\n")[-1]), (0.0, right,
                                                               labels[1].split("\n")[-1])):
        ax.annotate("", xy=(x1, y_dim), xytext=(x0, y_dim),
                    arrowprops=dict(arrowstyle="<->", lw=0.8))
        ax.text((x0 + x1) / 2, y_dim - 0.03, lab.strip(), ha="center", va="top", fontsize=7.5)
    ax.set_xlim(left - 0.35 * span, right + 0.35 * span)
    ax.set_ylim(-0.45, 1.9)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.axis("off")


def vehicle_figure(parameters: Parameters | None = None) -> "Figure":
    """Fig. 1 analogue: the 8-DOF vehicle with the passenger seat, side and front views.

    Parameters
    ----------
    parameters : Parameters, optional
        The vehicle drawn (default: the paper's); the arms ``l1``, ``l2``,
        ``l_s``, the half-track ``b`` and the seat offset ``b_s`` [m] to scale.

    Returns
    -------
    Figure
        A4 landscape.
    """
    p = (parameters or Parameters()).to_flat()
    fig = new_figure(A4_LANDSCAPE, layout="constrained")
    side, front = fig.subplots(1, 2, width_ratios=[1.35, 1.0])
    _view(side, -p["l1"], p["l2"], p["l_s"],
          (f"front (P1, P2)\nl1 = {p['l1']:g} m", f"rear (P3, P4)\nl2 = {p['l2']:g} m"),
          "pitch eta", f"seat: l_s = {p['l_s']:g} m behind the CG", (1, 3),
          0.045 * (p["l1"] + p["l2"]))
    side.set_title("side view, front to the left (pitch)", fontsize=10)
    _view(front, -p["b"] / 2, p["b"] / 2, -p["b_s"],
          (f"left (P1, P3)\nb/2 = {p['b'] / 2:g} m", f"right (P2, P4)\nb/2 = {p['b'] / 2:g} m"),
          "roll alpha", f"seat: b_s = {p['b_s']:g} m left", (1, 2), 0.06 * p["b"])
    front.set_title("rear view, left to the left (roll)", fontsize=10)
    fig.suptitle("Fig. 1 analogue: full-vehicle model with passenger seat, 8 DOF (z_c, alpha, "
                 "eta, z_us1..4, z_us5) and five hydraulic actuators F1..F5;\nbody points "
                 "P1..P4 above the wheels, P5 under the seat; arms to scale (docs/model.md, "
                 "eqs 8-9)", fontsize=10)
    return fig


def fuzzy_figure() -> "Figure":
    """Fig. 2 analogue: one Mamdani fuzzy controller (docs/fuzzy.md).

    Returns
    -------
    Figure
        A4 landscape.
    """
    fig = new_figure(A4_LANDSCAPE)
    ax = fig.add_axes((0.02, 0.05, 0.96, 0.85))
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.axis("off")
    _box(ax, 0.07, 0.68, "error e [m]\n(e = 0 - z)")
    _box(ax, 0.07, 0.38, "error rate\nde/dt [m/s]")
    _box(ax, 0.21, 0.68, "gain g_e\n[1/m]")
    _box(ax, 0.21, 0.38, "gain g_de\n[s/m]")
    _box(ax, 0.40, 0.53, "fuzzification\n7 triangular sets per input\nNB NM NS ZE PS PM PB\n"
                         "on [-1, 1], saturated outside")
    _box(ax, 0.62, 0.53, "rule base\n49 rules (Table 1)\nAND: min or product\n"
                         "implication: min or product")
    _box(ax, 0.83, 0.53, "defuzzification\ncentre of gravity (eq. 11)\nor mean of maximum "
                         "(eq. 12)\n7 output centres c1..c7 [N]")
    _box(ax, 0.83, 0.18, "force command u [N]\n(to the force-tracking law,\nor x the valve gain)")
    _box(ax, 0.62, 0.85, "output centres c1..c7: tuned by ABC (Fig. 3)", bbox={"fc": "#fdf1d6"})
    _arrow(ax, (0.12, 0.68), (0.165, 0.68))
    _arrow(ax, (0.12, 0.38), (0.165, 0.38))
    _arrow(ax, (0.255, 0.68), (0.31, 0.58))
    _arrow(ax, (0.255, 0.38), (0.31, 0.48))
    _arrow(ax, (0.49, 0.53), (0.545, 0.53))
    ax.text(0.517, 0.40, "7 + 7\nmemberships", ha="center", va="top", fontsize=8)
    _arrow(ax, (0.695, 0.53), (0.74, 0.53))
    ax.text(0.717, 0.40, "49 rule\nstrengths", ha="center", va="top", fontsize=8)
    _arrow(ax, (0.83, 0.45), (0.83, 0.25))
    _arrow(ax, (0.70, 0.83), (0.83, 0.61))
    fig.suptitle("Fig. 2 analogue: the Mamdani fuzzy controller of each controlled point "
                 "(fuzzy/controller.py; a CasADi function compiled with the plant)", fontsize=10)
    return fig


def loop_figure() -> "Figure":
    """Fig. 3 analogue: the ABCF loop (the five controllers, the plant, the colony).

    Returns
    -------
    Figure
        A4 landscape.
    """
    fig = new_figure(A4_LANDSCAPE)
    ax = fig.add_axes((0.02, 0.05, 0.96, 0.85))
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.axis("off")
    _box(ax, 0.08, 0.55, "road z_r1..4\n(training: 1 cm,\n0.3334 Hz square)\ntorques T_x, T_y")
    _box(ax, 0.50, 0.55, "8-DOF nonlinear vehicle\nsprings, dampers, tyres (lift-off)\n"
                         "bump stops, relief valves\n5 hydraulic actuators with friction\n"
                         "(model/, compiled C, RK4 1 ms)")
    _box(ax, 0.86, 0.55, "displacements\nz_s1..z_s4 (P1..P4)\nz_us5 (seat)")
    _box(ax, 0.50, 0.20, "5 fuzzy controllers (Fig. 2)\none per point, inputs e = -z, de/dt\n"
                         "(left = right and odd centres\nin the main job)")
    _box(ax, 0.50, 0.88, "Artificial Bee Colony (tuning/optimisers/colony.py)\nemployed, onlooker, scout "
                         "bees; FS 20, MCN 30\nmoves the output centres c1..c7 of each "
                         "controller", bbox={"fc": "#fdf1d6"})
    _box(ax, 0.86, 0.88, "cost per controller:\nISE of its point over the\n9 s training road, "
                         "/ passive", bbox={"fc": "#fdf1d6"})
    _arrow(ax, (0.15, 0.55), (0.37, 0.55))
    ax.text(0.20, 0.565, "z_r, T", ha="center", va="bottom", fontsize=8)
    _arrow(ax, (0.63, 0.55), (0.79, 0.55), "z")
    _arrow(ax, (0.86, 0.47), (0.63, 0.22))
    ax.text(0.80, 0.33, "e = 0 - z, de/dt", ha="left", va="center", fontsize=8)
    _arrow(ax, (0.45, 0.255), (0.45, 0.455))
    ax.text(0.44, 0.355, "F_d1..5", ha="right", va="center", fontsize=8)
    _arrow(ax, (0.86, 0.63), (0.86, 0.80))
    _arrow(ax, (0.79, 0.88), (0.64, 0.88), "fitness 1/(1+f)")
    ax.plot([0.36, 0.28, 0.28], [0.88, 0.88, 0.20], color="0.15", lw=1.1)
    _arrow(ax, (0.28, 0.20), (0.37, 0.20))
    ax.text(0.27, 0.72, "centres\nc1..c7", ha="right", va="center", fontsize=8)
    fig.suptitle("Fig. 3 analogue: the ABCF scheme: each candidate set of centres is scored by "
                 "a closed-loop run on the training road (docs/tuning.md)", fontsize=10)
    return fig


def diagram_figures(parameters: Parameters | None = None) -> list[tuple[str, "Figure"]]:
    """Figs 1-3 in order.

    Parameters
    ----------
    parameters : Parameters, optional
        The vehicle of Fig. 1 (default: the paper's).

    Returns
    -------
    list of (str, Figure)
        ``("fig1_vehicle", ...)``, ``("fig2_fuzzy", ...)``, ``("fig3_abcf_loop", ...)``.
    """
    return [("fig1_vehicle", vehicle_figure(parameters)), ("fig2_fuzzy", fuzzy_figure()),
            ("fig3_abcf_loop", loop_figure())]
