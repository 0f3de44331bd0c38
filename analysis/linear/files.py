"""A linear model's files: ``.npz``, ``.json`` or a MATLAB ``.mat`` that ``ss(A, B, C, D)`` takes.

:func:`write_linear_system` / :func:`read_linear_system` store a named
:class:`control.StateSpace` and read it back; :func:`export_linear_system`
linearises a plant and writes ``linear_model.<format>`` with its provenance
and ``linear.manifest.json`` as one result set (``python -m analysis.linearize``).
"""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping

import numpy as np

from model.dynamics import Plant, signal_units
from model.parameters import Parameters
from model.workbench.files import atomic_write_bytes, json_bytes, mat_bytes
from model.workbench.reading import read_json_file
from model.workbench.outputs import write_file_set
from model.workbench.validation import require_choice

from analysis.linear.point import OperatingPoint, operating_point
from analysis.linear.system import INPUT_SETS, linear_system

if TYPE_CHECKING:
    import control

__all__ = ["FORMATS", "FILE_STEM", "MANIFEST", "write_linear_system", "linear_system_bytes",
           "read_linear_system", "export_linear_system"]

FORMATS = ("npz", "mat", "json")
"""File formats of :func:`write_linear_system`."""


FILE_STEM = "linear_model"
"""Name (without extension) of the file the command line writes."""


MANIFEST = "linear.manifest.json"
"""Manifest of the command line's result set, written after the model file
(:func:`model.workbench.outputs.write_file_set`)."""


def _payload(sys: control.StateSpace) -> dict[str, Any]:
    return {"A": np.asarray(sys.A, float), "B": np.asarray(sys.B, float),
            "C": np.asarray(sys.C, float), "D": np.asarray(sys.D, float),
            "state_names": list(sys.state_labels), "input_names": list(sys.input_labels),
            "output_names": list(sys.output_labels), "name": sys.name}


def write_linear_system(sys: control.StateSpace, path: str | Path, format: str | None = None,
                        metadata: Mapping[str, Any] | None = None) -> Path:
    """Write ``A, B, C, D`` and the signal names, atomically.

    Parameters
    ----------
    sys : control.StateSpace
        Usually from :func:`linear_system`.
    path : str or Path
        Target file.
    format : {"npz", "mat", "json"}, optional
        Default: from the file's extension.
    metadata : mapping, optional
        JSON-serialisable provenance (plant, operating point, parameters);
        stored as a JSON string in ``.npz`` and ``.mat``, as an object in ``.json``.

    Returns
    -------
    Path

    Notes
    -----
    ``.mat`` holds plain double matrices ``A, B, C, D`` and column cell
    arrays of char ``StateName``, ``InputName``, ``OutputName``, so that in
    MATLAB ``ss(A, B, C, D, 'StateName', StateName, 'InputName', InputName,
    'OutputName', OutputName)`` takes them as they are, and the units of each
    signal in ``StateUnit``, ``InputUnit``, ``OutputUnit`` (``ss`` takes them as
    ``'StateUnit', StateUnit, ...``): SI, except the load pressures, MPa as
    states ``p_L`` and Pa as outputs ``P_L`` (:func:`model.dynamics.signal_units`).
    """
    path = Path(path)
    return atomic_write_bytes(path, linear_system_bytes(sys, format or path.suffix.lstrip("."),
                                                        metadata))


def linear_system_bytes(sys: control.StateSpace, format: str,
                        metadata: Mapping[str, Any] | None = None) -> bytes:
    """The content of the file :func:`write_linear_system` writes.

    Parameters
    ----------
    sys : control.StateSpace
        Usually from :func:`linear_system`.
    format : {"npz", "mat", "json"}
        The file format.
    metadata : mapping, optional
        JSON-serialisable provenance, as for
        :func:`write_linear_system`.

    Returns
    -------
    bytes
    """
    if format not in FORMATS:
        raise ValueError(f"unknown format {format!r}; valid: {', '.join(FORMATS)}")
    data = _payload(sys)
    meta = json.dumps(dict(metadata or {}), allow_nan=False, default=str)
    if format == "json":
        return json_bytes({**data, "metadata": dict(metadata or {})})
    if format == "mat":
        cell = lambda names: np.array(list(names), dtype=object).reshape(-1, 1)  # noqa: E731
        return mat_bytes({"A": data["A"], "B": data["B"], "C": data["C"], "D": data["D"],
                          "StateName": cell(data["state_names"]),
                          "InputName": cell(data["input_names"]),
                          "OutputName": cell(data["output_names"]),
                          "StateUnit": cell(signal_units(n) for n in data["state_names"]),
                          "InputUnit": cell(signal_units(n) for n in data["input_names"]),
                          "OutputUnit": cell(signal_units(n) for n in data["output_names"]),
                          "Name": data["name"], "metadata": meta})
    buf = io.BytesIO()
    np.savez(buf, A=data["A"], B=data["B"], C=data["C"], D=data["D"],
             state_names=np.array(data["state_names"], dtype=str),
             input_names=np.array(data["input_names"], dtype=str),
             output_names=np.array(data["output_names"], dtype=str),
             name=np.array(data["name"]), metadata=np.array(meta))
    return buf.getvalue()


