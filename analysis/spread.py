"""ABCF over several seeds in a comparison: one contender per seed, every measure as mean and spread.

``python -m analysis.compare --abc SEEDS_FOLDER`` (the ``--out`` of
``python -m tuning.abc --seeds 0-4``) compares the passive vehicle, the ABCF
vehicle of every seed and the LQR on the same cases. The seeds are read
through :func:`tuning.results.load_seeds` (each seed's result, and the
summary checked against them). The passive and LQR vehicles are simulated
once; each seed's ABCF once. Then, for every measure of every case, the
ABCF value and its reduction against the passive vehicle are summarised over
the seeds (:func:`seeds_spread`: mean, sample standard deviation, min and
max, as in ``seeds_summary.json``); the tables show ``mean +- std``
(:func:`spread_table`), the reduction chart error bars (std) and the
min-max range (:func:`spread_reduction_figure`), the response figures
every seed's trace.
"""

from __future__ import annotations

import hashlib
from dataclasses import replace
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np
from matplotlib.figure import Figure

from model.figures import A4_PORTRAIT, new_figure, text_pages
from model.parameters import Parameters
from model.plots import RESPONSE_OUTPUTS, plot_responses

from .contenders import Contender, abcf

__all__ = ["is_seeds", "seed_count", "spread_entry", "seeds_contenders", "seed_contender_names",
           "has_seeds", "seeds_spread",
           "spread_table", "spread_summary_text", "spread_reduction_figure", "spread_pages",
           "ABCF_SEEDS", "STATISTICS"]

ABCF_SEEDS = "ABCF"
"""Label of the ABCF vehicle over the seeds in tables and the JSON (``abcf_over_seeds``)."""
STATISTICS = ("mean", "std", "min", "max")
"""The statistics over the seeds (sample std, ``ddof = 1``; 0 for one seed)."""


def is_seeds(abc: str | Path | None) -> bool:
    """Whether an ``--abc`` value names a seeds folder (:func:`tuning.results.result_kind`)."""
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


def spread_entry(result: Any) -> dict[str, Any]:
    """``{"abcf_over_seeds": seeds_spread(result)}`` with seed contenders, else ``{}``."""
    return {"abcf_over_seeds": seeds_spread(result)} if has_seeds(result) else {}


def _seed_name(seed: int) -> str:
    return f"ABCF s{seed}"


def seeds_contenders(folder: str | Path, parameters: Parameters | None = None,
                     force_bound: float | None = None) -> list[Contender]:
    """One ABCF contender per seed of a seeds folder, named ``"ABCF s<N>"``.

    Parameters
    ----------
    folder : path
        The ``--out`` of ``python -m tuning.abc --seeds`` (checked by
        :func:`tuning.results.load_seeds`).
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
    from tuning.results import load_seeds

    folder = Path(folder)
    try:
        seeds = load_seeds(folder)
    except ValueError as exc:
        raise ValueError(f"--abc {folder}: {exc}") from None
    if not seeds.seeds:
        raise ValueError(f"--abc {folder}: no seed of this run has tuned centres "
                         f"(seeds {list(seeds.failed_seeds)} found no finite cost)")
    now = (parameters or Parameters()).to_flat()
    out = []
    for s in seeds.seeds:
        r = seeds.results[s]
        c = abcf(r.centres, r.closed_loop, source=f"tuned centres of seed {s} from {folder}",
                 force_bound=force_bound)
        info: dict[str, Any] = {"seed": s, "seeds_folder": str(folder),
                                "abc_file": str(r.path),
                                "abc_sha256": hashlib.sha256(Path(r.path).read_bytes()
                                                             ).hexdigest()}
        tuned_with = r.data.get("parameters")
        if isinstance(tuned_with, Mapping):
            diff = [k for k in now if k in tuned_with and isinstance(tuned_with[k], (int, float))
                    and not np.isclose(float(tuned_with[k]), now[k], rtol=1e-12, atol=0.0)]
            if diff:
                info["note"] = f"tuned with other parameters: {', '.join(diff)}"
        out.append(replace(c, name=_seed_name(s), info={**c.info, **info}))
    if seeds.failed_seeds:
        out[0] = replace(out[0], info={**out[0].info, "note": (
            f"seeds {list(seeds.failed_seeds)} of {folder} found no finite cost and are "
            "left out")})
    return out


def seed_contender_names(result: Any) -> list[str]:
    """Names of a comparison's ABCF seed contenders (those with ``info["seed"]``)."""
    return [c.name for c in result.contenders if "seed" in c.info]


def has_seeds(result: Any) -> bool:
    """Whether a :class:`analysis.compare.ComparisonResult` holds ABCF seed contenders."""
    return bool(seed_contender_names(result))


def _stats(values: Sequence[float]) -> dict[str, float]:
    a = np.asarray(values, float)
    std = float(a.std(ddof=1)) if a.size > 1 else 0.0
    return {"mean": float(a.mean()), "std": std, "min": float(a.min()), "max": float(a.max())}


