"""``python -m analysis.sweeps``: parse the options, run the sweeps, write the files.

The parser reads its defaults and choices from :class:`SweepSettings` and the
module constants; the options shared with other commands come from
:mod:`model.workbench.cli` and :mod:`analysis.options`.

Bad input is one ``error:`` line naming the option (exit 2), checked before
any simulation runs: the values, the memory a run needs, the ``--out`` and
``--cache`` folders. The output folder is locked for the run. SIGINT and
SIGTERM stop a run with one line and exit 130 and 143; the sweeps finished by
then are in the cache, so the same command resumes (``docs/sweeps.md``,
"Reliability").
"""

from __future__ import annotations

import argparse
import shlex
import sys
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

from model.workbench.cli import add_overwrite_argument, output_claim
from model.workbench.cli import (ArgumentParser, add_output_argument, add_quiet_argument,
                                 flags_in_errors, one_line_warnings)
from model.workbench.signals import Terminated
from model.options import add_parameter_arguments, add_workers_argument, parameters_from_args
from model.compute.kernel_option import add_kernel_argument, kernel_compile_options
from model.workbench.reading import read_text_file
from model.workbench.outputs import FolderLock, check_output_folder
from model.workbench.validation import require_int, require_positive
from tuning.result_kinds import is_seeds_folder

from analysis.options import (add_abc_argument, add_cache_arguments, add_contenders_argument,
                              add_force_bound_argument, add_lqr_argument, force_bound_from_args)
from analysis.sweeps.cache import CacheWarning
from analysis.sweeps.contenders import contender_specs, seed_specs
from analysis.sweeps.distributed import SCHEDULER_TIMEOUT
from analysis.sweeps.files import MANIFEST, OUTPUT_NAMES, write_outputs
from analysis.sweeps.run import run_sweeps
from analysis.sweeps.define import define_sweeps
from analysis.sweeps.spec import (DISTRIBUTIONS, POINT5_SIGNALS, QUICK, SWEEP_GROUPS, SWEEP_NAMES,
                                  SweepSettings, parameter_overrides, select_sweeps)
from analysis.sweeps.stats import format_summary

__all__ = ["CONFIG_MAX_BYTES", "build_parser", "settings_from_args", "main"]

PROG = "python -m analysis.sweeps"

CONFIG_MAX_BYTES = 1 << 20
"""Largest ``--config`` file read [bytes] (1 MiB: a parameter file is a few hundred)."""

_OPTIONS = {"points": "--points", "uncertainty_points": "--uncertainty-points",
            "monte_carlo": "--monte-carlo", "seed": "--seed", "distribution": "--distribution",
            "duration": "--duration", "amplitude_range": "--amplitudes",
            "torque_range": "--torques", "factor_range": "--factors", "mu_range": "--mu",
            "iso_class": "--iso-class", "speed": "--speed", "road_seed": "--road-seed",
            "point5": "--point5", "valve_range": "--valve-range",
            "supply_range": "--supply-range", "capacity_amplitude": "--capacity-amplitude"}
"""The option of each :class:`SweepSettings` field, for messages."""

