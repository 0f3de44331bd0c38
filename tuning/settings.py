"""The settings of a tuning run: :class:`TuningSettings`, their defaults and their rules.

Every rule a tuning run obeys is checked here, when the settings are made
(:meth:`TuningSettings.__post_init__`) or, for the training mode that is not
part of them, by :func:`check_training`: what the library accepts is what
``python -m tuning.abc`` accepts. :meth:`TuningSettings.main_job` is the
setting of the main job; the defaults of :class:`TuningSettings` are the
paper's setting taken literally (:meth:`TuningSettings.literal`).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from model.controllers.abcf import CONTROLLED_POINTS, N_CENTRES, N_CONTROLLERS, ClosedLoopSettings
from fuzzy.rules import SET_NAMES
from model.controllers.lqr import DEFAULT_FORCE_BOUND
from model.roads.profiles import TRAINING_PERIODS, TRAINING_STEPS_PER_PERIOD, training_step
from model.workbench.validation import require_choice, require_int, require_positive, require_range

from tuning.costs import CostWeights, TrainingSet
from tuning.lqr_loop import LQRTuningSettings
from tuning.optimisers.colony import (DEFAULT_CYCLES, DEFAULT_FOOD_SOURCES, MIN_FOOD_SOURCES,
                                      ONLOOKER_SCHEMES, UPDATE_MODES, check_limit)
from tuning.optimisers.lockstep import OPTIMISERS

__all__ = ["TuningSettings", "expand_centres", "check_training", "STATUS_OK",
           "STATUS_NO_FINITE_COST", "MAX_FOOD_SOURCES", "MAX_CYCLES", "CONTROLLERS", "MODES",
           "OBJECTIVES", "DEFAULT_BOUNDS", "SYMMETRIC_GROUPS", "ZE_CENTRE", "STRUCTURES",
           "EVALUATED_OUTPUTS", "SETTLE_TIME", "TRAINING_MODES", "ACTIVE_SETS"]

STATUS_OK = "ok"
""":attr:`TuningResult.status` of a run whose every colony found a finite cost."""
STATUS_NO_FINITE_COST = "no finite cost"
""":attr:`TuningResult.status` of a run in which a colony never received a finite cost
(every candidate diverged or was rejected): its centres mean nothing."""

MAX_FOOD_SOURCES = 10_000
"""Largest number of food sources of a tuning run (the population of 5 colonies of 10 000
sources and a batch of 10 000 closed-loop runs stay within memory; the paper uses 20)."""
MAX_CYCLES = 10_000
"""Largest cycle number of a tuning run (the checkpoint holds a best per cycle; the paper
uses 30)."""

CONTROLLERS = ("abcf", "lqr")
"""What ``python -m tuning.abc`` tunes: the ABCF centres, or the LQR's weights
(:mod:`tuning.lqr_loop`; one colony on the mean normalised ISE, as ``joint``)."""
MODES = ("lockstep", "cooperative", "joint")
"""How the five controllers are tuned (see the module docstring and docs/abc.md)."""
OBJECTIVES = ("normalised", "raw")
"""Cost of a controller: ISE / passive ISE, or the raw ISE of eq. 14."""
DEFAULT_BOUNDS = (-DEFAULT_FORCE_BOUND, DEFAULT_FORCE_BOUND)
"""Bounds of every output centre [N] (docs/tuning.md: about 15 % of the actuator's force)."""
SYMMETRIC_GROUPS = ((0, 1), (2, 3), (4,))
"""Controllers (0-based) tuned together with ``symmetric``: front pair, rear pair, seat."""
ZE_CENTRE = SET_NAMES.index("ZE")
"""Index of the centre of the ZE output set (c4), held at 0 by ``fix_c4``."""
STRUCTURES = ("free", "antisymmetric")
"""Structure of each controller's seven centres: all free, or odd about ZE
(``c_{8-k} = -c_k``, ``c4 = 0``: c1..c3 free)."""
ACTIVE_SETS = ("period", "sample")
"""The rules whose output centres the online training's eq. (19) moves before period ``k``:
those that fired at some sample of period ``k - 1`` (``period``: ``T`` read as the training
period), or those that fired at its last sample, one integration step before the update
(``sample``: ``T`` read as the sample time; docs/tuning.md, "Online training")."""
EVALUATED_OUTPUTS = CONTROLLED_POINTS + ("z_c", "pitch", "roll")
"""Outputs whose ISE and peak :func:`evaluate_centres` reports."""
SETTLE_TIME = 5.0
"""Time on a flat road after which :func:`evaluate_centres` reads the rest offset [s]."""


@dataclass(frozen=True)
class TuningSettings:
    """Settings of one tuning run (defaults: the paper's Table 2 and docs/tuning.md).

    The defaults are the paper's setting taken literally (:meth:`literal`);
    the main job, ``python -m tuning.abc``, tunes :meth:`main_job`. Every
    rule between the settings is checked when they are made (``ValueError``
    naming the settings).

    Parameters
    ----------
    mode : {"lockstep", "cooperative", "joint"}
        How the five controllers are tuned: one colony per controller, their candidates simulated
        together (``lockstep``), each candidate simulated with the other controllers at their
        colonies' best (``cooperative``), or one colony over all the centres (``joint``;
        :mod:`tuning.tune`, docs/abc.md).
    n_food : int
        Food sources FS = employed = onlookers (colony 40 -> 20).
    cycles : int
        MCN (30).
    limit : float or None
        Abandonment limit; ``None`` = onlookers x D (eq. 18).
    seed : int
        Seed of the colony's random generator.
    onlooker : {"roulette", "karaboga"}
        Onlooker probabilities: eq. 16 (``roulette``) or the reference code's 0.9 fit / max + 0.1
        (``karaboga``).
    update : {"batch", "sequential"}
        ``batch``: a phase's 20 candidates are built from the population at
        the phase start and simulated together on all workers; ``sequential``
        is the original one-by-one update (no parallelism).
    bounds : (float, float)
        Lower and upper bound of every centre [N].
    fix_c4 : bool
        Keep the centre of ZE at 0 (no static force bias).
    objective : {"normalised", "raw"}
        Cost of a controller: its ISE over the passive vehicle's (``normalised``) or the raw ISE of
        eq. 14 [m^2 s] (``raw``).
    periods : float
        Training horizon in periods of the square road (3 = 9.0 s); at least
        two steps of the road.
    symmetric : bool
        Tie the left and right controllers: 1 = 2 (front) and 3 = 4 (rear), so
        three colonies (front pair, rear pair, seat) tune 3 x 7 centres, each
        judged by the mean normalised ISE of its controllers. Not in the
        paper; it removes the left/right asymmetry that makes the body roll.
    closed_loop : ClosedLoopSettings
        How the fuzzy controllers close the loop (actuator, input gains, inference).
    structure : {"free", "antisymmetric"}
        ``"free"``: ABC moves each controller's seven centres (c4 only with
        ``fix_c4`` False). ``"antisymmetric"``: ABC moves c1, c2, c3; then
        c7 = -c1, c6 = -c2, c5 = -c3 and c4 = 0 exactly, the structure of the
        paper's Table 3 (left/right equal and odd to 0.2 %). Needs bounds
        symmetric about 0. Not in the paper as a constraint (docs/tuning.md).
    controller : {"abcf", "lqr"}
        What is tuned: the ABCF output centres, or the weights of the LQR
        (``lqr``; requires ``mode="joint"``, the force actuator, the ``"free"``
        structure, and neither ``fix_c4`` nor ``symmetric``; ``bounds`` do not
        apply).
    lqr : LQRTuningSettings
        The LQR's decision variables, their bounds and its force bound [N];
        only for ``controller="lqr"`` (the default otherwise).
    optimiser : {"abc", "pso", "de", "cmaes", "random"}
        ABC (:mod:`tuning.optimisers.colony`), or another optimiser of
        :mod:`tuning.optimisers.lockstep` at ABC's budget of ``n_food + 2 n_food
        cycles`` simulations, one population of ``n_food`` per colony (not in
        the paper; docs/tuning.md, "Other optimisers"). Only ABC is
        checkpointed and resumable.
    cost : CostWeights
        The cost of a candidate: the paper's ISE (default) or a weighted sum of
        the terms of :data:`tuning.costs.COST_TERMS`, each over the passive
        vehicle's value (docs/tuning.md, "Composite costs"; needs ``objective``
        ``"normalised"``).
    training : TrainingSet
        The roads and plants every candidate is scored on (default the square
        road, nominal plant); a candidate costs ``training.size`` simulations.
    active_set : {"period", "sample"}
        The online training only (:mod:`tuning.online`): eq. (19) moves the
        centres of the rules active at ``kT - T``, read as the rules that fired
        at some sample of the previous training period (``period``, ``T`` = the
        3 s road period) or at the last sample before the update (``sample``,
        ``T`` = the 1 ms sample time; docs/tuning.md, "Online training").
    monotone : bool
        Keep each controller's output centres in the order of their sets, c1 <= c2 <= ...
        <= c7 (NB .. PB), so that a tuned controller reads as fuzzy rules in a set editor:
        every candidate's centres are sorted before it is simulated (a repair, so the
        search space stays the box of ``bounds``; with ``structure="antisymmetric"`` the
        sorted centres stay antisymmetric).  Off by default (the paper's search, every
        published result); not with ``fix_c4`` (a sort would move the pinned 0) nor the
        LQR (docs/tuning.md, "Monotone centres").
    """

    mode: str = "lockstep"
    n_food: int = DEFAULT_FOOD_SOURCES
    cycles: int = DEFAULT_CYCLES
    limit: float | None = None
    seed: int = 0
    onlooker: str = "roulette"
    update: str = "batch"
    bounds: tuple[float, float] = DEFAULT_BOUNDS
    fix_c4: bool = False
    objective: str = "normalised"
    periods: float = TRAINING_PERIODS
    symmetric: bool = False
    closed_loop: ClosedLoopSettings = field(default_factory=ClosedLoopSettings)
    controller: str = "abcf"
    lqr: LQRTuningSettings = field(default_factory=LQRTuningSettings)
    structure: str = "free"
    optimiser: str = "abc"
    cost: CostWeights = field(default_factory=CostWeights)
    training: TrainingSet = field(default_factory=TrainingSet)
    active_set: str = "period"
    monotone: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.cost, CostWeights) or not isinstance(self.training, TrainingSet):
            raise ValueError("cost must be a tuning.costs.CostWeights and training a "
                             "tuning.costs.TrainingSet")
        if self.composite and self.objective != "normalised":
            raise ValueError("a composite cost or training set is normalised by the passive "
                             "vehicle term by term: it needs objective 'normalised', got "
                             f"{self.objective!r}")
        require_choice("optimiser", self.optimiser, OPTIMISERS)
        require_choice("mode", self.mode, MODES)
        require_choice("controller", self.controller, CONTROLLERS)
        require_choice("structure", self.structure, STRUCTURES)
        require_choice("active_set", self.active_set, ACTIVE_SETS)
        if not isinstance(self.monotone, bool):
            raise ValueError(f"monotone must be True or False, got {self.monotone!r}")
        if self.monotone and (self.fix_c4 or self.controller == "lqr"):
            raise ValueError("monotone sorts each controller's seven output centres: not with "
                             "fix_c4 (the sort would move the pinned c4 = 0) nor with the LQR, "
                             "which has no centres")
        if self.controller == "lqr":
            if self.mode != "joint":
                raise ValueError(f"the LQR is tuned as one colony on the mean normalised ISE "
                                 f"(mode 'joint'), got mode {self.mode!r}")
            if self.fix_c4 or self.symmetric:
                raise ValueError("fix_c4 and symmetric are ABCF settings; the LQR has none")
            if self.closed_loop.actuator != "force":
                raise ValueError("the LQR drives the force actuator; got actuator "
                                 f"{self.closed_loop.actuator!r}")
            if self.structure != "free":
                raise ValueError(f"structure is an ABCF setting (of the output centres); the "
                                 f"LQR has none, got structure {self.structure!r}")
            if self.active_set != "period":
                raise ValueError(f"active_set is a setting of the ABCF's online training (eq. "
                                 f"19); the LQR has none, got active_set {self.active_set!r}")
        elif self.lqr != LQRTuningSettings():
            raise ValueError("the lqr settings (force bound, design model, weight bounds) apply "
                             "to controller 'lqr'; the ABCF's force is bounded by its centres "
                             "(bounds)")
        require_choice("objective", self.objective, OBJECTIVES)
        require_choice("onlooker", self.onlooker, ONLOOKER_SCHEMES)
        require_choice("update", self.update, UPDATE_MODES)
        require_int("n_food", self.n_food, MIN_FOOD_SOURCES, MAX_FOOD_SOURCES)
        require_int("cycles", self.cycles, 0, MAX_CYCLES)
        require_int("seed", self.seed, 0)
        if self.limit is not None:
            check_limit(self.limit)
        lo, hi = require_range("bounds", self.bounds, "N")
        if not math.isfinite(float(hi) - float(lo)):
            raise ValueError(f"bounds too wide: {hi:g} - ({lo:g}) N overflows")
        object.__setattr__(self, "bounds", (lo, hi))
        if self.fix_c4 and not lo <= 0.0 <= hi:
            raise ValueError(f"fix_c4 needs bounds that contain 0, got {lo:g} .. {hi:g} N")
        require_positive("periods", self.periods)
        if self.periods * TRAINING_STEPS_PER_PERIOD < 2.0 * (1.0 - 1e-12):
            raise ValueError(f"periods {self.periods:g} is shorter than two steps of the training "
                             f"road ({2.0 / TRAINING_STEPS_PER_PERIOD:.4g} periods, "
                             f"{2.0 * training_step():.4g} s)")
        if self.structure == "antisymmetric" and lo != -hi:
            raise ValueError(f"structure 'antisymmetric' (c7 = -c1 ...) needs bounds symmetric "
                             f"about 0, got {lo:g} .. {hi:g} N (or structure 'free')")

    @classmethod
    def main_job(cls, **changes: Any) -> "TuningSettings":
        """The setting of the main job, what ``python -m tuning.abc`` tunes by default.

        The paper's Table 2 (colony 40, 30 cycles, the 1 cm square road for
        three periods) with the structure of the paper's own Table 3: each
        controller's centres odd about ZE (``structure="antisymmetric"``) and
        the left and right controllers equal (``symmetric=True``), which
        measured better than the literal free, independent controllers over
        five seeds (docs/results.md). :meth:`literal` is the paper's setting
        taken literally.

        Parameters
        ----------
        **changes
            Other settings, as keywords of :class:`TuningSettings`.

        Returns
        -------
        TuningSettings
        """
        return cls(**{"structure": "antisymmetric", "symmetric": True, **changes})

    @classmethod
    def literal(cls, **changes: Any) -> "TuningSettings":
        """The paper's setting taken literally: five independent controllers with seven free
        centres each (the defaults of :class:`TuningSettings`).

        Parameters
        ----------
        **changes
            Other settings, as keywords of :class:`TuningSettings`.

        Returns
        -------
        TuningSettings
        """
        return cls(**changes)

    @property
    def groups(self) -> tuple[tuple[int, ...], ...]:
        """Controllers (0-based) tuned by each colony."""
        return SYMMETRIC_GROUPS if self.symmetric else tuple((k,) for k in range(N_CONTROLLERS))

    @property
    def free_centres(self) -> np.ndarray:
        """Indices (0-based) of the centres that ABC moves."""
        if self.structure == "antisymmetric":
            return np.arange(ZE_CENTRE)
        return np.array([k for k in range(N_CENTRES) if not (self.fix_c4 and k == ZE_CENTRE)])

    @property
    def mirrored_centres(self) -> np.ndarray:
        """Indices (0-based) set to minus the free centres (antisymmetric: c7, c6, c5), or none."""
        if self.structure == "antisymmetric":
            return N_CENTRES - 1 - self.free_centres
        return np.array([], dtype=int)

    def free_dim(self) -> int:
        """Dimension of the decision vector of one colony (LQR: its tuned weights).

        Returns
        -------
        int
            The number of free variables per colony.
        """
        return len(self.lqr.log_bounds) if self.controller == "lqr" else len(self.free_centres)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (the ``lqr`` entry only for an LQR run: an ABCF run's fingerprint
        holds no LQR settings).

        Returns
        -------
        dict
            The settings as JSON values, nested settings as dicts."""
        d = asdict(self)
        d["closed_loop"]["fuzzy"] = asdict(self.closed_loop.fuzzy)
        if self.controller == "lqr":
            d["lqr"] = {"force_bound": self.lqr.force_bound, "model": self.lqr.model,
                        "log_bounds": [list(r) for r in self.lqr.log_bounds]}
        else:
            del d["lqr"]
        if self.optimiser == "abc":  # ABC runs keep the fingerprints of earlier versions
            del d["optimiser"]
        if self.active_set == "period":  # so do the runs of the default active set
            del d["active_set"]
        if not self.monotone:  # and the runs without the monotone repair
            del d["monotone"]
        del d["cost"], d["training"]
        if self.cost != CostWeights():
            d["cost"] = self.cost.text
        if self.training != TrainingSet():
            d["training_set"] = self.training.to_dict()
        return d

    @property
    def composite(self) -> bool:
        """True when candidates are scored by :class:`tuning.costs.CompositeCost` (any cost
        or training set other than the paper's ISE on the square road)."""
        return self.cost != CostWeights() or self.training != TrainingSet()

    @property
    def budget(self) -> int:
        """Candidates of a run without scouts: FS + 2 FS x MCN (ABC adds one per cycle
        in which a colony scouts; the other optimisers spend exactly this); each costs
        ``training.size`` simulations."""
        return self.n_food * (1 + 2 * self.cycles)


def expand_centres(settings: TuningSettings, free: np.ndarray) -> np.ndarray:
    """The 5 x 7 centres [N] of free centres, in the settings' structure.

    Parameters
    ----------
    settings : TuningSettings
        Its groups (``symmetric``) and structure (free centres, mirrored ones).
    free : ndarray, shape (S, groups, n_free) or (S, groups * n_free)
        The decision vectors ABC moves (:meth:`TuningSettings.free_dim` per group).

    Returns
    -------
    ndarray, shape (S, 5, 7)
        Centres of the free ones; the others 0 (``fix_c4``) or mirrored
        (``antisymmetric``: ``c_{8-k} = -c_k``, ``c4 = 0``); with ``monotone``, each
        controller's seven sorted ascending (c1 <= ... <= c7).
    """
    groups, idx, mirror = settings.groups, settings.free_centres, settings.mirrored_centres
    free = np.asarray(free, float).reshape(-1, len(groups), len(idx))
    out = np.zeros((free.shape[0], N_CONTROLLERS, N_CENTRES))
    for g, members in enumerate(groups):
        for k in members:
            out[:, k, idx] = free[:, g]
            if mirror.size:
                out[:, k, mirror] = -free[:, g]
    if settings.monotone:
        out.sort(axis=-1)
    return out


TRAINING_MODES = ("offline", "online")
"""``offline``: every candidate on a fresh run from rest (:func:`tuning.tune.tune`);
``online``: the paper's eq. 19, one continuing simulation, one period per candidate
(:mod:`tuning.online`)."""


def check_training(settings: TuningSettings, training: str = "offline", *,
                   resume: bool = False) -> None:
    """Refuse settings the training mode cannot run.

    The online training (eq. 19, :func:`tuning.online.tune_online`) moves the
    ABCF centres by the bee colony and scores each candidate on the next
    period of one continuing run of the square road: it takes neither another
    optimiser, nor a composite cost or training set, nor the LQR. Only ABC
    runs are checkpointed, so only they can be resumed. The offline training
    moves every centre, so its ``active_set`` is the default ``"period"``.

    Parameters
    ----------
    settings : TuningSettings
        The run's settings.
    training : {"offline", "online"}
        Every candidate on a fresh run (``offline``) or the paper's online training (``online``).
    resume : bool
        Whether the run continues from a checkpoint.

    Raises
    ------
    ValueError
        An unknown mode, or settings the mode does not take (naming them).
    """
    require_choice("training", training, TRAINING_MODES)
    if resume and settings.optimiser != "abc":
        raise ValueError(f"cannot resume: only ABC runs are checkpointed; optimiser "
                         f"{settings.optimiser!r} keeps no state to continue from (rerun)")
    if training != "online":
        if settings.active_set != "period":
            raise ValueError(f"active_set {settings.active_set!r} is a setting of the online "
                             f"training (eq. 19); the {training} training moves every centre "
                             f"(keep active_set 'period' or train online)")
        return
    if settings.controller != "abcf":
        raise ValueError(f"the online training (eq. 19) adapts the ABCF centres; controller "
                         f"{settings.controller!r} is trained offline only")
    if settings.monotone:
        raise ValueError("monotone centres work offline only: eq. 19 moves only the active "
                         "rules' centres, which keeps no order between them")
    if settings.optimiser != "abc":
        raise ValueError(f"the online training (eq. 19) moves the centres by the bee colony; "
                         f"optimiser {settings.optimiser!r} works offline only")
    if settings.composite:
        raise ValueError(f"the online training scores each candidate on the next period of one "
                         f"continuing run (eq. 19): composite costs and training sets (here cost "
                         f"{settings.cost.text!r}, roads {', '.join(settings.training.roads)}, "
                         f"robust {settings.training.robust}) work offline only")
