"""``python -m tuning.optimisers.benchmark_cli``: the ABC on the standard test functions.

Runs :func:`tuning.optimisers.benchmark_study.run_benchmarks` (accuracy over
seeds with sequential and batch updates, longer runs, and how often the scout
fires at the paper's setting; docs/abc.md) and writes ``abc_benchmarks.json``
into ``--out``. ``--quick`` runs one seed of each part. This module only
parses the arguments.
"""

from __future__ import annotations

from model.workbench.signals import hold_signals

if __name__ == "__main__":  # SIGINT / SIGTERM held, never lost, while the imports below load
    hold_signals()

import sys
from typing import Sequence

from model.workbench.cli import (ArgumentParser, add_output_argument, add_quiet_argument,
                                 run_main)
from model.workbench.outputs import check_output_folder
from model.workbench.progress import progress_bar

from tuning.optimisers.benchmark_study import (ACCURACY_CASES, LONG_CASES, SCOUT_CASES,
                                               BenchmarkSettings, run_benchmarks)
from tuning.optimisers.benchmark_files import write_benchmarks

__all__ = ["main", "build_parser"]


def build_parser() -> ArgumentParser:
    """The argument parser of ``python -m tuning.optimisers.benchmark_cli``.

    Returns
    -------
    ArgumentParser
        The parser, its defaults from :class:`BenchmarkSettings`.
    """
    d = BenchmarkSettings()
    p = ArgumentParser(prog="python -m tuning.optimisers.benchmark_cli",
                       description="Run the ABC on the sphere, Rosenbrock, Rastrigin, Griewank "
                                   "and Ackley functions over seeds, count its scouts at the "
                                   "paper's setting, and write abc_benchmarks.json.")
    p.add_argument("--seeds", type=int, default=d.seeds,
                   help=f"seeds of each accuracy case and update rule (default {d.seeds})")
    p.add_argument("--long-seeds", type=int, default=d.long_seeds,
                   help=f"seeds of the 500-cycle runs (default {d.long_seeds})")
    p.add_argument("--scout-seeds", type=int, default=d.scout_seeds,
                   help=f"seeds of each scout case and onlooker scheme (default {d.scout_seeds})")
    p.add_argument("--rare-scout-seeds", type=int, default=d.rare_scout_seeds,
                   help="seeds of the sphere with the roulette, the case nearest to a scout "
                        f"(default {d.rare_scout_seeds})")
    p.add_argument("--quick", action="store_true",
                   help="one seed of each part (overrides the seed counts)")
    add_output_argument(p, "reports/abc_benchmarks")
    add_quiet_argument(p)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run the benchmarks and write ``abc_benchmarks.json``.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0.
    """
    args = build_parser().parse_args(sys.argv[1:] if argv is None else argv)
    check_output_folder(args.out, "--out")  # before the benchmarks run
    settings = (BenchmarkSettings.quick() if args.quick else
                BenchmarkSettings(seeds=args.seeds, long_seeds=args.long_seeds,
                                  scout_seeds=args.scout_seeds,
                                  rare_scout_seeds=args.rare_scout_seeds))
    groups = 2 * len(ACCURACY_CASES) + len(LONG_CASES) + 2 * len(SCOUT_CASES) + 1
    with progress_bar(groups, "benchmark groups", "group", quiet=args.quiet) as bar:
        data = run_benchmarks(settings, progress=lambda label: bar.update(1))
    path = write_benchmarks(args.out, data)
    print(f"wrote {path} ({data['wall_time_s']:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main))
