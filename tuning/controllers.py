"""The five tuned controllers as one object, and their neutral JSON form ``controllers.json``.

:class:`ControllerSet` holds everything needed to rebuild the ABCF controller
(centres, per-controller input gains, the inference and closed-loop
settings) and where it came from. It is made from an ``abc_result.json``
(:func:`from_abc_result`), from the paper's Table 3 (:func:`table3_set`), from
``.fis`` files (:func:`tuning.export.import_fis`) or from its JSON form
(:func:`read_controllers_json`), and gives the parameter vector and the
:class:`model.integrator.Controller` of the closed loop, so an imported
controller can be simulated with :class:`model.simulation.Simulator`.

This module is the one writer and reader of ``controllers.json``
(:data:`SCHEMA`, :data:`SCHEMA_VERSION`); docs/export.md lists its entries.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from model.controllers.abcf import (CONTROLLED_POINTS, N_CENTRES, N_CONTROLLERS, TABLE3,
                                    ClosedLoopSettings, abcf_controller, pack_theta)
from fuzzy.reference import INPUT_CENTRES, INPUT_HALF_WIDTH
from fuzzy.rules import RULE_TABLE, SET_NAMES
from fuzzy.settings import FuzzySettings
from model.feedback import CONTROLLED_RATES
from model.workbench.files import jsonable
from model.workbench.reading import json_kind, read_json_file
from model.integrator import Controller

from tuning.results import read_result

__all__ = ["ControllerSet", "from_abc_result", "table3_set", "controllers_record",
           "controllers_json_bytes", "controllers_mat_variables", "parse_controllers",
           "read_controllers_json", "SIGN_CONVENTION",
           "SCHEMA", "SCHEMA_VERSION", "JSON_NAME", "COMMAND_SIGNS"]

SCHEMA = "abcf-suspension/controllers"
"""Value of the ``"schema"`` entry of a ``controllers.json``."""
SCHEMA_VERSION = 1
"""Layout version written and read."""
JSON_NAME = "controllers.json"
"""File name of the neutral form."""
COMMAND_SIGNS = (1, 1, 1, 1, -1)
"""Actuator command per controller: ``F_d = sign * u`` (the seat's pushes it up, model/controllers/abcf.py)."""
SIGN_CONVENTION = ("e_i = 0 - z_i [m] and de_i = 0 - dz_i/dt [m/s], z_i up positive (z_s1..z_s4 "
                   "the body above corners P1..P4, z_us5 the seat); each input saturates at +-1/g; "
                   "the actuator command is F_d,i = command_sign_i * u_i [N]: F_d,i = u_i at the "
                   "corners, F_d,5 = -u_5 at the seat (with actuator 'valve' times valve_gain "
                   "[m/N], the valve opening)")
"""The sign convention of the five controllers, as the ``.mat`` files state it."""
MAX_JSON_BYTES = 16 * 1024 ** 2
"""Largest ``controllers.json`` read (ours are about 4 kB)."""


@dataclass(frozen=True)
class ControllerSet:
    """The five fuzzy controllers of the ABCF vehicle, ready to rebuild.

    Attributes
    ----------
    centres : ndarray, shape (5, 7)
        Output centres [N], controller by controller (c1..c7).
    gains : ndarray, shape (2, 5)
        Row 0 ``g_e`` [1/m], row 1 ``g_de`` [s/m], one column per controller.
    closed_loop : ClosedLoopSettings
        Inference (AND, implication, defuzzifier) and actuator settings; its
        ``gain_e``/``gain_de`` are controller 1's.
    source : str
        Where the controllers come from (a file, "paper Table 3").
    """

    centres: np.ndarray
    gains: np.ndarray
    closed_loop: ClosedLoopSettings = field(default_factory=ClosedLoopSettings)
    source: str = ""

    def __post_init__(self) -> None:
        c = np.array(self.centres, dtype=float)
        g = np.array(self.gains, dtype=float)
        if c.shape != (N_CONTROLLERS, N_CENTRES):
            raise ValueError(f"centres must have shape ({N_CONTROLLERS}, {N_CENTRES}), "
                             f"got {c.shape}")
        if g.shape != (2, N_CONTROLLERS):
            raise ValueError(f"gains must have shape (2, {N_CONTROLLERS}), got {g.shape}")
        if not np.all(np.isfinite(c)):
            raise ValueError("centres must be finite")
        if not np.all(np.isfinite(g)) or not np.all(g > 0):
            raise ValueError(f"input gains must be positive and finite, got {g.tolist()}")
        c.flags.writeable = False
        g.flags.writeable = False
        object.__setattr__(self, "centres", c)
        object.__setattr__(self, "gains", g)

    @property
    def fuzzy(self) -> FuzzySettings:
        """AND, implication and defuzzifier of all five controllers."""
        return self.closed_loop.fuzzy

    def theta(self) -> np.ndarray:
        """The closed loop's parameter vector (:func:`model.controllers.abcf.pack_theta`).

        Returns
        -------
        ndarray
            The parameter vector: centres [N] and input gains.
        """
        return pack_theta(self.centres, self.gains)

    def controller(self) -> Controller:
        """The five controllers wired to the active plant of :attr:`closed_loop`, with
        :meth:`theta` as their parameters (give it to :class:`model.simulation.Simulator`).

        Returns
        -------
        Controller
            The feedback law of the closed loop.
        """
        ctrl = abcf_controller(self.closed_loop.plant(), self.closed_loop)
        return replace(ctrl, theta=tuple(self.theta()))


def _with_gains(settings: ClosedLoopSettings, gains: np.ndarray) -> ClosedLoopSettings:
    return replace(settings, gain_e=float(gains[0, 0]), gain_de=float(gains[1, 0]))


def from_abc_result(path: str | Path) -> ControllerSet:
    """The tuned controllers of an ``abc_result.json`` (:func:`tuning.results.read_result`).

    Parameters
    ----------
    path : str or Path
        A result file of ``python -m tuning.abc``.

    Returns
    -------
    ControllerSet
        Its centres, with the gains and settings it was tuned with.
    """
    r = read_result(path)
    return ControllerSet(r.centres, r.closed_loop.gains(), r.closed_loop, source=str(path))


def table3_set(settings: ClosedLoopSettings | None = None) -> ControllerSet:
    """The paper's Table 3 centres with the default (or given) closed-loop settings.

    Parameters
    ----------
    settings : ClosedLoopSettings, optional
        Gains and inference settings (the defaults: 50 1/m, 5 s/m, product,
        product, COG).

    Returns
    -------
    ControllerSet
    """
    s = settings or ClosedLoopSettings()
    return ControllerSet(TABLE3, s.gains(), s, source="paper Table 3")


def controllers_record(cs: ControllerSet) -> dict[str, Any]:
    """The content of ``controllers.json`` for a controller set.

    Parameters
    ----------
    cs : ControllerSet
        The controller set.

    Returns
    -------
    dict
        ``schema``, ``schema_version``, ``source``, ``units``, ``fuzzy``
        (and_op, implication, defuzz, tie_tol), ``closed_loop`` (actuator,
        valve_gain, compensation, valve_lag), ``sets`` (names, normalised
        input apexes and half-width, saturation), ``rule_table`` (Table 1,
        0-based set indices, rows ``e``), and ``controllers``: per
        controller its name, point, rate, ``centres`` (c1..c7), ``gain_e``,
        ``gain_de`` and ``command_sign``.
    """
    cl = cs.closed_loop
    return {
        "schema": SCHEMA,
        "schema_version": SCHEMA_VERSION,
        "source": cs.source,
        "units": {"e": "m", "de": "m/s", "u": "N", "centres": "N", "gain_e": "1/m",
                  "gain_de": "s/m", "valve_gain": "m/N"},
        "fuzzy": {"and_op": cl.fuzzy.and_op, "implication": cl.fuzzy.implication,
                  "defuzz": cl.fuzzy.defuzz, "tie_tol": cl.fuzzy.tie_tol},
        "closed_loop": {"actuator": cl.actuator, "valve_gain": cl.valve_gain,
                        "compensation": cl.compensation, "valve_lag": cl.valve_lag},
        "sets": {"names": list(SET_NAMES), "input_apexes": list(INPUT_CENTRES),
                 "input_half_width": INPUT_HALF_WIDTH, "input_saturation": [-1.0, 1.0],
                 "output": "symmetric triangles of one common half-width at the centres"},
        "rule_table": [list(r) for r in RULE_TABLE],
        "controllers": [
            {"name": f"controller_{i + 1}", "point": CONTROLLED_POINTS[i],
             "rate": CONTROLLED_RATES[i], "error": f"e = 0 - {CONTROLLED_POINTS[i]}",
             "centres": [float(v) for v in cs.centres[i]],
             "gain_e": float(cs.gains[0, i]), "gain_de": float(cs.gains[1, i]),
             "command_sign": COMMAND_SIGNS[i]}
            for i in range(N_CONTROLLERS)],
    }


def controllers_mat_variables(cs: ControllerSet) -> dict[str, Any]:
    """The variables of a ``.mat`` file that rebuild the controllers without another file.

    For :func:`model.workbench.files.mat_bytes` (``abc_result.mat``): every value
    in SI units, each unit in ``units``.

    Parameters
    ----------
    cs : ControllerSet
        The controllers.

    Returns
    -------
    dict
        ``gains`` (2 x 5: ``g_e`` [1/m], ``g_de`` [s/m]), ``gain_e``, ``gain_de`` (5),
        ``input_range`` (2 x 5: the saturation limits ``1/g`` [m; m/s]),
        ``command_sign`` (5), ``controlled_point``, ``controlled_rate`` (cells),
        ``settings`` (a struct: ``and_op``, ``implication``, ``defuzz``, ``tie_tol``,
        ``actuator``, ``valve_gain`` [m/N], ``compensation``, ``valve_lag``),
        ``set_names`` (NB..PB), ``rule_table`` (Table 1, 1-based set indices, rows
        ``e``, columns ``de``), ``sign_convention`` and ``units`` (a struct).
    """
    cl = cs.closed_loop
    cell = lambda names: np.array(list(names), dtype=object).reshape(-1, 1)  # noqa: E731
    gains = np.asarray(cs.gains, float)
    return {
        "gains": gains, "gain_e": gains[0], "gain_de": gains[1],
        "input_range": 1.0 / gains,
        "command_sign": np.asarray(COMMAND_SIGNS, float),
        "controlled_point": cell(CONTROLLED_POINTS), "controlled_rate": cell(CONTROLLED_RATES),
        "settings": {"and_op": cl.fuzzy.and_op, "implication": cl.fuzzy.implication,
                     "defuzz": cl.fuzzy.defuzz, "tie_tol": float(cl.fuzzy.tie_tol),
                     "actuator": cl.actuator, "valve_gain": float(cl.valve_gain),
                     "compensation": float(cl.compensation), "valve_lag": float(cl.valve_lag)},
        "set_names": cell(SET_NAMES),
        "rule_table": np.asarray(RULE_TABLE, float) + 1.0,
        "sign_convention": SIGN_CONVENTION,
        "units": {"centres": "N (rows c1..c7, columns controllers 1..5)",
                  "gains": "1/m (row 1, g_e); s/m (row 2, g_de)", "gain_e": "1/m",
                  "gain_de": "s/m", "input_range": "m (row 1, e); m/s (row 2, de)",
                  "e": "m", "de": "m/s", "u": "N", "valve_gain": "m/N",
                  "passive_ise": "m^2 s (integral of z_i^2)", "tuned_ise": "m^2 s",
                  "history": "the objective's cost (column 1), per cycle"},
    }


def controllers_json_bytes(cs: ControllerSet) -> bytes:
    """``controllers.json`` as bytes (indented, ``"inf"`` never occurs: all finite).

    Parameters
    ----------
    cs : ControllerSet
        The controller set.

    Returns
    -------
    bytes
        UTF-8 JSON of :func:`controllers_record`.
    """
    return (json.dumps(jsonable(controllers_record(cs)), indent=2, allow_nan=False)
            + "\n").encode()


def _fail(source: str, what: str) -> ValueError:
    return ValueError(f"{source}: {what}")


def _require(data: dict, key: str, kind: type | tuple[type, ...], source: str) -> Any:
    if key not in data:
        raise _fail(source, f"no {key!r} entry")
    value = data[key]
    if not isinstance(value, kind) or isinstance(value, bool) and kind is not bool:
        raise _fail(source, f"{key!r} has the wrong type ({type(value).__name__})")
    return value


def parse_controllers(data: Any, source: str = "controllers.json") -> ControllerSet:
    """Rebuild a controller set from the content of a ``controllers.json``.

    Parameters
    ----------
    data : dict
        The parsed JSON.
    source : str
        Name used in messages.

    Returns
    -------
    ControllerSet

    Raises
    ------
    ValueError
        One line naming the file and the entry: another schema, a newer
        version, a rule table or set layout other than ours, missing or
        wrong entries.
    """
    if not isinstance(data, dict):
        raise _fail(source, "expected a JSON object")
    if data.get("schema") != SCHEMA:
        raise _fail(source, f"not a controllers.json: schema {data.get('schema')!r}, "
                            f"expected {SCHEMA!r}")
    version = data.get("schema_version")
    if not isinstance(version, int) or isinstance(version, bool) or not 1 <= version:
        raise _fail(source, f"schema_version must be a positive integer, got {version!r}")
    if version > SCHEMA_VERSION:
        raise _fail(source, f"schema_version {version} is newer than this program reads "
                            f"({SCHEMA_VERSION}); update abcf-suspension")
    if _require(data, "rule_table", list, source) != [list(r) for r in RULE_TABLE]:
        raise _fail(source, "rule_table is not Table 1: not a controller this program builds")
    sets = _require(data, "sets", dict, source)
    apexes = sets.get("input_apexes")
    if not (isinstance(apexes, list) and all(type(a) in (int, float) for a in apexes)):
        raise _fail(source, f"sets: 'input_apexes' must be a list of {len(INPUT_CENTRES)} "
                            f"numbers, got {json_kind(apexes)}")
    if (sets.get("names") != list(SET_NAMES)
            or len(apexes) != len(INPUT_CENTRES)
            or not np.allclose(apexes, INPUT_CENTRES, atol=1e-12)
            or sets.get("input_saturation") != [-1.0, 1.0]):
        raise _fail(source, "sets are not the seven evenly spaced, saturating sets NB..PB")
    fz = _require(data, "fuzzy", dict, source)
    cl = _require(data, "closed_loop", dict, source)
    rows = _require(data, "controllers", list, source)
    if len(rows) != N_CONTROLLERS or not all(isinstance(r, dict) for r in rows):
        raise _fail(source, f"'controllers' must list {N_CONTROLLERS} controllers")
    try:
        fuzzy = FuzzySettings(**fz)
        centres = np.array([r["centres"] for r in rows], dtype=float)
        gains = np.array([[r["gain_e"] for r in rows], [r["gain_de"] for r in rows]],
                         dtype=float)
        settings = _with_gains(ClosedLoopSettings(fuzzy=fuzzy, **cl), gains)
        for i, r in enumerate(rows):
            if r.get("command_sign", COMMAND_SIGNS[i]) != COMMAND_SIGNS[i]:
                raise ValueError(f"controller {i + 1}: command_sign must be "
                                 f"{COMMAND_SIGNS[i]} (the plant's wiring)")
        return ControllerSet(centres, gains, settings, source=str(data.get("source", source)))
    except (TypeError, ValueError, KeyError) as exc:
        raise _fail(source, f"bad controller entry: {exc}") from None


def read_controllers_json(path: str | Path) -> ControllerSet:
    """Read a ``controllers.json`` (see :func:`parse_controllers`).

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    ControllerSet
    """
    path = Path(path)
    data = read_json_file(path, "controllers file", MAX_JSON_BYTES)
    return parse_controllers(data, str(path))
