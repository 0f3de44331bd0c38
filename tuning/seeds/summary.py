"""The summary of a seeds run: its statistics, its files (``seeds_summary.json`` ...) and its reader.

A seeds run (``python -m tuning.abc --seeds 0-4``, :mod:`tuning.seeds`) tunes
the same settings with several seeds, each into ``OUT/seed_N/`` as a single
run would (``--seed N --out OUT/seed_N``). This module is the one place that
knows the layout of what it adds in ``OUT``:

``seeds_summary.json``
    ``schema`` ``"abcf-suspension/abc_seeds"`` and ``schema_version``
    (:data:`SEEDS_SCHEMA_VERSION`); ``controller`` (``"abcf"``, or ``"lqr"``
    for ``--controller lqr --seeds``; a version-1 file without it is ABCF);
    the seeds, those without a result (``failed_seeds``), each seed's folder
    and the SHA-256 of its ``abc_result.json`` (``members``); and, over the
    seeds with a result, the mean, the standard deviation, the minimum and
    the maximum (:func:`statistics`) of every evaluated output's ISE
    reduction, peak reduction, ISE [m^2 s or rad^2 s] and peak [m or rad] on
    the training road (``outputs``) and of the rest offsets [m]
    (``rest_offset``). For ABCF: of the centres [N] (``centres``: controller
    by controller, 5 x 7; and ``centres_table3_layout``, 7 x 5) and the
    paper's Table 3 in the same loop (identical for every seed) from the
    first seed. For the LQR, in their place: of the tuned weights' log10
    values (``lqr_log10_weights``, weight name -> statistics; the values are
    log10 of the largest acceptable values of :class:`model.controllers.lqr_weights.LQRWeights`),
    with ``centres`` and ``centres_table3_layout`` null, the hand-set Bryson
    weights in the same loop (``bryson_in_this_loop``) in place of Table 3,
    ``force_bound_N`` and ``lqr_design_model``. Then the settings (the seed
    left out), parameters and versions;
``seeds_summary.csv``
    one row per quantity: mean, std, min, max, then one column per seed
    (``centres.controller_i.ck`` rows for ABCF, ``lqr_log10_weights.NAME``
    rows for the LQR);
``seeds_summary.mat``
    the per-seed arrays (``seeds``, ``ise_reduction`` and
    ``peak_reduction`` seeds x outputs; ``centres`` seeds x 7 x 5 for ABCF,
    ``log10_weights`` seeds x weights with ``weight_names`` for the LQR) and
    the statistics, for MATLAB;
``seeds_report.pdf``
    the spread page (:mod:`tuning.seeds.report`);
``seeds_manifest.json``
    size and SHA-256 of each of the above, sealed, written last
    (:func:`model.workbench.outputs.write_file_set`).

The standard deviation is the sample one (``ddof = 1``); for a single seed
it is 0. :func:`read_seeds` reads the
per-seed results through :func:`tuning.results.read_tuned_result`, checks each
against its recorded digest and recomputes the statistics: a summary that
does not match its seeds' files is refused.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from model.workbench.files import jsonable, mat_bytes, package_versions
from model.workbench.reading import read_json_file
from model.workbench.outputs import verify_file_set

from tuning.results import (RESULT_NAME, STATUS_OK, AbcResult, LqrResult, read_tuned_result,
                            tuned_controller)
from tuning.result_kinds import SEEDS_SUMMARY_NAME
from tuning.settings import CONTROLLERS

__all__ = ["SEEDS_CSV_NAME", "SEEDS_MAT_NAME", "SEEDS_REPORT_NAME", "SEEDS_MANIFEST_NAME",
           "SEEDS_SET", "SEEDS_SCHEMA", "SEEDS_SCHEMA_VERSION", "STATISTICS",
           "SeedsResult", "seed_folder_name", "statistics", "seeds_record", "seeds_controller",
           "summary_files", "read_seeds"]

SEEDS_CSV_NAME = "seeds_summary.csv"
"""File name of the summary as CSV."""
SEEDS_MAT_NAME = "seeds_summary.mat"
"""File name of the summary for MATLAB."""
SEEDS_REPORT_NAME = "seeds_report.pdf"
"""File name of the seeds-level PDF report."""
SEEDS_MANIFEST_NAME = "seeds_manifest.json"
"""File name of the manifest of the summary's files, written last."""
SEEDS_SET = (SEEDS_SUMMARY_NAME, SEEDS_CSV_NAME, SEEDS_MAT_NAME, SEEDS_REPORT_NAME)
"""The files of a seeds run's summary set."""
SEEDS_SCHEMA = "abcf-suspension/abc_seeds"
"""Value of the ``"schema"`` entry of a ``seeds_summary.json``."""
SEEDS_SCHEMA_VERSION = 2
"""Layout version written (2 adds ``controller`` and the LQR entries; 1 is read as ABCF)."""
STATISTICS = ("mean", "std", "min", "max")
"""The statistics over the seeds, in the order written."""
MEASURES = ("ise_reduction", "peak_reduction", "ise", "peak")
"""The per-output entries of ``improvement_over_passive`` summarised."""
_MAX_SUMMARY_BYTES = 64 * 1024 ** 2


