"""Running a comparison: every contender on every case, each run measured.

:func:`compare` runs every case (:func:`model.evaluation.cases.default_cases`)
for every contender (:func:`analysis.comparison.lineup.default_contenders`)
and returns a :class:`ComparisonResult` with
:func:`model.evaluation.metrics.ride_metrics` per run and the ``authority``
group (the force and valve opening a controller used).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any, Callable, Sequence

import numpy as np

from model.compute.compiled import CompileOptions
from model.evaluation.cases import Case
from model.evaluation.metrics import flatten, ride_metrics
from model.parameters import Parameters
from model.simulation import SimulationError, SimulationResult
from model.workbench.files import package_versions

from analysis.comparison.spread import spread_entry
from analysis.contenders import Contender, rest_state

__all__ = ["SKIP_GROUPS", "ComparisonResult", "compare"]

SKIP_GROUPS = ("window", "reference")
"""Groups of :func:`model.evaluation.metrics.ride_metrics` that are no measure of the ride
(the measured window, the reference signals): left out of reductions and tables."""


def _provenance(c: Contender) -> dict[str, Any]:
    ctrl = c.controller
    return {"name": c.name, "active": c.active, "actuator": c.actuator if c.active else None,
            "valve_lag": c.valve_lag, "compensation": c.compensation,
            "controller": ctrl.name if ctrl is not None else None,
            "n_theta": ctrl.n_theta if ctrl is not None else 0, "info": c.info}


@dataclass(frozen=True, eq=False)
class ComparisonResult:
    """Measures of every contender on every case.

    Attributes
    ----------
    cases : tuple of Case
        The roads and torques run (:class:`model.evaluation.cases.Case`).
    contenders : tuple of Contender
        The vehicles compared, in the order of the tables.
    parameters : Parameters
        Plant parameters of every run.
    metrics : dict
        ``metrics[case][contender]``: :func:`model.evaluation.metrics.ride_metrics`
        of the run, or ``{"error": message}`` when it diverged.
    results : dict
        ``results[case][contender]``: the :class:`SimulationResult` (absent
        for a run that diverged); empty when ``compare(keep_results=False)``.
    reference : str or None
        Contender the reductions refer to (``"passive"``).
    wall_time_s : dict
        Build time of each contender's simulator and total time [s].
    rest : dict
        ``rest[contender]``: its state at rest on a flat road
        (:func:`analysis.contenders.rest_state`), from which every run
        started (empty with ``compare(start_at_rest=False)``).
    """

    cases: tuple[Case, ...]
    contenders: tuple[Contender, ...]
    parameters: Parameters
    metrics: dict
    results: dict
    reference: str | None
    wall_time_s: dict
    rest: dict = field(default_factory=dict)

    @property
    def names(self) -> tuple[str, ...]:
        """Contender names, in order."""
        return tuple(c.name for c in self.contenders)

    @property
    def notes(self) -> tuple[str, ...]:
        """Provenance warnings and failed runs, one line each."""
        out = [f"{c.name}: {c.info['note']}" for c in self.contenders if c.info.get("note")]
        for case, row in self.metrics.items():
            for name, m in row.items():
                if "error" in m:
                    out.append(f"{name} on {case}: {m['error']}")
        return tuple(out)

    def flat(self, case: str, contender: str) -> dict[str, float]:
        """Flattened measures of one run (empty for a failed run).

        Parameters
        ----------
        case : str
            Case name.
        contender : str
            Contender name.

        Returns
        -------
        dict of str to float
            ``ride_metrics`` of the run flattened to dotted keys (SI units, the unit
            the suffix of each key); empty for a run that diverged.
        """
        m = self.metrics[case][contender]
        return {} if "error" in m else flatten(m)

    def reductions(self) -> dict[str, dict[str, dict[str, float]]]:
        """Relative reduction ``1 - value / reference`` of every measure.

        Returns
        -------
        dict
            ``[case][contender][flattened key]`` -> fraction (0.9 = 90 %
            smaller than the reference, negative = larger), for every
            contender other than the reference and every measure the
            reference has with a non-zero value (window and reference
            entries excluded).
        """
        out: dict[str, dict[str, dict[str, float]]] = {}
        if self.reference is None:
            return out
        for case in self.metrics:
            ref = self.flat(case, self.reference)
            out[case] = {}
            for name in self.names:
                if name == self.reference:
                    continue
                values = self.flat(case, name)
                out[case][name] = {k: 1.0 - v / ref[k] for k, v in values.items()
                                   if k in ref and ref[k] != 0.0
                                   and not k.startswith(SKIP_GROUPS)}
        return out

    def rows(self) -> list[dict[str, Any]]:
        """One row per case x contender: ``case``, ``contender``, flattened measures.

        Returns
        -------
        list of dict
            The measures' rows of ``comparison.csv``: ``case``, ``contender``, the measures
            and ``error`` (empty for a run that did not diverge).
        """
        return [{"case": case.name, "contender": name, **self.flat(case.name, name),
                 "error": self.metrics[case.name][name].get("error", "")}
                for case in self.cases for name in self.names]

    def to_dict(self, command: str | None = None) -> dict[str, Any]:
        """JSON summary: settings, provenance, measures, reductions, versions.

        Parameters
        ----------
        command : str, optional
            The command line, recorded as ``command``.

        Returns
        -------
        dict
            The content of ``comparison.json`` (JSON-serialisable).
        """
        return {
            "command": command,
            "notes": list(self.notes),
            "settings": {"cases": [c.to_dict() for c in self.cases],
                         "reference": self.reference,
                         "start": ("every contender starts at its own rest on a flat road "
                                   "(analysis.contenders.rest_state)" if self.rest
                                   else "zero state"),
                         "rest_state": {n: x.tolist() for n, x in self.rest.items()},
                         "parameters": self.parameters.to_flat(),
                         "metric_definitions": "docs/comparison.md; units are the suffixes "
                                               "of the keys (_m, _rad, _m2, _m2s, _m_s2, _N; "
                                               "_ratio and _fraction dimensionless)"},
            "contenders": [_provenance(c) for c in self.contenders],
            "metrics": self.metrics,
            "reduction_vs_passive": self.reductions(),
            **spread_entry(self),
            "versions": package_versions(),
            "wall_time_s": self.wall_time_s,
        }


def compare(contenders: Sequence[Contender], cases: Sequence[Case],
            parameters: Parameters | None = None, *, reference: str | None = "passive",
            progress: Callable[[int, int, str], None] | None = None,
            compile: CompileOptions | None = None, keep_results: bool = True,
            start_at_rest: bool = True) -> ComparisonResult:
    """Run every case for every contender and measure each run.

    Parameters
    ----------
    contenders : sequence of Contender
        Vehicles (e.g. :func:`analysis.comparison.lineup.default_contenders`), distinct
        names.
    cases : sequence of Case
        Road and torque histories (e.g. :func:`model.evaluation.cases.default_cases`), distinct
        names; every contender drives the same ones.
    parameters : Parameters, optional
        Plant parameters of every run (default: the paper's).
    reference : str or None
        Contender the reductions refer to (default ``"passive"``; must be
        one of the contenders, or None for no reductions).
    progress : callable, optional
        Called as ``progress(done, total, label)`` after each simulator
        build and each run (``total`` = contenders + cases x contenders).
    compile : CompileOptions, optional
        Passed to :meth:`Contender.simulator`.
    keep_results : bool
        Keep the time histories (needed for the PDF figures).
    start_at_rest : bool
        Start every run of a contender from its own rest on a flat road
        (:func:`analysis.contenders.rest_state`, a force bias included), so
        that no start-up transient enters a measure (default); False starts
        from the zero state.

    Returns
    -------
    ComparisonResult

    Raises
    ------
    ValueError
        No contender or case, duplicate names, or an unknown reference. A
        run that diverges (:class:`model.simulation.SimulationError`) does
        not raise: its measures are ``{"error": message}``.
    """
    contenders, cases = tuple(contenders), tuple(cases)
    parameters = parameters or Parameters()
    if not contenders or not cases:
        raise ValueError("compare needs at least one contender and one case")
    for what, names in (("contender", [c.name for c in contenders]),
                        ("case", [c.name for c in cases])):
        dup = {n for n in names if names.count(n) > 1}
        if dup:
            raise ValueError(f"duplicate {what} name(s): {', '.join(sorted(dup))}")
    if reference is not None and reference not in [c.name for c in contenders]:
        raise ValueError(f"reference {reference!r} is not a contender; "
                         f"valid: {', '.join(c.name for c in contenders)}")
    total = len(contenders) * (1 + len(cases))
    done = 0
    t_start = time.perf_counter()
    wall: dict[str, Any] = {"build": {}}
    metrics: dict[str, dict[str, dict]] = {case.name: {} for case in cases}
    results: dict[str, dict[str, SimulationResult]] = {case.name: {} for case in cases}
    rest: dict[str, np.ndarray] = {}
    for contender in contenders:
        t0 = time.perf_counter()
        sim = contender.simulator(compile)
        x0 = None
        if start_at_rest:
            try:
                x0 = rest[contender.name] = rest_state(contender, parameters, simulator=sim)
            except (SimulationError, ValueError) as exc:
                x0 = None
                for case in cases:
                    metrics[case.name][contender.name] = {
                        "error": f"no rest state on a flat road: {exc}"}
        wall["build"][contender.name] = time.perf_counter() - t0
        done += 1
        if progress:
            progress(done, total, f"built {contender.name}")
        for case in cases:
            if start_at_rest and x0 is None:
                done += 1
                continue
            try:
                res = sim.run(case.road, parameters, torque_x=case.torque_x,
                              torque_y=case.torque_y, x0=x0,
                              settings={"case": case.name, "contender": contender.name})
            except SimulationError as exc:
                metrics[case.name][contender.name] = {"error": str(exc)}
            else:
                metrics[case.name][contender.name] = _with_authority(
                    ride_metrics(res, parameters, case.settle_time))
                if keep_results:
                    results[case.name][contender.name] = res
            done += 1
            if progress:
                progress(done, total, f"{contender.name} on {case.name}")
    wall["total"] = time.perf_counter() - t_start
    return ComparisonResult(cases, contenders, parameters, metrics, results, reference, wall,
                            rest)


def _with_authority(m: dict) -> dict:
    """Add the ``authority`` group: the force and valve opening a controller used.

    ``force.peak_N``: the largest ``|F_i|`` of the five actuators [N];
    ``force.rms_N``: the RMS over the five forces together,
    ``sqrt(mean_i RMS_i^2)`` [N]; ``valve.peak_ratio``: the largest
    ``|x_v,i| / x_v,max``. Over the measured window, as the other measures
    (from the ``actuator`` group of :func:`model.evaluation.metrics.ride_metrics`;
    a passive run has none).
    """
    act = m.get("actuator")
    if not act:
        return m
    forces = [v for k, v in act.items() if k.startswith("F")]
    valves = [v for k, v in act.items() if k.startswith("x_v")]
    m["authority"] = {
        "force": {"peak_N": float(max(f["peak_N"] for f in forces)),
                  "rms_N": float(np.sqrt(np.mean([f["rms_N"] ** 2 for f in forces])))},
        "valve": {"peak_ratio": float(max(v["peak_ratio"] for v in valves))}}
    return m
