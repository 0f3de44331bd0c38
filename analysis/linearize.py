"""``python -m analysis.linearize``: linearise a vehicle, write its model and print its modes.

Parses the options, checks them, and calls
:func:`analysis.linear.export_linear_system` (the library, :mod:`analysis.linear`)::

    python -m analysis.linearize --plant passive --format mat --out reports/linear
    python -m analysis.linearize --plant active --actuator force --at point.json \\
        --format json --out reports/linear_active
"""

from __future__ import annotations

from model.workbench.signals import hold_signals

if __name__ == "__main__":  # SIGINT / SIGTERM held, never lost, while the imports below load
    hold_signals()

import argparse
from typing import Sequence

from model.dynamics import build_plant
from model.options import add_parameter_arguments, add_plant_arguments, parameters_from_args
from model.workbench.cli import add_output_argument, flags_in_errors, run_main
from model.workbench.outputs import FolderLock, check_output_folder

from analysis.linear.files import FILE_STEM, FORMATS, MANIFEST, export_linear_system
from analysis.linear.modes import format_modal_table, modal_table
from analysis.linear.point import load_operating_point
from analysis.linear.system import INPUT_SETS
from analysis.options import check_config_file, command_parser, require_not_empty

__all__ = ["PLANTS", "build_parser", "main"]

PLANTS = ("passive", "active")
"""Vehicles :func:`main` linearises (``--plant``)."""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m analysis.linearize``.

    Returns
    -------
    argparse.ArgumentParser
    """
    p = command_parser(
        "analysis.linearize",
        "Linearise the passive or active vehicle (exact CasADi Jacobians), write "
        "A, B, C, D with the signal names and print the modal table.")
    p.add_argument("--plant", choices=PLANTS, default=PLANTS[0],
                   help="which vehicle to linearise")
    add_plant_arguments(p)
    p.add_argument("--inputs", choices=INPUT_SETS, default=INPUT_SETS[0],
                   help="plant inputs and disturbances, or only one of them")
    p.add_argument("--at", metavar="FILE", default=None,
                   help='operating point, JSON: {"x": [...], "u": [...], "d": [...]} (lists or '
                        'name->value mappings, missing = 0) or a mapping of state names '
                        '(pressures in MPa); default: rest')
    p.add_argument("--format", choices=FORMATS, default=FORMATS[0], help="file format")
    add_parameter_arguments(p)
    add_output_argument(p, "reports/linearize")
    return p


@flags_in_errors(build_parser)
def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``python -m analysis.linearize``: parse, export, print the modes.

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
    require_not_empty(args, "--out", "--at", "--config")
    check_config_file(args.config)
    plant = build_plant(args.plant == "active", args.actuator, args.valve_lag,
                        not args.no_compensation)
    point = load_operating_point(args.at, plant) if args.at is not None else None
    parameters = parameters_from_args(args)
    out = check_output_folder(args.out, "--out")
    for name in (f"{FILE_STEM}.{args.format}", MANIFEST):
        if (out / name).is_dir():
            raise ValueError(f"--out {out}: {name} there is a folder; remove it or choose "
                             f"another --out")
    with FolderLock(out, "--out"):
        sys, path = export_linear_system(plant, parameters, out, args.format, point,
                                         args.inputs)
    print(f"{sys.name}: {sys.nstates} states, {sys.ninputs} inputs, {sys.noutputs} outputs "
          f"-> {path}")
    print(format_modal_table(modal_table(sys)))
    return 0


if __name__ == "__main__":
    raise SystemExit(run_main(main))
