"""The linearised plant against the nonlinear simulator: a small one-sided bump on both.

:func:`bump_agreement` drives the passive vehicle's nonlinear simulator and its
linearisation at rest, discretised with a zero-order hold at the simulator's step
(exact for the road, which the simulator holds over each step), over the same
one-sided bump, and compares the body heave and pitch (docs/lqr.md, "Linearisation").
"""

from __future__ import annotations

from typing import Any

import numpy as np

from model.dynamics import build_plant
from model.parameters import Parameters
from model.roads.profile import time_grid
from model.roads.profiles import bump_road
from model.simulation import Simulator
from model.workbench.validation import require_positive

from analysis.linear.system import linear_system

__all__ = ["BUMP_COORDINATES", "bump_difference", "bump_agreement"]

BUMP_COORDINATES = ("z_c", "pitch")
"""The coordinates compared on the bump: body heave [m] and pitch [rad]."""

_DURATION = 4.0
_STEP = 1e-3
_LENGTH = 2.0
_SPEED = 10.0


def bump_difference(amplitude: float, simulator: Simulator | None = None,
                    parameters: Parameters | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Nonlinear minus linear response to a bump under the left wheels, per unit amplitude.

    Parameters
    ----------
    amplitude : float
        Bump height [m] (2 m long, at 10 m/s, left wheels only, 4 s at 1 ms).
    simulator : Simulator, optional
        The passive vehicle's simulator (default: built).
    parameters : Parameters, optional
        Plant parameters (default: the paper's).

    Returns
    -------
    difference, linear : ndarray, shape (n_t, 2)
        ``(nonlinear - linear) / amplitude`` and ``linear / amplitude`` of
        :data:`BUMP_COORDINATES` [m/m, rad/m].
    """
    import control

    require_positive("bump amplitude", amplitude, "m")
    parameters = parameters or Parameters()
    sim = simulator if simulator is not None else Simulator(active=False)
    sys = linear_system(build_plant(active=False), parameters)
    t = time_grid(_DURATION, _STEP)
    road = bump_road(t, amplitude=amplitude, length=_LENGTH, speed=_SPEED, side="left")
    res = sim.run(road, parameters)
    w = np.column_stack([road.height, road.rate, np.zeros((t.size, 2))])
    lin = control.forced_response(control.c2d(sys, _STEP, "zoh"), t, w.T, return_states=True)
    idx = [sys.state_labels.index(n) for n in BUMP_COORDINATES]
    x_lin = np.asarray(lin.states)[idx].T
    return (res.states[:, idx] - x_lin) / amplitude, x_lin / amplitude


def bump_agreement(amplitude: float = 1e-3, parameters: Parameters | None = None
                   ) -> dict[str, Any]:
    """How closely the linear model follows the nonlinear simulator on a small bump.

    Parameters
    ----------
    amplitude : float
        Bump height [m]; the bump of half that height is run too.
    parameters : Parameters, optional
        Plant parameters (default: the paper's).

    Returns
    -------
    dict
        ``amplitude_m``; and per coordinate of :data:`BUMP_COORDINATES`:
        ``relative_difference`` (largest ``|nonlinear - linear|`` over the
        linear peak at ``amplitude``), ``halving_ratio`` (that difference at
        ``amplitude`` over the one at half of it: 2 when it is the damper's
        quadratic term) and ``remainder`` (``|2 e(A/2) - e(A)|``, the difference
        extrapolated to zero amplitude, over the peak: the integrator's error).
    """
    sim = Simulator(active=False)
    e1, x1 = bump_difference(amplitude, sim, parameters)
    e2, _ = bump_difference(amplitude / 2, sim, parameters)
    peak = np.max(np.abs(x1), axis=0)
    rel1 = np.max(np.abs(e1), axis=0) / peak
    rel2 = np.max(np.abs(e2), axis=0) / peak
    remainder = np.max(np.abs(2 * e2 - e1), axis=0) / peak
    return {"amplitude_m": float(amplitude),
            "relative_difference": dict(zip(BUMP_COORDINATES, map(float, rel1))),
            "halving_ratio": dict(zip(BUMP_COORDINATES, map(float, rel1 / rel2))),
            "remainder": dict(zip(BUMP_COORDINATES, map(float, remainder)))}
