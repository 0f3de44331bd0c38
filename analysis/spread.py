"""Tuned controllers over seeds in a comparison: a contender per seed, measures as mean and spread.

``python -m analysis.compare --abc SEEDS_FOLDER`` (the ``--out`` of
``python -m tuning.abc --seeds 0-4``) compares the passive vehicle, the ABCF
vehicle of every seed and the LQR on the same cases; ``--lqr SEEDS_FOLDER``
(``--controller lqr --seeds``) does the same for the tuned LQR, with the
hand-set Bryson LQR once beside the seeds (``"LQR-Bryson"``); both may be
given at once. The seeds are read through :func:`tuning.seeds.summary.read_seeds`
(each seed's result, and the summary checked against them). The passive and
Bryson vehicles are simulated once; each seed's controller once. Then, for
every measure of every case, each seeds group's value and its reduction
against the passive vehicle are summarised over its seeds
(:func:`seeds_spread`: mean, sample standard deviation, min and max, as in
``seeds_summary.json``); the tables show ``mean +- std`` of each group side
by side (:func:`spread_table`), the JSON ``abcf_over_seeds`` and
``lqr_over_seeds`` (:func:`spread_entry`), the CSV rows of the statistics
(:func:`spread_rows`), the reduction chart error bars (std) and the min-max
range for each group (:func:`spread_reduction_figure`), the response figures
every seed's trace.

A seeds group is :data:`ABCF_GROUP` or :data:`LQR_GROUP` (:class:`SeedsGroup`);
a seed contender carries ``info["seed"]`` and ``info["seeds_group"]`` (a
contender with a seed and no group is ABCF's, as before the LQR seeds).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np
from matplotlib.figure import Figure

from model.workbench.figures import A4_PORTRAIT, new_figure
from model.parameters import Parameters
from model.plots import RESPONSE_OUTPUTS, plot_responses

from analysis.contenders import Contender, abcf, tuned_lqr

__all__ = ["is_seeds", "seed_count", "spread_entry", "seeds_contenders", "lqr_seeds_contenders",
           "seed_contender_names", "has_seeds", "seeds_spread", "seeds_groups", "spread_rows",
           "check_seeds_or_files", "SeedsGroup", "ABCF_GROUP", "LQR_GROUP", "GROUPS",
           "spread_table", "spread_summary_text", "spread_reduction_figure", "spread_pages",
           "ABCF_SEEDS", "LQR_SEEDS", "STATISTICS"]

ABCF_SEEDS = "ABCF"
"""Label of the ABCF vehicle over the seeds in tables and the JSON (``abcf_over_seeds``)."""
LQR_SEEDS = "LQR"
"""Label of the tuned LQR over the seeds in tables and the JSON (``lqr_over_seeds``)."""
STATISTICS = ("mean", "std", "min", "max")
"""The statistics over the seeds (sample std, ``ddof = 1``; 0 for one seed)."""


@dataclass(frozen=True)
class SeedsGroup:
    """The seed contenders of one tuned controller in a comparison.

    Attributes
    ----------
    label : str
        ``"ABCF"`` or ``"LQR"``: the column head and the contenders' prefix
        (``"ABCF s<N>"``).
    json_key : str
        Entry of ``comparison.json`` (``"abcf_over_seeds"``).
    option : str
        The command-line option that gives its folder (``--abc``).
    """

    label: str
    json_key: str
    option: str

    def contender_name(self, seed: int) -> str:
        """``"<label> s<seed>"``."""
        return f"{self.label} s{int(seed)}"


ABCF_GROUP = SeedsGroup(ABCF_SEEDS, "abcf_over_seeds", "--abc")
"""The ABCF seeds (``--abc SEEDS_FOLDER``)."""
LQR_GROUP = SeedsGroup(LQR_SEEDS, "lqr_over_seeds", "--lqr")
"""The tuned LQR seeds (``--lqr SEEDS_FOLDER``)."""
GROUPS = (ABCF_GROUP, LQR_GROUP)
"""Every seeds group, in the order shown."""
_GROUP_COLOURS = {ABCF_SEEDS: "C0", LQR_SEEDS: "C1"}


def is_seeds(abc: str | Path | None) -> bool:
    """Whether an ``--abc`` or ``--lqr`` value is a seeds folder (:func:`tuning.results.result_kind`)."""
    from tuning.results import result_kind
    return abc is not None and bool(str(abc).strip()) and result_kind(abc) == "seeds"


def seed_count(abc: str | Path | None) -> int:
    """Seeds with a result in a seeds folder's summary (0 when ``abc`` is not one).

    Read without checking (for the memory estimate, before anything is
    built); :func:`seeds_contenders` checks the folder.
    """
    if not is_seeds(abc):
        return 0
    from tuning.results import SEEDS_SUMMARY_NAME
    import json
    try:
        data = json.loads((Path(abc) / SEEDS_SUMMARY_NAME).read_text(encoding="utf-8"))
        return max(1, len(data.get("seeds_with_result") or []))
    except (OSError, ValueError, AttributeError):
        return 1  # the loader says what is wrong


def check_seeds_or_files(abc: str | Path | None, lqr: str | Path | None) -> tuple[int, int]:
    """Check ``--abc`` and ``--lqr`` before anything is built; the contenders each gives.

    A seeds folder is counted (:func:`seed_count`; the folder itself is
    checked when it is read); anything else must pass
    :func:`analysis.options.check_abc_file`.

    Returns
    -------
    (int, int)
        ABCF contenders (seeds, or 1) and tuned LQR contenders (seeds, 1
        for a file, 0 without ``--lqr``).

    Raises
    ------
    ValueError
        One line naming the option and the file.
    """
    from analysis.options import check_abc_file

    n_abcf = seed_count(abc)
    if not n_abcf:
        check_abc_file(abc)
    n_lqr = seed_count(lqr)
    if not n_lqr:
        check_abc_file(lqr, "--lqr")
    return max(1, n_abcf), n_lqr or int(lqr is not None)


def spread_entry(result: Any) -> dict[str, Any]:
    """``{"abcf_over_seeds": ..., "lqr_over_seeds": ...}`` of the groups present (else ``{}``)."""
    return {g.json_key: seeds_spread(result, g) for g in seeds_groups(result)}


def _seed_name(seed: int) -> str:
    return ABCF_GROUP.contender_name(seed)


def seeds_contenders(folder: str | Path, parameters: Parameters | None = None,
                     force_bound: float | None = None) -> list[Contender]:
    """One ABCF contender per seed of a seeds folder, named ``"ABCF s<N>"``.

    Parameters
    ----------
    folder : path
        The ``--out`` of ``python -m tuning.abc --seeds`` (checked by
        :func:`tuning.seeds.summary.read_seeds`).
    parameters : Parameters, optional
        The comparison's plant parameters: a seed tuned with others gets an
        ``info["note"]`` naming them.
    force_bound : float, optional
        Clip of the commanded forces [N] (equal authority, as
        :func:`analysis.contenders.abcf`).

    Returns
    -------
    list of Contender
        In increasing seed order; ``info`` holds ``seed``, ``seeds_folder``
        and the digest of the seed's ``abc_result.json``.

    Raises
    ------
    ValueError
        The loader's one-line messages, prefixed by ``--abc FOLDER``.
    """
    from tuning.seeds.summary import read_seeds as load_seeds

    folder = Path(folder)
    try:
        seeds = load_seeds(folder)
    except ValueError as exc:
        raise ValueError(f"--abc {folder}: {exc}") from None
    if seeds.controller != "abcf":
        raise ValueError(f"--abc {folder}: holds tuned LQR seeds (\"controller\": "
                         f"\"{seeds.controller}\"), not ABCF centres: pass it with --lqr")
    if not seeds.seeds:
        raise ValueError(f"--abc {folder}: no seed of this run has tuned centres "
                         f"(seeds {list(seeds.failed_seeds)} found no finite cost)")
    now = (parameters or Parameters()).to_flat()
    out = []
    for s in seeds.seeds:
        r = seeds.results[s]
        c = abcf(r.centres, r.closed_loop, source=f"tuned centres of seed {s} from {folder}",
                 force_bound=force_bound)
        info: dict[str, Any] = {"seed": s, "seeds_group": ABCF_SEEDS,
                                "seeds_folder": str(folder), "abc_file": str(r.path),
                                "abc_sha256": hashlib.sha256(Path(r.path).read_bytes()
                                                             ).hexdigest()}
        note = _parameter_note(r.data.get("parameters"), now)
        if note:
            info["note"] = note
        out.append(replace(c, name=_seed_name(s), info={**c.info, **info}))
    if seeds.failed_seeds:
        out[0] = replace(out[0], info={**out[0].info, "note": (
            f"seeds {list(seeds.failed_seeds)} of {folder} found no finite cost and are "
            "left out")})
    return out


def _parameter_note(tuned_with: Any, now: Mapping[str, float]) -> str | None:
    if not isinstance(tuned_with, Mapping):
        return None
    diff = [k for k in now if k in tuned_with and isinstance(tuned_with[k], (int, float))
            and not np.isclose(float(tuned_with[k]), now[k], rtol=1e-12, atol=0.0)]
    return f"tuned with other parameters: {', '.join(diff)}" if diff else None


def lqr_seeds_contenders(folder: str | Path, parameters: Parameters | None = None,
                         force_bound: float | None = None) -> list[Contender]:
    """One tuned LQR contender per seed of a ``--controller lqr --seeds`` folder, ``"LQR s<N>"``.

    Parameters
    ----------
    folder : path
        The ``--out`` of ``python -m tuning.abc --controller lqr --seeds``
        (checked by :func:`tuning.seeds.summary.read_seeds`).
    parameters : Parameters, optional
        The comparison's plant: each seed's gain is re-designed from its
        tuned weights for it (:func:`analysis.contenders.tuned_lqr`); a seed
        tuned with other parameters gets an ``info["note"]``.
    force_bound : float, optional
        Clip of the commanded forces [N] (equal authority).

    Returns
    -------
    list of Contender
        In increasing seed order; ``info`` holds ``seed``, ``seeds_group``
        (``"LQR"``), ``seeds_folder``, ``lqr_file`` and its digest.

    Raises
    ------
    ValueError
        The loader's one-line messages, prefixed by ``--lqr FOLDER``; an
        ABCF seeds folder.
    """
    from tuning.seeds.summary import read_seeds as load_seeds

    folder = Path(folder)
    try:
        seeds = load_seeds(folder)
    except ValueError as exc:
        raise ValueError(f"--lqr {folder}: {exc}") from None
    if seeds.controller != "lqr":
        raise ValueError(f"--lqr {folder}: holds ABCF seeds, not a tuned LQR: pass it with "
                         "--abc, or tune the LQR with python -m tuning.abc --controller lqr "
                         "--seeds")
    if not seeds.seeds:
        raise ValueError(f"--lqr {folder}: no seed of this run has tuned weights "
                         f"(seeds {list(seeds.failed_seeds)} found no finite cost)")
    parameters = parameters or Parameters()
    now = parameters.to_flat()
    out = []
    for s in seeds.seeds:
        r = seeds.results[s]
        c = tuned_lqr(r, parameters, force_bound, f"tuned weights of seed {s} from {folder}",
                      name=LQR_GROUP.contender_name(s))
        info: dict[str, Any] = {"seed": s, "seeds_group": LQR_SEEDS, "seeds_folder": str(folder),
                                "lqr_file": str(r.path),
                                "lqr_sha256": hashlib.sha256(Path(r.path).read_bytes()
                                                             ).hexdigest()}
        note = _parameter_note(r.data.get("parameters"), now)
        if note:
            info["note"] = "; ".join(filter(None, (c.info.get("note"), note)))
        out.append(replace(c, info={**c.info, **info}))
    if seeds.failed_seeds:
        out[0] = replace(out[0], info={**out[0].info, "note": (
            f"seeds {list(seeds.failed_seeds)} of {folder} found no finite cost and are "
            "left out")})
    return out


def _group_of(contender: Contender) -> str | None:
    if "seed" not in contender.info:
        return None
    return contender.info.get("seeds_group", ABCF_SEEDS)


def seed_contender_names(result: Any, group: SeedsGroup | str | None = None) -> list[str]:
    """Names of a comparison's seed contenders: of ``group`` (``"ABCF"``, ``"LQR"``), or all."""
    label = group.label if isinstance(group, SeedsGroup) else group
    return [c.name for c in result.contenders
            if _group_of(c) is not None and (label is None or _group_of(c) == label)]


