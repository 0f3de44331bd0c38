"""Fixed-step RK4 integration of a plant, open or closed loop, as CasADi Functions.

One step is a CasADi Function; a *chunk* of ``n`` steps is its ``mapaccum``,
which CasADi generates as a C loop (not unrolled), so the compiled code stays
small whatever ``n`` is. The road and torques are data sampled on the step
grid and held constant over each step (zero-order hold); parameters, the
controller's parameters and the step size are run-time inputs, so nothing is
recompiled for a new road, a new parameter set or a new step.

The choice of RK4 and ``h`` = 1 ms comes from the stiffness and accuracy study
in ``docs/model.md``.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from model.dynamics import Plant

__all__ = ["Controller", "Stepper", "CostStepper", "rk4_step", "make_stepper", "make_cost_stepper",
           "plant_parameter_index", "DEFAULT_STEP", "CHUNK_STEPS", "ACCUMULATOR_FLAGS"]

DEFAULT_STEP = 1e-3
"""The one default integration step, 1 ms [s] (the integrator study in docs/model.md);
square roads align it with their switches (:func:`model.roads.profiles.aligned_step`,
:func:`model.roads.profiles.training_step`)."""
CHUNK_STEPS = 1000
"""Steps per compiled chunk; a simulation calls the chunk repeatedly."""
ACCUMULATOR_FLAGS = ("valve_saturated", "sqrt_clamped", "relief_active", "on_stop", "airborne")
"""Output flags whose steps a cost chunk counts (any actuator, corner or wheel), after
the peak pressure ratio; the first three exist only on the active plant."""
_ACTIVE_FLAGS = ACCUMULATOR_FLAGS[:3]
_CSE = {"cse": True}
"""Common-subexpression elimination: the outputs, the controller and the four
RK4 stages share terms (about 12 % fewer operations, identical results)."""


@dataclass(frozen=True)
class Controller:
    """A feedback law ``u = law(m, theta)`` closing the loop on the measurements.

    Parameters
    ----------
    law : casadi.Function
        ``(m, theta) -> u`` with ``m`` the plant's measurement vector
        (:attr:`model.dynamics.Plant.measurement_names`) and ``u`` the plant's
        input vector; ``theta`` holds the controller's tunable parameters.
    theta : tuple of float
        Default value of ``theta``.
    name : str
        A short name for result files.
    """

    law: ca.Function
    theta: tuple[float, ...]
    name: str = "controller"

    @property
    def n_theta(self) -> int:
        """Number of controller parameters."""
        return int(self.law.size1_in(1))


@dataclass(frozen=True)
class Stepper:
    """A plant (and optional controller) discretised by RK4.

    Attributes
    ----------
    step : casadi.Function
        ``(x, u, d, c) -> (x_next, y)`` with ``c = [p; theta; h]``; ``y`` are
        the plant's outputs at the start of the step, ``u`` is added to the
        controller's command (it is the command itself in open loop).
    chunk : casadi.Function
        ``(x0, U, D, c) -> (X, Y)`` over ``n_steps`` steps: ``U``,
        ``D`` hold one column per step, ``X`` the state after each step, ``Y``
        the outputs at the start of each step (absent when ``outputs`` is false).
    plant : Plant
        The discretised plant.
    controller : Controller or None
        The feedback law closing the loop, or ``None`` (open loop).
    n_steps : int
        Steps per chunk.
    outputs : bool
        Whether ``chunk`` returns the outputs ``Y``.
    """

    step: ca.Function
    chunk: ca.Function
    plant: Plant
    controller: Controller | None
    n_steps: int
    outputs: bool = True

    @property
    def n_constants(self) -> int:
        """Length of the constant vector ``c = [p; theta; h]``."""
        return int(self.step.size1_in(3))


def _check_controller(controller: object) -> None:
    """Refuse a law that is not a :class:`Controller`, saying how to make one."""
    if controller is not None and not isinstance(controller, Controller):
        raise TypeError(f"controller must be a model.integrator.Controller, got "
                        f"{type(controller).__name__}: wrap a casadi.Function, a static "
                        f"python-control system or a Python function with "
                        f"model.as_controller(law, plant)")


def rk4_step(plant: Plant, x: ca.SX, u: ca.SX, d: ca.SX, p: ca.SX, h: ca.SX) -> ca.SX:
    """One classical Runge-Kutta step of the plant with ``u`` and ``d`` held over it.

    Parameters
    ----------
    plant : Plant
        The plant whose ``ode`` is integrated.
    x : casadi.SX
        State at the step start (SI units, pressures in MPa).
    u : casadi.SX
        Inputs: desired forces [N] or valve openings [m].
    d : casadi.SX
        Disturbances (:data:`model.dynamics.DISTURBANCE_NAMES`): road heights [m]
        and rates [m/s], roll and pitch torques [N m].
    p : casadi.SX
        Plant parameter vector (:meth:`model.parameters.Parameters.to_vector`).
    h : casadi.SX
        Step [s].

    Returns
    -------
    casadi.SX
        The state after the step.
    """
    k1 = plant.ode(x, u, d, p)
    k2 = plant.ode(x + h / 2 * k1, u, d, p)
    k3 = plant.ode(x + h / 2 * k2, u, d, p)
    k4 = plant.ode(x + h * k3, u, d, p)
    return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def make_stepper(plant: Plant, controller: Controller | None = None,
                 n_steps: int = CHUNK_STEPS, name: str = "vehicle",
                 outputs: bool = True) -> Stepper:
    """Build the RK4 step and chunk Functions of a plant, open or closed loop.

    Parameters
    ----------
    plant : Plant
        The plant to discretise (:func:`model.dynamics.build_plant`).
    controller : Controller, optional
        Feedback law evaluated once per step on the measurements at the step
        start (a digital controller with the step as sample time).
    n_steps : int
        Steps per chunk.
    name : str
        Prefix of the Function names (and so of the C symbols).
    outputs : bool
        Whether the chunk also returns the outputs at every step. Without
        them the chunk returns only ``X`` and runs about twice as fast
        (docs/performance.md).

    Returns
    -------
    Stepper
        The step and chunk Functions.
    """
    nx, nu = plant.nx, plant.nu
    nd = len(plant.disturbance_names)
    n_p = int(plant.ode.size1_in(3))
    _check_controller(controller)
    n_th = controller.n_theta if controller else 0
    if controller is not None and int(controller.law.size1_out(0)) != nu:
        raise ValueError(f"controller returns {controller.law.size1_out(0)} inputs, plant has {nu}")
    x = ca.SX.sym("x", nx)
    u_ext = ca.SX.sym("u", nu)
    d = ca.SX.sym("d", nd)
    c = ca.SX.sym("c", n_p + n_th + 1)
    p, theta, h = c[:n_p], c[n_p:n_p + n_th], c[n_p + n_th]
    u = u_ext
    if controller is not None:
        u = u + controller.law(plant.measurements(x, d, p), theta)

    x_next = rk4_step(plant, x, u, d, p, h)
    y = plant.outputs(x, u, d, p)
    step = ca.Function(f"{name}_rk4", [x, u_ext, d, c], [x_next, y],
                       ["x", "u", "d", "c"], ["x_next", "y"], _CSE)
    inner = step if outputs else ca.Function(f"{name}_rk4x", [x, u_ext, d, c], [x_next],
                                             ["x", "u", "d", "c"], ["x_next"], _CSE)
    acc = inner.mapaccum(f"{name}_acc", n_steps)
    x0 = ca.MX.sym("x0", nx)
    U = ca.MX.sym("U", nu, n_steps)
    D = ca.MX.sym("D", nd, n_steps)
    cc = ca.MX.sym("c", c.shape[0])
    res = acc(x0, U, D, ca.repmat(cc, 1, n_steps))
    res = list(res) if isinstance(res, (list, tuple)) else [res]
    chunk = ca.Function(f"{name}_chunk", [x0, U, D, cc], res,
                        ["x0", "U", "D", "c"], ["X", "Y"][:len(res)])
    return Stepper(step=step, chunk=chunk, plant=plant, controller=controller, n_steps=n_steps,
                   outputs=outputs)


@dataclass(frozen=True)
class CostStepper:
    """RK4 chunk that accumulates integral costs instead of recording trajectories.

    Attributes
    ----------
    chunk : casadi.Function
        ``(x0, a0, D, c) -> (x, a)`` over ``n_steps`` steps; ``D`` holds the
        disturbances plus a last row of sample weights (1 counts the step, 0
        ignores it: padding beyond the end of a run), and the
        accumulator ``a = [ISE of each signal; peak |signal|; max |P_L|/P_s;
        steps with valve saturation; steps with the square-root floor;
        steps with a relief valve open; steps with a suspension on a stop;
        steps with a wheel off the road]`` (:data:`ACCUMULATOR_FLAGS`).
    step : casadi.Function
        ``(x, a, d, c) -> (x_next, a_next)``: one step of ``chunk``.
    n_signals : int
        Number of integrated signals.
    plant : Plant
        The discretised plant.
    controller : Controller or None
        The feedback law closing the loop, or ``None`` (zero input).
    n_steps : int
        Steps per chunk.
    """

    chunk: ca.Function
    step: ca.Function
    n_signals: int
    plant: Plant
    controller: Controller | None
    n_steps: int

    @property
    def n_accumulators(self) -> int:
        """Length of the accumulator vector."""
        return 2 * self.n_signals + 1 + len(ACCUMULATOR_FLAGS)


def make_cost_stepper(plant: Plant, signals: ca.Function, controller: Controller | None = None,
                      n_steps: int = CHUNK_STEPS, name: str = "vehicle_cost") -> CostStepper:
    """Build an RK4 chunk that integrates the squares of given signals.

    Parameters
    ----------
    plant : Plant
        The plant to discretise (:func:`model.dynamics.build_plant`).
    signals : casadi.Function
        ``(m) -> s`` mapping the measurement vector to ``k`` signals (for
        instance the five controllers' errors).
    controller : Controller, optional
        Feedback law on the measurements at each step start; without it the
        inputs are zero.
    n_steps : int
        Steps per chunk.
    name : str
        Prefix of the Function names.

    Returns
    -------
    CostStepper
        The chunk Function and its sizes.

    Notes
    -----
    Per step, with the signals ``s_k`` at the step start: ``ISE_k += h s_k^2``
    (rectangle rule, exact for the held samples), ``peak_k = max(peak_k,
    |s_k|)``; for an active plant also ``max |P_L,i| / P_s`` and the number
    of steps in which any valve saturated, any square root was floored or
    any relief valve was open; for both plants the number of steps with any
    suspension on a stop and with any wheel off the road.
    The ISE sum matches :meth:`model.simulation.SimulationResult.metrics`
    over the same samples.
    """
    nx = plant.nx
    nd = len(plant.disturbance_names)
    n_p = int(plant.ode.size1_in(3))
    _check_controller(controller)
    n_th = controller.n_theta if controller else 0
    k = int(signals.size1_out(0))
    x = ca.SX.sym("x", nx)
    n_flags = len(ACCUMULATOR_FLAGS)
    a = ca.SX.sym("a", 2 * k + 1 + n_flags)
    dw = ca.SX.sym("d", nd + 1)
    d, w = dw[:nd], dw[nd]
    c = ca.SX.sym("c", n_p + n_th + 1)
    p, theta, h = c[:n_p], c[n_p:n_p + n_th], c[n_p + n_th]
    m = plant.measurements(x, d, p)
    u = controller.law(m, theta) if controller else ca.SX.zeros(plant.nu)
    s = signals(m)

    x_next = rk4_step(plant, x, u, d, p, h)
    acc = [a[:k] + w * h * s**2, ca.fmax(a[k:2 * k], w * ca.fabs(s))]
    y = plant.outputs(x, u, d, p)
    names = plant.output_names

    def pick(base: str) -> ca.SX:
        return ca.vertcat(*[y[i] for i, n in enumerate(names)
                            if n.startswith(base) and n[len(base):].isdigit()])

    if plant.active:
        P_s = p[plant_parameter_index("P_s")]
        acc.append(ca.fmax(a[2 * k], w * ca.mmax(ca.fabs(pick("P_L"))) / P_s))
    else:
        acc.append(a[2 * k])
    for j, flag in enumerate(ACCUMULATOR_FLAGS):
        slot = a[2 * k + 1 + j]
        if flag in _ACTIVE_FLAGS and not plant.active:
            acc.append(slot)
        else:
            acc.append(slot + w * ca.mmax(pick(flag)))
    step = ca.Function(f"{name}_rk4", [x, a, dw, c], [x_next, ca.vertcat(*acc)], _CSE)
    fold = step.mapaccum(f"{name}_acc", n_steps, 2)
    x0 = ca.MX.sym("x0", nx)
    a0 = ca.MX.sym("a0", a.shape[0])
    D = ca.MX.sym("D", nd + 1, n_steps)
    cc = ca.MX.sym("c", c.shape[0])
    X, A = fold(x0, a0, D, ca.repmat(cc, 1, n_steps))
    chunk = ca.Function(f"{name}_chunk", [x0, a0, D, cc], [X[:, -1], A[:, -1]],
                        ["x0", "a0", "D", "c"], ["x", "a"])
    return CostStepper(chunk=chunk, step=step, n_signals=k, plant=plant, controller=controller,
                       n_steps=n_steps)


def plant_parameter_index(name: str) -> int:
    """Index of a flat parameter name in the plant's parameter vector.

    Parameters
    ----------
    name : str
        A flat name (:func:`model.parameters.flat_names`).

    Returns
    -------
    int
        Its position in :meth:`model.parameters.Parameters.to_vector`.
    """
    from model.parameters import flat_names
    return flat_names().index(name)
