"""The seeds-level report (``seeds_report.pdf``): spread of the reductions and of the centres.

:func:`seeds_summary_text` is the text the command prints and the first page
shows; :func:`plot_reduction_spread` the ISE and peak reduction of every
evaluated output over the seeds (mean with a standard-deviation error bar,
the min-max range, each seed a dot, the paper's Table 3 in the same loop a
cross); :func:`plot_centre_spread` each controller's centres over the seeds
(mean, std, min-max, Table 3). For a tuned LQR's seeds the reference in the
same loop is the hand-set Bryson LQR and :func:`plot_weight_spread` shows
the log10 weights in place of the centres. Built on
:class:`matplotlib.figure.Figure` without pyplot.
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np
from matplotlib.figure import Figure

from model.controllers.abcf import TABLE3
from fuzzy.rules import SET_NAMES
from model.workbench.figures import A4_PORTRAIT, new_figure, pdf_bytes, text_page

from tuning.results import AbcResult, LqrResult

__all__ = ["seeds_summary_text", "plot_reduction_spread", "plot_centre_spread",
           "plot_weight_spread", "seeds_report_pages", "seeds_report_bytes"]


def _is_lqr(record: Mapping[str, Any]) -> bool:
    return record.get("controller", "abcf") == "lqr"


def _reference(record: Mapping[str, Any]) -> tuple[str, dict]:
    """Label and per-output reductions of the reference in the same loop (Table 3 / Bryson)."""
    if _is_lqr(record):
        return "Bryson", dict(record.get("bryson_in_this_loop") or {})
    return "Table 3", dict(record.get("paper_table3_in_this_loop") or {})


def seeds_summary_text(record: Mapping[str, Any]) -> str:
    """Per output: ISE and peak reduction over the seeds, mean +- std [min, max], in %.

    Parameters
    ----------
    record : dict
        A ``seeds_summary.json`` (:func:`tuning.seeds.summary.seeds_record`).

    Returns
    -------
    str
        The summary, several lines.
    """
    seeds = record.get("seeds_with_result", [])
    ref, t3 = _reference(record)
    lines = [f"Seeds with a result: {', '.join(map(str, seeds)) or 'none'}"
             + (f"; without a finite cost: {', '.join(map(str, record['failed_seeds']))}"
                if record.get("failed_seeds") else ""),
             ("Tuned LQR: improvement over passive on the training road;" if _is_lqr(record)
              else "Improvement over passive on the training road, the five bests together;"),
             "mean +- sample std over the seeds [min, max]; "
             + ("Bryson = the hand-set Bryson weights in the same loop." if _is_lqr(record)
                else "Table 3 = the paper's centres in the same loop."), "",
             f"{'output':8s} {'ISE red. [%]':>30s} {'peak red. [%]':>30s} {ref + ' ISE':>12s}"]
    for name, m in (record.get("outputs") or {}).items():
        cells = []
        for key in ("ise_reduction", "peak_reduction"):
            st = m[key]
            cells.append(f"{100 * st['mean']:7.1f} +- {100 * st['std']:5.1f} "
                         f"[{100 * st['min']:6.1f}, {100 * st['max']:6.1f}]")
        paper = t3.get(name, {}).get("ise_reduction")
        lines.append(f"{name:8s} {cells[0]:>30s} {cells[1]:>30s} "
                     + (f"{100 * paper:11.1f}%" if paper is not None else ""))
    rest = record.get("rest_offset") or {}
    if rest:
        lines += ["", "Rest offset after 5 s on a flat road [mm], mean +- std [min, max]:"]
        for name, st in rest.items():
            lines.append(f"  {name:6s} {1e3 * st['mean']:8.3f} +- {1e3 * st['std']:6.3f} "
                         f"[{1e3 * st['min']:8.3f}, {1e3 * st['max']:8.3f}]")
    c = record.get("centres")
    if c:
        lines += ["", "Centres [N], mean +- std over the seeds (rows c1..c7, columns controllers "
                      "1..5):"]
        mean, std = np.asarray(c["mean"]), np.asarray(c["std"])
        lines.append("      " + "".join(f"{'controller ' + str(i + 1):>20s}"
                                        for i in range(mean.shape[0])))
        for k in range(mean.shape[1]):
            lines.append(f"  c{k + 1}  " + "".join(f"{mean[i, k]:10.1f} +- {std[i, k]:6.1f}"
                                                   for i in range(mean.shape[0])))
    w = record.get("lqr_log10_weights")
    if w:
        lines += ["", "Tuned LQR weights, log10 of the largest acceptable value (m, rad, m/s^2, N), "
                      "mean +- std [min, max]:"]
        for name, st in w.items():
            lines.append(f"  {name:9s} {st['mean']:7.3f} +- {st['std']:6.3f} "
                         f"[{st['min']:7.3f}, {st['max']:7.3f}]")
        if record.get("force_bound_N") is not None:
            lines.append(f"  forces within +-{record['force_bound_N']:g} N; design model "
                         f"{record.get('lqr_design_model')}")
    s = record.get("settings") or {}
    if s and _is_lqr(record):
        lines += ["", f"settings: controller lqr, mode {s.get('mode')}, {s.get('n_food')} food "
                      f"sources, {s.get('cycles')} cycles"]
    elif s:
        lines += ["", f"settings: mode {s.get('mode')}, structure {s.get('structure', 'free')}, "
                      f"symmetric {s.get('symmetric')}, fix_c4 {s.get('fix_c4')}, "
                      f"{s.get('n_food')} food sources, {s.get('cycles')} cycles"]
    if record.get("command"):
        lines += [f"command: {record['command']}"]
    return "\n".join(lines)


def plot_reduction_spread(record: Mapping[str, Any],
                          results: Mapping[int, AbcResult | LqrResult]) -> Figure:
    """ISE and peak reduction per output over the seeds: mean, std bars, range, seeds, Table 3.

    For a tuned LQR's seeds the cross is the Bryson LQR in the same loop.

    Parameters
    ----------
    record : mapping
        A ``seeds_summary.json`` (:func:`tuning.seeds.summary.seeds_record`).
    results : mapping of int to AbcResult or LqrResult
        Each seed's result, by seed.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    names = list(record.get("outputs") or {})
    ref, t3 = _reference(record)
    fig = new_figure((A4_PORTRAIT[0], 8.0), layout="constrained")
    axes = fig.subplots(2, 1)
    x = np.arange(len(names))
    for ax, key, label in zip(axes, ("ise_reduction", "peak_reduction"),
                              ("ISE reduction [%]", "peak reduction [%]")):
        st = {k: np.array([100 * record["outputs"][n][key][k] for n in names])
              for k in ("mean", "std", "min", "max")}
        ax.vlines(x, st["min"], st["max"], color="0.6", lw=6, alpha=0.5,
                  label="min .. max over the seeds")
        ax.errorbar(x, st["mean"], yerr=st["std"], fmt="o", color="C0", capsize=5,
                    label="mean +- std")
        for j, s in enumerate(sorted(results)):
            vals = [100 * results[s].improvement["outputs"][n][key] for n in names]
            ax.plot(x + 0.18, vals, ls="none", marker=".", ms=4, color="C1",
                    label="each seed" if j == 0 else None)
        paper = [100 * t3[n][key] if n in t3 else np.nan for n in names]
        ax.plot(x - 0.18, paper, ls="none", marker="x", color="k",
                label="Bryson LQR" if ref == "Bryson" else "paper's Table 3")
        ax.axhline(0.0, color="k", lw=0.6)
        lo = float(np.nanmin([st["min"].min(), np.nanmin(paper) if names else 0.0]))
        ax.set_ylim(max(lo - 5.0, -200.0), 105.0)
        ax.set_xticks(x, names, fontsize=8)
        ax.set_ylabel(label)
        ax.grid(True, axis="y", alpha=0.3)
    axes[0].legend(fontsize=7, loc="lower left")
    axes[1].set_xlabel("output (training road)" if _is_lqr(record)
                       else "output (training road, five bests together)")
    n = len(record.get("seeds_with_result", []))
    fig.suptitle(f"Improvement over passive over {n} seed(s); axis floor -200 %", fontsize=11)
    return fig