def seeds_groups(result: Any) -> list[SeedsGroup]:
    """The seeds groups with contenders in a comparison, in the order of :data:`GROUPS`."""
    present = {_group_of(c) for c in result.contenders}
    return [g for g in GROUPS if g.label in present]


def has_seeds(result: Any) -> bool:
    """Whether a :class:`analysis.compare.ComparisonResult` holds seed contenders (ABCF or LQR)."""
    return bool(seed_contender_names(result))


def _stats(values: Sequence[float]) -> dict[str, float]:
    a = np.asarray(values, float)
    std = float(a.std(ddof=1)) if a.size > 1 else 0.0
    return {"mean": float(a.mean()), "std": std, "min": float(a.min()), "max": float(a.max())}


def _group(group: SeedsGroup | str) -> SeedsGroup:
    if isinstance(group, SeedsGroup):
        return group
    for g in GROUPS:
        if g.label == group:
            return g
    raise ValueError(f"unknown seeds group {group!r}; valid: {', '.join(g.label for g in GROUPS)}")


def seeds_spread(result: Any, group: SeedsGroup | str = ABCF_GROUP
                 ) -> dict[str, dict[str, Any]]:
    """Every measure of a group's seeds, and its reduction, over the seeds, per case.

    Parameters
    ----------
    result : ComparisonResult
        With seed contenders (:func:`seeds_contenders`, :func:`lqr_seeds_contenders`).
    group : SeedsGroup or str
        ``ABCF_GROUP`` (default) or ``LQR_GROUP`` (or their labels).

    Returns
    -------
    dict
        ``[case]["values"][key]`` and ``[case]["reduction_vs_passive"][key]``
        -> ``{"mean", "std", "min", "max"}`` over the seeds whose run of that
        case did not diverge; ``[case]["seeds"]``: those seeds;
        ``[case]["diverged"]``: the others.
    """
    names = seed_contender_names(result, _group(group))
    seed_of = {c.name: c.info["seed"] for c in result.contenders if c.name in names}
    red = result.reductions()
    out: dict[str, dict[str, Any]] = {}
    for case in result.metrics:
        ok = [n for n in names if "error" not in result.metrics[case][n]]
        flats = [result.flat(case, n) for n in ok]
        keys = list(dict.fromkeys(k for f in flats for k in f))
        values = {k: _stats([f[k] for f in flats]) for k in keys if all(k in f for f in flats)}
        reds = [red.get(case, {}).get(n, {}) for n in ok]
        rkeys = list(dict.fromkeys(k for r in reds for k in r))
        reduction = {k: _stats([r[k] for r in reds]) for k in rkeys
                     if reds and all(k in r for r in reds)}
        out[case] = {"seeds": [seed_of[n] for n in ok],
                     "diverged": [seed_of[n] for n in names if n not in ok],
                     "values": values if ok else {}, "reduction_vs_passive": reduction}
    return out


