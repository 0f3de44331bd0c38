"""The main job: ``python -m tuning.abc`` tunes the ABCF controllers on the training road.

Defaults reproduce the paper's training (Table 2, docs/tuning.md): colony 40
(20 food sources), 30 cycles, lock-step colonies, 1 220 closed-loop
simulations of the 1 cm square road at 0.3334 Hz. Writes, under ``--out``:
``abc_result.json``, ``centres.csv`` and ``abc_result.mat``
(:mod:`tuning.results`), ``abc_report.pdf`` (:mod:`tuning.report`) and
``checkpoint.json`` (rewritten after every cycle; ``--resume`` continues from
it). This module only parses the arguments; the job is
:func:`tuning.job.run_job`.

Reliability (docs/tuning.md, "Reliability"): ``--out`` is checked and locked
for the whole run (a second run into it is refused); the checkpoint is
fingerprinted, sealed and validated (:mod:`tuning.checkpoint`); the result
files are one set with a manifest written last (:mod:`tuning.results`); a
run of another setting never overwrites the folder's ``checkpoint.json``
before its own set is complete; Ctrl-C or SIGTERM leaves a checkpoint and
prints ``interrupted at cycle N; continue with --resume`` (exit 130 / 143);
a run in which a colony found no finite cost writes a result saying so and
exits with :data:`EXIT_NO_FINITE_COST`.
"""

from __future__ import annotations

from model.workbench.signals import hold_signals

if __name__ == "__main__":  # SIGINT / SIGTERM held, never lost, while the imports below load
    hold_signals()

import argparse
import math
import sys
import time
from pathlib import Path
from typing import Sequence

from model.controllers.abcf import ClosedLoopSettings
from fuzzy.settings import AND_OPS, DEFUZZIFIERS, IMPLICATIONS, FuzzySettings
from model.workbench import cli as _cli
from model.workbench.cli import (add_output_argument, add_overwrite_argument, add_quiet_argument,
                                 flags_in_errors, output_claim, run_main)
from model.options import add_parameter_arguments, add_workers_argument, parameters_from_args
from model.compute.kernel_option import add_kernel_argument, kernel_compile_options
from model.dynamics import ACTUATORS
from model.parameters import UNCERTAINTY_RANGE
from model.roads.profiles import TRAINING_FREQUENCY, training_step
from model.workbench.progress import progress_bar
from model.workbench.validation import require_int, require_positive, require_range

from tuning.checkpoint import CHECKPOINT_NAME, CheckpointRefused
from tuning.costs import ROBUST_STATS, TRAINING_CASES, CostWeights, TrainingSet, cost_help
from tuning.job import check_training_memory, run_into_folder
from tuning.lqr_loop import LQRTuningSettings
from tuning.optimisers.colony import MIN_FOOD_SOURCES, ONLOOKER_SCHEMES, UPDATE_MODES, check_limit
from tuning.optimisers.lockstep import OPTIMISERS
from tuning.outcome import job_wall_time, summary_text
from tuning.results import MANIFEST_NAME, RESULT_NAME
from tuning.settings import (ACTIVE_SETS, CONTROLLERS, MAX_CYCLES, MAX_FOOD_SOURCES, MODES,
                             OBJECTIVES, STATUS_OK, STRUCTURES, TRAINING_MODES, TuningSettings)

__all__ = ["main", "build_parser", "settings_from_args", "EXIT_NO_FINITE_COST"]

