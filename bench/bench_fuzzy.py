"""Benchmark the Mamdani controller: compiled C, CasADi VM, NumPy, scikit-fuzzy.

Run from the work tree::

    python -m bench.bench_fuzzy            # full run
    python -m bench.bench_fuzzy --quick    # a few seconds
    python -m bench.bench_fuzzy --json bench_fuzzy.json   # also write the numbers

For every combination of AND, implication and defuzzifier it prints the SX
operation count of the fast and the naive formulation and the time per
controller evaluation of each, compiled to C (``-O3 -std=gnu89``, loaded
with ``casadi.external``) and in CasADi's virtual machine.  Many inputs are
evaluated in one call of ``f.map(N)`` (centres and gains shared), through
CasADi's zero-copy buffer interface so that neither call overhead nor NumPy
conversions dominate.  It then sets these against the literal NumPy
reference and scikit-fuzzy's ``ControlSystemSimulation`` (scalar inputs,
its usual use, and array inputs) for the combination scikit-fuzzy
implements (min, min, centroid) and for the default.  Times are medians
over repeats.  Compiled libraries go to ``.cache/fuzzy`` (git-ignored),
named by a hash of their source.
"""

from __future__ import annotations

import argparse
import platform
import sys
import warnings
from pathlib import Path

import casadi as ca
import numpy as np

from bench._timing import Record, median_time
from model.controllers.abcf import TABLE3
from fuzzy.controller import count_operations, mamdani_function
from fuzzy.reference import reference_output, skfuzzy_simulation
from fuzzy.settings import FuzzySettings, all_settings
from model.compute.compiled import DEFAULT_FLAGS, CompileOptions, compile_function

ROOT = Path(__file__).resolve().parents[1]

CENTRES = TABLE3[0]  # controller 1 of Table 3 [N]
GAINS = np.array([25.0, 4.0])  # g_e [1/m], g_de [s/m]: |e| = 4 cm, |de| = 0.25 m/s saturate


