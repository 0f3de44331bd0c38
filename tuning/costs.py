"""Composite costs and training sets of a tuning run (docs/tuning.md, "Composite costs").

The paper scores each controller by the ISE of its own point on one square
road (eq. 14). ``python -m tuning.abc --cost ise=1,seat_wk=0.5,travel=0.1
--roads square,iso-c,bump --robust 4`` scores it instead by a weighted sum of
the terms of :data:`COST_TERMS`, each divided by the passive vehicle's value
in the same scenario (same road, same parameters), on every road of a
training set and, with ``--robust N``, on N seeded draws of the spring, damper
and actuator factors besides the nominal plant:

.. math::

    J_i = \\operatorname{mean}_{r}\\ \\operatorname{stat}_{d}\\
          \\sum_t w_t \\, \\frac{m_{t,i}(r, d)}{m^{passive}_{t,i}(r, d)}

with ``stat`` the mean or the maximum over the draws ``d`` (the nominal plant
included) and ``mean`` over the roads ``r``. Every term is read from
:func:`model.evaluation.metrics.ride_metrics` of the full simulation, so a cost term is
exactly the measure the comparisons print. :class:`CompositeCost` scores
candidates of either training loop (:class:`tuning.closed_loop.TrainingLoop`,
:class:`tuning.lqr_loop.LQRTrainingLoop`) this way; :meth:`CompositeCost.objectives`
gives the vehicle-level terms that ``python -m tuning.pareto`` trades off.
"""

from __future__ import annotations

import math
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, Mapping, Protocol, Sequence

import numpy as np

from model.evaluation.cases import CASE_NAMES, Case, default_cases
from model.compute.batch import DEFAULT_WORKERS
from model.feedback import CONTROLLED_POINTS, N_CONTROLLED
from model.evaluation.metrics import N_TYRES, ride_metrics
from model.parameters import UNCERTAINTY_RANGE, Parameters
from model.roads.profile import RoadProfile
from model.simulation import SimulationError, SimulationResult, Simulator
from model.workbench.validation import require_choice, require_int

__all__ = ["CostTerm", "COST_TERMS", "TERM_NAMES", "CostWeights", "TrainingSet",
           "ROBUST_STATS", "MAX_ROBUST", "TRAINING_CASES", "Scenario", "TermBatch",
           "CompositeCost", "term_values", "cost_help"]


@dataclass(frozen=True)
class CostTerm:
    """One term of a composite cost.

    Attributes
    ----------
    name : str
        Its name on the command line (``--cost NAME=WEIGHT``).
    description : str
        What it measures, per controller.
    metric : str
        Where it is read in :func:`model.evaluation.metrics.ride_metrics` (``{i}`` is the
        controller's corner or wheel, 1-based).
    reference : str
        What it is divided by: ``"passive"`` (the passive vehicle's value in
        the same scenario) or ``"A_p P_s"`` (the largest actuator force; the
        passive vehicle has no actuator force).
    """

    name: str
    description: str
    metric: str
    reference: str = "passive"


COST_TERMS: Mapping[str, CostTerm] = MappingProxyType({t.name: t for t in (
    CostTerm("ise", "ISE of the controller's own point (body above its corner, or the "
             "seat): the paper's eq. 14", "displacement.<point>.ise_m2s"),
    CostTerm("seat_wk", "ISO 2631-1 Wk-weighted RMS of the seat acceleration (the same for "
             "every controller)", "acceleration.seat.wk_rms_m_s2"),
    CostTerm("body_wk", "ISO 2631-1 Wk-weighted RMS of the body heave acceleration (the "
             "same for every controller)", "acceleration.body.wk_rms_m_s2"),
    CostTerm("travel", "RMS suspension working space of the controller's suspension",
             "suspension_travel.defl{i}.rms_m"),
    CostTerm("tyre", "RMS dynamic tyre load over the static load of the controller's wheel "
             "(seat controller: mean of the four wheels)", "tyre_load.tyre_load{i}.rms_ratio"),
    CostTerm("force", "RMS actuator force of the controller's actuator", "actuator.F{i}.rms_N",
             "A_p P_s"),
)})
"""The terms of a composite cost, by name."""

TERM_NAMES: tuple[str, ...] = tuple(COST_TERMS)
"""Names of :data:`COST_TERMS`, in the order of the term axis of :class:`TermBatch`."""

ROBUST_STATS = ("mean", "max")
"""How the draws of ``--robust`` combine (the nominal plant is one of them)."""

