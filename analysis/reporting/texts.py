"""The text pages of the analysis report: title, parameters, modes, tuning, comparison.

Each function returns plain text for :func:`model.workbench.figures.text_pages`.
"""

from __future__ import annotations

import datetime as _dt
import inspect
import json
import re
from dataclasses import fields
from typing import Any, Mapping, Sequence

import numpy as np

from model.controllers.abcf import TABLE3, format_centres_table
from model.dynamics import build_plant
from model.parameters import Hydraulics, Parameters, Uncertainty, Vehicle
from model.plots import RESPONSE_OUTPUTS
from model.simulation import SimulationResult
from tuning.results import AbcResult

from analysis.comparison.run import ComparisonResult
from analysis.comparison.tables import headline_tables
from analysis.linear.modes import format_modal_table, modal_table
from analysis.linear.system import linear_system

__all__ = ["parameter_table", "title_text", "modal_text", "abc_summary", "seeds_summary_text",
           "comparison_text"]


def _units_from_docstring(cls: type) -> dict[str, str]:
    """``{field: unit}`` from the ``name : type`` / ``description [unit]`` entries."""
    doc = inspect.getdoc(cls) or ""
    units: dict[str, str] = {}
    for m in re.finditer(r"^(\w[\w, ]*) : [^\n]*\n((?:    [^\n]*\n?)+)", doc, re.M):
        found = re.search(r"\[([^\]]+)\]", m.group(2))
        for name in m.group(1).split(","):
            units[name.strip()] = found.group(1) if found else ""
    return units


def parameter_table(parameters: Parameters | None = None) -> str:
    """Plain-text table of every flat parameter: group, name, value, unit, default.

    Parameters
    ----------
    parameters : Parameters, optional
        Default: the paper's.

    Returns
    -------
    str
        One row per flat parameter; overridden values are marked ``*``.
    """
    parameters = parameters or Parameters()
    default = Parameters().to_flat()
    lines = [f"{'group':12s}{'name':18s}{'value':>16s}  {'unit':18s}{'default':>14s}"]
    for group, cls in (("vehicle", Vehicle), ("hydraulics", Hydraulics),
                       ("uncertainty", Uncertainty)):
        units = _units_from_docstring(cls)
        obj = getattr(parameters, group)
        for f in fields(obj):
            value = getattr(obj, f.name)
            values = list(value) if isinstance(value, tuple) else [value]
            names = [f"{f.name}{i}" for i in range(1, len(values) + 1)] \
                if isinstance(value, tuple) else [f.name]
            for n, v in zip(names, values):
                mark = "" if default[n] == float(v) else "  *"
                lines.append(f"{group:12s}{n:18s}{float(v):>16.6g}  {units.get(f.name, ''):18s}"
                             f"{default[n]:>14.6g}{mark}")
    lines += ["", "* = overridden (--set / --config). Sources: docs/model.md (the paper's "
                  "appendix and the values this project chose)."]
    return "\n".join(lines)


def title_text(command: str, versions: dict, notes: Sequence[str], quick: bool) -> str:
    """The title page's text: command, date, mode, package versions, notes and contents.

    Parameters
    ----------
    command : str
        The command that made the report.
    versions : dict
        Package name -> version (:func:`model.workbench.files.package_versions`).
    notes : sequence of str
        Runs that failed and choices the reader should know of.
    quick : bool
        The report was made with short runs and few points.

    Returns
    -------
    str
        The date is the current UTC time, to the minute.
    """
    date = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    text = [f"command : {command}", f"date    : {date}",
            f"mode    : {'quick (short runs, few points)' if quick else 'full'}", "",
            "Package versions:"] + [f"  {k:18s}{v}" for k, v in versions.items()]
    if notes:
        text += ["", "Notes:"] + [f"  - {n}" for n in notes]
    text += ["", "Contents: parameters; linear model modes; ABCF tuning summary; LQR design; "
                 "time responses (Figs 11-12); robustness sweeps (Fig. 13 a-d); uncertainty "
                 "sweeps; sweep tables; comparison tables. Definitions: docs/sweeps.md, "
                 "docs/comparison.md."]
    return "\n".join(text)


def modal_text(parameters: Parameters) -> str:
    """The modal tables of the passive and the open-loop active vehicle at rest.

    Parameters
    ----------
    parameters : Parameters
        The vehicle's parameters.

    Returns
    -------
    str
        :func:`analysis.linear.format_modal_table` of each vehicle.
    """
    parts = []
    for label, plant in (("Passive vehicle", build_plant(False)),
                         ("Active vehicle, force-tracking actuators, open loop",
                          build_plant(True, "force"))):
        system = linear_system(plant, parameters)
        rows = modal_table(system)
        parts += [f"{label} ({system.nstates} states), linearised at rest:",
                  format_modal_table(rows), ""]
    parts.append("Dominant coordinate from participation factors (analysis.linearize).")
    return "\n".join(parts)


def _percent(value: Any) -> float:
    return 100 * (np.nan if value is None else value)