def plot_centre_spread(record: Mapping[str, Any]) -> Figure:
    """Each controller's seven centres over the seeds: mean, std bars, range, Table 3.

    Parameters
    ----------
    record : mapping
        A ``seeds_summary.json`` (:func:`tuning.seeds.summary.seeds_record`).

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    c = record["centres"]
    mean, std = np.asarray(c["mean"]), np.asarray(c["std"])
    lo, hi = np.asarray(c["min"]), np.asarray(c["max"])
    fig = new_figure(A4_PORTRAIT, layout="constrained")
    axes = fig.subplots(mean.shape[0], 1, sharex=True)
    k = np.arange(mean.shape[1])
    for i, ax in enumerate(np.atleast_1d(axes)):
        ax.vlines(k, lo[i], hi[i], color="0.6", lw=6, alpha=0.5, label="min .. max")
        ax.errorbar(k, mean[i], yerr=std[i], fmt="o", color="C0", capsize=4,
                    label="mean +- std")
        ax.plot(k + 0.2, TABLE3[i], ls="none", marker="x", color="k", label="Table 3")
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_ylabel(f"controller {i + 1}\n[N]", fontsize=8)
        ax.grid(True, alpha=0.3)
    np.atleast_1d(axes)[0].legend(fontsize=7, ncol=3, loc="upper left")
    np.atleast_1d(axes)[-1].set_xticks(k, [f"c{j + 1} ({SET_NAMES[j]})" for j in k], fontsize=8)
    fig.suptitle("Output centres over the seeds", fontsize=11)
    return fig


def plot_weight_spread(record: Mapping[str, Any]) -> Figure:
    """The tuned LQR's log10 weights over the seeds: mean, std bars, range, each seed's search bounds.

    The Bryson values (:class:`model.controllers.lqr_weights.LQRWeights` defaults) are a cross.

    Parameters
    ----------
    record : mapping
        A ``seeds_summary.json`` (:func:`tuning.seeds.summary.seeds_record`).

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    from model.controllers.lqr_weights import LQRWeights

    w = record["lqr_log10_weights"]
    names = list(w)
    st = {k: np.array([w[n][k] for n in names]) for k in ("mean", "std", "min", "max")}
    bounds = {b[0]: (b[1], b[2]) for b in ((record.get("settings") or {}).get("lqr") or {})
              .get("log_bounds", []) if isinstance(b, (list, tuple)) and len(b) == 3}
    bryson = LQRWeights()
    fig = new_figure((A4_PORTRAIT[0], 5.5), layout="constrained")
    ax = fig.subplots(1, 1)
    x = np.arange(len(names))
    for j, n in enumerate(names):
        if n in bounds:
            ax.hlines(bounds[n], j - 0.3, j + 0.3, color="C2", lw=1.0,
                      label="search bounds" if j == 0 else None)
    ax.vlines(x, st["min"], st["max"], color="0.6", lw=6, alpha=0.5, label="min .. max")
    ax.errorbar(x, st["mean"], yerr=st["std"], fmt="o", color="C0", capsize=5,
                label="mean +- std")
    ref = [np.log10(getattr(bryson, n)) if hasattr(bryson, n) else np.nan for n in names]
    ax.plot(x + 0.2, ref, ls="none", marker="x", color="k", label="Bryson (hand-set)")
    ax.set_xticks(x, names, fontsize=8)
    ax.set_ylabel("log10 of the largest acceptable value")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.suptitle(f"Tuned LQR weights over {len(record.get('seeds_with_result', []))} seed(s)",
                 fontsize=11)
    return fig


