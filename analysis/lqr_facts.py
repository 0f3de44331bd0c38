"""``python -m analysis.lqr_facts``: the linearisation check and the LQR design facts as JSON.

Parses the options and calls :func:`analysis.linear.facts.design_facts` and
:func:`analysis.linear.facts.write_design_facts` (the library,
:mod:`analysis.linear`)::

    python -m analysis.lqr_facts --out reports/lqr_facts

writes ``lqr_facts.json``: the linear model against the nonlinear simulator on a small
bump, the stability of the designs, the structure of the gain, the closed-loop modes and
the design variants on the training road (docs/lqr.md).
"""

from __future__ import annotations

from model.workbench.signals import hold_signals

if __name__ == "__main__":  # SIGINT / SIGTERM held, never lost, while the imports below load
    hold_signals()

import argparse
from typing import Sequence

from model.options import add_parameter_arguments, parameters_from_args
from model.workbench.cli import add_output_argument, add_quiet_argument, flags_in_errors, run_main
from model.workbench.outputs import FolderLock, check_output_folder

from analysis.linear.facts import design_facts, write_design_facts
from analysis.options import check_config_file, command_parser, require_not_empty

__all__ = ["build_parser", "main"]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m analysis.lqr_facts``.

    Returns
    -------
    argparse.ArgumentParser
    """
    p = command_parser(
        "analysis.lqr_facts",
        "Compute the linearisation check and the facts of the LQR design (stability, gain "
        "structure, closed-loop modes, design variants on the training road) and write "
        "them as lqr_facts.json.")
    add_parameter_arguments(p)
    add_quiet_argument(p)
    add_output_argument(p, "reports/lqr_facts")
    return p


@flags_in_errors(build_parser)
def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``python -m analysis.lqr_facts``: parse, compute, write.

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
    require_not_empty(args, "--out", "--config")
    check_config_file(args.config)
    parameters = parameters_from_args(args)
    out = check_output_folder(args.out, "--out")
    with FolderLock(out, "--out"):
        path = write_design_facts(design_facts(parameters), out)
    if not args.quiet:
        print(f"LQR design facts -> {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(run_main(main))
