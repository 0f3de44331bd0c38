"""The vehicles compared in the analysis: passive, ABCF and LQR.

A :class:`Contender` names a plant configuration and its feedback law; it
builds the compiled :class:`model.simulation.Simulator` (trajectories) and
:class:`model.compute.batch.BatchCostRunner` (batched costs) for it. The ABCF
centres come from an ``abc_result.json`` written by ``python -m tuning.abc``
(read by :func:`tuning.results.read_result`), or from the paper's Table 3;
a tuned LQR from one written by ``python -m tuning.abc --controller lqr``
(:func:`tuning.results.read_lqr_result`), the hand-set Bryson LQR otherwise.

Equal authority (docs/comparison.md): every controller's commanded forces
can be limited to one bound (:func:`bounded`; default
:data:`model.controllers.lqr.DEFAULT_FORCE_BOUND`, the ABCF centre bound). Start at
rest: :func:`rest_state` is a contender's own equilibrium on a flat road,
force bias included, from which the comparisons start. The contenders of a
comparison, from result files or the paper, are made by
:func:`analysis.comparison.lineup.default_contenders`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from typing import Any

import casadi as ca
import numpy as np

from model.compute.batch import BatchCostRunner
from model.compute.compiled import CompileOptions
from model.dynamics import build_plant
from model.compute.batch import DEFAULT_WORKERS
from model.feedback import CONTROLLED_POINTS
from model.integrator import Controller
from model.laws import as_controller
from model.simulation import Simulator
from model.controllers.abcf import TABLE3, ClosedLoopSettings, abcf_controller, pack_theta

__all__ = ["Contender", "passive", "abcf", "lqr", "tuned_lqr", "bounded", "rest_state",
           "REST_TOLERANCE", "MAX_REST_TIME"]

REST_TOLERANCE = 1e-10
"""A state is at rest when no state moves by more than this over the last second of a flat
road (m, rad, m/s, rad/s, MPa)."""
MAX_REST_TIME = 60.0
"""Longest flat road [s] :func:`rest_state` simulates before it gives up."""


@dataclass(frozen=True)
class Contender:
    """One vehicle of a comparison.

    Attributes
    ----------
    name : str
        Label in tables and legends ("passive", "ABCF", "LQR").
    active : bool
        Whether the plant has the hydraulic actuators (False: the passive vehicle).
    controller : Controller or None
        Feedback law on the measurements with its parameters as the default
        ``theta`` (None: passive, or open loop); a law of another form (a
        ``casadi.Function``, a static python-control system, a Python function) is
        wrapped by :func:`model.laws.as_controller` for the contender's plant.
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

    def __post_init__(self) -> None:
        if self.controller is not None and not isinstance(self.controller, Controller):
            plant = build_plant(self.active, self.actuator, self.valve_lag, self.compensation)
            object.__setattr__(self, "controller", as_controller(self.controller, plant))

    def simulator(self, compile: CompileOptions | None = None, outputs: bool = True) -> Simulator:
        """Compiled simulator of this contender (trajectories).

        Parameters
        ----------
        compile : CompileOptions, optional
            Compiler, cache, kernel and arithmetic (default :class:`CompileOptions`);
            ``CompileOptions(enabled=False)`` runs on CasADi's virtual machine.
        outputs : bool
            Record the named outputs at every step (default); ``False`` records
            only the states (:class:`model.simulation.Simulator`).

        Returns
        -------
        Simulator
            The plant of this contender with its controller.
        """
        return Simulator(self.active, self.actuator, self.valve_lag, self.compensation,
                         self.controller, compile, outputs=outputs)

    def cost_runner(self, signals: tuple[str, ...] = CONTROLLED_POINTS,
                    workers: int = DEFAULT_WORKERS,
                    compile: CompileOptions | None = None) -> BatchCostRunner:
        """Batched cost runs integrating the squares of named measurements.

        Parameters
        ----------
        signals : tuple of str
            Measurements whose squares are integrated (default the five
            controlled points, :data:`model.feedback.CONTROLLED_POINTS`).
        workers : int
            Threads for a batch.
        compile : CompileOptions, optional
            Compiler, cache, kernel and arithmetic (default :class:`CompileOptions`);
            ``CompileOptions(enabled=False)`` runs on CasADi's virtual machine.

        Returns
        -------
        BatchCostRunner
            Runs of this contender's plant and controller, one cost per
            signal.
        """
        plant = build_plant(self.active, self.actuator, self.valve_lag, self.compensation)
        m = ca.SX.sym("m", len(plant.measurement_names))
        s = ca.vertcat(*[m[plant.measurement_index(n)] for n in signals])
        # a C identifier (CasADi refuses "-", "__" ...): "LQR-Bryson" -> "lqr_bryson"
        tag = "_".join(re.findall(r"[a-z0-9]+", self.name.lower())) or "contender"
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


