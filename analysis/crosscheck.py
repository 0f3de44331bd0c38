"""``python -m analysis.crosscheck``: the fuzzy core and its ``.fis`` files against scikit-fuzzy
and fuzzylab, and the antisymmetry of the paper's Table 3, written as ``crosscheck.json``.

Parses the options and calls :func:`fuzzy.crosscheck.cross_checks` (the library) on
:data:`model.controllers.abcf.TABLE3`::

    python -m analysis.crosscheck --out reports/crosscheck

Needs scikit-fuzzy, networkx and fuzzylab (the ``test`` extra).
"""

from __future__ import annotations

from model.workbench.signals import hold_signals

if __name__ == "__main__":  # SIGINT / SIGTERM held, never lost, while the imports below load
    hold_signals()

import argparse
from typing import Sequence

from fuzzy.crosscheck import cross_checks
from model.controllers.abcf import TABLE3
from model.workbench.cli import add_output_argument, flags_in_errors, run_main
from model.workbench.files import write_json
from model.workbench.outputs import check_output_folder

from analysis.options import command_parser, require_not_empty

__all__ = ["OUTPUT_NAME", "build_parser", "main"]

OUTPUT_NAME = "crosscheck.json"
"""The file written in ``--out``."""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m analysis.crosscheck``.

    Returns
    -------
    argparse.ArgumentParser
    """
    p = command_parser(
        "analysis.crosscheck",
        "Compare the fuzzy controller with scikit-fuzzy and its .fis files read by fuzzylab, "
        "and measure how far Table 3 is from antisymmetric; write crosscheck.json.")
    add_output_argument(p, "reports/crosscheck")
    return p


@flags_in_errors(build_parser)
def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``python -m analysis.crosscheck``: run the checks, write the file.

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
    require_not_empty(args, "--out")
    out = check_output_folder(args.out, "--out")
    try:
        checks = cross_checks(TABLE3)
    except ImportError as exc:
        raise ValueError(f"{exc}; install the test extra (scikit-fuzzy, networkx, "
                         f"fuzzylab)") from exc
    path = write_json(out / OUTPUT_NAME, checks)
    print(f"Table 3 antisymmetric to within {checks['table']['antisymmetry_defect_N']:.3g} N; "
          f"scikit-fuzzy agrees to {checks['skfuzzy']['distinct_error']:.1e} N; "
          f"-> {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(run_main(main))