def _spreads(result: Any) -> dict[str, dict[str, dict[str, Any]]]:
    """:func:`seeds_spread` of every group present, by label."""
    return {g.label: seeds_spread(result, g) for g in seeds_groups(result)}


def spread_rows(result: Any) -> list[dict[str, Any]]:
    """Rows of ``comparison.csv`` with each group's statistics over its seeds.

    Per case, group and statistic two rows: ``contender`` ``"<label> <stat> over seeds"``
    with the measures' statistic, and ``"<label> reduction_vs_passive <stat> over seeds"``
    with the reductions' (fractions), in the columns of the measures.
    """
    rows: list[dict[str, Any]] = []
    for label, spread in _spreads(result).items():
        for case in result.cases:
            sp = spread[case.name]
            for what, table in (("", sp["values"]), ("reduction_vs_passive ",
                                                     sp["reduction_vs_passive"])):
                for stat in STATISTICS:
                    rows.append({"case": case.name,
                                 "contender": f"{label} {what}{stat} over seeds",
                                 **{k: st[stat] for k, st in table.items()},
                                 "error": f"seeds {sp['seeds']}"
                                          + (f"; diverged {sp['diverged']}" if sp["diverged"]
                                             else "")})
    return rows


def _pm_text(st: Mapping[str, float] | None, scale: float, fmt: str) -> str:
    """``"mean +- std"`` of a statistic in display units (``"-"`` without one)."""
    if st is None:
        return "-"
    return f"{format(st['mean'] * scale, fmt)} +- {format(st['std'] * scale, fmt)}"