def seed_folder_name(seed: int) -> str:
    """The sub-folder of a seed in a seeds run's ``--out``: ``seed_N``.

    Parameters
    ----------
    seed : int
        The seed.

    Returns
    -------
    str
        ``seed_N``.
    """
    return f"seed_{int(seed)}"


def statistics(values: Sequence[float] | np.ndarray) -> dict[str, Any]:
    """Mean, sample standard deviation, min and max over the first axis.

    Parameters
    ----------
    values : array_like, shape (n_seeds, ...)
        At least one seed.

    Returns
    -------
    dict
        ``{"mean", "std", "min", "max"}``, floats (or nested lists for
        arrays); ``std`` uses ``ddof = 1`` and is 0 for a single seed.
    """
    a = np.asarray(values, dtype=float)
    if a.shape[0] < 1:
        raise ValueError("statistics need at least one seed")
    std = a.std(axis=0, ddof=1) if a.shape[0] > 1 else np.zeros(a.shape[1:])
    out = {"mean": a.mean(axis=0), "std": std, "min": a.min(axis=0), "max": a.max(axis=0)}
    return {k: (float(v) if np.ndim(v) == 0 else np.asarray(v).tolist()) for k, v in out.items()}


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def seeds_controller(results: Mapping[int, AbcResult | LqrResult]) -> str:
    """``"abcf"`` or ``"lqr"``: the controller every result tuned (``"abcf"`` for none).

    Parameters
    ----------
    results : mapping of int to AbcResult or LqrResult
        Each seed's result, by seed.

    Returns
    -------
    str
        ``"abcf"`` or ``"lqr"``.

    Raises
    ------
    ValueError
        Seeds of both controllers.
    """
    kinds = {s: tuned_controller(r) for s, r in results.items()}
    found = sorted(set(kinds.values()))
    if len(found) > 1:
        by = {k: [s for s in sorted(kinds) if kinds[s] == k] for k in found}
        raise ValueError("the seeds are not of one run: ABCF centres in seeds "
                         f"{by['abcf']}, a tuned LQR in seeds {by['lqr']}")
    return found[0] if found else "abcf"


def _log10_weights(result: LqrResult) -> dict[str, float]:
    w = result.data.get("lqr_log10_weights")
    if not isinstance(w, Mapping) or not w:
        raise ValueError(f"{result.path}: 'lqr_log10_weights' must be an object of numbers")
    return {str(k): float(v) for k, v in w.items()}