MAX_ROBUST = 1000
"""Largest number of robust draws."""

TRAINING_CASES = CASE_NAMES
"""Roads of a training set: the comparison cases of :mod:`model.evaluation.cases` (``square`` is
the tuning's own training road, ``iso-c`` may be written for ``iso_c``)."""


def cost_help() -> str:
    """One line per cost term, for ``--help`` and docs/tuning.md.

    Returns
    -------
    str
        The terms and what each measures, one per line.
    """
    return "; ".join(f"{t.name} = {t.description}, over {t.reference}" for t in COST_TERMS.values())


@dataclass(frozen=True)
class CostWeights:
    """Weights of the terms of a composite cost.

    Parameters
    ----------
    weights : tuple of (str, float)
        ``(term, weight)`` pairs; terms among :data:`TERM_NAMES`, each once,
        weights finite and >= 0 with at least one > 0. Default: the paper's
        cost, ``ise`` alone.

    Examples
    --------
    >>> CostWeights.parse("ise=1,seat_wk=0.5").text
    'ise=1,seat_wk=0.5'
    """

    weights: tuple[tuple[str, float], ...] = (("ise", 1.0),)

    def __post_init__(self) -> None:
        rows = []
        for row in self.weights:
            if len(row) != 2:
                raise ValueError(f"cost weights are (term, weight) pairs, got {row!r}")
            name, w = str(row[0]), row[1]
            require_choice("cost term", name, TERM_NAMES)
            try:
                w = float(w)
            except (TypeError, ValueError):
                raise ValueError(f"cost weight of {name!r} must be a number, got {w!r}") from None
            if not (math.isfinite(w) and w >= 0):
                raise ValueError(f"cost weight of {name!r} must be finite and >= 0, got {w:g}")
            rows.append((name, w))
        names = [r[0] for r in rows]
        if len(set(names)) != len(names):
            raise ValueError(f"each cost term may be given once, got {', '.join(names)}")
        if not any(w > 0 for _, w in rows):
            raise ValueError("a cost needs at least one term with a positive weight")
        object.__setattr__(self, "weights", tuple(rows))

    @classmethod
    def parse(cls, text: str) -> "CostWeights":
        """From ``"ise=1,seat_wk=0.5"``; every term carries its weight (``ise`` or ``ise=`` alone is refused).

        Parameters
        ----------
        text : str
            Comma-separated ``term=weight`` entries (``--cost``).

        Returns
        -------
        CostWeights
            The weights, checked.
        """
        pairs = []
        for part in str(text).split(","):
            part = part.strip()
            if not part:
                raise ValueError(f"empty term in cost {text!r}; write e.g. ise=1,seat_wk=0.5")
            name, _, value = part.partition("=")
            if not value.strip():
                raise ValueError(f"cost term {name.strip()!r} has no weight; write it with "
                                 f"one, e.g. {name.strip()}=1")
            pairs.append((name.strip(), value.strip()))
        return cls(tuple(pairs))

    @property
    def text(self) -> str:
        """The command-line form, ``"ise=1,seat_wk=0.5"``."""
        return ",".join(f"{n}={w:g}" for n, w in self.weights)

    @property
    def vector(self) -> np.ndarray:
        """Weights in the order of :data:`TERM_NAMES` (0 for terms not given)."""
        d = dict(self.weights)
        return np.array([d.get(n, 0.0) for n in TERM_NAMES])


