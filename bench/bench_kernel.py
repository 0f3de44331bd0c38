"""Benchmark of the batch kernels: scalar vs vectorised vs threads, side by side.

Prints, measured in this one process with the configurations interleaved
repeat by repeat (so a neighbour's load hits them alike), medians over
repeats:

- per-core throughput (simulations per second, one thread) of the scalar
  kernel (CasADi's compiled chunk) and of the vectorised kernels (AVX2, 4
  lanes; AVX-512, 8 lanes, alone or with the rest of a batch on AVX2, the
  default "avx512+2"), on the default tuning's batch shape: batches of
  20 candidates of the 9 s training road (9 001 steps), 61 of which make the
  1 220 runs of ``python -m tuning.abc``; in the exact arithmetic (the
  default, bit-identical across kernels) and the fast one (polynomial sine,
  reciprocals of run constants);
- the same on two threads, and the parallel efficiency;
- the default tuning run (1 220 simulations; 3 cycles with ``--quick``) per kernel, and (not
  with ``--quick``) the wall time
  of the main job ``python -m tuning.abc`` with a warm cache;
- SciPy ``solve_ivp`` (RK45, rtol 1e-6, atol 1e-9, the NumPy right-hand side
  of bench.bench_model) on one Table 3 training run against the time per
  simulation in a batch of 20 Table 3 runs.

- what the exact AVX-512 kernel's time is made of: the same source compiled
  with its divisions made multiplications, without square roots, without
  sines, without all three (wrong numbers, timing only; not with ``--quick``).

Run: python -m bench.bench_kernel [--repeats 7] [--tuning-repeats 1] [--skip-tuning]
     [--skip-scipy] [--skip-breakdown] [--quick] [--json FILE]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from bench._timing import Record, median_time

from model.controllers.abcf import TABLE3
from model.compute.compiled import CompileOptions
from model.compute.cpu import isa_by_name, vector_isas
from model.parameters import Parameters
from tuning.closed_loop import TrainingLoop
from tuning.settings import TuningSettings
from tuning.tune import tune

BATCH = 20
"""Candidates per batch in the default tuning (lock-step colonies)."""
FAST = dict(sine="polynomial", reciprocals=True)


def _loop(kernel: str, isa: str | None, workers: int, fast: bool,
          narrow: bool = True) -> TrainingLoop:
    """The training loop with a given kernel, instruction set, threads and arithmetic."""
    loop = TrainingLoop(workers=workers,
                        compile=CompileOptions(kernel=kernel, **(FAST if fast else {})))
    if isa is not None and (loop.runner.lanes != isa_by_name(isa).lanes or not narrow):
        import casadi as ca

        from model.compute.batch import BatchCostRunner
        from model.feedback import controlled_signals
        r = loop.runner
        m = ca.SX.sym("m", len(r.plant.measurement_names))
        z, _ = controlled_signals(r.plant, m)
        loop.runner = BatchCostRunner(r.plant, ca.Function("abcf_errors", [m], [-z]),
                                      r.controller, workers=workers, name="abcf_cost",
                                      kernel="simd", isa=isa_by_name(isa), narrow=narrow,
                                      compile=CompileOptions(**(FAST if fast else {})))
    return loop


def interleaved(fns: dict[str, callable], repeats: int, warmup: bool = True
                ) -> dict[str, float]:
    """Median wall time [s] of each function, the functions called in turn each repeat,
    after one untimed call of each when ``warmup`` is true."""
    times: dict[str, list[float]] = {k: [] for k in fns}
    for f in fns.values() if warmup else ():
        f()  # warm-up: pages, caches
    for _ in range(repeats):
        for k, f in fns.items():
            t0 = time.perf_counter()
            f()
            times[k].append(time.perf_counter() - t0)
    return {k: float(np.median(v)) for k, v in times.items()}


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark, print its tables and, with ``--json``, write them.

    Parameters
    ----------
    argv : list of str, optional
        Command-line arguments (``sys.argv[1:]`` when omitted).

    Returns
    -------
    int
        Exit status, 0.
    """
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--tuning-repeats", type=int, default=1)
    ap.add_argument("--skip-tuning", action="store_true")
    ap.add_argument("--skip-scipy", action="store_true")
    ap.add_argument("--skip-breakdown", action="store_true")
    ap.add_argument("--quick", action="store_true",
                    help="one repeat, a tuning of 3 cycles, no main job, no breakdown")
    ap.add_argument("--json", type=Path, help="also write the numbers to this JSON file")
    args = ap.parse_args(argv)
    record = Record("python -m bench.bench_kernel " + " ".join(sys.argv[1:] if argv is None
                                                              else argv))
    settings = TuningSettings(cycles=3) if args.quick else TuningSettings()
    if args.quick:
        args.repeats, args.tuning_repeats, args.skip_breakdown = 1, 1, True
    isas = [i.name for i in reversed(vector_isas())]  # avx2 first
    print(f"CPU vector sets: {', '.join(isas) or 'none'}; {os.cpu_count()} cores; "
          f"medians over {args.repeats} interleaved repeats")
    rng = np.random.default_rng(0)
    batch = rng.uniform(-500, 500, (BATCH, 5, 7))

    configs: dict[str, TrainingLoop] = {}
    for fast in (False, True):
        tag = "fast" if fast else "exact"
        for workers in (1, 2):
            configs[f"scalar {tag} {workers}T"] = _loop("scalar", None, workers, fast)
            for isa in isas:
                if isa == "avx512" and "avx2" in isas:
                    configs[f"avx512 only {tag} {workers}T"] = _loop("simd", isa, workers, fast,
                                                                     narrow=False)
                    configs[f"avx512+2 {tag} {workers}T"] = _loop("simd", isa, workers, fast)
                else:
                    configs[f"{isa} {tag} {workers}T"] = _loop("simd", isa, workers, fast)
    steps = configs["scalar exact 1T"].road.t.size
    step = configs["scalar exact 1T"].runner.stepper.step
    print(f"batch: {BATCH} candidates x {steps} steps; closed-loop cost step "
          f"{step.n_instructions()} CasADi instructions")
    t = interleaved({k: (lambda lp=lp: lp.costs(batch)) for k, lp in configs.items()},
                    args.repeats)
    base = t["scalar exact 1T"]
    results: dict = {"batch": BATCH, "steps": int(steps),
                     "step_instructions": int(step.n_instructions()),
                     "configurations": list(t)}
    timings: dict = {"batch_s": dict(t)}
    repeats = {"batch": args.repeats}
    print(f"\n{'kernel':22s} {'batch [ms]':>10s} {'sims/s':>8s} {'sims/s/core':>11s} "
          f"{'x scalar exact 1T':>17s} {'parallel eff.':>13s} {'ns/step/sim':>11s}")
    for k, v in t.items():
        workers = int(k.split()[-1][0])
        eff = ""
        if workers == 2:
            eff = f"{t[k.replace('2T', '1T')] / v / 2:.2f}"
        print(f"{k:22s} {v * 1e3:10.1f} {BATCH / v:8.0f} {BATCH / v / workers:11.0f} "
              f"{base / v:17.2f} {eff:>13s} {v / BATCH / steps * workers * 1e9:11.0f}")

    if not args.skip_tuning:
        print(f"\ntuning run, {settings.cycles} cycles (tune(), 2 threads, compile cached), "
              f"median of {args.tuning_repeats}:")
        best = ("avx512+2" if "avx2" in isas else "avx512") if "avx512" in isas else (
            isas[-1] if isas else None)
        runs = {"scalar exact": configs["scalar exact 2T"]}
        if best:
            runs[f"{best} exact"] = configs[f"{best} exact 2T"]
            runs[f"{best} fast"] = configs[f"{best} fast 2T"]
        counts: dict[str, int] = {}

        def tuning(loop: TrainingLoop, key: str) -> None:
            counts[key] = int(tune(settings, loop=loop).stats["closed_loop_simulations"])

        tt = interleaved({k: (lambda lp=lp, k=k: tuning(lp, k)) for k, lp in runs.items()},
                         args.tuning_repeats, warmup=not args.quick)
        n_sims = counts[next(iter(counts))]
        for k, v in tt.items():
            print(f"  {k:14s} {v:6.2f} s  ({v / n_sims * 1e3:.2f} ms per simulation)")
        timings["tuning_s"] = dict(tt)
        results.update(tuning_cycles=settings.cycles, tuning_simulations=n_sims)
        repeats.update(tuning=args.tuning_repeats)
        if not args.quick:  # the main job has a benchmark of its own, bench.bench_main_job
            with tempfile.TemporaryDirectory() as out:
                cmd = [sys.executable, "-m", "tuning.abc", "--out", out]
                subprocess.run(cmd, check=True, capture_output=True)  # warm the cache
                wall = median_time(lambda: subprocess.run(cmd, check=True,
                                                          capture_output=True),
                                   args.tuning_repeats)
            print(f"  main job `python -m tuning.abc` (kernel auto = "
                  f"{configs['scalar exact 1T'].runner.kernel if not best else best}, exact), "
                  f"warm cache: {wall:.2f} s wall")
            timings["main_job_s"] = wall
            repeats.update(main_job=args.tuning_repeats)

    if not args.skip_scipy:
        calls, timings["scipy"] = scipy_ratio(configs, isas, args.repeats)
        results["scipy_rhs_calls"] = calls
        repeats.update(scipy=1, scipy_batch=args.repeats)
    if not args.skip_breakdown and isas:
        results["breakdown_lanes"] = isa_by_name(isas[-1]).lanes
        timings["breakdown_s"], results["breakdown_divisions"] = breakdown(
            configs["scalar exact 1T"], isas[-1], args.repeats)
        repeats.update(breakdown=args.repeats)
    record.write(args.json, results, timings, repeats)
    return 0


