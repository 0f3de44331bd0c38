"""The model's verification figures: stiffness, step error, agreement with CVODES, the limits.

What ``docs/model.md`` states about the discretisation and the physical limits, computed
from the model's current settings (:class:`model.parameters.Parameters`) instead of typed:

* :func:`stiffness_at_rest`: the largest ``|lambda|`` of each plant's Jacobian at rest and
  the RK4 stability limit ``RK4_STABILITY_LIMIT / |lambda|``;
* :func:`step_errors`: compiled RK4 against CVODES (:func:`model.reference.reference_states`)
  on one period of the training road at several steps;
* :func:`hard_run_agreement`: the same on a run that hits every limit (10 cm, 1 Hz square
  road, zero force commands);
* :func:`training_road_limits`: which limits the training road touches, and how long the
  tyres leave the road;
* :func:`relief_figures`, :func:`stop_figures`, :func:`static_loads`: the relief valve's
  eigenvalue and cap, the stiffness the stops reach, the static tyre loads;
* :func:`memory_example`: the memory of the widest ``python -m model.simulate`` run;
* :func:`generated_sizes`: the size of the C source of the active chunk.

:func:`verification_figures` gathers them; :func:`write_verification` and
:func:`read_verification` are the writer and reader of ``verification.json``
(``python -m model.verification plant``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from model.dynamics import N_POSITIONS, PRESSURE_SCALE, build_plant
from model.evaluation.metrics import eq20_cost
from model.experiment import experiment_memory
from model.feedback import CONTROLLED_POINTS, corner_feedback
from model.integrator import DEFAULT_STEP
from model.linear import linearize
from model.parameters import N_SUSPENSIONS, N_WHEELS, Parameters
from model.reference import reference_states
from model.roads.profile import RoadProfile, time_grid
from model.roads.profiles import (TRAINING_AMPLITUDE, TRAINING_FREQUENCY, aligned_step,
                                  square_road, training_road, training_step)
from model.simulation import SimulationError, SimulationResult, Simulator
from model.workbench.files import write_json
from model.workbench.reading import read_json_file

__all__ = ["RK4_STABILITY_LIMIT", "STIFFNESS_PLANTS", "STUDY_STEPS_PER_PERIOD", "STUDY_RUNS",
           "HARD_RUN", "HARDEST_SWEEP_ROAD", "RELIEF_OVERRIDE", "PISTON_SPEED",
           "STOP_DEPTHS", "MEMORY_EXAMPLE_LIMIT_GIB", "PARTS", "VERIFICATION_FILE",
           "VERIFICATION_VERSION",
           "stiffness_at_rest", "step_errors", "hard_run_road", "hard_run_agreement",
           "airborne_episodes", "training_road_limits", "relief_figures", "stop_figures",
           "static_loads", "memory_example", "CHUNK_SIZES", "generated_sizes",
           "verification_figures", "write_verification",
           "read_verification"]

RK4_STABILITY_LIMIT = 2.785
"""``|h lambda|`` [-] where the stability region of classical RK4 meets the negative real
axis (2.7853)."""

STIFFNESS_PLANTS: dict[str, dict[str, Any]] = {
    "passive": {"active": False},
    "active_force": {"active": True, "actuator": "force"},
    "active_valve": {"active": True, "actuator": "valve"},
    "active_force_lag": {"active": True, "actuator": "force", "valve_lag": True}}
"""The plant variants of the stiffness table: name -> options of
:func:`model.dynamics.build_plant` (force loop, valve closed, force loop with the valve
lag)."""

STUDY_STEPS_PER_PERIOD = (6000, 3000, 1500, 750)
"""Steps per period of the training road in the step-size study (h = 0.5, 1, 2, 4 ms)."""

STUDY_RUNS = ("passive", "active", "feedback")
"""The runs of the step-size study: passive, active with zero force commands, active with
the linear corner feedback (:func:`model.feedback.corner_feedback`)."""

HARD_RUN: dict[str, float] = {"amplitude": 0.1, "frequency": 1.0, "duration": 1.2}
"""The run that hits every limit: square road amplitude [m], frequency [Hz], duration [s],
at :data:`model.integrator.DEFAULT_STEP`, zero force commands."""

HARDEST_SWEEP_ROAD: dict[str, float] = {"amplitude": 0.1, "frequency": 0.1, "duration": 20.0}
"""The largest road of the Fig. 13b sweep (docs/sweeps.md): square, amplitude [m],
frequency [Hz], duration [s]."""

RELIEF_OVERRIDE = 0.1
"""Pressure override [-, of ``P_s``] at which a catalogue-class relief passes the valve's
full flow: the comparison gain of :func:`relief_figures`."""

PISTON_SPEED = 0.1
"""Piston speed [m/s] at which :func:`relief_figures` states the relief's cap."""