@dataclass(frozen=True)
class TrainingSet:
    """The scenarios every candidate is scored on.

    Parameters
    ----------
    roads : tuple of str
        Names of :data:`TRAINING_CASES` (``-`` and ``_`` alike), each once;
        default the paper's square road alone.
    robust : int
        Seeded draws of the spring, damper and actuator factors (uniform on
        :data:`model.parameters.UNCERTAINTY_RANGE`, multiplying the run's own
        factors) scored besides the nominal plant (0: the nominal plant only).
    robust_stat : {"mean", "max"}
        How the nominal plant and the draws combine: mean or worst case.
    robust_seed : int
        Seed of the draws (``numpy.random.default_rng``).
    """

    roads: tuple[str, ...] = ("square",)
    robust: int = 0
    robust_stat: str = "mean"
    robust_seed: int = 0

    def __post_init__(self) -> None:
        if isinstance(self.roads, str):
            raise ValueError("roads must be a sequence of road names, e.g. ('square', 'bump')")
        names = tuple(str(r).strip().lower().replace("-", "_") for r in self.roads)
        for n in names:
            require_choice("training road", n, TRAINING_CASES)
        if not names or len(set(names)) != len(names):
            raise ValueError(f"a training set names each road once, got {', '.join(names)}")
        object.__setattr__(self, "roads", names)
        require_int("robust", self.robust, 0, MAX_ROBUST)
        require_choice("robust_stat", self.robust_stat, ROBUST_STATS)
        require_int("robust_seed", self.robust_seed, 0)

    @classmethod
    def parse(cls, roads: str, robust: int = 0, robust_stat: str = "mean",
              robust_seed: int = 0) -> "TrainingSet":
        """From ``--roads square,iso-c,bump`` and the robust options.

        Parameters
        ----------
        roads : str
            Comma-separated road names (``--roads``).
        robust : int
            Seeded draws of the plant's factors besides the nominal plant.
        robust_stat : {"mean", "max"}
            How the nominal plant and the draws combine.
        robust_seed : int
            Seed of the draws.

        Returns
        -------
        TrainingSet
            The training set, checked.
        """
        return cls(tuple(r for r in str(roads).split(",")), robust, robust_stat, robust_seed)

    @property
    def n_draws(self) -> int:
        """Plants per road: the nominal one and the robust draws."""
        return 1 + self.robust

    @property
    def size(self) -> int:
        """Simulations per candidate."""
        return len(self.roads) * self.n_draws

    def factors(self) -> np.ndarray:
        """(robust, 3) spring, damper and actuator factors of the draws [-].

        Returns
        -------
        ndarray, shape (robust, 3)
            One row per draw: spring, damper and actuator factor [-].
        """
        lo, hi = UNCERTAINTY_RANGE
        return np.random.default_rng(self.robust_seed).uniform(lo, hi, (self.robust, 3))

    def parameter_sets(self, nominal: Parameters) -> tuple[Parameters, ...]:
        """The nominal parameters and one copy per draw, factors multiplied in.

        Parameters
        ----------
        nominal : Parameters
            The nominal plant.

        Returns
        -------
        tuple of Parameters
            ``nominal`` first, then one per draw (:meth:`factors` multiplying its own factors).
        """
        u = nominal.uncertainty
        out = [nominal]
        for ks, cs, ga in self.factors():
            out.append(nominal.with_overrides({"spring_factor": u.spring_factor * ks,
                                               "damper_factor": u.damper_factor * cs,
                                               "actuator_factor": u.actuator_factor * ga}))
        return tuple(out)

    def cases(self, square_road: RoadProfile) -> tuple[Case, ...]:
        """The cases of :attr:`roads`; ``square`` is ``square_road`` (the run's own
        training road, e.g. a shorter ``--horizon``), the others :func:`model.evaluation.cases.default_cases`.

        Parameters
        ----------
        square_road : RoadProfile
            The run's training road.

        Returns
        -------
        tuple of Case
            One case per road, in the order of :attr:`roads`.
        """
        out = []
        for name in self.roads:
            if name == "square":
                out.append(Case("square", "the training square road", square_road))
            else:
                out.append(default_cases(names=[name])[0])
        return tuple(out)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form.

        Returns
        -------
        dict
            ``roads``, ``robust``, ``robust_stat`` and ``robust_seed``.
        """
        return {"roads": list(self.roads), "robust": self.robust,
                "robust_stat": self.robust_stat, "robust_seed": self.robust_seed}


@dataclass(frozen=True)
class Scenario:
    """One road and one plant of a training set.

    Parameters
    ----------
    case : Case
        The road case (road and the torques on the body).
    parameters : Parameters
        The plant: the nominal one or a draw.
    road : int
        Index of the road in :attr:`TrainingSet.roads`.
    draw : int
        Index of the plant: 0 the nominal one, then the draws.
    """

    case: Case
    parameters: Parameters
    road: int
    draw: int


def term_values(result: SimulationResult, parameters: Parameters,
                settle_time: float = 0.0) -> np.ndarray:
    """The raw value of every cost term for every controller.

    Parameters
    ----------
    result : SimulationResult
        A run with its outputs (passive or active).
    parameters : Parameters
        Its plant parameters.
    settle_time : float
        Leading time left out [s] (:func:`model.evaluation.metrics.ride_metrics`).

    Returns
    -------
    ndarray, shape (len(TERM_NAMES), 5)
        Units of :attr:`CostTerm.metric`; ``force`` already divided by
        ``A_p P_s`` (0 for a passive run).
    """
    m = ride_metrics(result, parameters, settle_time)
    out = np.zeros((len(TERM_NAMES), N_CONTROLLED))
    row = {n: k for k, n in enumerate(TERM_NAMES)}
    out[row["ise"]] = [m["displacement"][p]["ise_m2s"] for p in CONTROLLED_POINTS]
    out[row["seat_wk"]] = m["acceleration"]["seat"]["wk_rms_m_s2"]
    out[row["body_wk"]] = m["acceleration"]["body"]["wk_rms_m_s2"]
    out[row["travel"]] = [m["suspension_travel"][f"defl{i + 1}"]["rms_m"]
                          for i in range(N_CONTROLLED)]
    tyre = [m["tyre_load"][f"tyre_load{i + 1}"]["rms_ratio"] for i in range(N_TYRES)]
    out[row["tyre"]] = tyre + [float(np.mean(tyre))] * (N_CONTROLLED - N_TYRES)
    if "actuator" in m:
        f_max = m["reference"]["max_force_N"]
        out[row["force"]] = [m["actuator"][f"F{i + 1}"]["rms_N"] / f_max
                             for i in range(N_CONTROLLED)]
    return out


@dataclass(frozen=True)
class TermBatch:
    """Normalised cost terms of a batch of candidates.

    Attributes
    ----------
    terms : ndarray, shape (n, scenarios, len(TERM_NAMES), 5)
        Each term over its reference (:attr:`CostTerm.reference`); ``inf``
        in a scenario where the candidate was rejected.
    rejected : ndarray of bool, shape (n, scenarios)
        Diverged runs (or, for the LQR, designs not stable on the nominal plant).
    unstable : ndarray of bool, shape (n,)
        Candidates with no controller (LQR designs not stable); their scenarios
        are rejected without a simulation.
    simulations : int
        Closed-loop simulations run for the batch.
    """

    terms: np.ndarray
    rejected: np.ndarray
    unstable: np.ndarray
    simulations: int


class _Loop(Protocol):
    road: RoadProfile
    parameters: Parameters
    compile_options: Any

    def theta(self, candidate: Any) -> np.ndarray | None: ...

    @property
    def simulator(self) -> Simulator: ...


class CompositeCost:
    """Scores candidates of a training loop by a composite cost over a training set.

    Parameters
    ----------
    loop : TrainingLoop or LQRTrainingLoop
        Gives each candidate's controller parameters (``loop.theta``), the
        compiled closed loop (``loop.simulator``), the square road and the
        nominal parameters.
    weights : CostWeights
        The cost's terms and weights (default the paper's ISE).
    training : TrainingSet
        The scenarios each candidate is scored on (default the square road alone).
    workers : int
        Threads for the simulations of a batch.
    """

    def __init__(self, loop: _Loop, weights: CostWeights | None = None,
                 training: TrainingSet | None = None, workers: int = DEFAULT_WORKERS) -> None:
        self.loop = loop
        self.weights = weights or CostWeights()
        self.training = training or TrainingSet()
        self.workers = require_int("workers", workers, 1)
        cases = self.training.cases(loop.road)
        plants = self.training.parameter_sets(loop.parameters)
        self.scenarios = tuple(Scenario(c, p, i, j) for i, c in enumerate(cases)
                               for j, p in enumerate(plants))
        self.passive_terms = self._passive_terms()

    def _passive_terms(self) -> np.ndarray:
        sim = Simulator(active=False, compile=self.loop.compile_options)
        out = np.array([term_values(self._run(sim, sc, None), sc.parameters,
                                    sc.case.settle_time) for sc in self.scenarios])
        out[:, TERM_NAMES.index("force")] = 1.0  # force is divided by A_p P_s already
        bad = np.argwhere(~(out > 0) | ~np.isfinite(out))
        for s, t, i in bad:
            if self.weights.vector[t] > 0:
                raise ValueError(f"cost term {TERM_NAMES[t]!r} of controller {i + 1} is "
                                 f"{out[s, t, i]:g} for the passive vehicle on "
                                 f"{self.scenarios[s].case.name!r}: it cannot be normalised; "
                                 f"drop the term or the road")
        return out

    @staticmethod
    def _run(sim: Simulator, sc: Scenario, theta: np.ndarray | None) -> SimulationResult:
        c = sc.case
        return sim.run(c.road, sc.parameters, theta=theta, torque_x=c.torque_x,
                       torque_y=c.torque_y)

    def terms(self, candidates: Sequence[Any]) -> TermBatch:
        """Normalised terms of each candidate in every scenario (:class:`TermBatch`).

        Parameters
        ----------
        candidates : sequence
            Candidates of the loop: centres (5, 7) [N] or LQR decision vectors.

        Returns
        -------
        TermBatch
            The terms, the rejected scenarios and the simulations run.
        """
        thetas = [self.loop.theta(c) for c in candidates]
        n, S = len(thetas), len(self.scenarios)
        out = np.full((n, S, len(TERM_NAMES), N_CONTROLLED), np.inf)
        rejected = np.ones((n, S), bool)
        unstable = np.array([t is None for t in thetas], bool)
        jobs = [(i, s) for i in range(n) if thetas[i] is not None for s in range(S)]
        sim = self.loop.simulator

        def one(job: tuple[int, int]) -> np.ndarray | None:
            i, s = job
            sc = self.scenarios[s]
            try:
                res = self._run(sim, sc, thetas[i])
            except SimulationError:
                return None
            return term_values(res, sc.parameters, sc.case.settle_time)

        if self.workers > 1 and len(jobs) > 1:
            with ThreadPoolExecutor(min(self.workers, len(jobs))) as pool:
                values = list(pool.map(one, jobs))
        else:
            values = [one(j) for j in jobs]
        for (i, s), v in zip(jobs, values):
            if v is not None and np.all(np.isfinite(v)):
                out[i, s] = v / self.passive_terms[s]
                rejected[i, s] = False
        return TermBatch(out, rejected, unstable, len(jobs))

    def aggregate(self, per_scenario: np.ndarray) -> np.ndarray:
        """(n, scenarios, ...) -> (n, ...): the draws by :attr:`TrainingSet.robust_stat`,
        then the mean over the roads. A rejected scenario (``inf``) makes the result inf.

        Parameters
        ----------
        per_scenario : ndarray, shape (n, scenarios, ...)
            Values per candidate and scenario, the scenarios road by road, the draws inside.

        Returns
        -------
        ndarray, shape (n, ...)
            The values over the training set.
        """
        x = np.asarray(per_scenario, float)
        R, D = len(self.training.roads), self.training.n_draws
        x = x.reshape((x.shape[0], R, D) + x.shape[2:])
        x = x.max(axis=2) if self.training.robust_stat == "max" else x.mean(axis=2)
        return x.mean(axis=1)

    def controller_costs(self, batch: TermBatch) -> np.ndarray:
        """(n, 5): each controller's composite cost ``sum_t w_t term_t`` over the set.

        Parameters
        ----------
        batch : TermBatch
            The terms of a batch (:meth:`terms`).

        Returns
        -------
        ndarray, shape (n, 5)
            The composite costs [-], ``inf`` for a candidate rejected in a scenario.
        """
        w = self.weights.vector
        used = w > 0
        cost = np.einsum("nstc,t->nsc", np.where(used[None, None, :, None], batch.terms, 0.0),
                         w)
        cost[batch.rejected] = np.inf
        return self.aggregate(cost)

    def costs(self, candidates: Sequence[Any]) -> tuple[np.ndarray, TermBatch]:
        """Composite cost of each controller for each candidate, and the terms behind it.

        Parameters
        ----------
        candidates : sequence
            Candidates of the loop: centres (5, 7) [N] or LQR decision vectors.

        Returns
        -------
        costs : ndarray, shape (n, 5)
            Each controller's composite cost [-] (:meth:`controller_costs`).
        batch : TermBatch
            The terms behind them (:meth:`terms`).
        """
        batch = self.terms(candidates)
        return self.controller_costs(batch), batch

    def objectives(self, batch: TermBatch, names: Sequence[str]) -> np.ndarray:
        """(n, len(names)): vehicle-level terms (mean over the five controllers) over the set,
        ``inf`` for a candidate rejected in any scenario.

        Parameters
        ----------
        batch : TermBatch
            The terms of a batch (:meth:`terms`).
        names : sequence of str
            Names of :data:`TERM_NAMES`.

        Returns
        -------
        ndarray, shape (n, len(names))
            The normalised terms [-] over the set.
        """
        idx = [TERM_NAMES.index(require_choice("objective", n, TERM_NAMES)) for n in names]
        per = batch.terms[:, :, idx].mean(axis=-1)
        per[batch.rejected] = np.inf
        return self.aggregate(per)
