"""The experiments whose numbers README.md and ``docs/`` quote: what each runs, and its key.

An :class:`Experiment` is a list of the workbench's own commands (``python -m
tuning.abc ...``, ``python -m analysis.compare ...``), the experiments whose
output folders they read, and the summariser (:mod:`analysis.published.summaries`)
that turns their output files into a small JSON summary. The commands are the
ones a reader would type; the published numbers are read from what they write.

Each experiment has a full form (five seeds, the paper's budget) and a quick
form (``--quick``: one seed, three ABC cycles) that runs the same commands at a
fraction of the cost, to show the whole chain works; only the full form is
published.

The key of an experiment (:func:`experiment_key`) hashes its expanded
commands, the keys of the experiments it reads, the package versions and the
source that shapes the numbers (:func:`code_fingerprint`); a cached output
folder with the same key is read back, never rerun.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Sequence

from model.workbench.files import package_versions
from model.workbench.fingerprint import source_fingerprint

__all__ = ["Experiment", "EXPERIMENTS", "SEEDS", "QUICK_SEEDS", "QUICK_CYCLES", "QUICK_WORDS",
           "MIXED_ROADS", "LINEAR_PLANTS", "MIXED_COST", "COMFORT_COST", "READINGS",
           "CENTRE_BOUNDS", "MIXED_FRONT_BUDGET", "LONG_FRONT_BUDGET", "THREE_OBJECTIVES",
           "REST_START_DURATION", "code_fingerprint",
           "expand", "experiment_key", "find_experiment", "in_order", "ROOT",
           "FINGERPRINT_FOLDERS", "FINGERPRINT_FILES", "BENCHMARKS"]

ROOT = Path(__file__).resolve().parents[2]
"""The repository root: the commands run here."""

SEEDS = "0-4"
"""The seeds of every published multi-seed experiment."""

QUICK_SEEDS = "0"
"""The seeds of ``--quick``."""

QUICK_CYCLES = 3
"""ABC cycles of ``--quick`` (the paper's Table 2 has 30)."""

MIXED_ROADS = "square,iso-c,bump"
"""The mixed training set on which both controllers are tuned alike."""

MIXED_COST = "ise=1,seat_wk=0.5,travel=0.1,tyre=0.1"
"""The composite cost of the mixed-road tunings (docs/tuning.md, "Composite costs")."""

COMFORT_COST = "ise=1,seat_wk=2"
"""The comfort-first cost: seat comfort weighted four times as much, no travel or tyre term."""

READINGS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("main", ()),
    ("limits_off", ("--set", "relief_on=0", "--set", "stops_on=0", "--set", "lift_off_on=0")),
    ("literal", ("--literal",)),
    ("literal_sequential", ("--literal", "--update", "sequential")),
    ("literal_cooperative", ("--literal", "--mode", "cooperative")),
    ("literal_joint", ("--literal", "--mode", "joint")),
    ("literal_raw", ("--literal", "--objective", "raw")),
    ("literal_fix_c4", ("--literal", "--fix-c4")),
    ("literal_valve", ("--literal", "--actuator", "valve")))
"""The seed-0 runs of docs/results.md's "Modes, update rules and other readings": output
subfolder and the options of ``python -m tuning.abc``."""

CENTRE_BOUNDS = (125.0, 250.0, 500.0, 1000.0)
"""Centre bounds [N] of the bound study: the "95 %" against the assumed +-500 N."""

QUICK_WORDS: dict[str, tuple[str, ...]] = {"{budget}": ("--cycles", str(QUICK_CYCLES)),
                                          "{points}": ("--points", "3"),
                                          "{front_budget}": ("--budget", "100", "--pop-size",
                                                             "10"),
                                          "{mixed_front_budget}": ("--budget", "300",
                                                                   "--pop-size", "10"),
                                          "{long_front_budget}": ("--budget", "900",
                                                                  "--pop-size", "10"),
                                          "{draws}": ("--uncertainty-points", "3",
                                                      "--monte-carlo", "4"),
                                          "{sensitivity_quick}": ("--quick",),
                                          "{benchmark_quick}": ("--quick",),
                                          "{bench_quick}": ("--quick",)}