def seeds_spread(result: Any) -> dict[str, dict[str, Any]]:
    """Every measure of the ABCF seeds, and its reduction, over the seeds, per case.

    Parameters
    ----------
    result : ComparisonResult
        With seed contenders (:func:`seeds_contenders`).

    Returns
    -------
    dict
        ``[case]["values"][key]`` and ``[case]["reduction_vs_passive"][key]``
        -> ``{"mean", "std", "min", "max"}`` over the seeds whose run of that
        case did not diverge; ``[case]["seeds"]``: those seeds;
        ``[case]["diverged"]``: the others.
    """
    names = seed_contender_names(result)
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


def _pm(st: Mapping[str, float] | None, scale: float, width: int, fmt: str = ".4g") -> str:
    if st is None:
        return f"{'-':>{width}s}"
    text = f"{format(st['mean'] * scale, fmt)} +- {format(st['std'] * scale, fmt)}"
    return " " + text.rjust(width - 1)


def spread_table(result: Any, case: str, keys: Sequence[str] | None = None,
                 spread: Mapping[str, Any] | None = None) -> str:
    """Text table of one case: passive, ABCF (mean +- std over the seeds) and reduction, others.

    Parameters
    ----------
    result : ComparisonResult
        With seed contenders.
    case : str
    keys : sequence of str, optional
        Flattened keys (default: every measure).
    spread : dict, optional
        :func:`seeds_spread` of ``result`` (computed when not given).

    Returns
    -------
    str
        Values in display units (mm, mrad, %); ``red.`` = reduction against
        the reference in percent, for ABCF its mean +- std over the seeds.
    """
    from .compare import _SKIP_GROUPS, _label

    if case not in result.metrics:
        raise ValueError(f"unknown case {case!r}; valid: {', '.join(result.metrics)}")
    spread = spread if spread is not None else seeds_spread(result)
    sp = spread[case]
    seeds = set(seed_contender_names(result))
    others = [n for n in result.names if n not in seeds]
    flats = {n: result.flat(case, n) for n in others}
    red = result.reductions().get(case, {})
    if keys is None:
        keys = list(dict.fromkeys([k for f in flats.values() for k in f] + list(sp["values"])))
        keys = [k for k in keys if not k.startswith(_SKIP_GROUPS)]
    ref = result.reference
    head = f"{'measure':30s}"
    for n in others:
        head += f"{n:>10s}" + ("" if n == ref or ref is None else f"{'red.':>8s}")
        if n == ref or (ref is None and n == others[0]):
            head += f"{'ABCF mean +- std':>20s}{'red. mean +- std':>18s}"
    if ref not in others:
        head += f"{'ABCF mean +- std':>20s}{'red. mean +- std':>18s}"
    lines = [f"ABCF over {len(sp['seeds'])} seed(s) {sp['seeds']}"
             + (f"; diverged: {sp['diverged']}" if sp["diverged"] else ""), head,
             "-" * len(head)]
    for key in keys:
        label, scale, shown = _label(key)
        row = f"{(label + ' [' + shown + ']')[:30]:30s}"
        abcf_cells = (_pm(sp["values"].get(key), scale, 20, ".3g")
                      + _pm(sp["reduction_vs_passive"].get(key), 100.0, 18, ".1f"))
        for n in others:
            v = flats[n].get(key)
            row += f"{v * scale:10.4g}" if v is not None else f"{'-':>10s}"
            if n != ref and ref is not None:
                r = red.get(n, {}).get(key)
                row += f"{100 * r:7.1f}%" if r is not None else f"{'-':>8s}"
            if n == ref or (ref is None and n == others[0]):
                row += abcf_cells
        if ref not in others:
            row += abcf_cells
        lines.append(row)
    return "\n".join(lines)


def spread_summary_text(result: Any) -> str:
    """Contenders, notes, cases and every case's headline table with ABCF as mean +- std."""
    from .compare import HEADLINE

    seeds = seed_contender_names(result)
    spread = seeds_spread(result)
    first = next(c for c in result.contenders if c.name in seeds)
    lines = ["Contenders:"]
    for c in result.contenders:
        if c.name not in seeds:
            lines.append(f"  {c.name:8s} {c.info.get('source', '')}")
    lines.append(f"  {'ABCF':8s} {len(seeds)} seed(s) of {first.info.get('seeds_folder')}: "
                 + ", ".join(str(c.info["seed"]) for c in result.contenders if c.name in seeds))
    if result.notes:
        lines += ["", "Notes:"] + [f"  - {n}" for n in result.notes]
    lines += ["", "Cases:"]
    for c in result.cases:
        lines.append(f"  {c.name:13s} {c.description}; {c.road.duration:g} s, "
                     f"h = {c.road.dt * 1e3:.4g} ms, measures after {c.settle_time:g} s")
    lines += ["", "Headline measures (red. = reduction vs passive; ABCF: mean +- sample std "
                  "over the seeds):", ""]
    keys = [k for _, k in HEADLINE]
    for case in result.cases:
        lines += [f"{case.name}:", spread_table(result, case.name, keys, spread), ""]
    return "\n".join(lines)


