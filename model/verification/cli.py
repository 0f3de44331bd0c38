"""``python -m model.verification SUBJECT --out DIR``: the checks of the docs as JSON.

Examples::

    python -m model.verification roads --out reports/verification
    python -m model.verification comfort --out reports/verification
    python -m model.verification plant --out reports/verification
    python -m model.verification plant --part stiffness --part relief --set relief_gain=1e-11

``roads`` and ``comfort`` (docs/roads.md, docs/comfort.md) write
``<subject>_checks.json`` through :func:`model.verification.checks.write_checks`;
``plant`` (docs/model.md) computes the model's verification figures under the given
parameters and writes ``verification.json`` through
:func:`model.verification.plant.write_verification`. This module only parses the options
and calls them.
"""

from __future__ import annotations

import argparse
import sys
from typing import Sequence

from model.options import add_parameter_arguments, parameters_from_args
from model.workbench.cli import (ArgumentParser, add_output_argument, add_quiet_argument,
                                 flags_in_errors)
from model.workbench.outputs import FolderLock, check_output_folder

__all__ = ["build_parser", "main"]

CHECK_SUBJECTS = ("roads", "comfort")
"""The subjects of :data:`model.verification.checks.SUBJECTS` (kept here so that ``--help``
imports no check)."""

PLANT_PARTS = ("stiffness", "relief", "static", "memory", "codegen", "stops", "training_road",
               "hard_run", "step_errors")
"""The parts of :data:`model.verification.plant.PARTS` (kept here for the same reason; a
test checks that both agree)."""

DEFAULT_OUT = "reports/verification"


def build_parser() -> argparse.ArgumentParser:
    """The parser of ``python -m model.verification``.

    Returns
    -------
    argparse.ArgumentParser
        One sub-command per subject: ``roads`` and ``comfort`` take ``--out``; ``plant``
        also ``--part``, the parameter options and ``--quiet``.
    """
    p = ArgumentParser(prog="python -m model.verification",
                       description="Run the checks of the ISO 8608 roads (roads), of the "
                                   "ISO 2631-1 weightings (comfort) or the model's "
                                   "verification figures (plant) and write them as JSON.")
    sub = p.add_subparsers(dest="subject", required=True, metavar="SUBJECT",
                           parser_class=ArgumentParser)
    for name, what in (("roads", "the ISO 8608 and square roads (docs/roads.md)"),
                       ("comfort", "the ISO 2631-1 weightings (docs/comfort.md)")):
        s = sub.add_parser(name, help=what, description=f"Check {what}; write "
                           f"{name}_checks.json.",
                           formatter_class=argparse.ArgumentDefaultsHelpFormatter)
        add_output_argument(s, DEFAULT_OUT)
    s = sub.add_parser("plant", help="the model's stiffness, RK4 limits and error, agreement "
                       "with CVODES, physical limits, static loads (docs/model.md)",
                       description="Compute the model's verification figures (stiffness and "
                                   "RK4 limits, step-size error and agreement with CVODES, "
                                   "the physical limits, static loads) and write "
                                   "verification.json.",
                       formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    s.add_argument("--part", action="append", choices=PLANT_PARTS, default=None,
                   help="compute only this part (repeatable; default: every part)")
    add_parameter_arguments(s)
    add_output_argument(s, DEFAULT_OUT)
    add_quiet_argument(s, "print nothing while computing")
    return p


def _plant(args: argparse.Namespace) -> int:
    from model.verification.plant import verification_figures, write_verification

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


@flags_in_errors(build_parser)
def main(argv: Sequence[str] | None = None) -> int:
    """Run the checks of one subject and write their JSON file.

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
    if args.subject == "plant":
        return _plant(args)
    from model.verification.checks import write_checks

    check_output_folder(args.out, "--out")  # before the checks run
    print(f"wrote {write_checks(args.subject, args.out)}")
    return 0
