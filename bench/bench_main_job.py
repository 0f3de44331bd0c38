"""Benchmark of the main job ``python -m tuning.abc`` (defaults, warm compile cache).

Prints, measured side by side in this one run:
- the wall time of the whole job as a user runs it (a fresh interpreter,
  ``--quiet``, a new ``--out`` each time), for each source tree given with
  ``--tree`` (e.g. the main branch and this worktree: before/after), the
  runs of the trees interleaved so that the machine's load hits both alike;
- the load average before and after.

With ``--parts`` it also times the parts of the job in this process: the
imports, the tuning, the evaluation runs, the report's figures and their
rendering page by page, the result files.

Medians over ``--repeats``; the machine is shared, so compare only numbers of
one run. The compile cache is warmed by one untimed job per tree first.

With ``--no-pdf`` the last tree's job also runs without its PDF report.

Run: python -m bench.bench_main_job [--repeats 5] [--tree BEFORE --tree .] [--no-pdf]
[--parts] [--quick] [--json FILE]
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

from bench._timing import Record


def job_wall(tree: Path, out: Path, pdf: bool = True) -> float:
    """Wall time [s] of one ``python -m tuning.abc --quiet`` from ``tree``."""
    env = dict(os.environ, PYTHONPATH=str(tree))
    cmd = ["-m", "tuning.abc", "--out", str(out), "--quiet"] + ([] if pdf else ["--no-pdf"])
    t0 = time.perf_counter()
    subprocess.run([sys.executable, *cmd], cwd=tree, env=env, check=True,
                   stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def parts() -> dict[str, object]:
    """Time the parts of the job in this process (the current tree): wall times [s] by part
    (``pages_s`` one per PDF page) and the PDF's size (``pdf_bytes``)."""
    import io
    t0 = time.perf_counter()
    import tuning.abc  # noqa: F401
    t1 = time.perf_counter()
    import matplotlib.backends.backend_pdf  # noqa: F401
    import tuning.report  # noqa: F401
    t2 = time.perf_counter()
    from matplotlib.backends.backend_pdf import PdfPages

    from tuning.job import run_job
    from tuning.outcome import job_wall_time
    from tuning.report import report_pages
    from tuning.result_writer import write_result_files
    from tuning.settings import TuningSettings
    job = run_job(TuningSettings.main_job())  # the settings of python -m tuning.abc
    t3 = time.perf_counter()
    pages = report_pages(job)
    t4 = time.perf_counter()
    page_times = []
    buf = io.BytesIO()
    with PdfPages(buf) as pdf:
        for fig in pages:
            s = time.perf_counter()
            pdf.savefig(fig)
            page_times.append(time.perf_counter() - s)
    t5 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        write_result_files(tmp, job, "bench", job_wall_time(job), report=buf.getvalue())
    t6 = time.perf_counter()
    print(f"  imports of tuning.abc {t1 - t0:.2f} s, of matplotlib and the report {t2 - t1:.2f} s")
    print(f"  run_job {t3 - t2:.2f} s (build {job.build_time:.2f} s, tuning "
          f"{job.tuning_time - job.build_time:.2f} s, evaluation "
          f"{t3 - t2 - job.tuning_time:.2f} s)")
    print(f"  report figures {t4 - t3:.2f} s, PDF rendering {t5 - t4:.2f} s (pages "
          + ", ".join(f"{p:.2f}" for p in page_times) + f"), {len(buf.getvalue()) / 1024:.0f} KiB")
    print(f"  result files {t6 - t5:.2f} s")
    return {"import_job_s": t1 - t0, "import_report_s": t2 - t1, "run_job_s": t3 - t2,
            "build_s": job.build_time, "tuning_s": job.tuning_time - job.build_time,
            "evaluation_s": t3 - t2 - job.tuning_time, "figures_s": t4 - t3,
            "pdf_s": t5 - t4, "pages_s": page_times, "result_files_s": t6 - t5,
            "pdf_bytes": len(buf.getvalue())}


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
    ap.add_argument("--tree", action="append", type=Path,
                    help="source tree to run the job from (repeatable; default: this one)")
    ap.add_argument("--no-pdf", action="store_true",
                    help="also run the last tree's job with --no-pdf (the job without its report)")
    ap.add_argument("--parts", action="store_true", help="also time the parts in-process")
    ap.add_argument("--quick", action="store_true", help="one repeat")
    ap.add_argument("--json", type=Path, help="also write the numbers to this JSON file")
    args = ap.parse_args(argv)
    record = Record("python -m bench.bench_main_job " + " ".join(sys.argv[1:] if argv is None
                                                                else argv))
    if args.quick:
        args.repeats = 1
    trees = [t.resolve() for t in (args.tree or [Path(__file__).resolve().parents[1]])]
    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}, "
          f"{os.cpu_count()} CPUs")
    variants = [(str(t), t, True) for t in trees]
    if args.no_pdf:
        variants += [(f"{trees[-1]} --no-pdf", trees[-1], False)]
    times: dict[str, list[float]] = {v[0]: [] for v in variants}
    with tempfile.TemporaryDirectory() as tmp:
        for k, tree in enumerate(trees):  # warm the compile cache
            job_wall(tree, Path(tmp) / f"warm{k}")
        for r in range(args.repeats):
            for k, (name, tree, pdf) in enumerate(variants):
                times[name].append(job_wall(tree, Path(tmp) / f"run{k}-{r}", pdf))
    for name, ts in times.items():
        print(f"{name}: median {np.median(ts):.2f} s, min {min(ts):.2f} s over {len(ts)} runs ("
              + ", ".join(f"{t:.2f}" for t in ts) + ")")
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    timings: dict = {"jobs": [{"tree": str(tree), "this_tree": tree == trees[-1], "pdf": pdf,
                               "times_s": times[name], "median_s": float(np.median(times[name]))}
                              for name, tree, pdf in variants]}
    repeats = {"jobs": args.repeats}
    if args.parts:
        print("parts, this tree, in-process:")
        timings["parts"] = parts()
        repeats["parts"] = 1
    record.write(args.json, {"variants": len(variants), "parts": bool(args.parts)}, timings,
                 repeats)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
