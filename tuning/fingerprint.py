"""The fingerprint of a tuning run: everything that changes its result, as plain JSON.

A checkpoint (:mod:`tuning.checkpoint`) and a Pareto checkpoint
(:mod:`tuning.pareto.run`) record the fingerprint of the run that wrote them
(:func:`run_fingerprint`): every tuning and closed-loop setting, every
vehicle parameter, the training road (length, step and a digest of its
samples), a digest of the compiled closed loop (the CasADi function's
serialisation: the code that computes the costs), the arithmetic options of
the compiled kernels and the CasADi and NumPy versions. A resume whose
fingerprint differs is refused with the first setting that differs named
(:func:`fingerprint_difference`); :func:`run_id` names a run's own
checkpoint file.
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from model.workbench.files import jsonable
from model.workbench.outputs import content_digest

__all__ = ["run_fingerprint", "run_id", "fingerprint_difference"]

_LABELS = {"road.steps": "training road length (steps)", "road.dt": "training road step",
           "road.sha256": "training road (digest of its samples)",
           "loop_code_sha256": "compiled closed-loop code (digest of the CasADi function)",
           "versions.casadi": "CasADi version", "versions.numpy": "NumPy version"}


def run_fingerprint(settings: Any, loop: Any, training: str = "offline") -> dict[str, Any]:
    """Everything that changes the result of a tuning run, as plain JSON.

    Parameters
    ----------
    settings : TuningSettings
        The run's settings.
    loop : TrainingLoop
        The compiled loop of the run: its plant parameters, road and code.
    training : {"offline", "online"}
        The training mode (:mod:`tuning.online`); recorded as
        ``settings.training`` only when ``"online"``, so the offline
        fingerprints of earlier versions stay valid.

    Returns
    -------
    dict
        ``settings`` (:meth:`TuningSettings.to_dict`; its ``structure``
        only when not ``"free"``, so the fingerprints, run ids and checkpoints
        of the free runs of earlier versions stay valid), ``parameters`` (flat
        names, SI units), ``road`` (``steps``, ``dt`` [s], ``sha256``),
        ``loop_code_sha256``, ``arithmetic`` (the compiled kernels' sine and
        reciprocal options, which move costs in their last digits; the batch
        kernel itself, scalar or SIMD, gives identical results and is not
        recorded) and ``versions`` (``casadi``, ``numpy``).
    """
    from model.compute.compiled import CompileOptions
    import hashlib

    import casadi as ca

    road = loop.road
    h = hashlib.sha256()
    for name in ("t", "height", "rate"):
        a = getattr(road, name, None)
        if isinstance(a, np.ndarray):
            h.update(np.ascontiguousarray(a, dtype=float).tobytes())
    code = hashlib.sha256(loop.runner.stepper.chunk.serialize().encode()).hexdigest()
    t = np.asarray(road.t, float)
    options = getattr(loop, "compile_options", None) or CompileOptions()
    recorded = settings.to_dict()
    if recorded.get("structure", _FREE) == _FREE:  # the earlier versions' only structure
        recorded.pop("structure", None)
    if training != "offline":
        recorded["training"] = training
    return jsonable({
        "settings": recorded,
        "parameters": dict(loop.parameters.to_flat()),
        "road": {"steps": int(t.size), "dt": float(t[1] - t[0]) if t.size > 1 else 0.0,
                 "sha256": h.hexdigest()},
        "loop_code_sha256": code,
        "arithmetic": {"sine": str(getattr(options, "sine", "libm")),
                       "reciprocals": bool(getattr(options, "reciprocals", False))},
        "versions": {"casadi": ca.__version__, "numpy": np.__version__},
    })


def run_id(fingerprint: Mapping[str, Any]) -> str:
    """Short id of a run's fingerprint (12 hex digits of its SHA-256).

    Parameters
    ----------
    fingerprint : mapping
        A :func:`run_fingerprint`.

    Returns
    -------
    str
        12 hexadecimal digits.
    """
    return content_digest(fingerprint)[:12]


def _flatten(d: Any, prefix: str = "") -> dict[str, Any]:
    if isinstance(d, Mapping):
        out: dict[str, Any] = {}
        for k, v in d.items():
            out.update(_flatten(v, f"{prefix}{k}."))
        return out
    return {prefix[:-1]: d}


def _label(key: str) -> str:
    if key in _LABELS:
        return _LABELS[key]
    for head in ("settings.closed_loop.fuzzy.", "settings.closed_loop.", "settings.",
                 "parameters."):
        if key.startswith(head):
            return key[len(head):]
    return key


def _show(v: Any) -> str:
    if v is _ABSENT:
        return "absent"
    if isinstance(v, str) and len(v) > 20 and all(c in "0123456789abcdef" for c in v):
        return v[:12] + "..."
    return repr(v) if isinstance(v, str) else str(v)


_ABSENT = object()
_FREE = "free"
"""The centre structure of every run of earlier versions; absent from a fingerprint."""
_IMPLIED = {"settings.structure": _FREE, "settings.training": "offline"}
"""Fingerprint entries whose absence means a value (shown so in a refusal)."""


def fingerprint_difference(here: Mapping[str, Any], there: Mapping[str, Any]) -> str | None:
    """The first setting in which two fingerprints differ, as a phrase, or None.

    Example: ``"k_s1 is 40000.0 here but 19960.0 in the checkpoint"``.

    Parameters
    ----------
    here : mapping
        This run's fingerprint.
    there : mapping
        The checkpoint's fingerprint.

    Returns
    -------
    str or None
        The phrase, or None when the fingerprints are equal.
    """
    a, b = _flatten(here), _flatten(there)
    for key in list(a) + [k for k in b if k not in a]:
        va, vb = a.get(key, _IMPLIED.get(key, _ABSENT)), b.get(key, _IMPLIED.get(key, _ABSENT))
        if va is _ABSENT or vb is _ABSENT or va != vb:
            return f"{_label(key)} is {_show(va)} here but {_show(vb)} in the checkpoint"
    return None
