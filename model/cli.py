"""Command-line helpers shared by the project's ``python -m`` entry points.

They only parse arguments and report errors; the work is done by library
functions that a notebook user can call directly.
"""

from __future__ import annotations

import argparse
import sys
from typing import Callable, Sequence, Union

from .batch import DEFAULT_WORKERS
from .parameters import Parameters, flat_names, load_toml, parse_assignments

__all__ = ["add_parameter_arguments", "add_plant_arguments", "add_output_argument",
           "add_quiet_argument", "add_workers_argument", "parameters_from_args", "run_main",
           "DEFAULT_WORKERS"]

Parser = Union[argparse.ArgumentParser, "argparse._ArgumentGroup"]


def add_output_argument(parser: Parser, default: str) -> None:
    """Add ``--out DIR``, the output folder, with this command's default."""
    parser.add_argument("--out", default=default, help="output folder")


def add_quiet_argument(parser: Parser, help: str = "no progress bar") -> None:
    """Add ``--quiet``."""
    parser.add_argument("--quiet", action="store_true", help=help)


def add_workers_argument(parser: Parser, help: str = "threads per batch") -> None:
    """Add ``--workers N``, the threads used for batches of simulations."""
    parser.add_argument("--workers", type=int, default=DEFAULT_WORKERS, help=help)


def add_plant_arguments(parser: Parser, actuator_help: str = "active plant input: desired "
                        "force (force-tracking law) or valve opening",
                        lag_and_compensation: bool = True) -> None:
    """Add the options of the active plant: ``--actuator`` and, optionally,
    ``--valve-lag`` and ``--no-compensation`` (see :func:`model.dynamics.build_plant`)."""
    from .dynamics import ACTUATORS
    parser.add_argument("--actuator", choices=ACTUATORS, default=ACTUATORS[0], help=actuator_help)
    if lag_and_compensation:
        parser.add_argument("--valve-lag", action="store_true",
                            help="add the first-order servo-valve lag")
        parser.add_argument("--no-compensation", action="store_true",
                            help="drop the piston-flow compensation of the force-tracking law")


def add_parameter_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--config FILE`` and ``--set NAME=VALUE`` (the vehicle parameters) to a parser."""
    group = parser.add_argument_group("vehicle parameters")
    group.add_argument("--config", metavar="FILE",
                       help="TOML file of parameter overrides (flat names, e.g. k_s1 = 21000)")
    group.add_argument("--set", metavar="NAME=VALUE", action="append", default=[],
                       help="override one parameter (repeatable), SI units; names: "
                            + ", ".join(flat_names()))


def parameters_from_args(args: argparse.Namespace) -> Parameters:
    """Build :class:`Parameters` from ``--config`` then ``--set`` (which wins)."""
    overrides: dict[str, float] = {}
    if args.config:
        overrides.update(load_toml(args.config))
    overrides.update(parse_assignments(args.set))
    return Parameters().with_overrides(overrides)


def run_main(main: Callable[[Sequence[str] | None], int], argv: Sequence[str] | None = None) -> int:
    """Run ``main`` and turn expected errors into a one-line message and exit code 2."""
    from .simulation import SimulationError
    try:
        return main(argv)
    except (ValueError, SimulationError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
