"""A feedback law given in another form, as the :class:`model.integrator.Controller` that closes the loop.

The closed loop (:func:`model.integrator.make_stepper`, :class:`model.simulation.Simulator`,
:class:`model.compute.batch.BatchCostRunner`) evaluates ``u = law(m, theta)`` once per step
on the plant's measurements ``m`` (:attr:`model.dynamics.Plant.measurement_names`, SI units)
and compiles it with the plant to C, so a law must be a CasADi expression of ``m``.
:func:`as_controller` makes one of

- a :class:`model.integrator.Controller` (returned as it is);
- a ``casadi.Function`` ``(m) -> u`` or ``(m, theta) -> u``;
- a python-control LTI system without states (a static gain ``u = D m``, a ``StateSpace``
  with ``nstates == 0`` or a ``TransferFunction`` of constants): its inputs are the
  measurements named by its input labels (any subset, any order) or, unlabelled, all of them
  in order; its outputs the plant's inputs (``F_d1..F_d5``, by label or in order); ``theta``
  is ``D`` row by row, so the gain can be tuned;
- a Python callable ``f(m)`` or ``f(m, theta)`` written with arithmetic that CasADi
  symbols support (``+ - * / **``, ``@`` with NumPy arrays, ``casadi.tanh``, ``fmin``...);
  it is called once with symbols and the expression it returns is compiled.

A law with a state of its own (a dynamic compensator) is refused: the closed loop has no
state for it.
"""

from __future__ import annotations

import re
import sys
from typing import Any, Callable, Sequence

import casadi as ca
import numpy as np

from model.dynamics import Plant
from model.integrator import Controller

__all__ = ["as_controller", "controller_from_function", "controller_from_callable",
           "controller_from_lti"]


def as_controller(law: Any, plant: Plant, *, theta: Sequence[float] | None = None,
                  name: str | None = None) -> Controller:
    """A feedback law of any supported form as a :class:`Controller` for ``plant``.

    Parameters
    ----------
    law : Controller, casadi.Function, control.LTI or callable
        The law (module docstring); ``None`` is not a law.
    plant : Plant
        The plant it closes (its measurements and inputs).
    theta : sequence of float, optional
        Default parameters of a law that takes them (a Function or callable of
        ``(m, theta)``); ignored for a :class:`Controller`, refused for an LTI system
        (whose parameters are its gain).
    name : str, optional
        The controller's name (a C identifier is made of it); default from the law.

    Returns
    -------
    Controller
        ``law(m, theta) -> u`` with ``m`` the plant's measurements and ``u`` its inputs.

    Raises
    ------
    TypeError
        For an object that is none of the supported forms, or a callable CasADi symbols
        cannot trace.
    ValueError
        For sizes or labels that do not fit the plant, or an LTI system with states.
    """
    if isinstance(law, Controller):
        return law
    if isinstance(law, ca.Function):
        return controller_from_function(law, plant, theta=theta, name=name)
    if _is_lti(law):
        if theta is not None:
            raise ValueError("an LTI controller's parameters are its gain D; give no theta")
        return controller_from_lti(law, plant, name=name)
    if callable(law):
        return controller_from_callable(law, plant, theta=theta, name=name)
    raise TypeError(f"a controller must be a model.integrator.Controller, a casadi.Function, "
                    f"a python-control LTI system or a callable, got {type(law).__name__}")


def controller_from_function(law: ca.Function, plant: Plant, *,
                             theta: Sequence[float] | None = None,
                             name: str | None = None) -> Controller:
    """A CasADi Function ``(m) -> u`` or ``(m, theta) -> u`` as a :class:`Controller`.

    Parameters
    ----------
    law : casadi.Function
        One or two inputs (the measurements, then the parameters), the inputs ``u`` as its
        first output.
    plant : Plant
        The plant it closes.
    theta : sequence of float, optional
        Default parameters; required when the Function takes parameters.
    name : str, optional
        Default: the Function's name.

    Returns
    -------
    Controller

    Raises
    ------
    ValueError
        For a Function of other inputs or outputs than the plant's.
    """
    n_m, n_u = len(plant.measurement_names), plant.nu
    if law.n_in() not in (1, 2) or law.n_out() < 1:
        raise ValueError(f"a controller Function takes (m) or (m, theta) and returns u; "
                         f"{law.name()!r} has {law.n_in()} inputs and {law.n_out()} outputs")
    if law.size_in(0) != (n_m, 1):
        raise ValueError(f"a controller Function's first input is the {n_m} measurements "
                         f"(a column, plant.measurement_names); {law.name()!r} takes "
                         f"{law.size_in(0)}")
    m = ca.SX.sym("m", n_m)
    n_th = int(law.numel_in(1)) if law.n_in() == 2 else 0
    th = ca.SX.sym("theta", n_th)
    u = law(m, ca.reshape(th, law.size_in(1))) if law.n_in() == 2 else law(m)
    u = u[0] if isinstance(u, (list, tuple)) else u
    default = _theta(theta, n_th, law.name())
    return _controller(m, th, ca.vec(u), default, name or law.name(), plant)


