"""The blocks of docs/performance.md, of docs/fuzzy.md's benchmark and of README.md's job time.

Every number is read from the summary of a benchmark experiment (``python -m
bench.<name> --json``, :mod:`analysis.published.bench_summaries`): the wall times
from its ``machine`` section, headed by :func:`machine_heading` (the machine, the
date and the repeats of the medians), the counts from its ``results``. A statement
against a target is rendered from the same numbers (:func:`verdict`).
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

from analysis.published.format import Block, Summaries

__all__ = ["PERFORMANCE_BLOCKS", "machine_heading", "grouped", "sig", "duration", "ratio",
           "verdict", "default_kernel", "KERNEL_ROWS"]

KERNEL_ROWS = (("scalar exact", "scalar (CasADi chunk), exact"),
               ("avx2 exact", "AVX2 (4 lanes), exact"),
               ("avx512 only exact", "AVX-512 (8 lanes) alone, exact"),
               ("avx512+2 exact", "AVX-512 + AVX2 rest, exact"),
               ("scalar fast", "scalar twin, fast arithmetic"),
               ("avx2 fast", "AVX2, fast"),
               ("avx512 only fast", "AVX-512 alone, fast"),
               ("avx512+2 fast", "AVX-512 + AVX2 rest, fast"))
"""The configurations of ``bench.bench_kernel`` (without the thread count) and their labels."""

_MODEL_CASES = (("passive", "passive"), ("active", "active, zero force command"),
                ("closed_loop", "active + five ABCF controllers"))

_FUZZY_SHOWN = (("prod-prod-cog", "prod-prod-COG (default)"), ("min-min-cog", "min-min-COG"))

_FLAG_LABELS = ("prod-prod-cog", "min-min-cog", "min-min-mom")

_COMBINATIONS = ("prod-prod-cog", "prod-min-cog", "min-prod-cog", "min-min-cog", "prod-prod-mom",
                 "prod-min-mom", "min-prod-mom", "min-min-mom")

_VARIANTS = (("divisions as multiplications", "with the divisions made multiplications"),
             ("no square roots", "without the square roots"),
             ("no sines", "without the sines"),
             ("none of the three", "without all three"))

CLOCK_HZ = 3e9
"""The clock rate [Hz] of the bound of :func:`_kernel_limit` (an assumption, not a measurement)."""


def grouped(x: float) -> str:
    """A whole number with spaces between groups of three digits: ``1191.4`` -> ``"1 191"``.

    Parameters
    ----------
    x : float
        The number.

    Returns
    -------
    str
        Rounded to an integer.
    """
    return f"{round(x):,}".replace(",", " ")


def sig(x: float, digits: int = 3) -> str:
    """``x`` to ``digits`` significant digits, whole numbers of 4 or more digits grouped.

    Parameters
    ----------
    x : float
        The number (>= 0).
    digits : int
        Significant digits.

    Returns
    -------
    str
        For example ``"4.41"``, ``"44.1"``, ``"441"``, ``"1 191"``.
    """
    if x == 0:
        return "0"
    if abs(x) >= 10 ** (digits - 1):
        return grouped(x)
    decimals = max(0, digits - 1 - math.floor(math.log10(abs(x))))
    text = f"{x:.{decimals}f}"
    return grouped(float(text)) if "." not in text and abs(float(text)) >= 1000 else text


def duration(seconds: float) -> str:
    """A wall time with its unit: ns, us, ms or s, three significant digits.

    Parameters
    ----------
    seconds : float
        [s].

    Returns
    -------
    str
        For example ``"45.5 ns"``, ``"30.5 us"``, ``"4.41 ms"``, ``"1.30 s"``.
    """
    for scale, unit in ((1.0, "s"), (1e-3, "ms"), (1e-6, "us")):
        if seconds >= scale:
            return f"{sig(seconds / scale)} {unit}"
    return f"{sig(seconds / 1e-9)} ns"


def ratio(x: float) -> str:
    """A speed ratio: ``"5.6x"`` below 10, ``"373x"``, ``"1 370x"``, ``"1 210 000x"`` above.

    Parameters
    ----------
    x : float
        The ratio [-].

    Returns
    -------
    str
        One decimal below 10, else three significant digits as a whole number.
    """
    if x < 10:
        return f"{x:.1f}x"
    return f"{grouped(float(f'{x:.3g}'))}x"


def verdict(values: Sequence[float], target: float, at_most: bool = False) -> str:
    """``"met"`` when every value reaches the target, ``"not met"`` otherwise.

    Parameters
    ----------
    values : sequence of float
        The measured values.
    target : float
        The target.
    at_most : bool
        The target is an upper bound (a wall time), not a lower one (a ratio).

    Returns
    -------
    str
        ``"met"`` or ``"not met"``.
    """
    ok = all(v <= target for v in values) if at_most else all(v >= target for v in values)
    return "met" if ok else "not met"


def machine_heading(summary: Mapping[str, Any], medians: str) -> str:
    """The heading of a table of wall times: the machine, its load, the date, the repeats.

    Parameters
    ----------
    summary : mapping
        A benchmark's summary.
    medians : str
        What was taken of the repeats, e.g. ``"medians of 7"``.

    Returns
    -------
    str
        ``(wall times, machine-dependent: <machine>, load average a to b, <date>, <medians>)``.
    """
    m = summary["machine"]
    loads = [m["load_average_before"][0], m["load_average_after"][0]]
    return (f"(wall times, machine-dependent: {m['description']}, load average "
            f"{min(loads):.1f} to {max(loads):.1f}, {m['date']}, {medians})")


def _timings(summaries: Summaries, name: str) -> Mapping[str, Any]:
    return summaries[name]["machine"]["timings"]


def _repeats(summaries: Summaries, name: str) -> Mapping[str, int]:
    return summaries[name]["machine"]["repeats"]


def _model_table(summaries: Summaries) -> str:
    s = summaries["bench_model"]
    r, t, n = s["results"], _timings(summaries, "bench_model"), _repeats(summaries, "bench_model")
    head = machine_heading(s, f"medians of {n['compiled']} (CasADi VM {n['vm']}, SciPy "
                              f"{n['scipy']})")
    rows = [head, "", "| case | ops per RK4 step | compiled | states only | CasADi VM | SciPy RK45 "
            "| VM / compiled | SciPy / compiled | SciPy / states only |",
            "|---|---|---|---|---|---|---|---|---|"]
    for key, label in _MODEL_CASES:
        c, w = r["cases"][key], t[key]
        rows.append(f"| {label} | {grouped(c['operations'])} | {duration(w['compiled_s'])} | "
                    f"{duration(w['states_only_s'])} | {duration(w['vm_s'])} | "
                    f"{duration(w['scipy_s'])} | {ratio(w['vm_s'] / w['compiled_s'])} | "
                    f"{ratio(w['scipy_s'] / w['compiled_s'])} | "
                    f"{ratio(w['scipy_s'] / w['states_only_s'])} |")
    cold = {k: t[k]["compile_cold_s"] for k, _ in _MODEL_CASES}
    warm = [t[k]["compile_warm_s"] for k, _ in _MODEL_CASES]
    vm = [t[k]["vm_s"] / t[k]["compiled_s"] for k in ("active", "closed_loop")]
    scipy = {k: t[k]["scipy_s"] / t[k]["compiled_s"] for k, _ in _MODEL_CASES}
    met = [k for k, _ in _MODEL_CASES if scipy[k] >= 300]
    missed = [k for k, _ in _MODEL_CASES if scipy[k] < 300]
    names = {"passive": "the passive vehicle", "active": "the open-loop active one",
             "closed_loop": "the closed-loop active vehicle"}

    def listed(keys: Sequence[str]) -> str:
        return " and ".join(f"{names[k]} ({ratio(scipy[k])})" for k in keys)

    target = ("met for every case" if not missed else "not met for any case" if not met else
              f"met for {listed(met)} and not for {listed(missed)}")
    per_ms = {k: r["cases"][k]["scipy_rhs_calls"] / (r["steps"] * r["step_ms"])
              for k, _ in _MODEL_CASES}
    share = [1.0 - t[k]["states_only_s"] / t[k]["compiled_s"] for k, _ in _MODEL_CASES]
    outputs = sorted({r["cases"][k]["outputs"] for k, _ in _MODEL_CASES})
    rows += ["", f"Compile time of one plant, cold (empty cache): {duration(cold['passive'])} "
             f"passive, {duration(cold['active'])} active, {duration(cold['closed_loop'])} "
             f"closed loop; warm (library cached on disk, code generated again only to compute "
             f"its hash): {duration(min(warm))} to {duration(max(warm))}.", "",
             f"Against the targets: the compiled active simulation is {min(vm):.1f} to "
             f"{max(vm):.1f} times faster than the CasADi virtual machine (target 3x: "
             f"{verdict(vm, 3.0)}). Against SciPy the target of 300x is **{target}**. "
             f"SciPy's RK45 takes {per_ms['passive']:.2f} right-hand sides per millisecond of "
             f"the run on the passive vehicle, {per_ms['active']:.2f} on the open-loop active "
             f"one and {per_ms['closed_loop']:.2f} with the controllers in the loop. Recording "
             f"the {' or '.join(str(o) for o in outputs)} named outputs at every step is "
             f"{100 * min(share):.0f} to {100 * max(share):.0f} % of the compiled cost."]
    return "\n".join(rows)


def _fuzzy_summary_table(summaries: Summaries) -> str:
    s = summaries["bench_fuzzy"]
    r, t = s["results"], _timings(summaries, "bench_fuzzy")
    head = machine_heading(s, f"medians of {_repeats(summaries, 'bench_fuzzy')['every']}")
    sk = t.get("skfuzzy")
    rows = [head, "", f"Per evaluation of one Mamdani controller (fast formulation, batches of "
            f"{grouped(r['batch'])} through a mapped function whose copy overhead is "
            f"{duration(t['map_overhead_s'])} per element):", "",
            "| combination | operations | compiled C | CasADi VM | NumPy reference | "
            "scikit-fuzzy `ControlSystemSimulation` |", "|---|---|---|---|---|---|"]
    for key, label in _FUZZY_SHOWN:
        a = t["against"][key]
        skf = (f"{duration(sk['scalar_s'])} per scalar input, {duration(sk['array_s'])} per "
               f"input in array mode" if sk and key == "min-min-cog" else "-")
        rows.append(f"| {label} | {r['operations'][key]['fast']} | {duration(a['compiled_s'])} | "
                    f"{duration(a['vm_s'])} | {duration(a['numpy_s'])} | {skf} |")
    if sk:
        scalar = [sk["scalar_s"] / t["against"][k]["compiled_s"] for k, _ in _FUZZY_SHOWN]
        array = [sk["array_s"] / t["against"][k]["compiled_s"] for k, _ in _FUZZY_SHOWN]
        rows += ["", f"The compiled controller is {ratio(min(scalar))} to {ratio(max(scalar))} "
                 f"faster than scikit-fuzzy's `ControlSystemSimulation` used one input at a "
                 f"time (target 10 000x: {verdict(scalar, 1e4)}) and {ratio(min(array))} to "
                 f"{ratio(max(array))} faster than its array mode."]
    return "\n".join(rows)


def _tuning_table(summaries: Summaries) -> str:
    s = summaries["bench_tuning"]
    r, t, n = s["results"], _timings(summaries, "bench_tuning"), _repeats(summaries, "bench_tuning")
    b = r["batch"]
    speedup = t["batch_1_thread_s"] / t["batch_2_threads_s"]
    rows = [machine_heading(s, f"medians of {n['one_compiled']} (CasADi VM {n['one_vm']}; the "
                               f"tuning run and the cold build: one run each)"), "",
            "| what | figure |", "|---|---|",
            f"| one closed-loop step (plant RK4, five controllers, cost accumulators) | "
            f"{grouped(r['step_instructions'])} instructions (the five controllers "
            f"{grouped(r['controller_instructions'])}) |",
            f"| one training simulation ({grouped(r['steps'])} steps), compiled | "
            f"{duration(t['one_compiled_s'])} ({duration(t['one_compiled_s'] / r['steps'])} "
            f"per step) |",
            f"| the same on the CasADi VM | {duration(t['one_vm_s'])} "
            f"({ratio(t['one_vm_s'] / t['one_compiled_s'])} slower) |",
            f"| batch of {b} candidates, 1 thread | {duration(t['batch_1_thread_s'])} "
            f"({b / t['batch_1_thread_s']:.0f} simulations/s) |",
            f"| batch of {b} candidates, 2 threads | {duration(t['batch_2_threads_s'])} "
            f"({b / t['batch_2_threads_s']:.0f} simulations/s): speed-up {speedup:.2f}x, "
            f"parallel efficiency {100 * speedup / 2:.0f} % |"]
    if "tuning_s" in t:
        sims = r["tuning_simulations"]
        rows += [f"| default tuning run, {grouped(sims)} simulations, compile cached | "
                 f"{duration(t['tuning_s'])} ({duration(t['tuning_s'] / sims)} per simulation) |",
                 f"| closed-loop build, cold cache (code generation + gcc) | "
                 f"{duration(t['cold_build_s'])} |"]
    return "\n".join(rows)


def _jobs(summaries: Summaries) -> tuple[Mapping[str, Any], Mapping[str, Any] | None]:
    jobs = [j for j in _timings(summaries, "bench_main_job")["jobs"] if j["this_tree"]]
    with_pdf = next(j for j in jobs if j["pdf"])
    return with_pdf, next((j for j in jobs if not j["pdf"]), None)


def _main_job_time(summaries: Summaries) -> str:
    s = summaries["bench_main_job"]
    job, _ = _jobs(summaries)
    times = job["times_s"]
    return (f"**The main job**, `python -m tuning.abc --quiet`, wall time of the whole command "
            f"(Python start-up, imports, the cached compiled loop, the tuning, the final "
            f"evaluations, the PDF report), warm cache: **{duration(job['median_s'])}** "
            f"(median of {len(times)}, {duration(min(times))} to {duration(max(times))}). "
            f"Target: under 20 s ({verdict([job['median_s']], 20.0, at_most=True)}). "
            + machine_heading(s, f"median of {len(times)}"))


def _readme_job_time(summaries: Summaries) -> str:
    s = summaries["bench_main_job"]
    job, _ = _jobs(summaries)
    return (f"On {s['machine']['description']}, the main job took {duration(job['median_s'])} "
            f"with the compiled code cached (wall time, machine-dependent: the median of "
            f"{len(job['times_s'])} run{'s' if len(job['times_s']) != 1 else ''} on "
            f"{s['machine']['date']}, load average "
            f"{s['machine']['load_average_before'][0]:.1f}; docs/performance.md).")


def default_kernel(configurations: Sequence[str]) -> str | None:
    """The vectorised kernel ``kernel="auto"`` takes, among the configurations measured.

    Parameters
    ----------
    configurations : sequence of str
        ``bench.bench_kernel``'s configuration names (``"avx2 exact 1T"``, ...).

    Returns
    -------
    str or None
        ``"avx512+2"``, ``"avx512"`` or ``"avx2"``; None without a vector set.
    """
    for name in ("avx512+2", "avx512", "avx2"):
        if f"{name} exact 1T" in configurations:
            return name
    return None


def _kernel(summaries: Summaries) -> tuple[Mapping[str, Any], Mapping[str, Any], str | None]:
    r = summaries["bench_kernel"]["results"]
    return r, _timings(summaries, "bench_kernel"), default_kernel(r["configurations"])


def _kernel_table(summaries: Summaries) -> str:
    r, t, best = _kernel(summaries)
    batch, steps = t["batch_s"], r["steps"]
    base = batch["scalar exact 1T"]
    rows = [machine_heading(summaries["bench_kernel"],
                            f"medians of {_repeats(summaries, 'bench_kernel')['batch']}, "
                            f"the configurations interleaved repeat by repeat"), "",
            f"Batches of {r['batch']} candidates of the {grouped(steps)}-step training road:", "",
            "| kernel | batch, 1 thread | simulations/s per core | x scalar | batch, 2 threads | "
            "parallel efficiency |", "|---|---|---|---|---|---|"]
    for key, label in KERNEL_ROWS:
        one, two = batch.get(f"{key} 1T"), batch.get(f"{key} 2T")
        if one is None:
            continue
        if best is not None and key.startswith(best + " "):
            label = f"**{label}{' (the default)' if key.endswith('exact') else ''}**"
        rows.append(f"| {label} | {duration(one)} | {r['batch'] / one:.0f} | "
                    f"{base / one:.2f} | {duration(two)} | {one / two / 2:.2f} |")
    per_step = {k: batch[f"{k} 1T"] / r["batch"] / steps for k in
                ("scalar exact", f"{best} exact", f"{best} fast") if f"{k} 1T" in batch}
    text = f"({duration(per_step['scalar exact'])} per simulation step for the scalar kernel"
    if best:
        text += (f", {duration(per_step[best + ' exact'])} exact and "
                 f"{duration(per_step[best + ' fast'])} fast for the default vectorised one")
    return "\n".join(rows) + "\n\n" + text + ", one thread.)"


def _kernel_runs(summaries: Summaries) -> str:
    r, t, best = _kernel(summaries)
    tt = t["tuning_s"]
    n = _repeats(summaries, "bench_kernel")
    keys = [k for k in ("scalar exact", f"{best} exact", f"{best} fast") if k in tt]
    labels = {"scalar exact": "scalar, exact", f"{best} exact": "vectorised, exact (default)",
              f"{best} fast": "vectorised, fast"}
    rows = [machine_heading(summaries["bench_kernel"], f"medians of {n['tuning']}"), "",
            "Whole runs, 2 threads, compile cached:", "",
            "| | " + " | ".join(labels[k] for k in keys) + " |", "|---" * (len(keys) + 1) + "|",
            f"| `tune()`, {grouped(r['tuning_simulations'])} simulations | "
            + " | ".join(duration(tt[k]) for k in keys) + " |",
            "| per simulation | " + " | ".join(duration(tt[k] / r["tuning_simulations"])
                                              for k in keys) + " |"]
    if "main_job_s" in t:
        rows += ["", f"The main job `python -m tuning.abc`, warm cache, took "
                 f"{duration(t['main_job_s'])} wall in the same run (median of {n['main_job']})."]
    return "\n".join(rows)


def _kernel_scipy(summaries: Summaries) -> str:
    r, t, best = _kernel(summaries)
    sc = t["scipy"]
    rows = [machine_heading(summaries["bench_kernel"],
                            f"SciPy one run, the batches medians of "
                            f"{_repeats(summaries, 'bench_kernel')['scipy_batch']}"), "",
            f"SciPy `solve_ivp` (RK45, rtol 1e-6, atol 1e-9, the NumPy right-hand side of "
            f"`bench.bench_model`, the Table 3 controllers evaluated continuously) took "
            f"{duration(sc['solve_ivp_s'])} for one training run ({grouped(r['scipy_rhs_calls'])} "
            f"right-hand sides). Per simulation in a batch of {r['batch']} Table 3 runs, in the "
            f"same run:", "", "| kernel | 1 thread | SciPy / this | 2 threads | SciPy / this |",
            "|---|---|---|---|---|"]
    for key, label in (("scalar exact", "scalar, exact"), (f"{best} exact", "vectorised, exact"),
                       (f"{best} fast", "vectorised, fast")):
        cells = []
        for threads in (1, 2):
            b = sc["batch_s"].get(f"{key} {threads}T")
            if b is None:
                cells += ["-", "-"]
                continue
            per = b / r["batch"]
            cells += [duration(per), ratio(sc["solve_ivp_s"] / per)]
        rows.append(f"| {label} | " + " | ".join(cells) + " |")
    return "\n".join(rows)


def _kernel_breakdown(summaries: Summaries) -> str:
    r, t, _ = _kernel(summaries)
    if "breakdown_s" not in t:
        return "(The breakdown of the exact kernel was not measured in this run.)"
    b, lanes = t["breakdown_s"], r["breakdown_lanes"]
    labels = dict(_VARIANTS, **{"divisions as multiplications": f"with its "
                                f"{r['breakdown_divisions']} divisions made multiplications"})
    parts = ", ".join(f"{labels[key]} {duration(b[key] / 1000)} "
                      f"({100 * b[key] / b['exact']:.0f} %)" for key, _ in _VARIANTS)
    return (f"What the exact {lanes}-lane step is made of (the same source with the costly "
            f"operations removed, numbers wrong, timing only; `bench.bench_kernel`, same run): "
            f"{duration(b['exact'] / 1000)} per {lanes}-lane step; {parts}. Division, square root "
            f"and libm's sine are {100 * (1 - b['none of the three'] / b['exact']):.0f} % of the "
            f"exact kernel. "
            + machine_heading(summaries["bench_kernel"],
                              f"medians of {_repeats(summaries, 'bench_kernel')['breakdown']}"))


def _kernel_targets(summaries: Summaries) -> str:
    r, t, best = _kernel(summaries)
    batch, sc = t["batch_s"], t["scipy"]
    base = batch["scalar exact 1T"]
    exact, fast = base / batch[f"{best} exact 1T"], base / batch[f"{best} fast 1T"]
    job, no_pdf = _jobs(summaries)
    parts = _timings(summaries, "bench_main_job").get("parts", {})
    per = {a: sc["batch_s"][f"{best} {a} 1T"] / r["batch"] for a in ("exact", "fast")}
    scipy = {a: sc["solve_ivp_s"] / per[a] for a in per}
    eff = {a: batch[f"{best} {a} 1T"] / batch[f"{best} {a} 2T"] / 2 for a in ("exact", "fast")}
    scalar_eff = batch["scalar exact 1T"] / batch["scalar exact 2T"] / 2
    report = (parts["import_report_s"] + parts["figures_s"] + parts["pdf_s"]) if parts else None
    lines = [machine_heading(summaries["bench_kernel"], "the medians above") + ":", "",
             f"- vectorised >= 4x the scalar kernel's per-core throughput on the default tuning "
             f"batches: with the fast arithmetic {fast:.2f}x "
             f"(**{verdict([fast], 4.0)}**), with the exact one, the default, {exact:.2f}x "
             f"(**{verdict([exact], 4.0)}**).",
             f"- main job <= 3 s wall on 2 cores: **{verdict([job['median_s']], 3.0, True)}** "
             f"({duration(job['median_s'])}, median of {len(job['times_s'])}, "
             f"`bench.bench_main_job`"
             + (f"; {duration(no_pdf['median_s'])} with `--no-pdf`" if no_pdf else "")
             + (f"; the PDF report, import, figures and rendering, {duration(report)} of it"
                if report is not None else "") + ").",
             f"- closed loop in a batch >= 1 500x SciPy per simulation (one thread): exact "
             f"{ratio(scipy['exact'])} (**{verdict([scipy['exact']], 1500.0)}**), fast "
             f"{ratio(scipy['fast'])} (**{verdict([scipy['fast']], 1500.0)}**).",
             f"- two-thread efficiency >= 0.9 with the vectorised kernel: "
             f"**{verdict(list(eff.values()), 0.9)}** ({eff['exact']:.2f} exact, "
             f"{eff['fast']:.2f} fast; the scalar kernel {scalar_eff:.2f} in the same run)."]
    return "\n".join(lines)


def _kernel_limit(summaries: Summaries) -> str:
    r, t, best = _kernel(summaries)
    n, steps = r["step_instructions"], r["steps"]
    lanes = 8 if best and best.startswith("avx512") else 4 if best else 1
    cycles = n / lanes / 2
    runs = r["tuning_simulations"]
    total = cycles * steps * runs
    cycles_total = f"{total:.2g}".replace("e+0", "e").replace("e+", "e")
    per_step = t["batch_s"][f"{best} exact 1T"] / r["batch"] / steps
    bound = n / lanes / CLOCK_HZ
    text = (f"The limit: the closed-loop step is {grouped(n)} CasADi instructions; with "
            f"{lanes} lanes, 2 cores and one operation per cycle it would cost "
            f"{grouped(n)} / {lanes} / 2 = {cycles:.0f} cycles per simulation step, "
            f"{grouped(steps)} steps and {grouped(runs)} runs {cycles_total} cycles, "
            f"{total / CLOCK_HZ:.2f} s for the whole tuning at {CLOCK_HZ / 1e9:g} GHz. "
            f"The exact vectorised kernel runs at {duration(per_step)} per simulation step on "
            f"one core, {per_step / bound:.1f} times that bound per core")
    b = t.get("breakdown_s")
    if b:
        text += (f"; without division, square root and sine it would be "
                 f"{duration(per_step * b['none of the three'] / b['exact'])}")
    return text + ". " + machine_heading(summaries["bench_kernel"], "the medians above")


def _main_job_parts(summaries: Summaries) -> str:
    p = _timings(summaries, "bench_main_job")["parts"]
    pages = ", ".join(f"{x:.2f}" for x in p["pages_s"])
    rows = [machine_heading(summaries["bench_main_job"], "one run in one process, "
                            "`bench.bench_main_job --parts`"), "",
            "| part | wall time |", "|---|---|",
            f"| `import tuning.abc` (NumPy, CasADi; no matplotlib, SciPy or control) | "
            f"{duration(p['import_job_s'])} |",
            f"| compiled loop ready (code generated again for its hash, cached library loaded) | "
            f"{duration(p['build_s'])} |",
            f"| `tune()`: 1 220 simulations on 2 threads, 30 checkpoints | "
            f"{duration(p['tuning_s'])} |",
            f"| final evaluations (tuned and Table 3, training and flat road) | "
            f"{duration(p['evaluation_s'])} |",
            f"| import of matplotlib, its PDF backend and `tuning.report` | "
            f"{duration(p['import_report_s'])} |",
            f"| the report's figures | {duration(p['figures_s'])} |",
            f"| PDF rendering, pages 1 to {len(p['pages_s'])} | {duration(p['pdf_s'])} "
            f"({pages} s) |",
            f"| result files and manifest | {duration(p['result_files_s'])} |"]
    return "\n".join(rows)


def _main_job_pdf(summaries: Summaries) -> str:
    job, no_pdf = _jobs(summaries)
    rows = [machine_heading(summaries["bench_main_job"], f"medians of {len(job['times_s'])}, "
                            f"each job a fresh interpreter, the variants interleaved"), "",
            "| job | median | min | runs |", "|---|---|---|---|"]
    for label, j in (("`python -m tuning.abc --quiet`", job),
                     ("the same with `--no-pdf`", no_pdf)):
        if j is not None:
            rows.append(f"| {label} | {duration(j['median_s'])} | {duration(min(j['times_s']))} | "
                        + ", ".join(f"{x:.2f}" for x in j["times_s"]) + " |")
    if no_pdf is not None:
        rows += ["", f"The report costs {duration(job['median_s'] - no_pdf['median_s'])} of the "
                 f"job's wall time. **Target (<= 3 s): "
                 f"{verdict([job['median_s']], 3.0, at_most=True)}.**"]
    return "\n".join(rows)


def _fuzzy_flags(summaries: Summaries) -> str:
    f = _timings(summaries, "bench_fuzzy")["flags"]
    rows = [machine_heading(summaries["bench_fuzzy"],
                            f"medians of {_repeats(summaries, 'bench_fuzzy')['every']}"), "",
            "| ns per evaluation | c99 (libm) | gnu89 | gnu89 `-fno-semantic-interposition` |",
            "|---|---|---|---|"]
    for label in _FLAG_LABELS:
        x = f[label]
        rows.append(f"| {label} | {x['c99_s'] * 1e9:.1f} | {x['gnu89_s'] * 1e9:.1f} | "
                    f"{x['gnu89_no_semantic_interposition_s'] * 1e9:.1f} |")
    return "\n".join(rows)


def _fuzzy_combinations(summaries: Summaries) -> str:
    s = summaries["bench_fuzzy"]
    r, t = s["results"], _timings(summaries, "bench_fuzzy")
    rows = [machine_heading(s, f"medians of {_repeats(summaries, 'bench_fuzzy')['every']}"), "",
            f"Batches of {grouped(r['batch'])} (compiled) and {grouped(r['batch_vm'])} (VM) "
            f"evaluations; a mapped function that only copies its input costs "
            f"{t['map_overhead_s'] * 1e9:.1f} ns per element. ns per evaluation:", "",
            "| and-impl-defuzz | ops fast | ops naive | C fast | C naive | VM fast | VM naive |",
            "|---|---|---|---|---|---|---|"]
    default = "prod-prod-cog"
    order = [k for k in _COMBINATIONS if k in t["combinations"]]
    for label in order + sorted(set(t["combinations"]) - set(order)):
        c = t["combinations"][label]
        ops = r["operations"][label]
        fast = f"{c['c_fast_s'] * 1e9:.1f}"
        rows.append(f"| {label} | {ops['fast']} | {ops['naive']} | "
                    f"{'**' + fast + '**' if label == default else fast} | "
                    f"{c['c_naive_s'] * 1e9:.1f} | {sig(c['vm_fast_s'] * 1e9)} | "
                    f"{sig(c['vm_naive_s'] * 1e9)} |")
    return "\n".join(rows)


def _fuzzy_against(summaries: Summaries) -> str:
    s = summaries["bench_fuzzy"]
    r, t = s["results"], _timings(summaries, "bench_fuzzy")
    a, mm = t["against"]["prod-prod-cog"], t["against"]["min-min-cog"]
    c = a["compiled_s"]
    rows = [machine_heading(s, f"medians of {_repeats(summaries, 'bench_fuzzy')['every']}"), "",
            "| | time | compiled is faster by |", "|---|---|---|",
            f"| compiled C, prod-prod-cog | {duration(c)} | 1 |",
            f"| CasADi VM, prod-prod-cog | {duration(a['vm_s'])} | {ratio(a['vm_s'] / c)} |",
            f"| NumPy reference, prod-prod-cog | {duration(a['numpy_s'])} | "
            f"{ratio(a['numpy_s'] / c)} |"]
    sk = t.get("skfuzzy")
    if sk:
        m = mm["compiled_s"]
        rows += [f"| scikit-fuzzy `ControlSystemSimulation`, scalar inputs (its usual use), "
                 f"min-min-centroid | {duration(sk['scalar_s'])} | {ratio(sk['scalar_s'] / c)} "
                 f"(vs compiled min-min-cog {duration(m)}: {ratio(sk['scalar_s'] / m)}) |",
                 f"| scikit-fuzzy, array inputs (one call for {grouped(r['skfuzzy_array_points'])}"
                 f" points) | {duration(sk['array_s'])} | {ratio(sk['array_s'] / c)} "
                 f"(min-min-cog: {ratio(sk['array_s'] / m)}) |", "",
                 f"The target (compiled at least 10 000x faster than scikit-fuzzy) is "
                 f"**{verdict([sk['scalar_s'] / c, sk['scalar_s'] / m], 1e4)}** against scalar "
                 f"use ({ratio(sk['scalar_s'] / m)} for the same combination); against "
                 f"scikit-fuzzy's array mode the ratio is {ratio(sk['array_s'] / m)}."]
    n = r["budget_evaluations"]
    rows += ["", f"The closed loop's 5 controllers x 10 000 steps x 1 220 runs = {n / 1e6:.0f} "
             f"million evaluations cost {n * c:.2f} s of one core when evaluated once per step "
             f"(four times that if evaluated at every RK4 stage)."]
    return "\n".join(rows)


PERFORMANCE_BLOCKS: tuple[Block, ...] = (
    Block("perf_model", ("bench_model",), _model_table),
    Block("perf_fuzzy", ("bench_fuzzy",), _fuzzy_summary_table),
    Block("perf_tuning", ("bench_tuning",), _tuning_table),
    Block("perf_main_job_time", ("bench_main_job",), _main_job_time),
    Block("perf_kernel", ("bench_kernel",), _kernel_table),
    Block("perf_kernel_runs", ("bench_kernel",), _kernel_runs),
    Block("perf_kernel_scipy", ("bench_kernel",), _kernel_scipy),
    Block("perf_kernel_breakdown", ("bench_kernel",), _kernel_breakdown),
    Block("perf_kernel_targets", ("bench_kernel", "bench_main_job"), _kernel_targets),
    Block("perf_kernel_limit", ("bench_kernel",), _kernel_limit),
    Block("perf_main_job_parts", ("bench_main_job",), _main_job_parts),
    Block("perf_main_job_pdf", ("bench_main_job",), _main_job_pdf),
    Block("fuzzy_flags", ("bench_fuzzy",), _fuzzy_flags),
    Block("fuzzy_combinations", ("bench_fuzzy",), _fuzzy_combinations),
    Block("fuzzy_against", ("bench_fuzzy",), _fuzzy_against),
    Block("readme_job_time", ("bench_main_job",), _readme_job_time),
)
"""The blocks of docs/performance.md, docs/fuzzy.md's benchmark and README.md's job time."""