_QUICK_FLAGS = {k: "--" + k.replace("_", "-") for k in QUICK}
"""Options that override ``--quick`` when given explicitly (``training_periods``
has no option: ``--quick`` always sets it)."""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m analysis.sweeps``.

    Returns
    -------
    argparse.ArgumentParser
    """
    d = SweepSettings()
    p = ArgumentParser(
        prog=PROG,
        description="Robustness sweeps of the paper's Fig. 13 (sine and square road amplitude, "
                    "roll and pitch torque), parametric uncertainty (spring, damper, "
                    "actuator, friction, Monte Carlo) and valve capacity (x_v_max, P_s) for "
                    "the passive, ABCF and LQR vehicles.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    add_abc_argument(p, help="abc_result.json of python -m tuning.abc, or the --out folder of "
                             "python -m tuning.abc --seeds: every seed is swept and shown as "
                             "mean and spread (default: the paper's Table 3)")
    add_lqr_argument(p)
    add_force_bound_argument(p)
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
    p.add_argument("--valve-range", type=float, nargs=2, metavar=("LO", "HI"),
                   default=d.valve_range, help="valve limits x_v_max of the valve sweep [m]")
    p.add_argument("--supply-range", type=float, nargs=2, metavar=("LO", "HI"),
                   default=d.supply_range, help="supply pressures P_s of the supply sweep [Pa]")
    p.add_argument("--capacity-amplitude", type=float, default=d.capacity_amplitude,
                   help="square-road amplitude of the valve and supply sweeps [m]")
    p.add_argument("--quick", action="store_true",
                   help=f"{QUICK['points']} points, {QUICK['duration']:g} s runs, "
                        f"{QUICK['monte_carlo']} Monte Carlo samples (explicit options win)")
    add_output_argument(p, "reports/sweeps")
    add_overwrite_argument(p)
    add_cache_arguments(p, "cache folder (default OUT/cache)")
    add_workers_argument(p)
    add_kernel_argument(p, arithmetic=False)
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="Dask scheduler address (e.g. tcp://host:8786): run there "
                        "(needs the optional extra dask[distributed])")
    p.add_argument("--scheduler-timeout", type=float, default=SCHEDULER_TIMEOUT, metavar="S",
                   help="seconds to wait for the scheduler to accept and to answer")
    add_quiet_argument(p, help="no progress bar or tables")
    add_parameter_arguments(p)
    return p


def settings_from_args(args: argparse.Namespace, argv: Sequence[str]) -> SweepSettings:
    """:class:`SweepSettings` from parsed arguments (``--quick`` then explicit options).

    Parameters
    ----------
    args : argparse.Namespace
        From :func:`build_parser`.
    argv : sequence of str
        The arguments given: with ``--quick``, an option given
        explicitly wins over the quick value.

    Returns
    -------
    SweepSettings
        Validated settings.
    """
    given = {a.split("=")[0] for a in argv if a.startswith("--")}
    values = dict(points=args.points, uncertainty_points=args.uncertainty_points,
                  monte_carlo=args.monte_carlo, seed=args.seed, distribution=args.distribution,
                  duration=args.duration, amplitude_range=tuple(args.amplitudes),
                  torque_range=tuple(args.torques), factor_range=tuple(args.factors),
                  mu_range=tuple(args.mu), iso_class=args.iso_class, speed=args.speed,
                  road_seed=args.road_seed, point5=args.point5,
                  valve_range=tuple(args.valve_range), supply_range=tuple(args.supply_range),
                  capacity_amplitude=args.capacity_amplitude)
    try:
        if not args.quick:
            return SweepSettings(**values)
        return SweepSettings.quick(**{k: v for k, v in values.items()
                                      if k not in _QUICK_FLAGS or _QUICK_FLAGS[k] in given})
    except ValueError as exc:
        raise ValueError(_name_option(str(exc))) from None


def _name_option(message: str) -> str:
    """A :class:`SweepSettings` message with its leading field name replaced by the option."""
    head, sep, rest = message.partition(" ")
    field = head.rstrip(":")
    if field in _OPTIONS:
        return _OPTIONS[field] + head[len(field):] + sep + rest
    return message


def _check_config(path: str | None) -> None:
    """Refuse a ``--config`` that is not a regular file of at most :data:`CONFIG_MAX_BYTES`
    (a folder, ``/dev/zero``, a FIFO) before :func:`model.overrides.load_toml` reads it."""
    if path is None:
        return
    read_text_file(path, "--config", CONFIG_MAX_BYTES)  # not a file, large, not UTF-8


@dataclass(frozen=True)
class _Plan:
    """A checked run: everything :func:`main` needs, made before any simulation."""

    settings: SweepSettings
    specs: tuple
    contenders: tuple
    out: Path
    cache_dir: Path
    timeout: float
    notes: tuple[str, ...]


def _plan(args: argparse.Namespace, argv: Sequence[str]) -> _Plan:
    """Check every input (values, files, folders, memory) and build the run's specifications.

    Raises
    ------
    ValueError
        One line naming the option at fault.
    """
    for option in ("out", "cache", "abc", "lqr", "config", "scheduler"):
        if getattr(args, option) is not None and not str(getattr(args, option)).strip():
            raise ValueError(f"--{option} must not be empty")
    settings = settings_from_args(args, argv)
    require_int("--workers", args.workers, 1)
    timeout = require_positive("--scheduler-timeout", args.scheduler_timeout, "s")
    _check_config(args.config)
    parameters = parameters_from_args(args)
    specs = define_sweeps(select_sweeps(args.sweeps), settings, parameter_overrides(parameters))
    contenders = contender_specs(args.contenders, args.abc, parameters, lqr=args.lqr,
                                 force_bound=force_bound_from_args(args))
    out = check_output_folder(args.out, "--out")
    for name in (*OUTPUT_NAMES.values(), MANIFEST):
        if (out / name).is_dir():
            raise ValueError(f"--out {out}: {name} there is a folder; remove it or choose "
                             f"another --out")
    cache_dir = check_output_folder(args.cache, "--cache") if args.cache else out / "cache"
    notes: tuple[str, ...] = ()
    if args.abc is None and any(c.kind == "abcf" for c in contenders):
        notes = ("no --abc file: ABCF uses the paper's Table 3 centres with the default "
                 "closed-loop settings",)
    notes += _seed_notes(contenders, (("abcf", args.abc), ("lqr", args.lqr)))
    return _Plan(settings, specs, contenders, out, cache_dir, timeout, notes)


def _seed_notes(contenders: Sequence, sources: Sequence[tuple[str, str | None]]
                ) -> tuple[str, ...]:
    """Notes on the contenders over seeds: which seeds, and those left out."""
    notes = []
    for kind, folder in sources:
        seeded = [c for c in contenders if c.kind == kind and c.group]
        if not seeded or folder is None or not is_seeds_folder(folder):
            continue
        notes.append(f"{seeded[0].group} over seeds {[c.seed for c in seeded]} of {folder}: "
                     "each seed is swept, the tables and plots show mean and spread")
        left_out = seed_specs(folder, kind)[1]
        if left_out:
            notes.append(left_out)
    return tuple(notes)


@flags_in_errors(build_parser, words={"names": "--sweeps"})
def main(argv: Sequence[str] | None = None) -> int:
    """``python -m analysis.sweeps``: parse, check, run the sweeps, write the files.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0, or 130 / 143 when stopped by SIGINT / SIGTERM (the finished sweeps
        are in the cache).
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    args = build_parser().parse_args(argv)
    plan = _plan(args, argv)
    for note in plan.notes:
        print("note: " + note, file=sys.stderr)
    with FolderLock(plan.out, "--out",
                    output_claim("analysis.sweeps", argv, MANIFEST, args.overwrite)) as lock:
        if not args.cache:
            check_output_folder(plan.cache_dir, "--out")
        try:
            with one_line_warnings():
                warnings.simplefilter("always", CacheWarning)  # one line per file, every time
                result = run_sweeps(plan.specs, plan.contenders, cache_dir=plan.cache_dir,
                                    use_cache=not args.no_cache, workers=args.workers,
                                    scheduler=args.scheduler, progress=not args.quiet,
                                    point5=plan.settings.point5, settings=plan.settings,
                                    notes=plan.notes, scheduler_timeout=plan.timeout,
                                    compile=kernel_compile_options(args))
                try:
                    paths = write_outputs(result, plan.out, f"{PROG} " + shlex.join(argv))
                except OSError as exc:
                    raise ValueError(f"cannot write the results into --out {plan.out}: "
                                     f"{exc.strerror or exc} (the sweeps are in the cache "
                                     f"{plan.cache_dir}: rerun to write them)") from None
        except KeyboardInterrupt as exc:  # SIGTERM arrives as model.workbench.cli.Terminated (run_main)
            name, code = ("SIGTERM", 143) if isinstance(exc, Terminated) else ("SIGINT", 130)
            lock.keep_previous()  # nothing of this run's result was written
            print(f"interrupted ({name}): the sweeps finished so far are kept in the cache "
                  f"{plan.cache_dir}; run the same command again to resume", file=sys.stderr)
            return code
    if not args.quiet:
        print(format_summary(result))
    n_cached = sum(k.cached for d in result.costs.values() for k in d.values())
    n_all = sum(len(d) for d in result.costs.values())
    print(f"wall time {result.wall_time:.1f} s ({n_cached} of {n_all} sweep runs from the "
          f"cache); wrote {paths['json']}, {paths['csv'].name}, {paths['pdf'].name}, "
          f"{MANIFEST}")
    return 0
