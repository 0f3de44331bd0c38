"""The compiled LQR closed loop on the training road, scoring candidate weightings.

``python -m tuning.abc --controller lqr`` tunes the LQR of :mod:`model.controllers.lqr`
with the same ABC, objective and budget as the ABCF (docs/tuning.md, "Tuning
the LQR"). A candidate is a vector of ``log10`` largest acceptable values
(Bryson's rule, :class:`model.controllers.lqr_weights.LQRWeights`) of the signals in
:data:`LQR_TUNED_WEIGHTS`; :class:`LQRTrainingLoop` designs each candidate's
gain on the linearised plant (:class:`model.controllers.lqr.LQRDesigner`, one Riccati
solution, no new linearisation), passes it as the run-time parameter
``theta`` of one compiled closed loop, and integrates the ISE of the five
controlled points on the training road in batches
(:class:`model.compute.batch.BatchCostRunner`), exactly as the ABCF candidates are.

A design that is not stable on the nominal plant (no stabilising Riccati
solution, or a pole of the full 21-state linearised plant, friction
included, with a non-negative real part) is not simulated: its cost is
``inf`` and it is counted as a diverged run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import casadi as ca
import numpy as np

from model.compute.batch import BatchCostRunner, CostBatch
from model.compute.batch import DEFAULT_WORKERS
from model.compute.compiled import CompileOptions
from model.dynamics import build_plant
from model.feedback import CONTROLLED_POINTS, controlled_signals
from model.integrator import CHUNK_STEPS
from model.controllers.lqr import (DEFAULT_FORCE_BOUND, DESIGN_MODELS, LQRDesign, LQRDesigner,
                                   is_stable, lqr_controller)
from model.controllers.lqr_weights import LQRWeights
from model.parameters import Parameters
from model.roads.profile import RoadProfile
from model.roads.profiles import training_road
from model.simulation import SimulationResult, Simulator
from model.workbench.validation import require_choice, require_real

from tuning.closed_loop import PassiveReference

__all__ = ["LQR_TUNED_WEIGHTS", "DEFAULT_LOG_BOUNDS", "LQRTuningSettings", "LQRTrainingLoop",
           "LQRCosts"]

LQR_TUNED_WEIGHTS = ("heave", "pitch", "roll", "seat", "acc_body", "seat_acc", "travel", "tyre",
                     "force")
"""Fields of :class:`model.controllers.lqr_weights.LQRWeights` that ABC tunes (the others keep their defaults)."""

DEFAULT_LOG_BOUNDS = (
    ("heave", -4.0, 0.0),      # 0.1 mm .. 1 m
    ("pitch", -4.0, 0.0),      # 0.1 mrad .. 1 rad
    ("roll", -4.0, 0.0),
    ("seat", -4.0, 0.0),       # 0.1 mm .. 1 m
    ("acc_body", -2.0, 2.0),   # 0.01 .. 100 m/s^2
    ("seat_acc", -2.0, 2.0),
    ("travel", -3.0, 0.0),     # 1 mm .. 1 m
    ("tyre", -3.0, 0.0),       # 1 mm .. 1 m
    ("force", 1.0, 5.0),       # 10 N .. 100 kN
)
"""``(weight, lo, hi)``: bounds of ``log10`` of each tuned largest acceptable value (SI
units: m, rad, m/s^2, N). Four decades around the Bryson defaults of docs/lqr.md
(0.01 m, 0.01 rad, 1 m/s^2, 0.05 m, 0.01 m, 1000 N), each default inside its range."""



@dataclass(frozen=True)
class LQRTuningSettings:
    """What the LQR tuning designs and how far its weights may move.

    Parameters
    ----------
    force_bound : float
        Saturation of the commanded forces [N] in the training runs (and in
        the comparisons of the result), at most ``A_p P_s``.
    model : {"reduced", "full"}
        Design model (:func:`model.controllers.lqr.design_model`).
    log_bounds : tuple of (str, float, float)
        ``(weight, lo, hi)`` bounds of ``log10`` of each tuned largest
        acceptable value; the names are fields of
        :class:`model.controllers.lqr_weights.LQRWeights`, in the order of the decision vector.
    """

    force_bound: float = DEFAULT_FORCE_BOUND
    model: str = "reduced"
    log_bounds: tuple[tuple[str, float, float], ...] = DEFAULT_LOG_BOUNDS

    def __post_init__(self) -> None:
        fb = require_real("force_bound", self.force_bound)
        if not (math.isfinite(fb) and fb > 0):
            raise ValueError(f"force_bound must be a positive finite force, got {fb:g} N")
        object.__setattr__(self, "force_bound", fb)
        require_choice("model", self.model, DESIGN_MODELS)
        rows = []
        valid = {f for f in LQRWeights.__dataclass_fields__ if f != "outputs"}
        for row in self.log_bounds:
            if len(row) != 3 or row[0] not in valid:
                raise ValueError(f"log_bounds entries must be (weight, lo, hi) with a weight "
                                 f"among {sorted(valid)}, got {row!r}")
            lo, hi = require_real(f"log_bounds[{row[0]}] lo", row[1]), \
                require_real(f"log_bounds[{row[0]}] hi", row[2])
            if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi and abs(lo) < 300
                    and abs(hi) < 300):
                raise ValueError(f"log_bounds[{row[0]}] must be finite with lo < hi, "
                                 f"got {lo:g} .. {hi:g}")
            rows.append((str(row[0]), lo, hi))
        names = [r[0] for r in rows]
        if not rows or len(set(names)) != len(names):
            raise ValueError(f"log_bounds must name each weight once, got {names}")
        object.__setattr__(self, "log_bounds", tuple(rows))

    @property
    def names(self) -> tuple[str, ...]:
        """The tuned weights, in the order of the decision vector."""
        return tuple(r[0] for r in self.log_bounds)

    @property
    def bounds(self) -> np.ndarray:
        """(n, 2) bounds of the decision vector [log10 of the SI unit]."""
        return np.array([[r[1], r[2]] for r in self.log_bounds], float)

    def weights(self, x: np.ndarray) -> LQRWeights:
        """The :class:`model.controllers.lqr_weights.LQRWeights` of a decision vector ``x`` (log10 values).

        Parameters
        ----------
        x : ndarray
            The decision vector, one entry per name of :attr:`names` [log10 of the SI unit].

        Returns
        -------
        LQRWeights
            The weights (10 ** x), the others at their defaults.
        """
        x = np.asarray(x, float).ravel()
        if x.size != len(self.log_bounds):
            raise ValueError(f"an LQR candidate has {len(self.log_bounds)} entries, got {x.size}")
        return LQRWeights(**{n: float(10.0 ** v) for n, v in zip(self.names, x)})

    def vector(self, weights: LQRWeights) -> np.ndarray:
        """The decision vector (log10 values) of ``weights``.

        Parameters
        ----------
        weights : LQRWeights
            The weights.

        Returns
        -------
        ndarray
            log10 of the tuned weights, in the order of :attr:`names`.
        """
        return np.array([math.log10(getattr(weights, n)) for n in self.names])


@dataclass(frozen=True)
class LQRCosts:
    """Costs of a batch of LQR candidates.

    Attributes
    ----------
    batch : CostBatch
        Of the candidates simulated (stable designs), one row per candidate
        with ``inf`` ISE and ``diverged`` set for the unstable ones.
    unstable : ndarray of bool
        Designs refused before simulation (no Riccati solution, or a pole of
        the nominal full plant in the closed right half-plane).
    """

    batch: CostBatch
    unstable: np.ndarray


class LQRTrainingLoop(PassiveReference):
    """Compiled LQR closed loop that scores candidate weightings by each point's ISE.

    Parameters
    ----------
    settings : LQRTuningSettings, optional
        The decision variables and the force bound (default :class:`LQRTuningSettings`).
    road : RoadProfile, optional
        Training road (default :func:`model.roads.profiles.training_road`).
    parameters : Parameters, optional
        Plant parameters of the runs and nominal parameters of the designs.
    workers : int
        Threads used for a batch of candidates.
    compile : CompileOptions, optional
        How the plant and the batch kernel are compiled.
    chunk_steps : int
        Steps per compiled chunk of the cost integration.
    """

    def __init__(self, settings: LQRTuningSettings | None = None,
                 road: RoadProfile | None = None, parameters: Parameters | None = None,
                 workers: int = DEFAULT_WORKERS, compile: CompileOptions | None = None,
                 chunk_steps: int = CHUNK_STEPS) -> None:
        self.settings = settings or LQRTuningSettings()
        self.road = road or training_road()
        self.parameters = parameters or Parameters()
        self.compile_options = compile
        self.designer = LQRDesigner(self.parameters, self.settings.model)
        self.reference = self.designer.design(LQRWeights())
        self.controller = lqr_controller(self.reference, "lqr_tuned",
                                         force_bound=self.settings.force_bound)
        self.plant = build_plant(True, "force")
        m = ca.SX.sym("m", len(self.plant.measurement_names))
        z, _ = controlled_signals(self.plant, m)
        self.runner = BatchCostRunner(self.plant, ca.Function("lqr_errors", [m], [-z]),
                                      self.controller, workers=workers, compile=compile,
                                      chunk_steps=chunk_steps, name="lqr_cost")

    def design(self, candidate: np.ndarray | LQRWeights) -> LQRDesign | None:
        """The design of a candidate (log10 vector or weights), or None when not stable.

        Parameters
        ----------
        candidate : ndarray or LQRWeights
            A decision vector (log10 of the weights in their SI units) or the weights.

        Returns
        -------
        LQRDesign or None
            The design on the nominal parameters; None when it is not stable.
        """
        weights = candidate if isinstance(candidate, LQRWeights) \
            else self.settings.weights(candidate)
        try:
            design = self.designer.design(weights)
        except ValueError:
            return None
        return design if is_stable(self.designer.closed_loop_poles(design)) else None

    def theta(self, candidate: np.ndarray | LQRWeights) -> np.ndarray | None:
        """The gain ``K`` flattened row by row, or None for an unstable design.

        Parameters
        ----------
        candidate : ndarray or LQRWeights
            A decision vector (log10 of the weights in their SI units) or the weights.

        Returns
        -------
        ndarray or None
            The controller parameters of the closed loop.
        """
        d = self.design(candidate)
        return None if d is None else d.K.ravel().copy()

    def costs(self, candidates: np.ndarray) -> LQRCosts:
        """Score candidates (shape (n, len(log_bounds)), log10 values) on the training road.

        Parameters
        ----------
        candidates : ndarray, shape (n, len(log_bounds))
            Decision vectors [log10 of the SI unit].

        Returns
        -------
        LQRCosts
            ISE and peak of each controlled point per candidate, ``inf`` for the unstable designs.
        """
        X = np.atleast_2d(np.asarray(candidates, float))
        if X.shape[1] != len(self.settings.log_bounds) or not np.all(np.isfinite(X)):
            raise ValueError(f"LQR candidates must be finite, shape (n, "
                             f"{len(self.settings.log_bounds)}), got {X.shape}")
        thetas = [self.theta(x) for x in X]
        unstable = np.array([t is None for t in thetas], bool)
        n, k = X.shape[0], len(CONTROLLED_POINTS)
        ise, peak = np.full((n, k), np.inf), np.zeros((n, k))
        ratio, sat, clamp = np.zeros(n), np.zeros(n), np.zeros(n)
        relief, stop, airborne = np.zeros(n), np.zeros(n), np.zeros(n)
        diverged = unstable.copy()
        ok = np.flatnonzero(~unstable)
        if ok.size:
            b = self.runner.run(self.road, self.parameters, np.array([thetas[i] for i in ok]))
            ise[ok], peak[ok], ratio[ok] = b.ise, b.peak, b.pressure_ratio
            sat[ok], clamp[ok] = b.saturated_steps, b.clamped_steps
            relief[ok], stop[ok], airborne[ok] = b.relief_steps, b.stop_steps, b.airborne_steps
            diverged[ok] = b.diverged
        batch = CostBatch(ise=ise, peak=peak, pressure_ratio=ratio, saturated_steps=sat,
                          clamped_steps=clamp, diverged=diverged, relief_steps=relief,
                          stop_steps=stop, airborne_steps=airborne)
        return LQRCosts(batch, unstable)


    def simulate(self, candidate: np.ndarray | LQRWeights, road: RoadProfile | None = None,
                 parameters: Parameters | None = None, **run_kwargs) -> SimulationResult:
        """Full trajectories of the closed loop of one candidate (log10 vector or weights).

        Parameters
        ----------
        candidate : ndarray or LQRWeights
            A decision vector (log10 of the weights in their SI units) or the weights.
        road : RoadProfile, optional
            The road (default the training road).
        parameters : Parameters, optional
            Plant parameters (default the loop's).
        **run_kwargs
            Passed to :meth:`model.simulation.Simulator.run`.

        Returns
        -------
        SimulationResult
            The closed-loop run.

        Raises
        ------
        model.simulation.SimulationError
            For a design that is not stable on the nominal plant.
        """
        from model.simulation import SimulationError
        theta = self.theta(candidate)
        if theta is None:
            raise SimulationError("the LQR design of these weights is not stable on the "
                                  "nominal plant", 0.0, "")
        return self.simulator.run(road or self.road, parameters or self.parameters,
                                   theta=theta, **run_kwargs)

    @cached_property
    def simulator(self) -> Simulator:
        """The compiled LQR closed loop with full trajectories (gain as ``theta``)."""
        return Simulator(True, "force", controller=self.controller, compile=self.compile_options)