def bounded(controller: Controller, bound: float | None) -> Controller:
    """A controller whose commanded forces are clipped to ``+-bound`` [N] (None: unchanged).

    The parameters ``theta`` and their default are the wrapped controller's;
    inside the bound the output is the controller's own, bit for bit.

    Parameters
    ----------
    controller : Controller
        The feedback law to bound.
    bound : float or None
        Largest commanded force [N].

    Returns
    -------
    Controller
        Named ``<name>_bounded`` (``controller`` itself for ``bound=None``).
    """
    if bound is None:
        return controller
    bound = float(bound)
    if not (np.isfinite(bound) and bound > 0):
        raise ValueError(f"force bound must be a positive finite force, got {bound:g} N")
    law = controller.law
    m = ca.SX.sym("m", law.size1_in(0))
    th = ca.SX.sym("theta", law.size1_in(1))
    u = ca.fmin(ca.fmax(law(m, th), -bound), bound)
    name = f"{controller.name}_bounded"
    return replace(controller, law=ca.Function(name, [m, th], [u], ["m", "theta"], ["F_d"]),
                   name=name)


def abcf(centres: np.ndarray | None = None, settings: ClosedLoopSettings | None = None,
         source: str = "paper Table 3", force_bound: float | None = None) -> Contender:
    """Five fuzzy controllers with given output centres (default: the paper's Table 3).

    Parameters
    ----------
    centres : ndarray, shape (5, 7), optional
        Output centres [N], controller by controller.
    settings : ClosedLoopSettings, optional
        Actuator, input gains and fuzzy settings (default :class:`ClosedLoopSettings`).
    source : str
        Where the centres come from, for result files.
    force_bound : float, optional
        Clip the commanded forces to ``+-force_bound`` [N] (:func:`bounded`;
        with the force actuator only: a valve reading's output is not a force).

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
    if settings.actuator == "force":
        ctrl = bounded(ctrl, force_bound)
    else:
        force_bound = None
    return Contender("ABCF", True, ctrl, settings.actuator, settings.valve_lag,
                     settings.compensation,
                     info={"source": source, "centres": centres.tolist(),
                           "gain_e": settings.gain_e, "gain_de": settings.gain_de,
                           "fuzzy": vars(settings.fuzzy).copy(), "force_bound_N": force_bound})


def lqr(design: Any = None, parameters: Any = None, force_bound: float | None = None,
        name: str = "LQR", source: str = "model.controllers.lqr (Bryson weights of docs/lqr.md)"
        ) -> Contender:
    """LQR state feedback designed on the linearised active plant (:mod:`model.controllers.lqr`).

    Parameters
    ----------
    design : LQRDesign, optional
        Default: :func:`model.controllers.lqr.design_lqr` for ``parameters``.
    parameters : Parameters, optional
        Nominal parameters of the default design (default: the paper's).
    force_bound : float, optional
        Saturation of the commanded forces [N] (default ``A_p P_s``).
    name : str
        Label ("LQR"; "LQR-Bryson" for the hand-set reference beside a tuned one).
    source : str
        Where the weights come from, for result files.

    Returns
    -------
    Contender
        Force actuator.
    """
    from model.controllers import lqr as lqr_module
    design = design if design is not None else lqr_module.design_lqr(parameters)
    tag = "lqr" if name == "LQR" else name.lower().replace("-", "_").replace(" ", "_")
    ctrl = lqr_module.lqr_controller(design, tag, force_bound=force_bound)
    return Contender(name, True, ctrl, "force",
                     info={"source": source, "weights": design.weights_dict(),
                           "force_bound_N": force_bound})


def rest_state(contender: Contender, parameters: Any = None, dt: float = 1e-3,
               simulator: Simulator | None = None, tolerance: float = REST_TOLERANCE,
               max_time: float = MAX_REST_TIME) -> np.ndarray:
    """The contender's own equilibrium on a flat road, its force bias included.

    Simulates the contender on a flat road from the zero state, one second at
    a time, until no state moves by more than ``tolerance`` over a second. A
    passive vehicle and an LQR are at rest at the zero state; an ABCF whose
    ZE centre ``c4`` is not 0 commands a constant force at zero error and
    settles elsewhere.

    Parameters
    ----------
    contender : Contender
        The vehicle to settle.
    parameters : Parameters, optional
        Plant parameters (default: the paper's).
    dt : float
        Step [s] (an equilibrium of the plant is one of the RK4 map for every step).
    simulator : Simulator, optional
        The contender's compiled simulator (default: built).
    tolerance : float
        See :data:`REST_TOLERANCE`.
    max_time : float
        Longest flat road [s].

    Returns
    -------
    ndarray, shape (nx,)
        The state at rest (pressures in MPa).

    Raises
    ------
    ValueError
        When the contender does not settle within ``max_time`` (a limit cycle
        or a drift), naming it.
    """
    from model.roads.profile import RoadProfile, time_grid

    sim = simulator if simulator is not None else contender.simulator(outputs=False)
    t = time_grid(1.0, dt)
    flat = RoadProfile(t, np.zeros((t.size, 4)), np.zeros((t.size, 4)), "flat")
    x = None
    moved = np.inf
    for _ in range(max(1, int(np.ceil(max_time)))):
        res = sim.run(flat, parameters, x0=x)
        x_new = np.asarray(res.states[-1], float)
        moved = float(np.max(np.abs(res.states - x_new)))
        x = x_new
        if moved <= tolerance:
            return x
    raise ValueError(f"{contender.name} does not come to rest on a flat road within "
                     f"{max_time:g} s (its states still move by {moved:.3g} in a second)")


def tuned_lqr(result: Any, parameters: Any, force_bound: float | None, source: str,
              name: str = "LQR") -> Contender:
    """The LQR of a tuned result (:class:`tuning.results.LqrResult`), designed for ``parameters``.

    Parameters
    ----------
    result : LqrResult
        From :func:`tuning.results.read_lqr_result`.
    parameters : Parameters
        The comparison's plant: the gain is re-designed from the tuned
        weights for it (:func:`model.controllers.lqr.design_lqr`, the result's design model).
    force_bound : float or None
        Clip of the commanded forces [N]; a bound other than the training
        one gets an ``info["note"]``.
    source : str
        Where the weights come from, for result files.
    name : str
        Label ("LQR"; "LQR s<N>" for a seed of a seeds folder).

    Returns
    -------
    Contender
    """
    from model.controllers.lqr import design_lqr

    design = design_lqr(parameters, result.weights, model=result.design_model)
    c = lqr(design, force_bound=force_bound, name=name,
            source=f"{source} (trained with force bound +-{result.force_bound:g} N)")
    info: dict[str, Any] = {}
    if force_bound is not None and abs(result.force_bound - force_bound) > 1e-9:
        info["note"] = (f"the LQR weights were tuned with force bound +-{result.force_bound:g} N, "
                        f"compared at +-{force_bound:g} N")
    return replace(c, info={**c.info, **info})
