"""The vehicles compared in the analysis: passive, ABCF and LQR.

A :class:`Contender` names a plant configuration and its feedback law; it
builds the compiled :class:`model.simulation.Simulator` (trajectories) and
:class:`model.batch.BatchCostRunner` (batched costs) for it. The ABCF
centres come from an ``abc_result.json`` written by ``python -m tuning.abc``
(read by :func:`tuning.results.read_result`), or from the paper's Table 3.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import casadi as ca
import numpy as np

from model.batch import BatchCostRunner
from model.compiled import CompileOptions
from model.dynamics import build_plant
from model.cli import DEFAULT_WORKERS
from model.feedback import CONTROLLED_POINTS
from model.integrator import Controller
from model.simulation import Simulator
from fuzzy.abcf import TABLE3, ClosedLoopSettings, abcf_controller, pack_theta

__all__ = ["Contender", "passive", "abcf", "lqr"]


@dataclass(frozen=True)
class Contender:
    """One vehicle of a comparison.

    Attributes
    ----------
    name : str
        Label in tables and legends ("passive", "ABCF", "LQR").
    active : bool
    controller : Controller or None
        Feedback law on the measurements with its parameters as the default
        ``theta`` (None: passive, or open loop).
    actuator, valve_lag, compensation
        Plant options (see :func:`model.dynamics.build_plant`).
    info : dict
        Provenance for result files (source of the centres, LQR weights...).
    """

    name: str
    active: bool
    controller: Controller | None = None
    actuator: str = "force"
    valve_lag: bool = False
    compensation: bool = True
    info: dict = field(default_factory=dict)

    def simulator(self, compile: CompileOptions | None = None, outputs: bool = True) -> Simulator:
        """Compiled simulator of this contender (trajectories)."""
        return Simulator(self.active, self.actuator, self.valve_lag, self.compensation,
                         self.controller, compile, outputs=outputs)

    def cost_runner(self, signals: tuple[str, ...] = CONTROLLED_POINTS,
                    workers: int = DEFAULT_WORKERS,
                    compile: CompileOptions | None = None) -> BatchCostRunner:
        """Batched cost runs integrating the squares of named measurements."""
        plant = build_plant(self.active, self.actuator, self.valve_lag, self.compensation)
        m = ca.SX.sym("m", len(plant.measurement_names))
        s = ca.vertcat(*[m[plant.measurement_index(n)] for n in signals])
        tag = self.name.lower().replace(" ", "_")
        return BatchCostRunner(plant, ca.Function(f"signals_{tag}", [m], [s]), self.controller,
                               workers=workers, compile=compile, name=f"cost_{tag}")


def passive() -> Contender:
    """The passive vehicle: springs and dampers, no actuator.

    Returns
    -------
    Contender
        Named ``"passive"``.
    """
    return Contender("passive", active=False, info={"source": "passive plant"})


def abcf(centres: np.ndarray | None = None, settings: ClosedLoopSettings | None = None,
         source: str = "paper Table 3") -> Contender:
    """Five fuzzy controllers with given output centres (default: the paper's Table 3).

    Parameters
    ----------
    centres : ndarray, shape (5, 7), optional
        Output centres [N], controller by controller.
    settings : ClosedLoopSettings, optional
    source : str
        Where the centres come from, for result files.

    Returns
    -------
    Contender
        Named ``"ABCF"``, the force actuator of ``settings``.
    """
    settings = settings or ClosedLoopSettings()
    centres = TABLE3 if centres is None else np.asarray(centres, float)
    plant = settings.plant()
    ctrl = replace(abcf_controller(plant, settings),
                   theta=tuple(pack_theta(centres, settings.gains())))
    return Contender("ABCF", True, ctrl, settings.actuator, settings.valve_lag,
                     settings.compensation,
                     info={"source": source, "centres": centres.tolist(),
                           "gain_e": settings.gain_e, "gain_de": settings.gain_de,
                           "fuzzy": vars(settings.fuzzy).copy()})


def lqr(design: Any = None, parameters: Any = None) -> Contender:
    """LQR state feedback designed on the linearised active plant (:mod:`analysis.lqr`).

    Parameters
    ----------
    design : LQRDesign, optional
        Default: :func:`analysis.lqr.design_lqr` for ``parameters``.
    parameters : Parameters, optional
        Nominal parameters of the default design (default: the paper's).

    Returns
    -------
    Contender
        Named ``"LQR"``, force actuator.
    """
    from . import lqr as lqr_module
    design = design if design is not None else lqr_module.design_lqr(parameters)
    ctrl = lqr_module.lqr_controller(design)
    return Contender("LQR", True, ctrl, "force",
                     info={"source": "analysis.lqr", "weights": design.weights_dict()})