def seeds_record(results: Mapping[int, AbcResult | LqrResult], failed: Sequence[int] = (),
                 command: str = "", digests: Mapping[int, str] | None = None,
                 controller: str | None = None) -> dict[str, Any]:
    """The content of ``seeds_summary.json`` from the seeds' results.

    Parameters
    ----------
    results : mapping of seed to AbcResult or LqrResult
        The results with tuned centres or weights
        (:func:`tuning.results.read_tuned_result` of each
        ``seed_N/abc_result.json``), all of one controller; the statistics
        are taken over them in increasing seed order.
    failed : sequence of int
        Seeds whose run found no finite cost (no statistics).
    command : str
        The command line of the seeds run.
    digests : mapping of seed to str, optional
        SHA-256 of each seed's ``abc_result.json`` (default: read from
        ``result.path``).
    controller : str, optional
        ``"abcf"`` or ``"lqr"``; default that of ``results`` (needed only
        when every seed failed).

    Returns
    -------
    dict
        The entries in the order written (module docstring).

    Raises
    ------
    ValueError
        No seed, seeds of both controllers, or seeds whose outputs (LQR:
        weight names) differ.
    """
    seeds = sorted(int(s) for s in results)
    failed = sorted(int(s) for s in failed)
    everything = sorted(seeds + failed)
    if not everything:
        raise ValueError("a seeds summary needs at least one seed")
    if len(set(everything)) != len(everything):
        raise ValueError(f"a seed is both finished and failed: {everything}")
    found = seeds_controller(results)
    if controller is None:
        controller = found
    if controller not in CONTROLLERS:
        raise ValueError(f"controller must be one of {CONTROLLERS}, got {controller!r}")
    if results and found != controller:
        raise ValueError(f"the seeds hold {found} results, not {controller}")
    digests = dict(digests or {})
    members = {}
    for s in everything:
        r = results.get(s)
        sha = digests.get(s)
        if sha is None and r is not None and r.path is not None:
            sha = _sha256(Path(r.path))
        members[str(s)] = {"folder": seed_folder_name(s),
                           "status": STATUS_OK if r is not None else "no finite cost",
                           "abc_result_sha256": sha}
    rec: dict[str, Any] = {
        "schema": SEEDS_SCHEMA, "schema_version": SEEDS_SCHEMA_VERSION,
        "controller": controller, "command": command,
        "seeds": everything, "seeds_with_result": seeds, "failed_seeds": failed,
        "statistics": "mean, sample standard deviation (n - 1; 0 for one seed), min and max "
                      "over the seeds with a result, in increasing seed order",
        "members": members}
    lqr = controller == "lqr"
    if not seeds:
        rec.update({"outputs": {}, "rest_offset": {}, "centres": None,
                    "centres_table3_layout": None})
        rec.update({"lqr_log10_weights": None, "bryson_in_this_loop": None} if lqr
                   else {"paper_table3_in_this_loop": None})
        rec.update({"settings": None, "parameters": None, "versions": package_versions()})
        return rec
    first = results[seeds[0]]
    names = list(first.improvement.get("outputs", {}))
    for s in seeds[1:]:
        other = list(results[s].improvement.get("outputs", {}))
        if other != names:
            raise ValueError(f"seed {s} evaluated the outputs {other}, seed {seeds[0]} {names}: "
                             "the seeds are not of one run")
    outputs = {n: {m: statistics([results[s].improvement["outputs"][n][m] for s in seeds])
                   for m in MEASURES} for n in names}
    rest_names = list(first.improvement.get("rest_offset", {}))
    rest = {n: statistics([results[s].improvement["rest_offset"][n] for s in seeds])
            for n in rest_names}
    settings = dict(first.data.get("settings") or {})
    settings.pop("seed", None)
    rec.update({"outputs": outputs, "rest_offset": rest})
    if lqr:
        rec.update(_lqr_statistics(results, seeds))
    else:
        centres = np.stack([results[s].centres for s in seeds])
        t3 = first.table3.get("outputs", {}) if isinstance(first.table3, dict) else {}
        rec.update({
            "centres": statistics(centres),
            "centres_table3_layout": statistics(np.transpose(centres, (0, 2, 1))),
            "paper_table3_in_this_loop": {n: {m: t3[n][m] for m in ("ise_reduction",
                                                                    "peak_reduction")}
                                          for n in t3}})
    rec.update({
        "settings": settings,
        "parameters": first.data.get("parameters"),
        "versions": package_versions(),
    })
    return rec


