"""Simulate the passive or active vehicle over a road and torque history.

:class:`Simulator` holds one compiled plant (and optional controller) and
runs it for any road, parameter set and controller parameters without
recompiling; :func:`simulate` is the one-call convenience. Results carry
time, states, named outputs and per-output metrics. A run that diverges
raises :class:`SimulationError` naming the time and the state; the physical
limits (relief valve, stops, lift-off) are reported by
:meth:`SimulationResult.flags`, never rejected.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

import numpy as np

from model.compute.compiled import CompileOptions, compile_function
from model.dynamics import N_DISTURBANCES, POSITION_NAMES, Actuator, Plant, build_plant
from model.integrator import CHUNK_STEPS, Controller, make_stepper
from model.laws import as_controller
from model.workbench.memory import check_memory
from model.parameters import N_WHEELS, Parameters
from model.roads.profile import RoadProfile
from model.workbench.errors import RunError

__all__ = ["SimulationError", "SimulationResult", "Simulator", "simulate", "DIVERGENCE_LIMITS",
           "divergence_bounds", "disturbance_matrix", "FLAG_OUTPUTS"]

FLAG_OUTPUTS = ("valve_saturated", "sqrt_clamped", "relief_active", "on_stop", "airborne")
"""Per-actuator, per-suspension or per-wheel flag outputs (1 or 0) that
:meth:`SimulationResult.flags` reports as fractions of time."""

DIVERGENCE_LIMITS = {"position": 1.0, "angle": 1.0}
"""A displacement beyond 1 m or an angle beyond 1 rad counts as divergence."""
_ANGLES = ("roll", "pitch")


def divergence_bounds(n_states: int) -> np.ndarray:
    """Largest ``|x_i|`` of each state before a run counts as diverged.

    Parameters
    ----------
    n_states : int
        Number of states of the plant.

    Returns
    -------
    ndarray, shape (n_states,)
        :data:`DIVERGENCE_LIMITS` on the positions (``"position"`` [m]) and
        angles (``"angle"`` [rad]) of :data:`model.dynamics.POSITION_NAMES`;
        rates, pressures and valve states are unbounded (``inf``).
    """
    bound = np.full(n_states, np.inf)
    for i, name in enumerate(POSITION_NAMES):
        bound[i] = DIVERGENCE_LIMITS["angle" if name in _ANGLES else "position"]
    return bound


class SimulationError(RunError):
    """The simulation diverged or produced a non-finite value.

    Parameters
    ----------
    message : str
        What diverged, when and how.
    time : float
        Time of the first bad sample [s].
    state : str
        Name of the first bad state.
    """

    def __init__(self, message: str, time: float, state: str) -> None:
        super().__init__(message)
        self.time = time
        self.state = state


@dataclass(frozen=True)
class SimulationResult:
    """Time histories of one simulation.

    Attributes
    ----------
    t : ndarray, shape (N,)
        Time [s].
    states : ndarray, shape (N, nx)
        State at each time (pressures in MPa, see :mod:`model.dynamics`).
    outputs : ndarray, shape (N, ny)
        Named outputs at each time, SI units.
    state_names, output_names : tuple of str
        Names of the columns of ``states`` and ``outputs``.
    settings : dict
        What produced the run (plant, road, parameters), JSON-serialisable.
    """

    t: np.ndarray
    states: np.ndarray
    outputs: np.ndarray
    state_names: tuple[str, ...]
    output_names: tuple[str, ...]
    settings: dict = field(default_factory=dict)

    def output(self, name: str) -> np.ndarray:
        """Time history of one named output.

        Parameters
        ----------
        name : str
            One of :attr:`output_names`.

        Returns
        -------
        ndarray, shape (N,)
            The output at every sample, SI units (:func:`model.dynamics.output_units`).

        Raises
        ------
        ValueError
            For an unknown name; the message lists the valid ones.
        """
        try:
            return self.outputs[:, self.output_names.index(name)]
        except ValueError:
            raise ValueError(
                f"unknown output {name!r}; valid: {', '.join(self.output_names)}") from None

    def state(self, name: str) -> np.ndarray:
        """Time history of one named state.

        Parameters
        ----------
        name : str
            One of :attr:`state_names`.

        Returns
        -------
        ndarray, shape (N,)
            The state at every sample (SI units, pressures in MPa).

        Raises
        ------
        ValueError
            For an unknown name; the message lists the valid ones.
        """
        try:
            return self.states[:, self.state_names.index(name)]
        except ValueError:
            raise ValueError(
                f"unknown state {name!r}; valid: {', '.join(self.state_names)}") from None

    @property
    def dt(self) -> float:
        """Step size [s]."""
        return float(self.t[1] - self.t[0])

    def metrics(self, names: Sequence[str] | None = None) -> dict[str, dict[str, float]]:
        """ISE, RMS and peak of named outputs.

        ISE is the integral of the squared signal, ``sum(y^2) * dt`` [unit^2 s];
        RMS is ``sqrt(mean(y^2))``; peak is ``max |y|``.

        Parameters
        ----------
        names : sequence of str, optional
            Output names (default: all of :attr:`output_names`).

        Returns
        -------
        dict of str to dict
            ``{name: {"ise": ..., "rms": ..., "peak": ...}}`` in the output's unit.
        """
        names = self.output_names if names is None else names
        out = {}
        for n in names:
            y = self.output(n)
            out[n] = {"ise": float(np.sum(y**2) * self.dt),
                      "rms": float(np.sqrt(np.mean(y**2))),
                      "peak": float(np.max(np.abs(y)))}
        return out

    def flags(self) -> dict[str, float]:
        """How often the physical limits acted.

        Returns
        -------
        dict of str to float
            Fractions of time [-] any valve saturated, any square root was floored,
            any relief valve was open (these three 0 for the passive plant), any
            suspension was on a stop and any wheel was off the road (the names of
            :data:`FLAG_OUTPUTS`); and ``pressure_peak_ratio``, the largest
            ``|P_L| / P_s`` [-] (0 when passive).
        """
        out = {}
        for base in FLAG_OUTPUTS:
            cols = [i for i, n in enumerate(self.output_names)
                    if n.startswith(base) and n[len(base):].isdigit()]
            out[base] = float(np.mean(np.any(self.outputs[:, cols] > 0.5, axis=1))) if cols else 0.0
        cols = [i for i, n in enumerate(self.output_names)
                if n.startswith("P_L") and n[3:].isdigit()]
        p_s = float(self.settings.get("parameters", {}).get("P_s", Parameters().hydraulics.P_s))
        out["pressure_peak_ratio"] = (float(np.max(np.abs(self.outputs[:, cols]))) / p_s
                                      if cols and self.outputs.size else 0.0)
        return out


def disturbance_matrix(road: RoadProfile, torque_x: Any, torque_y: Any) -> np.ndarray:
    """The disturbance inputs, one column per road sample.

    Parameters
    ----------
    road : RoadProfile
        Road heights and rates under wheels 1..4.
    torque_x, torque_y : float or ndarray of shape (N,)
        Roll and pitch torques [N m], a number or one value per road sample.

    Returns
    -------
    ndarray, shape (10, N)
        Rows as :data:`model.dynamics.DISTURBANCE_NAMES`: road heights [m] and
        rates [m/s] under wheels 1..4, then the roll and pitch torques [N m].

    Raises
    ------
    ValueError
        For a torque of the wrong length or not finite.
    """
    n = road.t.size
    nw = N_WHEELS
    D = np.empty((N_DISTURBANCES, n))
    D[0:nw] = road.height.T
    D[nw:2 * nw] = road.rate.T
    for row, value, name in ((2 * nw, torque_x, "torque_x"), (2 * nw + 1, torque_y, "torque_y")):
        arr = np.broadcast_to(np.asarray(value, dtype=float), (n,)) if np.ndim(value) == 0 \
            else np.asarray(value, dtype=float)
        if arr.shape != (n,):
            raise ValueError(f"{name} must be a number or have one value per road sample ({n}), "
                             f"got shape {arr.shape}")
        if not np.all(np.isfinite(arr)):
            k = int(np.flatnonzero(~np.isfinite(arr))[0])
            raise ValueError(f"{name} is not finite at t = {road.t[k]:.6g} s")
        D[row] = arr
    return D


class Simulator:
    """A compiled plant (with an optional controller) ready to run.

    Parameters
    ----------
    active : bool
        Active (hydraulic actuators) or passive plant.
    actuator : {"force", "valve"}
        Input meaning of the active plant (see :func:`model.dynamics.build_plant`).
    valve_lag, compensation : bool
        Options of :func:`model.dynamics.build_plant`.
    controller : Controller, casadi.Function, control.LTI or callable, optional
        Feedback law on the measurements (another form than a :class:`Controller` is
        wrapped by :func:`model.laws.as_controller`: a Function of ``(m)`` or ``(m,
        theta)``, a static python-control system, a Python function of CasADi
        arithmetic); without it the inputs are open-loop commands.
    compile : CompileOptions, optional
        ``CompileOptions(enabled=False)`` runs on CasADi's virtual machine.
    n_steps : int
        Steps per compiled chunk.
    outputs : bool
        Record the named outputs at every step (default). ``False`` records
        only the states, about twice as fast; the result then has no outputs.
    """

    def __init__(self, active: bool = True, actuator: Actuator = "force",
                 valve_lag: bool = False, compensation: bool = True,
                 controller: Any = None,
                 compile: CompileOptions | None = None, n_steps: int = CHUNK_STEPS,
                 outputs: bool = True) -> None:
        self.plant: Plant = build_plant(active, actuator, valve_lag, compensation)
        if controller is not None:
            controller = as_controller(controller, self.plant)
        self.controller: Controller | None = controller
        tag = ("act" if active else "pas") + ("_cl" if controller else "") + ("" if outputs else "_x")
        self.stepper = make_stepper(self.plant, controller, n_steps=n_steps, name=f"veh_{tag}",
                                    outputs=outputs)
        self.chunk = compile_function(self.stepper.chunk, compile)
        self.compiled = self.chunk is not self.stepper.chunk

    def run(self, road: RoadProfile, parameters: Parameters | None = None, *,
            theta: Sequence[float] | None = None, inputs: np.ndarray | None = None,
            torque_x: float | np.ndarray = 0.0, torque_y: float | np.ndarray = 0.0,
            x0: np.ndarray | None = None, settings: Mapping[str, Any] | None = None
            ) -> SimulationResult:
        """Simulate over the road's time grid.

        Parameters
        ----------
        road : RoadProfile
            Road heights and rates; its uniform time step is the integration step.
        parameters : Parameters, optional
            Plant parameters (default: the paper's).
        theta : sequence of float, optional
            Controller parameters (default: the controller's own).
        inputs : ndarray, shape (N, 5), optional
            Open-loop inputs (added to the controller's command when there
            is one); zero by default.
        torque_x, torque_y : float or ndarray of shape (N,)
            Roll and pitch torques [N m].
        x0 : ndarray, optional
            Initial state (default: rest).
        settings : mapping, optional
            Extra entries for :attr:`SimulationResult.settings`.

        Returns
        -------
        SimulationResult
            The time, states and outputs at every sample of the road.

        Raises
        ------
        SimulationError
            On a non-finite state or a displacement beyond
            :data:`DIVERGENCE_LIMITS`.
        """
        parameters = parameters or Parameters()
        plant, n = self.plant, self.stepper.n_steps
        t = road.t
        N = t.size
        if N < 2:
            raise ValueError("the road needs at least two samples")
        h = float(t[1] - t[0])
        n_out = len(plant.output_names) if self.stepper.outputs else 0
        check_memory("this simulation", N + n, 2 * (N_DISTURBANCES + plant.nu) + plant.nx + n_out,
                     f"{N:,} steps of {h:g} s; shorten the road or enlarge its step")
        D = disturbance_matrix(road, torque_x, torque_y)
        U = np.zeros((plant.nu, N))
        if inputs is not None:
            inputs = np.asarray(inputs, dtype=float)
            if inputs.shape != (N, plant.nu):
                raise ValueError(f"inputs must have shape {(N, plant.nu)}, got {inputs.shape}")
            if not np.all(np.isfinite(inputs)):
                raise ValueError("inputs contain NaN or inf")
            U[:] = inputs.T
        if self.controller is not None:
            theta = self.controller.theta if theta is None else theta
        theta = np.asarray(theta if theta is not None else [], dtype=float).ravel()
        n_th = self.controller.n_theta if self.controller else 0
        if theta.size != n_th:
            raise ValueError(f"controller expects {n_th} parameters, got {theta.size}")
        if not np.all(np.isfinite(theta)):
            i = int(np.flatnonzero(~np.isfinite(theta))[0])
            raise ValueError(f"controller parameter theta[{i}] must be finite, "
                             f"got {float(theta[i])}")
        c = np.concatenate([parameters.to_vector(), theta, [h]])
        x = np.zeros(plant.nx) if x0 is None else np.asarray(x0, dtype=float).copy()
        if x.shape != (plant.nx,):
            raise ValueError(f"x0 must have {plant.nx} entries, got shape {x.shape}")

        n_chunks = -(-N // n)
        n_pad = n_chunks * n
        # C-ordered (steps, signals) arrays are CasADi's column-major (signals, steps):
        # bind row blocks as zero-copy buffers (no DM conversion; docs/model.md, compilation)
        D = np.ascontiguousarray(np.pad(D, ((0, 0), (0, n_pad - N)), mode="edge").T)
        U = np.ascontiguousarray(np.pad(U, ((0, 0), (0, n_pad - N)), mode="edge").T)
        states = np.empty((n_pad + 1, plant.nx))
        output_names = plant.output_names if self.stepper.outputs else ()
        outputs = np.empty((n_pad, len(output_names)))
        states[0] = x
        buf, evaluate = self.chunk.buffer()
        buf.set_arg(3, memoryview(c))
        for k in range(n_chunks):
            a, b = k * n, (k + 1) * n
            buf.set_arg(0, memoryview(states[a]))
            buf.set_arg(1, memoryview(U[a:b]))
            buf.set_arg(2, memoryview(D[a:b]))
            buf.set_res(0, memoryview(states[a + 1:b + 1]))
            if output_names:
                buf.set_res(1, memoryview(outputs[a:b]))
            evaluate()
            self._check(states[a + 1:b + 1], t, a, h)
        return SimulationResult(
            t=t.copy(), states=states[:N], outputs=outputs[:N],
            state_names=plant.state_names, output_names=output_names,
            settings={"plant": "active" if plant.active else "passive",
                      "actuator": plant.actuator, "valve_lag": plant.valve_lag,
                      "compensation": plant.compensation, "step": h,
                      "compiled": self.compiled, "road": road.name,
                      "road_settings": dict(road.settings),
                      "controller": self.controller.name if self.controller else None,
                      "theta": theta.tolist(),
                      "parameters": parameters.to_flat(), **(settings or {})},
        )

    def _check(self, X: np.ndarray, t: np.ndarray, start: int, h: float) -> None:
        """Raise SimulationError at the first non-finite or runaway state.

        ``X`` has one row per step: the states after steps ``start, start+1...``.
        """
        names = self.plant.state_names
        bad = ~np.isfinite(X) | (np.abs(X) > divergence_bounds(len(names)))
        if not bad.any():
            return
        col = int(np.flatnonzero(bad.any(axis=1))[0])
        row = int(np.flatnonzero(bad[col])[0])
        time = (start + col + 1) * h
        if time > t[-1] + 0.5 * h:
            return  # only the padding beyond the end went bad
        value = X[col, row]
        raise SimulationError(
            f"simulation diverged at t = {time:.4f} s: state {names[row]} = {value:.4g}"
            + (" (not finite)" if not np.isfinite(value) else " (beyond the divergence limit)"),
            time=time, state=names[row])


def simulate(road: RoadProfile, *, active: bool = True, parameters: Parameters | None = None,
             actuator: Actuator = "force", valve_lag: bool = False, compensation: bool = True,
             controller: Any = None, compile: CompileOptions | None = None,
             **run_kwargs: Any) -> SimulationResult:
    """Build a :class:`Simulator` and run it once.

    Parameters
    ----------
    road : RoadProfile
        Road heights and rates; its uniform time step is the integration step.
    active : bool
        Active (hydraulic actuators) or passive plant.
    parameters : Parameters, optional
        Plant parameters (default: the paper's).
    actuator : {"force", "valve"}
        Input meaning of the active plant (see :func:`model.dynamics.build_plant`).
    valve_lag, compensation : bool
        Options of :func:`model.dynamics.build_plant`.
    controller : Controller, casadi.Function, control.LTI or callable, optional
        Feedback law (as for :class:`Simulator`); without it the inputs are open-loop
        commands.
    compile : CompileOptions, optional
        ``CompileOptions(enabled=False)`` runs on CasADi's virtual machine.
    **run_kwargs
        Keywords of :meth:`Simulator.run` (``theta``, ``inputs``, ``torque_x``,
        ``torque_y``, ``x0``, ``settings``).

    Returns
    -------
    SimulationResult
        The run.
    """
    sim = Simulator(active, actuator, valve_lag, compensation, controller, compile)
    return sim.run(road, parameters, **run_kwargs)