_RED_HEAD = "red. +- std"
"""Head of a group's reduction column: the mean reduction against the reference [%] +- its
sample std over the seeds."""


def _red_fmt(st: Mapping[str, float] | None) -> str:
    """One decimal of a percentage, none from 1000 % on (keeps the columns on the page)."""
    big = st is not None and max(abs(st["mean"]), abs(st["std"])) >= 10.0
    return ".0f" if big else ".1f"


def _pm(st: Mapping[str, float] | None, scale: float, width: int, fmt: str = ".4g") -> str:
    return " " + _pm_text(st, scale, fmt).rjust(width - 1)


def spread_table(result: Any, case: str, keys: Sequence[str] | None = None,
                 spread: Mapping[str, Any] | None = None) -> str:
    """Text table of one case: passive, each seeds group (mean +- std and reduction), others.

    Parameters
    ----------
    result : ComparisonResult
        With seed contenders (ABCF, LQR or both).
    case : str
    keys : sequence of str, optional
        Flattened keys (default: every measure).
    spread : dict, optional
        ``{label: seeds_spread(result, label)}`` for the groups present
        (computed when not given); a single :func:`seeds_spread` of the
        ABCF seeds is accepted too.

    Returns
    -------
    str
        Values in display units (mm, mrad, %); ``red.`` = reduction against
        the reference in percent, for a group its mean +- std over the seeds.
    """
    from analysis.compare import _SKIP_GROUPS, _label

    if case not in result.metrics:
        raise ValueError(f"unknown case {case!r}; valid: {', '.join(result.metrics)}")
    groups = seeds_groups(result)
    if spread is None:
        spread = _spreads(result)
    elif case in spread and "values" in spread[case]:  # one seeds_spread (ABCF's)
        spread = {ABCF_SEEDS: spread}
    sps = {g.label: spread[g.label][case] for g in groups}
    seeds = set(seed_contender_names(result))
    others = [n for n in result.names if n not in seeds]
    flats = {n: result.flat(case, n) for n in others}
    red = result.reductions().get(case, {})
    if keys is None:
        keys = list(dict.fromkeys([k for f in flats.values() for k in f]
                                  + [k for sp in sps.values() for k in sp["values"]]))
        keys = [k for k in keys if not k.startswith(_SKIP_GROUPS)]
    ref = result.reference
    labels = {key: _label(key) for key in keys}
    widths = {}  # a group's value and reduction columns, as wide as their widest cell
    for g in groups:
        sp = sps[g.label]
        values = [_pm_text(sp["values"].get(k), labels[k][1], ".3g") for k in keys]
        reds = [_pm_text(sp["reduction_vs_passive"].get(k), 100.0, _red_fmt(
            sp["reduction_vs_passive"].get(k))) for k in keys]
        widths[g.label] = (1 + max(len(t) for t in [f"{g.label} mean +- std", *values]),
                           1 + max(len(t) for t in [_RED_HEAD, *reds]))
    group_head = "".join(f"{g.label + ' mean +- std':>{widths[g.label][0]}s}"
                         f"{_RED_HEAD:>{widths[g.label][1]}s}" for g in groups)
    head = f"{'measure':30s}"
    for n in others:
        head += f"{n:>11s}" + ("" if n == ref or ref is None else f"{'red.':>8s}")
        if n == ref or (ref is None and n == others[0]):
            head += group_head
    if ref not in others:
        head += group_head
    lines = ["; ".join(f"{g.label} over {len(sps[g.label]['seeds'])} seed(s) "
                       f"{sps[g.label]['seeds']}"
                       + (f", diverged: {sps[g.label]['diverged']}" if sps[g.label]["diverged"]
                          else "") for g in groups)
             + ": mean +- std; red. = % reduction vs reference", head,
             "-" * len(head)]
    for key in keys:
        label, scale, shown = labels[key]
        row = f"{(label + ' [' + shown + ']')[:30]:30s}"
        group_cells = "".join(_pm(sps[g.label]["values"].get(key), scale, widths[g.label][0],
                                  ".3g")
                              + _pm(sps[g.label]["reduction_vs_passive"].get(key), 100.0,
                                    widths[g.label][1],
                                    _red_fmt(sps[g.label]["reduction_vs_passive"].get(key)))
                              for g in groups)
        for n in others:
            v = flats[n].get(key)
            row += f"{v * scale:11.4g}" if v is not None else f"{'-':>11s}"
            if n != ref and ref is not None:
                r = red.get(n, {}).get(key)
                row += f"{100 * r:7.1f}%" if r is not None else f"{'-':>8s}"
            if n == ref or (ref is None and n == others[0]):
                row += group_cells
        if ref not in others:
            row += group_cells
        lines.append(row)
    return "\n".join(lines)