def _lqr_statistics(results: Mapping[int, LqrResult], seeds: Sequence[int]) -> dict[str, Any]:
    """The LQR entries of a summary: log10 weight statistics, Bryson in the loop, bound."""
    first = results[seeds[0]]
    weights = {s: _log10_weights(results[s]) for s in seeds}
    wnames = list(weights[seeds[0]])
    for s in seeds[1:]:
        if list(weights[s]) != wnames:
            raise ValueError(f"seed {s} tuned the weights {list(weights[s])}, seed {seeds[0]} "
                             f"{wnames}: the seeds are not of one run")
    bryson = first.bryson.get("outputs", {}) if isinstance(first.bryson, dict) else {}
    return {
        "centres": None,
        "centres_table3_layout": None,
        "lqr_log10_weights": {n: statistics([weights[s][n] for s in seeds]) for n in wnames},
        "bryson_in_this_loop": {n: {m: bryson[n][m] for m in ("ise_reduction",
                                                              "peak_reduction")}
                                for n in bryson},
        "force_bound_N": first.force_bound,
        "lqr_design_model": first.design_model,
    }


def _csv_bytes(record: Mapping[str, Any], per_seed: Mapping[str, Mapping[int, float]]
               ) -> bytes:
    seeds = record["seeds_with_result"]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["quantity", *STATISTICS, *[f"seed_{s}" for s in seeds]])
    for name, stats in _flat_statistics(record).items():
        values = per_seed.get(name, {})
        w.writerow([name, *[repr(float(stats[k])) for k in STATISTICS],
                    *[repr(float(values[s])) if s in values else "" for s in seeds]])
    return buf.getvalue().encode()


def _flat_statistics(record: Mapping[str, Any]) -> dict[str, dict[str, float]]:
    """``{"z_s1.ise_reduction": {"mean": ...}, ..., "centres.controller_1.c1": ...}``."""
    out: dict[str, dict[str, float]] = {}
    for n, measures in record.get("outputs", {}).items():
        for m, st in measures.items():
            out[f"{n}.{m}"] = st
    for n, st in record.get("rest_offset", {}).items():
        out[f"rest_offset.{n}"] = st
    c = record.get("centres")
    if c:
        for i in range(len(c["mean"])):
            for k in range(len(c["mean"][i])):
                out[f"centres.controller_{i + 1}.c{k + 1}"] = {s: c[s][i][k] for s in STATISTICS}
    for n, st in (record.get("lqr_log10_weights") or {}).items():
        out[f"lqr_log10_weights.{n}"] = st
    return out


def _per_seed(results: Mapping[int, AbcResult | LqrResult]) -> dict[str, dict[int, float]]:
    out: dict[str, dict[int, float]] = {}
    for s in sorted(results):
        r = results[s]
        for n, ev in r.improvement.get("outputs", {}).items():
            for m in MEASURES:
                out.setdefault(f"{n}.{m}", {})[s] = float(ev[m])
        for n, v in r.improvement.get("rest_offset", {}).items():
            out.setdefault(f"rest_offset.{n}", {})[s] = float(v)
        if isinstance(r, LqrResult):
            for n, v in _log10_weights(r).items():
                out.setdefault(f"lqr_log10_weights.{n}", {})[s] = v
            continue
        for i in range(r.centres.shape[0]):
            for k in range(r.centres.shape[1]):
                out.setdefault(f"centres.controller_{i + 1}.c{k + 1}", {})[s] = \
                    float(r.centres[i, k])
    return out


