"""Command line: the model's verification figures (docs/model.md), as ``verification.json``.

Example::

    python -m model.verify --out reports/verify
    python -m model.verify --part stiffness --part relief --set relief_gain=1e-11

Computes, under the given parameters, the stiffness of each plant at rest and RK4's
stability limit, the step-size error against CVODES, the agreement on a run that hits
every limit, the limits the training road touches, the relief valve's and the stops'
figures, the static loads and the memory example; writes them to ``verification.json``
in ``--out`` and prints one line per part. The work is done by :mod:`model.verification`.
"""

from __future__ import annotations

import argparse
import sys
from typing import Sequence

from model.options import add_parameter_arguments, parameters_from_args
from model.verification import PARTS, verification_figures, write_verification
from model.workbench.cli import (ArgumentParser, add_output_argument, add_quiet_argument,
                                 flags_in_errors, run_main)
from model.workbench.outputs import FolderLock, check_output_folder

__all__ = ["build_parser", "main"]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m model.verify``.

    Returns
    -------
    argparse.ArgumentParser
        The parser, its part names read from :data:`model.verification.PARTS`.
    """
    p = ArgumentParser(
        prog="python -m model.verify",
        description="Compute the model's verification figures (stiffness and RK4 limits, "
                    "step-size error and agreement with CVODES, the physical limits, static "
                    "loads) and write verification.json.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--part", action="append", choices=tuple(PARTS), default=None,
                   help="compute only this part (repeatable; default: every part)")
    add_parameter_arguments(p)
    add_output_argument(p, "reports/verify")
    add_quiet_argument(p, "print nothing while computing")
    return p


@flags_in_errors(build_parser)
def main(argv: Sequence[str] | None = None) -> int:
    """Entry point: compute the figures and write ``verification.json``.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code, 0 on success.
    """
    args = build_parser().parse_args(argv)
    parameters = parameters_from_args(args)
    out = check_output_folder(args.out, "--out")

    def progress(part: str) -> None:
        if not args.quiet:
            print(f"computing {part}", file=sys.stderr, flush=True)

    with FolderLock(out, "--out"):
        figures = verification_figures(parameters, args.part, progress)
        path = write_verification(out, figures, parameters)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(run_main(main))
