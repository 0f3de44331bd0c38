"""``python -m tuning.optimisers``: ABC against PSO, DE, CMA-ES and random search at equal budget.

Runs :func:`tuning.studies.optimisers.run_study` on the main job's settings
(Table 2 budget, antisymmetric left/right-equal centres; ``--literal`` for
five free controllers) for every seed and optimiser, and writes into
``--out`` one result set (:func:`model.workbench.outputs.write_file_set`):
``optimisers.json``, ``optimisers.csv``, ``convergence.png`` and
``optimisers_manifest.json`` (docs/tuning.md, "Other optimisers"). With
``--scheduler ADDRESS`` each (optimiser, seed) run is one task on a Dask
cluster, with the same files. This module only parses the arguments.
"""

from __future__ import annotations

import argparse
import sys
from typing import Sequence

from model.workbench.cli import (ArgumentParser, add_output_argument, add_quiet_argument, flags_in_errors,
                                 parse_seeds, run_main)
from model.options import add_workers_argument
from model.workbench.dask import add_scheduler_arguments
from model.compute.kernel_option import add_kernel_argument, kernel_compile_options
from model.workbench.outputs import FolderLock, check_output_folder, write_file_set
from model.workbench.progress import progress_bar
from model.workbench.signals import Terminated
from model.roads.profiles import TRAINING_FREQUENCY
from model.workbench.validation import require_int, require_positive

from tuning.optimisers.colony import MIN_FOOD_SOURCES
from tuning.optimisers.lockstep import OPTIMISERS
from tuning.settings import MAX_CYCLES, MAX_FOOD_SOURCES, TuningSettings
from tuning.studies.optimisers import (STUDY_MANIFEST, STUDY_MEMBERS, check_study, run_study,
                                       study_files)

__all__ = ["main", "build_parser", "settings_from_args", "QUICK"]

