"""``python -m analysis.sweeps``: parse the options, run the sweeps, write the files.

The parser reads its defaults and choices from :class:`SweepSettings` and the
module constants; the options shared with other commands come from
:mod:`model.cli` and :mod:`analysis.options`.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path
from typing import Sequence

from model.cli import (
    add_output_argument,
    add_parameter_arguments,
    add_quiet_argument,
    add_workers_argument,
    parameters_from_args,
)

from ..options import add_abc_argument, add_cache_arguments, add_contenders_argument
from .contenders import contender_specs
from .files import write_outputs
from .run import run_sweeps
from .spec import (
    DISTRIBUTIONS,
    POINT5_SIGNALS,
    QUICK,
    SWEEP_GROUPS,
    SWEEP_NAMES,
    SweepSettings,
    define_sweeps,
    parameter_overrides,
    select_sweeps,
)
from .stats import format_summary

__all__ = ["build_parser", "settings_from_args", "main"]

PROG = "python -m analysis.sweeps"

_QUICK_FLAGS = {k: "--" + k.replace("_", "-") for k in QUICK}
"""Options that override ``--quick`` when given explicitly (``training_periods``
has no option: ``--quick`` always sets it)."""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m analysis.sweeps``."""
    d = SweepSettings()
    p = argparse.ArgumentParser(
        prog=PROG,
        description="Robustness sweeps of the paper's Fig. 13 (sine and square road amplitude, "
                    "roll and pitch torque) and parametric uncertainty (spring, damper, "
                    "actuator, friction, Monte Carlo) for the passive, ABCF and LQR vehicles.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    add_abc_argument(p)
    p.add_argument("--sweeps", default="all",
                   help="comma-separated: " + ", ".join(SWEEP_NAMES) + ", or "
                        + ", ".join(SWEEP_GROUPS))
    add_contenders_argument(p)
    p.add_argument("--points", type=int, default=d.points, help="points per Fig. 13 sweep")
    p.add_argument("--uncertainty-points", type=int, default=d.uncertainty_points,
                   help="points per uncertainty sweep")
    p.add_argument("--monte-carlo", type=int, default=d.monte_carlo,
                   help="Monte Carlo samples")
    p.add_argument("--seed", type=int, default=d.seed, help="seed of the Monte Carlo draws")
    p.add_argument("--distribution", choices=DISTRIBUTIONS, default=d.distribution,
                   help="Monte Carlo draws (normal: mean mid-range, std a quarter of the range, "
                        "clipped)")
    p.add_argument("--duration", type=float, default=d.duration, help="Fig. 13 run length [s]")
    p.add_argument("--amplitudes", type=float, nargs=2, metavar=("LO", "HI"),
                   default=d.amplitude_range, help="road amplitudes of Fig. 13a/b [m]")
    p.add_argument("--torques", type=float, nargs=2, metavar=("LO", "HI"),
                   default=d.torque_range, help="torques of Fig. 13c/d [N m]")
    p.add_argument("--factors", type=float, nargs=2, metavar=("LO", "HI"),
                   default=d.factor_range, help="spring, damper, actuator factors [-]")
    p.add_argument("--mu", type=float, nargs=2, metavar=("LO", "HI"), default=d.mu_range,
                   help="friction mu [N]")
    p.add_argument("--iso-class", default=d.iso_class, help="ISO 8608 class of Fig. 13c/d")
    p.add_argument("--speed", type=float, default=d.speed, help="speed on the random road [m/s]")
    p.add_argument("--road-seed", type=int, default=d.road_seed, help="seed of the random road")
    p.add_argument("--point5", choices=tuple(POINT5_SIGNALS), default=d.point5,
                   help="fifth point of eq. 20: the seat z_us5 or the body under it z_s5")
    p.add_argument("--quick", action="store_true",
                   help=f"{QUICK['points']} points, {QUICK['duration']:g} s runs, "
                        f"{QUICK['monte_carlo']} Monte Carlo samples (explicit options win)")
    add_output_argument(p, "reports/sweeps")
    add_cache_arguments(p, "cache folder (default OUT/cache)")
    add_workers_argument(p)
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="Dask scheduler address (e.g. tcp://host:8786): run there "
                        "(needs the optional extra dask[distributed])")
    add_quiet_argument(p, help="no progress bar or tables")
    add_parameter_arguments(p)
    return p


def settings_from_args(args: argparse.Namespace, argv: Sequence[str]) -> SweepSettings:
    """:class:`SweepSettings` from parsed arguments (``--quick`` then explicit options)."""
    given = {a.split("=")[0] for a in argv if a.startswith("--")}
    values = dict(points=args.points, uncertainty_points=args.uncertainty_points,
                  monte_carlo=args.monte_carlo, seed=args.seed, distribution=args.distribution,
                  duration=args.duration, amplitude_range=tuple(args.amplitudes),
                  torque_range=tuple(args.torques), factor_range=tuple(args.factors),
                  mu_range=tuple(args.mu), iso_class=args.iso_class, speed=args.speed,
                  road_seed=args.road_seed, point5=args.point5)
    if not args.quick:
        return SweepSettings(**values)
    return SweepSettings.quick(**{k: v for k, v in values.items()
                                  if k not in _QUICK_FLAGS or _QUICK_FLAGS[k] in given})


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m analysis.sweeps``: parse, run the sweeps, write the files."""
    argv = list(sys.argv[1:] if argv is None else argv)
    args = build_parser().parse_args(argv)
    settings = settings_from_args(args, argv)
    parameters = parameters_from_args(args)
    names = select_sweeps(args.sweeps)
    specs = define_sweeps(names, settings, parameter_overrides(parameters))
    contenders = contender_specs(args.contenders, args.abc, parameters)
    notes = []
    if args.abc is None and any(c.kind == "abcf" for c in contenders):
        notes.append("no --abc file: ABCF uses the paper's Table 3 centres with the default "
                     "closed-loop settings")
        print("note: " + notes[-1], file=sys.stderr)
    out = Path(args.out)
    result = run_sweeps(specs, contenders, cache_dir=Path(args.cache) if args.cache
                        else out / "cache", use_cache=not args.no_cache, workers=args.workers,
                        scheduler=args.scheduler, progress=not args.quiet,
                        point5=settings.point5, settings=settings, notes=notes)
    paths = write_outputs(result, out, f"{PROG} " + shlex.join(argv))
    if not args.quiet:
        print(format_summary(result))
    n_cached = sum(k.cached for d in result.costs.values() for k in d.values())
    n_all = sum(len(d) for d in result.costs.values())
    print(f"wall time {result.wall_time:.1f} s ({n_cached} of {n_all} sweep runs from the "
          f"cache); wrote {paths['json']}, {paths['csv'].name}, {paths['pdf'].name}")
    return 0