def run_description(result: Any) -> list[str]:
    """The summary's lines on the start state, the notes and the cases."""
    lines = ["  start: " + ("each contender at its own rest on a flat road (no start-up "
                            "transient in a measure)" if result.rest else "zero state")]
    if result.notes:
        lines += ["", "Notes:"] + [f"  - {n}" for n in result.notes]
    lines += ["", "Cases:"]
    for c in result.cases:
        lines.append(f"  {c.name:13s} {c.description}; {c.road.duration:g} s, "
                     f"h = {c.road.dt * 1e3:.4g} ms, measures after {c.settle_time:g} s")
    return lines


def spread_summary_text(result: Any) -> str:
    """Contenders, notes, cases and every case's headline table, each seeds group as mean +- std."""
    from analysis.compare import HEADLINE

    seeds = set(seed_contender_names(result))
    groups = seeds_groups(result)
    spread = _spreads(result)
    lines = ["Contenders:"]
    for c in result.contenders:
        if c.name not in seeds:
            bound = c.info.get("force_bound_N")
            lines.append(f"  {c.name:10s} {c.info.get('source', '')}"
                         + (f"; forces within +-{bound:g} N" if bound is not None else ""))
    for g in groups:
        members = [c for c in result.contenders if c.name in seed_contender_names(result, g)]
        bound = members[0].info.get("force_bound_N")
        lines.append(f"  {g.label:10s} {len(members)} seed(s) of "
                     f"{members[0].info.get('seeds_folder')}: "
                     + ", ".join(str(c.info["seed"]) for c in members)
                     + (f"; forces within +-{bound:g} N" if bound is not None else ""))
    lines += run_description(result)
    lines += ["", "Headline measures (red. = reduction vs passive; "
                  + " and ".join(g.label for g in groups)
                  + ": mean +- sample std over the seeds):", ""]
    keys = [k for _, k in HEADLINE]
    for case in result.cases:
        lines += [f"{case.name}:", spread_table(result, case.name, keys, spread), ""]
    return "\n".join(lines)


