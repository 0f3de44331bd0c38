"""Command-line options shared by the analysis commands (compare, sweeps, report).

Options that every command of the project uses (``--out``, ``--quiet``,
``--workers``, the vehicle's ``--set/--config``, plant options) are in
:mod:`model.cli`; this module adds the ones about the vehicles compared.
"""

from __future__ import annotations

import argparse

__all__ = ["command_parser", "add_abc_argument", "add_contenders_argument", "add_cache_arguments",
           "CONTENDER_KINDS", "parse_contenders"]

CONTENDER_KINDS = ("passive", "abcf", "lqr")
"""The vehicles an analysis can compare, in the order they are listed."""


def command_parser(module: str, description: str) -> argparse.ArgumentParser:
    """The parser of ``python -m <module>``, showing every option's default in ``--help``."""
    return argparse.ArgumentParser(prog=f"python -m {module}", description=description,
                                   formatter_class=argparse.ArgumentDefaultsHelpFormatter)


def add_abc_argument(parser: argparse.ArgumentParser | argparse._ArgumentGroup,
                     help: str = "abc_result.json of python -m tuning.abc (default: the paper's "
                                 "Table 3)") -> None:
    """Add ``--abc FILE``: the tuned ABCF centres (:func:`tuning.results.read_result`)."""
    parser.add_argument("--abc", metavar="FILE", help=help)


def add_contenders_argument(parser: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """Add ``--contenders LIST``: comma-separated vehicles among :data:`CONTENDER_KINDS`."""
    parser.add_argument("--contenders", default=",".join(CONTENDER_KINDS),
                        help="comma-separated: " + ", ".join(CONTENDER_KINDS))


def parse_contenders(value: str) -> list[str]:
    """The kinds of a ``--contenders`` value: stripped, empty entries dropped."""
    return [c.strip() for c in value.split(",") if c.strip()]


def add_cache_arguments(parser: argparse.ArgumentParser | argparse._ArgumentGroup,
                        default_help: str, no_cache_help: str = "recompute every sweep") -> None:
    """Add ``--cache DIR`` and ``--no-cache`` (the sweep cache)."""
    parser.add_argument("--cache", metavar="DIR", help=default_help)
    parser.add_argument("--no-cache", action="store_true", help=no_cache_help)