"""Words of a command that only ``--quick`` fills: fewer ABC cycles, fewer sweep points,
smaller Pareto budgets (a later ``--budget`` overrides the full one), fewer uncertainty
points and Monte Carlo draws, the sensitivity study's own ``--quick`` (three values, seed 0,
five cycles), the ABC benchmarks' own ``--quick`` (one seed of each part), the timed benchmarks' own
``--quick`` (one repeat, smaller batches)."""

MIXED_FRONT_BUDGET = 3660
"""Simulations of a Pareto front on the mixed road set: 1 220 candidates, each on three roads."""

LONG_FRONT_BUDGET = 3 * MIXED_FRONT_BUDGET
"""Simulations of the LQR front on the mixed road set at three times that budget."""

THREE_OBJECTIVES = "ise,seat_wk,travel"
"""The objectives of the three-objective fronts: suspension travel beside ISE and seat Wk."""

LINEAR_PLANTS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("passive", ("passive",)),
    ("active_force", ("active", "--actuator", "force")),
    ("active_valve", ("active", "--actuator", "valve")),
    ("active_force_lag", ("active", "--actuator", "force", "--valve-lag")))
"""The linearised vehicles of docs/lqr.md: output subfolder and ``--plant`` options."""

REST_START_DURATION = "0.5"
"""Length [s] of the roll-torque case in the rest_start experiment: up to the torque step,
so its measures are those of the start alone."""
BENCHMARKS: tuple[tuple[str, str, tuple[str, ...]], ...] = (
    ("bench_model", "one 10 s simulation: compiled C, states only, CasADi VM, SciPy RK45 "
     "(docs/performance.md)", ()),
    ("bench_fuzzy", "one Mamdani controller: compiled C, CasADi VM, NumPy, scikit-fuzzy "
     "(docs/fuzzy.md)", ()),
    ("bench_tuning", "the closed loop and the default tuning run, compiled and on the VM, "
     "1 and 2 threads", ()),
    ("bench_kernel", "the batch kernels (scalar, AVX2, AVX-512; exact and fast arithmetic) "
     "on 1 and 2 threads, whole tunings, SciPy, the exact kernel's breakdown",
     ("--repeats", "9", "--tuning-repeats", "3")),
    ("bench_main_job", "the main job python -m tuning.abc, warm cache, with and without its "
     "PDF report, and its parts", ("--repeats", "5", "--no-pdf", "--parts")))
"""The benchmarks of ``bench/`` (``python -m bench.<name>``), published as experiments: name,
title and the options of the full form (each median over the repeats docs/performance.md
quotes). Their summaries keep every wall time in ``machine``; a full run on a quiet machine
is what the pages should quote."""

FINGERPRINT_FOLDERS = ("model", "fuzzy", "tuning", "analysis/comparison", "analysis/linear",
                       "analysis/reporting", "analysis/sweeps", "analysis/sensitivity",
                       "analysis/diagrams")
"""Folders whose Python sources shape the experiments' numbers (every analysis package but
this one)."""

FINGERPRINT_FILES = ("analysis/compare.py", "analysis/contenders.py", "analysis/linearize.py",
                     "analysis/options.py", "analysis/report.py", "analysis/crosscheck.py",
                     "analysis/lqr_facts.py", "analysis/start_effect.py")
"""The top-level analysis modules that do."""


