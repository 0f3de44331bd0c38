"""The ABCF controller: five Mamdani controllers wired to the active plant.

Controller ``i`` sees the error ``e_i = 0 - z_s,i`` at corner ``i`` (``e_5 =
0 - z_us5`` for the seat) and its rate, and commands a desired actuator force
(``actuator="force"``, the reading recorded in docs/fuzzy.md and
docs/model.md): ``F_d,i = u_i`` at the corners and ``F_d,5 = -u_5`` at the
seat, so that a positive output pushes the controlled mass up. With
``actuator="valve"`` the output times ``valve_gain`` [m/N] is the valve
opening instead (the direct reading).

The controller parameters ``theta`` are the 5 x 7 output centres (column
``i`` = controller ``i``, in N) followed by the 2 x 5 input gains; they are
run-time inputs of the compiled code, so a candidate never recompiles. This
module is used by :mod:`tuning` (which tunes the centres) and :mod:`analysis`
(which compares the tuned vehicle) alike.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from model.dynamics import ACTUATORS, Plant, build_plant
from model.feedback import CONTROLLED_POINTS, N_CONTROLLED, controlled_signals
from model.integrator import Controller
from model.workbench.validation import require_choice, require_positive

from fuzzy.controller import mamdani_bank
from fuzzy.rules import N_SETS
from fuzzy.settings import FuzzySettings

__all__ = ["ClosedLoopSettings", "abcf_controller", "pack_theta", "format_centres_table",
           "N_CONTROLLERS", "N_CENTRES", "N_THETA", "CONTROLLED_POINTS", "TABLE3"]

N_CONTROLLERS = N_CONTROLLED
"""Number of fuzzy controllers: one per controlled point (4 corners and the seat)."""
N_CENTRES = N_SETS
"""Output centres per controller: one per fuzzy set (Table 1 has 7 x 7 rules)."""
N_THETA = N_CONTROLLERS * N_CENTRES + 2 * N_CONTROLLERS
"""Length of the controller parameter vector: centres, then the two input gains of each."""

TABLE3 = np.array([
    [0, 0, 0, 0, 0],
    [-30.1142, -30.0183, -31.0642, -31.1257, -30.112],
    [-220.6008, -220.5655, -226.0205, -226.0657, -220.6018],
    [-0.0382, -0.0382, -0.0422, -0.0422, -0.0382],
    [220.4156, 220.4509, 225.959, 225.8539, 220.1066],
    [29.7895, 29.8854, 31.0394, 30.9779, 30.0895],
    [0, 0, 0, 0, 0],
]).T
"""The paper's Table 3: row ``i`` = controller ``i + 1``, columns c1..c7 [N]."""


@dataclass(frozen=True)
class ClosedLoopSettings:
    """How the fuzzy controllers close the loop.

    Parameters
    ----------
    fuzzy : FuzzySettings
        AND, implication and defuzzification (default product/product/COG).
    actuator : {"force", "valve"}
        Force-command reading (default) or direct valve reading (docs/fuzzy.md).
    gain_e : float
        Error gain ``g_e`` [1/m]: the error that reaches the edge of the
        normalised universe is ``1/g_e`` (default 50 1/m: 2 cm).
    gain_de : float
        Error-rate gain ``g_de`` [s/m] (default 5 s/m: 0.2 m/s).
    valve_gain : float
        With ``actuator="valve"``: metres of valve opening per unit of
        controller output [m/N] (default 1e-5: 300 N of output = 3 mm).
    compensation, valve_lag : bool
        Options of the force-tracking law and the valve (see
        :func:`model.dynamics.build_plant`).
    """

    fuzzy: FuzzySettings = field(default_factory=FuzzySettings)
    actuator: str = "force"
    gain_e: float = 50.0
    gain_de: float = 5.0
    valve_gain: float = 1e-5
    compensation: bool = True
    valve_lag: bool = False

    def __post_init__(self) -> None:
        require_choice("actuator", self.actuator, ACTUATORS)
        for name, unit in (("gain_e", "1/m"), ("gain_de", "s/m"), ("valve_gain", "m/N")):
            require_positive(name, getattr(self, name), unit)
        for name in ("compensation", "valve_lag"):  # e.g. read from a hand-edited file
            value = getattr(self, name)
            if not isinstance(value, (bool, np.bool_)):
                raise ValueError(f"{name} must be true or false, got {value!r}")
            object.__setattr__(self, name, bool(value))

    def plant(self) -> Plant:
        """The active plant these settings drive.

        Returns
        -------
        Plant
            ``build_plant(True, actuator, valve_lag, compensation)``.
        """
        return build_plant(True, self.actuator, self.valve_lag, self.compensation)

    def gains(self) -> np.ndarray:
        """Input gains of the five controllers.

        Returns
        -------
        ndarray, shape (2, 5)
            Row 0 ``g_e`` [1/m], row 1 ``g_de`` [s/m].
        """
        return np.tile([[self.gain_e], [self.gain_de]], (1, N_CONTROLLERS))