def inputs(n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Random errors [m] and rates [m/s], some beyond saturation."""
    rng = np.random.default_rng(seed)
    return rng.uniform(-0.05, 0.05, n), rng.uniform(-0.3, 0.3, n)


def batch_time(f: ca.Function, n: int, repeats: int) -> float:
    """Seconds per evaluation of ``f`` (1 controller) over a batch of ``n``."""
    mapped = f.map(n, [False, False, True, True], [False])
    return _buffered_time(mapped, n, repeats)


def compiled_batch_time(
    f: ca.Function, n: int, repeats: int, cache: Path,
    flags: tuple[str, ...] = DEFAULT_FLAGS,
) -> float:
    """Like :func:`batch_time`, for the map compiled to C with ``flags``."""
    mapped = f.map(n, [False, False, True, True], [False])
    return _buffered_time(compile_function(mapped, CompileOptions(cache=cache, flags=flags)), n, repeats)


def overhead_function() -> ca.Function:
    """A function with the controller's signature that only copies ``e``."""
    e, de = ca.SX.sym("e"), ca.SX.sym("de")
    c, g = ca.SX.sym("centres", 7), ca.SX.sym("gains", 2)
    return ca.Function("fz_overhead", [e, de, c, g], [e], ["e", "de", "centres", "gains"], ["u"])


def _buffered_time(mapped: ca.Function, n: int, repeats: int) -> float:
    e, de = inputs(n)
    out = np.zeros(n)
    buf, trigger = mapped.buffer()
    arrays = [e, de, CENTRES.copy(), GAINS.copy()]
    for k, a in enumerate(arrays):
        buf.set_arg(k, memoryview(a))
    buf.set_res(0, memoryview(out))
    return median_time(trigger, repeats, warmup=True) / n


def numpy_time(settings: FuzzySettings, n: int, repeats: int) -> float:
    """Seconds per evaluation of the NumPy reference."""
    e, de = inputs(n)

    def run() -> None:
        for a, b in zip(e, de):
            reference_output(a, b, CENTRES, GAINS, settings)

    return median_time(run, repeats, warmup=True) / n


def skfuzzy_times(n_scalar: int, n_array: int, repeats: int) -> tuple[float, float] | None:
    """Seconds per evaluation in scikit-fuzzy: scalar calls, one array call."""
    try:
        sim = skfuzzy_simulation(np.linspace(-300.0, 300.0, 7), 30.0)
    except ImportError:
        return None
    e, de = inputs(max(n_scalar, n_array))
    xe, xd = GAINS[0] * e, GAINS[1] * de

    def scalar() -> None:
        for a, b in zip(xe[:n_scalar], xd[:n_scalar]):
            sim.input["e"] = a
            sim.input["de"] = b
            sim.compute()

    def array() -> None:
        sim.input["e"] = xe[:n_array]
        sim.input["de"] = xd[:n_array]
        sim.compute()

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        t_scalar = median_time(scalar, repeats, warmup=True) / n_scalar
        t_array = median_time(array, repeats, warmup=True) / n_array
    return t_scalar, t_array


def _ns(t: float) -> str:
    return f"{t * 1e9:10.1f}"


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print the tables.

    Parameters
    ----------
    argv : list of str, optional
        Command-line arguments (``sys.argv[1:]`` when omitted).

    Returns
    -------
    int
        Exit status, 0.
    """
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--n", type=int, default=200_000, help="batch size of the mapped calls")
    parser.add_argument("--repeats", type=int, default=15, help="repeats per measurement")
    parser.add_argument("--quick", action="store_true", help="small batches, few repeats")
    parser.add_argument("--cache", type=Path, default=ROOT / ".cache" / "fuzzy",
                        help="directory of compiled libraries")
    parser.add_argument("--json", type=Path, help="also write the numbers to this JSON file")
    args = parser.parse_args(argv)
    record = Record("python -m bench.bench_fuzzy " + " ".join(sys.argv[1:] if argv is None
                                                             else argv))
    n, repeats = (20_000, 3) if args.quick else (args.n, args.repeats)
    n_vm = max(n // 10, 1000)
    n_np, n_sk, n_sk_array = (200, 5, 500) if args.quick else (2000, 30, 5000)

    print(f"machine: {platform.machine()}, {platform.processor() or 'cpu'}, "
          f"python {platform.python_version()}, casadi {ca.__version__}")
    print(f"batch {n} (compiled), {n_vm} (VM); medians of {repeats}; times in ns per evaluation\n")

    header = (f"{'combination':16s} {'ops fast':>8s} {'ops naive':>9s} "
              f"{'C fast':>10s} {'C naive':>10s} {'VM fast':>10s} {'VM naive':>10s}")
    print(header)
    print("-" * len(header))
    compiled: dict[str, float] = {}
    vm: dict[str, float] = {}
    results: dict = {"batch": n, "batch_vm": n_vm, "numpy_points": n_np,
                     "skfuzzy_points": n_sk, "skfuzzy_array_points": n_sk_array,
                     "operations": {}}
    timings: dict = {"combinations": {}, "flags": {}, "against": {}}
    for s in all_settings():
        row = {}
        for formulation in ("fast", "naive"):
            f = mamdani_function(settings=s, formulation=formulation,
                                 name=f"fz_{s.and_op}_{s.implication}_{s.defuzz}_{formulation}")
            row[formulation] = (
                count_operations(f).operations,
                compiled_batch_time(f, n, repeats, args.cache),
                batch_time(f, n_vm, repeats),
            )
        results["operations"][s.label] = {"fast": int(row["fast"][0]),
                                          "naive": int(row["naive"][0])}
        timings["combinations"][s.label] = {"c_fast_s": row["fast"][1],
                                            "c_naive_s": row["naive"][1],
                                            "vm_fast_s": row["fast"][2],
                                            "vm_naive_s": row["naive"][2]}
        compiled[s.label] = row["fast"][1]
        vm[s.label] = row["fast"][2]
        print(f"{s.label:16s} {row['fast'][0]:8d} {row['naive'][0]:9d} "
              f"{_ns(row['fast'][1])} {_ns(row['naive'][1])} "
              f"{_ns(row['fast'][2])} {_ns(row['naive'][2])}")

    t_over = compiled_batch_time(overhead_function(), n, repeats, args.cache)
    timings["map_overhead_s"] = t_over
    print(f"{'(map overhead)':16s} {'':8s} {'':9s} {_ns(t_over)}   "
          "<- a mapped function that only copies its input")

    print("\nCompiler flags (fast formulation, compiled):")
    no_nosi = tuple(x for x in DEFAULT_FLAGS if x != "-fno-semantic-interposition")
    libm = tuple("-std=c99" if x == "-std=gnu89" else x for x in no_nosi)
    for label in ("prod-prod-cog", "min-min-cog", "min-min-mom"):
        s = FuzzySettings(*label.split("-"))
        f = mamdani_function(settings=s, name=f"fz_{label.replace('-', '_')}_flags")
        t_libm = compiled_batch_time(f, n, repeats, args.cache, libm)
        t_plt = compiled_batch_time(f, n, repeats, args.cache, no_nosi)
        timings["flags"][label] = {"c99_s": t_libm, "gnu89_s": t_plt,
                                   "gnu89_no_semantic_interposition_s": compiled[label]}
        print(f"  {label:14s} c99 (libm fmin/fmax) {_ns(t_libm)}   gnu89 {_ns(t_plt)}   "
              f"gnu89 -fno-semantic-interposition {_ns(compiled[label])}")

    print("\nAgainst NumPy and scikit-fuzzy (fast formulation):")
    sk = skfuzzy_times(n_sk, n_sk_array, repeats)
    for label in ("prod-prod-cog", "min-min-cog"):
        s = FuzzySettings(*label.split("-"))
        t_np = numpy_time(s, n_np, repeats)
        t_c, t_vm = compiled[label], vm[label]
        timings["against"][label] = {"compiled_s": t_c, "vm_s": t_vm, "numpy_s": t_np}
        line = (f"  {label}: compiled {t_c * 1e9:.1f} ns, VM {t_vm * 1e9:.1f} ns, "
                f"NumPy reference {t_np * 1e6:.1f} us  "
                f"(compiled is {t_vm / t_c:.1f}x VM, {t_np / t_c:,.0f}x NumPy)")
        print(line)
        if sk is not None:
            t_sks, t_ska = sk
            print(f"    scikit-fuzzy (min-min-centroid): scalar {t_sks * 1e3:.2f} ms, "
                  f"array {t_ska * 1e6:.1f} us per evaluation; compiled is "
                  f"{t_sks / t_c:,.0f}x faster than scalar, {t_ska / t_c:,.0f}x than array")
    if sk is not None:
        timings["skfuzzy"] = {"scalar_s": sk[0], "array_s": sk[1]}
    if sk is None:
        print("  scikit-fuzzy not available (needs scikit-fuzzy and networkx)")

    t = compiled["prod-prod-cog"]
    evaluations = 5 * 10_000 * 1_220
    print(f"\nbudget: 5 controllers x 10 000 steps x 1 220 runs = {evaluations:,} "
          f"evaluations = {evaluations * t:.2f} s of one core at {t * 1e9:.1f} ns "
          f"(x4 if evaluated at every RK4 stage)")
    results["budget_evaluations"] = evaluations
    record.write(args.json, results, timings, {"every": repeats})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
