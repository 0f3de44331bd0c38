"""Validation helpers shared by every settings object and command line.

Each function returns the value converted to its plain Python type or raises
:class:`ValueError` with a message that names the quantity, the value received
and what was expected, for example
``ValueError: sprung mass M_s must be positive, got -3.0 kg``.
The messages never show NumPy reprs (``np.float64(...)``).
"""

from __future__ import annotations

import math
import numbers
from typing import Any, Sequence

__all__ = ["require_real", "require_finite", "require_positive", "require_non_negative",
           "require_int", "require_choice", "require_range", "require_settle_time",
           "require_distinct",
           "format_value", "format_values", "shorten", "MAX_ECHO"]


MAX_ECHO = 200
"""Most characters of a user's value that an error message repeats (longer ones are cut
and end in ``...``)."""


def shorten(text: str, limit: int = MAX_ECHO) -> str:
    """``text`` cut to ``limit`` characters, ending in ``...`` when cut.

    Parameters
    ----------
    text : str
        Text to show in a message (an option's value, a line of a file).
    limit : int
        Most characters kept, ``...`` included.

    Returns
    -------
    str
        ``text``, or its first ``limit - 3`` characters and ``...``.
    """
    text = str(text)
    return text if len(text) <= limit else text[:max(limit - 3, 0)] + "..."



def _unit(unit: str) -> str:
    return f" {unit}" if unit else ""


def format_value(value: Any) -> str:
    """A value as a user reads it: ``-3.0`` rather than ``np.float64(-3.0)``.

    Parameters
    ----------
    value : object
        The value.

    Returns
    -------
    str
        Integers as ``int``, reals as ``float``, anything else by ``repr``.
    """
    if isinstance(value, bool):
        return repr(value)
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    return repr(value)


def format_values(values: Any) -> str:
    """A sequence as a user reads it: ``(1.0, -2.0)`` rather than NumPy reprs.

    Parameters
    ----------
    values : object
        A sequence (anything else is shown by :func:`format_value`).

    Returns
    -------
    str
        ``(a, b, ...)`` with each item as :func:`format_value` shows it.
    """
    try:
        items = list(values)
    except TypeError:
        return format_value(values)
    if isinstance(values, (str, bytes)):
        return format_value(values)
    return "(" + ", ".join(format_value(v) for v in items) + ")"


def require_real(name: str, value: Any, unit: str = "") -> float:
    """``value`` as a float; NaN and infinity are allowed.

    Parameters
    ----------
    name : str
        What the value is, for the message (``"sprung mass M_s"``).
    value : object
        The value to check.
    unit : str
        Its unit, for the message (``"kg"``; empty: none).

    Returns
    -------
    float
        ``float(value)``.

    Raises
    ------
    ValueError
        If ``value`` is not a real number (a bool, a string, None ...).
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} must be a real number{f' [{unit}]' if unit else ''}, "
                         f"got {format_value(value)}")
    return float(value)


def require_finite(name: str, value: Any, unit: str = "") -> float:
    """``value`` as a finite float.

    Parameters
    ----------
    name : str
        What the value is, for the message (``"sprung mass M_s"``).
    value : object
        The value to check.
    unit : str
        Its unit, for the message (``"kg"``; empty: none).

    Returns
    -------
    float
        ``float(value)``.

    Raises
    ------
    ValueError
        If ``value`` is not a real number, or is NaN or infinite.
    """
    v = require_real(name, value, unit)
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {v}{_unit(unit)}")
    return v


def require_positive(name: str, value: Any, unit: str = "") -> float:
    """``value`` as a finite float > 0.

    Parameters
    ----------
    name : str
        What the value is, for the message (``"sprung mass M_s"``).
    value : object
        The value to check.
    unit : str
        Its unit, for the message (``"kg"``; empty: none).

    Returns
    -------
    float
        ``float(value)``.

    Raises
    ------
    ValueError
        If ``value`` is not a finite real number above zero.
    """
    v = require_finite(name, value, unit)
    if v <= 0.0:
        raise ValueError(f"{name} must be positive, got {v}{_unit(unit)}")
    return v


def require_non_negative(name: str, value: Any, unit: str = "") -> float:
    """``value`` as a finite float >= 0.

    Parameters
    ----------
    name : str
        What the value is, for the message (``"sprung mass M_s"``).
    value : object
        The value to check.
    unit : str
        Its unit, for the message (``"kg"``; empty: none).

    Returns
    -------
    float
        ``float(value)``.

    Raises
    ------
    ValueError
        If ``value`` is not a finite real number, or is negative.
    """
    v = require_finite(name, value, unit)
    if v < 0.0:
        raise ValueError(f"{name} must be non-negative, got {v}{_unit(unit)}")
    return v


def require_int(name: str, value: Any, low: int | None = None, high: int | None = None) -> int:
    """``value`` as an int in ``[low, high]`` (either bound optional).

    Floats, even integral ones such as ``3.0``, are refused: a count is an
    integer.

    Parameters
    ----------
    name : str
        What the value is, for the message (``"sprung mass M_s"``).
    value : object
        The value to check.
    low, high : int, optional
        Smallest and largest value allowed (default: unbounded).

    Returns
    -------
    int
        ``int(value)``.

    Raises
    ------
    ValueError
        If ``value`` is not an integer (a bool or a float included) or lies outside the bounds.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} must be an integer{_bounds_text(low, high)}, "
                         f"got {format_value(value)}")
    v = int(value)
    if (low is not None and v < low) or (high is not None and v > high):
        raise ValueError(f"{name} must be an integer{_bounds_text(low, high)}, got {v}")
    return v