@dataclass(frozen=True)
class Experiment:
    """One experiment: the commands that run it and how its summary is read.

    Attributes
    ----------
    name : str
        Its name: the file ``docs/data/<name>.json`` and the cache folder.
    title : str
        One line saying what it measures.
    commands : tuple of tuple of str
        Each command's words after ``python -m``. ``{out}`` is this
        experiment's output folder, ``{NAME}`` the output folder of the
        experiment ``NAME`` (which must be in ``needs``), ``{seeds}`` the seeds
        (:data:`SEEDS`, or :data:`QUICK_SEEDS` with ``--quick``); a command
        with ``{seed}`` is repeated for each of those seeds; the words of
        :data:`QUICK_WORDS` expand to nothing, or to their ``--quick`` options.
    summariser : str
        Name of the function of :mod:`analysis.published.summaries` that
        reads the output folder.
    needs : tuple of str
        Experiments whose output folders the commands read.
    figures : tuple of (str, str)
        Figures the commands draw: (file in the output folder, path below the
        repository root it is published as, e.g. ``docs/figures/x.png``).
    """

    name: str
    title: str
    commands: tuple[tuple[str, ...], ...]
    summariser: str
    needs: tuple[str, ...] = ()
    figures: tuple[tuple[str, str], ...] = ()


def _tuning(*words: str) -> tuple[str, ...]:
    return ("tuning.abc", *words, "{budget}", "--no-pdf", "--quiet", "--out")


def _seeds(*words: str) -> tuple[tuple[str, ...], ...]:
    return ((*_tuning("--seeds", "{seeds}", *words), "{out}"),)


def _compare(abc: str, lqr: str) -> tuple[tuple[str, ...], ...]:
    return (("analysis.compare", "--abc", "{" + abc + "}", "--lqr", "{" + lqr + "}",
             "--no-pdf", "--quiet", "--out", "{out}"),)


def _fronts(figure: str, *words: str, budget: str = "{front_budget}",
            plot: tuple[str, ...] = ()) -> tuple[tuple[str, ...], ...]:
    return tuple(("tuning.pareto", "--controller", c, *words, budget, "--quiet",
                  "--out", f"{{out}}/{c}") for c in ("abcf", "lqr")) + (
        ("tuning.pareto", "plot", "{out}/abcf", "{out}/lqr", *plot, "--log", "--out",
         f"{{out}}/{figure}"),)


def _seed_fronts() -> tuple[tuple[str, ...], ...]:
    return tuple(("tuning.pareto", "--controller", c, "--seeds", "{seeds}", "{front_budget}",
                  "--quiet", "--out", f"{{out}}/{c}") for c in ("abcf", "lqr"))


def _mixed_fronts() -> tuple[tuple[str, ...], ...]:
    roads = ("--roads", MIXED_ROADS)
    return tuple(("tuning.pareto", "--controller", c, *roads, "--budget",
                  str(MIXED_FRONT_BUDGET), "{mixed_front_budget}", "--quiet", "--out",
                  f"{{out}}/{c}") for c in ("abcf", "lqr")) + (
        ("tuning.pareto", "--controller", "lqr", *roads, "--budget", str(LONG_FRONT_BUDGET),
         "{long_front_budget}", "--quiet", "--out", "{out}/lqr_long"),)


def _bound_folder(bound: float) -> str:
    return f"{{out}}/bound_{bound:g}"