def breakdown(loop: TrainingLoop, isa_name: str, repeats: int) -> tuple[dict[str, float], int]:
    """Time of the exact kernel's source with its costly operations removed (timing only):
    seconds per call of 1 000 steps, by variant, and the divisions of one step."""
    import ctypes
    import re
    from pathlib import Path

    from model.compute.compiled import DEFAULT_FLAGS
    from model.compute.kernel_source import kernel_source
    from model.compute.simd import aligned_zeros
    from model.simulation import disturbance_matrix
    isa = isa_by_name(isa_name)
    step = loop.runner.stepper.step
    src = kernel_source(step, isa.lanes)
    sqrt = re.search(r"return \(casadi_real\)_mm\d+_sqrt_pd\(\(__m\d+d\)x\);", src)[0]
    no_div, divisions = re.subn(r"\((v\d+|K\[\d+\])/", r"(\1*", src)
    def no_sin(text: str) -> str:
        return text.replace("r[k] = casadi_vsin(x[k], m + 2*k);", "r[k] = x[k];")

    variants = {"exact": src, "divisions as multiplications": no_div,
                "no square roots": src.replace(sqrt, "return x;"), "no sines": no_sin(src),
                "none of the three": no_sin(no_div).replace(sqrt, "return x;")}
    N = loop.road.t.size
    D = np.ascontiguousarray(np.vstack([disturbance_matrix(loop.road, 0, 0),
                                        np.ones((1, N))]).T[:1000])
    nx, na, nd, nc = (int(step.nnz_in(j)) for j in range(4))
    L = isa.lanes
    rng = np.random.default_rng(0)
    c = aligned_zeros((nc, L))
    c[:] = np.column_stack([np.r_[loop.parameters.to_vector(),
                                  loop.theta(rng.uniform(-500, 500, (5, 7))), loop.road.dt]
                            for _ in range(L)])
    bufs = [aligned_zeros((n, L)) for n in (nx, na, nx, na)]
    p = ctypes.POINTER(ctypes.c_double)
    calls = {}
    with tempfile.TemporaryDirectory() as tmp:
        for i, (k, text) in enumerate(variants.items()):
            c_file, so = Path(tmp) / f"v{i}.c", Path(tmp) / f"v{i}.so"
            c_file.write_text(text)
            subprocess.run(["gcc", *DEFAULT_FLAGS, *isa.flags, str(c_file), "-o", str(so), "-lm"],
                           check=True)
            fn = getattr(ctypes.CDLL(str(so)), f"{step.name()}_lanes")
            fn.argtypes = [p] * 6 + [ctypes.c_longlong, ctypes.c_int]
            ptrs = [bufs[0], bufs[1], D, c, bufs[2], bufs[3]]
            calls[k] = (lambda fn=fn: fn(*[a.ctypes.data_as(p) for a in ptrs], D.shape[0], 1))
        t = interleaved(calls, repeats)
    print(f"\nwhat the exact {isa_name} kernel's step is made of ({L} lanes, 1 000 steps; "
          f"{divisions} divisions per step):")
    for k, v in t.items():
        print(f"  {k:30s} {v / 1000 * 1e9:6.0f} ns per {L}-lane step "
              f"({v / t['exact'] * 100:3.0f} %)")
    return dict(t), divisions