def spread_reduction_figure(result: Any) -> Figure:
    """Reductions against the reference per case: ABCF mean with std bars and range, others."""
    from .compare import BAR_FLOOR, REDUCTION_MEASURES

    spread = seeds_spread(result)
    red = result.reductions()
    seeds = set(seed_contender_names(result))
    others = [n for n in result.names if n != result.reference and n not in seeds]
    bars = [ABCF_SEEDS] + others
    fig = new_figure((A4_PORTRAIT[0], 2.0 * len(result.cases) + 1.6), layout="constrained")
    axes = fig.subplots(len(result.cases), 1, squeeze=False)
    width = 0.8 / len(bars)
    x = np.arange(len(REDUCTION_MEASURES))
    for ax, case in zip(axes[:, 0], result.cases):
        for j, name in enumerate(bars):
            xs = x + (j - (len(bars) - 1) / 2) * width
            if name == ABCF_SEEDS:
                st = [spread[case.name]["reduction_vs_passive"].get(k) for _, k in
                      REDUCTION_MEASURES]
                mean = np.array([100 * s["mean"] if s else np.nan for s in st])
                std = np.array([100 * s["std"] if s else 0.0 for s in st])
                lo = np.array([100 * s["min"] if s else np.nan for s in st])
                hi = np.array([100 * s["max"] if s else np.nan for s in st])
                shown = np.clip(mean, -BAR_FLOOR, 100.0)
                ax.bar(xs, shown, width, color="C0",
                       label=f"ABCF, mean over {len(spread[case.name]['seeds'])} seeds")
                ax.errorbar(xs, shown, yerr=np.where(mean < -BAR_FLOOR, 0.0, std), fmt="none",
                            ecolor="k", capsize=3, lw=0.9, label="+- std")
                ax.vlines(xs + width * 0.3, np.clip(lo, -BAR_FLOOR, 100.0),
                          np.clip(hi, -BAR_FLOOR, 100.0), color="C3", lw=1.6,
                          label="min .. max")
                vals = mean
            else:
                vals = np.array([100 * red.get(case.name, {}).get(name, {}).get(k, np.nan)
                                 for _, k in REDUCTION_MEASURES])
                ax.bar(xs, np.clip(vals, -BAR_FLOOR, 100.0), width, label=name,
                       color=f"C{j + 1}")
            for xi, v in zip(xs, vals):
                if v < -BAR_FLOOR:
                    ax.annotate(f"{v:.0f} %", xy=(xi, -BAR_FLOOR),
                                xytext=(xi, -BAR_FLOOR * 0.45), ha="center", va="bottom",
                                fontsize=7, bbox={"boxstyle": "round,pad=0.15", "fc": "white",
                                                  "ec": "none", "alpha": 0.9},
                                arrowprops={"arrowstyle": "->", "lw": 0.8, "color": "k"})
        ax.set_ylim(-BAR_FLOOR * 1.05, 105.0)
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_xticks(x, [lab for lab, _ in REDUCTION_MEASURES], fontsize=8)
        ax.set_ylabel("reduction [%]")
        ax.set_title(case.description, fontsize=9)
        ax.grid(True, axis="y", alpha=0.3)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=len(labels), fontsize=8,
               frameon=False)
    fig.suptitle(f"Reduction against the {result.reference} vehicle (positive = smaller);\n"
                 f"ABCF: mean over the seeds, std bars, min-max line; clipped at "
                 f"-{BAR_FLOOR:g} %", fontsize=11)
    return fig


def spread_pages(result: Any) -> list[Figure]:
    """The pages of ``comparison.pdf`` with seeds: summary, reductions, per case table and runs."""
    from .compare import RIDE_OUTPUTS, plotted_span, table_pages

    spread = seeds_spread(result)
    pages = [fig for _, fig in text_pages("Passive vs ABCF (over seeds) vs LQR: summary",
                                          spread_summary_text(result))]
    pages.append(spread_reduction_figure(result))
    for case in result.cases:
        runs = result.results.get(case.name, {})
        span = plotted_span(case.road)
        pages.extend(table_pages(f"{case.name}: {case.description}",
                                 spread_table(result, case.name, spread=spread), header=3))
        pages.append(plot_responses(runs, RESPONSE_OUTPUTS,
                                    title=f"{case.description}: displacements (ABCF: each seed)",
                                    road=case.road, measured_from=case.settle_time,
                                    t_range=span))
        pages.append(plot_responses(
            runs, RIDE_OUTPUTS,
            title=f"{case.description}: accelerations, travel, tyre loads, forces",
            measured_from=case.settle_time, t_range=span))
    return pages