QUICK = {"seeds": "0-2", "n_food": 10, "cycles": 5}
"""``--quick``: three seeds and 10 + 2 x 10 x 5 = 110 simulations per run."""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m tuning.optimisers``.

    Returns
    -------
    argparse.ArgumentParser
        The parser, with its defaults from the settings.
    """
    d = TuningSettings.main_job()
    p = ArgumentParser(
        prog="python -m tuning.optimisers",
        description="Tune the ABCF centres with ABC, PSO, DE, CMA-ES and uniform random search "
                    "at the same budget of closed-loop simulations, over seeds; write the "
                    "convergence plot and table.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--seeds", default=None, metavar="LIST",
                   help="seeds (0-9, 0,2,7, 0-2,5) (default 0-9; --quick: 0-2)")
    p.add_argument("--quick", action="store_true",
                   help=f"seeds {QUICK['seeds']} and a budget of {QUICK['n_food']} food sources "
                        f"x {QUICK['cycles']} cycles")
    p.add_argument("--optimisers", default=",".join(OPTIMISERS), metavar="LIST",
                   help=f"comma-separated, of {', '.join(OPTIMISERS)}")
    p.add_argument("--food-sources", type=int, default=None,
                   help=f"FS: ABC's food sources and the other populations (default {d.n_food})")
    p.add_argument("--cycles", type=int, default=None,
                   help=f"MCN; budget FS + 2 FS x MCN simulations (default {d.cycles})")
    p.add_argument("--literal", action="store_true",
                   help="five independent controllers with seven free centres each (default: "
                        "the main job's antisymmetric, left/right-equal structure)")
    p.add_argument("--horizon", type=float, default=None,
                   help=f"training horizon [s] (default {d.periods / TRAINING_FREQUENCY:.1f})")
    add_workers_argument(p, help="threads for batches of simulations (local runs)")
    add_kernel_argument(p, arithmetic=False)
    add_scheduler_arguments(p, what="each (optimiser, seed) run")
    add_output_argument(p, "reports/optimisers")
    add_quiet_argument(p)
    return p


def settings_from_args(args: argparse.Namespace) -> tuple[TuningSettings, tuple[int, ...],
                                                         tuple[str, ...]]:
    """Settings, seeds and optimisers from parsed arguments (errors name the option): those of
    :meth:`TuningSettings.main_job` (:meth:`TuningSettings.literal` with ``--literal``) with
    the budget and horizon given.

    Parameters
    ----------
    args : argparse.Namespace
        Arguments parsed by :func:`build_parser`.

    Returns
    -------
    settings : TuningSettings
        The settings every run tunes.
    seeds : tuple of int
        The seeds, each run by every optimiser.
    optimisers : tuple of str
        The optimisers, in the order given (each once: one given twice is refused).
    """
    d = TuningSettings.main_job()
    seeds = parse_seeds(args.seeds if args.seeds is not None
                        else (QUICK["seeds"] if args.quick else "0-9"))
    names = tuple(n.strip() for n in str(args.optimisers).split(",") if n.strip())
    bad = [n for n in names if n not in OPTIMISERS]
    if bad or not names:
        raise ValueError(f"--optimisers {args.optimisers!r}: expected a comma-separated list "
                         f"of {', '.join(OPTIMISERS)}")
    n_food = args.food_sources if args.food_sources is not None \
        else (QUICK["n_food"] if args.quick else d.n_food)
    cycles = args.cycles if args.cycles is not None \
        else (QUICK["cycles"] if args.quick else d.cycles)
    require_int("--food-sources", n_food, MIN_FOOD_SOURCES, MAX_FOOD_SOURCES)
    require_int("--cycles", cycles, 0, MAX_CYCLES)
    require_int("--workers", args.workers, 1)
    periods = d.periods
    if args.horizon is not None:
        periods = require_positive("--horizon", args.horizon, "s") * TRAINING_FREQUENCY
    setting = TuningSettings.literal if args.literal else TuningSettings.main_job
    s = setting(n_food=n_food, cycles=cycles, periods=periods)
    check_study(names, seeds)
    return s, seeds, names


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
        The exit code: 0 on success, otherwise the code of the failure.
    """
    args = build_parser().parse_args(argv)
    settings, seeds, names = settings_from_args(args)
    out = check_output_folder(args.out, "--out")
    bar = None if args.quiet else progress_bar(len(seeds) * len(names), "runs", "run")
    with FolderLock(out):
        try:
            study = run_study(settings, seeds, names, workers=args.workers,
                              progress=None if bar is None else
                              (lambda n, s: (bar.set_postfix_str(f"{n} seed {s}"), bar.update())),
                              compile=kernel_compile_options(args), scheduler=args.scheduler,
                              scheduler_timeout=args.scheduler_timeout)
        except KeyboardInterrupt as exc:  # SIGTERM arrives as model.workbench.signals.Terminated
            name, code = ("SIGTERM", 143) if isinstance(exc, Terminated) else ("SIGINT", 130)
            if bar is not None:
                bar.close()
            print(f"interrupted ({name}): nothing was written (the runs keep no checkpoint); "
                  f"the result set in --out {out}, if any, is unchanged; rerun", file=sys.stderr)
            return code
        finally:
            if bar is not None:
                bar.close()
        files, summary = study_files(study)
        command = "python -m tuning.optimisers " + " ".join(
            argv if argv is not None else sys.argv[1:])
        write_file_set(out, files, STUDY_MANIFEST, info={"command": command},
                       members=STUDY_MEMBERS)
    print(f"budget {study.budget} simulations per run, seeds {','.join(map(str, seeds))}")
    print("seen: mean over colonies of each colony's best cost seen in the lock-step runs it "
          "took part in;")
    print("together: the colony bests simulated together in one run (the reported result); "
          "ratio = together / seen (means)")
    tt = summary["target_together"]
    print(f"sims to target, seen: the best-seen curve (after every simulation) down to "
          f"{summary['target']:.4f} (1.05 x {summary['target_reference']} final mean seen)")
    if tt is not None:
        print(f"sims to target, together: the bests of each iteration simulated together "
              f"(every 2 FS simulations) down to {tt:.4f} (1.05 x "
              f"{summary['target_reference']} final mean together)")
    print(f"{'optimiser':<9} {'seen mean':>10} {'std':>8} {'min':>8} {'max':>8} "
          f"{'together':>9} {'std':>8} {'ratio':>6} {'sims to target seen':>20} {'reached':>8} "
          f"{'sims to target together':>23} {'reached':>8}")
    for n, o in summary["optimisers"].items():
        fb, ft = o["final_best"], o["final_together"]
        hit = o["simulations_to_target_mean_curve"]
        hit_t = o["simulations_to_target_together_mean_curve"]
        print(f"{n:<9} {fb['mean']:>10.4f} {fb['std']:>8.4f} {fb['min']:>8.4f} {fb['max']:>8.4f} "
              f"{ft['mean']:>9.4f} {ft['std']:>8.4f} {o['together_over_best']:>6.2f} "
              f"{'-' if hit is None else hit:>20} "
              f"{o['seeds_reaching_target']:>4}/{len(o['seeds']):<3} "
              f"{'-' if hit_t is None else hit_t:>23} "
              f"{o['seeds_reaching_target_together']:>4}/{len(o['seeds'])}")
    print(f"wall time {study.wall_time:.1f} s; wrote {out}/{', '.join(files)} and {STUDY_MANIFEST}")
    return 0
