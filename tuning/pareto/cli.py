"""``python -m tuning.pareto``: the command line of :func:`tuning.pareto.run.run_pareto`.

Three forms::

    python -m tuning.pareto --controller abcf|lqr --objectives ise,seat_wk --budget N ...
    python -m tuning.pareto plot A/pareto.json B/pareto.json --out fronts.png
    python -m tuning.pareto pick A/pareto.json --index K | --min TERM --out DIR

The first searches a front and writes ``pareto.json``, ``pareto.csv``,
``pareto.png`` (with ``--overlay`` fronts) and ``pareto_checkpoint.json``
into ``--out``; ``--seeds LIST`` runs each seed into ``--out/seed_N`` (with
``--scheduler``, one Dask task per seed: :mod:`tuning.pareto.distributed`). The
second only redraws existing fronts; the third writes one point of a front as an
``abc_result.json`` for ``analysis.compare``. This module parses and calls; the work
is in :mod:`tuning.pareto`, :mod:`tuning.pareto.files`, :mod:`tuning.pareto.plot`.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Sequence

from model.workbench import cli as _cli
from model.workbench.cli import (ArgumentParser, add_output_argument, add_quiet_argument,
                                 flags_in_errors, parse_seeds)
from model.options import add_parameter_arguments, add_workers_argument, parameters_from_args
from model.compute.kernel_option import add_kernel_argument, kernel_compile_options
from model.workbench.outputs import FolderLock
from model.workbench.progress import progress_bar
from model.roads.profiles import TRAINING_FREQUENCY, training_step
from model.workbench.validation import require_positive

from tuning.checkpoint import CheckpointRefused
from tuning.costs import ROBUST_STATS, TERM_NAMES, TRAINING_CASES, TrainingSet, cost_help
from tuning.optimisers.lockstep import PENALTY
from tuning.pareto.run import (CHECKPOINT_NAME, DEFAULT_OBJECTIVES, ParetoProgress, ParetoResult,
                               ParetoSettings, default_tuning, has_checkpoint, run_pareto)
from tuning.pareto.files import JSON_NAME, load_pareto, write_pareto, write_pick
from tuning.pareto.plot import FIGURE_FORMATS, pareto_figure, write_figure
from tuning.settings import CONTROLLERS

__all__ = ["main", "build_parser", "build_plot_parser", "settings_from_args", "summary_text"]

OUT_PATTERN = "reports/pareto_<controller>"
"""Default ``--out`` (``<controller>`` is replaced by abcf or lqr)."""
EXIT_INTERRUPTED, EXIT_TERMINATED = _cli.EXIT_INTERRUPTED, _cli.EXIT_TERMINATED


def _objective_help() -> str:
    return "terms (each the mean over the five controllers, over the passive vehicle's " \
           "value in the same scenario): " + cost_help()


def build_parser() -> argparse.ArgumentParser:
    """The parser of ``python -m tuning.pareto`` (defaults from :class:`ParetoSettings`).

    Returns
    -------
    argparse.ArgumentParser
        The parser.
    """
    d, t = ParetoSettings(), TrainingSet()
    p = ArgumentParser(
        prog="python -m tuning.pareto",
        description="Pareto front of the ABCF or the LQR by NSGA-II (pymoo) over the decision "
                    "variables of tuning.abc. 'python -m tuning.pareto plot FILES --out X.png' "
                    "redraws existing fronts; 'python -m tuning.pareto pick FILE --index K "
                    "--out DIR' writes one point as an abc_result.json for analysis.compare.",
        epilog="Objectives: " + _objective_help(),
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--controller", choices=CONTROLLERS, default=d.controller,
                   help="ABCF output centres (the main job's antisymmetric, left/right "
                        "symmetric structure: 9 variables) or the LQR's log10 Bryson values")
    p.add_argument("--objectives", default=",".join(DEFAULT_OBJECTIVES),
                   help=f"two or more of {', '.join(TERM_NAMES)} (see below)")
    p.add_argument("--budget", type=_cli.positive_int, default=d.budget,
                   help="simulations to spend (a multiple of roads x plants; each candidate "
                        "costs that many)")
    p.add_argument("--pop-size", type=_cli.positive_int, default=d.pop_size,
                   help="NSGA-II population and offspring per generation")
    p.add_argument("--seed", type=_cli.non_negative_int, default=d.seed, help="random seed")
    p.add_argument("--seeds", metavar="LIST", default=None,
                   help="run each of these seeds (0-4, 0,2,7) into --out/seed_N")
    p.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="with --seeds: each seed one task of this Dask scheduler")
    p.add_argument("--scheduler-timeout", type=_cli.positive_float, default=5.0, metavar="S",
                   help="seconds for the scheduler to answer and a worker to join")
    r = p.add_argument_group("training set")
    r.add_argument("--roads", default=",".join(t.roads),
                   help=f"roads each candidate is scored on, of {', '.join(TRAINING_CASES)} "
                        "(objectives averaged)")
    r.add_argument("--robust", type=_cli.non_negative_int, default=t.robust,
                   help="also score on N seeded draws of the spring, damper, actuator factors")
    r.add_argument("--robust-stat", choices=ROBUST_STATS, default=t.robust_stat,
                   help="how the nominal plant and the draws combine")
    r.add_argument("--robust-seed", type=_cli.non_negative_int, default=t.robust_seed,
                   help="seed of the robust draws")
    r.add_argument("--horizon", type=float, default=None,
                   help="length of the square training road [s] (default 3 periods, 9.0 s)")
    r.add_argument("--force-bound", type=float, default=None, metavar="N",
                   help="--controller lqr: saturation of the commanded forces [N] (500)")
    add_workers_argument(r, help="threads for the simulations of a generation")
    add_kernel_argument(r, arithmetic=False)
    add_parameter_arguments(p)
    add_output_argument(p, OUT_PATTERN)
    p.add_argument("--resume", action="store_true",
                   help=f"continue from --out/{CHECKPOINT_NAME} (other settings are refused)")
    p.add_argument("--overlay", action="append", default=[], metavar="PARETO_JSON",
                   help="another front to draw on pareto.png (repeatable)")
    p.add_argument("--plot-format", choices=FIGURE_FORMATS, default=FIGURE_FORMATS[0],
                   help="file type of the plot")
    p.add_argument("--log", action="store_true", help="logarithmic axes on the plot")
    add_quiet_argument(p)
    return p


def build_plot_parser() -> argparse.ArgumentParser:
    """The parser of ``python -m tuning.pareto plot``.

    Returns
    -------
    argparse.ArgumentParser
        The parser.
    """
    p = ArgumentParser(prog="python -m tuning.pareto plot",
                       description="Overlay the fronts of existing pareto.json files.")
    p.add_argument("files", nargs="+", metavar="PARETO_JSON",
                   help="pareto.json files (or their folders)")
    p.add_argument("--out", required=True, help="plot file (.png or .pdf)")
    p.add_argument("--objectives", default=None,
                   help="the two terms on the axes (default the first file's first two)")
    p.add_argument("--labels", default=None,
                   help="legend entries, comma-separated, one per file")
    p.add_argument("--log", action="store_true", help="logarithmic axes")
    return p


def build_pick_parser() -> argparse.ArgumentParser:
    """The parser of ``python -m tuning.pareto pick``.

    Returns
    -------
    argparse.ArgumentParser
        The parser.
    """
    p = ArgumentParser(prog="python -m tuning.pareto pick",
                       description="Write one point of a front as an abc_result.json that "
                                   "analysis.compare takes (--abc/--abc-also for ABCF, --lqr "
                                   "for the LQR).")
    p.add_argument("file", metavar="PARETO_JSON", help="pareto.json (or its folder)")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--index", type=int, help="the point's row in the front (pareto.csv), from 0")
    g.add_argument("--min", dest="minimum", choices=TERM_NAMES,
                   help="the point with the smallest value of this term")
    p.add_argument("--out", required=True, help="folder of the result set")
    return p


@flags_in_errors(build_pick_parser)
def pick_main(argv: Sequence[str]) -> int:
    """``python -m tuning.pareto pick``.

    Parameters
    ----------
    argv : sequence of str
        The arguments after the sub-command.

    Returns
    -------
    int
        The exit code, 0.
    """
    args = build_pick_parser().parse_args(argv)
    with FolderLock(args.out, "--out"):
        index, files = write_pick(args.file, args.out, args.index, args.minimum,
                                  "python -m tuning.pareto pick " + " ".join(argv))
    print(f"point {index} of {args.file}: wrote {', '.join(str(f) for f in files)}")
    return 0


def _training(args: argparse.Namespace) -> TrainingSet:
    return TrainingSet.parse(args.roads, args.robust, args.robust_stat, args.robust_seed)


def settings_from_args(args: argparse.Namespace, seed: int | None = None) -> ParetoSettings:
    """ParetoSettings from parsed arguments (errors name the option).

    Parameters
    ----------
    args : argparse.Namespace
        Arguments parsed by :func:`build_parser`.
    seed : int, optional
        The seed instead of ``--seed`` (one run of ``--seeds``).

    Returns
    -------
    ParetoSettings
        The settings, checked.
    """
    periods = default_tuning(args.controller).periods
    if args.horizon is not None:
        horizon = require_positive("--horizon", args.horizon, "s")
        if horizon < 2 * training_step():
            raise ValueError(f"--horizon must be at least two steps of the training road "
                             f"({2 * training_step():.4g} s), got {horizon:g} s")
        periods = horizon * TRAINING_FREQUENCY
    bound = None if args.force_bound is None else require_positive("--force-bound",
                                                                    args.force_bound, "N")
    tuning = default_tuning(args.controller, periods, bound)
    objectives = tuple(o.strip() for o in str(args.objectives).split(","))
    return ParetoSettings(controller=args.controller, objectives=objectives,
                          budget=args.budget, pop_size=args.pop_size,
                          seed=args.seed if seed is None else seed,
                          training=_training(args), tuning=tuning)


def summary_text(result: ParetoResult) -> str:
    """A few lines: counts, the front's extent, the paper's point.

    Parameters
    ----------
    result : ParetoResult
        A finished front.

    Returns
    -------
    str
        The summary, one line per objective after the counts.
    """
    s, c = result.settings, result.counts
    F = result.front_objectives
    lines = [f"{s.controller.upper()} Pareto front, seed {s.seed}: {len(F)} non-dominated "
             f"points of {c['candidates']} candidates ({c['generations']} generations, "
             f"{c['simulations']} simulations budgeted, {c['simulations_run']} run; "
             f"{c['rejected']} rejected, told {PENALTY:g})"]
    for j, n in enumerate(s.objectives):
        if len(F):
            lines.append(f"  {n:8s} / passive: {F[:, j].min():.4f} .. {F[:, j].max():.4f}")
    if result.paper is not None:
        lines.append("  paper's Table 3: " + ", ".join(
            f"{n} {result.paper[TERM_NAMES.index(n)]:.4f}" for n in s.objectives))
    lines.append(f"  wall time {result.wall_time:.1f} s")
    return "\n".join(lines)


def run_one(args: argparse.Namespace, settings: ParetoSettings, out: Path,
            command: str, resume: bool | None = None) -> tuple[ParetoResult | None, int]:
    """Run one front into ``out`` with a progress bar; (result, exit code).

    Parameters
    ----------
    args : argparse.Namespace
        Arguments parsed by :func:`build_parser`.
    settings : ParetoSettings
        The front's settings.
    out : Path
        The output folder (locked while the front runs).
    command : str
        The command line, recorded in ``pareto.json``.
    resume : bool, optional
        Continue from the checkpoint in ``out`` (default ``args.resume``).

    Returns
    -------
    result : ParetoResult or None
        The front; None when interrupted.
    code : int
        The exit code: 0, or that of Ctrl-C or SIGTERM.
    """
    params = parameters_from_args(args)
    resume = args.resume if resume is None else resume
    bar = None if args.quiet else progress_bar(settings.budget, f"NSGA-II seed {settings.seed}",
                                               "sim")
    done = {"generation": None}

    def progress(p: ParetoProgress) -> None:
        done["generation"] = p.generation
        if bar is not None:
            bar.update(p.simulations - bar.n)
            bar.set_postfix_str(f"gen {p.generation} front {p.front_size} "
                                f"rejected {p.rejected}" + (" (replay)" if p.replaying else ""))

    try:
        with FolderLock(out, "--out"):  # a second run into the same folder is refused
            result = run_pareto(settings, params, out=out, workers=args.workers,
                                compile=kernel_compile_options(args), resume=resume,
                                callback=progress)
            files = write_pareto(out, result, command)
    except CheckpointRefused as exc:
        raise ValueError(f"--resume refused: {exc.difference} ({exc.path}); rerun with the "
                         "same settings or without --resume") from None
    except KeyboardInterrupt as exc:
        if bar is not None:
            bar.close()
        where = (f"at generation {done['generation']}; continue with --resume"
                 if done["generation"] is not None else "before the first checkpoint; rerun")
        print(f"interrupted {where}", file=sys.stderr)
        return None, (EXIT_TERMINATED if isinstance(exc, _cli.Terminated) else EXIT_INTERRUPTED)
    if bar is not None:
        bar.close()
    fronts = [load_pareto(files[0])] + [load_pareto(o) for o in args.overlay]
    files.append(write_figure(pareto_figure(fronts, log=args.log),
                              out / f"pareto.{args.plot_format}"))
    print(summary_text(result))
    print(f"wrote {', '.join(str(f) for f in files)}")
    return result, 0


@flags_in_errors(build_plot_parser)
def plot_main(argv: Sequence[str]) -> int:
    """``python -m tuning.pareto plot``.

    Parameters
    ----------
    argv : sequence of str
        The arguments after the sub-command.

    Returns
    -------
    int
        The exit code, 0.
    """
    args = build_plot_parser().parse_args(argv)
    if not str(args.out).strip():
        raise ValueError("--out must not be empty: give a .png or .pdf file")
    fronts = [load_pareto(f) for f in args.files]
    objectives = None if args.objectives is None else \
        [o.strip() for o in args.objectives.split(",")]
    labels = None if args.labels is None else [s.strip() for s in args.labels.split(",")]
    path = write_figure(pareto_figure(fronts, objectives, labels, args.log), args.out)
    print(f"wrote {path}")
    return 0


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
        The exit code: 0, or that of an interruption.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] == "plot":
        return plot_main(argv[1:])
    if argv and argv[0] == "pick":
        return pick_main(argv[1:])
    args = build_parser().parse_args(argv)
    out = Path(str(args.out).replace("<controller>", args.controller))
    if not str(args.out).strip():
        raise ValueError("--out must name a folder, got an empty string")
    if args.scheduler is not None and args.seeds is None:
        raise ValueError("--scheduler runs --seeds on a Dask cluster: give --seeds too")
    for o in args.overlay:
        load_pareto(o)  # a bad overlay is refused before the run, not after it
    command = "python -m tuning.pareto " + " ".join(argv)
    if args.seeds is None:
        return run_one(args, settings_from_args(args), out, command)[1]
    if args.seed != ParetoSettings().seed:
        raise ValueError("give --seed or --seeds, not both")
    seeds = parse_seeds(args.seeds)
    all_settings = [settings_from_args(args, s) for s in seeds]
    if args.scheduler is not None:
        from tuning.pareto.distributed import run_seeds_distributed
        bar = None if args.quiet else progress_bar(len(seeds), "seeds on the Dask cluster",
                                                   "seed")
        try:
            run_seeds_distributed(args.scheduler, all_settings, out, parameters_from_args(args),
                                  resume=args.resume, compile=kernel_compile_options(args),
                                  command=command, timeout=args.scheduler_timeout,
                                  on_seed=lambda r: bar.update(1) if bar is not None else None)
        finally:
            if bar is not None:
                bar.close()
        for s in seeds:
            folder = out / f"seed_{s}"
            write_figure(pareto_figure([load_pareto(folder)] + [load_pareto(o) for o in
                                                               args.overlay], log=args.log),
                         folder / f"pareto.{args.plot_format}")
    else:
        for s in all_settings:  # on --resume, a seed without a checkpoint starts afresh
            folder = out / f"seed_{s.seed}"
            _, code = run_one(args, s, folder, command, args.resume and has_checkpoint(folder))
            if code:
                return code
    fronts = [load_pareto(out / f"seed_{s}" / JSON_NAME) for s in seeds]
    path = write_figure(pareto_figure(fronts, log=args.log),
                        out / f"pareto_seeds.{args.plot_format}")
    print(f"wrote {path}")
    return 0
