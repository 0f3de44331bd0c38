"""Parameter overrides by flat name: ``NAME=VALUE`` assignments (``--set``) and TOML
files (``--config``), checked against :func:`model.parameters.flat_names`."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping

from model.parameters import flat_names
from model.workbench.reading import parse_toml, read_text_file

__all__ = ["parse_assignments", "load_toml"]


def parse_assignments(items: list[str] | tuple[str, ...], option: str = "override"
                      ) -> dict[str, float]:
    """Parse ``["k_s1=21000", "mu=50"]`` into ``{"k_s1": 21000.0, "mu": 50.0}``.

    Parameters
    ----------
    items : list or tuple of str
        ``NAME=NUMBER`` items, each name a flat name (:func:`flat_names`), values in SI units.
    option : str
        What the messages call an item (a command's ``--set``).

    Returns
    -------
    dict of str to float
        The overrides, for :meth:`Parameters.with_overrides`.

    Raises
    ------
    ValueError
        When an item is not ``NAME=NUMBER`` or the name is unknown.
    """
    valid = set(flat_names())
    out: dict[str, float] = {}
    for item in items:
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise ValueError(f"{option} expects NAME=VALUE, got {item!r}")
        if name not in valid:
            raise ValueError(
                f"unknown parameter {name!r}; valid names are: {', '.join(flat_names())}"
            )
        try:
            out[name] = float(text)
        except ValueError:
            raise ValueError(f"{option} {name}: {text!r} is not a number") from None
    return out


def load_toml(path: str | Path) -> dict[str, float]:
    """Read flat parameter overrides from a TOML file.

    Keys may sit at the top level or inside any table (``[vehicle]``,
    ``[hydraulics]``...); tables are only for the reader's convenience, the
    key itself must be a flat name such as ``k_s1``, given once in the whole
    file (the same name in two tables is refused, naming both).

    Parameters
    ----------
    path : str or pathlib.Path
        The TOML file.

    Returns
    -------
    dict of str to float
        The overrides, for :meth:`Parameters.with_overrides`.

    Raises
    ------
    ValueError
        For a missing, unreadable, too large (over :data:`MAX_CONFIG_BYTES`)
        or malformed file, an unknown name, a name given twice or a
        non-number; the message names the file.
    """
    path = Path(path)
    data = parse_toml(read_text_file(path, "config file"), "config file", path)

    flat: dict[str, Any] = {}
    where: dict[str, str] = {}

    def walk(table: Mapping[str, Any], prefix: str) -> None:
        for key, value in table.items():
            if isinstance(value, Mapping):
                walk(value, f"{prefix}.{key}" if prefix else key)
            elif key in flat:
                first, second = (f"[{w}]" if w else "the top level" for w in (where[key], prefix))
                raise ValueError(f"config file {path}: {key} is given twice ({first} and "
                                 f"{second}); give each parameter once")
            else:
                flat[key], where[key] = value, prefix

    walk(data, "")
    items = []
    for key, value in flat.items():
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f"config file {path}: {key} must be a number, got {value!r}")
        items.append(f"{key}={value!r}")
    try:
        return parse_assignments(items)
    except ValueError as exc:
        raise ValueError(f"config file {path}: {exc}") from None
