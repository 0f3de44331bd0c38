"""``python -m tuning.abc --seeds LIST``: the command-line side of :func:`tuning.seeds.run.run_seeds`.

:func:`tuning.abc.main` parses the arguments and hands them here; this
module only shows progress (one tqdm bar over every seed's cycles), calls the
library and prints the summary (:func:`tuning.seeds.report.seeds_summary_text`).
"""

from __future__ import annotations

import argparse
import sys
import threading
from pathlib import Path
from typing import Sequence

from model.workbench import cli as _cli
from model.workbench.cli import output_claim, parse_seeds
from model.compute.kernel_option import kernel_compile_options
from model.parameters import Parameters
from model.workbench.progress import progress_bar

from tuning.results import MANIFEST_NAME
from tuning.seeds.run import run_seeds
from tuning.seeds.report import seeds_summary_text
from tuning.seeds.summary import SEEDS_MANIFEST_NAME
from tuning.settings import TuningSettings

__all__ = ["run_seeds_command"]

EXIT_NO_FINITE_COST, EXIT_INTERRUPTED, EXIT_TERMINATED = 3, 130, 143
"""Exit codes, as those of :mod:`tuning.abc`."""


def run_seeds_command(args: argparse.Namespace, settings: TuningSettings, params: Parameters,
                      argv: Sequence[str] | None = None) -> int:
    """Run ``--seeds`` with the parsed options; returns the exit code.

    ``argv`` is the command line's arguments (default ``sys.argv[1:]``),
    recorded in the summary.

    ``--workers`` is the number of seeds run at the same time (processes,
    one simulation thread each); with ``--scheduler`` each seed is a task of
    that Dask cluster and the bar counts seeds. A run in which a seed found no finite cost
    writes everything and returns 3, as a single run does.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``python -m tuning.abc``.
    settings : TuningSettings
        The settings of every seed's run (their ``seed`` replaced).
    params : Parameters
        Plant parameters of the training runs.
    argv : sequence of str, optional
        The command-line arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code: 0, 3 when a seed found no finite cost, or that of an interruption.
    """
    if args.seed != TuningSettings().seed:
        raise ValueError("give --seed or --seeds, not both")
    seeds = parse_seeds(args.seeds)
    command = "python -m tuning.abc " + " ".join(argv if argv is not None else sys.argv[1:])
    out = Path(args.out)
    scheduler = getattr(args, "scheduler", None)
    per_seed = scheduler is not None  # a cluster's tasks report when they end, not per cycle
    bar = None if args.quiet else (
        progress_bar(len(seeds), "seeds on the Dask cluster", "seed") if per_seed
        else progress_bar(len(seeds) * settings.cycles, "ABC cycles over seeds", "cycle"))
    lock = threading.Lock()
    reached: dict[int, int] = {}
    finished: list[int] = []

    def on_cycle(seed: int, cycle: int) -> None:
        with lock:
            step = max(0, cycle - reached.get(seed, 0))
            reached[seed] = max(cycle, reached.get(seed, 0))
            if bar is not None and step:
                bar.update(step)

    def on_seed(seed: int, how: str) -> None:
        if not per_seed:
            on_cycle(seed, settings.cycles)
        with lock:
            finished.append(seed)
            if bar is not None and per_seed:
                bar.update(1)
            if bar is not None:
                bar.set_postfix_str(f"seeds done {len(finished)}/{len(seeds)}")

    try:
        # a resume is held to each seed's checkpoint and settings instead
        claim = output_claim("tuning.abc", argv, SEEDS_MANIFEST_NAME, args.overwrite or args.resume,
                             present=(SEEDS_MANIFEST_NAME, f"seed_*/{MANIFEST_NAME}"))
        run = run_seeds(out, settings, params, seeds, processes=args.workers, claim=claim,
                        resume=args.resume, pdf=not args.no_pdf, command=command,
                        compile=kernel_compile_options(args), on_cycle=on_cycle,
                        on_seed=on_seed, scheduler=scheduler,
                        scheduler_timeout=getattr(args, "scheduler_timeout", 5.0))
    except KeyboardInterrupt as exc:
        if bar is not None:
            bar.close()
        terminated = getattr(_cli, "Terminated", None)
        where = ("were cancelled on the cluster" if per_seed
                 else "stopped at their last checkpoint")
        print(f"interrupted: seeds finished {sorted(finished) or 'none'}; the others {where}; "
              "continue with --resume", file=sys.stderr)
        return (EXIT_TERMINATED if terminated is not None and isinstance(exc, terminated)
                else EXIT_INTERRUPTED)
    if bar is not None:
        bar.close()
    print(seeds_summary_text(run.result.summary))
    kept = f" (kept {len(run.kept)} finished: {list(run.kept)})" if run.kept else ""
    print(f"\nwall time {run.wall_time:.1f} s for {len(run.ran)} seed(s){kept}; wrote "
          f"{out}/seed_N/ and {', '.join(f.name for f in run.files)} and {SEEDS_MANIFEST_NAME}")
    if run.result.failed_seeds:
        print(f"error: no finite cost with seed(s) {list(run.result.failed_seeds)} (their "
              "results say so); the statistics are over the others", file=sys.stderr)
        return EXIT_NO_FINITE_COST
    return 0
