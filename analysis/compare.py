"""``python -m analysis.compare``: compare passive, ABCF and LQR vehicles on the same roads.

Parses the options, checks every input before any simulation, and calls
:func:`analysis.comparison.compare` and :func:`analysis.comparison.write_comparison`
(the library, :mod:`analysis.comparison`)::

    python -m analysis.compare --abc reports/abc/abc_result.json --out reports/compare

``docs/comparison.md`` describes the cases and the measures and holds the
measured table.
"""

from __future__ import annotations

from model.workbench.signals import hold_signals

if __name__ == "__main__":  # SIGINT / SIGTERM held, never lost, while the imports below load
    hold_signals()

import argparse
import shlex
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

from model.evaluation.cases import (CASE_NAMES, DEFAULT_SEED, DEFAULT_TORQUE, MIN_DURATION, Case,
                                    default_cases)
from model.options import add_parameter_arguments, parameters_from_args
from model.parameters import Parameters
from model.workbench.cli import (add_output_argument, add_quiet_argument, flags_in_errors,
                                 non_negative_int, positive_float, run_main)
from model.workbench.outputs import FolderLock, check_output_folder
from model.workbench.progress import progress_bar
from model.workbench.signals import Terminated

from analysis.comparison.budget import comparison_memory
from analysis.comparison.files import MANIFEST, OUTPUT_NAMES, write_comparison
from analysis.comparison.lineup import default_contenders
from analysis.comparison.run import compare
from analysis.comparison.seeds import check_seeds_or_files
from analysis.comparison.tables import summary_text
from analysis.contenders import Contender
from analysis.options import (add_abc_also_argument, add_abc_argument, add_force_bound_argument,
                              add_lqr_argument, check_abc_file, check_config_file, command_parser,
                              force_bound_from_args, require_not_empty)

__all__ = ["EXIT_NOTHING_MEASURED", "build_parser", "main"]

