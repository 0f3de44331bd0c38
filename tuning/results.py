"""The ``abc_result.json`` file of ``python -m tuning.abc``: its schema, writer and reader.

This module is the one place that knows the layout of the file; the tuning
run writes it through :func:`write_result` and every reader (the analysis
commands, notebooks) goes through :func:`read_result`.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from fuzzy.abcf import N_CENTRES, N_CONTROLLERS, ClosedLoopSettings
from fuzzy.settings import FuzzySettings

__all__ = ["AbcResult", "read_result", "load_abc_result", "RESULT_NAME"]

RESULT_NAME = "abc_result.json"
"""File name of the result in a run's output folder."""


@dataclass(frozen=True)
class AbcResult:
    """What an ``abc_result.json`` holds, read and checked.

    Attributes
    ----------
    centres : ndarray, shape (5, 7)
        Tuned output centres [N], controller by controller.
    closed_loop : ClosedLoopSettings
        The closed-loop settings the centres were tuned with.
    command, message : str
        The command line of the run and the optimiser's final message.
    stats : dict
        Run statistics (simulations, rejected candidates, ...).
    improvement, table3 : dict
        The tuned centres' and the paper's Table 3's improvement over
        passive on the training road, as evaluated by the run.
    data : dict
        The whole file as read.
    path : Path or None
        Where it was read from.
    """

    centres: np.ndarray
    closed_loop: ClosedLoopSettings
    command: str = ""
    message: str = ""
    stats: dict = field(default_factory=dict)
    improvement: dict = field(default_factory=dict)
    table3: dict = field(default_factory=dict)
    data: dict = field(default_factory=dict)
    path: Path | None = None


def _is_table3_layout(value: Any) -> bool:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return False
    return arr.shape == (N_CENTRES, N_CONTROLLERS)


def read_result(path: str | Path) -> AbcResult:
    """Read and check an ``abc_result.json``.

    Raises
    ------
    ValueError
        When the file is missing, a folder, not JSON, or not an abc_result
        of this project (the message names the file and the wrong entry).
    """
    path = Path(path)
    if path.is_dir():
        raise ValueError(f"{path} is a folder; expected an {RESULT_NAME} file")
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise ValueError(f"{path} does not exist (make one with python -m tuning.abc)") from None
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path} is not JSON: {exc}") from None
    if not isinstance(data, dict) or "centres_table3_layout" not in data:
        raise ValueError(f"{path} is not an abc_result.json: no 'centres_table3_layout' entry")
    if not _is_table3_layout(data["centres_table3_layout"]):
        raise ValueError(f"{path}: 'centres_table3_layout' must be {N_CENTRES} rows of "
                         f"{N_CONTROLLERS} numbers")
    centres = np.asarray(data["centres_table3_layout"], dtype=float).T
    if not np.all(np.isfinite(centres)):
        raise ValueError(f"{path}: centres contain NaN or inf")
    cl = (data.get("settings") or {}).get("closed_loop") or {}
    try:
        settings = ClosedLoopSettings(
            fuzzy=FuzzySettings(**cl.get("fuzzy", {})),
            **{k: v for k, v in cl.items() if k != "fuzzy"})
    except TypeError as exc:
        raise ValueError(f"{path}: unexpected closed-loop settings: {exc}") from None
    return AbcResult(centres=centres, closed_loop=settings,
                     command=str(data.get("command", "")), message=str(data.get("message", "")),
                     stats=dict(data.get("stats") or {}),
                     improvement=dict(data.get("improvement_over_passive") or {}),
                     table3=dict(data.get("paper_table3_in_this_loop") or {}),
                     data=data, path=path)


def load_abc_result(path: str | Path) -> tuple[np.ndarray, ClosedLoopSettings]:
    """Centres (5, 7) [N] and closed-loop settings from an ``abc_result.json``.

    A shortcut for ``r = read_result(path); r.centres, r.closed_loop``.
    """
    r = read_result(path)
    return r.centres, r.closed_loop
