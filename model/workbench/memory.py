"""Memory a run will need, estimated before anything is allocated.

A run of ``N`` samples holds arrays of ``N x columns`` float64 values (the
road: time, 4 heights, 4 rates; each plant: its states, outputs, inputs and
disturbances). :func:`check_memory` refuses, with a line saying how much was
asked for, a run whose arrays would exceed :func:`memory_limit` (half the
machine's physical memory, or ``$ABCF_MEMORY_LIMIT_GIB``) instead of
letting it allocate until the machine runs out (``--duration 1e9``,
``--dt 1e-12``). :func:`check_bytes` is the same guard for an estimate made
otherwise (a sweep's batches, a tuning job's horizon).
"""

from __future__ import annotations

import os
from typing import Sequence

from model.workbench.errors import SettingError

__all__ = ["FALLBACK_MEMORY_LIMIT", "MEMORY_FRACTION", "default_memory_limit", "MEMORY_LIMIT_ENV",
           "ROAD_COLUMNS", "memory_limit",
           "array_bytes", "format_bytes", "check_bytes", "check_memory"]

FALLBACK_MEMORY_LIMIT = 4 * 2**30
"""The limit [bytes] when the machine's memory is unknown (4 GiB)."""
MEMORY_FRACTION = 0.5
"""Default limit: this fraction of the machine's physical memory."""
MEMORY_LIMIT_ENV = "ABCF_MEMORY_LIMIT_GIB"
"""Environment variable overriding the limit, in GiB (e.g. ``16``)."""
ROAD_COLUMNS = 9
"""Float columns of a road: time, 4 heights, 4 rates."""
_BYTES_PER_VALUE = 8


def default_memory_limit() -> int:
    """The default memory limit.

    Returns
    -------
    int
        Half the machine's physical memory [bytes] (:data:`MEMORY_FRACTION`), or
        :data:`FALLBACK_MEMORY_LIMIT` where the system does not say.
    """
    try:
        total = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (AttributeError, ValueError, OSError):
        return FALLBACK_MEMORY_LIMIT
    return int(total * MEMORY_FRACTION) if total > 0 else FALLBACK_MEMORY_LIMIT


def memory_limit(default: int | None = None) -> int:
    """The memory limit of a run.

    Parameters
    ----------
    default : int, optional
        The limit when the variable is not set [bytes] (default
        :func:`default_memory_limit`).

    Returns
    -------
    int
        ``$ABCF_MEMORY_LIMIT_GIB`` GiB, or ``default`` [bytes].

    Raises
    ------
    ValueError
        If the variable is set but not a positive number.
    """
    text = os.environ.get(MEMORY_LIMIT_ENV, "").strip()
    if not text:
        return default_memory_limit() if default is None else int(default)
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not value > 0 or value == float("inf"):
        raise ValueError(f"{MEMORY_LIMIT_ENV} must be a positive number of GiB, got {text!r}")
    return int(value * 2**30)


def array_bytes(samples: int, columns: int) -> int:
    """Bytes of ``samples x columns`` float64 values.

    Parameters
    ----------
    samples : int
        Number of time samples.
    columns : int
        Float64 values per sample.

    Returns
    -------
    int
        The size [bytes].
    """
    return int(samples) * int(columns) * _BYTES_PER_VALUE


def format_bytes(n: float) -> str:
    """A size as a reader takes it in: ``1.5 GiB``, ``7.3 TiB``.

    Parameters
    ----------
    n : float
        The size [bytes].

    Returns
    -------
    str
        Three significant digits and a binary unit (whole bytes below 1 KiB).
    """
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if abs(n) < 1024 or unit == "PiB":
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.3g} {unit}"
        n /= 1024
    return f"{n:.3g} EiB"  # pragma: no cover


def _count(n: int) -> str:
    return f"{n:,}" if n < 10**15 else f"{float(n):.3g}"


def check_bytes(what: str, need: float, hint: str = "", limit: float | None = None,
                detail: str = "", settings: Sequence[str] = ()) -> float:
    """Refuse a run whose estimate ``need`` exceeds the memory limit.

    Parameters
    ----------
    what : str
        What is estimated, for the message (``"this run"``, ``"sweep fig13a"``).
    need : float
        The estimate [bytes].
    hint : str, optional
        What to change, appended to the message.
    limit : float, optional
        The limit [bytes] (default :func:`memory_limit`).
    detail : str, optional
        How the estimate is made, in brackets after it (``"10 samples x 9 values x 8 bytes"``).
    settings : sequence of str
        The settings ``hint`` names (``"duration"``, ``"dt"``): the error is then
        a :class:`model.workbench.errors.SettingError`, which a command words in
        its flags.

    Returns
    -------
    float
        ``need`` [bytes].

    Raises
    ------
    ValueError
        ``WHAT needs about N GiB (DETAIL), above the limit of L GiB; HINT (or
        raise the limit with ABCF_MEMORY_LIMIT_GIB)``.
    """
    limit = memory_limit() if limit is None else float(limit)
    if need > limit:
        raise SettingError(
            f"{what} needs about {format_bytes(need)}" + (f" ({detail})" if detail else "")
            + f", above the limit of {format_bytes(limit)}"
            + (f"; {hint}" if hint else "")
            + f" (or raise the limit with {MEMORY_LIMIT_ENV})", *settings)
    return need


def check_memory(what: str, samples: int, columns: int, hint: str = "",
                 settings: Sequence[str] = ()) -> int:
    """Refuse a run whose arrays would exceed :func:`memory_limit`.

    Parameters
    ----------
    what : str
        What is estimated, for the message (``"the road"``, ``"this run"``).
    samples : int
        Number of time samples.
    columns : int
        Float64 values per sample.
    hint : str, optional
        What to change, appended to the message.
    settings : sequence of str
        The settings ``hint`` names (:func:`check_bytes`).

    Returns
    -------
    int
        The estimate [bytes].

    Raises
    ------
    ValueError
        Saying how much was asked for and the limit (:func:`check_bytes`).
    """
    need = array_bytes(samples, columns)
    check_bytes(what, need, hint,
                detail=f"{_count(samples)} samples x {columns} values x {_BYTES_PER_VALUE} bytes",
                settings=settings)
    return need
