"""Operating points of a linearisation: state, input and disturbance, from JSON or code.

Signals and units: states as :mod:`model.dynamics` (positions [m, rad], rates
[m/s, rad/s], load pressures in MPa, valve openings [m]); inputs are the
plant's inputs (desired forces ``F_d`` [N] or valve openings ``x_v`` [m]);
disturbances ``u_r1..4`` [m], ``du_r1..4`` [m/s], ``T_x``, ``T_y`` [N m].
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from model.dynamics import Plant
from model.workbench.reading import read_json_file
from model.workbench.validation import require_finite

__all__ = ["OperatingPoint", "operating_point", "load_operating_point"]


@dataclass(frozen=True)
class OperatingPoint:
    """State, input and disturbance at which a plant is linearised.

    Attributes
    ----------
    x : ndarray, shape (nx,)
        State (pressures in MPa, see :mod:`model.dynamics`).
    u : ndarray, shape (nu,)
        Input (desired forces [N] or valve openings [m]).
    d : ndarray, shape (10,)
        Disturbances ``u_r1..4`` [m], ``du_r1..4`` [m/s], ``T_x``, ``T_y`` [N m].
    """

    x: np.ndarray
    u: np.ndarray
    d: np.ndarray

    def to_dict(self) -> dict[str, list[float]]:
        """JSON-serialisable ``{"x": [...], "u": [...], "d": [...]}``.

        Returns
        -------
        dict of str to list of float
            The state (pressures in MPa), input and disturbance.
        """
        return {"x": self.x.tolist(), "u": self.u.tolist(), "d": self.d.tolist()}


def _vector(value: Any, names: Sequence[str], what: str) -> np.ndarray:
    """A list of ``len(names)`` numbers or a ``{name: value}`` mapping -> array."""
    n = len(names)
    if isinstance(value, Mapping):
        out = np.zeros(n)
        for key, v in value.items():
            if key not in names:
                raise ValueError(f"unknown {what} name {key!r}; valid: {', '.join(names)}")
            out[list(names).index(key)] = _number(v, f"{what} {key}")
        return out
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
        raise ValueError(f"{what} must be a list of {n} numbers or a name->value mapping, "
                         f"got {value!r}")
    if len(value) != n:
        raise ValueError(f"{what} must have {n} entries ({', '.join(names) or 'none'}), "
                         f"got {len(value)}")
    return np.array([_number(v, f"{what}[{i}] ({names[i]})") for i, v in enumerate(value)])


def _number(value: Any, what: str) -> float:
    return require_finite(what, value)


def operating_point(plant: Plant, spec: Mapping[str, Any] | None = None) -> OperatingPoint:
    """Validate an operating point given as lists or name->value mappings.

    Parameters
    ----------
    plant : Plant
        The plant the point belongs to (gives the names and sizes).
    spec : mapping, optional
        Either ``{"x": ..., "u": ..., "d": ...}`` (each optional, each a list
        of the right length or a mapping of state / input / disturbance names
        to values; missing entries are zero), or a plain mapping of state
        names to values. ``None`` is the rest point.

    Returns
    -------
    OperatingPoint

    Raises
    ------
    ValueError
        For a wrong length, an unknown name, a non-number or a non-finite
        value; the message names it.
    """
    spec = {} if spec is None else spec
    if not isinstance(spec, Mapping):
        raise ValueError(f"an operating point must be a JSON object, got {type(spec).__name__}")
    keys = set(spec)
    sections = {"x", "u", "d"}
    if keys and keys <= sections:
        x = _vector(spec.get("x", [0.0] * plant.nx), plant.state_names, "state x")
        u = _vector(spec.get("u", [0.0] * plant.nu), plant.input_names, "input u")
        d = _vector(spec.get("d", [0.0] * len(plant.disturbance_names)),
                    plant.disturbance_names, "disturbance d")
    elif keys & sections:
        raise ValueError("an operating point is either {'x': ..., 'u': ..., 'd': ...} or a "
                         f"mapping of state names, not both (got keys {sorted(keys)})")
    else:
        x = _vector(spec, plant.state_names, "state")
        u = np.zeros(plant.nu)
        d = np.zeros(len(plant.disturbance_names))
    return OperatingPoint(x, u, d)


def load_operating_point(path: str | Path, plant: Plant) -> OperatingPoint:
    """Read and validate an operating point from a JSON file (see :func:`operating_point`).

    Parameters
    ----------
    path : str or Path
        JSON file.
    plant : Plant
        The plant the point is for (its state, input and disturbance sizes and names).

    Returns
    -------
    OperatingPoint

    Raises
    ------
    ValueError
        When the file is missing, is not JSON, or the point is invalid.
    """
    path = Path(path)
    data = read_json_file(path, "operating-point file")  # not a file, large, deep, not JSON
    try:
        return operating_point(plant, data)
    except ValueError as exc:
        raise ValueError(f"operating-point file {path}: {exc}") from None