def summary_files(record: Mapping[str, Any], results: Mapping[int, AbcResult | LqrResult],
                  report: bytes | None = None) -> dict[str, bytes]:
    """The files of the summary set, name -> content (the manifest excluded).

    ``seeds_summary.json`` always; CSV and MAT when a seed has a result; the
    PDF when ``report`` is given.

    Parameters
    ----------
    record : mapping
        A ``seeds_summary.json`` (:func:`tuning.seeds.summary.seeds_record`).
    results : mapping of int to AbcResult or LqrResult
        Each seed's result, by seed.
    report : bytes, optional
        The content of ``seeds_report.pdf``.

    Returns
    -------
    dict of str to bytes
        File name to content.
    """
    files = {SEEDS_SUMMARY_NAME: (json.dumps(jsonable(dict(record)), indent=2,
                                             allow_nan=False) + "\n").encode()}
    seeds = record["seeds_with_result"]
    if seeds:
        files[SEEDS_CSV_NAME] = _csv_bytes(record, _per_seed(results))
        names = list(record["outputs"])
        ok = [results[s] for s in seeds]
        if record.get("controller", "abcf") == "lqr":
            wnames = list(record["lqr_log10_weights"])
            tuned = {"weight_names": np.array(wnames, dtype=object),
                     "log10_weights": np.array([[_log10_weights(r)[n] for n in wnames]
                                                for r in ok]),
                     **{f"log10_weights_{k}": np.array([record["lqr_log10_weights"][n][k]
                                                        for n in wnames]) for k in STATISTICS}}
        else:
            tuned = {"centres": np.stack([r.centres.T for r in ok]),
                     **{f"centres_{k}": np.array(record["centres_table3_layout"][k])
                        for k in STATISTICS}}
        files[SEEDS_MAT_NAME] = mat_bytes({
            "seeds": np.asarray(seeds, float),
            "output_names": np.array(names, dtype=object),
            "ise_reduction": np.array([[r.improvement["outputs"][n]["ise_reduction"]
                                        for n in names] for r in ok]),
            "peak_reduction": np.array([[r.improvement["outputs"][n]["peak_reduction"]
                                         for n in names] for r in ok]),
            **{f"ise_reduction_{k}": np.array([record["outputs"][n]["ise_reduction"][k]
                                               for n in names]) for k in STATISTICS},
            **tuned})
        if report is not None:
            files[SEEDS_REPORT_NAME] = report
    return files


@dataclass(frozen=True)
class SeedsResult:
    """A seeds folder as read and checked (:func:`read_seeds`).

    Attributes
    ----------
    folder : Path
        The seeds folder read.
    seeds : tuple of int
        The seeds with tuned centres (or weights), increasing.
    results : dict of int to AbcResult or LqrResult
        Each seed's result (:func:`tuning.results.read_tuned_result`).
    failed_seeds : tuple of int
        Seeds whose run found no finite cost.
    summary : dict
        ``seeds_summary.json`` as read (equal to what its seeds give).
    controller : str
        ``"abcf"`` (centres) or ``"lqr"`` (tuned LQR weights).
    """

    folder: Path
    seeds: tuple[int, ...]
    results: dict = field(default_factory=dict)
    failed_seeds: tuple[int, ...] = ()
    summary: dict = field(default_factory=dict)
    controller: str = "abcf"


def _same(a: Any, b: Any) -> bool:
    """Equality of two JSON values, floats compared exactly (after the JSON round trip)."""
    return json.dumps(jsonable(a), sort_keys=True) == json.dumps(jsonable(b), sort_keys=True)


