"""LQR state feedback on the linearised active plant, evaluated on the nonlinear one.

The design model is the active plant with the force-tracking actuator
(``actuator="force"``: inputs are desired forces ``F_d1..F_d5`` [N]),
linearised at rest by :func:`model.linear.linearize` (exact CasADi
Jacobians). By default the five force-loop states (``1/tau_F`` = 1000 1/s,
far above the mechanical modes) are residualised, i.e. the force loop is
taken as ideal, ``F_h = F_d / (1 + beta tau_F)``, and the gain acts on the 16
mechanical states; ``model="full"`` designs on all 21 states instead
(``docs/lqr.md`` compares the two).

Weights follow Bryson's rule in the spirit of Hrovat's survey (Automatica
33(10), 1997): each penalised signal ``s`` enters the cost as
``(s / s_max)^2`` with ``s_max`` its largest acceptable value
(:class:`LQRWeights`). Signals are the linearised outputs ``y = C x + D u``,
so the body accelerations, which depend on the force directly, are weighted
exactly through the cross term ``N``:

.. math::

    J = \\int_0^\\infty y^T W y + u^T R_u u \\, dt, \\qquad
    Q = C^T W C, \\quad N = C^T W D, \\quad R = D^T W D + R_u.

The state of the law (:attr:`LQRDesign.state_names`) is read from the
plant's measurements: body heave, roll and pitch, the *tyre deflections*
``z_us,i - u_r,i`` in place of the wheel heaves, the seat heave, and the
eight absolute rates. At a flat road it is the plant state; on a road it
regulates the body and the seat to their rest level and each wheel to its
road's height, so the feedback does not push the wheels off a raised road.

This module is in ``model`` (not ``analysis``) so that the tuning
(``python -m tuning.abc --controller lqr``, docs/tuning.md) and the analysis
both use it; :mod:`model.controllers.lqr` re-exports it. :class:`LQRDesigner` holds
the linearised design and check models, so that many weightings (one per
ABC candidate) are designed without linearising again.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import TYPE_CHECKING, Any, Literal, Mapping

import casadi as ca
import numpy as np

from model.dynamics import POSITION_NAMES, PRESSURE_SCALE, build_plant
from model.feedback import N_CONTROLLED
from model.integrator import Controller
from model.linear import LinearModel, linearize
from model.parameters import Parameters
from model.workbench.validation import require_real
from model.controllers.lqr_weights import INF, LQRWeights

if TYPE_CHECKING:
    import control

__all__ = [
    "LQRDesign",
    "DESIGN_MODELS",
    "design_model",
    "weight_matrices",
    "design_lqr",
    "lqr_controller",
    "closed_loop_poles",
    "design_summary",
    "LQRDesigner",
    "is_stable",
    "DEFAULT_FORCE_BOUND",
    "PLANT_STATE_NAMES",
    "gain_on_plant_states",
]

DESIGN_MODELS = ("reduced", "full")
"""``reduced``: 16 mechanical states, ideal force loop; ``full``: 21 states."""
DesignModel = Literal["reduced", "full"]

_MECH_MEAS = ("z_c", "roll", "pitch", "tyre_defl1", "tyre_defl2", "tyre_defl3", "tyre_defl4",
              "z_us5", "dz_c", "droll", "dpitch", "v_us1", "v_us2", "v_us3", "v_us4", "v_us5")
"""Measurements that give the 16 mechanical LQR states, in plant-state order."""
_PRESSURE = tuple(f"p_L{i}" for i in range(1, N_CONTROLLED + 1))
PLANT_STATE_NAMES = (POSITION_NAMES + tuple("d" + n for n in POSITION_NAMES) + _PRESSURE)
"""States of the force plant ``build_plant(True, "force")`` in its order, as its linear models
name them (``python -m analysis.linearize``): the LQR's states are these, in this order, read
under other names (:func:`gain_on_plant_states`)."""
DEFAULT_FORCE_BOUND = 500.0
"""Largest commanded force [N] of a controller in the comparisons and of the tuned LQR: the
ABCF's output-centre bound (docs/tuning.md; ``tuning.settings.DEFAULT_BOUNDS`` is built from it),
so that ABCF and LQR have equal authority (docs/comparison.md)."""


@dataclass(frozen=True)
class LQRDesign:
    """Result of :func:`design_lqr`.

    Attributes
    ----------
    K : ndarray, shape (5, n)
        State-feedback gain, ``F_d = -K x`` [N per state unit].
    S : ndarray, shape (n, n)
        Solution of the algebraic Riccati equation.
    state_names : tuple of str
        The states ``x`` that ``K`` multiplies: plant measurements (the tyre
        deflections stand for the wheel heaves, see the module notes) and,
        with ``model="full"``, the load pressures ``p_L1..5`` [MPa].
    input_names : tuple of str
        ``F_d1..F_d5`` [N].
    A, B : ndarray
        Design model ``dx/dt = A x + B u``.
    Q, R, N : ndarray
        Weight matrices of the cost ``x^T Q x + u^T R u + 2 x^T N u``.
    poles : ndarray of complex
        Closed-loop poles of the design model, ``eig(A - B K)`` [1/s].
    frequencies_hz, damping : ndarray
        Their natural frequencies ``|p| / 2 pi`` [Hz] and damping ratios.
    weights : LQRWeights
        The weights of the design.
    model : str
        ``"reduced"`` or ``"full"``.
    friction : bool
        Whether the design model kept the linearised friction.
    parameters : Parameters
        Nominal parameters of the design (the law saturates at their ``A_p P_s``).
    """

    K: np.ndarray
    S: np.ndarray
    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    A: np.ndarray
    B: np.ndarray
    Q: np.ndarray
    R: np.ndarray
    N: np.ndarray
    poles: np.ndarray
    frequencies_hz: np.ndarray
    damping: np.ndarray
    weights: LQRWeights
    model: str
    friction: bool
    parameters: Parameters

    @property
    def max_force(self) -> float:
        """Saturation of the commanded forces ``A_p P_s`` [N] (nominal parameters)."""
        return self.parameters.hydraulics.max_force

    def weights_dict(self) -> dict[str, Any]:
        """JSON-serialisable description of the design's weights and options.

        Returns
        -------
        dict
            ``{"weights": LQRWeights.to_dict(), "model": ..., "friction": ...,
            "max_force_N": ...}``.
        """
        return {"weights": self.weights.to_dict(), "model": self.model,
                "friction": self.friction, "max_force_N": self.max_force}


def design_model(parameters: Parameters | None = None, model: DesignModel = "reduced",
                 friction: bool = False) -> control.StateSpace:
    """The linear model the LQR is designed on, as a named python-control model.

    Parameters
    ----------
    parameters : Parameters, optional
        Nominal plant parameters (default: the paper's).
    model : {"reduced", "full"}
        ``"full"``: the 21-state active plant (force actuator) linearised at
        rest. ``"reduced"``: its five load-pressure states residualised
        (singular perturbation: ``dp_L/dt = 0``), which leaves the 16
        mechanical states and an ideal force loop ``F_h = F_d/(1 + beta tau_F)``.
    friction : bool
        Keep the friction of eq. 7 linearised at rest (a viscous damper of
        ``mu pi / 0.02`` = 3 142 N s/m per actuator). Default ``False``:
        design with ``mu = 0``, because that slope only holds for
        ``|v| < 0.01`` m/s and the friction is bounded by ``mu`` = 20 N.

    Returns
    -------
    control.StateSpace
        Inputs ``F_d1..5`` [N], outputs the active plant's outputs, states
        named as in :attr:`LQRDesign.state_names`.
    """
    import control  # python-control imports pyplot: only when a model is asked for

    m = _design_model(parameters or Parameters(), model, friction)
    return control.ss(m.A, m.B, m.C, m.D, states=list(m.state_names),
                      inputs=list(m.input_names), outputs=list(m.output_names),
                      name=f"lqr_design_{model}")


def _design_model(parameters: Parameters, model: str, friction: bool) -> LinearModel:
    """The design model as a :class:`model.linear.LinearModel` (states named for the LQR)."""
    if model not in DESIGN_MODELS:
        raise ValueError(f"unknown design model {model!r}; valid: {', '.join(DESIGN_MODELS)}")
    plant = build_plant(True, "force")
    p = parameters if friction else parameters.with_overrides({"mu": 0.0})
    lin = linearize(plant, p)
    A, B, E, C, D, F = lin.A, lin.B, lin.E, lin.C, lin.D, lin.F
    names = _MECH_MEAS + _PRESSURE
    if model == "reduced":
        n_mech = len(_MECH_MEAS)      # 16 mechanical states, then the 5 pressures
        m, r = slice(0, n_mech), slice(n_mech, n_mech + len(_PRESSURE))
        Arr_inv = np.linalg.inv(A[r, r])
        A_, B_ = A[m, m] - A[m, r] @ Arr_inv @ A[r, m], B[m] - A[m, r] @ Arr_inv @ B[r]
        C_, D_ = C[:, m] - C[:, r] @ Arr_inv @ A[r, m], D - C[:, r] @ Arr_inv @ B[r]
        E_, F_ = E[m] - A[m, r] @ Arr_inv @ E[r], F - C[:, r] @ Arr_inv @ E[r]
        A, B, E, C, D, F = A_, B_, E_, C_, D_, F_
        names = _MECH_MEAS
    return LinearModel(A, B, E, C, D, F, names, plant.input_names, plant.disturbance_names,
                       plant.output_names)


def weight_matrices(C: np.ndarray, D: np.ndarray, output_names: tuple[str, ...] | list[str],
                    weights: LQRWeights) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``Q, N, R`` of the LQR cost from weights on the outputs ``y = C x + D u``.

    Parameters
    ----------
    C : ndarray, shape (ny, n)
        Output matrix of the design model.
    D : ndarray, shape (ny, m)
        Feed-through matrix of the design model.
    output_names : sequence of str
        Names of the ``ny`` outputs.
    weights : LQRWeights
        Largest acceptable values of the outputs and the force.

    Returns
    -------
    Q : ndarray, shape (n, n)
        ``C^T W C``.
    N : ndarray, shape (n, m)
        ``C^T W D``.
    R : ndarray, shape (m, m)
        ``D^T W D + I / force^2``.

    Notes
    -----
    With ``W = diag(1 / s_max^2)`` over the penalised outputs,
    ``y^T W y + u^T R_u u = x^T Q x + u^T R u + 2 x^T N u`` exactly.

    Raises
    ------
    ValueError
        For a weighted output that the model does not have.
    """
    C, D = np.asarray(C, float), np.asarray(D, float)
    names = list(output_names)
    m = D.shape[1]
    w = np.zeros(len(names))
    for name, value in weights.output_weights().items():
        if name not in names:
            raise ValueError(f"LQR weight on unknown output {name!r}; valid: {', '.join(names)}")
        w[names.index(name)] += value
    keep = w > 0
    Ck, Dk, wk = C[keep], D[keep], w[keep]
    Q = Ck.T @ (wk[:, None] * Ck)
    N = Ck.T @ (wk[:, None] * Dk)
    R = Dk.T @ (wk[:, None] * Dk)
    if math.isfinite(weights.force):
        R = R + np.eye(m) / weights.force**2
    return 0.5 * (Q + Q.T), N, 0.5 * (R + R.T)


def design_lqr(parameters: Parameters | None = None,
               weights: LQRWeights | Mapping[str, Any] | None = None,
               model: DesignModel = "reduced", friction: bool = False) -> LQRDesign:
    """LQR gain for the active plant with the force actuator.

    Parameters
    ----------
    parameters : Parameters, optional
        Nominal parameters (default: the paper's).
    weights : LQRWeights or mapping, optional
        Largest acceptable values (default :class:`LQRWeights`); a mapping is
        passed to ``LQRWeights(**weights)`` (e.g. :meth:`LQRWeights.to_dict`).
    model : {"reduced", "full"}
        Design model (see :func:`design_model`).
    friction : bool
        Keep the linearised friction in the design model (see :func:`design_model`).

    Returns
    -------
    LQRDesign

    Notes
    -----
    Solved by ``control.lqr(A, B, Q, R, N, method="scipy")`` (no Slycot),
    minimising

    .. math:: J = \\int_0^\\infty x^T Q x + u^T R u + 2 x^T N u \\, dt

    with ``Q, R, N`` from :func:`weight_matrices`.

    Raises
    ------
    ValueError
        For bad weights, or when ``R`` is not positive definite (no effort
        weight and too few acceleration weights).
    """
    return LQRDesigner(parameters or Parameters(), model, friction).design(weights)


def _as_weights(weights: LQRWeights | Mapping[str, Any] | None) -> LQRWeights:
    weights = LQRWeights() if weights is None else weights
    if isinstance(weights, Mapping):
        unknown = set(weights) - {f.name for f in fields(LQRWeights)}
        if unknown:
            raise ValueError(f"unknown LQR weight(s) {sorted(unknown)}; valid: "
                             + ", ".join(f.name for f in fields(LQRWeights)))
        weights = LQRWeights(**weights)
    if not isinstance(weights, LQRWeights):
        raise ValueError(f"weights must be LQRWeights or a mapping, got {type(weights).__name__}")
    return weights


class LQRDesigner:
    """LQR designs for one set of nominal parameters, linearising the plant once.

    Parameters
    ----------
    parameters : Parameters, optional
        Nominal parameters (default: the paper's).
    model : {"reduced", "full"}
        Design model (see :func:`design_model`).
    friction : bool
        Keep the linearised friction in the design model.

    Notes
    -----
    The design model and the full 21-state check model of
    :func:`closed_loop_poles` (with friction) are built on first use and
    kept; :meth:`design` then costs one Riccati solution (about a
    millisecond), which is what the tuning of the weights needs.
    """

    def __init__(self, parameters: Parameters | None = None, model: DesignModel = "reduced",
                 friction: bool = False) -> None:
        self.parameters = parameters or Parameters()
        self.model = model
        self.friction = bool(friction)
        self._dm = _design_model(self.parameters, model, self.friction)
        self._check: LinearModel | None = None

    @property
    def state_names(self) -> tuple[str, ...]:
        """States the gain multiplies (:attr:`LQRDesign.state_names`)."""
        return tuple(self._dm.state_names)

    def design(self, weights: LQRWeights | Mapping[str, Any] | None = None) -> LQRDesign:
        """The LQR design of these weights (see :func:`design_lqr`).

        Parameters
        ----------
        weights : LQRWeights or mapping, optional
            Largest acceptable values (default :class:`LQRWeights`); a mapping is
            passed to ``LQRWeights(**weights)``.

        Returns
        -------
        LQRDesign
            The gain, the Riccati solution and the design model's closed-loop poles.

        Raises
        ------
        ValueError
            Bad weights, ``R`` not positive definite, or no stabilising
            solution of the Riccati equation.
        """
        import control  # python-control imports pyplot: only when a design is made

        weights = _as_weights(weights)
        dm = self._dm
        Q, N, R = weight_matrices(dm.C, dm.D, dm.output_names, weights)
        if np.min(np.linalg.eigvalsh(R)) <= 1e-12 * max(1.0, np.max(np.abs(R))):
            raise ValueError("the LQR input weight R is not positive definite with these "
                             "parameters and weights: give the force a finite largest "
                             "acceptable value, or check the parameters")
        try:
            K, S, E = control.lqr(dm.A, dm.B, Q, R, N, method="scipy")
        except (np.linalg.LinAlgError, ValueError) as exc:
            raise ValueError(f"the LQR Riccati equation has no stabilising solution with "
                             f"these weights ({exc})") from None
        K, S, E = np.asarray(K), np.asarray(S), np.asarray(E)
        if not np.all(np.isfinite(K)):
            raise ValueError("the LQR Riccati equation has no stabilising solution with "
                             "these weights (non-finite gain)")
        order = np.lexsort((E.imag, np.abs(E)))
        E = E[order]
        mag = np.abs(E)
        return LQRDesign(K=K, S=S, state_names=dm.state_names, input_names=dm.input_names,
                         A=dm.A, B=dm.B, Q=Q, R=R, N=N, poles=E,
                         frequencies_hz=mag / (2 * math.pi),
                         damping=np.where(mag > 0, -E.real / np.where(mag > 0, mag, 1.0), 1.0),
                         weights=weights, model=self.model, friction=self.friction,
                         parameters=self.parameters)

    def closed_loop_poles(self, design: LQRDesign) -> np.ndarray:
        """:func:`closed_loop_poles` of ``design`` on these nominal parameters, with friction.

        Parameters
        ----------
        design : LQRDesign
            A design of this designer (:meth:`design`).

        Returns
        -------
        ndarray of complex
            The poles of the full 21-state closed loop, sorted by magnitude [1/s].
        """
        if self._check is None:
            self._check = _design_model(self.parameters, "full", True)
        return _poles(self._check, design, None)


def is_stable(poles: np.ndarray, margin: float = 0.0) -> bool:
    """Whether every pole has a real part below ``-margin`` (and is finite).

    Parameters
    ----------
    poles : ndarray of complex
        Closed-loop poles [1/s].
    margin : float
        Stability margin [1/s] (default 0).

    Returns
    -------
    bool
        ``True`` when all poles are finite with real parts below ``-margin``.
    """
    poles = np.asarray(poles)
    return bool(np.all(np.isfinite(poles)) and np.all(poles.real < -margin))


def lqr_controller(design: LQRDesign, name: str = "lqr",
                   force_bound: float | None = None) -> Controller:
    """The design's state feedback as a CasADi law on the plant's measurements.

    Parameters
    ----------
    design : LQRDesign
        The design (:func:`design_lqr`).
    name : str
        Function name (C symbol).
    force_bound : float, optional
        Largest commanded force [N] (equal authority with the ABCF, whose
        centres are bounded: docs/comparison.md); default, and never more
        than, ``A_p P_s``.

    Returns
    -------
    Controller
        ``law(m, theta) -> F_d`` for ``build_plant(True, "force")``, with
        ``theta`` = ``K`` flattened row by row (a run-time parameter of the
        compiled code) and the design's ``K`` as default.

    Notes
    -----
    ``F_d = sat(-K x, min(force_bound, A_p P_s))`` with ``x`` read from the measurements named
    in :attr:`LQRDesign.state_names`; a load pressure ``p_L,i`` [MPa] is
    ``F_h,i / (A_p PRESSURE_SCALE)`` with the nominal ``A_p``. The saturation
    at ``A_p P_s`` (nominal) is what the actuator can deliver.
    """
    plant = build_plant(True, "force")
    m = ca.SX.sym("m", len(plant.measurement_names))
    n_u, n_x = design.K.shape
    th = ca.SX.sym("theta", n_u * n_x)
    K = ca.reshape(th, n_x, n_u).T      # row-major flattening of K
    A_p = design.parameters.hydraulics.A_p
    x = []
    for s in design.state_names:
        if s.startswith("p_L"):
            x.append(m[plant.measurement_index("F_h" + s[3:])] / (A_p * PRESSURE_SCALE))
        else:
            x.append(m[plant.measurement_index(s)])
    u = -ca.mtimes(K, ca.vertcat(*x))
    F_max = design.max_force
    if force_bound is not None:
        bound = require_real("force bound", force_bound)
        if not bound > 0:
            raise ValueError(f"force bound must be a positive force, got {bound:g} N")
        F_max = min(F_max, bound)
    u = ca.fmin(ca.fmax(u, -F_max), F_max)
    return Controller(ca.Function(name, [m, th], [u], ["m", "theta"], ["F_d"]),
                      theta=tuple(float(v) for v in design.K.ravel()), name=name)


def gain_on_plant_states(K: np.ndarray, state_names: tuple[str, ...] | list[str]
                         ) -> np.ndarray:
    """An LQR gain on the force plant's states, in :data:`PLANT_STATE_NAMES` order.

    The LQR reads its states from the plant's measurements (module notes):
    ``tyre_defl_i = z_us,i - u_r,i`` stands for the wheel heave ``z_us,i``
    and ``v_us,i`` for ``dz_us,i``; the other names are the plant's. On a
    flat road (``u_r = 0``) the law is ``F_d = -K_plant x`` with ``x`` the
    plant's state, so ``A - B K_plant`` of the plant's linear model (same
    state order) is the closed loop whose poles :func:`closed_loop_poles`
    reports. States the gain does not use (the pressures of a reduced
    design) get zero columns.

    Parameters
    ----------
    K : ndarray, shape (5, n)
        The gain [N per state unit] on ``state_names``.
    state_names : sequence of str
        Its states (:attr:`LQRDesign.state_names`).

    Returns
    -------
    ndarray, shape (5, 21)
        ``K_plant`` [N per state unit: m, rad, m/s, rad/s, MPa].

    Raises
    ------
    ValueError
        For a state name that is not one of the LQR's.
    """
    K = np.asarray(K, float)
    names = list(state_names)
    lqr_names = _MECH_MEAS + _PRESSURE
    unknown = [s for s in names if s not in lqr_names]
    if unknown or K.ndim != 2 or K.shape[1] != len(names):
        raise ValueError(f"gain of shape {K.shape} on states {names}: expected one column per "
                         f"state of {', '.join(lqr_names)}")
    out = np.zeros((K.shape[0], len(PLANT_STATE_NAMES)))
    out[:, [lqr_names.index(s) for s in names]] = K
    return out


def closed_loop_poles(design: LQRDesign, parameters: Parameters | None = None,
                      friction: bool = True, sample_time: float | None = None) -> np.ndarray:
    """Poles of the full 21-state linearised plant closed by the design's gain.

    Parameters
    ----------
    design : LQRDesign
        The design (:func:`design_lqr`).
    parameters : Parameters, optional
        Plant parameters (default: the design's).
    friction : bool
        Keep the friction linearised at rest in the plant (the real plant has it).
    sample_time : float, optional
        With a sample time [s]: the law is sampled and held (zero-order
        hold) as in the simulator, and the poles returned are those of the
        discrete closed loop mapped back to ``log(z) / h`` [1/s].

    Returns
    -------
    ndarray of complex
        Sorted by magnitude [1/s].
    """
    parameters = parameters or design.parameters
    return _poles(_design_model(parameters, "full", friction), design, sample_time)


def _poles(full: LinearModel, design: LQRDesign, sample_time: float | None) -> np.ndarray:
    """Poles of the 21-state model ``full`` closed by the design's gain, sorted by magnitude."""
    n_x, n_u = full.B.shape
    K = np.zeros((n_u, n_x))
    K[:, [full.state_names.index(s) for s in design.state_names]] = design.K
    if sample_time is None:
        E = np.linalg.eigvals(full.A - full.B @ K)
    else:
        from scipy.signal import cont2discrete
        Ad, Bd, *_ = cont2discrete((full.A, full.B, np.eye(n_x), np.zeros((n_x, n_u))),
                                   sample_time)
        E = np.log(np.linalg.eigvals(Ad - Bd @ K).astype(complex)) / sample_time
    return E[np.lexsort((E.imag, np.abs(E)))]


def design_summary(design: LQRDesign, force_bound: float | None = None) -> str:
    """Plain-text report of a design: weights, gain, closed-loop poles and damping.

    Parameters
    ----------
    design : LQRDesign
        The design (:func:`design_lqr`).
    force_bound : float, optional
        The bound [N] the runs shown beside the report clip the commanded
        forces to (equal authority), said beside the design's own saturation.

    Returns
    -------
    str
        The report, several lines.
    """
    lines = [f"LQR design on the {design.model} model ({len(design.state_names)} states, "
             f"friction {'linearised' if design.friction else 'left out'}); the law "
             f"saturates at A_p P_s = +-{design.max_force:.0f} N"]
    if force_bound is not None:
        lines.append(f"in the runs shown, every controller's commanded forces are clipped "
                     f"to +-{force_bound:g} N (equal authority)")
    lines.append("largest acceptable values: " + ", ".join(
        f"{k}={'-' if v == INF else f'{v:g}'}" for k, v in design.weights.to_dict().items()
        if k != "outputs") + "".join(f", {n}={v}" for n, v in design.weights.to_dict()["outputs"]))
    lines.append("")
    lines.append(f"gain K [N per state unit], F_d = -K x: a row per state, a column per "
                 f"commanded force {design.input_names[0]}..{design.input_names[-1]}:")
    lines.append(f"{'state':>11}" + "".join(f"{n:>12}" for n in design.input_names))
    for j, s in enumerate(design.state_names):
        lines.append(f"{s:>11}" + "".join(f"{design.K[i, j]:>12.4g}"
                                          for i in range(design.K.shape[0])))
    lines.append("")
    lines.append("closed-loop poles of the design model:")
    lines.append(f"{'pole [1/s]':>26} {'f_n [Hz]':>9} {'zeta':>7}")
    for p, f, z in zip(design.poles, design.frequencies_hz, design.damping):
        if p.imag < 0:
            continue
        txt = f"{p.real:.4g} + {p.imag:.4g}j" if p.imag > 0 else f"{p.real:.4g}"
        lines.append(f"{txt:>26} {f:>9.3f} {z:>7.3f}")
    return "\n".join(lines)