EXIT_NOTHING_MEASURED = 3
"""Exit code of a comparison in which every run diverged (its files say so)."""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m analysis.compare``.

    Returns
    -------
    argparse.ArgumentParser
    """
    p = command_parser(
        "analysis.compare",
        "Compare the passive, ABCF and LQR vehicles on the training square road, a "
        "bump, an ISO 8608 class C road and roll/pitch torque steps; writes "
        "comparison.json, comparison.csv and comparison.pdf.")
    add_abc_argument(p, help="abc_result.json of python -m tuning.abc, or a seeds folder of "
                             "tuning.abc --seeds (ABCF as mean and spread over the seeds) "
                             "(default: the paper's Table 3 centres, not a tuned result)")
    add_output_argument(p, "reports/compare")
    p.add_argument("--duration", type=positive_float, default=None,
                   help="simulated time of every case [s] (default: square 9, bump 3, "
                        "random 10, torques 5)")
    p.add_argument("--case", dest="cases", action="append", choices=CASE_NAMES, default=None,
                   help="run only this case (repeatable; default all)")
    p.add_argument("--seed", type=non_negative_int, default=DEFAULT_SEED,
                   help="seed of the random road")
    p.add_argument("--torque", type=positive_float, default=DEFAULT_TORQUE,
                   help="magnitude of the roll and pitch torque steps [N m]")
    p.add_argument("--no-lqr", action="store_true", help="leave the LQR contender out")
    add_abc_also_argument(p)
    add_lqr_argument(p)
    add_force_bound_argument(p)
    p.add_argument("--start", choices=("rest", "zero"), default="rest",
                   help="each contender starts at its own rest on a flat road (no start-up "
                        "transient in a measure), or from the zero state")
    p.add_argument("--no-pdf", action="store_true", help="skip comparison.pdf")
    add_quiet_argument(p)
    add_parameter_arguments(p)
    return p


@dataclass(frozen=True, eq=False)
class _Plan:
    """A checked comparison: everything :func:`main` needs, made before any simulation."""

    parameters: Parameters
    cases: tuple[Case, ...]
    contenders: tuple[Contender, ...]
    out: Path


def _plan(args: argparse.Namespace) -> _Plan:
    """Check every input (values, files, memory, the output folder) and build the cases.

    Raises
    ------
    ValueError
        One line naming the option or file at fault.
    """
    require_not_empty(args, "--out", "--config")
    n_abcf, n_tuned = check_seeds_or_files(args.abc, args.lqr)  # files or seeds folders
    n_abcf += len([check_abc_file(f, "--abc-also") for f in args.abc_also])
    if args.lqr is not None and args.no_lqr:
        raise ValueError("--lqr and --no-lqr contradict each other")
    check_config_file(args.config)
    params = parameters_from_args(args)
    if args.duration is not None and args.duration < MIN_DURATION:
        raise ValueError(f"--duration must be at least {MIN_DURATION:g} s, got {args.duration:g} s")
    names = tuple(args.cases) if args.cases else CASE_NAMES
    n_lqr = 0 if args.no_lqr else n_tuned + 1  # the tuned LQR(s) and the Bryson LQR
    comparison_memory(args.duration, names, lqr=n_lqr, keep_results=not args.no_pdf,
                      abcf_runs=n_abcf)
    cases = default_cases(args.duration, args.seed, args.torque, names)
    contenders = default_contenders(params, args.abc, lqr=not args.no_lqr, lqr_file=args.lqr,
                                    force_bound=force_bound_from_args(args), also=args.abc_also)
    out = check_output_folder(args.out, "--out")
    for name in (*OUTPUT_NAMES.values(), MANIFEST):
        if (out / name).is_dir():
            raise ValueError(f"--out {out}: {name} there is a folder; remove it or choose "
                             f"another --out")
    return _Plan(params, cases, contenders, out)


@flags_in_errors(build_parser, words={"names": "--case", "keep_results=False": "add --no-pdf",
                                     "lqr_file": "--lqr", "also": "--abc-also"})
def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``python -m analysis.compare``: parse, check, call the library, write.

    Every input is checked before any simulation (:func:`_plan`); the output
    folder is locked during the run (:class:`model.workbench.outputs.FolderLock`) and
    the files are written as one result set with ``comparison.manifest.json``
    last (:func:`analysis.comparison.write_comparison`).

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0; 3 (:data:`EXIT_NOTHING_MEASURED`) when every run diverged (the
        files are written and say so); 130 / 143 when stopped by SIGINT /
        SIGTERM before the files are written (errors raise;
        :func:`model.workbench.cli.run_main` turns them into
        one line and exit code 2).
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    args = build_parser().parse_args(argv)
    plan = _plan(args)
    command = "python -m analysis.compare " + " ".join(shlex.quote(a) for a in argv)
    with FolderLock(plan.out, "--out"):
        try:
            with progress_bar(len(plan.contenders) * (1 + len(plan.cases)), "compare", "run",
                              quiet=args.quiet) as bar:
                def progress(done: int, total: int, label: str) -> None:
                    bar.set_postfix_str(label)
                    bar.update(done - bar.n)
                result = compare(plan.contenders, plan.cases, plan.parameters,
                                 progress=progress, keep_results=not args.no_pdf,
                                 start_at_rest=args.start == "rest")
        except KeyboardInterrupt as exc:  # SIGTERM arrives as model.workbench.cli.Terminated (run_main)
            name, code = ("SIGTERM", 143) if isinstance(exc, Terminated) else ("SIGINT", 130)
            print(f"interrupted ({name}): nothing was written; the result set in --out "
                  f"{plan.out}, if any, is unchanged", file=sys.stderr)
            return code
        files = write_comparison(result, plan.out, command, pdf=not args.no_pdf)
    print(summary_text(result))
    print(f"\nwrote {', '.join(str(f) for f in files.values())} and {MANIFEST}; builds and "
          f"runs took {result.wall_time_s['total']:.1f} s")
    if all("error" in m for row in result.metrics.values() for m in row.values()):
        print(f"error: every run diverged, nothing was measured (the files in --out "
              f"{plan.out} say why)", file=sys.stderr)
        return EXIT_NOTHING_MEASURED
    return 0


if __name__ == "__main__":
    raise SystemExit(run_main(main))
