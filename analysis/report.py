"""``python -m analysis.report``: one PDF of the whole reproduction.

Parses the options, checks every input before anything is computed, and
calls :func:`analysis.reporting.build_report` (the library,
:mod:`analysis.reporting`)::

    python -m analysis.report --abc reports/abc/abc_result.json --out reports/
"""

from __future__ import annotations

from model.workbench.signals import hold_signals

if __name__ == "__main__":  # SIGINT / SIGTERM held, never lost, while the imports below load
    hold_signals()

import argparse
import shlex
import sys
from pathlib import Path
from typing import Sequence

from model.options import add_parameter_arguments, add_workers_argument, parameters_from_args
from model.parameters import Parameters
from model.workbench.cli import add_output_argument, add_quiet_argument, flags_in_errors, run_main
from model.workbench.outputs import FolderLock, check_output_folder
from model.workbench.signals import Terminated
from model.workbench.validation import require_int
from tuning.result_kinds import is_seeds_folder

from analysis import sweeps as sw
from analysis.options import (add_abc_argument, add_cache_arguments, add_contenders_argument,
                              add_force_bound_argument, add_lqr_argument, check_config_file,
                              command_parser, force_bound_from_args, parse_contenders,
                              read_abc_file, read_lqr_file, require_not_empty)
from analysis.reporting.build import MANIFEST, REPORT_NAME, build_report

__all__ = ["build_parser", "main"]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m analysis.report``.

    Returns
    -------
    argparse.ArgumentParser
    """
    p = command_parser(
        "analysis.report",
        "Write one PDF with the parameters, modes, ABCF tuning summary, time "
        "responses (Figs 11-12), robustness and uncertainty sweeps (Fig. 13) and "
        "comparison tables.")
    add_abc_argument(p, help="abc_result.json of python -m tuning.abc, or the --out folder "
                             "of python -m tuning.abc --seeds (every seed, shown as mean and "
                             "spread) (default: paper's Table 3)")
    add_output_argument(p, "reports")
    p.add_argument("--quick", action="store_true", help="short runs and few points")
    add_contenders_argument(p)
    add_lqr_argument(p)
    add_force_bound_argument(p)
    add_cache_arguments(p, "sweep cache (default OUT/sweeps/cache)",
                        no_cache_help="recompute the sweeps")
    add_workers_argument(p)
    add_quiet_argument(p)
    add_parameter_arguments(p)
    return p


def _check(args: argparse.Namespace) -> tuple[Parameters, list[str], Path, Path | None]:
    """Check every input before anything is computed: values, files, folders.

    Returns
    -------
    (Parameters, list of str, Path, Path or None)
        The parameters, the contender kinds, the output folder and the
        ``--cache`` folder.

    Raises
    ------
    ValueError
        One line naming the option or file at fault.
    """
    require_not_empty(args, "--out", "--cache", "--config")
    require_int("--workers", args.workers, 1)
    if args.abc is not None and not is_seeds_folder(args.abc):
        read_abc_file(args.abc)  # a bad --abc file: one line naming it
    check_config_file(args.config)
    parameters = parameters_from_args(args)
    kinds = parse_contenders(args.contenders)
    if args.lqr is not None and not is_seeds_folder(args.lqr):
        read_lqr_file(args.lqr)  # a bad --lqr file: one line naming it
    force_bound_from_args(args)
    sw.contender_specs(kinds, args.abc, parameters, lqr=args.lqr)  # unknown kinds
    out = check_output_folder(args.out, "--out")
    for name in (REPORT_NAME, MANIFEST):
        if (out / name).is_dir():
            raise ValueError(f"--out {out}: {name} there is a folder; remove it or choose "
                             f"another --out")
    cache = check_output_folder(args.cache, "--cache") if args.cache else None
    if cache is None:
        check_output_folder(out / "sweeps" / "cache", "--out")
    return parameters, kinds, out, cache


@flags_in_errors(build_parser, words={"lqr_file": "--lqr"})
def main(argv: Sequence[str] | None = None) -> int:
    """``python -m analysis.report``: parse, check and call the library.

    The library is :func:`analysis.reporting.build_report`.

    Every input is checked before anything is computed; the output folder is
    locked while the report is made (:class:`model.workbench.outputs.FolderLock`).

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0, or 130 / 143 when stopped by SIGINT / SIGTERM (errors raise;
        :func:`model.workbench.cli.run_main` turns them into one line and exit code 2).
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    args = build_parser().parse_args(argv)
    parameters, kinds, out, cache = _check(args)
    with FolderLock(out, "--out"):
        try:
            report = build_report(out, args.abc, quick=args.quick, parameters=parameters,
                                  cache_dir=cache, use_cache=not args.no_cache,
                                  workers=args.workers,
                                  command="python -m analysis.report " + shlex.join(argv),
                                  progress=not args.quiet, contenders=kinds, lqr=args.lqr,
                                  force_bound=force_bound_from_args(args))
        except KeyboardInterrupt as exc:  # SIGTERM arrives as model.workbench.cli.Terminated (run_main)
            name, code = ("SIGTERM", 143) if isinstance(exc, Terminated) else ("SIGINT", 130)
            print(f"interrupted ({name}): the report was not written (the one in --out {out}, "
                  f"if any, is unchanged); the sweeps finished so far are kept in the cache, "
                  f"so the same command resumes from there", file=sys.stderr)
            return code
    for n in report.notes:
        print(f"note: {n}", file=sys.stderr)
    print(f"wrote {report.path} ({len(report.pages)} pages) and {MANIFEST} in "
          f"{report.wall_time:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main))