def _annotate_clipped(ax: Any, xs: np.ndarray, vals: np.ndarray, floor: float) -> None:
    for xi, v in zip(xs, vals):
        if v < -floor:
            ax.annotate(f"{v:.0f} %", xy=(xi, -floor), xytext=(xi, -floor * 0.45), ha="center",
                        va="bottom", fontsize=7, bbox={"boxstyle": "round,pad=0.15",
                                                       "fc": "white", "ec": "none",
                                                       "alpha": 0.9},
                        arrowprops={"arrowstyle": "->", "lw": 0.8, "color": "k"})


def spread_reduction_figure(result: Any) -> Figure:
    """Reductions against the reference per case: each group's mean, std bars and range; others."""
    from analysis.compare import BAR_FLOOR, REDUCTION_MEASURES

    spread = _spreads(result)
    groups = [g.label for g in seeds_groups(result)]
    red = result.reductions()
    seeds = set(seed_contender_names(result))
    others = [n for n in result.names if n != result.reference and n not in seeds]
    bars = groups + others
    fig = new_figure((A4_PORTRAIT[0], 2.0 * len(result.cases) + 1.6), layout="constrained")
    axes = fig.subplots(len(result.cases), 1, squeeze=False)
    width = 0.8 / len(bars)
    x = np.arange(len(REDUCTION_MEASURES))
    for ax, case in zip(axes[:, 0], result.cases):
        for j, name in enumerate(bars):
            xs = x + (j - (len(bars) - 1) / 2) * width
            if name in groups:
                sp = spread[name][case.name]
                st = [sp["reduction_vs_passive"].get(k) for _, k in REDUCTION_MEASURES]
                mean = np.array([100 * s["mean"] if s else np.nan for s in st])
                std = np.array([100 * s["std"] if s else 0.0 for s in st])
                lo = np.array([100 * s["min"] if s else np.nan for s in st])
                hi = np.array([100 * s["max"] if s else np.nan for s in st])
                shown = np.clip(mean, -BAR_FLOOR, 100.0)
                first = name == groups[0]
                ax.bar(xs, shown, width, color=_GROUP_COLOURS.get(name, f"C{j}"),
                       label=f"{name}, mean over {len(sp['seeds'])} seeds")
                ax.errorbar(xs, shown, yerr=np.where(mean < -BAR_FLOOR, 0.0, std), fmt="none",
                            ecolor="k", capsize=3, lw=0.9, label="+- std" if first else None)
                ax.vlines(xs + width * 0.3, np.clip(lo, -BAR_FLOOR, 100.0),
                          np.clip(hi, -BAR_FLOOR, 100.0), color="C3", lw=1.6,
                          label="min .. max" if first else None)
                vals = mean
            else:
                vals = np.array([100 * red.get(case.name, {}).get(name, {}).get(k, np.nan)
                                 for _, k in REDUCTION_MEASURES])
                ax.bar(xs, np.clip(vals, -BAR_FLOOR, 100.0), width, label=name,
                       color=f"C{j + 2}")
            _annotate_clipped(ax, xs, vals, BAR_FLOOR)
        ax.set_ylim(-BAR_FLOOR * 1.05, 105.0)
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_xticks(x, [lab for lab, _ in REDUCTION_MEASURES], fontsize=8)
        ax.set_ylabel("reduction [%]")
        ax.set_title(case.description, fontsize=9)
        ax.grid(True, axis="y", alpha=0.3)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=min(len(labels), 4),
               fontsize=8, frameon=False)
    fig.suptitle(f"Reduction against the {result.reference} vehicle (positive = smaller);\n"
                 f"{' and '.join(groups)}: mean over the seeds, std bars, min-max line; "
                 f"clipped at -{BAR_FLOOR:g} %", fontsize=11)
    return fig


