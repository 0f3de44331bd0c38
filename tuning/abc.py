"""The main job: ``python -m tuning.abc`` tunes the ABCF controllers on the training road.

Defaults reproduce the paper's training (Table 2, SPEC section 6): colony 40
(20 food sources), 30 cycles, lock-step colonies, 1 220 closed-loop
simulations of the 1 cm square road at 0.3334 Hz. Writes, under ``--out``:
``abc_result.json``, ``centres.csv`` and ``abc_result.mat``,
``abc_report.pdf`` and ``checkpoint.json`` (rewritten after every cycle;
``--resume`` continues from it).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Sequence

import numpy as np

from fuzzy import FuzzySettings
from model.cli import add_parameter_arguments, parameters_from_args, run_main
from model.files import package_versions, write_csv, write_json, write_mat

from fuzzy.abcf import CONTROLLED_POINTS, TABLE3, ClosedLoopSettings
from model.roads import training_road

from .closed_loop import TrainingLoop
from .tune import MODES, TuningSettings, evaluate_centres, tune

__all__ = ["main", "build_parser", "settings_from_args"]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m tuning.abc``."""
    p = argparse.ArgumentParser(
        prog="python -m tuning.abc",
        description="Tune the output centres of the five fuzzy controllers (4 corners + seat) "
                    "by the Artificial Bee Colony algorithm on the paper's training road.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    g = p.add_argument_group("ABC (Table 2)")
    g.add_argument("--colony", type=int, default=None,
                   help="colony size = employed + onlookers (default 40); sets --food-sources "
                        "to colony/2")
    g.add_argument("--food-sources", type=int, default=None, help="food sources FS (default 20)")
    g.add_argument("--cycles", type=int, default=30, help="maximum cycle number MCN")
    g.add_argument("--limit", type=float, default=None,
                   help="abandonment limit (default onlookers x D, eq. 18)")
    g.add_argument("--seed", type=int, default=0, help="random seed")
    g.add_argument("--mode", choices=MODES, default="lockstep",
                   help="how five controllers are tuned (see docs/abc.md)")
    g.add_argument("--update", choices=("batch", "sequential"), default="batch",
                   help="phase candidates evaluated together on all workers, or one by one "
                        "(the original ABC)")
    g.add_argument("--onlooker", choices=("roulette", "karaboga"), default="roulette",
                   help="onlooker probabilities: eq. 16 or the reference code's 0.9 fit/max + 0.1")
    g.add_argument("--bounds", type=float, nargs=2, metavar=("LO", "HI"), default=(-500, 500),
                   help="bounds of every output centre [N]")
    g.add_argument("--fix-c4", action="store_true", help="keep the ZE centre c4 at 0")
    g.add_argument("--symmetric", action="store_true",
                   help="left and right controllers share centres (1 = 2, 3 = 4): three colonies; "
                        "not in the paper, removes the left/right asymmetry that rolls the body")
    g.add_argument("--objective", choices=("normalised", "raw"), default="normalised",
                   help="ISE divided by the passive vehicle's (SPEC 6) or raw ISE (eq. 14)")
    f = p.add_argument_group("fuzzy controllers and actuator")
    f.add_argument("--defuzz", choices=("cog", "mom"), default="cog",
                   help="centre of gravity (eq. 11) or mean of maximum (eq. 12)")
    f.add_argument("--and", dest="and_op", choices=("min", "prod"), default="prod",
                   help="premise AND operator")
    f.add_argument("--implication", choices=("min", "prod"), default="prod",
                   help="implication operator")
    f.add_argument("--gain-e", type=float, default=50.0, help="error gain g_e [1/m]")
    f.add_argument("--gain-de", type=float, default=5.0, help="error-rate gain g_de [s/m]")
    f.add_argument("--actuator", choices=("force", "valve"), default="force",
                   help="controller output is a desired force (force-tracking law) or, times "
                        "--valve-gain, a valve opening")
    f.add_argument("--valve-gain", type=float, default=1e-5,
                   help="valve opening per unit of output with --actuator valve [m/N]")
    r = p.add_argument_group("training run")
    r.add_argument("--horizon", type=float, default=None,
                   help="training horizon [s] (default three periods of the square road, 9.0 s)")
    r.add_argument("--workers", type=int, default=2, help="threads for batches of simulations")
    add_parameter_arguments(p)
    p.add_argument("--out", default="reports/abc", help="output folder")
    p.add_argument("--resume", action="store_true",
                   help="continue the run whose checkpoint.json is in --out")
    p.add_argument("--no-pdf", action="store_true", help="skip the PDF report")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p


def settings_from_args(args: argparse.Namespace) -> TuningSettings:
    """TuningSettings from parsed arguments (validated)."""
    n_food = 20
    if args.colony is not None:
        if args.colony < 4 or args.colony % 2:
            raise ValueError(f"--colony must be an even number >= 4, got {args.colony}")
        n_food = args.colony // 2
        if args.food_sources is not None and args.food_sources != n_food:
            raise ValueError(f"--colony {args.colony} means {n_food} food sources, "
                             f"but --food-sources {args.food_sources} was given")
    elif args.food_sources is not None:
        n_food = args.food_sources
    if n_food < 2:
        raise ValueError(f"--food-sources must be at least 2, got {n_food}")
    if args.cycles < 0:
        raise ValueError(f"--cycles must be >= 0, got {args.cycles}")
    if args.limit is not None and not args.limit > 0:
        raise ValueError(f"--limit must be positive, got {args.limit}")
    if args.workers < 1:
        raise ValueError(f"--workers must be >= 1, got {args.workers}")
    periods = 3.0
    if args.horizon is not None:
        if not (np.isfinite(args.horizon) and args.horizon > 0):
            raise ValueError(f"--horizon must be positive, got {args.horizon}")
        periods = args.horizon * 0.3334
    cl = ClosedLoopSettings(
        fuzzy=FuzzySettings(and_op=args.and_op, implication=args.implication, defuzz=args.defuzz),
        actuator=args.actuator, gain_e=args.gain_e, gain_de=args.gain_de,
        valve_gain=args.valve_gain)
    return TuningSettings(mode=args.mode, n_food=n_food, cycles=args.cycles, limit=args.limit,
                          seed=args.seed, onlooker=args.onlooker, update=args.update,
                          bounds=tuple(args.bounds), fix_c4=args.fix_c4, objective=args.objective,
                          periods=periods, symmetric=args.symmetric, closed_loop=cl)


def _progress_bar(total: int, quiet: bool):
    if quiet:
        return None, None
    from tqdm import tqdm
    bar = tqdm(total=total, desc="ABC cycles", unit="cycle", file=sys.stderr,
               dynamic_ncols=True)

    def update(state, best):
        if state.cycle > bar.n:
            bar.update(state.cycle - bar.n)
        bar.set_postfix_str("best ISE/passive " + " ".join(f"{b:.3f}" for b in best))
    return bar, update


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    args = build_parser().parse_args(argv)
    t0 = time.perf_counter()
    settings = settings_from_args(args)
    params = parameters_from_args(args)
    out = Path(args.out)
    loop = TrainingLoop(settings.closed_loop, training_road(settings.periods), params,
                        workers=args.workers)
    t_build = time.perf_counter() - t0
    bar, progress = _progress_bar(settings.cycles, args.quiet)
    try:
        result = tune(settings, params, workers=args.workers, checkpoint=out / "checkpoint.json",
                      resume=args.resume, progress=progress, loop=loop)
    finally:
        if bar is not None:
            bar.close()
    t_tune = time.perf_counter() - t0

    tuned = evaluate_centres(loop, result.centres)
    paper = evaluate_centres(loop, TABLE3)
    passive = loop.passive_response()
    summary = {
        "command": "python -m tuning.abc " + " ".join(argv if argv is not None else sys.argv[1:]),
        "centres": {f"controller_{i + 1}": {f"c{k + 1}": float(result.centres[i, k])
                                            for k in range(7)} for i in range(5)},
        "centres_table3_layout": result.centres.T.tolist(),
        "history_best_cost": result.history.tolist(),
        "objective": settings.objective,
        "passive_ise": dict(zip(CONTROLLED_POINTS, result.passive_ise.tolist())),
        "tuned_ise": dict(zip(CONTROLLED_POINTS, result.ise.tolist())),
        "improvement_over_passive": tuned,
        "paper_table3_in_this_loop": paper,
        "stats": result.stats,
        "message": result.message,
        "settings": settings.to_dict(),
        "parameters": params.to_flat(),
        "seed": settings.seed,
        "versions": package_versions(),
        "wall_time_s": {"build": t_build, "tuning_total": t_tune},
    }
    cols = {"centre": np.arange(1, 8)}
    cols.update({f"controller_{i + 1}": result.centres[i] for i in range(5)})
    write_csv(out / "centres.csv", cols)
    write_mat(out / "abc_result.mat", {"centres": result.centres.T,
                                       "history": result.history,
                                       "passive_ise": result.passive_ise, "tuned_ise": result.ise})

    text = _summary_text(result, tuned, paper)
    if not args.no_pdf:
        from .report import write_report
        first = loop.simulate(result.best_per_cycle[min(1, len(result.best_per_cycle) - 1)])
        last = loop.simulate(result.centres)
        write_report(out / "abc_report.pdf", text, result.history,
                     "ISE / passive ISE" if settings.objective == "normalised" else "ISE [m^2 s]",
                     first, last, {"passive": passive, "ABCF (tuned)": last,
                                   "ABCF (paper's Table 3)": loop.simulate(TABLE3)},
                     centres=result.centres, settings=settings.closed_loop)
    summary["wall_time_s"]["total"] = time.perf_counter() - t0
    write_json(out / "abc_result.json", summary)
    print(text)
    print(f"\nwall time {summary['wall_time_s']['total']:.1f} s (compile/build {t_build:.1f} s); "
          f"wrote {out}/abc_result.json, centres.csv, abc_result.mat"
          + ("" if args.no_pdf else ", abc_report.pdf"))
    return 0


def _summary_text(result, tuned, paper) -> str:
    from .report import format_centres_table
    s = result.stats
    lines = ["Optimal output centres [N] (Table 3 layout; '(paper)' = the paper's Table 3)",
             format_centres_table(result.centres, TABLE3), "",
             "Improvement over passive on the training road, five bests together:",
             f"{'output':8s} {'ISE red.':>9s} {'peak red.':>10s} {'Table 3 ISE':>12s} "
             f"{'Table 3 peak':>13s} {'rest offset':>12s}"]
    for n in CONTROLLED_POINTS + ("z_c", "pitch", "roll"):
        t, p = tuned["outputs"][n], paper["outputs"][n]
        rest = tuned["rest_offset"].get(n)
        lines.append(f"{n:8s} {100 * t['ise_reduction']:8.1f}% {100 * t['peak_reduction']:9.1f}% "
                     f"{100 * p['ise_reduction']:11.1f}% {100 * p['peak_reduction']:12.1f}% "
                     + (f"{rest * 1e3:9.3f} mm" if rest is not None else ""))
    lines += ["", f"closed-loop simulations {s['closed_loop_simulations']}, ABC evaluations "
              f"{s['abc_evaluations']}, rejected {s['rejected']} (diverged {s['diverged']}, "
              f"|P_L| > P_s {s['overpressure']}), scouts per colony {s['scouts']}",
              f"final run: max |P_L|/P_s {s['final_pressure_ratio']:.3f}, steps with valve "
              f"saturated {s['final_saturated_steps']}, with sqrt floored "
              f"{s['final_clamped_steps']}", result.message]
    if s["rejected"] == s["closed_loop_simulations"]:
        lines.append("WARNING: every candidate was rejected (diverged or |P_L| > P_s): the "
                     "centres above are not a tuning result.")
    for label, ev in (("tuned", tuned), ("Table 3", paper)):
        if ev["flags"]["overpressure"] > 0:
            lines.append(f"WARNING: the {label} run has |P_L| > P_s during "
                         f"{100 * ev['flags']['overpressure']:.1f} % of the time: not physical.")
    return "\n".join(lines)


if __name__ == "__main__":
    raise SystemExit(run_main(main))