STOP_DEPTHS = (0.02, 0.03)
"""Penetrations [m] at which :func:`stop_figures` states the corner stops' force."""

MEMORY_EXAMPLE_LIMIT_GIB = 11.8
"""The memory limit [GiB] of docs/model.md's example (half of a 23 GiB machine)."""

CHUNK_SIZES = (100, 1000, 10000)
"""Steps per chunk at which :func:`generated_sizes` measures the generated C."""

VERIFICATION_FILE = "verification.json"
"""The file :func:`write_verification` writes."""

VERIFICATION_VERSION = 1
"""Schema version of ``verification.json``."""


def _plant_kwargs(name: str) -> dict[str, Any]:
    return dict(STIFFNESS_PLANTS[name])


def stiffness_at_rest(parameters: Parameters | None = None, step: float | None = None
                      ) -> dict[str, Any]:
    """The largest eigenvalue modulus of each plant at rest and RK4's stability limit.

    Parameters
    ----------
    parameters : Parameters, optional
        Plant parameters (default: the paper's).
    step : float, optional
        The step [s] compared with the limits (default the training road's,
        :func:`model.roads.profiles.training_step`).

    Returns
    -------
    dict
        ``plants[name]``: ``largest_eigenvalue_abs`` [1/s] and ``rk4_step_limit_s``
        [s] for each of :data:`STIFFNESS_PLANTS`; ``stiffest`` (the plant of the
        smallest limit), ``step_s`` and ``step_fraction_of_limit`` [-] (the step over
        the stiffest limit).
    """
    parameters = parameters or Parameters()
    step = training_step() if step is None else float(step)
    plants = {}
    for name in STIFFNESS_PLANTS:
        ev = np.linalg.eigvals(linearize(build_plant(**_plant_kwargs(name)), parameters).A)
        big = float(np.abs(ev).max())
        plants[name] = {"largest_eigenvalue_abs": big,
                        "rk4_step_limit_s": RK4_STABILITY_LIMIT / big}
    stiffest = min(plants, key=lambda n: plants[n]["rk4_step_limit_s"])
    return {"plants": plants, "stiffest": stiffest, "step_s": step,
            "step_fraction_of_limit": step / plants[stiffest]["rk4_step_limit_s"]}


def _pressure_columns(plant: Any) -> list[int]:
    return [i for i, n in enumerate(plant.state_names) if n.startswith("p_L")]


def _simulators(names: Sequence[str]) -> dict[str, Simulator]:
    """The simulators of those of :data:`STUDY_RUNS` named, each built once."""
    sims: dict[str, Simulator] = {}
    if "passive" in names:
        sims["passive"] = Simulator(active=False)
    if "active" in names or "feedback" in names:
        active = Simulator(active=True)
        if "active" in names:
            sims["active"] = active
        if "feedback" in names:
            sims["feedback"] = Simulator(active=True, controller=corner_feedback(active.plant))
    return sims