def controller_from_callable(law: Callable[..., Any], plant: Plant, *,
                             theta: Sequence[float] | None = None,
                             name: str | None = None) -> Controller:
    """A Python function ``f(m)`` or ``f(m, theta)`` as a :class:`Controller`.

    ``f`` is called once with CasADi symbols: ``m`` a ``casadi.SX`` column of the plant's
    measurements (``m[plant.measurement_index("z_s1")]`` is corner 1's body displacement
    [m]) and, when ``theta`` is given, ``theta`` a column of as many parameters.  It returns
    the plant's inputs (a CasADi column, a list or a NumPy array of expressions; for the
    force actuator the desired forces [N]).

    Parameters
    ----------
    law : callable
        ``f(m) -> u``, or ``f(m, theta) -> u`` when ``theta`` is given.
    plant : Plant
        The plant it closes.
    theta : sequence of float, optional
        Default parameters (tunable at run time without recompiling).
    name : str, optional
        Default: the function's ``__name__``.

    Returns
    -------
    Controller

    Raises
    ------
    TypeError
        When ``f`` cannot be called with CasADi symbols (NumPy or math functions that CasADi
        has no equivalent of, branches on a symbol's value).
    ValueError
        When it returns another number of inputs than the plant's.
    """
    n_m = len(plant.measurement_names)
    m = ca.SX.sym("m", n_m)
    n_th = 0 if theta is None else len(theta)
    th = ca.SX.sym("theta", n_th)
    label = getattr(law, "__name__", type(law).__name__)
    try:
        out = law(m) if theta is None else law(m, th)
        u = _column(out)
    except Exception as exc:  # noqa: BLE001: whatever the tracing raised, say what it needs
        raise TypeError(
            f"controller {label!r} cannot be traced with CasADi symbols ({type(exc).__name__}: "
            f"{exc}); write it with arithmetic CasADi supports (+ - * / **, @ with arrays, "
            f"casadi.tanh, casadi.fmin/fmax, casadi.if_else) on m, the measurements in the "
            f"order of plant.measurement_names") from exc
    if any(u[i].is_constant() and not np.isfinite(float(u[i])) for i in range(u.numel())):
        raise TypeError(f"controller {label!r} returns a non-finite constant where it was "
                        f"traced with CasADi symbols: float() and math functions of a symbol "
                        f"give NaN; use casadi's functions (casadi.tanh, casadi.fabs...)")
    return _controller(m, th, u, _theta(theta, n_th, label), name or label, plant)


