"""PDF report of a tuning job: summary, convergence, training responses, ABCF vs passive.

:func:`report_pages` builds the pages (figures, no file written) and
:func:`write_report` writes them as one PDF (:func:`model.workbench.figures.write_pdf`).
Every page is a :class:`matplotlib.figure.Figure` built without pyplot.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from model.controllers.abcf import CONTROLLED_POINTS, TABLE3
from fuzzy.plots import plot_control_surface, plot_memberships
from model.workbench.figures import new_figure, text_page, write_pdf
from model.plots import plot_responses
from model.roads.profiles import TRAINING_FREQUENCY

from tuning.outcome import TuningJob, summary_text
from tuning.evaluation import cost_label
from tuning.tune import final_costs

__all__ = ["report_pages", "write_report", "plot_convergence", "plot_weights_history",
           "lqr_report_pages", "plot_training_periods", "plot_period_costs", "online_pages"]

_CONVERGENCE_CAPTION = (
    "Left: each colony's best cost so far, as ABC saw it (each candidate simulated with the "
    "other colonies' candidates of the same moment).\nRight: the last cycle's per-colony bests "
    "(circles) and the reported result, the five bests simulated together (stars); the "
    "controllers\ninteract, so the two differ.")


def plot_convergence(history: np.ndarray, ylabel: str, final: np.ndarray | None = None,
                     labels: tuple[str, ...] | None = None) -> Figure:
    """Best cost per cycle of each controller's colony, and the reported result.

    Parameters
    ----------
    history : ndarray, shape (cycles + 1, 5)
        Best cost so far per colony (:attr:`tuning.tune.TuningResult.history`).
    ylabel : str
        The cost's name and unit.
    final : ndarray, shape (5,), optional
        The cost of each controller with the five bests simulated together
        (:func:`tuning.tune.final_costs`): a second panel sets it beside the
        last row of ``history``, and a caption explains the difference.
    labels : tuple of str, optional
        Legend label of each column (default ``controller i (Pi)``); a column
        equal to an earlier one (left and right controllers of a symmetric
        run) is drawn dashed over it and labelled ``"... = k"``.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    fig = new_figure((8, 5.5), layout="constrained")
    if final is None:
        ax = fig.subplots()
    else:
        ax, side = fig.subplots(1, 2, width_ratios=(3, 1))
    cycles = np.arange(history.shape[0])
    n = history.shape[1]
    for i in range(n):
        label = labels[i] if labels else f"controller {i + 1} (P{i + 1})"
        same = [j for j in range(i) if np.array_equal(history[:, j], history[:, i])]
        if same:  # drawn dashed over the equal curve, which stays visible between the dashes
            ax.plot(cycles, history[:, i], marker="o", ms=3, color=f"C{i}", ls=(0, (4, 4)),
                    label=f"{label} = {same[0] + 1}")
        else:
            ax.plot(cycles, history[:, i], marker="o", ms=3, color=f"C{i}", label=label)
    ax.set_xlabel("cycle (0 = initial population)")
    ax.set_ylabel(ylabel)
    ax.set_title("ABC convergence: best cost so far per colony")
    ax.grid(True, alpha=0.3)
    if final is not None:
        x = np.arange(1, n + 1)
        colours = [f"C{i}" for i in range(n)]
        for i in range(n):
            side.plot([x[i], x[i]], [history[-1, i], final[i]], color=colours[i], lw=0.8)
        side.scatter(x, history[-1], marker="o", s=25, c=colours)
        side.scatter(x, final, marker="*", s=110, c=colours, edgecolors="k", linewidths=0.6)
        # legend entries in grey: the colour is the controller's, as on the left
        ax.plot([], [], ls="none", marker="o", ms=5, color="0.5",
                label="colony best after the last cycle")
        ax.plot([], [], ls="none", marker="*", ms=10, mec="k", mew=0.6, color="0.5",
                label="reported: the five bests simulated together")
        side.set_xticks(x, [lab.split(" ")[0] for lab in labels] if labels
                        else [f"P{i}" for i in x])
        side.set_xlim(0.4, n + 0.6)
        side.set_xlabel("controller")
        side.set_title("after the last cycle", fontsize=10)
        side.grid(True, alpha=0.3)
    fig.legend(loc="outside lower center", ncol=3, fontsize=8)
    if final is not None:  # the caption, above the panels (constrained layout keeps it clear)
        fig.suptitle(_CONVERGENCE_CAPTION, x=0.02, ha="left", fontsize=7.5)
    return fig