def read_linear_system(path: str | Path) -> control.StateSpace:
    """Read a file written by :func:`write_linear_system` back into a named model.

    Parameters
    ----------
    path : str or Path
        ``.npz``, ``.mat`` or ``.json`` file.

    Returns
    -------
    control.StateSpace
    """
    path = Path(path)
    fmt = path.suffix.lstrip(".")
    if fmt not in FORMATS:
        raise ValueError(f"unknown format {fmt!r} of {path}; valid: {', '.join(FORMATS)}")
    if not path.exists():
        raise ValueError(f"{path} does not exist")
    if fmt == "json":
        d = read_json_file(path, "linear model file", 2**28)
        mats = [np.array(d[k], dtype=float) for k in "ABCD"]
        names = d["state_names"], d["input_names"], d["output_names"]
        name = d.get("name")
    elif fmt == "npz":
        with np.load(path) as z:
            mats = [z[k] for k in "ABCD"]
            names = tuple([str(s) for s in z[k]] for k in
                          ("state_names", "input_names", "output_names"))
            name = str(z["name"])
    else:
        from scipy.io import loadmat
        m = loadmat(path)
        mats = [np.asarray(m[k], dtype=float) for k in "ABCD"]
        names = tuple([str(c.item()) if c.size else "" for c in m[k].ravel()] for k in
                      ("StateName", "InputName", "OutputName"))
        name = str(m["Name"][0]) if "Name" in m else None
    nx, nu, ny = len(names[0]), len(names[1]), len(names[2])
    A, B, C, D = mats
    A, B = A.reshape(nx, nx), B.reshape(nx, nu)
    C, D = C.reshape(ny, nx), D.reshape(ny, nu)
    import control

    return control.ss(A, B, C, D, states=list(names[0]), inputs=list(names[1]),
                      outputs=list(names[2]), name=name)


def export_linear_system(plant: Plant, parameters: Parameters, out: str | Path,
                         format: str = FORMATS[0], point: OperatingPoint | None = None,
                         inputs: str = INPUT_SETS[0]) -> tuple[control.StateSpace, Path]:
    """Linearise a plant and write ``OUT/linear_model.<format>`` with its provenance.

    The file is written atomically, then :data:`MANIFEST` (its size and
    SHA-256) last (:func:`model.workbench.outputs.write_file_set`); a model file of
    another format left by an earlier run is removed.

    Parameters
    ----------
    plant : Plant
        Passive or active plant (:func:`model.dynamics.build_plant`).
    parameters : Parameters
        Plant parameters.
    out : str or Path
        Output folder.
    format : {"npz", "mat", "json"}
        The file format (:data:`FORMATS`).
    point : OperatingPoint, optional
        Where to linearise (default: at rest, :func:`operating_point`).
    inputs : {"all", "control", "disturbance"}
        Which inputs the model has (:func:`linear_system`).

    Returns
    -------
    control.StateSpace, Path
        The model and the file written.
    """
    format = require_choice("format", format, FORMATS)
    point = point or operating_point(plant)
    sys = linear_system(plant, parameters, point.x, point.u, point.d, inputs=inputs)
    name = f"{FILE_STEM}.{format}"
    meta = {"plant": "active" if plant.active else "passive", "actuator": plant.actuator,
            "valve_lag": plant.valve_lag, "compensation": plant.compensation,
            "inputs": inputs, "operating_point": point.to_dict(),
            "parameters": parameters.to_flat(),
            "units": "states as model.dynamics (pressures in MPa); outputs SI"}
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    write_file_set(out, {name: linear_system_bytes(sys, format, meta)}, MANIFEST,
                   {"command": "analysis.linearize", "plant": meta["plant"]},
                   members=[f"{FILE_STEM}.{f}" for f in FORMATS])
    return sys, out / name
