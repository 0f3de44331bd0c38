"""Command line: simulate the passive and/or active vehicle over a road.

Example::

    python -m model.simulate --plant both --road square --duration 9 --out reports/sim --plot

Writes ``result.json`` (settings, metrics, flags, package versions),
``timeseries.csv`` and ``timeseries.mat`` (time and every named output) and,
with ``--plot``, ``responses.png``, then ``manifest.json`` (their sizes and
digests) last; prints a short summary. The output folder is checked before
anything is simulated and locked during the run (docs/model.md,
Reliability). The work is done by :mod:`model.experiment`.
"""

from __future__ import annotations

from model.workbench.signals import hold_signals

if __name__ == "__main__":  # SIGINT / SIGTERM held, never lost, while the imports below load
    hold_signals()

import argparse
import sys
from typing import Sequence

from model.workbench.cli import (ArgumentParser, OptionValueError, add_output_argument, finite_float,
                                 flags_in_errors, non_negative_float, non_negative_int,
                                 positive_float, run_main)
from model.workbench.validation import shorten
from model.options import add_parameter_arguments, add_plant_arguments, parameters_from_args
from model.compute.compiled import CompileOptions
from model.experiment import (CONTROLLER_CHOICES, DEFAULT_DURATION, DEFAULT_GAINS, PLANT_CHOICES,
                              default_amplitude, default_frequency, experiment_road,
                              experiment_summary, run_plants, summary_lines, write_experiment)
from model.integrator import DEFAULT_STEP
from model.roads.iso8608 import iso8608_psd
from model.workbench.outputs import FolderLock, check_output_folder
from model.roads.profiles import ROAD_NAMES, TRAINING_PERIODS
from model.roads.profile import RoadProfile

__all__ = ["main", "build_parser", "road_from_args"]

_PERIODS = {2.0: "two", 3.0: "three", 4.0: "four"}  # the help spells the period count


def _iso_class(text: str) -> str:
    """argparse ``type`` of ``--iso-class``: the library's check, naming the option."""
    try:
        iso8608_psd(0.1, text)
    except ValueError:
        raise OptionValueError(f"{shorten(repr(text))} is not an ISO 8608 class",
                               "one of the letters A..H, case-insensitive") from None
    return text


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m model.simulate``.

    Returns
    -------
    argparse.ArgumentParser
        The parser, its defaults read from the library.
    """
    p = ArgumentParser(
        prog="python -m model.simulate",
        description="Simulate the 8-DOF vehicle (passive, active or both) over a road and "
                    "write result.json, timeseries.csv/.mat and an optional plot.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--plant", choices=PLANT_CHOICES, default=PLANT_CHOICES[-1],
                   help="which vehicle to simulate")
    p.add_argument("--road", choices=ROAD_NAMES, default=ROAD_NAMES[0], help="road profile")
    p.add_argument("--amplitude", type=finite_float, default=None,
                   help=f"road amplitude [m] (default: {default_amplitude('square'):g}, or "
                        f"{default_amplitude('bump'):g} for the bump)")
    p.add_argument("--frequency", type=positive_float, default=None,
                   help=f"square/sine frequency [Hz] (default: {default_frequency('square'):g} "
                        f"square, {default_frequency('sine'):g} sine)")
    periods = _PERIODS.get(TRAINING_PERIODS, f"{TRAINING_PERIODS:g}")
    p.add_argument("--duration", type=positive_float, default=None,
                   help=f"simulated time [s] (default: {periods} periods of the square road, "
                        f"else {DEFAULT_DURATION:g})")
    step = f"{DEFAULT_STEP * 1e3:g} ms"
    p.add_argument("--dt", type=positive_float, default=None,
                   help=f"integration step [s] (default: {step}, aligned with the square wave's "
                        f"switches as period/round(period/{step}))")
    p.add_argument("--speed", type=positive_float, default=None,
                   help="forward speed [m/s] (random and bump roads; with square/sine/step it "
                        "delays the rear wheels by wheelbase/speed)")
    p.add_argument("--iso-class", type=_iso_class, default="C",
                   help="ISO 8608 class A..H of the random road")
    p.add_argument("--seed", type=non_negative_int, default=0, help="seed of the random road")
    p.add_argument("--tx", type=finite_float, default=0.0, help="roll (cornering) torque T_x [N m]")
    p.add_argument("--ty", type=finite_float, default=0.0, help="pitch (braking) torque T_y [N m]")
    add_plant_arguments(p)
    p.add_argument("--controller", choices=CONTROLLER_CHOICES, default=CONTROLLER_CHOICES[0],
                   help="active plant: open loop with zero command, or the linear corner "
                        "feedback baseline of model.feedback (force actuator)")
    p.add_argument("--gains", type=non_negative_float, nargs=2, metavar=("KP", "KD"),
                   default=DEFAULT_GAINS,
                   help="gains of --controller pd [N/m, N s/m]")
    p.add_argument("--vm", action="store_true",
                   help="run on CasADi's virtual machine instead of compiled C")
    add_parameter_arguments(p)
    add_output_argument(p, "reports/simulate")
    p.add_argument("--plot", action="store_true", help="also write responses.png")
    return p


def road_from_args(args: argparse.Namespace, wheelbase: float) -> RoadProfile:
    """Build the road (and its time grid) that the arguments describe.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options of :func:`build_parser`.
    wheelbase : float
        Wheelbase for the rear-wheel delay [m].

    Returns
    -------
    RoadProfile
        :func:`model.experiment.experiment_road` of the options.
    """
    return experiment_road(args.road, amplitude=args.amplitude, frequency=args.frequency,
                           duration=args.duration, dt=args.dt, speed=args.speed,
                           iso_class=args.iso_class, seed=args.seed, wheelbase=wheelbase)


@flags_in_errors(build_parser)
def main(argv: Sequence[str] | None = None) -> int:
    """Entry point: simulate, print the summary and write the result set.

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
    params = parameters_from_args(args)
    check_output_folder(args.out)  # before any work: a bad --out costs nothing
    road = road_from_args(args, params.vehicle.wheelbase)
    with FolderLock(args.out):
        return _run(args, argv, params, road)


def _run(args: argparse.Namespace, argv: Sequence[str] | None, params, road: RoadProfile) -> int:
    plants = ("passive", "active") if args.plant == "both" else (args.plant,)
    results, timings = run_plants(
        road, params, plants, actuator=args.actuator, valve_lag=args.valve_lag,
        compensation=not args.no_compensation, controller=args.controller, gains=args.gains,
        torque_x=args.tx, torque_y=args.ty, compile=CompileOptions(enabled=not args.vm))
    command = "python -m model.simulate " + " ".join(argv if argv is not None else sys.argv[1:])
    summary = experiment_summary(command, road, results, timings, params, args.tx, args.ty)
    title = None
    if args.plot:
        what = ("active = actuators commanded to zero force (friction only)"
                if args.controller == "none" else f"active = linear corner feedback {args.gains}")
        title = (f"{road.name} road: " + " vs ".join(results)
                 + (f"\n{what}" if "active" in results else ""))
    out = write_experiment(args.out, summary, results, title, lock=False, road=road)
    for line in summary_lines(road, results, timings):
        print(line)
    print(f"wrote {out}/result.json, timeseries.csv, timeseries.mat"
          + (", responses.png" if args.plot else ""))
    return 0


if __name__ == "__main__":
    raise SystemExit(run_main(main))
