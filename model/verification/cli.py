"""``python -m model.verification {roads,comfort} --out DIR``: the checks of docs/roads.md
and docs/comfort.md as JSON.

Parses the options and calls :func:`model.verification.checks.write_checks`.
"""

from __future__ import annotations

import argparse
import sys
from typing import Sequence

from model.workbench.cli import ArgumentParser, add_output_argument

__all__ = ["build_parser", "main"]

SUBJECT_NAMES = ("roads", "comfort")
"""The subjects, as :data:`model.verification.checks.SUBJECTS` names them (kept here so
that ``--help`` imports no check)."""


def build_parser() -> argparse.ArgumentParser:
    """The parser of ``python -m model.verification``.

    Returns
    -------
    argparse.ArgumentParser
        A positional subject and ``--out``.
    """
    p = ArgumentParser(prog="python -m model.verification",
                       description="Run the checks of the ISO 8608 roads (roads) or of the "
                                   "ISO 2631-1 weightings (comfort) and write "
                                   "<subject>_checks.json.",
                       formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("subject", choices=SUBJECT_NAMES, help="what to check")
    add_output_argument(p, "reports/verification")
    return p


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
    from model.verification.checks import write_checks

    print(f"wrote {write_checks(args.subject, args.out)}")
    return 0
