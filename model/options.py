"""Command-line options of the vehicle: ``--set``/``--config`` (parameters),
``--actuator`` and its variants (the active plant), ``--workers`` (batch threads).

The generic parser helpers (number types, ``--out``, ``--quiet``, :func:`run_main`)
are in :mod:`model.workbench.cli`; these options need the vehicle's parameters
and the batch runner, so they live with the vehicle.
"""

from __future__ import annotations

import argparse

from model.compute.batch import DEFAULT_WORKERS
from model.parameters import Parameters, flat_names
from model.overrides import load_toml, parse_assignments
from model.workbench.cli import Parser, accept_negative_numbers, positive_int

__all__ = ["add_workers_argument", "add_plant_arguments", "add_parameter_arguments",
           "parameters_from_args"]


def add_workers_argument(parser: Parser, help: str = "threads per batch") -> None:
    """Add ``--workers N``, the threads used for batches of simulations.

    Parameters
    ----------
    parser : argparse.ArgumentParser or argument group
        Where the options go.
    help : str
        The option's help text.
    """
    parser.add_argument("--workers", type=positive_int, default=DEFAULT_WORKERS, help=help)

def add_plant_arguments(parser: Parser, actuator_help: str = "active plant input: desired "
                        "force (force-tracking law) or valve opening",
                        lag_and_compensation: bool = True) -> None:
    """Add the options of the active plant (see :func:`model.dynamics.build_plant`).

    Parameters
    ----------
    parser : argparse.ArgumentParser or argument group
        Where the options go.
    actuator_help : str
        Help text of ``--actuator``.
    lag_and_compensation : bool
        Also add ``--valve-lag`` and ``--no-compensation`` (default).
    """
    from model.dynamics import ACTUATORS
    parser.add_argument("--actuator", choices=ACTUATORS, default=ACTUATORS[0], help=actuator_help)
    if lag_and_compensation:
        parser.add_argument("--valve-lag", action="store_true",
                            help="add the first-order servo-valve lag")
        parser.add_argument("--no-compensation", action="store_true",
                            help="drop the piston-flow compensation of the force-tracking law")

def add_parameter_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--config FILE`` and ``--set NAME=VALUE`` (the vehicle parameters) to a parser.

    Also makes the parser read negative numbers such as ``-1e6`` as values
    (:func:`model.workbench.cli.accept_negative_numbers`).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The parser.
    """
    accept_negative_numbers(parser)
    group = parser.add_argument_group("vehicle parameters")
    group.add_argument("--config", metavar="FILE",
                       help="TOML file of parameter overrides (flat names, e.g. k_s1 = 21000)")
    group.add_argument("--set", metavar="NAME=VALUE", action="append", default=[],
                       help="override one parameter (repeatable), SI units; names: "
                            + ", ".join(flat_names()))

def parameters_from_args(args: argparse.Namespace) -> Parameters:
    """Build :class:`Parameters` from ``--config`` then ``--set`` (which wins).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options of a parser given :func:`add_parameter_arguments`.

    Returns
    -------
    Parameters
        The paper's parameters with the overrides.

    Raises
    ------
    ValueError
        For an empty ``--config``, an unreadable configuration file, an unknown name or a
        non-physical value.
    """
    overrides: dict[str, float] = {}
    if args.config is not None:
        if not str(args.config).strip():
            raise ValueError("--config must not be empty (give a TOML file, or leave the "
                             "option out)")
        overrides.update(load_toml(args.config))
    overrides.update(parse_assignments(args.set, "--set"))
    return Parameters().with_overrides(overrides)