def _bounds_text(low: int | None, high: int | None) -> str:
    if low is not None and high is not None:
        return f" in [{low}, {high}]"
    if low is not None:
        return f" >= {low}"
    if high is not None:
        return f" <= {high}"
    return ""


def require_choice(name: str, value: Any, choices: Sequence[str], *,
                   case_sensitive: bool = True) -> str:
    """``value`` if it is one of ``choices`` (lower-cased unless ``case_sensitive``).

    Parameters
    ----------
    name : str
        What the value is, for the message (``"sprung mass M_s"``).
    value : object
        The value to check.
    choices : sequence of str
        The accepted values.
    case_sensitive : bool
        Compare as given (default); ``False`` lower-cases ``value`` first.

    Returns
    -------
    str
        The value, lower-cased unless ``case_sensitive``.

    Raises
    ------
    ValueError
        If the value is not one of ``choices``; the message lists them.
    """
    key = value.lower() if isinstance(value, str) and not case_sensitive else value
    if not isinstance(key, str) or key not in choices:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, choices))}, "
                         f"got {format_value(value)}")
    return key


def require_range(name: str, bounds: Any, unit: str = "") -> tuple[float, float]:
    """Two finite numbers ``(low, high)`` with ``high > low``.

    Parameters
    ----------
    name : str
        What the value is, for the message (``"sprung mass M_s"``).
    bounds : object
        The pair to check.
    unit : str
        Its unit, for the message (``"kg"``; empty: none).

    Returns
    -------
    low, high : float
        The bounds.

    Raises
    ------
    ValueError
        If ``bounds`` is not two finite numbers or the range is empty.
    """
    try:
        lo, hi = bounds
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be two numbers (low, high)"
                         f"{f' [{unit}]' if unit else ''}, got {format_values(bounds)}") from None
    lo = require_finite(f"{name} low", lo, unit)
    hi = require_finite(f"{name} high", hi, unit)
    if not hi > lo:
        raise ValueError(f"{name}: empty range {lo:g} .. {hi:g}{_unit(unit)}: the high end "
                         f"must exceed the low end")
    return lo, hi


def require_settle_time(name: str, value: Any, duration: float) -> float:
    """A settle time in ``[0, duration)``: measurements start after it.

    Parameters
    ----------
    name : str
        What the value is, for the message (``"sprung mass M_s"``).
    value : object
        The settle time to check [s].
    duration : float
        Length of the run [s].

    Returns
    -------
    float
        The settle time [s].

    Raises
    ------
    ValueError
        If the value is not finite or lies outside ``[0, duration)``.
    """
    v = require_finite(name, value, "s")
    if not 0.0 <= v < duration:
        raise ValueError(f"{name} must be in [0, {duration:g}) s, got {v} s")
    return v


def require_distinct(name: str, values: Sequence[Any], unit: str = "") -> tuple:
    """``values`` as a tuple, each given once (a list of optimisers, seeds, factors).

    Parameters
    ----------
    name : str
        The quantity, for the message (``"optimisers"``).
    values : sequence
        The entries, in the order given; equal entries (``1`` and ``1.0`` too) are refused.
    unit : str
        The entries' unit, for the message.

    Returns
    -------
    tuple
        ``values``, unchanged.

    Raises
    ------
    ValueError
        ``optimisers gives 'abc' twice; give each once, got ('abc', 'abc')``.

    Examples
    --------
    >>> require_distinct("factors", (0.5, 1.0, 2.0))
    (0.5, 1.0, 2.0)
    """
    values = tuple(values)
    seen: list[Any] = []
    for v in values:
        if v in seen:
            raise ValueError(f"{name} gives {format_value(v)}{_unit(unit)} twice; give each "
                             f"once, got {shorten(format_values(values))}")
        seen.append(v)
    return values
