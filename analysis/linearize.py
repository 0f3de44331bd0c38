"""Linearised plant as python-control state-space models, modal table, files.

The matrices come from :func:`model.linear.linearize`: CasADi's exact
Jacobians of the equations that the simulator integrates (nobody re-derives
them here). :func:`linear_system` wraps them in a named
:class:`control.StateSpace` (python-control's ``states``/``inputs``/
``outputs``/``name`` keywords), :func:`modal_table` lists the modes and
:func:`write_linear_system` / :func:`read_linear_system` store a model as
``.npz``, ``.json`` or a MATLAB ``.mat`` that ``ss(A, B, C, D)`` takes as it is.

Command line::

    python -m analysis.linearize --plant passive --format mat --out reports/linear
    python -m analysis.linearize --plant active --actuator force --at point.json \\
        --format json --out reports/linear_active

Signals and units: states as :mod:`model.dynamics` (positions [m, rad],
rates [m/s, rad/s], load pressures in MPa, valve openings [m]); inputs are
the plant's inputs (desired forces ``F_d`` [N] or valve openings ``x_v`` [m])
followed by the disturbances ``u_r1..4`` [m], ``du_r1..4`` [m/s], ``T_x``,
``T_y`` [N m]; outputs are the plant's named outputs in SI units (pressures
``P_L`` in Pa).
"""

from __future__ import annotations

import argparse
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, Mapping, Sequence

import control
import numpy as np

from model.workbench.cli import add_output_argument, run_main
from model.options import add_parameter_arguments, add_plant_arguments, parameters_from_args
from model.dynamics import Plant, build_plant
from model.workbench.files import atomic_write_bytes, json_bytes, mat_bytes
from model.linear import LinearModel, linearize
from model.workbench.outputs import FolderLock, check_output_folder, write_file_set
from model.parameters import Parameters, read_text_file
from model.workbench.validation import require_choice, require_finite

from analysis.options import check_config_file, command_parser, require_not_empty

__all__ = [
    "INPUT_SETS",
    "FORMATS",
    "OperatingPoint",
    "operating_point",
    "load_operating_point",
    "linear_model_matrices",
    "linear_system",
    "modal_table",
    "format_modal_table",
    "write_linear_system",
    "linear_system_bytes",
    "MANIFEST",
    "read_linear_system",
    "export_linear_system",
    "build_parser",
    "main",
]

PLANTS = ("passive", "active")
"""Vehicles :func:`main` linearises (``--plant``)."""

INPUT_SETS = ("all", "control", "disturbance")
"""Input selections of :func:`linear_system`."""
FORMATS = ("npz", "mat", "json")
"""File formats of :func:`write_linear_system`."""
InputSet = Literal["all", "control", "disturbance"]
FILE_STEM = "linear_model"
"""Name (without extension) of the file the command line writes."""
MANIFEST = "linear.manifest.json"
"""Manifest of the command line's result set, written after the model file
(:func:`model.workbench.outputs.write_file_set`)."""


# --------------------------------------------------------------------------- operating point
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
        """JSON-serialisable ``{"x": [...], "u": [...], "d": [...]}``."""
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

    Returns
    -------
    OperatingPoint

    Raises
    ------
    ValueError
        When the file is missing, is not JSON, or the point is invalid.
    """
    path = Path(path)
    if path.exists() and not path.is_dir() and not path.is_file():
        raise ValueError(f"operating-point file {path} is not a regular file (a device or a "
                         "pipe?); expected a JSON file")
    text = read_text_file(path, "operating-point file")  # missing, folder, large, not UTF-8
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"operating-point file {path} is not JSON: {exc}") from None
    except RecursionError:
        raise ValueError(f"operating-point file {path} is not an operating point: nested "
                         "too deeply") from None
    try:
        return operating_point(plant, data)
    except ValueError as exc:
        raise ValueError(f"operating-point file {path}: {exc}") from None


# --------------------------------------------------------------------------- state space
def linear_model_matrices(lin: LinearModel, inputs: InputSet = "all"
                          ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                     tuple[str, ...]]:
    """``A, B, C, D`` and input names of a :class:`model.linear.LinearModel`.

    Parameters
    ----------
    lin : LinearModel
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
    return control.ss(A, B, C, D, states=list(lin.state_names), inputs=list(input_names),
                      outputs=list(lin.output_names), name=name)