def report_pages(job: "TuningJob", summary: str | None = None) -> list[Figure]:
    """The pages of the tuning report of ``job``, in order.

    Summary text; convergence (per-colony bests and the reported result);
    the displacements at P1..P5 and Pc with the best centres after the first
    and after the last cycle, with the passive vehicle and the road height
    (the paper's Figs 5-10 analogue; for an online training, :func:`online_pages`
    instead: the period costs and the first and last seven training periods);
    ABCF vs passive on the training road
    (Figs 11 and 12 analogue); the tuned output sets of controller 1 (Fig. 4
    analogue) and its control surface over the physical error and rate.

    Parameters
    ----------
    job : TuningJob
        A finished job (:func:`tuning.job.run_job`).
    summary : str, optional
        The summary text (default :func:`tuning.outcome.summary_text` of ``job``).

    Returns
    -------
    list of Figure
    """
    if job.settings.controller == "lqr":
        return lqr_report_pages(job, summary_text(job) if summary is None else summary)
    result, loop, settings = job.result, job.loop, job.settings.closed_loop
    summary = summary_text(job) if summary is None else summary
    passive = loop.passive_response()
    last = loop.simulate(result.centres)
    pages = [
        text_page("ABCF tuning summary", summary),
        plot_convergence(result.history, cost_label(job.settings.objective, job.settings.cost),
                         final_costs(result)),
    ]
    online = getattr(job, "online", None)
    if online is not None:  # the online training: its own Figs 5-10 analogues
        pages += online_pages(online, cost_label(job.settings.objective))
    else:
        first = loop.simulate(result.best_per_cycle[min(1, len(result.best_per_cycle) - 1)])
        pages.append(plot_responses(
            {"passive": passive, "best after cycle 1": first, "best after last cycle": last},
            CONTROLLED_POINTS + ("z_c",), road=loop.road,
            title="Training road: displacement at P1..P5 and Pc, first vs last cycle "
                  "(Figs 5-10 analogue)"))
    pages += [
        plot_responses({"passive": passive, "ABCF (tuned)": last,
                        "ABCF (paper's Table 3)": loop.simulate(TABLE3)}, road=loop.road,
                       title="ABCF vs passive on the training square road "
                             "(Figs 11 and 12 analogue)"),
    ]
    fig = plot_memberships(result.centres[0])
    fig.suptitle("Controller 1 (P1): tuned output membership functions (Fig. 4 analogue)")
    pages.append(fig)
    fig = plot_control_surface(result.centres[0], settings=settings.fuzzy,
                               gains=(settings.gain_e, settings.gain_de), kind="contour")
    fig.suptitle("Controller 1 (P1): control surface u(e, de) of the tuned centres")
    pages.append(fig)
    return pages


_POINT_LABELS = ("P1 (z_s1)", "P2 (z_s2)", "P3 (z_s3)", "P4 (z_s4)", "P5 (seat, z_us5)",
                 "Pc (centre, z_c)")