def scipy_ratio(configs: dict[str, TrainingLoop], isas: list[str], repeats: int
                ) -> tuple[int, dict]:
    """SciPy RK45 on one Table 3 training run against a batch of 20 Table 3 runs: SciPy's
    right-hand sides, and the wall times (``solve_ivp_s``, ``batch_s`` by configuration)."""
    from scipy.integrate import solve_ivp

    from bench.bench_model import numpy_fuzzy_forces, numpy_rhs
    from model.controllers.abcf import ClosedLoopSettings
    loop = configs["scalar exact 1T"]
    road, cl = loop.road, ClosedLoopSettings()
    h = road.dt

    def road_fn(tt):
        k = min(int(tt / h + 1e-9), road.t.size - 1)
        return road.height[k], road.rate[k]

    rhs = numpy_rhs(Parameters(), True, road_fn, numpy_fuzzy_forces(TABLE3, (cl.gain_e,
                                                                             cl.gain_de)))
    x0 = np.zeros(loop.plant.nx)
    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0, road.t[-1]), x0, method="RK45", rtol=1e-6, atol=1e-9)
    t_scipy = time.perf_counter() - t0
    table3 = np.repeat(TABLE3[None], BATCH, axis=0)
    best = [k.rsplit(" ", 2)[0] for k in configs][-1]
    keys = ["scalar exact 1T", "scalar exact 2T"] + [f"{best} {a} {w}T" for a in ("exact", "fast")
                                                      for w in (1, 2)]
    t = interleaved({k: (lambda lp=configs[k]: lp.costs(table3)) for k in keys}, repeats)
    print(f"\nSciPy solve_ivp RK45 (rtol 1e-6), one Table 3 training run: {t_scipy:.2f} s "
          f"({sol.nfev} RHS calls); per simulation in a batch of {BATCH}:")
    for k in keys:
        per = t[k] / BATCH
        print(f"  {k:18s} {per * 1e3:7.3f} ms per simulation   SciPy / this {t_scipy / per:7.0f}x")
    return int(sol.nfev), {"solve_ivp_s": t_scipy, "batch_s": dict(t)}


if __name__ == "__main__":
    raise SystemExit(main())