EXPERIMENTS: tuple[Experiment, ...] = (
    Experiment("main_job", "the main job, seed 0 (python -m tuning.abc)",
               ((*_tuning(), "{out}"),), "tuning_run"),
    Experiment("main_seeds", "the main job over five seeds", _seeds(), "seeds_run"),
    Experiment("literal_seeds", "the paper read literally (--literal), five seeds",
               _seeds("--literal"), "seeds_run"),
    Experiment("lqr_seeds", "the LQR's weights tuned by the same ABC, five seeds",
               _seeds("--controller", "lqr"), "seeds_run"),
    Experiment("compare_main", "the main job's ABCF, the tuned LQR and the Bryson LQR on "
               "every comparison case", _compare("main_seeds", "lqr_seeds"), "comparison",
               ("main_seeds", "lqr_seeds")),
    Experiment("compare_literal", "the literal ABCF against the same LQRs",
               _compare("literal_seeds", "lqr_seeds"), "comparison",
               ("literal_seeds", "lqr_seeds")),
    Experiment("abc_mixed_seeds", "ABCF tuned by the composite cost on the mixed road set",
               _seeds("--cost", MIXED_COST, "--roads", MIXED_ROADS), "seeds_run"),
    Experiment("lqr_mixed_seeds", "the LQR tuned alike: the same cost, roads, ABC and budget",
               _seeds("--controller", "lqr", "--cost", MIXED_COST, "--roads", MIXED_ROADS),
               "seeds_run"),
    Experiment("compare_mixed", "both tuned alike on the mixed road set, on every case",
               _compare("abc_mixed_seeds", "lqr_mixed_seeds"), "comparison",
               ("abc_mixed_seeds", "lqr_mixed_seeds")),
    Experiment("fig13b_mixed", "Fig. 13b (square road, 1 to 10 cm) with the mixed-road "
               "tunings: the load pressures and the relief valve",
               (("analysis.sweeps", "--abc", "{abc_mixed_seeds}", "--lqr", "{lqr_mixed_seeds}",
                 "--sweeps", "fig13b", "{points}", "--quiet", "--out", "{out}"),),
               "sweep_pressures", ("abc_mixed_seeds", "lqr_mixed_seeds")),
    Experiment("sweeps_main", "every sweep (Fig. 13, parametric uncertainty, Monte Carlo, valve "
               "capacity) with the main job's ABCF, the tuned LQR and the Bryson LQR, five "
               "seeds each",
               (("analysis.sweeps", "--abc", "{main_seeds}", "--lqr", "{lqr_seeds}", "{points}",
                 "{draws}", "--quiet", "--out", "{out}"),),
               "sweeps_over_seeds", ("main_seeds", "lqr_seeds")),
    Experiment("online_period", "online training (eq. 19), the active set of the previous "
               "training period (our reading), five seeds",
               (("tuning.abc", "--training", "online", "--seed", "{seed}", "{budget}", "--no-pdf",
                 "--quiet", "--out", "{out}/seed_{seed}"),), "online_runs"),
    Experiment("online_sample", "online training (eq. 19), the active set of the last sample "
               "before the update (the literal reading, --active-set sample), five seeds",
               (("tuning.abc", "--training", "online", "--active-set", "sample", "--seed",
                 "{seed}", "{budget}", "--no-pdf", "--quiet", "--out", "{out}/seed_{seed}"),),
               "online_runs"),
    Experiment("optimisers_main", "ABC against PSO, DE, CMA-ES and random search at the same "
               "budget, the main job's setting, five seeds",
               (("tuning.optimisers", "--seeds", "{seeds}", "{budget}", "--quiet", "--out",
                 "{out}"),), "optimiser_study",
               figures=(("convergence.png", "docs/figures/optimisers_convergence.png"),)),
    Experiment("optimisers_literal", "the same comparison in the literal setting (five "
               "independent controllers, 35 free centres)",
               (("tuning.optimisers", "--literal", "--seeds", "{seeds}", "{budget}", "--quiet",
                 "--out", "{out}"),), "optimiser_study"),
    Experiment("diagrams", "the paper's Figs 1-3 drawn by code (vehicle to scale, one fuzzy "
               "controller, the ABCF loop)",
               (("analysis.diagrams", "--out", "{out}"),), "figures_only",
               figures=tuple((f"{n}.png", f"docs/figures/{n}.png")
                             for n in ("fig1_vehicle", "fig2_fuzzy", "fig3_abcf_loop"))),
    Experiment("pareto_square", "NSGA-II fronts of ABCF and the LQR (ISE against seat "
               "comfort) on the square road", _fronts("pareto_square.png"), "pareto_fronts",
               figures=(("pareto_square.png", "docs/figures/pareto_square.png"),)),
    Experiment("pareto_iso_c", "the same fronts on the ISO 8608 class C road",
               _fronts("pareto_iso_c.png", "--roads", "iso-c"), "pareto_fronts",
               figures=(("pareto_iso_c.png", "docs/figures/pareto_iso_c.png"),)),
    Experiment("pareto_seeds", "the fronts of ABCF and the LQR on the square road over five "
               "seeds (python -m tuning.pareto --seeds)", _seed_fronts(), "pareto_seed_fronts"),
    Experiment("pareto_mixed", "the fronts on the mixed road set (square, ISO C, bump), and "
               "the LQR's at three times the budget", _mixed_fronts(), "pareto_mixed_fronts"),
    Experiment("pareto3", "the fronts with suspension travel as a third objective, on the "
               "square road", _fronts("pareto3_ise_travel.png", "--objectives",
                                      THREE_OBJECTIVES, plot=("--objectives", "ise,travel")),
               "pareto_three_fronts",
               figures=(("pareto3_ise_travel.png", "docs/figures/pareto3_ise_travel.png"),)),
    Experiment("centre_bound", "the main job at four centre bounds, and the untuned "
               "controller with every outer centre on the bound",
               tuple((*_tuning("--seeds", "{seeds}", "--bounds", f"{-b:g}", f"{b:g}"),
                      _bound_folder(b)) for b in CENTRE_BOUNDS), "centre_bound"),
    Experiment("linear_plants", "the passive and active vehicles linearised at rest, their "
               "sizes and modes (python -m analysis.linearize)",
               tuple(("analysis.linearize", "--plant", *words, "--format", "json", "--out",
                      f"{{out}}/{folder}") for folder, words in LINEAR_PLANTS), "linear_plants"),
    Experiment("lqr_training_road", "the Bryson LQR against the passive vehicle on the training "
               "square road, commands up to A_p P_s (--no-force-bound)",
               (("analysis.compare", "--case", "square", "--no-force-bound", "--no-pdf",
                 "--quiet", "--out", "{out}"),), "single_comparison"),
    Experiment("readings_seed0", "the main job, the limits off and the literal reading's modes, "
               "update rules, objective, fixed c4 and valve actuator, seed 0, one run each",
               tuple(("tuning.abc", "--seed", "0", *words, "{budget}", "--no-pdf", "--quiet",
                      "--out", f"{{out}}/{folder}") for folder, words in READINGS), "readings"),
    Experiment("compare_mixed_vs_lqr", "the composite-cost ABCF against the tuned LQR (paper "
               "cost) and the Bryson LQR on every case",
               _compare("abc_mixed_seeds", "lqr_seeds"), "comparison",
               ("abc_mixed_seeds", "lqr_seeds")),
    Experiment("abc_comfort_seeds", "ABCF tuned comfort-first (seat Wk weighted 2, no travel or "
               "tyre term) on the mixed road set",
               _seeds("--cost", COMFORT_COST, "--roads", MIXED_ROADS), "cost_seeds_run"),
    Experiment("compare_comfort", "the comfort-first ABCF against the LQR tuned by the "
               "composite cost on every case",
               _compare("abc_comfort_seeds", "lqr_mixed_seeds"), "comparison",
               ("abc_comfort_seeds", "lqr_mixed_seeds")),
    Experiment("sensitivity", "ABCF and the tuned LQR re-tuned at five values of each setting "
               "the paper does not give, three seeds each (python -m analysis.sensitivity)",
               (("analysis.sensitivity", "{sensitivity_quick}", "--no-pdf", "--quiet", "--out",
                 "{out}"),), "sensitivity"),
    Experiment("crosscheck", "the fuzzy core against scikit-fuzzy, its .fis files read by "
               "fuzzylab, and how far Table 3 is from antisymmetric (python -m analysis.crosscheck)",
               (("analysis.crosscheck", "--out", "{out}"),), "crosscheck"),
    Experiment("limits_off", "the main job's ABCF (seed 0) and the Bryson LQR without the "
               "relief valve, the stops, lift-off and the force bound on Fig. 13b, 13c and the "
               "spring sweep, and the literal valve-actuator tuning without the relief valve",
               ((*_tuning("--seed", "0"), "{out}/main"),
                ("analysis.sweeps", "--abc", "{out}/main/abc_result.json", "--sweeps",
                 "fig13b,fig13c,spring", "{points}", "{draws}", "--no-force-bound",
                 *dict(READINGS)["limits_off"], "--quiet", "--out", "{out}/sweeps"),
                (*_tuning("--seed", "0", "--literal", "--actuator", "valve", "--set",
                          "relief_on=0"), "{out}/literal_valve")), "limits_off"),
    Experiment("road_checks", "the ISO 8608 road against its PSD, its tracks' correlation, "
               "its RMS per class and the square wave's switch points "
               "(python -m model.verification roads)",
               (("model.verification", "roads", "--out", "{out}"),), "road_checks"),
    Experiment("comfort_checks", "the ISO 2631-1 weightings against Table 3, the "
               "discretisations compared and the error against the step "
               "(python -m model.verification comfort)",
               (("model.verification", "comfort", "--out", "{out}"),), "comfort_checks"),
    Experiment("lqr_facts", "the linearisation check and the facts of the Bryson LQR design: "
               "stability, gain, closed-loop modes, design variants on the training road "
               "(python -m analysis.lqr_facts)",
               (("analysis.lqr_facts", "--quiet", "--out", "{out}"),), "lqr_facts"),
    Experiment("rest_start", "an ABCF whose ZE centres are not 0 (seed 0, --structure free): its "
               "rest offset, its start-up from the zero state before the torque step, and the "
               "sweeps' J from its rest against J from zero (python -m analysis.start_effect)",
               ((*_tuning("--structure", "free", "--seed", "0"), "{out}/abcf_free"),
                *(("analysis.compare", "--abc", "{out}/abcf_free/abc_result.json", "--case",
                   "roll_torque", "--duration", REST_START_DURATION, "--start", start,
                   "--no-lqr", "--no-pdf", "--quiet", "--out", f"{{out}}/compare_{start}")
                  for start in ("rest", "zero")),
                ("analysis.start_effect", "--abc", "{out}/abcf_free/abc_result.json",
                 "{points}", "--quiet", "--out", "{out}/start_effect")), "rest_start"),
    Experiment("model_verification", "the model's verification figures: stiffness at rest and "
               "RK4's limits, RK4 against CVODES, the physical limits (python -m model.verification plant)",
               (("model.verification", "plant", "--quiet", "--out", "{out}"),), "model_verification"),
    Experiment("abc_benchmarks", "the ABC on the sphere, Rosenbrock, Rastrigin, Griewank and "
               "Ackley functions over seeds, and how often its scout fires at the paper's setting "
               "(python -m tuning.optimisers.benchmark_cli)",
               (("tuning.optimisers.benchmark_cli", "{benchmark_quick}", "--quiet", "--out",
                 "{out}"),), "abc_benchmarks"),
    Experiment("training_road_ranges", "the passive vehicle and the main job's ABCF on the "
               "training road: the peaks of the controlled points and of their rates",
               (("model.simulate", "--plant", "passive", "--out", "{out}/passive"),
                (*_tuning(), "{out}/main_job")), "training_road_ranges"),
    *(Experiment(name, title, (("bench." + name, *words, "{bench_quick}", "--json",
                                "{out}/bench.json"),), "benchmark")
      for name, title, words in BENCHMARKS),
)
"""Every published experiment, in an order that runs each after those it reads."""