def plot_training_periods(record, j: int, figure: int | None = None) -> Figure:
    """Displacement at one point in the first and the last training periods (Figs 5-10).

    Parameters
    ----------
    record : OnlineRecord
        :attr:`tuning.outcome.TuningJob.online`.
    j : int
        Index into :data:`tuning.online.TRACE_OUTPUTS` (0..4: P1..P5, 5: Pc).
    figure : int, optional
        The paper's figure number, for the title.

    Returns
    -------
    Figure
        Panel (a) the first periods, (b) the last: ABCF during the online
        training, the passive vehicle over the same periods and the road
        height, each with its own legend entry [mm against s].
    """
    period = 1.0 / TRAINING_FREQUENCY
    fig = new_figure((8.27, 6.5), layout="constrained")
    axes = fig.subplots(2, 1)
    for ax, (tag, traces, passive) in zip(axes, (("a", record.first, record.passive_first),
                                                 ("b", record.last, record.passive_last))):
        if not traces:
            ax.set_visible(False)
            continue
        ks = [k for k, _ in traces]
        t = np.concatenate([k * period + record.t for k in ks])
        ax.plot(t, 1e3 * np.concatenate([tr[:, j] for _, tr in traces]), color="C0", lw=1.0,
                label="ABCF during the online training (eq. 19)")
        ax.plot(t, 1e3 * np.concatenate([p[:, j] for p in passive]), color="C1", lw=0.9,
                ls="--", label="passive vehicle")
        ax.plot(t, 1e3 * np.tile(record.road, len(ks)), color="0.45", lw=0.8, ls=":",
                label="road height")
        for k in ks[1:]:
            ax.axvline(k * period, color="0.85", lw=0.6, zorder=0)
        which = "first" if tag == "a" else "last"
        ax.set_title(f"({tag}) {which} {len(ks)} training periods (periods {ks[0] + 1}-"
                     f"{ks[-1] + 1} of {record.periods})", fontsize=10)
        ax.set_xlabel("time in the training [s]")
        ax.set_ylabel(f"{_POINT_LABELS[j]} [mm]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=7.5, ncol=3, framealpha=0.9)
    title = f"Vertical displacement at {_POINT_LABELS[j].split()[0]} during the online training"
    fig.suptitle(title + (f" (Fig. {figure} analogue)" if figure else ""), fontsize=11)
    return fig


def plot_period_costs(record, ylabel: str) -> Figure:
    """Each training period's cost per controller, and the centres eq. (19) moved.

    Parameters
    ----------
    record : OnlineRecord
        The online training's record (:attr:`TuningJob.online`).
    ylabel : str
        The cost's name and unit.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    fig = new_figure((8.27, 6.0), layout="constrained")
    ax, bx = fig.subplots(2, 1, sharex=True, height_ratios=(3, 1))
    k = np.arange(1, record.periods + 1)
    for i in range(record.period_cost.shape[1]):
        ax.semilogy(k, record.period_cost[:, i], lw=0.7, color=f"C{i}",
                    label=f"controller {i + 1} (P{i + 1})")
    ax.set_ylabel(ylabel + " of the period")
    ax.set_title("Online training: the cost of every training period (one per ABC "
                 "evaluation)", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7.5, ncol=3)
    bx.step(k, record.active_count, where="mid", color="0.3", lw=0.8)
    bx.set_ylabel("centres moved\n(of 35)", fontsize=8)
    bx.set_xlabel("training period")
    bx.grid(True, alpha=0.3)
    return fig


def online_pages(record, ylabel: str) -> list[Figure]:
    """The online training's pages: period costs, then Figs 5-10 analogues (P1..P5, Pc).

    Parameters
    ----------
    record : OnlineRecord
        The online training's record (:attr:`TuningJob.online`).
    ylabel : str
        The cost's name and unit.

    Returns
    -------
    list of matplotlib.figure.Figure
        The pages.
    """
    return [plot_period_costs(record, ylabel)] + [
        plot_training_periods(record, j, figure=5 + j) for j in range(len(_POINT_LABELS))]


def plot_weights_history(best_per_cycle: np.ndarray, names: tuple[str, ...],
                         bounds: np.ndarray) -> Figure:
    """The best LQR weights (log10 of the largest acceptable values) after each cycle.

    Parameters
    ----------
    best_per_cycle : ndarray, shape (cycles + 1, n)
        Best decision vector after initialisation and each cycle (log10, SI units).
    names : tuple of str
        The tuned weights (:attr:`tuning.lqr_loop.LQRTuningSettings.names`).
    bounds : ndarray, shape (n, 2)
        Their log10 bounds, drawn as the ends of each panel's axis.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    best = np.atleast_2d(np.asarray(best_per_cycle, float))
    n = len(names)
    cols = 3
    rows = -(-n // cols)
    fig = new_figure((8.27, 2.0 * rows + 1.2), layout="constrained")
    axes = np.atleast_2d(fig.subplots(rows, cols, squeeze=False))
    cycles = np.arange(best.shape[0])
    for j, ax in enumerate(axes.ravel()):
        if j >= n:
            ax.set_visible(False)
            continue
        ax.plot(cycles, best[:, j], marker="o", ms=2.5, color=f"C{j % 10}")
        ax.set_ylim(bounds[j, 0], bounds[j, 1])
        ax.set_title(f"log10 {names[j]}", fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.tick_params(labelsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("cycle", fontsize=8)
    fig.suptitle("LQR tuning: best weights after each cycle (log10 of the largest acceptable "
                 "value, SI units; axis = bounds)", fontsize=10)
    return fig


def lqr_report_pages(job: "TuningJob", summary: str) -> list[Figure]:
    """The pages of the report of an LQR tuning job: summary, convergence, weights, responses.

    Parameters
    ----------
    job : TuningJob
        A finished LQR tuning job.
    summary : str
        The summary text of the first page.

    Returns
    -------
    list of matplotlib.figure.Figure
        The pages, in order.
    """
    from model.controllers.lqr_weights import LQRWeights

    result, loop = job.result, job.loop
    passive = loop.passive_response()
    tuned = loop.simulate(result.best_per_cycle[-1])
    first = loop.simulate(result.best_per_cycle[min(1, len(result.best_per_cycle) - 1)])
    bryson = loop.simulate(LQRWeights())
    st = job.settings.lqr
    return [
        text_page("LQR tuning summary", summary),
        plot_convergence(result.history[:, :1], cost_label(job.settings.objective, job.settings.cost)
                         + " (mean of the five points)", final_costs(result)[:1],
                         labels=("LQR (one colony, mean of P1..P5)",)),
        plot_weights_history(result.best_per_cycle, st.names, st.bounds),
        plot_responses({"passive": passive, "LQR best after cycle 1": first,
                        "LQR best after last cycle": tuned},
                       CONTROLLED_POINTS + ("z_c",), road=loop.road,
                       title="Training road: displacement at P1..P5 and Pc, first vs last cycle"),
        plot_responses({"passive": passive, "LQR (tuned)": tuned, "LQR (Bryson weights)": bryson},
                       road=loop.road, title="Tuned vs Bryson LQR vs passive on the training "
                                             f"square road (force bound +-{st.force_bound:g} N)"),
    ]


def write_report(path: str | Path, job: "TuningJob", summary: str | None = None) -> Path:
    """Write the tuning report of ``job`` as a PDF, atomically; returns the path.

    Parameters
    ----------
    path : str or Path
        The PDF file.
    job : TuningJob
        A finished job (:func:`tuning.job.run_job`).
    summary : str, optional
        The summary text (default :func:`tuning.outcome.summary_text` of ``job``).

    Returns
    -------
    Path
        ``path``.
    """
    return write_pdf(path, report_pages(job, summary),
                     metadata={"Title": ("LQR" if job.settings.controller == "lqr" else "ABCF")
                               + " tuning report",
                               "Subject": job.result.message})
