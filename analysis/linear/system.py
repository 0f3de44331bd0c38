"""The linearised plant as a named python-control state-space model.

The matrices come from :func:`model.linear.linearize`: CasADi's exact
Jacobians of the equations that the simulator integrates (nobody re-derives
them here). :func:`linear_system` wraps them in a named
:class:`control.StateSpace` (python-control's ``states``/``inputs``/
``outputs``/``name`` keywords).

Signals and units: states as :mod:`model.dynamics` (positions [m, rad],
rates [m/s, rad/s], load pressures in MPa, valve openings [m]); inputs are
the plant's inputs (desired forces ``F_d`` [N] or valve openings ``x_v`` [m])
followed by the disturbances ``u_r1..4`` [m], ``du_r1..4`` [m/s], ``T_x``,
``T_y`` [N m]; outputs are the plant's named outputs in SI units (pressures
``P_L`` in Pa).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

import numpy as np

from model.dynamics import Plant
from model.linear import LinearModel, linearize
from model.parameters import Parameters

if TYPE_CHECKING:
    import control

__all__ = ["INPUT_SETS", "linear_model_matrices", "linear_system"]

INPUT_SETS = ("all", "control", "disturbance")
"""Input selections of :func:`linear_system`."""


InputSet = Literal["all", "control", "disturbance"]


def linear_model_matrices(lin: LinearModel, inputs: InputSet = "all"
                          ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                     tuple[str, ...]]:
    """``A, B, C, D`` and input names of a :class:`model.linear.LinearModel`.

    Parameters
    ----------
    lin : LinearModel
        From :func:`model.linear.linearize`.
    inputs : {"all", "control", "disturbance"}
        ``"all"``: plant inputs then disturbances (``B = [B E]``,
        ``D = [D F]``); ``"control"``: plant inputs only; ``"disturbance"``:
        disturbances only.

    Returns
    -------
    A, B, C, D : ndarray
    input_names : tuple of str
    """
    if inputs not in INPUT_SETS:
        raise ValueError(f"unknown input set {inputs!r}; valid: {', '.join(INPUT_SETS)}")
    if inputs == "control" and not lin.input_names:
        raise ValueError("the passive plant has no control inputs: use inputs='disturbance' "
                         "or 'all'")
    if inputs == "all":
        B, D = np.hstack([lin.B, lin.E]), np.hstack([lin.D, lin.F])
        names = lin.input_names + lin.disturbance_names
    elif inputs == "control":
        B, D, names = lin.B, lin.D, lin.input_names
    else:
        B, D, names = lin.E, lin.F, lin.disturbance_names
    return lin.A, B, lin.C, D, tuple(names)


def linear_system(plant: Plant, parameters: Parameters | None = None,
                  x: np.ndarray | None = None, u: np.ndarray | None = None,
                  d: np.ndarray | None = None, inputs: InputSet = "all",
                  name: str | None = None) -> control.StateSpace:
    """The plant linearised at ``(x, u, d)`` as a named python-control model.

    Parameters
    ----------
    plant : Plant
        From :func:`model.dynamics.build_plant` (passive: 16 states; active:
        21, or 26 with the valve lag).
    parameters : Parameters, optional
        Plant parameters (default: the paper's).
    x, u, d : ndarray, optional
        Operating point: state (pressures in MPa), input, disturbance; rest
        (zeros) by default.
    inputs : {"all", "control", "disturbance"}
        Which inputs the model has (see :func:`linear_model_matrices`).
    name : str, optional
        System name (default ``"passive"``, ``"active_force"``...).

    Returns
    -------
    control.StateSpace
        ``dx/dt = A x + B w``, ``y = C x + D w`` in deviations from the
        operating point, with ``state_labels`` = plant states,
        ``input_labels`` = the selected inputs, ``output_labels`` = the
        plant's outputs.

    Examples
    --------
    >>> from model.dynamics import build_plant
    >>> sys = linear_system(build_plant(active=False))
    >>> sys.nstates, sys.ninputs
    (16, 10)
    """
    lin = linearize(plant, parameters, x, u, d)
    A, B, C, D, input_names = linear_model_matrices(lin, inputs)
    bad = [k for k, M in zip("ABCD", (A, B, C, D)) if not np.all(np.isfinite(M))]
    if bad:
        raise ValueError(f"the linearised model is not finite at this operating point "
                         f"({', '.join(bad)} hold NaN or infinity): choose a point nearer "
                         f"the vehicle's working range")
    if name is None:
        name = "passive" if not plant.active else f"active_{plant.actuator}" + (
            "_lag" if plant.valve_lag else "")
    import control

    return control.ss(A, B, C, D, states=list(lin.state_names), inputs=list(input_names),
                      outputs=list(lin.output_names), name=name)
