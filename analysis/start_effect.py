"""``python -m analysis.start_effect``: a contender's sweeps from its rest and from zero, as JSON.

Parses the options and calls :func:`analysis.sweeps.start.start_effect` and
:func:`analysis.sweeps.start.write_start_effect` (the library, :mod:`analysis.sweeps`)::

    python -m analysis.start_effect --abc reports/abc/abc_result.json --out reports/start

writes ``start_effect.json``: J of every point of the Fig. 13b/c/d and spring sweeps for
the ABCF (``--abc``, default the paper's Table 3) started at its own rest on a flat road
and started from the zero state (docs/sweeps.md, "Start at rest").
"""

from __future__ import annotations

from model.workbench.signals import hold_signals

if __name__ == "__main__":  # SIGINT / SIGTERM held, never lost, while the imports below load
    hold_signals()

import argparse
from typing import Sequence

from model.workbench.cli import (add_output_argument, add_quiet_argument, flags_in_errors,
                                 positive_int, run_main)
from model.workbench.outputs import FolderLock, check_output_folder

from analysis.options import add_abc_argument, check_abc_file, command_parser, require_not_empty
from analysis.sweeps.contenders import contender_specs
from analysis.sweeps.define import define_sweeps
from analysis.sweeps.spec import SweepSettings, select_sweeps
from analysis.sweeps.start import START_SWEEPS, start_effect, write_start_effect

__all__ = ["build_parser", "main"]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m analysis.start_effect``.

    Returns
    -------
    argparse.ArgumentParser
    """
    p = command_parser(
        "analysis.start_effect",
        "Run sweeps for one ABCF from its own rest on a flat road and from the zero state, "
        "and write J of every point both ways as start_effect.json.")
    add_abc_argument(p)
    p.add_argument("--sweeps", default=",".join(START_SWEEPS),
                   help="comma-separated sweep names (as python -m analysis.sweeps --sweeps)")
    p.add_argument("--points", type=positive_int, default=None,
                   help="points per Fig. 13 sweep (default: the sweeps' own)")
    add_quiet_argument(p)
    add_output_argument(p, "reports/start_effect")
    return p


@flags_in_errors(build_parser)
def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``python -m analysis.start_effect``: parse, run both starts, write.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit code.
    """
    args = build_parser().parse_args(argv)
    require_not_empty(args, "--out", "--abc")
    abc = check_abc_file(args.abc)
    names = select_sweeps(args.sweeps)
    settings = SweepSettings() if args.points is None else SweepSettings(points=args.points)
    out = check_output_folder(args.out, "--out")
    specs = define_sweeps(names, settings)
    contender = contender_specs("abcf", abc=abc)[0]
    with FolderLock(out, "--out"):
        path = write_start_effect(start_effect(specs, contender), out)
    if not args.quiet:
        print(f"J from rest and from zero, {', '.join(names)} -> {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(run_main(main))