def seeds_report_pages(record: Mapping[str, Any], results: Mapping[int, AbcResult | LqrResult]
                       ) -> list[Figure]:
    """The pages of ``seeds_report.pdf``: summary text, reduction spread, centre (or weight) spread.

    Parameters
    ----------
    record : mapping
        A ``seeds_summary.json`` (:func:`tuning.seeds.summary.seeds_record`).
    results : mapping of int to AbcResult or LqrResult
        Each seed's result, by seed.

    Returns
    -------
    list of matplotlib.figure.Figure
        The pages, in order.
    """
    what = "Tuned LQR" if _is_lqr(record) else "ABCF tuning"
    pages = [text_page(f"{what} over seeds: summary", seeds_summary_text(record))]
    if record.get("outputs"):
        pages.append(plot_reduction_spread(record, results))
        pages.append(plot_weight_spread(record) if _is_lqr(record)
                     else plot_centre_spread(record))
    return pages


def seeds_report_bytes(record: Mapping[str, Any], results: Mapping[int, AbcResult | LqrResult]
                       ) -> bytes:
    """The content of ``seeds_report.pdf``.

    Parameters
    ----------
    record : mapping
        A ``seeds_summary.json`` (:func:`tuning.seeds.summary.seeds_record`).
    results : mapping of int to AbcResult or LqrResult
        Each seed's result, by seed.

    Returns
    -------
    bytes
        The PDF.
    """
    what = "Tuned LQR" if _is_lqr(record) else "ABCF tuning"
    return pdf_bytes(seeds_report_pages(record, results), {"Title": f"{what} over seeds"})
