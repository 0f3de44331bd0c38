"""What the start at rest changes in a sweep: J from the rest state against J from zero.

Every sweep run starts at the contender's own rest state (:mod:`analysis.sweeps.rest`).
:func:`start_effect` runs the same sweeps twice for one contender, from its rest and from
the zero state (:func:`analysis.sweeps.evaluate.evaluate_sweep` with
``start_at_rest=False``), and keeps each point's J both ways and their relative difference
(docs/sweeps.md, "Start at rest"). :func:`write_start_effect` and
:func:`read_start_effect` are its file, ``start_effect.json``; ``python -m
analysis.start_effect`` is the command line.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from model.compute.batch import DEFAULT_WORKERS
from model.workbench.files import write_json
from model.workbench.reading import read_json_file

from analysis.sweeps.contenders import ContenderSpec
from analysis.sweeps.evaluate import evaluate_sweep
from analysis.sweeps.spec import SweepSpec, check_point5

__all__ = ["START_SWEEPS", "START_FILE", "START_SCHEMA_VERSION", "start_effect",
           "write_start_effect", "read_start_effect"]

START_SWEEPS = ("fig13b", "fig13c", "fig13d", "spring")
"""The sweeps docs/sweeps.md compares both ways: the square road, the two torque sweeps and
the spring rate."""

START_FILE = "start_effect.json"
"""The file :func:`write_start_effect` writes."""

START_SCHEMA_VERSION = 1
"""Version of :data:`START_FILE`'s layout."""


def start_effect(specs: Sequence[SweepSpec], contender: ContenderSpec, point5: str = "seat",
                 workers: int = DEFAULT_WORKERS) -> dict[str, Any]:
    """J of every point of ``specs`` from the contender's rest and from the zero state.

    Parameters
    ----------
    specs : sequence of SweepSpec
        The sweeps (:func:`analysis.sweeps.define.define_sweeps`).
    contender : ContenderSpec
        The contender (:func:`analysis.sweeps.contenders.contender_specs`).
    point5 : {"seat", "body"}
        The fifth point of eq. (20).
    workers : int
        Threads of the batch runner.

    Returns
    -------
    dict
        ``schema_version``, ``contender`` (its name), ``point5`` and ``sweeps``: per
        sweep, ``values`` (the swept values, in ``unit``), ``J_rest`` and ``J_zero``
        (J of each point from the rest state and from the zero state [m^2], inf for a
        diverged run), ``at_rest`` (whether the point's parameters settled; where not,
        both runs start from zero) and ``relative`` (``J_rest / J_zero - 1`` [-]).
    """
    point5 = check_point5(point5)
    if not specs:
        raise ValueError("no sweep to run")
    runner = contender.cost_runner(workers)
    sweeps: dict[str, Any] = {}
    for spec in specs:
        rest = evaluate_sweep(spec, runner, contender.name)
        zero = evaluate_sweep(spec, runner, contender.name, start_at_rest=False)
        J_rest, J_zero = rest.J(point5), zero.J(point5)
        with np.errstate(divide="ignore", invalid="ignore"):
            relative = J_rest / J_zero - 1.0
        sweeps[spec.name] = {"unit": spec.unit, "values": list(map(float, spec.values)),
                             "J_rest": J_rest.tolist(), "J_zero": J_zero.tolist(),
                             "at_rest": [bool(b) for b in rest.at_rest],
                             "relative": relative.tolist()}
    return {"schema_version": START_SCHEMA_VERSION, "contender": contender.name,
            "point5": point5, "sweeps": sweeps}


def write_start_effect(effect: Mapping[str, Any], out: str | Path) -> Path:
    """Write :func:`start_effect` as ``<out>/start_effect.json``, atomically.

    Parameters
    ----------
    effect : mapping
        What :func:`start_effect` returned.
    out : str or Path
        The output folder (created if missing).

    Returns
    -------
    Path
        The file written.
    """
    return write_json(Path(out) / START_FILE, dict(effect))


def read_start_effect(path: str | Path) -> dict[str, Any]:
    """Read a file written by :func:`write_start_effect`.

    Parameters
    ----------
    path : str or Path
        The file, or the folder holding :data:`START_FILE`.

    Returns
    -------
    dict
        Its content (an infinite J is the string ``"inf"``).

    Raises
    ------
    ValueError
        When it is not JSON of :data:`START_SCHEMA_VERSION`.
    """
    path = Path(path)
    if path.is_dir():
        path = path / START_FILE
    data = read_json_file(path, "start-effect file", 2**28)
    if not isinstance(data, dict) or data.get("schema_version") != START_SCHEMA_VERSION:
        raise ValueError(f"{path} is not a start-effect file of schema version "
                         f"{START_SCHEMA_VERSION}")
    return data