def step_errors(parameters: Parameters | None = None,
                steps_per_period: Sequence[int] = STUDY_STEPS_PER_PERIOD,
                runs: Sequence[str] = STUDY_RUNS, periods: float = 1.0) -> dict[str, Any]:
    """Compiled RK4 against CVODES on the training road, at several steps.

    CVODES (BDF, rtol 1e-10, atol 1e-12) restarts at every step, so the held inputs are
    resolved exactly (:func:`model.reference.reference_states`).

    Parameters
    ----------
    parameters : Parameters, optional
        Plant parameters (default: the paper's).
    steps_per_period : sequence of int
        Steps per period of the 0.3334 Hz square road.
    runs : sequence of str
        Names of :data:`STUDY_RUNS`.
    periods : float, optional
        Length of the road [periods of the square road] (default one period).

    Returns
    -------
    dict
        ``steps_s`` (the steps [s]) and ``runs[name]``: one entry per step,
        ``position_error`` (largest position error over the largest displacement
        [-]) and, for an active run, ``force_error_N`` (largest error of ``A_p P_L``
        [N]); both None when RK4 diverged at that step.
    """
    parameters = parameters or Parameters()
    sims = _simulators(runs)
    period = 1.0 / TRAINING_FREQUENCY
    steps = [period / n for n in steps_per_period]
    out: dict[str, list[dict[str, Any]]] = {}
    A_p = parameters.hydraulics.A_p
    for name in runs:
        sim = sims[name]
        rows = []
        for h in steps:
            road = square_road(time_grid(periods * period, h))
            try:
                states = sim.run(road, parameters).states
            except SimulationError:
                states = None
            if states is None or not np.all(np.isfinite(states)):
                rows.append({"position_error": None, "force_error_N": None})
                continue
            ref = reference_states(sim.plant, road, parameters, controller=sim.controller)
            q = slice(0, N_POSITIONS)
            row = {"position_error": float(np.abs(states[:, q] - ref[:, q]).max()
                                           / np.abs(ref[:, q]).max())}
            if sim.plant.active:
                p_L = _pressure_columns(sim.plant)
                row["force_error_N"] = float(np.abs(states[:, p_L] - ref[:, p_L]).max()
                                             * PRESSURE_SCALE * A_p)
            rows.append(row)
        out[name] = rows
    return {"steps_s": steps, "runs": out}


def hard_run_road() -> RoadProfile:
    """The road of :data:`HARD_RUN` on the grid of :data:`model.integrator.DEFAULT_STEP`.

    Returns
    -------
    RoadProfile
        A 10 cm, 1 Hz square road of 1.2 s.
    """
    return square_road(time_grid(HARD_RUN["duration"], DEFAULT_STEP),
                       amplitude=HARD_RUN["amplitude"], frequency=HARD_RUN["frequency"])


def _limit_flags(result: SimulationResult) -> dict[str, float]:
    flags = result.flags()
    return {k: flags[k] for k in ("valve_saturated", "relief_active", "on_stop", "airborne",
                                  "pressure_peak_ratio")}


