"""Benchmark of the ABCF closed loop and of the default tuning run.

Prints, measured side by side in this one process:
- the operation count of one closed-loop step (plant RK4 + five controllers + costs);
- one closed-loop training simulation (9 s, 9 000 steps): compiled C, and
  the CasADi virtual machine;
- a batch of 20 candidates on 1 and on 2 threads, and the parallel efficiency;
- the wall time of the default tuning run (``python -m tuning.abc`` defaults,
  1 220 simulations), compilation excluded (cached) and with a cold cache.

Controller evaluations per second against NumPy and scikit-fuzzy are in
``bench.bench_fuzzy``. Medians over repeats; the machine is shared.

Run: python -m bench.bench_tuning [--repeats 5] [--skip-tuning] [--quick] [--json FILE]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from bench._timing import Record, median_time

from model.compute.compiled import CompileOptions
from model.controllers.abcf import TABLE3
from tuning.closed_loop import TrainingLoop
from tuning.settings import TuningSettings
from tuning.tune import tune


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark, print its figures and, with ``--json``, write them.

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
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--skip-tuning", action="store_true")
    ap.add_argument("--quick", action="store_true", help="one repeat of everything")
    ap.add_argument("--json", type=Path, help="also write the numbers to this JSON file")
    args = ap.parse_args(argv)
    record = Record("python -m bench.bench_tuning " + " ".join(sys.argv[1:] if argv is None
                                                              else argv))
    repeats = 1 if args.quick else args.repeats
    vm_repeats = 1 if args.quick else max(2, repeats // 2)
    rng = np.random.default_rng(0)
    batch = rng.uniform(-500, 500, (20, 5, 7))

    loop2 = TrainingLoop(workers=2)
    loop1 = TrainingLoop(workers=1)
    vm = TrainingLoop(workers=1, compile=CompileOptions(enabled=False))
    step = loop2.runner.stepper.step
    print(f"closed-loop step: {step.n_instructions()} instructions "
          f"(controller law alone {loop2.controller.law.n_instructions()})")
    steps = loop2.road.t.size
    t_one = median_time(lambda: loop1.costs(TABLE3), repeats)
    t_vm = median_time(lambda: vm.costs(TABLE3), vm_repeats)
    print(f"one training simulation ({steps} steps): compiled {t_one * 1e3:.1f} ms "
          f"({t_one / steps * 1e6:.2f} us/step), CasADi VM {t_vm * 1e3:.1f} ms, "
          f"ratio {t_vm / t_one:.1f}x")
    t_b1 = median_time(lambda: loop1.costs(batch), repeats)
    t_b2 = median_time(lambda: loop2.costs(batch), repeats)
    print(f"batch of 20: 1 thread {t_b1:.3f} s ({20 / t_b1:.0f} sims/s), 2 threads {t_b2:.3f} s "
          f"({20 / t_b2:.0f} sims/s); speed-up {t_b1 / t_b2:.2f}x, parallel efficiency "
          f"{t_b1 / t_b2 / 2 * 100:.0f} %")
    results = {"step_instructions": int(step.n_instructions()),
               "controller_instructions": int(loop2.controller.law.n_instructions()),
               "steps": int(steps), "batch": int(batch.shape[0])}
    timings = {"one_compiled_s": t_one, "one_vm_s": t_vm, "batch_1_thread_s": t_b1,
               "batch_2_threads_s": t_b2}
    reps = {"one_compiled": repeats, "one_vm": vm_repeats, "batch": repeats}
    if args.skip_tuning:
        record.write(args.json, results, timings, reps)
        return 0
    t0 = time.perf_counter()
    res = tune(TuningSettings(), loop=loop2)
    t_tune = time.perf_counter() - t0
    print(f"default tuning run (cached compile): {t_tune:.1f} s for "
          f"{res.stats['closed_loop_simulations']} simulations "
          f"({t_tune / res.stats['closed_loop_simulations'] * 1e3:.1f} ms each)")
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        cold = TrainingLoop(workers=2, compile=CompileOptions(cache=Path(tmp)))
        t_build = time.perf_counter() - t0
        cold.passive_ise()
    print(f"closed-loop build with a cold cache (code generation + gcc): {t_build:.1f} s")
    results["tuning_simulations"] = int(res.stats["closed_loop_simulations"])
    timings.update(tuning_s=t_tune, cold_build_s=t_build)
    record.write(args.json, results, timings, {**reps, "tuning": 1, "cold_build": 1})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
