"""The compiled ABCF closed loop on the training road, scoring candidate centres.

The controller itself (the five Mamdani controllers wired to the plant, its
parameter vector and the paper's Table 3) is :mod:`model.controllers.abcf`.
:class:`TrainingLoop` evaluates batches of candidate centres on a thread pool
of compiled, GIL-free buffered calls (:class:`model.compute.batch.BatchCostRunner`)
and returns each controller's ISE; :meth:`TrainingLoop.simulate` gives the
full trajectories of one candidate.
"""

from __future__ import annotations

from functools import cached_property

import casadi as ca
import numpy as np

from model.controllers.abcf import (CONTROLLED_POINTS, N_CENTRES, N_CONTROLLERS, ClosedLoopSettings,
                                    abcf_controller, pack_theta)
from model.compute.batch import BatchCostRunner, CostBatch
from model.compute.batch import DEFAULT_WORKERS
from model.compute.compiled import CompileOptions
from model.feedback import controlled_signals
from model.integrator import CHUNK_STEPS
from model.parameters import Parameters
from model.roads.profile import RoadProfile
from model.roads.profiles import training_road
from model.simulation import SimulationResult, Simulator

__all__ = ["PassiveReference", "TrainingLoop"]


class PassiveReference:
    """The passive vehicle on a training loop's road: the reference of the normalised ISE.

    Mixed into :class:`TrainingLoop` and :class:`tuning.lqr_loop.LQRTrainingLoop`, which
    set ``road``, ``parameters`` and ``compile_options``.
    """

    road: RoadProfile
    parameters: Parameters
    compile_options: CompileOptions | None

    def passive_ise(self) -> np.ndarray:
        """ISE of the five controlled outputs of the passive vehicle on the training road.

        Returns
        -------
        ndarray, shape (5,)
            The ISE of each controlled output [m^2 s].
        """
        res = self.passive_response()
        return np.array([res.metrics([n])[n]["ise"] for n in CONTROLLED_POINTS])

    def passive_response(self) -> SimulationResult:
        """Trajectories of the passive vehicle on the training road (computed once).

        Returns
        -------
        SimulationResult
            The passive run.
        """
        return self._passive_result

    @cached_property
    def _passive_result(self) -> SimulationResult:
        return Simulator(active=False, compile=self.compile_options).run(self.road, self.parameters)


class TrainingLoop(PassiveReference):
    """Compiled closed loop that scores candidate centres by each controller's ISE.

    Parameters
    ----------
    settings : ClosedLoopSettings
        How the controllers close the loop (default :class:`ClosedLoopSettings`).
    road : RoadProfile, optional
        Training road (default :func:`training_road`).
    parameters : Parameters, optional
        Plant parameters (default the paper's).
    workers : int
        Threads used for a batch of candidates (:class:`model.compute.batch.BatchCostRunner`).
    compile : CompileOptions, optional
        How the plant and the batch kernel are compiled (default :class:`CompileOptions`).
    chunk_steps : int
        Steps per compiled chunk of the cost integration.
    """

    def __init__(self, settings: ClosedLoopSettings | None = None,
                 road: RoadProfile | None = None, parameters: Parameters | None = None,
                 workers: int = DEFAULT_WORKERS, compile: CompileOptions | None = None,
                 chunk_steps: int = CHUNK_STEPS) -> None:
        self.settings = settings or ClosedLoopSettings()
        self.road = road or training_road()
        self.parameters = parameters or Parameters()
        self.compile_options = compile
        self.plant = self.settings.plant()
        self.controller = abcf_controller(self.plant, self.settings)
        m = ca.SX.sym("m", len(self.plant.measurement_names))
        z, _ = controlled_signals(self.plant, m)
        self.runner = BatchCostRunner(self.plant, ca.Function("abcf_errors", [m], [-z]),
                                      self.controller, workers=workers, compile=compile,
                                      chunk_steps=chunk_steps, name="abcf_cost")
        self._gains = self.settings.gains()

    def theta(self, centres: np.ndarray) -> np.ndarray:
        """Controller parameters for centres of shape (5, 7) [N].

        Parameters
        ----------
        centres : ndarray, shape (5, 7)
            Output centres of the five controllers [N].

        Returns
        -------
        ndarray
            The parameter vector of the closed loop (:func:`model.controllers.abcf.pack_theta`, with
            the loop's gains).
        """
        return pack_theta(centres, self._gains)

    def costs(self, centres: np.ndarray) -> CostBatch:
        """Score candidates on the training road.

        Parameters
        ----------
        centres : ndarray, shape (n, 5, 7) or (5, 7)
            Output centres [N] of the five controllers for each candidate.

        Returns
        -------
        CostBatch
            ISE and peak of each controller's error, one row per candidate.
        """
        centres = np.asarray(centres, float)
        if centres.ndim == 2:
            centres = centres[None]
        if centres.ndim != 3 or centres.shape[1:] != (N_CONTROLLERS, N_CENTRES):
            raise ValueError(f"centres must have shape (n, {N_CONTROLLERS}, {N_CENTRES}), "
                             f"got {centres.shape}")
        if not np.all(np.isfinite(centres)):
            raise ValueError("centres contain NaN or inf")
        theta = np.array([self.theta(c) for c in centres])
        return self.runner.run(self.road, self.parameters, theta)


    def simulate(self, centres: np.ndarray, road: RoadProfile | None = None,
                 parameters: Parameters | None = None, **run_kwargs) -> SimulationResult:
        """Full trajectories of the closed loop with the given centres (5, 7) [N].

        Parameters
        ----------
        centres : ndarray, shape (5, 7)
            Output centres of the five controllers [N].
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
        """
        return self.simulator.run(road or self.road, parameters or self.parameters,
                                   theta=self.theta(centres), **run_kwargs)

    @cached_property
    def simulator(self) -> Simulator:
        """The compiled ABCF closed loop with full trajectories (centres as ``theta``)."""
        s = self.settings
        return Simulator(True, s.actuator, s.valve_lag, s.compensation, self.controller,
                         self.compile_options)