EXIT_NO_FINITE_COST = 3
"""Exit code of a run in which a colony never received a finite cost (its result says so)."""
EXIT_INTERRUPTED, EXIT_TERMINATED = 130, 143
"""Exit codes after Ctrl-C (SIGINT) and SIGTERM, as :func:`model.workbench.cli.run_main`'s."""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m tuning.abc``.

    Defaults and choices come from :class:`tuning.settings.TuningSettings`,
    :class:`model.controllers.abcf.ClosedLoopSettings` and the modules' constants.

    Returns
    -------
    argparse.ArgumentParser
        The parser, with its defaults from the settings.
    """
    d, main_job, cl = TuningSettings(), TuningSettings.main_job(), ClosedLoopSettings()
    p = _cli.ArgumentParser(
        prog="python -m tuning.abc",
        description="Tune the output centres of the five fuzzy controllers (4 corners + seat) "
                    "by the Artificial Bee Colony algorithm on the paper's training road.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--controller", choices=CONTROLLERS, default=d.controller,
                   help="what ABC tunes: the ABCF output centres, or the weights of the LQR "
                        "(same ABC, budget and objective as --mode joint; docs/tuning.md)")
    p.add_argument("--force-bound", type=float, default=None, metavar="N",
                   help="--controller lqr: saturation of the commanded forces [N] (default: "
                        "the largest |--bounds|, 500 N, the ABCF's authority)")
    g = p.add_argument_group("ABC (Table 2)")
    g.add_argument("--colony", type=int, default=None,
                   help=f"colony size = employed + onlookers (default {2 * d.n_food}); sets "
                        "--food-sources to colony/2")
    g.add_argument("--food-sources", type=int, default=None,
                   help=f"food sources FS (default {d.n_food})")
    g.add_argument("--cycles", type=int, default=d.cycles, help="maximum cycle number MCN")
    g.add_argument("--limit", type=float, default=d.limit,
                   help="abandonment limit (default onlookers x D, eq. 18)")
    g.add_argument("--seed", type=int, default=d.seed, help="random seed")
    g.add_argument("--seeds", metavar="LIST", default=None,
                   help="run each of these seeds (0-4, 0,2,7, 0-2,5) into --out/seed_N/, "
                        "--workers at a time, and write seeds_summary.json (mean, std, min, "
                        "max) and seeds_report.pdf in --out (docs/tuning.md)")
    # --seeds on a Dask cluster (tuning.distributed)
    g.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="with --seeds: run each seed as one task on the Dask cluster of this "
                        "scheduler (tcp://HOST:8786) instead of local processes; needs "
                        "'dask[distributed]' (docs/tuning.md)")
    g.add_argument("--scheduler-timeout", type=_cli.positive_float, default=5.0, metavar="S",
                   help="seconds for the scheduler to answer and for a worker to join")
    g.add_argument("--mode", choices=MODES, default=d.mode,
                   help="how five controllers are tuned (see docs/abc.md); --controller lqr "
                        "is always joint (the default lockstep is read as joint)")
    g.add_argument("--update", choices=UPDATE_MODES, default=d.update,
                   help="phase candidates evaluated together on all workers, or one by one "
                        "(the original ABC)")
    g.add_argument("--onlooker", choices=ONLOOKER_SCHEMES, default=d.onlooker,
                   help="onlooker probabilities: eq. 16 or the reference code's 0.9 fit/max + 0.1")
    g.add_argument("--bounds", type=float, nargs=2, metavar=("LO", "HI"), default=d.bounds,
                   help="bounds of every output centre [N]")
    g.add_argument("--fix-c4", action="store_true", help="keep the ZE centre c4 at 0")
    g.add_argument("--symmetric", action=argparse.BooleanOptionalAction,
                   default=argparse.SUPPRESS,
                   help="left and right controllers share centres (1 = 2, 3 = 4): three "
                        "colonies (default on for ABCF: the paper's Table 3 is left/right "
                        "equal; docs/results.md)")
    g.add_argument("--structure", choices=STRUCTURES, default=argparse.SUPPRESS,
                   help=f"each controller's seven centres free, or antisymmetric (c7 = -c1, "
                        f"c6 = -c2, c5 = -c3, c4 = 0: three free centres, the structure of "
                        f"Table 3) (default {main_job.structure} for ABCF; docs/results.md)")
    g.add_argument("--monotone", action="store_true",
                   help="keep each controller's output centres ordered, c1 <= ... <= c7 "
                        "(candidates sorted before they are simulated), so the tuned sets read "
                        "as fuzzy rules in a set editor; off by default (docs/tuning.md)")
    g.add_argument("--literal", action="store_true",
                   help="the paper's setting taken literally: five independent controllers "
                        "with seven free centres each (= --structure free --no-symmetric)")
    g.add_argument("--objective", choices=OBJECTIVES, default=d.objective,
                   help="ISE divided by the passive vehicle's (docs/tuning.md) or raw ISE "
                        "(eq. 14)")
    g.add_argument("--optimiser", choices=OPTIMISERS, default=d.optimiser,
                   help="ABC, or pymoo's PSO, DE, CMA-ES or uniform random search at ABC's "
                        "budget (FS + 2 FS x MCN simulations), one population of FS per colony; "
                        "only ABC is resumable (docs/tuning.md, Other optimisers)")
    c = p.add_argument_group("cost and training set (docs/tuning.md, Composite costs)")
    c.add_argument("--cost", default=d.cost.text, metavar="TERM=W,...",
                   help="cost of a candidate: weighted sum of terms, each over the passive "
                        "vehicle's value in the same scenario (default the paper's ISE). "
                        "Terms: " + cost_help())
    c.add_argument("--roads", default=",".join(d.training.roads), metavar="LIST",
                   help="training roads, each candidate scored on all and the costs "
                        f"averaged: {', '.join(TRAINING_CASES)} (iso-c = iso_c; 'square' is "
                        "the paper's training road, the others the comparison cases)")
    c.add_argument("--robust", type=int, default=d.training.robust, metavar="N",
                   help="also score each candidate on N seeded draws of the spring, damper "
                        f"and actuator factors (uniform {UNCERTAINTY_RANGE[0]:g} to "
                        f"{UNCERTAINTY_RANGE[1]:g})")
    c.add_argument("--robust-stat", choices=ROBUST_STATS, default=d.training.robust_stat,
                   help="combine the nominal plant and the draws by their mean or the worst")
    c.add_argument("--robust-seed", type=int, default=d.training.robust_seed,
                   help="seed of the --robust draws")
    f = p.add_argument_group("fuzzy controllers and actuator")
    f.add_argument("--defuzz", choices=DEFUZZIFIERS, default=cl.fuzzy.defuzz,
                   help="centre of gravity (eq. 11) or mean of maximum (eq. 12)")
    f.add_argument("--and", dest="and_op", choices=AND_OPS, default=cl.fuzzy.and_op,
                   help="premise AND operator")
    f.add_argument("--implication", choices=IMPLICATIONS, default=cl.fuzzy.implication,
                   help="implication operator")
    f.add_argument("--gain-e", type=float, default=cl.gain_e, help="error gain g_e [1/m]")
    f.add_argument("--gain-de", type=float, default=cl.gain_de,
                   help="error-rate gain g_de [s/m]")
    f.add_argument("--actuator", choices=ACTUATORS, default=cl.actuator,
                   help="controller output is a desired force (force-tracking law) or, times "
                        "--valve-gain, a valve opening")
    f.add_argument("--valve-gain", type=float, default=cl.valve_gain,
                   help="valve opening per unit of output with --actuator valve [m/N]")
    r = p.add_argument_group("training run")
    r.add_argument("--training", choices=TRAINING_MODES, default="offline",  # tuning.online
                   help="offline: every candidate on a fresh run from rest; online: the "
                        "paper's eq. 19, one continuing simulation, each candidate scored on "
                        "the next period of the road (docs/tuning.md, online training)")
    r.add_argument("--active-set", choices=ACTIVE_SETS, default=d.active_set,
                   help="with --training online, the rules active at kT - T whose centres eq. "
                        "19 moves: period = those that fired at some sample of the previous "
                        "training period (T = the 3 s road period); sample = those that fired "
                        "at its last sample, one 1 ms step before the update (T = the sample "
                        "time, the paper's wording taken literally; docs/tuning.md)")
    r.add_argument("--horizon", type=float, default=None,
                   help=f"training horizon [s] (default {d.periods:g} periods of the square "
                        f"road, {d.periods / TRAINING_FREQUENCY:.1f} s)")
    add_workers_argument(r, help="threads for batches of simulations")
    add_kernel_argument(r, arithmetic=False)
    add_parameter_arguments(p)
    add_output_argument(p, "reports/abc")
    p.add_argument("--resume", action="store_true",
                   help=f"continue the run of these settings from its checkpoint in --out "
                        f"({CHECKPOINT_NAME}, or checkpoint-<run id>.json when the folder "
                        "holds another run's); any other setting is refused, naming it")
    add_overwrite_argument(p)
    p.add_argument("--no-pdf", action="store_true", help="skip the PDF report")
    add_quiet_argument(p)
    return p


def _structure(args: argparse.Namespace, controller: str) -> tuple[str, bool]:
    """``(structure, symmetric)`` from ``--structure``, ``--symmetric`` and ``--literal``:
    :meth:`TuningSettings.main_job`'s for ABCF, :meth:`TuningSettings.literal`'s with
    ``--literal`` or for the LQR (whose settings refuse the others)."""
    structure, symmetric = getattr(args, "structure", None), getattr(args, "symmetric", None)
    literal, main_job = TuningSettings.literal(), TuningSettings.main_job()
    if getattr(args, "literal", False):
        given = ([f"--structure {structure}"] if structure not in (None, literal.structure)
                 else []) + (["--symmetric"] if symmetric else [])
        if given:
            raise ValueError(f"--literal means --structure {literal.structure} --no-symmetric; "
                             f"drop {' and '.join(given)}")
        return literal.structure, literal.symmetric
    base = literal if controller == "lqr" else main_job
    return (structure or base.structure,
            base.symmetric if symmetric is None else bool(symmetric))


def settings_from_args(args: argparse.Namespace) -> TuningSettings:
    """TuningSettings from parsed arguments.

    A value that cannot be read is refused naming its option; the rules
    between settings are :class:`TuningSettings`'s, refused in its words.
    Without ``--structure``, ``--symmetric`` and ``--literal``: the settings of
    :meth:`TuningSettings.main_job` (ABCF) or :meth:`TuningSettings.literal` (LQR).

    Parameters
    ----------
    args : argparse.Namespace
        Arguments parsed by :func:`build_parser`.

    Returns
    -------
    TuningSettings
        The run's settings, checked.
    """
    d = TuningSettings()
    n_food = d.n_food
    if args.colony is not None:
        require_int("--colony", args.colony, 2 * MIN_FOOD_SOURCES, 2 * MAX_FOOD_SOURCES)
        if args.colony % 2:
            raise ValueError(f"--colony must be an even number >= {2 * MIN_FOOD_SOURCES}, "
                             f"got {args.colony}")
        n_food = args.colony // 2
        if args.food_sources is not None and args.food_sources != n_food:
            raise ValueError(f"--colony {args.colony} means {n_food} food sources, "
                             f"but --food-sources {args.food_sources} was given")
    elif args.food_sources is not None:
        n_food = require_int("--food-sources", args.food_sources, MIN_FOOD_SOURCES,
                             MAX_FOOD_SOURCES)
    require_int("--cycles", args.cycles, 0, MAX_CYCLES)
    require_int("--seed", args.seed, 0)
    if args.limit is not None:
        check_limit(args.limit, "--limit")
    require_int("--workers", args.workers, 1)
    lo, hi = require_range("--bounds", args.bounds, "N")
    if not math.isfinite(float(hi) - float(lo)):
        raise ValueError(f"--bounds too wide: {hi:g} - ({lo:g}) N overflows")
    periods = d.periods
    if args.horizon is not None:
        horizon = require_positive("--horizon", args.horizon, "s")
        step = training_step()
        if horizon < 2 * step:
            raise ValueError(f"--horizon must be at least two steps of the training road "
                             f"({2 * step:.4g} s), got {horizon:g} s")
        periods = horizon * TRAINING_FREQUENCY
    cl = ClosedLoopSettings(
        fuzzy=FuzzySettings(and_op=args.and_op, implication=args.implication, defuzz=args.defuzz),
        actuator=args.actuator, gain_e=args.gain_e, gain_de=args.gain_de,
        valve_gain=args.valve_gain)
    controller = getattr(args, "controller", "abcf")
    structure, symmetric = _structure(args, controller)
    # the LQR is tuned jointly: the default mode is read as joint for it
    mode = "joint" if controller == "lqr" and args.mode == d.mode else args.mode
    lqr = LQRTuningSettings()
    if args.force_bound is not None or controller == "lqr":
        bound = args.force_bound if args.force_bound is not None \
            else max(abs(float(lo)), abs(float(hi)))
        lqr = LQRTuningSettings(force_bound=require_positive("--force-bound", bound, "N"))
    cost, training = _cost_from_args(args)
    return TuningSettings(mode=mode, controller=controller, lqr=lqr, n_food=n_food, cycles=args.cycles, limit=args.limit,
                          seed=args.seed, onlooker=args.onlooker, update=args.update,
                          bounds=tuple(args.bounds), fix_c4=args.fix_c4, objective=args.objective,
                          periods=periods, symmetric=symmetric, closed_loop=cl,
                          structure=structure, optimiser=getattr(args, "optimiser", "abc"),
                          cost=cost, training=training,
                          active_set=getattr(args, "active_set", d.active_set),
                          monotone=getattr(args, "monotone", d.monotone))


def _cost_from_args(args: argparse.Namespace) -> tuple[CostWeights, TrainingSet]:
    """``--cost``, ``--roads``, ``--robust``, ``--robust-stat``, ``--robust-seed`` (errors name
    the option)."""
    d = TrainingSet()
    try:
        cost = CostWeights.parse(getattr(args, "cost", CostWeights().text))
    except ValueError as exc:
        raise ValueError(f"--cost: {exc}") from None
    try:
        training = TrainingSet.parse(getattr(args, "roads", ",".join(d.roads)),
                                     getattr(args, "robust", d.robust),
                                     getattr(args, "robust_stat", d.robust_stat),
                                     getattr(args, "robust_seed", d.robust_seed))
    except ValueError as exc:
        raise ValueError(f"--roads/--robust: {exc}") from None
    return cost, training


def _progress_bar(total: int, quiet: bool, settings: TuningSettings | None = None):
    if quiet:
        return None, None
    bar = progress_bar(total, "ABC cycles", "cycle")
    per = settings.training.size if settings is not None else 1
    what = "cost" if settings is not None and settings.composite else "ISE/passive"

    def update(state, best):
        if state.cycle > bar.n:
            bar.update(state.cycle - bar.n)
        sims = getattr(state, "nfev", None)
        done = f"{sims * per:,} sims, " if isinstance(sims, int) else ""
        bar.set_postfix_str(done + f"best {what} " + " ".join(f"{b:.3f}" for b in best))
    return bar, update


@flags_in_errors(build_parser)
def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code.

    Parameters
    ----------
    argv : sequence of str, optional
        The command-line arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code: 0, :data:`EXIT_NO_FINITE_COST` when a colony found no finite cost,
        :data:`EXIT_INTERRUPTED` or :data:`EXIT_TERMINATED` after Ctrl-C or SIGTERM.
    """
    args = build_parser().parse_args(argv)
    t0 = time.perf_counter()
    settings = settings_from_args(args)
    params = parameters_from_args(args)
    if not str(args.out).strip():
        raise ValueError("--out must name a folder, got an empty string")
    check_training_memory(settings.periods, "--horizon", TRAINING_FREQUENCY)
    out = Path(args.out)
    if args.scheduler is not None and args.seeds is None:
        raise ValueError("--scheduler runs --seeds on a Dask cluster: give --seeds too")
    if args.training == "online" and args.seeds is not None:
        raise ValueError("--training online: run one --seed at a time (a seeds run trains "
                         "offline), not --seeds")
    if args.seeds is not None:  # several seeds in parallel: tuning.seeds
        from tuning.seeds.cli import run_seeds_command
        return run_seeds_command(args, settings, params, argv)
    done = {"cycle": None}
    command = "python -m tuning.abc " + " ".join(argv if argv is not None else sys.argv[1:])
    bar = None
    # a resume is held to its checkpoint instead: other settings are refused, naming the first
    try:  # from the bar's first drawing on, an interrupt is reported where the run stands
        bar, progress = _progress_bar(settings.cycles, args.quiet, settings)

        def track(state, best):
            done["cycle"] = state.cycle
            if progress is not None:
                progress(state, best)

        job, files = run_into_folder(out, settings, params, command=command,
                                     claim=output_claim("tuning.abc", argv, MANIFEST_NAME,
                                                        args.overwrite or args.resume),
                                     workers=args.workers, resume=args.resume, progress=track,
                                     start=t0, pdf=not args.no_pdf, on_tuned=_bar_closer(bar),
                                     compile=kernel_compile_options(args),
                                     training=args.training)
    except CheckpointRefused as exc:
        raise ValueError(f"--resume refused: {exc.difference} ({exc.path}); rerun with the "
                         "same settings or without --resume") from None
    except KeyboardInterrupt as exc:
        terminated = getattr(_cli, "Terminated", None)
        if done["cycle"] is not None:
            where = f"at cycle {done['cycle']}; continue with --resume"
        elif args.resume:
            where = "before a new cycle was completed; continue with --resume"
        else:
            where = "before the first checkpoint; rerun"
        print(f"interrupted {where}", file=sys.stderr)
        return (EXIT_TERMINATED if terminated is not None and isinstance(exc, terminated)
                else EXIT_INTERRUPTED)
    finally:
        if bar is not None:
            bar.close()
    print(summary_text(job))
    if job.result.status != STATUS_OK:
        wrote = (f"wrote {out}/{RESULT_NAME} with \"status\": \"{job.result.status}\" and no "
                 "centres" if files else f"wrote nothing: the earlier result set in {out}, "
                 "with finite costs, is kept")
        print(f"error: no finite cost: every candidate of colony "
              f"{job.result.stats.get('colonies_without_finite_cost')} was rejected (diverged "
              f"or |P_L| > P_s); {wrote}", file=sys.stderr)
        return EXIT_NO_FINITE_COST
    wall = job_wall_time(job)
    print(f"\nwall time {wall['total']:.1f} s (compile/build {job.build_time:.1f} s); "
          f"wrote {out}/{', '.join(f.name for f in files)} and {MANIFEST_NAME}")
    return 0


def _bar_closer(bar):
    """A callable closing the progress bar (before the summary is printed)."""
    return None if bar is None else bar.close


if __name__ == "__main__":
    raise SystemExit(run_main(main))