# --------------------------------------------------------------------------- modes
def _coordinate(name: str, names: Sequence[str]) -> str:
    """Group a rate ``d<q>`` (or a measured rate ``v_<x>`` with ``z_<x>``) with its
    coordinate when both are states."""
    if name.startswith("d") and name[1:] in names:
        return name[1:]
    if name.startswith("v_") and "z_" + name[2:] in names:
        return "z_" + name[2:]
    return name


def modal_table(sys_or_A: control.StateSpace | np.ndarray,
                state_names: Sequence[str] | None = None) -> list[dict[str, Any]]:
    """Natural frequencies, damping and dominant coordinate of every mode.

    Parameters
    ----------
    sys_or_A : control.StateSpace or ndarray
        A state-space model (its ``state_labels`` name the states) or a
        square state matrix ``A``.
    state_names : sequence of str, optional
        State names (default: the model's labels, or ``x[0], x[1]...``).

    Returns
    -------
    list of dict
        One row per mode, complex pairs once (the eigenvalue with positive
        imaginary part), sorted by natural frequency. Keys: ``eigenvalue``
        (``[real, imag]`` [1/s]), ``frequency_hz`` (natural frequency
        ``|lambda| / 2 pi``), ``damped_frequency_hz`` (``Im lambda / 2 pi``),
        ``damping`` (``-Re lambda / |lambda|``), ``time_constant_s``
        (``-1 / Re lambda``, inf for a pole at the origin), ``oscillatory``
        (bool), ``dominant`` (name of the coordinate that participates most)
        and ``share`` (its participation, 0..1).

    Notes
    -----
    The dominant coordinate is read from the *participation factors*
    (Perez-Arriaga, Verghese and Schweppe, 1982),

    .. math:: p_{ki} = |v_{ki} \\, w_{ik}|, \\qquad W = V^{-1},

    of state ``k`` in mode ``i`` (right eigenvectors ``V``, left
    eigenvectors ``W``), normalised to sum to one over the states. Unlike a
    raw eigenvector entry they do not depend on the units of the states
    (metres against radians against MPa), and for a lightly damped
    mechanical system ``M q'' + K q = 0`` the summed participation of a
    coordinate and its rate equals its share of the modal kinetic energy,
    ``M_jj phi_j^2 / (phi^T M phi)``. A coordinate ``q`` and its rate ``dq``
    (or ``z_<x>`` and ``v_<x>``) are counted together; other states (pressures, valve openings) count on
    their own, so a force-loop mode is dominated by its pressure state.
    """
    if isinstance(sys_or_A, control.StateSpace):
        A = np.asarray(sys_or_A.A, dtype=float)
        names = list(state_names or sys_or_A.state_labels)
    else:
        A = np.asarray(sys_or_A, dtype=float)
        if A.ndim != 2 or A.shape[0] != A.shape[1]:
            raise ValueError(f"A must be a square matrix, got shape {A.shape}")
        names = list(state_names) if state_names is not None else [f"x[{i}]" for i in range(len(A))]
    if len(names) != A.shape[0]:
        raise ValueError(f"{len(names)} state names for {A.shape[0]} states")
    if not np.all(np.isfinite(A)):
        raise ValueError("A contains NaN or inf")
    lam, V = np.linalg.eig(A)
    W = np.linalg.inv(V)
    P = np.abs(V * W.T)                    # P[k, i] = |v_ki w_ik|
    P = P / P.sum(axis=0, keepdims=True)
    groups = [_coordinate(n, names) for n in names]
    coords = list(dict.fromkeys(groups))
    G = np.zeros((len(coords), len(lam)))
    for k, g in enumerate(groups):
        G[coords.index(g)] += P[k]
    tol = 1e-9 * max(1.0, float(np.max(np.abs(lam))))
    rows = []
    for i, l in enumerate(lam):
        if l.imag < -tol:
            continue
        oscillatory = bool(l.imag > tol)
        mag = abs(l)
        j = int(np.argmax(G[:, i]))
        rows.append({
            "eigenvalue": [float(l.real), float(l.imag) if oscillatory else 0.0],
            "frequency_hz": mag / (2 * math.pi),
            "damped_frequency_hz": (l.imag / (2 * math.pi)) if oscillatory else 0.0,
            "damping": (-l.real / mag) if mag > 0 else 1.0,
            "time_constant_s": (-1.0 / l.real) if l.real != 0 else math.inf,
            "oscillatory": oscillatory,
            "dominant": coords[j],
            "share": float(G[j, i]),
        })
    rows.sort(key=lambda r: (r["frequency_hz"], r["eigenvalue"][0]))
    return rows