def hard_run_agreement(parameters: Parameters | None = None, rtol: float = 1e-10,
                       atol: float = 1e-12) -> dict[str, Any]:
    """Compiled RK4 at 1 ms against CVODES on the run of :data:`HARD_RUN`.

    Parameters
    ----------
    parameters : Parameters, optional
        Plant parameters (default: the paper's, every limit on).
    rtol, atol : float
        CVODES tolerances.

    Returns
    -------
    dict
        ``road`` (:data:`HARD_RUN` and ``step_s``), ``rtol``, ``atol``; ``flags``: the
        fractions of time [-] a valve saturated, a relief was open, a suspension was on
        a stop, a wheel was in the air, and the peak ``|P_L| / P_s``; the largest errors
        and peaks of the positions [m, rad] (``position_error``, ``position_peak``),
        the rates [m/s, rad/s] (``rate_error``, ``rate_peak``) and
        ``pressure_error_ratio`` (largest pressure error over the largest pressure [-]).
    """
    parameters = parameters or Parameters()
    sim = Simulator(active=True)
    road = hard_run_road()
    result = sim.run(road, parameters)
    ref = reference_states(sim.plant, road, parameters, rtol=rtol, atol=atol)
    err = np.abs(result.states - ref)
    q, v = slice(0, N_POSITIONS), slice(N_POSITIONS, 2 * N_POSITIONS)
    p_L = _pressure_columns(sim.plant)
    return {"road": {**HARD_RUN, "step_s": DEFAULT_STEP}, "rtol": rtol, "atol": atol,
            "flags": _limit_flags(result),
            "position_error": float(err[:, q].max()), "position_peak": float(np.abs(ref[:, q]).max()),
            "rate_error": float(err[:, v].max()), "rate_peak": float(np.abs(ref[:, v]).max()),
            "pressure_error_ratio": float(err[:, p_L].max() / np.abs(ref[:, p_L]).max())}


def airborne_episodes(airborne: np.ndarray) -> list[int]:
    """The lengths of the runs of consecutive samples with a wheel in the air.

    Parameters
    ----------
    airborne : ndarray, shape (N,)
        The plant's ``airborne_i`` output (1 in the air, 0 on the road).

    Returns
    -------
    list of int
        Samples of each episode, in order.
    """
    up = np.concatenate([[0], (np.asarray(airborne) > 0.5).astype(int), [0]])
    edges = np.diff(up)
    return (np.flatnonzero(edges == -1) - np.flatnonzero(edges == 1)).tolist()


def training_road_limits(parameters: Parameters | None = None) -> dict[str, Any]:
    """Which limits the training road touches (passive, and active with zero force).

    Parameters
    ----------
    parameters : Parameters, optional
        Plant parameters (default: the paper's, every limit on).

    Returns
    -------
    dict
        ``step_s``; ``runs["passive"|"active"]``: the fractions of :func:`hard_run_agreement`'s
        ``flags``, and per wheel (``"1"``..``"4"``) the airborne fraction [-] and the
        shortest and longest airborne episode [s] (0 when the wheel never leaves the road);
        ``drop_m`` (the square road's 2 cm drop), ``drop_tyre_force_N`` (``k_t`` times the
        drop, per wheel) and ``static_contact_N`` (the static contact forces);
        ``passive_cost_change``: J (eq. 20) of the passive vehicle with lift-off over J
        without it, minus 1 [-].
    """
    parameters = parameters or Parameters()
    road = training_road()
    h = float(road.t[1] - road.t[0])
    runs = {}
    for name, active in (("passive", False), ("active", True)):
        result = Simulator(active=active).run(road, parameters)
        wheels = {}
        for i in range(1, N_WHEELS + 1):
            air = result.output(f"airborne{i}")
            episodes = airborne_episodes(air)
            wheels[str(i)] = {"fraction": float(np.mean(air > 0.5)),
                              "shortest_s": min(episodes, default=0) * h,
                              "longest_s": max(episodes, default=0) * h}
        runs[name] = {**_limit_flags(result), "wheels": wheels}
    passive = Simulator(active=False)

    def cost(p: Parameters) -> float:
        m = passive.run(road, p).metrics(list(CONTROLLED_POINTS))
        return float(eq20_cost([m[o]["ise"] for o in CONTROLLED_POINTS], h))

    glued = parameters.with_overrides({"lift_off_on": 0.0})
    drop = 2.0 * TRAINING_AMPLITUDE
    return {"step_s": h, "runs": runs, "drop_m": drop,
            "drop_tyre_force_N": [float(k) * drop for k in parameters.vehicle.k_t],
            "static_contact_N": parameters.vehicle.tyre_preloads.tolist(),
            "passive_cost_change": cost(parameters) / cost(glued) - 1.0}


