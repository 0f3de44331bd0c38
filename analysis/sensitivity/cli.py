"""``python -m analysis.sensitivity``: parse the options, run the study, write the files.

Every option is checked before any tuning run starts; the output folder is
locked for the study. SIGINT and SIGTERM stop it with one line (exit 130 /
143): the running tuning jobs write their checkpoints, the finished ones stay
in the job folders, and the same command resumes (``docs/sensitivity.md``).
``--scheduler ADDRESS`` runs each tuning job as one task on a Dask cluster
(:mod:`.distributed`); ``--kernel`` is passed to every job.
"""

from __future__ import annotations

import argparse
import math
import shlex
import sys
from typing import Sequence

from model.workbench.signals import Terminated
from model.workbench.cli import (add_output_argument, add_quiet_argument, flags_in_errors,
                                 parse_seeds, positive_int)
from model.workbench.dask import add_scheduler_arguments
from model.compute.kernel_option import add_kernel_argument
from model.workbench.outputs import FolderLock, check_output_folder
from model.workbench.progress import progress_bar

from analysis.options import command_parser, require_not_empty
from analysis.sensitivity.files import MANIFEST, write_outputs
from analysis.sensitivity.run import run_jobs
from analysis.sensitivity.study import (CONTROLLERS, DEFAULT_FACTORS, PARAMETERS, QUICK, Budget,
                                        plan_jobs)
from analysis.sensitivity.summary import summarise

__all__ = ["build_parser", "parse_values", "main"]

PROG = "analysis.sensitivity"
def _numbers(text: str, option: str) -> tuple[float, ...]:
    try:
        values = tuple(float(v) for v in text.split(",") if v.strip())
    except ValueError:
        raise ValueError(f"{option} {text!r}: expected comma-separated numbers") from None
    if not values or not all(math.isfinite(v) and v > 0 for v in values):
        raise ValueError(f"{option} {text!r}: expected positive finite numbers")
    return values


