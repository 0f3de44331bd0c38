"""The 8-DOF vehicle with hydraulic actuators, its roads, controllers and ride measures.

The names a notebook needs, loaded from their modules on first access
(:func:`model.workbench.lazy_exports`), so that ``import model`` loads neither CasADi nor
NumPy::

    import model
    road = model.training_road(periods=0.3)
    passive = model.Simulator(active=False).run(road)
    metrics = model.ride_metrics(passive, model.Parameters())

Simulating
    :class:`Simulator` compiles a plant (with an optional controller) once and runs it on any
    road, parameter set and controller parameters; :class:`SimulationResult` holds the run,
    :class:`SimulationError` reports a divergence. :class:`BatchCostRunner` evaluates eq. 20
    for many parameter sets at once (:class:`CostBatch`); :func:`run_plants` runs the passive
    and active vehicle as ``python -m model.simulate`` does (``model.simulate`` is that
    command's module; the one-call :func:`model.simulation.simulate` stays in its module).
The vehicle
    :class:`Parameters` (:class:`Vehicle`, :class:`Hydraulics`, :class:`Uncertainty`,
    :class:`Limits`, :func:`load_toml`), the plant builder :func:`build_plant` and
    :class:`Plant`, its linearisation :func:`linearize` (:class:`LinearModel`).
Roads
    :func:`training_road` (the paper's square road), :func:`square_road`, :func:`sine_road`,
    :func:`step_road`, :func:`bump_road`, :func:`iso8608_road`, :func:`make_road` by name
    (:data:`ROAD_NAMES`), :func:`load_road_csv`, :func:`save_road_csv`, :class:`RoadProfile`.
Controllers
    :class:`Controller`, and :func:`as_controller`, which makes one of a ``casadi.Function``,
    a static python-control system or a Python function (:mod:`model.laws`; the simulators
    take any of these); the ABCF controller :func:`abcf_controller` with
    :class:`ClosedLoopSettings`, :func:`pack_theta` and the paper's :data:`TABLE3`; the LQR
    :func:`design_lqr`, :class:`LQRWeights`, :class:`LQRDesign`, :func:`lqr_controller`; the
    linear corner feedback :func:`corner_feedback`.
Ride measures
    :func:`ride_metrics`, :func:`eq20_cost`.

Subpackages, each with its own namespace: :mod:`model.workbench`, :mod:`model.compute`,
:mod:`model.roads`, :mod:`model.evaluation`, :mod:`model.controllers`.
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "model.simulation": ("SimulationError", "SimulationResult", "Simulator"),
    "model.compute.batch": ("BatchCostRunner", "CostBatch"),
    "model.compute.compiled": ("CompileOptions",),
    "model.experiment": ("run_plants",),
    "model.parameters": ("Hydraulics", "Limits", "Parameters", "Uncertainty", "Vehicle"),
    "model.overrides": ("load_toml",),
    "model.dynamics": ("Plant", "build_plant"),
    "model.linear": ("LinearModel", "linearize"),
    "model.roads.profile": ("RoadProfile",),
    "model.roads.profiles": ("ROAD_NAMES", "bump_road", "make_road", "sine_road", "square_road",
                             "step_road", "training_road"),
    "model.roads.iso8608": ("iso8608_road",),
    "model.roads.files": ("load_road_csv", "save_road_csv"),
    "model.integrator": ("Controller",),
    "model.laws": ("as_controller",),
    "model.feedback": ("corner_feedback",),
    "model.controllers.abcf": ("TABLE3", "ClosedLoopSettings", "abcf_controller", "pack_theta"),
    "model.controllers.lqr": ("LQRDesign", "design_lqr", "lqr_controller"),
    "model.controllers.lqr_weights": ("LQRWeights",),
    "model.evaluation.metrics": ("eq20_cost", "ride_metrics"),
})
