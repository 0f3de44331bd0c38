"""PDF report of a tuning run: convergence, training responses, ABCF vs passive."""

from __future__ import annotations

import io
from pathlib import Path
from typing import Mapping

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.backends.backend_pdf import PdfPages  # noqa: E402

from model.files import atomic_write_bytes  # noqa: E402
from model.plots import plot_responses  # noqa: E402
from model.simulation import SimulationResult  # noqa: E402

from fuzzy.plots import plot_control_surface, plot_memberships  # noqa: E402

from fuzzy.abcf import CONTROLLED_POINTS, ClosedLoopSettings  # noqa: E402

__all__ = ["write_report", "plot_convergence", "format_centres_table"]


def format_centres_table(centres: np.ndarray, reference: np.ndarray | None = None) -> str:
    """Centres in the layout of the paper's Table 3 (rows c1..c7, columns controllers)."""
    lines = ["Center " + "".join(f"{'Controller ' + str(i + 1):>14s}" for i in range(5))]
    for k in range(centres.shape[1]):
        lines.append(f"c{k + 1:<6d}" + "".join(f"{centres[i, k]:14.4f}" for i in range(5)))
        if reference is not None:
            lines.append(f"{'(paper)':7s}" + "".join(f"{reference[i, k]:14.4f}" for i in range(5)))
    return "\n".join(lines)


def plot_convergence(history: np.ndarray, ylabel: str) -> plt.Figure:
    """Best cost per cycle of each controller's colony."""
    fig, ax = plt.subplots(figsize=(8, 4.5))
    cycles = np.arange(history.shape[0])
    for i in range(history.shape[1]):
        label = f"controller {i + 1} ({'P' + str(i + 1)})"
        ax.plot(cycles, history[:, i], marker="o", ms=3, label=label)
    ax.set_xlabel("cycle (0 = initial population)")
    ax.set_ylabel(ylabel)
    ax.set_title("ABC convergence: best cost so far per colony")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    return fig


def _text_page(lines: str, title: str) -> plt.Figure:
    fig = plt.figure(figsize=(8.27, 11.69))
    fig.text(0.06, 0.96, title, fontsize=14, weight="bold", va="top")
    fig.text(0.06, 0.92, lines, family="monospace", fontsize=7.5, va="top")
    return fig


def write_report(path: str | Path, summary_text: str, history: np.ndarray, ylabel: str,
                 first: SimulationResult, last: SimulationResult,
                 comparison: Mapping[str, SimulationResult], centres: np.ndarray | None = None,
                 settings: ClosedLoopSettings | None = None) -> Path:
    """Write the tuning report PDF atomically.

    Pages: summary text; convergence; responses with the best centres after
    the first and after the last cycle (the paper's Figs 5-10 analogue);
    ABCF vs passive on the training road (Figs 11 and 12 analogue); with
    ``centres`` (5, 7) [N], the tuned output sets of controller 1 (Fig. 4
    analogue) and its control surface over the physical error and rate.
    """
    extra = []
    if centres is not None:
        settings = settings or ClosedLoopSettings()
        fig = plot_memberships(centres[0])
        fig.suptitle("Controller 1 (P1): tuned output membership functions (Fig. 4 analogue)")
        extra.append(fig)
        fig = plot_control_surface(centres[0], settings=settings.fuzzy,
                                   gains=(settings.gain_e, settings.gain_de), kind="contour")
        fig.suptitle("Controller 1 (P1): control surface u(e, de) of the tuned centres")
        extra.append(fig)
    buf = io.BytesIO()
    with PdfPages(buf) as pdf:
        for fig in (
            _text_page(summary_text, "ABCF tuning summary"),
            plot_convergence(history, ylabel),
            plot_responses({"best after cycle 1": first, "best after last cycle": last},
                           CONTROLLED_POINTS + ("z_c",),
                           title="Training road: displacement at P1..P5 and Pc, first vs last "
                                 "cycle (Figs 5-10 analogue)"),
            plot_responses(comparison, title="ABCF vs passive on the training square road "
                                             "(Figs 11 and 12 analogue)"),
            *extra,
        ):
            pdf.savefig(fig)
            plt.close(fig)
    return atomic_write_bytes(path, buf.getvalue())