def controller_from_lti(system: Any, plant: Plant, *, name: str | None = None) -> Controller:
    """A static python-control LTI system ``u = D m`` as a :class:`Controller`.

    Parameters
    ----------
    system : control.StateSpace or control.TransferFunction
        Without states.  Inputs: measurements by label (``control.ss([], [], [], D,
        inputs=["z_s1", ...])``) or, unlabelled, all of ``plant.measurement_names`` in order;
        outputs: the plant's inputs by label (``F_d1``...) or all in order.
    plant : Plant
        The plant it closes.
    name : str, optional
        Default: the system's name.

    Returns
    -------
    Controller
        ``theta`` is ``D`` flattened row by row (default: the system's ``D``).

    Raises
    ------
    ValueError
        For a system with states, or inputs or outputs that do not fit the plant.
    """
    import control  # noqa: PLC0415: python-control only for an LTI law

    ss = control.ss(system) if not isinstance(system, control.StateSpace) else system
    if ss.nstates:
        raise ValueError(f"LTI controller {ss.name!r} has {ss.nstates} states; the closed "
                         f"loop evaluates a static law u = law(m, theta) and integrates no "
                         f"controller state: give a static gain (nstates 0, e.g. "
                         f"control.ss([], [], [], D, inputs=..., outputs=...))")
    D = np.asarray(ss.D, float)
    cols = _pick(list(ss.input_labels), plant.measurement_names, "input", "measurement", ss.name)
    rows = _pick(list(ss.output_labels), plant.input_names, "output", "plant input", ss.name)
    m = ca.SX.sym("m", len(plant.measurement_names))
    th = ca.SX.sym("theta", D.size)
    K = ca.reshape(th, D.shape[1], D.shape[0]).T  # row-major flattening of D
    v = K @ ca.vertcat(*[m[i] for i in cols])
    u = ca.SX.zeros(plant.nu)
    for r, i in enumerate(rows):
        u[i] = v[r]
    return _controller(m, th, u, tuple(float(x) for x in D.ravel()), name or ss.name, plant)


def _is_lti(obj: Any) -> bool:
    """A python-control LTI system (python-control is loaded if one exists), without
    importing python-control for any other law."""
    control = sys.modules.get("control")
    return control is not None and isinstance(obj, control.LTI)


def _pick(labels: list[str], names: Sequence[str], side: str, what: str,
          system: str) -> list[int]:
    """Indices into ``names`` of an LTI system's labels, or all of them when unlabelled."""
    if all(re.fullmatch(r"[uy]\[\d+\]", s) for s in labels):
        if len(labels) != len(names):
            raise ValueError(f"LTI controller {system!r} has {len(labels)} unlabelled "
                             f"{side}s; the plant has {len(names)} {what}s (label the "
                             f"{side}s with {what} names to use some of them)")
        return list(range(len(names)))
    unknown = [s for s in labels if s not in names]
    if unknown:
        raise ValueError(f"LTI controller {system!r}: {side}s {', '.join(unknown)} are no "
                         f"{what} of the plant ({', '.join(names)})")
    return [list(names).index(s) for s in labels]


def _column(out: Any) -> ca.SX:
    """A law's return value as one CasADi column."""
    if isinstance(out, (ca.SX, ca.DM)):
        return ca.vec(ca.SX(out))
    items = np.asarray(out, dtype=object).ravel().tolist() if not isinstance(out, (list, tuple)) \
        else list(out)
    return ca.vertcat(*[ca.SX(v) if isinstance(v, (int, float, np.number)) else v
                        for v in items])


def _theta(theta: Sequence[float] | None, n: int, label: str) -> tuple[float, ...]:
    """Default parameters of a law with ``n`` of them."""
    if theta is None:
        if n:
            raise ValueError(f"controller {label!r} takes {n} parameters: give their "
                             f"default values as theta")
        return ()
    values = tuple(float(v) for v in np.asarray(theta, float).ravel())
    if len(values) != n:
        raise ValueError(f"controller {label!r} takes {n} parameters, theta has {len(values)}")
    if not all(np.isfinite(values)):
        raise ValueError(f"controller {label!r}: theta must be finite")
    return values


def _controller(m: ca.SX, th: ca.SX, u: ca.SX, theta: tuple[float, ...], label: str,
                plant: Plant) -> Controller:
    """The Controller of an expression ``u(m, theta)``, checked against the plant."""
    if u.shape != (plant.nu, 1):
        raise ValueError(f"controller {label!r} returns {u.numel()} values; the plant takes "
                         f"{plant.nu} inputs ({', '.join(plant.input_names)})")
    free = [str(s) for s in ca.symvar(u) if not (ca.depends_on(s, m) or ca.depends_on(s, th))]
    if free:
        raise ValueError(f"controller {label!r} depends on symbols other than m and theta: "
                         f"{', '.join(free)}")
    ident = "_".join(re.findall(r"[A-Za-z0-9]+", label)).lower() or "controller"
    if ident[0].isdigit():
        ident = "c_" + ident
    law = ca.Function(ident, [m, th], [u], ["m", "theta"], ["u"])
    return Controller(law, theta=theta, name=label)