def relief_figures(parameters: Parameters | None = None, step: float = DEFAULT_STEP
                   ) -> dict[str, Any]:
    """The relief valve's figures under the current settings (docs/model.md, limits).

    Parameters
    ----------
    parameters : Parameters, optional
        Plant parameters (default: the paper's).
    step : float
        The integration step [s] its eigenvalue is compared at.

    Returns
    -------
    dict
        ``band_Pa`` (the onset width ``w``), ``gain`` ``K_r`` [m^3/(s Pa)] and
        ``gain_l_min_per_MPa``; ``eigenvalue_abs`` ``sigma K_r`` [1/s],
        ``step_s`` and ``step_product`` ``sigma K_r h`` [-] beside
        ``rk4_limit``; ``valve_flow_m3_s`` (the valve's flow at full opening and
        ``P_L = 0``, ``gamma x_v,max sqrt(P_s) / sigma``), ``catalogue_gain`` (the
        gain that passes it at :data:`RELIEF_OVERRIDE` of ``P_s`` above cracking)
        and ``catalogue_ratio`` (that gain over ``K_r``); ``cap_per_speed_Pa`` (the
        steady cap above ``P_cr + w/2`` of a piston driven at :data:`PISTON_SPEED`
        against a shut valve, ``A_p v / K_r``, the leakage neglected) with
        ``piston_speed_m_s``.
    """
    parameters = parameters or Parameters()
    hy, lim = parameters.hydraulics, parameters.limits
    K_r = lim.relief_gain
    valve_flow = hy.gamma * hy.x_v_max * np.sqrt(hy.P_s) / hy.sigma
    catalogue = valve_flow / (RELIEF_OVERRIDE * hy.P_s)
    return {"band_Pa": lim.relief_band * hy.P_s, "gain": K_r,
            "gain_l_min_per_MPa": K_r * 60e3 * 1e6,
            "eigenvalue_abs": hy.sigma * K_r, "step_s": step,
            "step_product": hy.sigma * K_r * step, "rk4_limit": RK4_STABILITY_LIMIT,
            "valve_flow_m3_s": float(valve_flow), "override": RELIEF_OVERRIDE,
            "catalogue_gain": float(catalogue), "catalogue_ratio": float(catalogue / K_r),
            "piston_speed_m_s": PISTON_SPEED, "cap_per_speed_Pa": hy.A_p * PISTON_SPEED / K_r}


def _stop_penetration(result: SimulationResult, parameters: Parameters) -> np.ndarray:
    lim = parameters.limits
    x = np.column_stack([result.output(f"defl{i}") for i in range(1, N_SUSPENSIONS + 1)])
    bump = np.maximum(-x - np.asarray(lim.travel_bump), 0.0)
    rebound = np.maximum(x - np.asarray(lim.travel_rebound), 0.0)
    return np.maximum(bump, rebound).max(axis=0)