def read_seeds(folder: str | Path) -> SeedsResult:
    """Read a seeds folder and check its summary against the per-seed files.

    The summary set is checked against its manifest; each seed with a result
    is read by :func:`tuning.results.read_tuned_result` (its own set checked), its
    ``abc_result.json`` must have the digest the summary records, and the
    statistics recomputed from the seeds must equal the summary's.

    Parameters
    ----------
    folder : str or Path
        A seeds run's folder (``--out`` of ``python -m tuning.abc --seeds``).

    Returns
    -------
    SeedsResult
        The folder's seeds, results and summary.

    Raises
    ------
    ValueError
        One line naming the folder (or file) and what is wrong.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise ValueError(f"{folder} is not a folder; expected the --out of python -m "
                         "tuning.abc --seeds")
    path = folder / SEEDS_SUMMARY_NAME
    if not path.is_file():
        raise ValueError(f"{folder} holds no {SEEDS_SUMMARY_NAME}: not a seeds run's folder "
                         "(make one with python -m tuning.abc --seeds 0-4 --out FOLDER)")
    try:
        verify_file_set(folder, SEEDS_MANIFEST_NAME)
    except ValueError as exc:
        raise ValueError(f"{path} is refused: {exc}") from None
    data = read_json_file(path, "seeds summary", _MAX_SUMMARY_BYTES)
    if not isinstance(data, dict) or data.get("schema") != SEEDS_SCHEMA:
        raise ValueError(f"{path} is not a seeds summary (schema "
                         f"{data.get('schema') if isinstance(data, dict) else None!r}, "
                         f"expected {SEEDS_SCHEMA!r})")
    version = data.get("schema_version")
    if not isinstance(version, int) or isinstance(version, bool) or version < 1:
        raise ValueError(f"{path}: schema_version must be a positive integer, got {version!r}")
    if version > SEEDS_SCHEMA_VERSION:
        raise ValueError(f"{path} has schema_version {version}, newer than this program reads "
                         f"({SEEDS_SCHEMA_VERSION}); update abcf-suspension")
    controller = data.get("controller", "abcf") if version >= 2 else "abcf"
    if controller not in CONTROLLERS:
        raise ValueError(f"{path}: 'controller' must be one of {CONTROLLERS}, got "
                         f"{controller!r}")
    members = data.get("members")
    if not isinstance(members, dict) or not members:
        raise ValueError(f"{path}: 'members' must be a non-empty object")
    results: dict[int, AbcResult | LqrResult] = {}
    failed: list[int] = []
    digests: dict[int, str] = {}
    for key, m in members.items():
        try:
            seed = int(key)
        except ValueError:
            raise ValueError(f"{path}: member {key!r} is not a seed number") from None
        if not isinstance(m, dict) or m.get("folder") != seed_folder_name(seed):
            raise ValueError(f"{path}: member {key} must name the folder "
                             f"{seed_folder_name(seed)}")
        if m.get("status") != STATUS_OK:
            failed.append(seed)
            continue
        f = folder / seed_folder_name(seed) / RESULT_NAME
        if not f.is_file():
            raise ValueError(f"{folder}: {seed_folder_name(seed)}/{RESULT_NAME} of the summary "
                             "is missing")
        sha = _sha256(f)
        if sha != m.get("abc_result_sha256"):
            raise ValueError(f"{f} is not the file {path} was made from (its digest differs): "
                             "the seed was rerun or edited; resume the seeds run to rewrite "
                             "the summary")
        results[seed] = read_tuned_result(f)
        digests[seed] = sha
    if seeds_controller(results) != controller and results:
        raise ValueError(f"{path} says its seeds tuned {controller}, but they hold "
                         f"{seeds_controller(results)} results: the summary was edited")
    again = seeds_record(results, failed, data.get("command", ""), digests, controller)
    keys = ["seeds", "failed_seeds", "members", "outputs", "rest_offset", "centres",
            "centres_table3_layout", "settings", "parameters"]
    keys += (["lqr_log10_weights", "bryson_in_this_loop", "force_bound_N", "lqr_design_model"]
             if controller == "lqr" else ["paper_table3_in_this_loop"])
    for key in keys:
        if not _same(again.get(key), data.get(key)):
            raise ValueError(f"{path}: '{key}' does not match the per-seed files (the summary "
                             "was edited, or its seeds changed); resume the seeds run to "
                             "rewrite the summary")
    return SeedsResult(folder=folder, seeds=tuple(sorted(results)), results=results,
                       failed_seeds=tuple(sorted(failed)), summary=data, controller=controller)
