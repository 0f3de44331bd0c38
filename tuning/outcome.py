"""A finished tuning job: :class:`TuningJob`, its wall time and its text summary.

What :func:`tuning.job.run_job` returns and what its readers take: the result
files (:func:`tuning.result_writer.write_result_files`), the PDF report
(:func:`tuning.report.report_pages`) and the command's summary
(:func:`summary_text`). This module runs nothing.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

from model.controllers.abcf import TABLE3, format_centres_table
from model.parameters import Parameters

from tuning.closed_loop import TrainingLoop
from tuning.settings import EVALUATED_OUTPUTS, TuningSettings
from tuning.tune import TuningResult

__all__ = ["TuningJob", "job_wall_time", "summary_text"]


@dataclass(frozen=True)
class TuningJob:
    """A finished tuning job.

    Attributes
    ----------
    settings : TuningSettings
        The settings the job tuned with.
    parameters : Parameters
        Plant parameters of the training runs.
    result : TuningResult
        The tuned centres, history and statistics.
    tuned, table3 : dict
        :func:`tuning.evaluation.evaluate_centres` of the tuned centres and of the
        paper's Table 3 in the same closed loop (an LQR run: of the tuned
        weights and of the Bryson weights of docs/lqr.md).
    loop : TrainingLoop
        The compiled loop (for further simulations, e.g. the report's).
    build_time, tuning_time : float
        Wall time [s] from the start of :func:`run_job` to the compiled
        loop, and to the end of the tuning (``start`` included when given),
        in this process.
    start : float
        ``time.perf_counter()`` at which the job's clock started.
    online : OnlineRecord or None
        The online training's periods and traces (:mod:`tuning.online`);
        None for the offline training.
    """

    settings: TuningSettings
    parameters: Parameters
    result: TuningResult
    tuned: dict[str, Any]
    table3: dict[str, Any]
    loop: TrainingLoop
    build_time: float
    tuning_time: float
    start: float = 0.0
    online: Any = None

    @property
    def training(self) -> str:
        """``"online"`` (eq. 19, :mod:`tuning.online`) or ``"offline"``."""
        return "offline" if self.online is None else "online"


def job_wall_time(job: TuningJob, now: float | None = None) -> dict[str, float]:
    """The ``wall_time_s`` of a job [s], over every process that ran it.

    ``build`` and ``this_process`` are this process's; ``tuning_total`` and
    ``total`` add the time of the processes that ran the run before a
    ``--resume`` (kept in the checkpoint); ``processes`` counts them all.
    ``now`` is the ``time.perf_counter()`` at which the job ends (default:
    now), measured from the ``start`` given to :func:`run_job`.

    Parameters
    ----------
    job : TuningJob
        The finished job.
    now : float, optional
        ``time.perf_counter()`` at which the job ends [s] (default: now).

    Returns
    -------
    dict of str to float
        ``build``, ``this_process``, ``tuning_total`` and ``total`` [s], and ``processes`` (a
        count).
    """
    this = (time.perf_counter() if now is None else now) - job.start
    tuning_here = job.tuning_time - job.build_time
    return {"build": job.build_time, "tuning_total": job.result.wall_time,
            "total": job.result.wall_time + this - tuning_here, "this_process": this,
            "processes": job.result.processes}


def summary_text(job: TuningJob) -> str:
    """The text summary of a job: centres, improvement over passive, counts, warnings.

    Parameters
    ----------
    job : TuningJob
        The finished job.

    Returns
    -------
    str
        The summary, several lines, as ``python -m tuning.abc`` prints it.
    """
    result, tuned, paper = job.result, job.tuned, job.table3
    s = result.stats
    lqr = job.settings.controller == "lqr"
    if tuned is None:
        return "\n".join([
            f"NO RESULT: {result.status}. Every candidate of colony/colonies "
            f"{s.get('colonies_without_finite_cost')} was rejected (diverged, non-finite or, "
            "for the LQR, unstable): there are no tuned centres.",
            f"closed-loop simulations {s['closed_loop_simulations']}, ABC evaluations "
            f"{s['abc_evaluations']}, rejected {s['rejected']} (diverged {s['diverged']}); "
            f"runs with |P_L| > P_s at some step {s['overpressure']} (kept: the relief "
            f"valve limits the pressure), non-finite costs per colony "
            f"{s['nonfinite_costs']}", result.message])
    if lqr:
        lines = _lqr_weights_text(job) + [
            "", "Improvement over passive on the training road (Bryson = the hand-set "
            "weights of docs/lqr.md):",
            f"{'output':8s} {'ISE red.':>9s} {'peak red.':>10s} {'Bryson ISE':>12s} "
            f"{'Bryson peak':>13s} {'rest offset':>12s}"]
    else:
        lines = ["Optimal output centres [N] (Table 3 layout; '(paper)' = the paper's Table 3)",
                 format_centres_table(result.centres, TABLE3), "",
                 "Improvement over passive on the training road, five bests together:",
                 f"{'output':8s} {'ISE red.':>9s} {'peak red.':>10s} {'Table 3 ISE':>12s} "
                 f"{'Table 3 peak':>13s} {'rest offset':>12s}"]
    for n in EVALUATED_OUTPUTS:
        t, p = tuned["outputs"][n], paper["outputs"][n]
        rest = tuned["rest_offset"].get(n)
        lines.append(f"{n:8s} {100 * t['ise_reduction']:8.1f}% {100 * t['peak_reduction']:9.1f}% "
                     f"{100 * p['ise_reduction']:11.1f}% {100 * p['peak_reduction']:12.1f}% "
                     + (f"{rest * 1e3:9.3f} mm" if rest is not None else ""))
    lines += _composite_text(job)
    lines += ["", f"closed-loop simulations {s['closed_loop_simulations']}, ABC evaluations "
              f"{s['abc_evaluations']}, rejected {s['rejected']} (diverged {s['diverged']}); "
              f"runs with |P_L| > P_s at some step {s['overpressure']} (kept), scouts per "
              f"colony {s['scouts']}",
              f"final run: max |P_L|/P_s {s['final_pressure_ratio']:.3f}, steps with valve "
              f"saturated {s['final_saturated_steps']}, with sqrt floored "
              f"{s['final_clamped_steps']}", result.message]
    if lqr:
        lines.insert(-1, f"LQR designs refused as unstable on the nominal plant (cost inf, "
                         f"counted as diverged): {s.get('unstable_designs', 0)}")
    if s["rejected"] == s["closed_loop_simulations"]:
        lines.append("WARNING: every candidate was rejected (diverged or |P_L| > P_s): the "
                     "centres above are not a tuning result.")
    for label, ev in (("tuned", tuned), ("Bryson" if lqr else "Table 3", paper)):
        if ev["flags"].get("relief_active", 0) > 0:
            lines.append(f"note: the {label} run has a relief valve open during "
                         f"{100 * ev['flags']['relief_active']:.1f} % of the time "
                         f"(docs/model.md, limits).")
    return "\n".join(lines)


def _composite_text(job: TuningJob) -> list[str]:
    """A composite cost's lines (tuning.costs): the cost and set, each term over the set."""
    st, s = job.settings, job.result.stats
    if "final_cost_terms" not in s:
        return []
    tr = st.training
    draws = f"{tr.robust} draw{'s' if tr.robust > 1 else ''}"
    where = ", ".join(tr.roads) + (f"; nominal plant and {draws} of the factors (seed "
                                   f"{tr.robust_seed}), {tr.robust_stat}" if tr.robust
                                   else "; nominal plant")
    ref = s.get("table3_cost_terms")
    lines = ["", f"Composite cost {st.cost.text} on {where} "
             f"({s['training_simulations_per_candidate']} simulations per candidate).",
             "Each term over the passive vehicle's (force over A_p P_s), mean of the five "
             "controllers, over the set:",
             f"{'term':8s} {'tuned':>8s}" + (f" {'Table 3':>8s}" if ref else "")]
    for name, v in s["final_cost_terms"].items():
        lines.append(f"{name:8s} {v:8.3f}" + (f" {ref[name]:8.3f}" if ref else ""))
    cost = " ".join(f"{float(c):.3f}" for c in s["final_composite_cost"])
    lines.append(f"composite cost per controller: {cost}" + (
        "  (Table 3: " + " ".join(f"{float(c):.3f}" for c in s["table3_composite_cost"]) + ")"
        if ref else ""))
    return lines


def _lqr_weights_text(job: TuningJob) -> list[str]:
    """The tuned LQR weights beside the Bryson ones, and the run's force bound."""
    from model.controllers.lqr_weights import LQRWeights
    st = job.settings.lqr
    tuned, ref = job.result.weights, LQRWeights()
    lines = [f"Tuned LQR largest acceptable values (Bryson's rule; force bound "
             f"+-{st.force_bound:g} N, {st.model} design model)",
             f"{'weight':10s} {'tuned':>11s} {'Bryson':>11s} {'log10 range':>14s}"]
    for name, lo, hi in st.log_bounds:
        lines.append(f"{name:10s} {getattr(tuned, name):11.4g} {getattr(ref, name):11.4g} "
                     f"{lo:6.2f}..{hi:5.2f}")
    return lines