def pack_theta(centres: np.ndarray, gains: np.ndarray) -> np.ndarray:
    """Controller parameter vector from centres and gains.

    Parameters
    ----------
    centres : ndarray, shape (5, 7)
        Output centres of the five controllers [N].
    gains : ndarray, shape (2, 5)
        Input gains (:meth:`ClosedLoopSettings.gains`): ``g_e`` [1/m], ``g_de`` [s/m].

    Returns
    -------
    ndarray, shape (45,)
        The centres row by row, then the gains column by column.

    Raises
    ------
    ValueError
        For centres of another shape.
    """
    centres = np.asarray(centres, float)
    if centres.shape != (N_CONTROLLERS, N_CENTRES):
        raise ValueError(f"centres must have shape ({N_CONTROLLERS}, {N_CENTRES}), "
                         f"got {centres.shape}")
    return np.concatenate([centres.ravel(), np.asarray(gains, float).ravel(order="F")])


def format_centres_table(centres: np.ndarray, reference: np.ndarray | None = None) -> str:
    """Centres as text in the layout of the paper's Table 3.

    Parameters
    ----------
    centres : ndarray, shape (5, 7)
        Output centres of the five controllers [N].
    reference : ndarray, shape (5, 7), optional
        Centres to print under each row, labelled ``(paper)`` [N].

    Returns
    -------
    str
        Rows c1..c7, one column per controller.
    """
    lines = ["Center " + "".join(f"{'Controller ' + str(i + 1):>14s}"
                                 for i in range(N_CONTROLLERS))]
    for k in range(centres.shape[1]):
        lines.append(f"c{k + 1:<6d}" + "".join(f"{centres[i, k]:14.4f}"
                                               for i in range(N_CONTROLLERS)))
        if reference is not None:
            lines.append(f"{'(paper)':7s}" + "".join(f"{reference[i, k]:14.4f}"
                                                     for i in range(N_CONTROLLERS)))
    return "\n".join(lines)


def abcf_controller(plant: Plant, settings: ClosedLoopSettings,
                    name: str = "abcf") -> Controller:
    """The five Mamdani controllers as one :class:`model.integrator.Controller`.

    Parameters
    ----------
    plant : Plant
        The active plant whose measurements the controllers read
        (:meth:`ClosedLoopSettings.plant`).
    settings : ClosedLoopSettings
        Fuzzy operators, actuator reading and input gains.
    name : str
        Function name (C symbol).

    Returns
    -------
    Controller
        ``law(m, theta) -> u``, ``theta`` = centres (5 x 7, row-major: controller by
        controller) then gains (2 x 5, column by column); see :func:`pack_theta`.
        The default ``theta`` has zero centres and the settings' gains.
    """
    bank = mamdani_bank(N_CONTROLLERS, settings.fuzzy, name=f"{name}_bank")
    m = ca.SX.sym("m", len(plant.measurement_names))
    th = ca.SX.sym("theta", N_THETA)
    centres = ca.reshape(th[:N_CONTROLLERS * N_CENTRES], N_CENTRES, N_CONTROLLERS)
    gains = ca.reshape(th[N_CONTROLLERS * N_CENTRES:], 2, N_CONTROLLERS)
    z, v = controlled_signals(plant, m)
    u = bank(-z, -v, centres, gains)
    cmd = ca.vertcat(u[:-1], -u[-1])  # seat: F_d,5 = -u_5 pushes the seat up
    if settings.actuator == "valve":
        cmd = cmd * settings.valve_gain
    theta0 = pack_theta(np.zeros((N_CONTROLLERS, N_CENTRES)), settings.gains())
    return Controller(ca.Function(name, [m, th], [cmd]), tuple(theta0), name)