def _stats_lines(stats: Mapping[str, Any]) -> list[str]:
    """The statistics of a tuning run, one ``name  value`` line each (numbers to 6
    significant digits, lists and nested values in JSON)."""
    width = max((len(str(k)) for k in stats), default=0) + 2
    out = []
    for key, value in stats.items():
        if isinstance(value, float):
            shown = f"{value:.6g}"
        elif isinstance(value, (str, int)):
            shown = str(value)
        else:
            shown = json.dumps(value)
        out.append(f"  {str(key):{width}s}{shown}")
    return out or ["  (none)"]


def abc_summary(abc: AbcResult | None, responses: dict[str, SimulationResult]) -> str:
    """The ABCF tuning summary: centres, the tuning run's improvement, this report's runs.

    Parameters
    ----------
    abc : AbcResult or None
        The tuning result (None: the paper's Table 3 centres).
    responses : dict of str to SimulationResult
        Runs on the training square road, ``"passive"`` among them for the
        reductions.

    Returns
    -------
    str
    """
    lines = []
    if abc is None:
        lines += ["No --abc file: ABCF uses the paper's Table 3 centres with the default "
                  "closed-loop settings.", "", "Output centres [N] (paper's Table 3):",
                  format_centres_table(TABLE3)]
    else:
        lines += [f"ABC result: {abc.path}", f"command: {abc.command or '?'}",
                  f"message: {abc.message}", "", "Run statistics:", *_stats_lines(abc.stats), "",
                  "Output centres [N] in the layout of Table 3 ('(paper)' = Table 3):",
                  format_centres_table(abc.centres, TABLE3), "",
                  "Improvement over passive on the training road (from the ABC run):",
                  f"{'output':8s}{'ISE red.':>10s}{'peak red.':>11s}{'Table 3 ISE':>13s}"
                  f"{'Table 3 peak':>14s}"]
        paper = abc.table3.get("outputs", {})
        for n, m in abc.improvement.get("outputs", {}).items():
            p = paper.get(n, {})
            lines.append(f"{n:8s}{_percent(m['ise_reduction']):9.1f}%"
                         f"{_percent(m['peak_reduction']):10.1f}%"
                         f"{_percent(p.get('ise_reduction')):12.1f}%"
                         f"{_percent(p.get('peak_reduction')):13.1f}%")
    if "passive" in responses and len(responses) > 1:
        lines += ["", "This report's runs on the training square road (reduction of ISE / peak "
                      "against passive):",
                  f"{'output':8s}" + "".join(f"{n + ' ISE':>12s}{n + ' peak':>12s}"
                                             for n in responses if n != "passive")]
        base = responses["passive"].metrics()
        for out in RESPONSE_OUTPUTS:
            row = f"{out:8s}"
            for n, r in responses.items():
                if n == "passive":
                    continue
                m = r.metrics([out])[out]
                row += (f"{100 * (1 - m['ise'] / base[out]['ise']):11.1f}%"
                        f"{100 * (1 - m['peak'] / base[out]['peak']):11.1f}%")
            lines.append(row)
    return "\n".join(lines)


def seeds_summary_text(seeds: Any) -> str:
    """The ABCF tuning summary of a seeds folder: seeds, and each output's reductions over them.

    Parameters
    ----------
    seeds : tuning.seeds.summary.SeedsResult
        :func:`tuning.seeds.summary.read_seeds` of the ``--abc`` folder.

    Returns
    -------
    str
        The reductions of ISE and peak on the training road (from the tuning
        runs, ``seeds_summary.json``) as mean +- std [min, max] over the seeds.
    """
    summary = seeds.summary
    lines = [f"ABC seeds folder: {seeds.folder}", f"command: {summary.get('command') or '?'}",
             f"seeds with a result: {list(seeds.seeds)}"
             + (f"; no finite cost: {list(seeds.failed_seeds)}" if seeds.failed_seeds else ""),
             f"statistics: {summary.get('statistics', '')}", "",
             "Improvement over passive on the training road (from the ABC runs), over the seeds:",
             f"{'output':8s}{'ISE red. mean +- std':>24s}{'[min, max]':>20s}"
             f"{'peak red. mean +- std':>24s}{'[min, max]':>20s}"]

    def cell(st: Any) -> str:
        if not isinstance(st, dict):
            return f"{'-':>24s}{'':>20s}"
        span = f"[{100 * st['min']:.1f}, {100 * st['max']:.1f}] %"
        return f"{100 * st['mean']:>13.1f} +- {100 * st['std']:5.1f} %{span:>20s}"

    for name, m in (summary.get("outputs") or {}).items():
        lines.append(f"{name:8s}{cell(m.get('ise_reduction'))}{cell(m.get('peak_reduction'))}")
    lines += ["", "Each seed's centres: seed_N/abc_result.json; the comparison and sweeps "
                  "below show every seed's ABCF as mean and spread."]
    return "\n".join(lines)


def comparison_text(result: ComparisonResult) -> str:
    """The headline table of every comparison case (:func:`analysis.comparison.headline_tables`).

    Parameters
    ----------
    result : ComparisonResult
        From :func:`analysis.comparison.compare`.

    Returns
    -------
    str
    """
    lines = ["Headline measures per case (values in display units; red. = reduction against "
             "passive). Cases and measures: docs/comparison.md.", "",
             headline_tables(result, describe=True)]
    if result.notes:
        lines += ["Notes:"] + [f"  - {n}" for n in result.notes]
    return "\n".join(lines)