_SUMMARY_LINES = 80
"""Lines of the summary a page (the table pages' font holds 91)."""


def spread_pages(result: Any) -> list[Figure]:
    """The pages of ``comparison.pdf`` with seeds: summary, reductions, per case table and runs."""
    from analysis.compare import RIDE_OUTPUTS, plotted_span, table_pages

    spread = _spreads(result)
    over = " and ".join(g.label for g in seeds_groups(result))
    # the summary in the tables' font, so that the side-by-side columns fit without wrapping
    # (a few lines a page left for the wrapped provenance lines)
    pages = table_pages(f"Passive vs ABCF vs LQR ({over} over seeds): summary",
                        spread_summary_text(result), rows_per_page=_SUMMARY_LINES, header=0)
    pages.append(spread_reduction_figure(result))
    for case in result.cases:
        runs = result.results.get(case.name, {})
        span = plotted_span(case.road)
        pages.extend(table_pages(f"{case.name}: {case.description}",
                                 spread_table(result, case.name, spread=spread), header=3))
        pages.append(plot_responses(runs, RESPONSE_OUTPUTS,
                                    title=f"{case.description}: displacements ({over}: each "
                                          "seed)",
                                    road=case.road, measured_from=case.settle_time,
                                    t_range=span))
        pages.append(plot_responses(
            runs, RIDE_OUTPUTS,
            title=f"{case.description}: accelerations, travel, tyre loads, forces",
            measured_from=case.settle_time, t_range=span))
    return pages
