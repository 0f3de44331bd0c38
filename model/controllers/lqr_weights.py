"""The LQR's weights: Bryson's rule by default, the maxima that a tuning varies, and their
JSON form (docs/lqr.md).

:class:`LQRWeights` is the decision vector of ``python -m tuning.abc --controller lqr``
and the input of :func:`model.controllers.lqr.design_lqr`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any, Mapping


from model.feedback import N_CONTROLLED
from model.workbench.files import jsonable
from model.workbench.validation import require_real

__all__ = ["LQRWeights", "N_CORNERS", "INF"]


N_CORNERS = N_CONTROLLED - 1
"""The corner suspensions 1..4 (the fifth controlled point is the seat)."""


INF = jsonable(math.inf)
"""How a weight that is not penalised is written in JSON: ``"inf"``."""


@dataclass(frozen=True)
class LQRWeights:
    """Largest acceptable values of the penalised signals (Bryson's rule).

    Each signal ``s`` enters the cost as ``(s / s_max)^2``; ``math.inf`` or
    ``None`` leaves it out. Defaults in the spirit of Hrovat (1997): ride
    comfort (body and seat accelerations), attitude, the rattle space and
    the road holding, against the control effort.

    Parameters
    ----------
    acc_body : float
        Body heave acceleration ``acc_body`` [m/s^2] (default 1, about 0.1 g).
    acc_pitch : float
        Body pitch acceleration ``acc_pitch`` [rad/s^2] (default 1: 1 to
        1.8 m/s^2 at the axles).
    acc_roll : float
        Body roll acceleration ``acc_roll`` [rad/s^2] (default 1: 0.75 m/s^2
        at the wheels).
    heave : float
        Body heave ``z_c`` [m] (default 0.01: the paper regulates the body
        points to zero).
    pitch, roll : float
        Body angles [rad] (default 0.01 rad = 0.57 deg: 1.8 cm at the rear
        axle, 0.75 cm at a wheel).
    seat_acc : float
        Seat acceleration ``acc_seat`` [m/s^2] (default 1).
    seat : float
        Seat heave ``z_us5`` [m] (default 0.01).
    travel : float
        Suspension deflections ``defl1..defl4`` [m] (default 0.05: rattle space).
    seat_travel : float
        Seat deflection ``defl5`` [m] (default 0.02).
    tyre : float
        Tyre deflections ``tyre_defl1..4`` [m] (default 0.01: about a third
        of the static tyre deflection, 2.8 cm front).
    force : float
        Commanded actuator forces ``F_d1..F_d5`` [N] (default 1000, about a
        third of ``A_p P_s`` = 3.46 kN). Must be finite unless the other
        weights alone make ``R`` positive definite.
    outputs : tuple of (str, float)
        Further ``(output name, largest acceptable value)`` pairs, any output
        of the active plant (``build_plant(True, "force").output_names``).

    Raises
    ------
    ValueError
        For a value that is not positive (NaN, zero, negative).
    """

    acc_body: float = 1.0
    acc_pitch: float = 1.0
    acc_roll: float = 1.0
    heave: float = 0.01
    pitch: float = 0.01
    roll: float = 0.01
    seat_acc: float = 1.0
    seat: float = 0.01
    travel: float = 0.05
    seat_travel: float = 0.02
    tyre: float = 0.01
    force: float = 1000.0
    outputs: tuple[tuple[str, float], ...] = ()

    def __post_init__(self) -> None:
        for f in fields(self):
            if f.name == "outputs":
                continue
            object.__setattr__(self, f.name, _max_value(f.name, getattr(self, f.name)))
        extra = []
        try:
            items = list(dict(self.outputs).items()) if isinstance(self.outputs, Mapping) \
                else [tuple(p) for p in self.outputs]
        except (TypeError, ValueError):
            raise ValueError(f"outputs must be (name, value) pairs, got {self.outputs!r}") from None
        for pair in items:
            if len(pair) != 2 or not isinstance(pair[0], str):
                raise ValueError(f"outputs must be (name, value) pairs, got {pair!r}")
            extra.append((pair[0], _max_value(f"outputs[{pair[0]!r}]", pair[1])))
        object.__setattr__(self, "outputs", tuple(extra))

    @classmethod
    def only(cls, **values: Any) -> "LQRWeights":
        """Weights that leave out every signal except the ones given.

        Parameters
        ----------
        **values : float
            Field names and largest acceptable values, e.g.
            ``LQRWeights.only(acc_body=1.0, force=1000.0)``.

        Returns
        -------
        LQRWeights
        """
        unknown = set(values) - {f.name for f in fields(cls)}
        if unknown:
            raise ValueError(f"unknown LQR weight(s) {sorted(unknown)}; valid: "
                             + ", ".join(f.name for f in fields(cls)))
        base = {f.name: None for f in fields(cls) if f.name != "outputs"}
        return cls(**{**base, **values})

    def output_weights(self) -> dict[str, float]:
        """``{output name: 1 / s_max^2}`` of the penalised outputs (without the force).

        Returns
        -------
        dict of str to float
            Weights [1/unit^2]; an output named twice gets the sum.
        """
        groups = {
            "acc_body": ("acc_body",), "acc_pitch": ("acc_pitch",), "acc_roll": ("acc_roll",),
            "heave": ("z_c",), "pitch": ("pitch",), "roll": ("roll",),
            "seat_acc": ("acc_seat",), "seat": ("z_us5",),
            "travel": tuple(f"defl{i}" for i in range(1, N_CORNERS + 1)),
            "seat_travel": (f"defl{N_CONTROLLED}",),
            "tyre": tuple(f"tyre_defl{i}" for i in range(1, N_CORNERS + 1)),
        }
        out: dict[str, float] = {}
        pairs = [(n, getattr(self, f)) for f, names in groups.items() for n in names]
        for name, s_max in pairs + list(self.outputs):
            if math.isfinite(s_max):
                out[name] = out.get(name, 0.0) + 1.0 / s_max**2
        return out

    def to_dict(self) -> dict[str, Any]:
        """JSON-serialisable values; ``LQRWeights(**d)`` rebuilds.

        A signal that is not penalised is written ``"inf"``, the one encoding
        of infinity in the project's JSON files (:func:`model.workbench.files.jsonable`).

        Returns
        -------
        dict of str to float or str
            One entry per field, in the field's unit.
        """
        out: dict[str, Any] = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name == "outputs":
                out[f.name] = [[n, jsonable(s)] for n, s in v]
            else:
                out[f.name] = jsonable(v)
        return out


def _max_value(name: str, value: Any) -> float:
    if value is None or value == INF:
        return math.inf
    v = require_real(f"LQR weight {name} (largest acceptable value)", value)
    if math.isnan(v) or v <= 0:
        raise ValueError(f"LQR weight {name} must be a positive largest acceptable value "
                         f"(inf, \"inf\" or None: not penalised), got {v}")
    return v