def stop_figures(parameters: Parameters | None = None, step: float = DEFAULT_STEP
                 ) -> dict[str, Any]:
    """How deep the stops are entered on the hardest roads, and the stiffness reached.

    The tangent stiffness of a stop at penetration ``e`` is ``k (1 + 3 (e/e_p)^2)``; its
    mode against the wheel (or seat) mass ``M`` has ``omega h = sqrt(k_t / M) h``.

    Parameters
    ----------
    parameters : Parameters, optional
        Plant parameters (default: the paper's).
    step : float
        The integration step [s] of ``omega h``.

    Returns
    -------
    dict
        ``corner_force_N``: the corner stop's force at each of :data:`STOP_DEPTHS`
        (``depths_m``); ``roads[name]`` for the hardest sweep road
        (:data:`HARDEST_SWEEP_ROAD`, passive and active with zero force) and the hard
        run (:data:`HARD_RUN`, active): ``penetration_m`` (the deepest),
        ``suspension`` (its number, 5 the seat), ``tangent_stiffness`` [N/m] there and
        ``omega_h`` [-]; ``hydraulic_stiffness`` ``sigma A_p^2`` [N/m] and its
        ``hydraulic_omega_h`` against the lightest wheel.
    """
    parameters = parameters or Parameters()
    lim, v, hy = parameters.limits, parameters.vehicle, parameters.hydraulics
    k, e_p = np.asarray(lim.k_stop), lim.stop_progression
    sweep = HARDEST_SWEEP_ROAD
    sweep_road = square_road(time_grid(sweep["duration"], aligned_step(sweep["frequency"], step)),
                             amplitude=sweep["amplitude"], frequency=sweep["frequency"])
    cases: dict[str, tuple[bool, RoadProfile]] = {
        "sweep_passive": (False, sweep_road), "sweep_active": (True, sweep_road),
        "hard_run": (True, hard_run_road())}
    roads = {}
    for name, (active, road) in cases.items():
        depth = _stop_penetration(Simulator(active=active).run(road, parameters), parameters)
        i = int(np.argmax(depth))
        tangent = float(k[i] * (1.0 + 3.0 * (depth[i] / e_p) ** 2))
        h = float(road.t[1] - road.t[0])
        roads[name] = {"penetration_m": float(depth[i]), "suspension": i + 1,
                       "tangent_stiffness": tangent,
                       "omega_h": float(np.sqrt(tangent / v.M_us[i]) * h)}
    hydraulic = hy.sigma * hy.A_p ** 2
    return {"depths_m": list(STOP_DEPTHS),
            "corner_force_N": [float(k[0] * e * (1.0 + (e / e_p) ** 2)) for e in STOP_DEPTHS],
            "roads": roads, "hydraulic_stiffness": hydraulic,
            "hydraulic_omega_h": float(np.sqrt(hydraulic / min(v.M_us[:N_WHEELS])) * step)}


def static_loads(parameters: Parameters | None = None) -> dict[str, Any]:
    """The actuator's and the tyres' static figures (docs/model.md, parameters).

    Parameters
    ----------
    parameters : Parameters, optional
        Plant parameters (default: the paper's).

    Returns
    -------
    dict
        ``max_force_N`` ``A_p P_s``; ``slew_rate_N_s_per_m`` (``A_p gamma sqrt(P_s)``, the
        force rate per metre of opening at ``P_L = 0``); ``hydraulic_stiffness``
        ``sigma A_p^2`` [N/m]; ``tyre_loads_N`` (front, rear: the body's weight by the
        lever rule, :attr:`model.parameters.Vehicle.static_tyre_loads`) and
        ``contact_N`` (each corner's static contact force with the seat and the wheel's
        weight, :attr:`model.parameters.Vehicle.tyre_preloads`); ``gravity`` [m/s^2].
    """
    from model.parameters import GRAVITY

    parameters = parameters or Parameters()
    hy, v = parameters.hydraulics, parameters.vehicle
    loads = v.static_tyre_loads
    return {"max_force_N": hy.A_p * hy.P_s,
            "slew_rate_N_s_per_m": hy.A_p * hy.gamma * float(np.sqrt(hy.P_s)),
            "hydraulic_stiffness": hy.sigma * hy.A_p ** 2,
            "tyre_loads_N": [float(loads[0]), float(loads[2])],
            "contact_N": v.tyre_preloads.tolist(), "gravity": GRAVITY}


def memory_example(limit_gib: float = MEMORY_EXAMPLE_LIMIT_GIB, step: float = DEFAULT_STEP
                   ) -> dict[str, Any]:
    """How long ``python -m model.simulate --plant both`` may run within a memory limit.

    Parameters
    ----------
    limit_gib : float
        The limit [GiB] (:func:`model.workbench.memory.memory_limit` on a machine).
    step : float
        The step [s].

    Returns
    -------
    dict
        ``values_per_sample`` (8-byte values a road sample costs,
        :func:`model.experiment.experiment_memory`), ``limit_gib``, ``step_s`` and
        ``longest_duration_s`` (the longest run within the limit [s]).
    """
    values = experiment_memory(1, ("passive", "active")) // 8
    samples = limit_gib * 2 ** 30 / (values * 8)
    return {"values_per_sample": int(values), "limit_gib": limit_gib, "step_s": step,
            "longest_duration_s": (samples - 1) * step}