def find_experiment(name: str) -> Experiment:
    """The experiment called ``name``.

    Parameters
    ----------
    name : str
        One of the names of :data:`EXPERIMENTS`.

    Returns
    -------
    Experiment
        It.

    Raises
    ------
    ValueError
        For an unknown name, listing the known ones.
    """
    for experiment in EXPERIMENTS:
        if experiment.name == name:
            return experiment
    raise ValueError(f"unknown experiment {name!r}; the experiments are "
                     f"{', '.join(e.name for e in EXPERIMENTS)}")


def in_order(names: Sequence[str] | None = None) -> list[Experiment]:
    """The experiments ``names`` and every one they read, each after what it reads.

    Parameters
    ----------
    names : sequence of str, optional
        Experiment names (default all).

    Returns
    -------
    list of Experiment
        In the order of :data:`EXPERIMENTS`, which lists each after its needs.
    """
    wanted = {e.name for e in EXPERIMENTS} if names is None else set()
    stack = list(names or ())
    while stack:
        name = stack.pop()
        if name not in wanted:
            wanted.add(name)
            stack.extend(find_experiment(name).needs)
    return [e for e in EXPERIMENTS if e.name in wanted]


def expand(experiment: Experiment, out: str, folders: Mapping[str, str], quick: bool
           ) -> list[list[str]]:
    """The experiment's commands with their placeholders filled in.

    Parameters
    ----------
    experiment : Experiment
        The experiment.
    out : str
        Its output folder.
    folders : mapping of str to str
        Output folder of each experiment it needs.
    quick : bool
        The ``--quick`` form (one seed, three cycles).

    Returns
    -------
    list of list of str
        Each command's words after ``python -m``.
    """
    seeds = QUICK_SEEDS if quick else SEEDS
    values = {"out": out, "seeds": seeds, **{name: folders[name] for name in experiment.needs}}
    commands = []
    for command in experiment.commands:
        each = _seed_list(seeds) if any("{seed}" in word for word in command) else [None]
        for seed in each:
            words: list[str] = []
            for word in command:
                if word in QUICK_WORDS:
                    words += list(QUICK_WORDS[word]) if quick else []
                else:
                    words.append(word.format(**values, seed=seed))
            commands.append(words)
    return commands