def format_modal_table(rows: Sequence[Mapping[str, Any]]) -> str:
    """Plain-text table of :func:`modal_table` rows.

    Parameters
    ----------
    rows : sequence of mapping
        Rows from :func:`modal_table`.

    Returns
    -------
    str
    """
    lines = [f"{'mode':>4} {'eigenvalue [1/s]':>24} {'f_n [Hz]':>9} {'zeta':>7} "
             f"{'tau [s]':>9}  dominant (share)"]
    for k, r in enumerate(rows, 1):
        re, im = r["eigenvalue"]
        ev = f"{re:.4g} {'+' if im >= 0 else '-'} {abs(im):.4g}j" if r["oscillatory"] \
            else f"{re:.4g}"
        lines.append(f"{k:>4} {ev:>24} {r['frequency_hz']:>9.3f} {r['damping']:>7.3f} "
                     f"{r['time_constant_s']:>9.4g}  {r['dominant']} ({r['share']:.2f})")
    return "\n".join(lines)


# --------------------------------------------------------------------------- files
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
    'OutputName', OutputName)`` takes them as they are.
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
    format : {"npz", "mat", "json"}
    metadata : mapping, optional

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
                          "Name": data["name"], "metadata": meta})
    import io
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
        d = json.loads(path.read_text())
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
    return control.ss(A, B, C, D, states=list(names[0]), inputs=list(names[1]),
                      outputs=list(names[2]), name=name)


# --------------------------------------------------------------------------- command line
def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m analysis.linearize``.

    Returns
    -------
    argparse.ArgumentParser
    """
    p = command_parser(
        "analysis.linearize",
        "Linearise the passive or active vehicle (exact CasADi Jacobians), write "
        "A, B, C, D with the signal names and print the modal table.")
    p.add_argument("--plant", choices=PLANTS, default=PLANTS[0],
                   help="which vehicle to linearise")
    add_plant_arguments(p)
    p.add_argument("--inputs", choices=INPUT_SETS, default=INPUT_SETS[0],
                   help="plant inputs and disturbances, or only one of them")
    p.add_argument("--at", metavar="FILE", default=None,
                   help='operating point, JSON: {"x": [...], "u": [...], "d": [...]} (lists or '
                        'name->value mappings, missing = 0) or a mapping of state names '
                        '(pressures in MPa); default: rest')
    p.add_argument("--format", choices=FORMATS, default=FORMATS[0], help="file format")
    add_parameter_arguments(p)
    add_output_argument(p, "reports/linearize")
    return p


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
    out : str or Path
        Output folder.
    format : {"npz", "mat", "json"}
    point : OperatingPoint, optional
        Where to linearise (default: at rest, :func:`operating_point`).
    inputs : {"all", "control", "disturbance"}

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


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``python -m analysis.linearize``: parse, export, print the modes.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit code.
    """
    args = build_parser().parse_args(argv)
    require_not_empty(args, "--out", "--at", "--config")
    check_config_file(args.config)
    plant = build_plant(args.plant == "active", args.actuator, args.valve_lag,
                        not args.no_compensation)
    point = load_operating_point(args.at, plant) if args.at is not None else None
    parameters = parameters_from_args(args)
    out = check_output_folder(args.out, "--out")
    for name in (f"{FILE_STEM}.{args.format}", MANIFEST):
        if (out / name).is_dir():
            raise ValueError(f"--out {out}: {name} there is a folder; remove it or choose "
                             f"another --out")
    with FolderLock(out, "--out"):
        sys, path = export_linear_system(plant, parameters, out, args.format, point,
                                         args.inputs)
    print(f"{sys.name}: {sys.nstates} states, {sys.ninputs} inputs, {sys.noutputs} outputs "
          f"-> {path}")
    print(format_modal_table(modal_table(sys)))
    return 0


if __name__ == "__main__":
    raise SystemExit(run_main(main))