def generated_sizes(steps: Sequence[int] = CHUNK_SIZES) -> dict[str, Any]:
    """The size of the C source CasADi generates for the active plant's chunk.

    The chunk is a ``mapaccum`` of the RK4 step, generated as a loop: its size grows
    slowly with the steps it holds.

    Parameters
    ----------
    steps : sequence of int
        Steps per chunk.

    Returns
    -------
    dict
        ``steps`` and ``bytes`` (the length of each source [characters]).
    """
    from model.compute.compiled import generate_source
    from model.integrator import make_stepper

    plant = build_plant(active=True)
    sizes = [len(generate_source(make_stepper(plant, n_steps=int(n)).chunk)) for n in steps]
    return {"steps": [int(n) for n in steps], "bytes": sizes}


PARTS: dict[str, Callable[[Parameters], dict[str, Any]]] = {
    "stiffness": stiffness_at_rest, "relief": relief_figures, "static": static_loads,
    "memory": lambda parameters: memory_example(),
    "codegen": lambda parameters: generated_sizes(), "stops": stop_figures,
    "training_road": training_road_limits, "hard_run": hard_run_agreement,
    "step_errors": step_errors}
"""Each part of :func:`verification_figures`, cheapest first."""


def verification_figures(parameters: Parameters | None = None,
                         parts: Sequence[str] | None = None,
                         progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Every figure of this module, one part each.

    Parameters
    ----------
    parameters : Parameters, optional
        Plant parameters (default: the paper's, every limit on).
    parts : sequence of str, optional
        Names of :data:`PARTS` (default all).
    progress : callable, optional
        ``progress(part)`` before each part.

    Returns
    -------
    dict
        The result of each part by name.

    Raises
    ------
    ValueError
        For an unknown part.
    """
    parameters = parameters or Parameters()
    names = list(PARTS) if parts is None else list(parts)
    unknown = [n for n in names if n not in PARTS]
    if unknown:
        raise ValueError(f"unknown part(s) {', '.join(unknown)}; the parts are "
                         f"{', '.join(PARTS)}")
    out = {}
    for name in names:
        if progress:
            progress(name)
        out[name] = PARTS[name](parameters)
    return out


def write_verification(folder: str | Path, figures: dict[str, Any],
                       parameters: Parameters | None = None) -> Path:
    """Write ``verification.json`` (atomically) into ``folder``.

    Parameters
    ----------
    folder : str or Path
        The output folder (created if needed).
    figures : dict
        :func:`verification_figures`.
    parameters : Parameters, optional
        The parameters they were computed with (recorded flat).

    Returns
    -------
    Path
        The file.
    """
    parameters = parameters or Parameters()
    return write_json(Path(folder) / VERIFICATION_FILE,
                      {"version": VERIFICATION_VERSION, "parameters": parameters.to_flat(),
                       "figures": figures})


def read_verification(path: str | Path) -> dict[str, Any]:
    """Read ``verification.json``.

    Parameters
    ----------
    path : str or Path
        The file, or the folder holding it.

    Returns
    -------
    dict
        ``version``, ``parameters`` and ``figures``.

    Raises
    ------
    ValueError
        For a file of another schema version.
    """
    path = Path(path)
    if path.is_dir():
        path = path / VERIFICATION_FILE
    data = read_json_file(path, "verification file", 2**28)
    if not isinstance(data, dict) or data.get("version") != VERIFICATION_VERSION:
        raise ValueError(f"{path} is not a verification.json of version {VERIFICATION_VERSION}")
    return data