def _seed_list(text: str) -> list[int]:
    low, _, high = text.partition("-")
    return list(range(int(low), int(high or low) + 1))


def code_fingerprint() -> str:
    """Hash of the source that shapes the numbers of the experiments.

    Returns
    -------
    str
        16 hexadecimal digits of :func:`model.workbench.fingerprint.source_fingerprint`
        over ``model/``, ``fuzzy/``, ``tuning/`` and the analysis libraries the
        commands run (not :mod:`analysis.published` itself: how the numbers are
        summarised and rendered does not change them).
    """
    return source_fingerprint(ROOT, FINGERPRINT_FOLDERS, FINGERPRINT_FILES)


def experiment_key(experiment: Experiment, quick: bool, needs: Mapping[str, str],
                   code: str | None = None, versions: Mapping[str, str] | None = None) -> str:
    """Hash of what an experiment's numbers depend on.

    Parameters
    ----------
    experiment : Experiment
        The experiment.
    quick : bool
        Its ``--quick`` form.
    needs : mapping of str to str
        The key of each experiment it reads.
    code : str, optional
        The code's fingerprint (default :func:`code_fingerprint`).
    versions : mapping, optional
        Package versions (default :func:`model.workbench.files.package_versions`).

    Returns
    -------
    str
        16 hexadecimal digits of the SHA-256 of the form, the commands (with
        symbolic folders), the needs' keys, the code and the versions (without
        the platform).
    """
    symbolic = {n: "{" + n + "}" for n in needs}
    material = {"quick": bool(quick), "commands": expand(experiment, "{out}", symbolic, quick),
                "needs": {n: needs[n] for n in sorted(needs)},
                "code": code if code is not None else code_fingerprint(),
                "versions": dict(versions if versions is not None else package_versions())}
    material["versions"].pop("platform", None)
    text = json.dumps(material, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]