def parse_values(items: Sequence[str]) -> dict[str, tuple[float, ...]]:
    """``["mu=5,10,40"]`` -> ``{"mu": (5.0, 10.0, 40.0)}`` (SI units; positive).

    Parameters
    ----------
    items : sequence of str
        The ``--values`` entries, ``NAME=V1,V2,...`` with ``NAME`` a key of
        :data:`~analysis.sensitivity.study.PARAMETERS`.

    Returns
    -------
    dict of str to tuple of float
        The values of each setting named [SI units].
    """
    out = {}
    for item in items:
        name, sep, rest = item.partition("=")
        name = name.strip()
        if not sep or name not in PARAMETERS:
            raise ValueError(f"--values {item!r}: expected NAME=V1,V2,... with NAME one of "
                             + ", ".join(PARAMETERS))
        out[name] = _numbers(rest, f"--values {name}")
    return out


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m analysis.sensitivity``.

    Returns
    -------
    argparse.ArgumentParser
    """
    p = command_parser(PROG, "Re-tune ABCF and the LQR (python -m tuning.abc) at several "
                             "values of each setting the paper does not give, over seeds, "
                             "and show how the ISE reduction and the ABCF-vs-LQR verdict move.")
    p.add_argument("--parameters", default=",".join(PARAMETERS),
                   help="comma-separated settings to vary: " + ", ".join(
                       f"{k} ({s.label})" for k, s in PARAMETERS.items()))
    p.add_argument("--factors", default=",".join(f"{f:g}" for f in DEFAULT_FACTORS),
                   help="values of each setting as factors of its nominal value")
    p.add_argument("--values", action="append", default=[], metavar="NAME=V1,V2,...",
                   help="explicit values of one setting [SI units], instead of --factors "
                        "(repeatable)")
    p.add_argument("--seeds", default="0-2", help="tuning seeds: ranges and lists (0-2, 0,3,7)")
    p.add_argument("--controllers", default=",".join(CONTROLLERS),
                   help="comma-separated: " + ", ".join(CONTROLLERS))
    p.add_argument("--cycles", type=positive_int, default=None,
                   help="ABC cycles of every tuning run (default: tuning.abc's, 30)")
    p.add_argument("--food-sources", type=positive_int, default=None,
                   help="food sources of every tuning run (default: tuning.abc's, 20)")
    p.add_argument("--quick", action="store_true",
                   help=f"factors {','.join(f'{f:g}' for f in QUICK['factors'])}, seed "
                        f"{QUICK['seeds'][0]}, {QUICK['cycles']} cycles (explicit options win)")
    add_output_argument(p, "reports/sensitivity")
    p.add_argument("--cache", metavar="DIR",
                   help="folder of the tuning jobs (default OUT/jobs); finished jobs are "
                        "reused, stopped ones resumed")
    p.add_argument("--workers", type=positive_int, default=2,
                   help="tuning processes at once (local runs)")
    add_kernel_argument(p, arithmetic=False)
    add_scheduler_arguments(p, what="each tuning job (the same job as a local run)")
    p.add_argument("--no-pdf", action="store_true", help="skip sensitivity.pdf")
    add_quiet_argument(p)
    return p


@flags_in_errors(build_parser)
def main(argv: Sequence[str] | None = None) -> int:
    """``python -m analysis.sensitivity``: parse, check, run the jobs, write the files.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0; 130 / 143 when stopped by SIGINT / SIGTERM.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    args = build_parser().parse_args(argv)
    require_not_empty(args, "--out", "--cache")
    given = {a.split("=")[0] for a in argv if a.startswith("--")}
    parameters = [p.strip() for p in args.parameters.split(",") if p.strip()]
    unknown = [p for p in parameters if p not in PARAMETERS]
    if unknown or not parameters:
        raise ValueError(f"--parameters {args.parameters!r}: unknown {unknown}; valid: "
                         + ", ".join(PARAMETERS))
    controllers = [c.strip() for c in args.controllers.split(",") if c.strip()]
    if not controllers or any(c not in CONTROLLERS for c in controllers):
        raise ValueError(f"--controllers {args.controllers!r}: valid: " + ", ".join(CONTROLLERS))
    quick = args.quick
    factors = QUICK["factors"] if quick and "--factors" not in given else \
        _numbers(args.factors, "--factors")
    seeds = QUICK["seeds"] if quick and "--seeds" not in given else parse_seeds(args.seeds)
    explicit = parse_values(args.values)
    values = {p: explicit.get(p, PARAMETERS[p].values(factors)) for p in parameters}
    cycles = args.cycles if args.cycles is not None else (QUICK["cycles"] if quick else None)
    budget = Budget(cycles=cycles, food_sources=args.food_sources)
    jobs = plan_jobs(parameters, values, seeds, controllers, budget)
    out = check_output_folder(args.out, "--out")
    cache = check_output_folder(args.cache, "--cache") if args.cache else out / "jobs"
    settings = {"parameters": parameters, "values": values, "seeds": list(seeds),
                "controllers": controllers, "tuning_arguments": list(budget.arguments()),
                "cache": str(cache)}
    command = f"python -m {PROG} " + shlex.join(argv)
    with FolderLock(out, "--out"):
        try:
            outcomes = _run(jobs, cache, args.workers, args.quiet, kernel=args.kernel,
                            scheduler=args.scheduler, scheduler_timeout=args.scheduler_timeout)
        except KeyboardInterrupt as exc:  # SIGTERM arrives as model.workbench.cli.Terminated (run_main)
            name, code = ("SIGTERM", 143) if isinstance(exc, Terminated) else ("SIGINT", 130)
            running = ("the running ones checkpointed" if args.scheduler is None else
                       "the tasks not started cancelled (running ones finish on their workers, "
                       "unwritten)")
            print(f"interrupted ({name}): the finished tuning runs are kept in {cache} and "
                  f"{running}; run the same command again to resume", file=sys.stderr)
            return code
        summary = summarise(jobs, outcomes)
        paths = write_outputs(out, summary, jobs, outcomes, settings, command,
                              pdf=not args.no_pdf)
    if not args.quiet:
        from analysis.sensitivity.plots import verdict_text
        print(verdict_text(summary))
    print(f"wrote {', '.join(str(p) for p in paths.values())} and {MANIFEST} "
          f"({len({j.key for j in jobs})} tuning runs in {cache})")
    return 0


def _run(jobs, cache, workers, quiet, **options):
    with progress_bar(len({j.key for j in jobs}), "tuning runs", "run", quiet=quiet) as bar:
        def progress(done: int, total: int) -> None:
            bar.update(done - bar.n)
        return run_jobs(jobs, cache, workers, progress, **options)
