"""Summaries of the cross-checks (``python -m analysis.crosscheck``) and of the runs with the
physical limits switched off (``--set relief_on=0 ...``): what docs/fuzzy.md, docs/export.md,
docs/results.md and docs/sweeps.md quote of them (:mod:`analysis.published.summaries`)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from model.workbench.reading import read_json_file
from model.workbench.outputs import verify_file_set

__all__ = ["CROSSCHECK_FILE", "LIMITS_OFF_SWEEPS", "crosscheck", "limits_off"]

CROSSCHECK_FILE = "crosscheck.json"
"""The file ``python -m analysis.crosscheck`` writes in its ``--out``."""

LIMITS_OFF_SWEEPS = {"fig13b": ("pressure_ratio",), "fig13c": (), "spring": ()}
"""Sweeps of the limits-off run a page quotes, and the per-run columns kept beside J."""


def crosscheck(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of a ``python -m analysis.crosscheck`` run: the file as it is.

    Parameters
    ----------
    folder : Path
        Its ``--out``, with ``crosscheck.json``.
    quick : bool
        Unused (the command has one form).

    Returns
    -------
    dict
        ``results``: the largest differences [N] and shares [-] of
        :func:`fuzzy.crosscheck.cross_checks`; no ``machine`` part.
    """
    return {"results": read_json_file(folder / CROSSCHECK_FILE, "result file", 2**28)}


def limits_off(folder: Path, quick: bool) -> dict[str, Any]:
    """Summary of the runs with the relief valve, the stops and lift-off switched off.

    Parameters
    ----------
    folder : Path
        Holds ``sweeps/`` (the ``--out`` of ``python -m analysis.sweeps``, with its
        manifest) and ``literal_valve/`` (the ``--out`` of ``python -m tuning.abc``).
    quick : bool
        Unused.

    Returns
    -------
    dict
        ``results["sweeps"][sweep]``: the swept ``values`` with their ``unit`` and, per
        contender, ``J`` [m^2] at each value (None where not finite), ``rejected`` and
        ``diverged`` counts and the columns of :data:`LIMITS_OFF_SWEEPS`
        (``pressure_ratio``: the largest ``|P_L| / P_s``); ``results["literal_valve"]``:
        the tuning's simulations, rejected runs, runs with ``|P_L| > P_s`` at some step
        (``overpressure``) and the final run's largest ``|P_L| / P_s``;
        ``machine``: the wall times [s].
    """
    from tuning.results import read_result

    sweeps_folder = folder / "sweeps"
    verify_file_set(sweeps_folder, "sweeps.manifest.json")
    data = read_json_file(sweeps_folder / "sweeps.json", "result file", 2**28)
    sweeps: dict[str, Any] = {}
    for name, columns in LIMITS_OFF_SWEEPS.items():
        sweep = data["sweeps"][name]
        contenders = {}
        for contender, run in sweep["runs"].items():
            j = [float(v) for v in sweep["J"][contender]]
            contenders[contender] = {
                "J": [v if v == v and abs(v) != float("inf") else None for v in j],
                "rejected": int(sum(bool(r) for r in sweep["rejected"][contender])),
                "diverged": int(sum(bool(r) for r in run["diverged"])),
                **{c: [float(v) for v in run[c]] for c in columns}}
        sweeps[name] = {"values": [float(v) for v in sweep["values"]], "unit": sweep["unit"],
                        "contenders": contenders}
    result = read_result(folder / "literal_valve" / "abc_result.json").data
    stats = result.get("stats", {})
    valve = {k: stats[k] for k in ("closed_loop_simulations", "rejected", "overpressure",
                                   "final_pressure_ratio") if k in stats}
    return {"results": {"sweeps": sweeps, "literal_valve": valve},
            "machine": {"wall_time_s": {"sweeps": data.get("wall_time_s"),
                                        "literal_valve": result.get("wall_time_s")}}}
